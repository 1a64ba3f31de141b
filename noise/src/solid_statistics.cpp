// Closed-form variance of solid noise and of sliced solid noise (unfiltered and filtered) on a
// plane: what the tests hold the evaluators against and what a renderer normalises by.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "gabor/solid_noise.h"
#include "gabor/statistics.h"
#include "solid_internal.h"
#include "quadrature.h"
#include "window_statistics.h"

namespace gabor {
namespace {

constexpr double kPi = std::numbers::pi;

bool finite3(glm::dvec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A symmetric 2x2 form X as F^T X F = |F|^2 (half + amp cos(2 psi - phase)) at angle psi.
struct Form {
    double xx, xy, yy;
    double at(glm::dvec2 f) const { return xx * f.x * f.x + 2.0 * xy * f.x * f.y + yy * f.y * f.y; }
    double half() const { return 0.5 * (xx + yy); }
    double amplitude() const { return std::hypot(0.5 * (xx - yy), xy); }
};

// Mean over the azimuth of F (|F| = rho, uniform angle) of exp(-2 pi F^T X F), by the Bessel I0.
double circleMean(const Form& X, double rho) {
    const double z = 2.0 * kPi * rho * rho * X.amplitude();
    return std::exp(-2.0 * kPi * rho * rho * X.half() + z) * besselI0Scaled(z);
}

double solidDensity(const GaborParams& p) {
    const double r = kernelRadius(p.a);
    return p.impulsesPerKernel / (4.0 / 3.0 * kPi * r * r * r);
}

}  // namespace

namespace detail {

double frequencyBracket(const GaborParams& p) {
    const double a2 = p.a * p.a;
    if (p.type == NoiseType::BandLimited && p.F0Max > p.F0Min) {
        // Mean of exp(-2 pi F0^2 / a^2) for F0 uniform in the range, by erf.
        const double c = std::sqrt(2.0 * kPi) / p.a;
        return 1.0 + (p.a / (2.0 * std::numbers::sqrt2)) *
                         (std::erf(c * p.F0Max) - std::erf(c * p.F0Min)) / (p.F0Max - p.F0Min);
    }
    const double F0 = p.type == NoiseType::BandLimited ? p.F0Min : p.F0;
    return 1.0 + std::exp(-2.0 * kPi * F0 * F0 / a2);
}

}  // namespace detail

double analyticSolidVariance(const SolidParams& sp) {
    const GaborParams& p = sp.noise;
    const double a2 = p.a * p.a;
    if (p.window == Window::Smooth) {
        // lambda E[w^2] K^2 / a^3 E_F[E(|F| / a)], E the windowed 3D kernel's energy at a = 1.
        auto energy = [&](double F0) { return detail::smoothMoments3D(F0 / p.a).energy; };
        double mean = energy(p.type == NoiseType::BandLimited ? p.F0Min : p.F0);
        if (p.type == NoiseType::BandLimited && p.F0Max > p.F0Min) {
            const int panels = std::clamp(
                static_cast<int>(std::ceil(8.0 * (p.F0Max - p.F0Min) / p.a)) + 1, 1, 256);
            mean = detail::meanOver(p.F0Min, p.F0Max, panels, energy);
        }
        return solidDensity(p) / 3.0 * p.K * p.K * mean / (a2 * p.a);
    }
    // lambda E[w^2] int K^2 exp(-2 pi a^2 |d|^2) cos^2(2 pi F.d) d^3d, the integral being
    // K^2 (2 a^2)^(-3/2) (1 + exp(-2 pi |F|^2 / a^2)) / 2.
    return solidDensity(p) / 3.0 * p.K * p.K * detail::frequencyBracket(p) /
           (2.0 * std::pow(2.0 * a2, 1.5));
}

double analyticSlicedVariance(const SolidParams& sp, glm::dvec3 n, glm::dvec3 dpdx,
                              glm::dvec3 dpdy, double sigmaPixels) {
    const GaborParams& p = sp.noise;
    const double ln = glm::length(n);
    if (!finite3(n) || !(ln > 0.0) || !std::isfinite(ln) || !finite3(dpdx) || !finite3(dpdy) ||
        !std::isfinite(sigmaPixels)) {
        return 0.0;
    }
    const glm::dvec3 nh = n / ln;
    const TangentFrame tf = tangentFrame(glm::vec3(nh));
    // An exactly orthonormal frame in double (the float one is only nearly so).
    const glm::dvec3 t = glm::normalize(glm::dvec3(tf.t) - glm::dot(glm::dvec3(tf.t), nh) * nh);
    const glm::dvec3 b = glm::cross(nh, t);
    const glm::dmat2 J(glm::dot(dpdx, t), glm::dot(dpdx, b), glm::dot(dpdy, t), glm::dot(dpdy, b));

    // The 2D filter's matrices (filter.h): B = 2 pi sigma^2 J J^T, N = I + a^2 B, G = N^-1,
    // M = G B.
    const double a2 = p.a * p.a;
    const glm::dmat2 B = 2.0 * kPi * sigmaPixels * sigmaPixels * (J * glm::transpose(J));
    const double nxx = 1.0 + a2 * B[0][0], nyy = 1.0 + a2 * B[1][1];
    const double nxy = a2 * 0.5 * (B[1][0] + B[0][1]);
    const double detN = nxx * nyy - nxy * nxy;
    if (!std::isfinite(detN) || !(detN > 0.0)) return 0.0;
    const glm::dmat2 G = glm::dmat2(nyy, -nxy, -nxy, nxx) / detN;
    const glm::dmat2 Mm = G * B;
    const Form M{Mm[0][0], 0.5 * (Mm[1][0] + Mm[0][1]), Mm[1][1]};
    const Form MG{M.xx + G[0][0] / a2, M.xy + 0.5 * (G[1][0] + G[0][1]) / a2, M.yy + G[1][1] / a2};

    // One kernel's share: exp(-2 pi F_t^T M F_t) (1 + exp(-2 pi F_n^2 / a^2) exp(-2 pi F_t^T G
    // F_t / a^2)), the second term being the cos^2's oscillating half, with the phase 2 pi F_n h
    // integrated against the weight in h.
    if (p.window == Window::Smooth) {
        // Each kernel exp(-2 pi F_t^T M F_t) E(q), E the windowed 3D kernel's energy and q^2 =
        // (F_t^T G F_t + F_n^2) / a^2: the filtered kernel in its envelope's metric, where the
        // window is spherical. Orientations over the sphere by quadrature (no Bessel shortcut).
        const glm::dmat2 Gs = G;
        auto term = [&](glm::dvec2 Ft, double Fn) {
            const double q2 = (glm::dot(Ft, Gs * Ft) + Fn * Fn) / a2;
            return std::exp(-2.0 * kPi * M.at(Ft)) *
                   detail::smoothMoments3D(std::sqrt(std::max(0.0, q2))).energy;
        };
        double smoothMean;
        if (p.type == NoiseType::Anisotropic) {
            const glm::dvec3 F = p.F0 * glm::normalize(sp.direction);
            smoothMean = term(glm::dvec2(glm::dot(F, t), glm::dot(F, b)), glm::dot(F, nh));
        } else {
            const double fLo = p.type == NoiseType::BandLimited ? p.F0Min : p.F0;
            const double fHi = p.type == NoiseType::BandLimited ? p.F0Max : p.F0;
            const int panelsZ =
                std::clamp(static_cast<int>(std::ceil(4.0 * fHi / p.a)) + 4, 4, 256);
            const int panelsF =
                std::clamp(static_cast<int>(std::ceil(8.0 * (fHi - fLo) / p.a)) + 1, 1, 128);
            const double zMax = 2.0 * kPi * fHi * fHi * M.amplitude();
            const int panelsW = std::clamp(
                static_cast<int>(std::ceil(4.0 * kPi * (1.0 + std::sqrt(zMax)))) + 4, 8, 256);
            smoothMean = detail::meanOver(fLo, fHi, panelsF, [&](double f) {
                return detail::meanOver(0.0, 1.0, panelsZ, [&](double z) {
                    const double rho = f * std::sqrt(std::max(0.0, 1.0 - z * z));
                    return detail::meanOver(0.0, 2.0 * kPi, panelsW, [&](double w) {
                        return term(rho * glm::dvec2(std::cos(w), std::sin(w)), f * z);
                    });
                });
            });
        }
        return solidDensity(p) / 3.0 * p.K * p.K * smoothMean / (a2 * p.a * std::sqrt(detN));
    }
    double mean = 0.0;
    if (p.type == NoiseType::Anisotropic) {
        const glm::dvec3 F = p.F0 * glm::normalize(sp.direction);
        const glm::dvec2 Ft(glm::dot(F, t), glm::dot(F, b));
        const double Fn = glm::dot(F, nh);
        mean = std::exp(-2.0 * kPi * M.at(Ft)) +
               std::exp(-2.0 * kPi * Fn * Fn / a2) * std::exp(-2.0 * kPi * MG.at(Ft));
    } else {
        // F = |F| v with v uniform on the sphere: z = v.n uniform in [-1, 1] (even integrand, so
        // [0, 1]), the azimuth by circleMean. Panels resolve exp(-2 pi |F|^2 z^2 / a^2).
        const double fLo = p.type == NoiseType::BandLimited ? p.F0Min : p.F0;
        const double fHi = p.type == NoiseType::BandLimited ? p.F0Max : p.F0;
        const int panelsZ = std::clamp(static_cast<int>(std::ceil(4.0 * fHi / p.a)) + 4, 4, 256);
        const int panelsF =
            std::clamp(static_cast<int>(std::ceil(8.0 * (fHi - fLo) / p.a)) + 1, 1, 128);
        mean = detail::meanOver(fLo, fHi, panelsF, [&](double f) {
            return detail::meanOver(0.0, 1.0, panelsZ, [&](double z) {
                const double rho = f * std::sqrt(std::max(0.0, 1.0 - z * z));
                const double fn = f * z;
                return circleMean(M, rho) +
                       std::exp(-2.0 * kPi * fn * fn / a2) * circleMean(MG, rho);
            });
        });
    }
    return solidDensity(p) * p.K * p.K * mean /
           (12.0 * std::numbers::sqrt2 * p.a * a2 * std::sqrt(detN));
}

}  // namespace gabor
