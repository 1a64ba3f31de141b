// Power spectra: the measured periodogram (measureSpectrum) against the analytic spectrum
// (analyticSpectrum, analyticSpectrumImage, radialAverage), Parseval, the analytic spectrum
// against the analytic variance, and the scaled Bessel function the isotropic spectrum uses.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "gabor/noise.h"
#include "gabor/spectrum.h"
#include "gabor/statistics.h"
#include "noise_test_util.h"

namespace gabor::test {
namespace {

constexpr std::uint32_t kSeedStride = 0x9e3779b1u;

// The periodogram averaged over `tiles` independent tiles (Bartlett's method): one tile's
// periodogram has a standard deviation equal to its mean in every bin, so peaks and shapes are
// compared on averages.
SpectrumImage averagedPeriodogram(GaborParams p, int tiles, int side, double pixelsPerUnit) {
    SpectrumImage sum;
    const double d = 1.0 / pixelsPerUnit;
    for (int t = 0; t < tiles; ++t) {
        p.seed = 1u + static_cast<std::uint32_t>(t) * kSeedStride;
        const GaborNoise noise(p);
        const std::vector<float> tile =
            sampleGrid(noise, {-0.37 * side * d, -0.61 * side * d}, d, side, side);
        SpectrumImage s = measureSpectrum(tile, side, side, pixelsPerUnit);
        if (t == 0) {
            sum = std::move(s);
            continue;
        }
        for (std::size_t k = 0; k < s.density.size(); ++k)
            sum.density[k] += s.density[k];
        sum.totalPower += s.totalPower;
    }
    for (double& v : sum.density)
        v /= tiles;
    sum.totalPower /= tiles;
    return sum;
}

// Correlations of a 32 x 32 periodogram at 0.4 samples per unit with the analytic spectrum of
// the noise's parameters (right) and with that of `wrong`, a nearby mistake it must tell apart.
struct ShapeMatch {
    double right = 0.0, wrong = 0.0;
};
ShapeMatch matchShape(const SpectrumImage& s, const GaborParams& p, const GaborParams& wrong) {
    return {pearson(s.density, analyticSpectrumImage(p, 32, 32, 0.4).density),
            pearson(s.density, analyticSpectrumImage(wrong, 32, 32, 0.4).density)};
}

// Bin (i, j) of the largest 3 x 3 box sum among bins whose frequency points along `dir`.
glm::ivec2 peakBin(const SpectrumImage& s, glm::dvec2 dir) {
    glm::ivec2 best(-1);
    double bestSum = -1.0;
    for (int j = 1; j + 1 < s.height; ++j) {
        for (int i = 1; i + 1 < s.width; ++i) {
            const glm::dvec2 f = s.frequency(i, j);
            if (f.x * dir.x + f.y * dir.y <= 0.0) continue;
            double box = 0.0;
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di)
                    box += s.at(i + di, j + dj);
            if (box > bestSum) {
                bestSum = box;
                best = {i, j};
            }
        }
    }
    return best;
}

// Anisotropic noise: the periodogram peaks at +-F. Set-up: 0.4 samples per unit (Nyquist 0.2,
// beyond F0 + 2a = 0.16 where |G|^2 has fallen to e^-25 of its peak, so nothing aliases), 32 x 32
// tiles, so a bin is 0.0125 = a / 4 wide and the spectral peak, exp(-2 pi |f - F|^2 / a^2), has a
// standard deviation of 0.28 a = 1.13 bins. Averaged over 32 tiles and summed over 3 x 3 bins,
// the estimate's noise is about 1/sqrt(32 * 9) = 6%, while a bin one step further from F than the
// peak bin is down by 30% or more: the peak is found within one bin. F sits at (4.3, 2.5) bins;
// with w0 = 30 degrees a swapped axis or a mirrored y moves it by 1.8 bins in each axis, w0 read
// as degrees by 2.5 bins, a phase missing its 2 pi by 3.6 bins.
TEST(NoiseSpectrum, AnisotropicPeriodogramPeaksAtPlusMinusF) {
    const GaborParams p = anisotropicParams();
    const SpectrumImage s = averagedPeriodogram(p, 32, 32, 0.4);
    ASSERT_NEAR(s.binWidth.x, p.a / 4.0, 1e-12);
    const glm::dvec2 F = p.F0 * glm::dvec2(std::cos(p.w0), std::sin(p.w0));
    for (const double sign : {1.0, -1.0}) {
        const glm::ivec2 peak = peakBin(s, sign * F);
        ASSERT_GE(peak.x, 0);
        const glm::dvec2 f = s.frequency(peak.x, peak.y);
        std::printf("  peak at (%.4f, %.4f), expected (%.4f, %.4f), bin %.4f\n", f.x, f.y,
                    sign * F.x, sign * F.y, s.binWidth.x);
        EXPECT_LE(std::abs(f.x - sign * F.x), s.binWidth.x) << "sign " << sign;
        EXPECT_LE(std::abs(f.y - sign * F.y), s.binWidth.y) << "sign " << sign;
    }
    // And the whole 2D shape: averaged periodogram against analyticSpectrumImage. The
    // periodogram's own noise (18% per bin over 32 tiles) and the tile's leakage (a Fejer kernel
    // one bin wide) keep the correlation below 1 (measured 0.98); the analytic spectrum of the
    // mirrored orientation -w0, whose peaks lie 5 bins away, must not match.
    GaborParams mirrored = p;
    mirrored.w0 = -p.w0;
    const ShapeMatch m = matchShape(s, p, mirrored);
    std::printf("  anisotropic 2D correlation %.4f (with the mirrored orientation: %.4f)\n",
                m.right, m.wrong);
    EXPECT_GT(m.right, 0.9);
    EXPECT_LT(m.wrong, 0.3);
}

// Band-limited noise with a partial orientation range [0.3, 2.0] rad and F0 in [0.04, 0.1]: the
// power lies on two opposite sectors of an annulus; the averaged periodogram must match that
// shape in 2D (orientation range, its sign and the F0 range all move power between bins).
// Measured 0.98; the mirrored sectors, which overlap the true ones by half, correlate 0.55.
TEST(NoiseSpectrum, BandLimitedPeriodogramMatchesAnalyticIn2D) {
    const GaborParams p = bandLimitedParams();
    const SpectrumImage s = averagedPeriodogram(p, 32, 32, 0.4);
    GaborParams mirrored = p;  // the same sectors mirrored in the x axis: a wrong sign of w0
    mirrored.w0Min = -p.w0Max;
    mirrored.w0Max = -p.w0Min;
    const ShapeMatch m = matchShape(s, p, mirrored);
    std::printf("  band-limited 2D correlation %.4f (with the mirrored shape: %.4f)\n", m.right,
                m.wrong);
    EXPECT_GT(m.right, 0.9);
    EXPECT_LT(m.wrong, 0.7);
}

// Isotropic noise: the radially averaged periodogram has the shape of the radially averaged
// analytic spectrum (a ring at F0 of radial width ~a). 0.5 samples per unit (Nyquist 0.25),
// 4 tiles of 128 x 128, 32 rings of 0.0078: each ring near F0 averages ~4 * 200 bins (noise
// ~4%). The issue asks for a correlation > 0.95; we measure 0.997 and require 0.99, which a
// ring at 0.9 F0 fails (0.947).
TEST(NoiseSpectrum, IsotropicRadialAverageMatchesAnalyticShape) {
    const GaborParams p = isotropicParams();
    const SpectrumImage s = averagedPeriodogram(p, 4, 128, 0.5);
    const std::vector<double> measured = radialAverage(s, 32);
    const std::vector<double> analytic = radialAverage(analyticSpectrumImage(p, 128, 128, 0.5), 32);
    const double c = pearson(measured, analytic);
    GaborParams shifted = p;
    shifted.F0 = 0.9 * p.F0;
    const double cs =
        pearson(measured, radialAverage(analyticSpectrumImage(shifted, 128, 128, 0.5), 32));
    std::printf("  isotropic radial correlation %.4f (against a ring at 0.9 F0: %.4f)\n", c, cs);
    EXPECT_GT(c, 0.99);
    EXPECT_LT(cs, 0.99);
}

// ... and isotropic in angle: the power splits evenly between four sectors of orientation
// (mod pi, the periodogram of real data being symmetric). Each sector of the ring holds ~650
// bins per tile, 2600 over the 4 tiles: the fraction's sd is ~0.005 (measured 0.243-0.257); we
// allow 0.03. Orientations covering a quarter of the circle put ~0.45 in two sectors and ~0.05
// in the others.
TEST(NoiseSpectrum, IsotropicPowerIsEvenInAngle) {
    const SpectrumImage s = averagedPeriodogram(isotropicParams(), 4, 128, 0.5);
    std::array<double, 4> sector{};
    for (int j = 0; j < s.height; ++j) {
        for (int i = 0; i < s.width; ++i) {
            const glm::dvec2 f = s.frequency(i, j);
            if (f.x == 0.0 && f.y == 0.0) continue;
            double angle = std::atan2(f.y, f.x);
            if (angle < 0.0) angle += kPi;
            sector[std::min(3, static_cast<int>(angle / (kPi / 4.0)))] += s.at(i, j);
        }
    }
    const double total = sector[0] + sector[1] + sector[2] + sector[3];
    for (int k = 0; k < 4; ++k) {
        std::printf("  isotropic: sector %d holds %.4f of the power\n", k, sector[k] / total);
        EXPECT_NEAR(sector[k] / total, 0.25, 0.03) << "sector " << k;
    }
}

// radialAverage itself, on a synthetic spectrum whose density is |f|: ring b spans
// [b, b + 1) * nyquist / bins, so its mean must lie in that interval (and near its middle);
// measured and analytic spectra share this function, so a fault in it would cancel above.
TEST(NoiseSpectrum, RadialAverageBinsByRadius) {
    SpectrumImage s;
    s.width = 64;
    s.height = 48;
    s.binWidth = {0.01, 0.02};
    s.density.resize(64 * 48);
    for (int j = 0; j < s.height; ++j) {
        for (int i = 0; i < s.width; ++i) {
            const glm::dvec2 f = s.frequency(i, j);
            s.density[j * s.width + i] = std::sqrt(f.x * f.x + f.y * f.y);
        }
    }
    const int bins = 12;
    const double nyquist = std::min(0.01 * 32, 0.02 * 24);  // 0.32
    const std::vector<double> rings = radialAverage(s, bins);
    ASSERT_EQ(rings.size(), static_cast<std::size_t>(bins));
    const double w = nyquist / bins;
    for (int b = 0; b < bins; ++b) {
        EXPECT_GE(rings[b], b * w) << "ring " << b;
        EXPECT_LT(rings[b], (b + 1) * w) << "ring " << b;
        if (b > 0) {
            EXPECT_NEAR(rings[b], (b + 0.5) * w, 0.2 * w) << "ring " << b;
        }
    }
}

// Parseval: the periodogram's total power is the tile's population variance (mean removed).
// Both are sums of ~1e4 doubles, and FFTW's error is ~1e-15 relative: 1e-9 leaves a margin
// of 1e5 while any wrong normalisation (n vs n^2, a missing bin area, the Hermitian half
// counted once) is off by a factor of 2 or more.
TEST(NoiseSpectrum, TotalPowerIsTheSampleVariance) {
    for (const GaborParams& base : {anisotropicParams(), isotropicParams(), bandLimitedParams()}) {
        for (const glm::ivec2 size : {glm::ivec2(64, 64), glm::ivec2(96, 50), glm::ivec2(33, 47)}) {
            const GaborNoise noise(base);
            const std::vector<float> tile = sampleGrid(noise, {-40.0, 13.0}, 1.7, size.x, size.y);
            const SpectrumImage s = measureSpectrum(tile, size.x, size.y, 1.0 / 1.7);
            const Moments m = moments(tile);
            EXPECT_NEAR(s.totalPower / m.variance, 1.0, 1e-9)
                << toString(base.type) << " " << size.x << "x" << size.y;
            // The density summed by hand gives the same total.
            double sum = 0.0;
            for (double v : s.density)
                sum += v * s.binWidth.x * s.binWidth.y;
            EXPECT_NEAR(sum / m.variance, 1.0, 1e-9);
            EXPECT_EQ(s.at(size.x / 2, size.y / 2), s.density[(size.y / 2) * size.x + size.x / 2]);
            EXPECT_NEAR(s.at(size.x / 2, size.y / 2), 0.0, 1e-12 * s.totalPower)
                << "DC after mean removal";
        }
    }
}

// The analytic spectrum integrates to the analytic variance: sum of S(f) times the bin area
// over a grid reaching F0max + 6a (where |G|^2 < e^-226) in bins of a / 4 (the Riemann sum of
// a Gaussian of standard deviation 1.13 bins is exact to ~1e-11). This ties the two closed
// forms together: a wrong prefactor, a missing cross term or a misweighted average over F
// shows here. The issue asks for 1%; the sums agree to 4e-11 or better (quadrature over F
// included), so we require 1e-6.
TEST(NoiseSpectrum, AnalyticSpectrumIntegratesToAnalyticVariance) {
    GaborParams fullCircle = bandLimitedParams();
    fullCircle.w0Min = 0.0;
    fullCircle.w0Max = 2.0 * kPi;
    GaborParams singleF0 = bandLimitedParams();
    singleF0.F0Min = singleF0.F0Max = 0.07;
    GaborParams lowF0 = isotropicParams();  // F0 < a: the cross term exp(-2 pi F0^2 / a^2) matters
    lowF0.F0 = 0.02;
    for (const GaborParams& p : {anisotropicParams(), isotropicParams(), bandLimitedParams(),
                                 fullCircle, singleF0, lowF0}) {
        const double fMax = std::max(p.F0, p.F0Max) + 6.0 * p.a;
        const int side = 2 * static_cast<int>(std::ceil(fMax / (p.a / 4.0)));
        const SpectrumImage s = analyticSpectrumImage(p, side, side, side * p.a / 4.0);
        const double ratio = s.totalPower / analyticVariance(p);
        std::printf("  %s: integral of S / variance - 1 = %.2e\n",
                    std::string(toString(p.type)).c_str(), ratio - 1.0);
        EXPECT_NEAR(ratio, 1.0, 1e-6)
            << toString(p.type) << " F0 " << p.F0 << " [" << p.F0Min << ", " << p.F0Max << "] w0 ["
            << p.w0Min << ", " << p.w0Max << "]";
    }
}

// exp(-x) I0(x) against known values, an independent quadrature and its own continuity at the
// switch from the power series to the asymptotic series (x = 30).
TEST(NoiseSpectrum, ScaledBesselI0) {
    EXPECT_DOUBLE_EQ(besselI0Scaled(0.0), 1.0);
    EXPECT_NEAR(besselI0Scaled(1.0) / (1.2660658777520082 * std::exp(-1.0)), 1.0, 1e-14);
    EXPECT_NEAR(besselI0Scaled(10.0) / 0.1278333371634286, 1.0, 1e-14);
    EXPECT_EQ(besselI0Scaled(-10.0), besselI0Scaled(10.0));
    // Reference values (mpmath, 30 digits). The asymptotic series stops at k = 8, whose next
    // term is 1.2e-12 at x = 30 and falls as x^-9: tolerances 3e-12 at 30, 1e-14 from 100.
    EXPECT_NEAR(besselI0Scaled(30.0) / 0.0731459464822372939, 1.0, 3e-12);
    EXPECT_NEAR(besselI0Scaled(29.999) / 0.0731471761291321279, 1.0, 1e-14);
    EXPECT_NEAR(besselI0Scaled(30.001) / 0.0731447168973632072, 1.0, 3e-12);
    EXPECT_NEAR(besselI0Scaled(50.0) / 0.0565616266474541925, 1.0, 1e-13);
    EXPECT_NEAR(besselI0Scaled(100.0) / 0.0399443792990966826, 1.0, 1e-14);
    EXPECT_NEAR(besselI0Scaled(1000.0) / 0.0126172404558912566, 1.0, 1e-14);
    // Large-x asymptote 1 / sqrt(2 pi x) (1 + 1 / (8x) + 9 / (128 x^2) + O(x^-3)).
    for (double x : {1e4, 1e6, 1e9}) {
        const double series = 1.0 + 1.0 / (8.0 * x) + 9.0 / (128.0 * x * x);
        EXPECT_NEAR(besselI0Scaled(x) * std::sqrt(2.0 * kPi * x) / series, 1.0, 1e-12) << x;
    }
    // Continuity at the switch: one ulp either side of 30 the two series agree to their
    // truncation error.
    const double below = besselI0Scaled(std::nextafter(30.0, 0.0));
    const double at = besselI0Scaled(30.0);
    EXPECT_NEAR(below / at, 1.0, 3e-12);
    // exp(-x) I0(x) = (1/pi) int_0^pi exp(x (cos t - 1)) dt; the trapezoid rule on this smooth
    // periodic integrand converges geometrically (2000 nodes: < 1e-15 up to x = 200).
    for (double x : {0.25, 2.0, 7.5, 15.0, 29.5, 31.0, 45.0, 80.0, 200.0}) {
        const int n = 2000;
        double sum = 0.5 * (1.0 + std::exp(-2.0 * x));
        for (int k = 1; k < n; ++k)
            sum += std::exp(x * (std::cos(kPi * k / n) - 1.0));
        const double reference = sum / n;
        EXPECT_NEAR(besselI0Scaled(x) / reference, 1.0, x >= 30.0 ? 3e-12 : 1e-13) << x;
    }
}

}  // namespace
}  // namespace gabor::test
