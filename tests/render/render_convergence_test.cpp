// Variance, not just means (issue 13): a constant environment adds no variance to BSDF
// sampling, and the Sobol' sampler's error falls faster than 1/sqrt(n) on an integrand with a
// closed form, where independent sampling does not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "render/environment.h"
#include "render_test_scenes.h"

namespace gabortrace {
namespace {

constexpr int kSize = 32;
constexpr float kAlbedo = 0.5f;
constexpr int kR = 0;

// A diffuse ground plane (Lambert, albedo 0.5) filling a 32 x 32 view from 45 degrees above:
// every point of it sees the whole upper hemisphere of the environment and nothing else.
struct GroundScene {
    Scene scene;
    Camera camera = testing::lookAt({0.0f, 1.5f, 1.5f}, {0.0f, 0.0f, 0.0f}, 0.3f);
    GroundScene() {
        const int m = testing::addMaterial(scene, glm::vec3(kAlbedo), 0.0f, 1.0f);
        testing::addInstance(scene, testing::makePlane(1000.0f, m));
        testing::computeBounds(scene);
    }
    testing::TestRender render(const Environment& env, int spp, SamplerKind kind,
                               std::uint64_t seed) const {
        RenderSettings s;
        s.width = s.height = kSize;
        s.spp = spp;
        s.seed = seed;
        s.maxDepth = 1;  // direct light from the environment: NEE and the BSDF ray, with MIS
        s.sampler = kind;
        s.threads = 2;
        MaterialOptions mo;
        mo.diffuseOnly = true;  // one lobe: the BSDF sample is a pure 2D integrand
        return testing::render(scene, env, camera, s, mo);
    }
};

// L(theta) = 0.2 + 0.8 cos(theta) above the horizon (theta from +Y), 0.2 below: smooth over
// the hemisphere the ground sees, so a stratified estimator can beat 1/sqrt(n).
Environment skyGradient() {
    const int w = 16, h = 256;
    std::vector<float> rgb(static_cast<std::size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y) {
        const float c = std::cos(3.14159265f * (static_cast<float>(y) + 0.5f) / h);
        const float v = 0.2f + 0.8f * std::max(c, 0.0f);
        for (int x = 0; x < w; ++x) {
            for (int k = 0; k < 3; ++k)
                rgb[(static_cast<std::size_t>(y) * w + x) * 3 + k] = v;
        }
    }
    return Environment(std::move(rgb), w, h);
}

// The radiance a Lambert plane facing +Y reflects under `env`: (albedo / pi) times the
// cosine-weighted integral of env.eval over the upper hemisphere, by a fine midpoint rule in
// theta (the map varies with theta only).
double closedFormRadiance(const Environment& env) {
    const int n = 200000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        const double theta = (i + 0.5) / n * (3.14159265358979 / 2.0);
        const glm::vec3 d(static_cast<float>(std::sin(theta)), static_cast<float>(std::cos(theta)),
                          0.0f);
        sum += env.eval(d).r * std::cos(theta) * std::sin(theta);
    }
    const double integral = 2.0 * 3.14159265358979 * sum * (3.14159265358979 / 2.0) / n;
    return kAlbedo / 3.14159265358979 * integral;
}

double rmseAgainst(const testing::TestRender& img, double expected) {
    double sum = 0.0;
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            const double d = img.at(x, y, kR) - expected;
            sum += d * d;
        }
    }
    return std::sqrt(sum / (kSize * kSize));
}

// Least-squares slope of log(error) against log(spp).
double convergenceSlope(const GroundScene& g, const Environment& env, SamplerKind kind,
                        double expected, std::vector<double>& errors) {
    const int spps[] = {16, 64, 256, 1024};
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int spp : spps) {
        const double e = rmseAgainst(g.render(env, spp, kind, 7), expected);
        errors.push_back(e);
        const double x = std::log(spp), y = std::log(e);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    const double n = 4.0;
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(RenderConvergence, ConstantEnvironmentAddsNoVarianceToBsdfSampling) {
    // Under a constant environment every cosine-sampled ray from the plane sees the same
    // radiance: BSDF sampling alone is exact per sample, and so is every pixel. Light samples
    // of the environment (with MIS) would scatter the pixels around the mean.
    const GroundScene g;
    const Environment env = Environment::uniform(glm::vec3(1.0f));
    ASSERT_TRUE(env.constant());
    const testing::TestRender a = g.render(env, 4, SamplerKind::Independent, 1);
    const testing::TestRender b = g.render(env, 4, SamplerKind::Independent, 2);
    double worst = 0.0;
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            worst = std::max(worst, static_cast<double>(std::abs(a.at(x, y, kR) - kAlbedo)));
            worst = std::max(worst, static_cast<double>(std::abs(a.at(x, y, kR) - b.at(x, y, kR))));
        }
    }
    std::printf("[ convergence ] constant environment, 4 spp: worst pixel error %.2e\n", worst);
    EXPECT_LT(worst, 1e-5);
    // A varying environment is light-sampled (it is not constant) and its pixels do scatter.
    EXPECT_FALSE(skyGradient().constant());
}

TEST(RenderConvergence, SobolErrorFallsFasterThanOneOverSqrtN) {
    const GroundScene g;
    const Environment env = skyGradient();
    const double expected = closedFormRadiance(env);
    std::vector<double> sobolErrors, independentErrors;
    const double sobol = convergenceSlope(g, env, SamplerKind::Sobol, expected, sobolErrors);
    const double independent =
        convergenceSlope(g, env, SamplerKind::Independent, expected, independentErrors);
    std::printf("[ convergence ] expected radiance %.6f; RMSE at 16/64/256/1024 spp\n", expected);
    std::printf("[ convergence ] sobol       %.2e %.2e %.2e %.2e  slope %.3f\n", sobolErrors[0],
                sobolErrors[1], sobolErrors[2], sobolErrors[3], sobol);
    std::printf("[ convergence ] independent %.2e %.2e %.2e %.2e  slope %.3f\n",
                independentErrors[0], independentErrors[1], independentErrors[2],
                independentErrors[3], independent);
    // Monte Carlo's 1/sqrt(n) is a slope of -0.5; stratified 2D integrands with
    // discontinuities (the light sample's table) converge like n^-0.75 or better.
    EXPECT_LT(sobol, -0.65);
    EXPECT_GT(independent, -0.6);  // the criterion separates the two
    EXPECT_LT(sobolErrors.back(), 0.5 * independentErrors.back());
}

}  // namespace
}  // namespace gabortrace
