// Variance and mean of Gabor noise against the closed form of DESIGN.md §3, for each mode, at 64
// and 4 impulses per kernel, with the mixed (default) and the paper's seeding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <string>

#include "gabor/noise.h"
#include "gabor/statistics.h"
#include "noise_test_util.h"

namespace gabor::test {
namespace {

// Samples 0.93 r apart: neighbours are nearly uncorrelated (rho(0.93 r) = exp(-1.3) cos(...)),
// so almost every evaluation is an independent sample (gridSamplingError() gives 3000-4000
// effective samples per 64 x 64 grid against 4096 evaluations; samples 0.37 r apart give 3x
// fewer per evaluation), and 0.93 is not commensurate with the cells, so samples fall at
// every position inside a cell. A 96 x 96 grid spans 89 x 89 cells around the origin, negative
// cell indices included.
constexpr double kSpacingInRadii = 0.93;
constexpr int kSide = 96;
// Seeds k * golden-ratio step apart. With mixed seeding any seeds are independent; with the
// paper's, consecutive offsets are not (offset s + 1 gives the cells of offset s shifted one
// step along the Morton curve, see determinism_test), so offsets must land far apart.
constexpr std::uint32_t kSeedStride = 0x9e3779b1u;

struct VarianceMeasurement {
    double ratio = 0.0;          // mean over seeds of (sample variance / analyticVariance)
    double meanOverSigma = 0.0;  // mean over seeds of (sample mean / sigma)
    double ratioSd = 0.0;        // predicted standard deviation of `ratio`
    double meanSd = 0.0;         // predicted standard deviation of `meanOverSigma`
};

VarianceMeasurement measureVariance(GaborParams p, int seeds) {
    const double sigma2 = analyticVariance(p);
    const double d = kSpacingInRadii * kernelRadius(p.a);
    // Offset by a fraction of a cell so no sample sits exactly on a cell corner.
    const glm::dvec2 origin = -0.5 * kSide * d * glm::dvec2(1.0) + glm::dvec2(0.31, 0.17) * d;
    VarianceMeasurement m;
    for (int s = 0; s < seeds; ++s) {
        p.seed = 1u + static_cast<std::uint32_t>(s) * kSeedStride;
        const GaborNoise noise(p);
        const Moments mo = moments(sampleGrid(noise, origin, d, kSide, kSide));
        m.ratio += mo.variance / sigma2 / seeds;
        m.meanOverSigma += mo.mean / std::sqrt(sigma2) / seeds;
    }
    const GridSamplingError e = gridSamplingError(p, d, kSide, kSide);
    m.ratioSd = e.varianceSd() / std::sqrt(seeds);
    m.meanSd = e.meanSd() / std::sqrt(seeds);
    std::printf("  %s, %d impulses, %s seeding: variance / analytic = %.4f (sd %.4f), "
                "mean / sigma = %.4f (sd %.4f)\n",
                std::string(toString(p.type)).c_str(), p.impulsesPerKernel,
                std::string(toString(p.seeding)).c_str(), m.ratio, m.ratioSd, m.meanOverSigma,
                m.meanSd);
    return m;
}

// The truncated kernel (5% envelope cut) carries exp(-2 pi a^2 r^2) = 0.25% less energy, so the
// expected ratio is about 0.9975 rather than 1 (kernelEnergy() gives 0.99781 for the anisotropic
// and isotropic modes, whose oscillating part J0(4 pi F0 r) < 0 shifts it, and 0.99750 for the
// band-limited one).
TEST(NoiseVarianceBasis, TruncationCostsAQuarterPercent) {
    for (NoiseType type : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        const GaborParams p = modeParams(type);
        const double r = kernelRadius(p.a);
        const double whole = kernelEnergy(p, 0.0, INFINITY);
        // The helper's quadrature reproduces the closed form, which ties the two together
        // (1e-6: the midpoint rule over F0 in the band-limited case is good to ~5e-7).
        EXPECT_NEAR(impulseDensity(p) * kMeanW2 * whole / analyticVariance(p), 1.0, 1e-6);
        EXPECT_NEAR(kernelEnergy(p, 0.0, r) / whole, 0.9975, 5e-4) << toString(type);
    }
}

class NoiseVariance : public ::testing::TestWithParam<NoiseType> {};

// 64 impulses, mixed seeding, 8 seeds of 96 x 96 samples: the predicted standard deviation of the
// ratio is 0.54-0.61% (gridSamplingError), so the 3% tolerance is >= 4.5 sd beyond the 0.25%
// truncation deficit; a wrong E[w^2], impulse density or exponent sign moves the variance by far
// more than 3%. Measured: anisotropic 1.0011, isotropic 1.0001, band-limited 0.9872.
TEST_P(NoiseVariance, MatchesAnalyticAt64Impulses) {
    const GaborParams p = modeParams(GetParam());
    ASSERT_EQ(p.impulsesPerKernel, 64);
    ASSERT_EQ(p.seeding, Seeding::Mixed);
    const VarianceMeasurement m = measureVariance(p, 8);
    ASSERT_LT(4.0 * m.ratioSd, 0.03) << "grid too small for the 3% test to mean anything";
    EXPECT_NEAR(m.ratio, 1.0, 0.03) << "predicted sd " << m.ratioSd;
    // The mean's sampling error follows from the covariance alone (sum of rho over all pairs of
    // samples): 0.33-0.41% of sigma here; we allow 5 sd.
    EXPECT_LT(std::abs(m.meanOverSigma), 5.0 * m.meanSd) << "predicted sd " << m.meanSd;
}

// 4 impulses per kernel (1.27 per cell on average): the noise is far from Gaussian (excess
// kurtosis 2.0, against 0.13 at 64), and the fourth cumulant doubles the sampling variance of
// s^2 (kappa / (2 rho^2) = 1.0-1.25 at this spacing; checked against the spread over 64 seeds:
// predicted 3.3-3.6% per 64 x 64 grid, observed 3.0-3.7%). Predicted sd of the ratio over 8
// seeds of 96 x 96: 0.78-0.84%; tolerance 5% (6 sd). Measured: anisotropic 1.0127, isotropic
// 1.0064, band-limited 0.9983.
TEST_P(NoiseVariance, MatchesAnalyticAt4Impulses) {
    GaborParams p = modeParams(GetParam());
    p.impulsesPerKernel = 4;
    const VarianceMeasurement m = measureVariance(p, 8);
    ASSERT_LT(5.0 * m.ratioSd, 0.05);
    EXPECT_NEAR(m.ratio, 1.0, 0.05) << "predicted sd " << m.ratioSd;
    EXPECT_LT(std::abs(m.meanOverSigma), 5.0 * m.meanSd) << "predicted sd " << m.meanSd;
}

// The paper's seeding (Morton code + offset straight into the LCG). DESIGN.md §3 reports
// 0.968 +- 0.007 of the analytic variance over 8 seeds at 1024^2. This implementation does not
// show a bias of that size. Measured over 256 independent offsets (64 x 64 grids, 1M samples per
// mode; sd from the spread over offsets):
//                paper             mixed
//   anisotropic  0.9915 +- 0.0015  1.0002 +- 0.0016   (paper ~0.9% low: 4 sd)
//   isotropic    0.9966 +- 0.0013  0.9963 +- 0.0015   (no difference)
//   band-limited 0.9949 +- 0.0013  0.9983 +- 0.0014   (paper ~0.3% low: 1.8 sd)
// and 8 consecutive offsets on a 1024-unit isotropic image around the origin (the DESIGN's
// set-up as far as it is described) give 0.9971 (mixed: 1.0023). Consecutive paper offsets are
// near copies of one realisation (offset s + 1 is offset s moved one step along the Morton curve,
// see determinism_test), so their small spread (0.3% there, against 1.4% for mixed seeds) says
// nothing about the expected value. What we assert is what we find: with offsets drawn far apart,
// the paper seeding is within the same 3% of the formula; its anisotropic deficit is below what
// a test of this size resolves (sd 0.6%). Measured here: 0.9886, 0.9983, 0.9937.
TEST_P(NoiseVariance, PaperSeedingMatchesAnalytic) {
    GaborParams p = modeParams(GetParam());
    p.seeding = Seeding::Paper;
    const VarianceMeasurement m = measureVariance(p, 8);
    EXPECT_NEAR(m.ratio, 1.0, 0.03) << "predicted sd " << m.ratioSd;
    EXPECT_LT(std::abs(m.meanOverSigma), 5.0 * m.meanSd);
}

INSTANTIATE_TEST_SUITE_P(Modes, NoiseVariance,
                         ::testing::Values(NoiseType::Anisotropic, NoiseType::Isotropic,
                                           NoiseType::BandLimited),
                         ModeName());

}  // namespace
}  // namespace gabor::test
