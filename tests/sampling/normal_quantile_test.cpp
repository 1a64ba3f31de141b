// The standard normal quantile against erfc, and the separable Gaussian warp of the camera's
// pixel-filter samples: monotone per coordinate, so a (0,2)-sequence's 1D strata survive it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "sampling/normal_quantile.h"
#include "sampling/sampler.h"

namespace gabortrace {
namespace {

double normalCdf(double x) {
    return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

TEST(NormalQuantile, InvertsTheCdf) {
    for (double e = -15.0; e <= -0.31; e += 0.05) {
        const double p = std::pow(10.0, e);
        // Lower tail: relative accuracy in p; upper tail: in 1 - p.
        EXPECT_NEAR(normalCdf(inverseNormalCdf(p)) / p, 1.0, 1e-12) << p;
        // Symmetry, with the complement taken exactly (1 - p itself rounds).
        const double upper = 1.0 - p, lower = 1.0 - upper;
        EXPECT_NEAR(inverseNormalCdf(upper), -inverseNormalCdf(lower), 1e-12) << p;
    }
    EXPECT_NEAR(inverseNormalCdf(0.5), 0.0, 1e-15);
    EXPECT_NEAR(inverseNormalCdf(0.975), 1.959963984540054, 1e-13);
    EXPECT_TRUE(std::isinf(inverseNormalCdf(0.0)) && inverseNormalCdf(0.0) < 0.0);
    EXPECT_TRUE(std::isnan(inverseNormalCdf(1.5)));
}

TEST(NormalQuantile, FastVersionMatchesTheDoubleOne) {
    for (int e = 1; e <= 24; ++e) {
        for (int k = 1; k < 64; ++k) {
            // Points spread over [2^-e, 2^-(e-1)) and their mirror images in the upper tail.
            const float u = std::ldexp(1.0f + static_cast<float>(k) / 64.0f, -e);
            for (float v : {u, 1.0f - u}) {
                const double exact = inverseNormalCdf(v);
                EXPECT_NEAR(fastInverseNormalCdf(v), exact, 3e-7 * std::abs(exact) + 1e-6) << v;
            }
        }
    }
    EXPECT_EQ(fastInverseNormalCdf(0.5f), 0.0f);
    // Monotone through the switch between its two polynomials (w = 5, u near 0.0033).
    float previous = fastInverseNormalCdf(0.003f);
    for (float u = 0.003f; u < 0.004f; u += 1e-6f) {
        const float x = fastInverseNormalCdf(u);
        EXPECT_GE(x, previous) << u;
        previous = x;
    }
}

TEST(NormalQuantile, SeparableGaussianKeepsTheSobolStrataOfEachAxis) {
    // 16 Sobol' samples of one pixel's film dimensions: each coordinate's 16 values lie one per
    // interval [k/16, (k+1)/16), so after the warp Phi(x) and Phi(y) do too: the pixel filter
    // is stratified along each image axis (a polar Box-Muller warp breaks this: its strata are
    // in radius and angle).
    for (std::uint32_t pixel = 0; pixel < 8; ++pixel) {
        std::vector<int> xs(16, 0), ys(16, 0);
        for (std::uint32_t s = 0; s < 16; ++s) {
            PixelSampler sampler(pixel, 3, s, 11, SamplerKind::Sobol);
            sampler.setDimension(PixelSampler::kFilmDimension);
            const glm::vec2 g = squareToSeparableGaussian(sampler.next2D());
            ++xs[std::min(15, static_cast<int>(16.0 * normalCdf(g.x)))];
            ++ys[std::min(15, static_cast<int>(16.0 * normalCdf(g.y)))];
        }
        for (int k = 0; k < 16; ++k) {
            EXPECT_EQ(xs[k], 1) << "pixel " << pixel << " x stratum " << k;
            EXPECT_EQ(ys[k], 1) << "pixel " << pixel << " y stratum " << k;
        }
    }
    // Finite at the end points a sampler can return.
    EXPECT_TRUE(std::isfinite(squareToSeparableGaussian({0.0f, 0x1.fffffep-1f}).x));
    EXPECT_TRUE(std::isfinite(squareToSeparableGaussian({0.0f, 0x1.fffffep-1f}).y));
}

}  // namespace
}  // namespace gabortrace
