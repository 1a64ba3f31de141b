// Closed-form statistics of filtered noise: the filtered variance against its limits and
// against the integral of the filtered spectrum, computed independently by quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <glm/glm.hpp>

#include "filter_test_util.h"
#include "gabor/filter.h"
#include "gabor/statistics.h"

namespace gabor {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr NoiseType kModes[] = {NoiseType::Anisotropic, NoiseType::Isotropic,
                                NoiseType::BandLimited};

struct Axes {
    double s1, s2, theta;  // singular values of J and the direction of the first
};

glm::dmat2 jacobian(double s1, double s2, double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    return glm::dmat2(c, s, -s, c) * glm::dmat2(s1, 0.0, 0.0, s2);
}

TEST(FilterStatistics, ZeroFootprintGivesTheUnfilteredVarianceAndSpectrum) {
    for (NoiseType mode : kModes) {
        const GaborParams p = test::filterTestParams(mode);
        EXPECT_NEAR(analyticFilteredVariance(p, glm::dmat2(0.0)) / analyticVariance(p), 1.0, 1e-9)
            << toString(mode);
        const glm::dvec2 f(0.05, -0.02);
        EXPECT_DOUBLE_EQ(filteredSpectrum(p, f, glm::dmat2(0.0)), analyticSpectrum(p, f));
    }
}

TEST(FilterStatistics, IsotropicFootprintMatchesTheScalarFilteredKernel) {
    // Sigma_f = s^2 I: the kernel stays isotropic with a' = a / sqrt(D), F0' = F0 / D and
    // K' = K/D exp(-2 pi^2 s^2 F0^2 / D), so the variance is the unfiltered formula in a', F0', K'.
    GaborParams p = test::filterTestParams(NoiseType::Anisotropic);
    const double s = 9.0, sigmaP = 0.5;
    const glm::dmat2 J(s / sigmaP);
    const double a2 = p.a * p.a, D = 1.0 + 2.0 * kPi * a2 * s * s;
    const double a2f = a2 / D, F0f = p.F0 / D;
    const double Kf = p.K / D * std::exp(-2.0 * kPi * kPi * s * s * p.F0 * p.F0 / D);
    const double expected = impulseDensity(p) / 3.0 * Kf * Kf / (4.0 * a2f) *
                            (1.0 + std::exp(-2.0 * kPi * F0f * F0f / a2f));
    EXPECT_NEAR(analyticFilteredVariance(p, J, sigmaP) / expected, 1.0, 1e-12);
    // Isotropic noise with an isotropic footprint has the same variance (K' does not depend on w0).
    p.type = NoiseType::Isotropic;
    EXPECT_NEAR(analyticFilteredVariance(p, J, sigmaP) / expected, 1.0, 1e-12);
}

// Parseval: the variance is the integral of the power spectrum. The filtered spectrum is the
// unfiltered S(f) times the Gaussian's |G(f)|^2; integrating it on a fine frequency grid checks
// the filtered variance's closed form (and its average over orientations) independently.
TEST(FilterStatistics, VarianceIsTheIntegralOfTheFilteredSpectrum) {
    for (NoiseType mode : kModes) {
        const GaborParams p = test::filterTestParams(mode);
        const double r = kernelRadius(p.a);
        const double sigmaP = 0.5;
        for (const Axes& fp : {Axes{0.6 * r, 0.1 * r, 0.8}, Axes{2.0 * r, 0.0, -0.4},
                               Axes{0.2 * r, 0.2 * r, 0.0}}) {
            const glm::dmat2 J = jacobian(fp.s1, fp.s2, fp.theta);
            // Midpoint rule in the footprint's principal axes (the spectrum is smooth and decays
            // fast, so 48 nodes per axis are exact to 1e-12 here): along each axis,
            // out to 8 standard deviations of |G_filter|^2 or to where S(f) has died (0.35).
            const glm::dvec2 e1(std::cos(fp.theta), std::sin(fp.theta));
            const glm::dvec2 e2(-e1.y, e1.x);
            auto reach = [&](double s) {
                return s > 0.0 ? std::min(0.35, 8.0 / (2.0 * kPi * std::sqrt(2.0) * sigmaP * s))
                               : 0.35;
            };
            const double R1 = reach(fp.s1), R2 = reach(fp.s2);
            const int n = 48;
            const double h1 = 2.0 * R1 / n, h2 = 2.0 * R2 / n;
            double sum = 0.0;
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i) {
                    const glm::dvec2 f = (-R1 + (i + 0.5) * h1) * e1 + (-R2 + (j + 0.5) * h2) * e2;
                    sum += filteredSpectrum(p, f, J, sigmaP);
                }
            }
            const double integral = sum * h1 * h2;
            const double ratio = integral / analyticFilteredVariance(p, J, sigmaP);
            EXPECT_NEAR(ratio, 1.0, 1e-6) << toString(mode);
        }
    }
}

}  // namespace
}  // namespace gabor
