// The smooth window's radial integrals (window_statistics.h): Gauss-Legendre quadrature over the
// kernel's radius of the angular integrals, which are Bessel functions J0, J1, J2 in 2D and
// spherical Bessel functions j0, j1, j2 in 3D (docs/relief.md derives them), tabulated in q.
#include "window_statistics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "quadrature.h"
#include "window.h"

namespace gabor::detail {
namespace {

constexpr double kPi = std::numbers::pi;

// Envelope e(rho) = exp(-pi rho^2) W(rho^2 / rc^2) and its derivative.
struct Envelope {
    double e, de;
};

Envelope envelope(double rho, bool smooth, double rc) {
    const double g = std::exp(-kPi * rho * rho);
    if (!smooth) return {g, -2.0 * kPi * rho * g};
    const double m = std::max(0.0, 1.0 - rho * rho / (rc * rc));
    return {g * m * m, g * m * (-2.0 * kPi * rho * m - 4.0 * rho / (rc * rc))};
}

// Integral over [0, rc] of f(rho), panels enough for oscillations of `cycles` per unit radius.
template <class F>
double radialIntegral(double rc, double cycles, F&& f) {
    const int panels = std::clamp(static_cast<int>(std::ceil(2.0 * cycles * rc)) + 8, 8, 8192);
    return rc * meanOver(0.0, rc, panels, f);
}

// Spherical Bessel functions j0, j1, j2 (series near 0, where the closed forms cancel).
void sphericalBessel(double z, double& j0, double& j1, double& j2) {
    if (z < 0.05) {
        const double z2 = z * z;
        j0 = 1.0 - z2 / 6.0 + z2 * z2 / 120.0;
        j1 = z / 3.0 * (1.0 - z2 / 10.0 + z2 * z2 / 280.0);
        j2 = z2 / 15.0 * (1.0 - z2 / 14.0 + z2 * z2 / 504.0);
        return;
    }
    const double s = std::sin(z), c = std::cos(z);
    j0 = s / z;
    j1 = s / (z * z) - c / z;
    j2 = (3.0 / (z * z) - 1.0) * s / z - 3.0 * c / (z * z);
}

// j1(z) / z, finite at 0.
double j1OverZ(double z) {
    if (z < 0.05) {
        const double z2 = z * z;
        return (1.0 - z2 / 10.0 + z2 * z2 / 280.0) / 3.0;
    }
    return (std::sin(z) / z - std::cos(z)) / (z * z);
}

}  // namespace

double unitWindowRadius() {
    return std::sqrt(static_cast<double>(kWindowExponent) / kPi);
}

KernelMoments2D radialMoments2D(double q, bool smooth, double rc) {
    // Angular integrals (F at angle alpha, b = 4 pi q): the mean of cos(2 phi) is J0(b rho), of
    // yhat yhat^T cos(2 phi) (J0 + J2) I / 2 - J2 Fhat Fhat^T, of yhat sin(2 phi) J1 Fhat.
    const double b = 4.0 * kPi * q;
    KernelMoments2D m;
    m.energy = radialIntegral(rc, 2.0 * q, [&](double rho) {
        const Envelope v = envelope(rho, smooth, rc);
        return kPi * v.e * v.e * (1.0 + std::cyl_bessel_j(0.0, b * rho)) * rho;
    });
    m.c0 = radialIntegral(rc, 2.0 * q, [&](double rho) {
        const Envelope v = envelope(rho, smooth, rc);
        const double z = b * rho;
        return 0.5 * kPi * v.de * v.de *
               (1.0 + std::cyl_bessel_j(0.0, z) + std::cyl_bessel_j(2.0, z)) * rho;
    });
    m.c1 = radialIntegral(rc, 2.0 * q, [&](double rho) {
        const Envelope v = envelope(rho, smooth, rc);
        const double z = b * rho;
        const double J0 = std::cyl_bessel_j(0.0, z), J1 = std::cyl_bessel_j(1.0, z);
        const double J2 = std::cyl_bessel_j(2.0, z);
        return (-kPi * v.de * v.de * J2 + 4.0 * kPi * kPi * kPi * q * q * v.e * v.e * (1.0 - J0) -
                4.0 * kPi * kPi * q * v.e * v.de * J1) *
               rho;
    });
    return m;
}

KernelMoments3D radialMoments3D(double q, bool smooth, double rc) {
    // Over the sphere: the mean of cos(2 phi) is j0(b rho), of yhat yhat^T cos(2 phi)
    // (j1 / z) I - j2 Fhat Fhat^T, of yhat sin(2 phi) j1 Fhat.
    const double b = 4.0 * kPi * q;
    KernelMoments3D m;
    m.energy = radialIntegral(rc, 2.0 * q, [&](double rho) {
        const Envelope v = envelope(rho, smooth, rc);
        double j0, j1, j2;
        sphericalBessel(b * rho, j0, j1, j2);
        return 2.0 * kPi * v.e * v.e * (1.0 + j0) * rho * rho;
    });
    m.d0 = radialIntegral(rc, 2.0 * q, [&](double rho) {
        const Envelope v = envelope(rho, smooth, rc);
        return 2.0 * kPi * v.de * v.de * (1.0 / 3.0 + j1OverZ(b * rho)) * rho * rho;
    });
    m.d1 = radialIntegral(rc, 2.0 * q, [&](double rho) {
        const Envelope v = envelope(rho, smooth, rc);
        double j0, j1, j2;
        sphericalBessel(b * rho, j0, j1, j2);
        return (-2.0 * kPi * v.de * v.de * j2 +
                8.0 * kPi * kPi * kPi * q * q * v.e * v.e * (1.0 - j0) -
                8.0 * kPi * kPi * q * v.e * v.de * j1) *
               rho * rho;
    });
    return m;
}

double radialHankel2D(double nu, bool smooth, double rc) {
    return radialIntegral(rc, nu, [&](double rho) {
        return 2.0 * kPi * envelope(rho, smooth, rc).e *
               std::cyl_bessel_j(0.0, 2.0 * kPi * nu * rho) * rho;
    });
}

namespace {

// Tables of the smooth window's moments at q = i / kPerUnit, i <= kEntries - 1.
constexpr int kPerUnit = 32;
constexpr int kEntries = 16 * kPerUnit + 1;
constexpr double kTableEnd = static_cast<double>(kEntries - 1) / kPerUnit;

struct Tables {
    std::vector<std::array<double, 3>> m2, m3;
    std::vector<double> hankel;
    Tables() : m2(kEntries), m3(kEntries), hankel(kEntries) {
        const double rc = unitWindowRadius();
        for (int i = 0; i < kEntries; ++i) {
            const double q = static_cast<double>(i) / kPerUnit;
            const KernelMoments2D a = radialMoments2D(q, true, rc);
            const KernelMoments3D b = radialMoments3D(q, true, rc);
            m2[i] = {a.energy, a.c0, a.c1};
            m3[i] = {b.energy, b.d0, b.d1};
            hankel[i] = radialHankel2D(q, true, rc);
        }
    }
};

const Tables& tables() {
    static const Tables t;  // built once, thread-safe
    return t;
}

// Catmull-Rom interpolation of column `k` of a table at q in [0, kTableEnd].
template <class Get>
double interpolate(double q, Get&& get) {
    const double x = q * kPerUnit;
    const int i = std::clamp(static_cast<int>(std::floor(x)), 0, kEntries - 2);
    const double t = x - i;
    auto at = [&](int j) {
        // Even continuation below 0: every moment is an even function of q's sign.
        return get(std::clamp(std::abs(j), 0, kEntries - 1));
    };
    const double p0 = at(i - 1), p1 = at(i), p2 = at(i + 1);
    const double p3 = i + 2 < kEntries ? at(i + 2) : 2.0 * p2 - p1;
    return p1 + 0.5 * t *
                    (p2 - p0 +
                     t * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + t * (3.0 * (p1 - p2) + p3 - p0)));
}

}  // namespace

KernelMoments2D smoothMoments2D(double q) {
    q = std::abs(q);
    if (!(q < kTableEnd)) return radialMoments2D(q, true, unitWindowRadius());
    const Tables& t = tables();
    return {interpolate(q, [&](int i) { return t.m2[i][0]; }),
            interpolate(q, [&](int i) { return t.m2[i][1]; }),
            interpolate(q, [&](int i) { return t.m2[i][2]; })};
}

KernelMoments3D smoothMoments3D(double q) {
    q = std::abs(q);
    if (!(q < kTableEnd)) return radialMoments3D(q, true, unitWindowRadius());
    const Tables& t = tables();
    return {interpolate(q, [&](int i) { return t.m3[i][0]; }),
            interpolate(q, [&](int i) { return t.m3[i][1]; }),
            interpolate(q, [&](int i) { return t.m3[i][2]; })};
}

double smoothHankel2D(double nu) {
    nu = std::abs(nu);
    if (!(nu < kTableEnd)) return radialHankel2D(nu, true, unitWindowRadius());
    const Tables& t = tables();
    return interpolate(nu, [&](int i) { return t.hankel[i]; });
}

}  // namespace gabor::detail
