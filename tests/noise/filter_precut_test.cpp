// The SIMD path's pre-cuts drop nothing the exact cuts keep: cells culled by the exact minimum of
// x^T Q x over each cell, impulses cut while drawn (by u, and for isotropic and band-limited
// noise by a lower bound of their amplitude exponent), chunked walks over wide supports. Held
// against the scalar walk, which visits every cell the support's row extents meet and cuts each
// impulse exactly; and the cells drawn against a brute-force count of those the ellipse meets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <glm/glm.hpp>

#include "filter_test_util.h"
#include "gabor/filter.h"
#include "gabor/statistics.h"

namespace gabor {
namespace {

glm::dmat2 jacobian(double s1, double s2, double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    return glm::dmat2(c, s, -s, c) * glm::dmat2(s1, 0.0, 0.0, s2);
}

// Compares the two paths over `points` random points of footprint J; returns the number of
// points whose kept-kernel counts differ. A kernel on the very edge of the amplitude cut may
// flip between them (their F differ by a rounding of cos and sin), so a count may differ by
// one; anything more, or a sum off by more than one such kernel, is a kernel lost.
int comparePaths(const GaborNoise& noise, const glm::dmat2& J, const FilterOptions& options,
                 int points, std::mt19937& rng, int* kernels = nullptr) {
    std::uniform_real_distribution<double> unit(-3000.0, 3000.0);
    const FootprintFilter fp(noise, J, options);
    if (fp.mode() != FootprintFilter::Mode::Filtered) return 0;
    const double sigma = std::sqrt(analyticVariance(noise.params()));
    int differ = 0;
    for (int i = 0; i < points; ++i) {
        const glm::vec2 x(unit(rng), unit(rng));
        FilterStats fast, slow;
        const double a = evaluateFiltered(noise, x, fp, &fast);
        const double b = evaluateFilteredScalar(noise, x, fp, &slow);
        EXPECT_LE(std::abs(fast.kernels - slow.kernels), 1)
            << toString(noise.params().type) << " at " << x.x << ", " << x.y;
        EXPECT_LT(std::abs(a - b), options.minAmplitude * 1.1 * noise.params().K + 1e-4 * sigma);
        differ += fast.kernels != slow.kernels;
        if (kernels) *kernels += slow.kernels;
    }
    return differ;
}

// Long footprints (stripes along them survive), band-limited frequencies and the sizes where
// the amplitude cut takes most kernels: the regimes where the exponent bound is used.
TEST(FilterPreCut, DropsNoKernelTheExactCutsKeep) {
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (NoiseType mode : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        const GaborNoise noise(test::filterTestParams(mode));
        const double r = noise.radius();
        int differ = 0, points = 0, kernels = 0;
        for (double s : {0.2, 0.5, 1.0, 2.0, 3.0, 5.0}) {
            for (double aspect : {1.0, 0.1, 0.03}) {
                const glm::dmat2 J = jacobian(2.0 * s * r, 2.0 * s * r * aspect, 6.283 * unit(rng));
                differ += comparePaths(noise, J, FilterOptions{}, 25, rng, &kernels);
                points += 25;
            }
        }
        EXPECT_LE(differ, points / 50) << toString(mode);
        EXPECT_GT(kernels, 10 * points) << toString(mode);  // the footprints were not all empty
    }
}

// Supports far wider than a 9 x 9 box of cells (the row-by-row path), more candidate cells
// than one chunk holds (256) and more kept impulses than one flush of the buffer (4096).
TEST(FilterPreCut, WideSupportsAreWalkedInChunks) {
    std::mt19937 rng(42);
    for (NoiseType mode : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        const GaborNoise noise(test::filterTestParams(mode));
        const double r = noise.radius();
        FilterOptions wide;
        wide.relativeCut = 1e-6;
        wide.minAmplitude = 1e-6;
        const glm::dmat2 J = jacobian(8.0 * r, 5.0 * r, 0.4);
        const FootprintFilter fp(noise, J, wide);
        ASSERT_EQ(fp.mode(), FootprintFilter::Mode::Filtered);
        FilterStats stats;
        evaluateFiltered(noise, glm::vec2(123.0f, -45.0f), fp, &stats);
        EXPECT_GT(stats.cells, 256) << toString(mode);
        EXPECT_GT(stats.kernels, 4096) << toString(mode);
        EXPECT_LE(comparePaths(noise, J, wide, 4, rng), 1) << toString(mode);
    }
}

// The cells drawn are those the support ellipse meets, not its bounding box or disc: the
// count matches a brute-force test of every cell of the box against the ellipse (in double,
// by the minimum of the form over the cell's edges), up to the cells within float rounding of
// its boundary. (Round supports within a 9 x 9 box take the gather path, whose cells are those
// of the support's disc: the same for a round ellipse.)
TEST(FilterPreCut, DrawsOnlyCellsTheEllipseMeets) {
    const GaborNoise noise(test::filterTestParams(NoiseType::Anisotropic));
    const double r = noise.radius();
    std::mt19937 rng(43);
    std::uniform_real_distribution<double> unit(-3000.0, 3000.0);
    int compared = 0;
    for (double aspect : {0.05, 0.02}) {
        // Long supports (axis ratio below 0.7), their long axis along the stripes (w0 = 0.5).
        const glm::dmat2 J = jacobian(1.2 * r, 1.2 * r * aspect, 0.5 + 1.5708);
        const FootprintFilter fp(noise, J);
        ASSERT_EQ(fp.mode(), FootprintFilter::Mode::Filtered);
        ASSERT_LT(fp.supportAxisRatio2(), 0.5);
        const auto& c = fp.coefficients();
        const double limit = std::min<double>(c.cutRelative, c.cutAbsolute - c.exponent);
        // pi Q from the coefficients (as float, then exact in double).
        const double qxx = c.qxx, qxy = c.qxy, qyy = c.qyy;
        auto form = [&](double x, double y) {
            return qxx * x * x + 2.0 * qxy * x * y + qyy * y * y;
        };
        for (int i = 0; i < 30; ++i) {
            const glm::vec2 x(unit(rng), unit(rng));
            const glm::dvec2 frac = glm::dvec2(x) / r - glm::floor(glm::dvec2(x) / r);
            int meets = 0;
            for (int dj = -16; dj <= 16; ++dj) {
                for (int di = -16; di <= 16; ++di) {
                    // d = x - impulse over the cell spans [(frac - d - 1) r, (frac - d) r].
                    const double x0 = (frac.x - di - 1.0) * r, x1 = (frac.x - di) * r;
                    const double y0 = (frac.y - dj - 1.0) * r, y1 = (frac.y - dj) * r;
                    double m = 0.0;
                    if (!(x0 <= 0.0 && x1 >= 0.0 && y0 <= 0.0 && y1 >= 0.0)) {
                        m = std::min({form(x0, std::clamp(-qxy * x0 / qyy, y0, y1)),
                                      form(x1, std::clamp(-qxy * x1 / qyy, y0, y1)),
                                      form(std::clamp(-qxy * y0 / qxx, x0, x1), y0),
                                      form(std::clamp(-qxy * y1 / qxx, x0, x1), y1)});
                    }
                    meets += m < limit;
                }
            }
            FilterStats stats;
            evaluateFiltered(noise, x, fp, &stats);
            ++compared;
            EXPECT_GE(stats.cells, meets) << "aspect " << aspect;
            EXPECT_LE(stats.cells, meets + 2) << "aspect " << aspect;
        }
    }
    EXPECT_EQ(compared, 60);
}

}  // namespace
}  // namespace gabor
