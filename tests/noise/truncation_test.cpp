// Truncation: the 3 x 3-cell sum of evaluateScalar() against a brute-force sum over every
// impulse of the surrounding 9 x 9 cells, with no radius cut. The difference is the energy of
// the kernels beyond r, whose size follows from the density and the annulus integral of g^2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "gabor/noise.h"
#include "gabor/statistics.h"
#include "noise_test_util.h"

namespace gabor::test {
namespace {

// Points uniform in [-16 r, 16 r]^2 from splitmix64, so the test needs no library distribution.
class PointSource {
public:
    explicit PointSource(std::uint64_t seed) : state_(seed) {}
    double uniform() {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1p-53;
    }

private:
    std::uint64_t state_;
};

struct BruteForce {
    double full = 0.0;        // every impulse of the 9 x 9 cells, no cut
    double truncated = 0.0;   // the same impulses, those closer than r only
    double floatBound = 0.0;  // bound on the float error of the 3 x 3 sum (see below)
    int nearCut = 0;          // impulses within 1e-5 r of the cut: float and double may differ
};

// In double, straight from the definition
// N(x) = sum_i w_i K exp(-pi a^2 |x - x_i|^2) cos(2 pi F_i.(x - x_i)).
BruteForce bruteForce(const GaborNoise& noise, glm::dvec2 x) {
    const GaborParams& p = noise.params();
    const double r = noise.radius();  // the cell side the noise uses (float)
    const glm::ivec2 cell(static_cast<int>(std::floor(x.x / r)),
                          static_cast<int>(std::floor(x.y / r)));
    BruteForce b;
    CellImpulses imp;
    for (int dj = -4; dj <= 4; ++dj) {
        for (int di = -4; di <= 4; ++di) {
            const glm::ivec2 c = cell + glm::ivec2(di, dj);
            noise.cellImpulses(c, imp);
            for (int i = 0; i < imp.count; ++i) {
                const glm::dvec2 d = x - (glm::dvec2(c) + glm::dvec2(imp.u[i], imp.v[i])) * r;
                const double dist = std::sqrt(d.x * d.x + d.y * d.y);
                const double term = imp.weight[i] * p.K * std::exp(-kPi * p.a * p.a * dist * dist) *
                                    std::cos(2.0 * kPi * (imp.fx[i] * d.x + imp.fy[i] * d.y));
                b.full += term;
                if (dist < r) {
                    b.truncated += term;
                    // Float error of one term of the 3 x 3 sum: the offset is computed from
                    // x / r in float, so it carries ~ (|x| + 2r) 2^-23 of absolute error, which
                    // the phase multiplies by 2 pi |F|; add 2^-20 of relative error for exp, cos
                    // and the products. Doubled for margin.
                    const double f = std::sqrt(imp.fx[i] * imp.fx[i] + imp.fy[i] * imp.fy[i]);
                    const double xAbs = std::max(std::abs(x.x), std::abs(x.y)) + 2.0 * r;
                    b.floatBound += 2.0 * std::abs(imp.weight[i]) * p.K *
                                    (2.0 * kPi * f * xAbs * 0x1p-23 + 0x1p-20);
                }
                if (std::abs(dist - r) < 1e-5 * r) ++b.nearCut;
            }
        }
    }
    return b;
}

class NoiseTruncation : public ::testing::TestWithParam<NoiseType> {};

// The truncated sum misses exactly the impulses beyond r. Their sum has mean 0 and, by
// Campbell's theorem, variance lambda E[w^2] int_{|x|>r} g^2 = lambda E[w^2] kernelEnergy(r, inf):
// each such kernel is below 5% of K (exp(-pi a^2 r^2) = 0.05) and their energy is
// exp(-2 pi a^2 r^2) = 0.25% of the kernel's, so the RMS error is about sqrt(0.0025) = 5% of
// sigma (4.7% when the oscillating part J0(4 pi F0 r) is included). Over 3000 random points in
// (32 r)^2, 0.58 r apart on average, the RMS estimate has a relative sd of about
// sqrt(2.13 / 3000) / 2 = 1.3% (the error is a near-Gaussian shot noise: its excess kurtosis is
// that of the noise, 0.13 at 64 impulses; nearby points add some correlation); we require the
// measured RMS within [0.85, 1.15] of the prediction: the bound holds (1.15 x 4.7-5% of sigma)
// and is tight. A radius for a 10% cut (r = 0.86 / a) doubles the error to 0.10 sigma, which the
// check of the prediction against 5% +- 0.4% catches; an evaluator cutting its kernels at 0.9 r
// gives 1.9 times the predicted error.
// The largest error over the points stays below 6 predicted RMS (the largest of 3000 Gaussian
// draws is typically 3.6 sd; measured 3.6-4.1).
TEST_P(NoiseTruncation, ErrorMatchesTheEnergyBeyondTheRadius) {
    const GaborParams p = modeParams(GetParam());
    const GaborNoise noise(p);
    const double sigma = std::sqrt(analyticVariance(p));
    const double r = noise.radius();
    const double predictedRms =
        std::sqrt(impulseDensity(p) * kMeanW2 * kernelEnergy(p, r, INFINITY));
    PointSource points(1234 + static_cast<int>(p.type));
    const int n = 3000;
    double sumSq = 0.0, maxError = 0.0, maxCoverageError = 0.0;
    int skipped = 0;
    for (int k = 0; k < n; ++k) {
        const double px = points.uniform(), py = points.uniform();
        const glm::dvec2 x((px * 32.0 - 16.0) * r, (py * 32.0 - 16.0) * r);
        const BruteForce b = bruteForce(noise, x);
        const double scalar = noise.evaluateScalar(glm::vec2(x));
        const double error = scalar - b.full;
        sumSq += error * error;
        maxError = std::max(maxError, std::abs(error));
        // The 3 x 3 cells hold every impulse within r (cells have side r and x lies in the middle
        // one), so the truncated sum must be the double-precision sum over the disc, to float
        // rounding. Points with an impulse within 1e-5 r of the cut are skipped: there float and
        // double may classify that impulse differently.
        if (b.nearCut > 0) {
            ++skipped;
            continue;
        }
        EXPECT_LE(std::abs(scalar - b.truncated), b.floatBound) << "at " << x.x << ", " << x.y;
        maxCoverageError = std::max(maxCoverageError, std::abs(scalar - b.truncated) / sigma);
    }
    const double rms = std::sqrt(sumSq / n);
    std::printf("  %s: truncation RMS error %.4f sigma, predicted %.4f sigma (ratio %.3f), "
                "max %.3f sigma; |scalar - double sum over the disc| <= %.1e sigma\n",
                std::string(toString(p.type)).c_str(), rms / sigma, predictedRms / sigma,
                rms / predictedRms, maxError / sigma, maxCoverageError);
    EXPECT_LT(skipped, n / 100);
    EXPECT_NEAR(predictedRms / sigma, 0.05, 0.004);  // the 5% cut: sqrt of 0.25% of the energy
    EXPECT_GT(rms, 0.85 * predictedRms);
    EXPECT_LT(rms, 1.15 * predictedRms);
    EXPECT_LT(maxError, 6.0 * predictedRms);
}

INSTANTIATE_TEST_SUITE_P(Modes, NoiseTruncation,
                         ::testing::Values(NoiseType::Anisotropic, NoiseType::Isotropic,
                                           NoiseType::BandLimited),
                         ModeName());

}  // namespace
}  // namespace gabor::test
