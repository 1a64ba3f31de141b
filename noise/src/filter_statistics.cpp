// Second-order statistics of filtered Gabor noise: its variance and power spectrum for a given
// footprint, the closed forms that tests and experiments hold filtered evaluation against.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "gabor/filter.h"
#include "gabor/statistics.h"
#include "quadrature.h"
#include "window_statistics.h"

namespace gabor {
namespace {

constexpr double kPi = std::numbers::pi;

bool allFinite(const glm::dmat2& m) {
    return std::isfinite(m[0][0]) && std::isfinite(m[0][1]) && std::isfinite(m[1][0]) &&
           std::isfinite(m[1][1]);
}

// A symmetric 2x2 matrix X as F^T X F = |F|^2 (half + amp cos(2 w - phase)) for F at angle w.
struct AngularForm {
    double xx, xy, yy;
    double at(double F0, double w) const {
        const double c = std::cos(w), s = std::sin(w);
        return F0 * F0 * (xx * c * c + 2.0 * xy * c * s + yy * s * s);
    }
    double half() const { return 0.5 * (xx + yy); }
    double amplitude() const { return std::hypot(0.5 * (xx - yy), xy); }
};

// Mean of exp(-2 pi F^T X F) over the orientation w of F uniform on the whole circle, |F| = F0:
// exp(-2 pi F0^2 half) I0(2 pi F0^2 amp), written with the scaled Bessel function to stay finite.
double circleMean(const AngularForm& X, double F0) {
    const double z = 2.0 * kPi * F0 * F0 * X.amplitude();
    return std::exp(-2.0 * kPi * F0 * F0 * X.half() + z) * besselI0Scaled(z);
}

// E_F[exp(-2 pi F^T X F)] over the noise's distribution of frequency vectors.
double meanOverFrequencies(const GaborParams& p, const AngularForm& X) {
    switch (p.type) {
        case NoiseType::Anisotropic: return std::exp(-2.0 * kPi * X.at(p.F0, p.w0));
        case NoiseType::Isotropic: return circleMean(X, p.F0);
        case NoiseType::BandLimited: break;
    }
    // Panels sized to the integrand's sharpest feature: in F0 a Gaussian of width about
    // 1 / sqrt(2 pi (half + amp)), in w a peak of width about 1 / sqrt(2 pi F0^2 amp).
    const double curvature = 2.0 * kPi * (X.half() + X.amplitude());
    const int panelsF = std::clamp(
        static_cast<int>(std::ceil(2.0 * (p.F0Max - p.F0Min) * std::sqrt(curvature) + 1.0)), 1,
        512);
    if (p.w0Max - p.w0Min >= 2.0 * kPi * (1.0 - 1e-12)) {
        return detail::meanOver(p.F0Min, p.F0Max, panelsF,
                                [&](double F0) { return circleMean(X, F0); });
    }
    const double zMax = 2.0 * kPi * p.F0Max * p.F0Max * X.amplitude();
    const int panelsW = std::clamp(
        static_cast<int>(std::ceil(2.0 * (p.w0Max - p.w0Min) * (1.0 + std::sqrt(zMax)))), 1, 512);
    return detail::meanOver(p.F0Min, p.F0Max, panelsF, [&](double F0) {
        return detail::meanOver(p.w0Min, p.w0Max, panelsW,
                        [&](double w) { return std::exp(-2.0 * kPi * X.at(F0, w)); });
    });
}

}  // namespace

namespace detail {

double smoothFilteredEnergy(const GaborParams& p, const glm::dmat2& J, double sigmaPixels,
                            int dims) {
    const glm::dmat2 S = footprintCovariance(J, sigmaPixels);
    if (!allFinite(S) || !std::isfinite(sigmaPixels)) return 0.0;
    const double a2 = p.a * p.a;
    const glm::dmat2 B = 2.0 * kPi * S;
    const double nxx = 1.0 + a2 * B[0][0], nyy = 1.0 + a2 * B[1][1];
    const double nxy = a2 * 0.5 * (B[1][0] + B[0][1]);
    const double detN = nxx * nyy - nxy * nxy;
    if (!std::isfinite(detN) || !(detN > 0.0)) return 0.0;
    const glm::dmat2 G = glm::dmat2(nyy, -nxy, -nxy, nxx) / detN;
    const glm::dmat2 M = G * B;
    const AngularForm m{M[0][0], 0.5 * (M[1][0] + M[0][1]), M[1][1]};
    const AngularForm g{G[0][0] / a2, 0.5 * (G[1][0] + G[0][1]) / a2, G[1][1] / a2};
    auto at = [&](double F0, double w) {
        const double q = std::sqrt(g.at(F0, w));
        const double e = dims == 2 ? smoothMoments2D(q).energy : smoothMoments3D(q).energy;
        return std::exp(-2.0 * kPi * m.at(F0, w)) * e;
    };
    double mean;
    if (p.type == NoiseType::Anisotropic) {
        mean = at(p.F0, p.w0);
    } else {
        const double fLo = p.type == NoiseType::BandLimited ? p.F0Min : p.F0;
        const double fHi = p.type == NoiseType::BandLimited ? p.F0Max : p.F0;
        const bool full =
            p.type == NoiseType::Isotropic || p.w0Max - p.w0Min >= 2.0 * kPi * (1.0 - 1e-12);
        const double wLo = full ? 0.0 : p.w0Min, wHi = full ? 2.0 * kPi : p.w0Max;
        // As meanOverFrequencies: the exponent's peak in w, and E's features in |F| (a / 8).
        const double zMax = 2.0 * kPi * fHi * fHi * m.amplitude();
        const int panelsW = std::clamp(
            static_cast<int>(std::ceil(2.0 * (wHi - wLo) * (1.0 + std::sqrt(zMax)))) + 4, 4, 512);
        const double curvature = 2.0 * kPi * (m.half() + m.amplitude());
        const int panelsF =
            std::clamp(static_cast<int>(std::ceil(2.0 * (fHi - fLo) * std::sqrt(curvature) +
                                                  8.0 * (fHi - fLo) / p.a)) +
                           1,
                       1, 256);
        mean = meanOver(fLo, fHi, panelsF, [&](double F0) {
            return meanOver(wLo, wHi, panelsW, [&](double w) { return at(F0, w); });
        });
    }
    return p.K * p.K * mean / (std::pow(p.a, dims) * std::sqrt(detN));
}

}  // namespace detail

double analyticFilteredVariance(const GaborParams& p, const glm::dmat2& J, double sigmaPixels) {
    if (p.window == Window::Smooth) {
        // The smooth window of each filtered kernel's own 5% ellipse (docs/relief.md).
        return impulseDensity(p) / 3.0 * detail::smoothFilteredEnergy(p, J, sigmaPixels, 2);
    }
    const glm::dmat2 S = footprintCovariance(J, sigmaPixels);
    if (!allFinite(S)) return 0.0;  // filtered evaluation returns the mean there
    const double a2 = p.a * p.a;
    const double detJ = J[0][0] * J[1][1] - J[1][0] * J[0][1];
    const double detB = std::pow(2.0 * kPi * sigmaPixels * sigmaPixels * detJ, 2.0);
    const glm::dmat2 B = 2.0 * kPi * S;
    const double detN = 1.0 + a2 * (B[0][0] + B[1][1]) + a2 * a2 * detB;
    if (!std::isfinite(detN)) return 0.0;
    // G = (I + a^2 B)^-1 = Q / a^2 and M = G B, as in filter_kernel.cpp.
    const double nxx = 1.0 + a2 * B[0][0], nyy = 1.0 + a2 * B[1][1], nxy = a2 * B[1][0];
    const glm::dmat2 G = glm::dmat2(nyy, -nxy, -nxy, nxx) / detN;
    const glm::dmat2 M = G * B;
    const AngularForm m{M[0][0], 0.5 * (M[1][0] + M[0][1]), M[1][1]};
    // F'^T P F' = F^T Q F / a^4 = F^T G F / a^2.
    const AngularForm mg{m.xx + G[0][0] / a2, m.xy + G[1][0] / a2, m.yy + G[1][1] / a2};
    const double bracket = meanOverFrequencies(p, m) + meanOverFrequencies(p, mg);
    // lambda E[w^2] K'^2 / (4 sqrt(det Q)) with K'^2 = K^2 exp(-2 pi F^T M F) / det N and
    // sqrt(det Q) = a^2 / sqrt(det N).
    return impulseDensity(p) / 3.0 * p.K * p.K / (4.0 * a2 * std::sqrt(detN)) * bracket;
}

double filteredSpectrum(const GaborParams& p, glm::dvec2 f, const glm::dmat2& J,
                        double sigmaPixels) {
    const glm::dmat2 S = footprintCovariance(J, sigmaPixels);
    if (!allFinite(S)) return 0.0;
    const double fSf = S[0][0] * f.x * f.x + (S[1][0] + S[0][1]) * f.x * f.y + S[1][1] * f.y * f.y;
    // |G_filter(f)|^2 = exp(-4 pi^2 f^T Sigma_f f).
    return analyticSpectrum(p, f) * std::exp(-4.0 * kPi * kPi * fSf);
}

}  // namespace gabor
