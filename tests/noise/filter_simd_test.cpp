// The SIMD filtered evaluator (round supports within 9 x 9 cells: one gather of the support's
// disc; others: the cells the ellipse meets, from a box of up to 9 x 9 cells culled in lanes,
// or row by row beyond) against the scalar walk: same kernels kept, same sum to float rounding,
// over round, long and rank-1 footprints, in every mode, with both cut sets, on every Highway
// target compiled in (another machine will run another one).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <hwy/targets.h>
#include <glm/glm.hpp>

#include "filter_test_util.h"
#include "gabor/filter.h"
#include "gabor/statistics.h"

namespace gabor {
namespace {

// One target's check; `target` names it in the messages.
void expectMatchesTheScalarWalk(const char* target) {
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (NoiseType mode : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        const GaborParams p = test::filterTestParams(mode);
        const GaborNoise noise(p);
        const double r = noise.radius(), sigma = std::sqrt(analyticVariance(p));
        double sum2 = 0.0, maxDiff = 0.0;
        int n = 0, keptDiffers = 0, walked = 0, gathered = 0, ellipse = 0;
        for (int trial = 0; trial < 60; ++trial) {
            const double s1 = r * std::pow(10.0, -2.0 + 2.7 * unit(rng));
            const double s2 = trial % 4 == 0 ? 0.0 : s1 * std::pow(10.0, -2.0 * unit(rng));
            const double th = 6.283 * unit(rng);
            const glm::dmat2 J =
                glm::dmat2(std::cos(th), std::sin(th), -std::sin(th), std::cos(th)) *
                glm::dmat2(s1, 0.0, 0.0, s2);
            const FilterOptions options = trial % 3 ? FilterOptions{} : test::untruncatedOptions();
            const FootprintFilter fp(noise, J, options);
            for (int i = 0; i < 20; ++i) {
                const glm::vec2 x(4000.0 * unit(rng) - 2000.0, 4000.0 * unit(rng) - 2000.0);
                FilterStats fast, slow;
                const double a = evaluateFiltered(noise, x, fp, &fast);
                const double b = evaluateFilteredScalar(noise, x, fp, &slow);
                ASSERT_TRUE(std::isfinite(a));
                // Without statistics the SIMD path takes its uncounted loops: the same sum.
                EXPECT_EQ(evaluateFiltered(noise, x, fp), a) << target << " " << toString(mode);
                keptDiffers += fast.kernels != slow.kernels;
                walked +=
                    fast.cells > 81;  // more cells than a 9 x 9 box holds: the row-by-row path
                gathered += fast.route == FilterStats::Route::DiscGather;
                ellipse += fast.route == FilterStats::Route::EllipseWalk;
                EXPECT_EQ(slow.route, fp.mode() == FootprintFilter::Mode::Filtered
                                          ? FilterStats::Route::ScalarWalk
                                          : FilterStats::Route::None);
                sum2 += (a - b) * (a - b);
                maxDiff = std::max(maxDiff, std::abs(a - b));
                ++n;
            }
        }
        // A kernel on the edge of the amplitude cut can flip between the two (their F differ
        // by a rounding of cos and sin); it weighs at most minAmplitude K there.
        EXPECT_LE(keptDiffers, n / 100) << target << " " << toString(mode);
        EXPECT_GT(walked, 0) << target << " "
                             << toString(mode);  // both SIMD routes, and the row-by-row walk
        EXPECT_GT(gathered, n / 10) << target << " " << toString(mode);
        EXPECT_GT(ellipse, n / 10) << target << " " << toString(mode);
        EXPECT_LT(walked, n / 2) << target << " " << toString(mode);
        EXPECT_LT(std::sqrt(sum2 / n), 1e-4 * sigma) << target << " " << toString(mode);
        EXPECT_LT(maxDiff, 0.011 * p.K) << target << " " << toString(mode);
    }
}

TEST(FilterSimd, MatchesTheScalarWalk) {
    const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
    ASSERT_FALSE(targets.empty());
    for (std::int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        expectMatchesTheScalarWalk(hwy::TargetName(target));
    }
    hwy::SetSupportedTargetsForTest(0);
}

}  // namespace
}  // namespace gabor
