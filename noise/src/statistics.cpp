#include "gabor/statistics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gabor/noise.h"
#include "quadrature.h"
#include "window_statistics.h"

namespace gabor {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMeanSquareWeight = 1.0 / 3.0;  // E[w^2] for w ~ U(-1, 1)

// |G(f)|^2 / (K / (2 a^2))^2 for a fixed frequency vector F.
double kernelPowerShape(glm::dvec2 f, glm::dvec2 F, double a2) {
    const glm::dvec2 m = f - F, p = f + F;
    const double em = std::exp(-kPi * (m.x * m.x + m.y * m.y) / a2);
    const double ep = std::exp(-kPi * (p.x * p.x + p.y * p.y) / a2);
    return (em + ep) * (em + ep);
}

// The same, averaged over the orientation of F uniform on the whole circle.
double kernelPowerShapeIsotropic(double rho, double F0, double a2) {
    const double z = 4.0 * kPi * rho * F0 / a2;
    const double d = rho - F0;
    return 2.0 * std::exp(-2.0 * kPi * d * d / a2) * besselI0Scaled(z) +
           2.0 * std::exp(-2.0 * kPi * (rho * rho + F0 * F0) / a2);
}

bool coversFullCircle(double w0Min, double w0Max) {
    return w0Max - w0Min >= 2.0 * kPi * (1.0 - 1e-12);
}

// Mean of g(F0) over the noise's frequency magnitudes: F0 (anisotropic, isotropic), uniform in
// [F0min, F0max] (band-limited), with panels resolving features of width a / 8 in F0.
template <class G>
double meanOverMagnitudes(const GaborParams& p, G&& g) {
    if (p.type != NoiseType::BandLimited) return g(p.F0);
    const int panels =
        std::clamp(static_cast<int>(std::ceil(8.0 * (p.F0Max - p.F0Min) / p.a)) + 1, 1, 256);
    return detail::meanOver(p.F0Min, p.F0Max, panels, g);
}

// The smooth window's spectrum: |G(f)|^2 / K^2 = (H(|f - F|) + H(|f + F|))^2 / 4 with H the
// envelope's Hankel transform, H_a(nu) = H_1(nu / a) / a^2 (window_statistics.h).
double smoothPowerShape(glm::dvec2 f, glm::dvec2 F, double a) {
    const glm::dvec2 m = f - F, p = f + F;
    const double h = detail::smoothHankel2D(std::sqrt(m.x * m.x + m.y * m.y) / a) +
                     detail::smoothHankel2D(std::sqrt(p.x * p.x + p.y * p.y) / a);
    return 0.25 * h * h / (a * a * a * a);
}

double smoothSpectrum(const GaborParams& p, glm::dvec2 f) {
    const double prefactor = impulseDensity(p) * kMeanSquareWeight * p.K * p.K;
    auto at = [&](double F0, double w) {
        return smoothPowerShape(f, F0 * glm::dvec2(std::cos(w), std::sin(w)), p.a);
    };
    if (p.type == NoiseType::Anisotropic) return prefactor * at(p.F0, p.w0);
    const double wLo = p.type == NoiseType::Isotropic ? 0.0 : p.w0Min;
    const double wHi = p.type == NoiseType::Isotropic ? 2.0 * kPi : p.w0Max;
    // The peak's width in angle is about a / (4 F0) radians.
    const double fMax = p.type == NoiseType::Isotropic ? p.F0 : std::max(p.F0Max, 1e-12);
    const int panelsW =
        std::clamp(static_cast<int>(std::ceil(2.0 * (wHi - wLo) * fMax / p.a)) + 4, 4, 256);
    return prefactor * meanOverMagnitudes(p, [&](double F0) {
               return detail::meanOver(wLo, wHi, panelsW, [&](double w) { return at(F0, w); });
           });
}

}  // namespace

double besselI0Scaled(double x) {
    x = std::abs(x);
    if (x < 30.0) {
        // Power series: sum (x^2/4)^k / (k!)^2, all terms positive, converges fast here.
        const double q = 0.25 * x * x;
        double term = 1.0, sum = 1.0;
        for (int k = 1; k < 200 && term > 1e-17 * sum; ++k) {
            term *= q / (static_cast<double>(k) * k);
            sum += term;
        }
        return sum * std::exp(-x);
    }
    // Asymptotic series: 1/sqrt(2 pi x) * sum_k ((2k-1)!!)^2 / (k! (8x)^k).
    double term = 1.0, sum = 1.0;
    for (int k = 1; k <= 8; ++k) {
        const double odd = 2.0 * k - 1.0;
        term *= odd * odd / (k * 8.0 * x);
        sum += term;
    }
    return sum / std::sqrt(2.0 * kPi * x);
}

double impulseDensity(const GaborParams& params) {
    const double r = kernelRadius(params.a);
    return params.impulsesPerKernel / (kPi * r * r);
}

double analyticVariance(const GaborParams& p) {
    const double a2 = p.a * p.a;
    if (p.window == Window::Smooth) {
        // lambda E[w^2] K^2 / a^2 E_F[energy(|F| / a)], the windowed kernel's energy at a = 1.
        const double mean = meanOverMagnitudes(
            p, [&](double F0) { return detail::smoothMoments2D(F0 / p.a).energy; });
        return impulseDensity(p) * kMeanSquareWeight * p.K * p.K / a2 * mean;
    }
    double bracket;
    if (p.type == NoiseType::BandLimited && p.F0Max > p.F0Min) {
        const double c = std::sqrt(2.0 * kPi) / p.a;
        bracket = 1.0 + (p.a / (2.0 * std::numbers::sqrt2)) *
                            (std::erf(c * p.F0Max) - std::erf(c * p.F0Min)) / (p.F0Max - p.F0Min);
    } else {
        const double F0 = p.type == NoiseType::BandLimited ? p.F0Min : p.F0;
        bracket = 1.0 + std::exp(-2.0 * kPi * F0 * F0 / a2);
    }
    return impulseDensity(p) * kMeanSquareWeight * p.K * p.K / (4.0 * a2) * bracket;
}

double analyticSpectrum(const GaborParams& p, glm::dvec2 f) {
    if (p.window == Window::Smooth) return smoothSpectrum(p, f);
    const double a2 = p.a * p.a;
    const double scale = p.K / (2.0 * a2);
    const double prefactor = impulseDensity(p) * kMeanSquareWeight * scale * scale;
    const double rho = std::sqrt(f.x * f.x + f.y * f.y);
    switch (p.type) {
        case NoiseType::Anisotropic:
            return prefactor *
                   kernelPowerShape(f, p.F0 * glm::dvec2(std::cos(p.w0), std::sin(p.w0)), a2);
        case NoiseType::Isotropic:
            return prefactor * kernelPowerShapeIsotropic(rho, p.F0, a2);
        case NoiseType::BandLimited: break;
    }
    // Band-limited: panels sized to the spectral peak's width (about a / F0 radians in w0,
    // a in F0), so that quadrature resolves it.
    const int panelsF =
        std::clamp(static_cast<int>(std::ceil(4.0 * (p.F0Max - p.F0Min) / p.a)), 1, 64);
    if (coversFullCircle(p.w0Min, p.w0Max)) {
        return prefactor * detail::meanOver(p.F0Min, p.F0Max, panelsF, [&](double F0) {
                   return kernelPowerShapeIsotropic(rho, F0, a2);
               });
    }
    const int panelsW = std::clamp(
        static_cast<int>(std::ceil(2.0 * (p.w0Max - p.w0Min) * std::max(p.F0Max, 1e-12) / p.a)),
        1, 128);
    return prefactor * detail::meanOver(p.F0Min, p.F0Max, panelsF, [&](double F0) {
               return detail::meanOver(p.w0Min, p.w0Max, panelsW, [&](double w) {
                   return kernelPowerShape(f, F0 * glm::dvec2(std::cos(w), std::sin(w)), a2);
               });
           });
}

}  // namespace gabor
