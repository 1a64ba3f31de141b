// The support of filtered evaluation: the row-by-row cell walk finds every kernel its cuts keep;
// the default cuts stay within a stated distance of the untruncated closed form; the early exit
// drops only what its bound says; and the kernels evaluated stay near the unfiltered count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <glm/glm.hpp>

#include "filter_test_util.h"
#include "gabor/filter.h"
#include "gabor/statistics.h"

namespace gabor {
namespace {

constexpr NoiseType kModes[] = {NoiseType::Anisotropic, NoiseType::Isotropic,
                                NoiseType::BandLimited};

glm::dmat2 jacobian(double s1, double s2, double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    return glm::dmat2(c, s, -s, c) * glm::dmat2(s1, 0.0, 0.0, s2);
}

// The same per-kernel sum as the evaluator, over a square of cells far larger than the support.
double bruteForce(const GaborNoise& noise, glm::vec2 x, const FootprintFilter& fp, int& kept) {
    const auto& c = fp.coefficients();
    const float r = noise.radius();
    const glm::vec2 xc = x / r, base = glm::floor(xc), frac = xc - base;
    const glm::ivec2 cell(base);
    const glm::dvec2 h = fp.supportHalfExtent();
    const int reach = static_cast<int>(std::ceil(std::max(h.x, h.y) / r)) + 3;
    CellImpulses imp;
    double sum = 0.0;
    for (int dj = -reach; dj <= reach; ++dj) {
        for (int di = -reach; di <= reach; ++di) {
            noise.cellImpulses(cell + glm::ivec2(di, dj), imp);
            for (int i = 0; i < imp.count; ++i) {
                const float dx = (frac.x - di - imp.u[i]) * r, dy = (frac.y - dj - imp.v[i]) * r;
                const float u = c.qxx * dx * dx + 2.0f * c.qxy * dx * dy + c.qyy * dy * dy;
                const float fx = imp.fx[i], fy = imp.fy[i];
                const float t = u + c.mxx * fx * fx + 2.0f * c.mxy * fx * fy + c.myy * fy * fy;
                if (u >= c.cutRelative || t >= c.cutAbsolute) continue;
                ++kept;
                const float phase = (c.gxx * fx + c.gxy * fy) * dx + (c.gxy * fx + c.gyy * fy) * dy;
                sum += imp.weight[i] * std::exp(-double(t)) * std::cos(double(phase));
            }
        }
    }
    return c.amplitude * sum;
}

TEST(FilterSupport, CellWalkFindsEveryKeptKernel) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int compared = 0;
    for (NoiseType mode : kModes) {
        const GaborNoise noise(test::filterTestParams(mode));
        const double r = noise.radius();
        for (int trial = 0; trial < 12; ++trial) {
            // Round, long and thin (up to 300:1), at every angle, with both cut sets.
            const double s1 = r * std::pow(10.0, -1.5 + 2.0 * unit(rng));
            const double s2 = s1 * (trial % 3 == 0 ? 1.0 : std::pow(10.0, -2.5 * unit(rng)));
            const glm::dmat2 J = jacobian(s1, s2, 6.283 * unit(rng));
            const FilterOptions options = trial % 2 ? FilterOptions{} : test::untruncatedOptions();
            const FootprintFilter fp(noise, J, options);
            if (fp.mode() != FootprintFilter::Mode::Filtered) continue;
            for (int p = 0; p < 5; ++p) {
                const glm::vec2 x(4000.0 * unit(rng) - 2000.0, 4000.0 * unit(rng) - 2000.0);
                FilterStats stats;
                const double walked = evaluateFilteredScalar(noise, x, fp, &stats);
                int kept = 0;
                const double brute = bruteForce(noise, x, fp, kept);
                EXPECT_EQ(stats.kernels, kept) << toString(mode) << " trial " << trial;
                EXPECT_NEAR(walked, brute, 1e-5 * std::sqrt(kept + 1.0) * noise.params().K);
                ++compared;
            }
        }
    }
    EXPECT_GE(compared, 100);  // most footprints drawn are filtered, not answered by the mean
}

// The default cuts against the untruncated closed form. The unfiltered noise itself sits about
// 0.05 sigma from its untruncated model (the kernel's energy beyond r is 0.25% of it); the
// filtered evaluation is held to the same order: RMS below 0.06 sigma at every footprint.
TEST(FilterSupport, DefaultCutsStayWithinTheStatedBound) {
    std::mt19937 rng(10);
    std::uniform_real_distribution<double> unit(-2000.0, 2000.0);
    for (NoiseType mode : kModes) {
        const GaborParams p = test::filterTestParams(mode);
        const GaborNoise noise(p);
        const double r = noise.radius(), sigma = std::sqrt(analyticVariance(p));
        for (double s : {0.01, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5}) {
            // sigma_p J has singular values s r and s r / 4.
            const glm::dmat2 J = jacobian(2.0 * s * r, 0.5 * s * r, 0.3);
            const FootprintFilter fast(noise, J), exact(noise, J, test::untruncatedOptions());
            double sum2 = 0.0;
            const int n = 100;
            for (int i = 0; i < n; ++i) {
                const glm::vec2 x(unit(rng), unit(rng));
                const double d =
                    evaluateFiltered(noise, x, fast) - evaluateFiltered(noise, x, exact);
                sum2 += d * d;
            }
            EXPECT_LT(std::sqrt(sum2 / n), 0.06 * sigma) << toString(mode) << " s = " << s << " r";
        }
    }
}

// Where the early exit returns the mean, what it leaves out is the filtered noise itself; its
// standard deviation is below maxRelativeDeviation() sigma, which for band-pass noise is a
// percent or two at the exit, and at worst sqrt(2 minAmplitude) (kernels with F = 0).
TEST(FilterSupport, EarlyExitLeavesOutOnlyWhatItsBoundAllows) {
    GaborParams dc = test::filterTestParams(NoiseType::Isotropic);
    dc.F0 = 0.0;  // the worst case: Gaussian blobs, which filtering only spreads
    for (const GaborParams& p : {test::filterTestParams(NoiseType::Anisotropic),
                                 test::filterTestParams(NoiseType::BandLimited), dc}) {
        const GaborNoise noise(p);
        const double r = noise.radius();
        const FilterOptions options;
        bool exited = false;
        for (double s = 0.05; s < 300.0; s *= 1.2) {
            for (double stretch : {1.0, 0.1, 0.0}) {
                const glm::dmat2 J = jacobian(2.0 * s * r, 2.0 * s * stretch * r, 1.0);
                const FootprintFilter fp(noise, J, options);
                if (fp.mode() != FootprintFilter::Mode::Mean) continue;
                exited = true;
                const double relative =
                    std::sqrt(analyticFilteredVariance(p, J) / analyticVariance(p));
                EXPECT_LE(relative, fp.maxRelativeDeviation()) << "s = " << s;
                EXPECT_LE(fp.maxRelativeDeviation(), std::sqrt(2.0 * options.minAmplitude) + 1e-12);
                if (p.F0 > 0.0 && p.type != NoiseType::BandLimited) {
                    EXPECT_LT(relative, 0.02) << toString(p.type) << " s = " << s;
                }
            }
        }
        EXPECT_TRUE(exited) << toString(p.type);
    }
}

// A cost proxy that cannot drift silently: for band-pass noise the kernels evaluated per point
// stay within 1.35 times the unfiltered count at every footprint, and fall to 0 beyond about
// 0.7 r, where the early exit takes over.
TEST(FilterSupport, KernelsEvaluatedStayNearTheUnfilteredCount) {
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> unit(-2000.0, 2000.0);
    for (NoiseType mode : {NoiseType::Anisotropic, NoiseType::Isotropic}) {
        const GaborNoise noise(test::filterTestParams(mode));
        const double r = noise.radius();
        auto meanKernels = [&](double s) {
            const FootprintFilter fp(noise, jacobian(2.0 * s * r, 2.0 * s * r, 0.0));
            double total = 0.0;
            const int n = 400;
            for (int i = 0; i < n; ++i) {
                FilterStats stats;
                evaluateFiltered(noise, glm::vec2(unit(rng), unit(rng)), fp, &stats);
                total += stats.kernels;
            }
            return total / n;
        };
        const double unfiltered = meanKernels(1e-6);
        EXPECT_NEAR(unfiltered, noise.params().impulsesPerKernel, 6.0);
        for (double s : {0.03, 0.1, 0.2, 0.3, 0.4, 0.5}) {
            EXPECT_LT(meanKernels(s), 1.35 * unfiltered) << toString(mode) << " s = " << s;
        }
        for (double s : {0.8, 2.0, 10.0, 100.0}) EXPECT_EQ(meanKernels(s), 0.0) << s;
    }
}

}  // namespace
}  // namespace gabor
