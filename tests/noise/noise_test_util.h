// Closed-form second-order statistics the noise tests derive their tolerances from: the
// covariance of Gabor noise, the sampling error of moments taken over a grid of samples, the
// excess kurtosis of the shot noise and the energy of the kernel beyond its truncation radius.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <glm/vec2.hpp>

#include "gabor/noise.h"
#include "gabor/params.h"
#include "gabor/statistics.h"

namespace gabor::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kMeanW2 = 1.0 / 3.0;  // E[w^2], w ~ U(-1, 1)
inline constexpr double kMeanW4 = 1.0 / 5.0;  // E[w^4]

// The three modes the statistical tests run, with a real F0 range and a partial w0 range for
// the band-limited one (the defaults are a = 0.05, F0 = 0.0625, so r = 19.5 and F0 / a = 1.25).
inline GaborParams anisotropicParams() {
    GaborParams p;
    p.type = NoiseType::Anisotropic;
    p.w0 = kPi / 6.0;  // 30 degrees: neither axis nor diagonal, so a swapped or mirrored axis shows
    return p;
}
inline GaborParams isotropicParams() {
    return GaborParams{};
}
inline GaborParams bandLimitedParams() {
    GaborParams p;
    p.type = NoiseType::BandLimited;
    p.F0Min = 0.04;
    p.F0Max = 0.1;
    p.w0Min = 0.3;
    p.w0Max = 2.0;
    return p;
}

inline GaborParams modeParams(NoiseType type) {
    switch (type) {
        case NoiseType::Anisotropic:
            return anisotropicParams();
        case NoiseType::Isotropic:
            return isotropicParams();
        case NoiseType::BandLimited:
            return bandLimitedParams();
    }
    return {};
}

// Name of a mode for parameterised tests (INSTANTIATE_TEST_SUITE_P's name generator).
struct ModeName {
    std::string operator()(const ::testing::TestParamInfo<NoiseType>& param) const {
        return std::string(toString(param.param));
    }
};

// Mean of fn(F0, w0) over the distribution the sampler draws frequency vectors from: one
// vector (anisotropic), w0 uniform on the circle (isotropic), F0 and w0 uniform in their
// ranges (band-limited). Midpoint rule; exact enough for smooth integrands at these node counts.
template <class Fn>
double averageOverFrequencies(const GaborParams& p, Fn&& fn, int nodesF0 = 48, int nodesW0 = 96) {
    double f0Lo = p.F0, f0Hi = p.F0, wLo = p.w0, wHi = p.w0;
    if (p.type == NoiseType::Isotropic) {
        wLo = 0.0;
        wHi = 2.0 * kPi;
    } else if (p.type == NoiseType::BandLimited) {
        f0Lo = p.F0Min;
        f0Hi = p.F0Max;
        wLo = p.w0Min;
        wHi = p.w0Max;
    }
    const int nf = f0Hi > f0Lo ? nodesF0 : 1;
    const int nw = wHi > wLo ? nodesW0 : 1;
    double sum = 0.0;
    for (int i = 0; i < nf; ++i) {
        const double f0 = f0Lo + (i + 0.5) * (f0Hi - f0Lo) / nf;
        for (int j = 0; j < nw; ++j)
            sum += fn(f0, wLo + (j + 0.5) * (wHi - wLo) / nw);
    }
    return sum / (static_cast<double>(nf) * nw);
}

// Covariance C(h) = lambda E[w^2] (g * g)(h) of the untruncated noise. For one frequency
// vector F, (g * g)(h) = K^2 / (4 a^2) exp(-pi a^2 |h|^2 / 2) (cos(2 pi F.h) + e^(-2 pi F0^2/a^2)),
// which at h = 0 is analyticVariance()'s formula; random F averages the bracket.
inline double analyticCovariance(const GaborParams& p, glm::dvec2 h) {
    const double a2 = p.a * p.a;
    const double h2 = h.x * h.x + h.y * h.y;
    const double bracket = averageOverFrequencies(p, [&](double f0, double w) {
        return std::cos(2.0 * kPi * f0 * (std::cos(w) * h.x + std::sin(w) * h.y)) +
               std::exp(-2.0 * kPi * f0 * f0 / a2);
    });
    return impulseDensity(p) * kMeanW2 * p.K * p.K / (4.0 * a2) * std::exp(-kPi * a2 * h2 / 2.0) *
           bracket;
}

// Excess kurtosis of the (untruncated) shot noise: lambda E[w^4] E[int g^4] / sigma^4, with
// int g^4 = K^4 / (4 a^2) (3/8 + exp(-pi F0^2/a^2) / 2 + exp(-4 pi F0^2/a^2) / 8). About
// 8.1 / impulsesPerKernel here: 0.13 at 64 impulses, 2.0 at 4.
inline double excessKurtosis(const GaborParams& p) {
    const double a2 = p.a * p.a;
    const double g4 =
        p.K * p.K * p.K * p.K / (4.0 * a2) * averageOverFrequencies(p, [&](double f0, double) {
            return 0.375 + 0.5 * std::exp(-kPi * f0 * f0 / a2) +
                   0.125 * std::exp(-4.0 * kPi * f0 * f0 / a2);
        });
    const double sigma2 = analyticVariance(p);
    return impulseDensity(p) * kMeanW4 * g4 / (sigma2 * sigma2);
}

// Sampling error of moments over an nx x ny grid of spacing d, from the exact covariance:
//   Var(mean) / sigma^2   = sum_ij rho_ij / N^2,
//   Var(Pearson correlation of two independent such grids) = sum_ij rho_ij^2 / N^2,
//   Var(s^2) / sigma^4    = (2 sum_ij rho_ij^2 + sum_ij kappa_ij / sigma^4) / N^2,
// where kappa_ij = lambda E[w^4] E_F int g^2(y - x_i) g^2(y - x_j) dy is the shot noise's fourth
// cumulant (the Gaussian part alone would understate the error at low impulse counts). Writing
// cos^2 = (1 + cos 2t) / 2 and dropping terms of order exp(-pi F0^2 / a^2) (< 0.01 here):
//   kappa(h) / sigma^4 = excessKurtosis exp(-pi a^2 |h|^2) (2/3 + <cos(4 pi F.h)> / 3).
// The sums run over lags |h| < 5 r, beyond which rho < 1e-16.
struct GridSamplingError {
    double meanVariance = 0.0;  // sum_ij rho_ij / N^2
    double rhoSquared = 0.0;    // sum_ij rho_ij^2 / N^2
    double kappa = 0.0;         // sum_ij kappa_ij / (sigma^4 N^2)
    // Standard deviations relative to sigma (mean) and to sigma^2 (variance) for one grid.
    double meanSd() const { return std::sqrt(meanVariance); }
    double varianceSd() const { return std::sqrt(2.0 * rhoSquared + kappa); }
    double correlationSd() const { return std::sqrt(rhoSquared); }
    // Effective number of independent samples of a Gaussian field with this covariance.
    double effectiveSamples() const { return 1.0 / rhoSquared; }
};

inline GridSamplingError gridSamplingError(const GaborParams& p, double d, int nx, int ny) {
    const double sigma2 = analyticVariance(p);
    const double excess = excessKurtosis(p);
    const double a2 = p.a * p.a;
    const double reach = 5.0 * kernelRadius(p.a);
    const int mx = std::min(nx - 1, static_cast<int>(reach / d));
    const int my = std::min(ny - 1, static_cast<int>(reach / d));
    double sumRho = 0.0, sumRho2 = 0.0, sumKappa = 0.0;
    for (int hy = -my; hy <= my; ++hy) {
        for (int hx = -mx; hx <= mx; ++hx) {
            const glm::dvec2 h(hx * d, hy * d);
            const double h2 = h.x * h.x + h.y * h.y;
            if (h2 > reach * reach) continue;
            const double pairs = static_cast<double>(nx - std::abs(hx)) * (ny - std::abs(hy));
            const double rho = analyticCovariance(p, h) / sigma2;
            const double cos2 = averageOverFrequencies(p, [&](double f0, double w) {
                return std::cos(4.0 * kPi * f0 * (std::cos(w) * h.x + std::sin(w) * h.y));
            });
            sumRho += pairs * rho;
            sumRho2 += pairs * rho * rho;
            sumKappa += pairs * excess * std::exp(-kPi * a2 * h2) * (2.0 + cos2) / 3.0;
        }
    }
    const double n = static_cast<double>(nx) * ny;
    return {sumRho / (n * n), sumRho2 / (n * n), sumKappa / (n * n)};
}

// E_F int_{rho0 < |x| < rho1} g(x)^2 dx. Averaging cos^2(2 pi F.x) over the angle of x gives
// (1 + J0(4 pi F0 |x|)) / 2, so this is K^2 pi int exp(-2 pi a^2 s^2) (1 + <J0(4 pi F0 s)>) s ds,
// by Simpson's rule. rho1 = infinity is taken as rho0 + 6 / a (the Gaussian is < e^-200 there).
inline double kernelEnergy(const GaborParams& p, double rho0, double rho1) {
    const double a2 = p.a * p.a;
    rho1 = std::min(rho1, rho0 + 6.0 / p.a);
    const int steps = 1000;  // even; the integrand varies on a scale of 1 / (4 F0) >> h
    const double h = (rho1 - rho0) / steps;
    auto integrand = [&](double s) {
        const double j0 = averageOverFrequencies(
            p, [&](double f0, double) { return std::cyl_bessel_j(0.0, 4.0 * kPi * f0 * s); }, 128,
            1);
        return std::exp(-2.0 * kPi * a2 * s * s) * (1.0 + j0) * s;
    };
    double sum = integrand(rho0) + integrand(rho1);
    for (int k = 1; k < steps; ++k)
        sum += (k % 2 == 1 ? 4.0 : 2.0) * integrand(rho0 + k * h);
    return p.K * p.K * kPi * sum * h / 3.0;
}

// Sample mean and population variance in double, and the Pearson correlation of two equally
// long series: of noise samples (float) or of spectra (double).
struct Moments {
    double mean = 0.0, variance = 0.0;
};

namespace detail {
template <class T>
Moments momentsOf(std::span<const T> values) {
    double sum = 0.0;
    for (T v : values)
        sum += v;
    const double mean = sum / static_cast<double>(values.size());
    double ss = 0.0;
    for (T v : values)
        ss += (v - mean) * (v - mean);
    return {mean, ss / static_cast<double>(values.size())};
}

template <class T>
double pearsonOf(std::span<const T> x, std::span<const T> y) {
    const Moments mx = momentsOf(x), my = momentsOf(y);
    double sxy = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
        sxy += (x[i] - mx.mean) * (y[i] - my.mean);
    return sxy / static_cast<double>(x.size()) / std::sqrt(mx.variance * my.variance);
}
}  // namespace detail

inline Moments moments(std::span<const float> values) {
    return detail::momentsOf(values);
}
inline double pearson(std::span<const float> x, std::span<const float> y) {
    return detail::pearsonOf(x, y);
}
inline double pearson(std::span<const double> x, std::span<const double> y) {
    return detail::pearsonOf(x, y);
}

// An nx x ny grid of samples, row-major, sample (i, j) at origin + (i, j) * d, via evaluateRow.
inline std::vector<float> sampleGrid(const GaborNoise& noise, glm::dvec2 origin, double d, int nx,
                                     int ny) {
    std::vector<float> values(static_cast<std::size_t>(nx) * ny);
    for (int j = 0; j < ny; ++j) {
        noise.evaluateRow(glm::vec2(origin + glm::dvec2(0.0, j * d)),
                          glm::vec2(static_cast<float>(d), 0.0f),
                          std::span<float>(values).subspan(static_cast<std::size_t>(j) * nx, nx));
    }
    return values;
}

}  // namespace gabor::test
