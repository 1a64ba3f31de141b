// Filtered Gabor noise: its limits (J = 0, degenerate and non-finite J, huge footprints), a
// Monte Carlo average of the unfiltered noise over the footprint, and its variance.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include "filter_test_util.h"
#include "gabor/filter.h"
#include "gabor/statistics.h"

namespace gabor {
namespace {

using test::filterTestParams;

constexpr NoiseType kModes[] = {NoiseType::Anisotropic, NoiseType::Isotropic,
                                NoiseType::BandLimited};

// A footprint with singular values s1, s2 (noise units per pixel) rotated by theta.
glm::dmat2 jacobian(double s1, double s2, double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    return glm::dmat2(c, s, -s, c) * glm::dmat2(s1, 0.0, 0.0, s2);
}

TEST(FilteredNoise, ZeroJacobianIsExactlyTheUnfilteredNoise) {
    for (NoiseType mode : kModes) {
        const GaborNoise noise(filterTestParams(mode));
        std::mt19937 rng(5);
        std::uniform_real_distribution<float> unit(-500.0f, 500.0f);
        for (int i = 0; i < 300; ++i) {
            const glm::vec2 x(unit(rng), unit(rng));
            ASSERT_EQ(evaluateFiltered(noise, x, glm::mat2(0.0f)), noise.evaluate(x));
            // sigma_p = 0 is no filter either, whatever J is.
            ASSERT_EQ(evaluateFiltered(noise, x, glm::mat2(3.0f), 0.0f), noise.evaluate(x));
        }
    }
}

TEST(FilteredNoise, TinyFootprintTendsToTheUnfilteredNoise) {
    for (NoiseType mode : kModes) {
        const GaborParams p = filterTestParams(mode);
        const GaborNoise noise(p);
        const double sigma = std::sqrt(analyticVariance(p));
        std::mt19937 rng(6);
        std::uniform_real_distribution<float> unit(-500.0f, 500.0f);
        double maxError = 0.0;
        for (int i = 0; i < 300; ++i) {
            const glm::vec2 x(unit(rng), unit(rng));
            const glm::mat2 J(glm::dmat2(jacobian(1e-4, 3e-5, 0.3 * i)));
            FilterStats stats;
            const FootprintFilter fp(noise, glm::dmat2(J));
            const float v = evaluateFiltered(noise, x, fp, &stats);
            ASSERT_EQ(stats.mode, FootprintFilter::Mode::Filtered);
            maxError = std::max(maxError, std::abs(double(v) - noise.evaluateScalar(x)));
        }
        EXPECT_LT(maxError, 1e-4 * sigma) << toString(mode);
    }
}

TEST(FilteredNoise, NonFiniteInputGivesTheMean) {
    const GaborNoise noise(filterTestParams(NoiseType::Isotropic));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const glm::vec2 x(12.5f, -3.0f);
    // 1e30 is finite: a footprint that large is answered by the mean too, and a point that far
    // out has no fractional cell position left in float.
    for (float bad : {nan, inf, -inf, 1e30f}) {
        for (int entry = 0; entry < 4; ++entry) {
            glm::mat2 J(0.7f, 0.1f, -0.2f, 0.9f);
            J[entry / 2][entry % 2] = bad;
            const float v = evaluateFiltered(noise, x, J);
            EXPECT_EQ(v, 0.0f) << "J entry " << entry << " = " << bad;
            EXPECT_EQ(FootprintFilter(noise, glm::dmat2(J)).mode(), FootprintFilter::Mode::Mean);
        }
        EXPECT_EQ(evaluateFiltered(noise, glm::vec2(bad, 1.0f), glm::mat2(0.5f)), 0.0f);
    }
    EXPECT_EQ(analyticFilteredVariance(noise.params(), glm::dmat2(nan)), 0.0);
    EXPECT_FALSE(std::isnan(filteredSpectrum(noise.params(), glm::dvec2(0.1), glm::dmat2(inf))));
}

TEST(FilteredNoise, RankOneFootprintIsFiniteAndContinuous) {
    const GaborNoise noise(filterTestParams(NoiseType::Anisotropic));
    const double r = noise.radius();
    const glm::dvec2 v(0.8 * r, 0.6 * r);
    const glm::dmat2 rankOne(v, 0.5 * v);  // parallel columns: a line-shaped footprint
    const glm::dmat2 nearly(v, 0.5 * v + glm::dvec2(-1e-6, 1e-6));
    for (int i = 0; i < 50; ++i) {
        const glm::vec2 x(37.0f * i, -11.0f * i);
        const float a = evaluateFiltered(noise, x, glm::mat2(rankOne));
        const float b = evaluateFiltered(noise, x, glm::mat2(nearly));
        ASSERT_TRUE(std::isfinite(a));
        EXPECT_NEAR(a, b, 1e-5);
    }
    EXPECT_GT(analyticFilteredVariance(noise.params(), rankOne), 0.0);
}

TEST(FilteredNoise, HugeFootprintReturnsTheMeanWithoutVisitingCells) {
    for (NoiseType mode : kModes) {
        const GaborParams p = filterTestParams(mode);
        const GaborNoise noise(p);
        const double r = noise.radius();
        for (const glm::dmat2& J : {jacobian(100.0 * r, 100.0 * r, 0.0),
                                    jacobian(200.0 * r, 30.0 * r, 0.7)}) {
            const FootprintFilter fp(noise, J);
            ASSERT_EQ(fp.mode(), FootprintFilter::Mode::Mean) << toString(mode);
            // What returning the mean leaves out: the filtered noise's deviation, bounded.
            EXPECT_LT(fp.maxRelativeDeviation(), 0.01);
            EXPECT_LE(std::sqrt(analyticFilteredVariance(p, J) / analyticVariance(p)),
                      fp.maxRelativeDeviation());
            FilterStats stats;
            for (int i = 0; i < 20; ++i) {
                const float v = evaluateFiltered(noise, glm::vec2(91.0f * i, 7.0f * i), fp, &stats);
                EXPECT_EQ(v, 0.0f);
                EXPECT_EQ(stats.cells, 0);
                EXPECT_EQ(stats.impulses, 0);
            }
        }
    }
}

// The closed form filters the untruncated kernel, so the reference is the unfiltered noise of
// the same impulses without the 5% cut (the cut's own effect is measured in
// filter_support_test). 10^4 Gaussian samples of the footprint per point; the test asserts
// agreement within 4 standard errors of that average.
TEST(FilteredNoise, MatchesMonteCarloAverageOverTheFootprint) {
    std::mt19937 rng(2024);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int cases = 0;
    for (NoiseType mode : kModes) {
        const GaborParams p = filterTestParams(mode);
        const GaborNoise noise(p);
        const double r = noise.radius();
        const FilterOptions options = test::untruncatedOptions();
        for (int trial = 0; trial < 3; ++trial) {
            // Footprints from 0.05 r to 1 r, stretched up to 20:1, the last one rank 1.
            const double s1 = r * (0.1 + 1.9 * unit(rng));
            const double s2 = trial == 2 ? 0.0 : s1 * (0.05 + 0.95 * unit(rng));
            const glm::dmat2 J = jacobian(s1, s2, 6.283 * unit(rng));
            const glm::dvec2 x(2000.0 * unit(rng) - 1000.0, 2000.0 * unit(rng) - 1000.0);
            // Samples reach about 4.5 sigma_p |J| (the largest of 10^4 normal pairs); 6 is ample.
            const test::UntruncatedNoise reference(noise, x, 6.0 * options.sigmaPixels * s1);
            const int n = 10000;
            double sum = 0.0, sum2 = 0.0;
            for (int i = 0; i < n; ++i) {
                const glm::dvec2 t(normal(rng), normal(rng));
                const glm::dvec2 y = x + options.sigmaPixels * (J * t);
                const double v = reference(y);
                sum += v;
                sum2 += v * v;
            }
            const double mean = sum / n;
            const double se = std::sqrt((sum2 / n - mean * mean) / (n - 1));
            const double filtered = evaluateFiltered(noise, glm::vec2(x), glm::mat2(J), options);
            EXPECT_LE(std::abs(filtered - mean), 4.0 * se)
                << toString(mode) << " trial " << trial << ": filtered " << filtered << ", MC "
                << mean << " +- " << se;
            ++cases;
        }
    }
    EXPECT_EQ(cases, 9);
}

// Variance over many points, far enough apart to be nearly independent, against the closed form.
TEST(FilteredNoise, VarianceMatchesTheAnalyticFilteredVariance) {
    for (NoiseType mode : kModes) {
        const GaborParams p = filterTestParams(mode);
        const GaborNoise noise(p);
        const double r = noise.radius();
        const glm::dmat2 J = jacobian(0.5 * r, 0.15 * r, 0.9);
        const FootprintFilter fp(noise, J);
        ASSERT_EQ(fp.mode(), FootprintFilter::Mode::Filtered);
        const double analytic = analyticFilteredVariance(p, J);
        // The footprint must matter: the filtered variance is well below the unfiltered one.
        ASSERT_LT(analytic, 0.8 * analyticVariance(p)) << toString(mode);
        const float spacing = static_cast<float>(2.0 * glm::length(fp.supportHalfExtent()));
        const int side = 128;
        double sum = 0.0, sum2 = 0.0;
        for (int j = 0; j < side; ++j) {
            for (int i = 0; i < side; ++i) {
                const double v = evaluateFiltered(noise, spacing * glm::vec2(i, j), fp);
                sum += v;
                sum2 += v * v;
            }
        }
        const double n = side * side;
        const double measured = sum2 / n - (sum / n) * (sum / n);
        EXPECT_NEAR(measured / analytic, 1.0, 0.05) << toString(mode);
    }
}

}  // namespace
}  // namespace gabor
