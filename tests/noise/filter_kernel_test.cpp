// The filtered Gabor kernel against brute-force numerical convolution of the unfiltered kernel
// with the footprint's Gaussian, and the evaluator's per-kernel coefficients against it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include <glm/glm.hpp>

#include "gabor/filter.h"

namespace gabor {
namespace {

constexpr double kPi = std::numbers::pi;

double gabor(double K, double a, glm::dvec2 F, glm::dvec2 x) {
    return K * std::exp(-kPi * a * a * glm::dot(x, x)) * std::cos(2.0 * kPi * glm::dot(F, x));
}

// Sigma = R diag(s1^2, s2^2) R^T with R the rotation by theta.
glm::dmat2 covariance(double s1, double s2, double theta) {
    const glm::dvec2 e1(std::cos(theta), std::sin(theta)), e2(-std::sin(theta), std::cos(theta));
    return s1 * s1 * glm::outerProduct(e1, e1) + s2 * s2 * glm::outerProduct(e2, e2);
}

// (g * N(0, Sigma))(x) by the midpoint rule in the Gaussian's principal coordinates,
// y = s1 t1 e1 + s2 t2 e2 with t standard normal, over |t| <= 9; the step along each axis is
// fine against both the Gaussian and the kernel's oscillation and envelope seen in that axis.
double convolveNumerically(double K, double a, glm::dvec2 F, double s1, double s2, double theta,
                           glm::dvec2 x) {
    const glm::dvec2 e1(std::cos(theta), std::sin(theta)), e2(-std::sin(theta), std::cos(theta));
    auto steps = [&](double s) {
        const double h = std::min(0.25, 1.0 / (12.0 * s * (glm::length(F) + a)));
        return static_cast<int>(std::ceil(18.0 / h));
    };
    const int n1 = steps(s1), n2 = steps(s2);
    const double h1 = 18.0 / n1, h2 = 18.0 / n2;
    const double norm = 1.0 / (2.0 * kPi);
    double sum = 0.0;
    for (int i = 0; i < n1; ++i) {
        const double t1 = -9.0 + (i + 0.5) * h1;
        const double w1 = std::exp(-0.5 * t1 * t1);
        for (int j = 0; j < n2; ++j) {
            const double t2 = -9.0 + (j + 0.5) * h2;
            const glm::dvec2 y = s1 * t1 * e1 + s2 * t2 * e2;
            sum += w1 * std::exp(-0.5 * t2 * t2) * gabor(K, a, F, x - y);
        }
    }
    return sum * norm * h1 * h2;
}

struct Footprint {
    const char* name;
    double s1, s2, theta;  // in units of the kernel radius r
};

TEST(FilterKernel, MatchesNumericalConvolution) {
    const double K = 1.3, a = 0.05;
    const double r = kernelRadius(a);
    const glm::dvec2 F = 0.0625 * glm::dvec2(std::cos(0.4), std::sin(0.4));
    const Footprint footprints[] = {
        {"isotropic small", 0.3, 0.3, 0.0},     {"isotropic", 1.5, 1.5, 0.0},
        {"stretched 10:1", 2.0, 0.2, 0.0},      {"rotated 10:1", 2.0, 0.2, 1.1},
        {"nearly rank-1", 3.0, 0.003, -0.7},
    };
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (const Footprint& fp : footprints) {
        const glm::dmat2 S = covariance(fp.s1 * r, fp.s2 * r, fp.theta);
        const FilteredKernel k = filterKernel(K, a, F, S);
        const double peak = std::abs(k.amplitude);
        ASSERT_GT(peak, 1e-6) << fp.name;  // a footprint whose kernel is not already gone
        double maxError = 0.0;
        // The centre, then points spread over the filtered envelope's extent.
        const double reach = r * (1.0 + std::max(fp.s1, fp.s2));
        for (int p = 0; p < 12; ++p) {
            const glm::dvec2 x =
                p == 0 ? glm::dvec2(0.0) : reach * glm::dvec2(unit(rng), unit(rng));
            const double exact = evaluateKernel(k, x);
            const double numeric = convolveNumerically(K, a, F, fp.s1 * r, fp.s2 * r, fp.theta, x);
            maxError = std::max(maxError, std::abs(exact - numeric));
        }
        EXPECT_LE(maxError, 1e-4 * peak) << fp.name << ": peak " << peak;
        // Far tighter in practice; this catches a closed form that is merely close.
        EXPECT_LE(maxError, 1e-8 * std::abs(K)) << fp.name;
        std::ostringstream relative;
        relative << std::scientific << maxError / peak;
        RecordProperty(fp.name, relative.str());
    }
}

TEST(FilterKernel, IsotropicFootprintReducesToScalarForm) {
    // DESIGN §4: Sigma_f = s^2 I, D = 1 + 2 pi a^2 s^2: a' = a / sqrt(D), F0' = F0 / D,
    // K' = (K / D) exp(-2 pi^2 s^2 F0^2 / D).
    const double K = 1.0, a = 0.07, F0 = 0.1, w0 = 2.0, s = 6.0;
    const glm::dvec2 F = F0 * glm::dvec2(std::cos(w0), std::sin(w0));
    const FilteredKernel k = filterKernel(K, a, F, glm::dmat2(s * s));
    const double D = 1.0 + 2.0 * kPi * a * a * s * s;
    EXPECT_NEAR(k.envelope[0][0], a * a / D, 1e-15);
    EXPECT_NEAR(k.envelope[1][1], a * a / D, 1e-15);
    EXPECT_NEAR(k.envelope[1][0], 0.0, 1e-15);
    EXPECT_NEAR(glm::length(k.frequency), F0 / D, 1e-14);
    EXPECT_NEAR(std::atan2(k.frequency.y, k.frequency.x), w0, 1e-12);
    EXPECT_NEAR(k.amplitude, K / D * std::exp(-2.0 * kPi * kPi * s * s * F0 * F0 / D), 1e-14);
}

TEST(FilterKernel, ZeroFootprintIsTheUnfilteredKernel) {
    const glm::dvec2 F(0.03, -0.05);
    const FilteredKernel k = filterKernel(2.0, 0.05, F, glm::dmat2(0.0));
    EXPECT_DOUBLE_EQ(k.amplitude, 2.0);
    EXPECT_DOUBLE_EQ(k.envelope[0][0], 0.05 * 0.05);
    EXPECT_DOUBLE_EQ(k.frequency.x, F.x);
    EXPECT_DOUBLE_EQ(k.frequency.y, F.y);
}

// The float coefficients the evaluators use must give the same kernel as filterKernel.
TEST(FilterKernel, EvaluatorCoefficientsReproduceTheKernel) {
    GaborParams params;
    params.type = NoiseType::Isotropic;
    params.K = 0.8;
    const GaborNoise noise(params);
    const double r = noise.radius();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    FilterOptions options;
    options.minAmplitude = 1e-9;
    options.relativeCut = 1e-12;
    for (int trial = 0; trial < 200; ++trial) {
        const glm::dmat2 J(0.4 * r * unit(rng), 0.4 * r * unit(rng), 0.4 * r * unit(rng),
                           0.4 * r * unit(rng));
        const FootprintFilter fp(noise, J, options);
        ASSERT_EQ(fp.mode(), FootprintFilter::Mode::Filtered);
        const auto& c = fp.coefficients();
        const double w = unit(rng) * kPi;
        const glm::dvec2 F = params.F0 * glm::dvec2(std::cos(w), std::sin(w));
        const FilteredKernel k =
            filterKernel(params.K, params.a, F, footprintCovariance(J, options.sigmaPixels));
        const glm::dvec2 d = 1.5 * r * glm::dvec2(unit(rng), unit(rng));
        const double u = c.qxx * d.x * d.x + 2.0 * c.qxy * d.x * d.y + c.qyy * d.y * d.y;
        const double t = u + c.mxx * F.x * F.x + 2.0 * c.mxy * F.x * F.y + c.myy * F.y * F.y;
        const double phase = (c.gxx * F.x + c.gxy * F.y) * d.x + (c.gxy * F.x + c.gyy * F.y) * d.y;
        const double value = c.amplitude * std::exp(-t) * std::cos(phase);
        EXPECT_NEAR(value, evaluateKernel(k, d), 2e-5 * params.K) << "trial " << trial;
    }
}

// Published implementations collapse the filtered envelope Q to one scalar a'. On one footprint
// (4:1, its long axis 30 degrees off F, sigma_p J of singular values r and r / 4), measure how
// far two natural scalar forms are from the exact kernel: (a) Q replaced by sqrt(det Q) I (same
// envelope area; F', K' exact), (b) the footprint replaced by the isotropic one of the same
// area, then DESIGN §4's isotropic formulas. The figures go to docs/filtering.md.
TEST(FilterKernel, ScalarEnvelopeApproximationIsMeasurablyOff) {
    const double K = 1.0, a = 0.05, r = kernelRadius(a);
    const glm::dvec2 F = 0.0625 * glm::dvec2(1.0, 0.0);
    const glm::dmat2 S = covariance(r, 0.25 * r, kPi / 6.0);
    const FilteredKernel exact = filterKernel(K, a, F, S);

    FilteredKernel areaPreserving = exact;
    const double detQ = exact.envelope[0][0] * exact.envelope[1][1] -
                        exact.envelope[1][0] * exact.envelope[0][1];
    areaPreserving.envelope = glm::dmat2(std::sqrt(detQ));

    const double s2 = std::sqrt(S[0][0] * S[1][1] - S[1][0] * S[0][1]);
    const FilteredKernel isotropicFootprint = filterKernel(K, a, F, glm::dmat2(s2));

    auto measure = [&](const FilteredKernel& approx, double& maxRel, double& l2Rel) {
        double maxErr = 0.0, errEnergy = 0.0, energy = 0.0;
        const int n = 400;
        const double extent = 6.0 * r, h = 2.0 * extent / n;
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const glm::dvec2 x(-extent + (i + 0.5) * h, -extent + (j + 0.5) * h);
                const double e = evaluateKernel(exact, x), d = evaluateKernel(approx, x) - e;
                maxErr = std::max(maxErr, std::abs(d));
                errEnergy += d * d;
                energy += e * e;
            }
        }
        maxRel = maxErr / exact.amplitude;
        l2Rel = std::sqrt(errEnergy / energy);
    };
    double maxA, l2A, maxB, l2B;
    measure(areaPreserving, maxA, l2A);
    measure(isotropicFootprint, maxB, l2B);
    auto record = [&](const char* key, double v) {
        std::ostringstream text;
        text << v;
        RecordProperty(key, text.str());
    };
    record("areaPreservingMaxOfPeak", maxA);
    record("areaPreservingL2", l2A);
    record("isotropicFootprintMaxOfPeak", maxB);
    record("isotropicFootprintL2", l2B);
    record("amplitudeRatioIsotropicOverExact", isotropicFootprint.amplitude / exact.amplitude);
    // The exact kernel matches convolution to ~1e-13 (above); the scalar forms are far off here:
    // measured 0.26 / 0.37 (max of peak / L2) for (a), 1.29 / 1.60 for (b), whose K' is 2.1x
    // the exact one (the footprint is long across the stripes, which (b) cannot know).
    EXPECT_GT(maxA, 0.1);
    EXPECT_GT(l2A, 0.1);
    EXPECT_GT(maxB, 0.5);
}

}  // namespace
}  // namespace gabor
