// Random numbers and importance sampling: the per-sample hash is deterministic, uniform and
// decorrelated; 1D/2D piecewise-constant distributions sample what their densities say;
// the environment map's mapping, density and sampling agree with each other.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include <glm/geometric.hpp>

#include "render/environment.h"
#include "sampling/distribution.h"
#include "sampling/sampler.h"
#include "sampling/sampling.h"

namespace gabortrace {
namespace {

TEST(RenderSampler, SameKeySameNumbersDifferentKeysDifferentNumbers) {
    PixelSampler a(3, 4, 5, 6), b(3, 4, 5, 6);
    for (int i = 0; i < 16; ++i)
        EXPECT_EQ(a.next1D(), b.next1D());
    // Any change of pixel, sample index or seed changes the stream.
    std::set<float> firsts;
    for (auto [x, y, s, seed] : {std::tuple{3u, 4u, 5u, 6ull}, std::tuple{4u, 4u, 5u, 6ull},
                                 std::tuple{3u, 5u, 5u, 6ull}, std::tuple{3u, 4u, 6u, 6ull},
                                 std::tuple{3u, 4u, 5u, 7ull}, std::tuple{4u, 3u, 5u, 6ull}}) {
        PixelSampler p(x, y, s, seed);
        firsts.insert(p.next1D());
    }
    EXPECT_EQ(firsts.size(), 6u);
    // Dimensions are addressable: jumping to a dimension gives what sequential draws give.
    PixelSampler c(1, 2, 3, 4), d(1, 2, 3, 4);
    c.setDimension(10);
    d.setDimension(7);
    d.next1D();
    d.next1D();
    d.next1D();
    EXPECT_EQ(c.next1D(), d.next1D());
}

TEST(RenderSampler, UniformAndUncorrelatedAcrossPixels) {
    // Chi-square over 64 bins of the first dimension of 65536 pixels, and the correlation of
    // horizontally neighbouring pixels.
    const int n = 256;
    std::vector<int> bins(64, 0);
    double sxy = 0, sx = 0, sxx = 0;
    for (int y = 0; y < n; ++y) {
        float prev = 0.0f;
        for (int x = 0; x < n; ++x) {
            PixelSampler s(x, y, 0, 1);
            const float u = s.next1D();
            ASSERT_GE(u, 0.0f);
            ASSERT_LT(u, 1.0f);
            ++bins[static_cast<int>(u * 64)];
            if (x > 0) sxy += (u - 0.5) * (prev - 0.5);
            sx += u;
            sxx += (u - 0.5) * (u - 0.5);
            prev = u;
        }
    }
    const double expected = n * n / 64.0;
    double chi2 = 0.0;
    for (int b : bins)
        chi2 += (b - expected) * (b - expected) / expected;
    EXPECT_LT(chi2, 110.0);  // 63 degrees of freedom: p < 1e-4 above 110
    EXPECT_NEAR(sx / (n * n), 0.5, 0.005);
    EXPECT_LT(std::abs(sxy / sxx), 0.02);
}

TEST(RenderDistribution, DiscreteAndContinuousFollowTheWeights) {
    const std::vector<float> w = {1.0f, 0.0f, 3.0f, 4.0f, 0.0f};
    const Distribution1D d(w);
    EXPECT_FLOAT_EQ(d.integral(), 8.0f / 5.0f);
    std::vector<int> counts(w.size(), 0);
    const int n = 80000;
    for (int i = 0; i < n; ++i) {
        float p = 0, r = 0;
        const std::size_t k = d.sampleDiscrete((i + 0.5f) / n, &p, &r);
        ASSERT_GE(r, 0.0f);
        ASSERT_LT(r, 1.0f);
        EXPECT_FLOAT_EQ(p, w[k] / 8.0f);
        ++counts[k];
    }
    for (std::size_t k = 0; k < w.size(); ++k)
        EXPECT_NEAR(counts[k], n * w[k] / 8.0, 2.0);
    // Continuous: the density integrates to one and matches the bins.
    double integral = 0.0;
    for (int i = 0; i < 1000; ++i)
        integral += d.continuousPdf((i + 0.5f) / 1000) / 1000.0;
    EXPECT_NEAR(integral, 1.0, 1e-5);
    // Continuous samples report their density, never land in empty bins, and are spread
    // uniformly inside each bin (mean offset 1/2).
    std::vector<double> offsetSum(w.size(), 0.0);
    for (int i = 0; i < n; ++i) {
        float pdf = 0;
        std::size_t bin = 0;
        const float x = d.sampleContinuous((i + 0.5f) / n, &pdf, &bin);
        ASSERT_GT(w[bin], 0.0f);
        ASSERT_EQ(static_cast<std::size_t>(x * w.size()), bin);
        EXPECT_FLOAT_EQ(pdf, d.continuousPdf(x));
        offsetSum[bin] += x * w.size() - bin;
    }
    for (std::size_t k = 0; k < w.size(); ++k) {
        if (counts[k] > 0) {
            EXPECT_NEAR(offsetSum[k] / counts[k], 0.5, 0.01) << k;
        }
    }
    // All-zero weights fall back to uniform instead of dividing by zero.
    const Distribution1D z(std::vector<float>(4, 0.0f));
    EXPECT_FLOAT_EQ(z.discreteProbability(2), 0.25f);
}

TEST(RenderEnvironment, LatLongMappingConvention) {
    auto near = [](glm::vec2 a, glm::vec2 b) { return glm::length(a - b) < 1e-5f; };
    EXPECT_TRUE(near(Environment::directionToUv({0, 0, -1}), {0.5f, 0.5f}));
    EXPECT_TRUE(near(Environment::directionToUv({1, 0, 0}), {0.75f, 0.5f}));
    EXPECT_TRUE(near(Environment::directionToUv({-1, 0, 0}), {0.25f, 0.5f}));
    EXPECT_NEAR(Environment::directionToUv({0, 1, 0}).y, 0.0f, 1e-6f);
    EXPECT_NEAR(Environment::directionToUv({0, -1, 0}).y, 1.0f, 1e-6f);
    for (glm::vec3 d : {glm::vec3(0.3f, 0.4f, -0.2f), glm::vec3(-0.7f, -0.1f, 0.5f)}) {
        d = glm::normalize(d);
        EXPECT_LT(glm::length(Environment::uvToDirection(Environment::directionToUv(d)) - d),
                  1e-5f);
    }
}

Environment spotEnvironment() {
    // A dim map with one bright patch (a sun) at about (u, v) = (0.7, 0.3).
    const int w = 64, h = 32;
    std::vector<float> rgb(static_cast<std::size_t>(w) * h * 3, 0.05f);
    for (int y = 8; y < 11; ++y) {
        for (int x = 43; x < 47; ++x) {
            for (int c = 0; c < 3; ++c)
                rgb[(static_cast<std::size_t>(y) * w + x) * 3 + c] = 200.0f;
        }
    }
    return Environment(std::move(rgb), w, h);
}

TEST(RenderEnvironment, PdfIntegratesToOneAndMatchesSamples) {
    const Environment env = spotEnvironment();
    // Integral of the density over the sphere (midpoint rule in theta, phi).
    double integral = 0.0;
    const int nt = 512, np = 1024;
    for (int i = 0; i < nt; ++i) {
        const double theta = M_PI * (i + 0.5) / nt;
        for (int j = 0; j < np; ++j) {
            const glm::vec2 uv((j + 0.5f) / np, static_cast<float>(theta / M_PI));
            integral += env.pdf(Environment::uvToDirection(uv)) * std::sin(theta) * (M_PI / nt) *
                        (2.0 * M_PI / np);
        }
    }
    EXPECT_NEAR(integral, 1.0, 0.01);
    // Samples: their reported density equals pdf(direction), most land near the bright patch,
    // and the estimator radiance / pdf integrates the map (its mean radiance times 4 pi).
    // Stratified numbers land on texel edges, where a direction can round into a dark
    // neighbour: the reported density is then that of the direction (0, a wasted sample of
    // measure zero), never a density pdf() would not give back.
    double estimate = 0.0;
    int onPatch = 0, zero = 0;
    const int n = 20000;
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(0, 0, static_cast<std::uint32_t>(s), 3);
        float pdf = 0.0f;
        const glm::vec3 d = env.sample(rng.next2D(), &pdf);
        EXPECT_NEAR(pdf, env.pdf(d), 1e-3f * pdf);
        if (!(pdf > 0.0f)) {
            ++zero;
            continue;
        }
        estimate += luminance(env.eval(d)) / pdf;
        const glm::vec2 uv = Environment::directionToUv(d);
        // The patch and the ring of pixels around it, which bilinear lookup lights too.
        if (uv.x > 42.0f / 64 && uv.x < 48.0f / 64 && uv.y > 7.0f / 32 && uv.y < 12.0f / 32)
            ++onPatch;
    }
    EXPECT_LE(zero, n / 1000);
    EXPECT_GT(onPatch, n * 9 / 10);
    EXPECT_NEAR(estimate / n, 4.0 * M_PI * env.averageLuminance(),
                0.03 * 4.0 * M_PI * env.averageLuminance());
}

TEST(RenderEnvironment, UniformIsConstantAndSampledUniformly) {
    const Environment env = Environment::uniform(glm::vec3(2.0f));
    for (glm::vec3 d : {glm::vec3(0, 1, 0), glm::vec3(0.6f, -0.8f, 0), glm::vec3(0, 0, 1)}) {
        EXPECT_FLOAT_EQ(env.eval(d).g, 2.0f);
    }
    EXPECT_NEAR(env.averageLuminance(), 2.0f, 1e-4f);
    // Density within a percent of 1 / (4 pi) away from the poles.
    EXPECT_NEAR(env.pdf({0.3f, 0.2f, -0.93f}) * 4.0f * kPi, 1.0f, 0.01f);
    float pdf = 0.0f;
    EXPECT_EQ(env.eval({0.6f, -0.8f, 0.0f}, &pdf), glm::vec3(2.0f));
    EXPECT_NEAR(pdf * 4.0f * kPi, 1.0f, 0.03f);  // the rows discretise sin(theta)
    // Within constant()'s tolerance but not uniform: eval still reads the texels.
    std::vector<float> rgb(8 * 4 * 3, 1.0f);
    rgb[(1 * 8 + 2) * 3 + 1] = 1.0005f;
    const Environment almost(rgb, 8, 4);
    EXPECT_TRUE(almost.constant());
    EXPECT_FLOAT_EQ(almost.eval(Environment::uvToDirection({2.5f / 8.0f, 1.5f / 4.0f})).g, 1.0005f);
}

TEST(RenderWarps, CosineHemisphereAndTriangle) {
    double meanCos = 0.0, meanB1 = 0.0;
    int inUpperHalf = 0;
    const int n = 100000;
    for (int s = 0; s < n; ++s) {
        PixelSampler rng(1, 1, static_cast<std::uint32_t>(s), 1);
        const glm::vec3 d = squareToCosineHemisphere(rng.next2D());
        ASSERT_NEAR(glm::length(d), 1.0f, 1e-5f);
        meanCos += d.z;  // E[cos] under cos/pi is 2/3
        const glm::vec2 b = squareToTriangle(rng.next2D());
        ASSERT_LE(b.x + b.y, 1.0f);
        meanB1 += b.x;                  // uniform on the triangle: E[b1] = 1/3
        if (b.y > 0.5f) ++inUpperHalf;  // area fraction with b2 > 1/2 is 1/4
    }
    EXPECT_NEAR(meanCos / n, 2.0 / 3.0, 0.005);
    EXPECT_NEAR(meanB1 / n, 1.0 / 3.0, 0.005);
    EXPECT_NEAR(static_cast<double>(inUpperHalf) / n, 0.25, 0.005);
}

}  // namespace
}  // namespace gabortrace
