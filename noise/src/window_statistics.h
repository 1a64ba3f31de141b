// Second-order moments of one smooth-windowed kernel (internal to noise/), the radial integrals
// that replace the Gaussian's closed forms in the statistics when Window::Smooth is chosen. In
// units where a = 1 (the kernel exp(-pi |y|^2) W(|y|^2 / rc^2) cos(2 pi F.y), rc^2 = ln 20 / pi,
// |F| = q): a kernel of width a scales them by 1 / a^2 (2D) or 1 / a^3 (3D), a filtered kernel's
// by its envelope's metric (docs/relief.md, "Smooth window").
#pragma once

#include <glm/mat2x2.hpp>

#include "gabor/params.h"

namespace gabor::detail {

// 2D: energy = integral of g^2, and the integral of grad g grad g^T = c0 I + c1 F F^T / q^2.
struct KernelMoments2D {
    double energy = 0.0, c0 = 0.0, c1 = 0.0;
};

// 3D: energy = integral of g^2 over space, and the integral of grad g grad g^T = d0 I + d1 F F^T
// / q^2 (its tangent-plane block for surface and sliced kernels).
struct KernelMoments3D {
    double energy = 0.0, d0 = 0.0, d1 = 0.0;
};

// The smooth window's moments at frequency q, from a table built on first use (cubic
// interpolation, relative error below 1e-5; beyond the table, direct quadrature).
KernelMoments2D smoothMoments2D(double q);
KernelMoments3D smoothMoments3D(double q);
// The 2D Hankel transform of the smooth envelope, 2 pi integral of e(rho) J0(2 pi nu rho) rho:
// the kernel's Fourier transform is (K / 2) (H(|f - F|) + H(|f + F|)).
double smoothHankel2D(double nu);

// Direct quadrature of the same moments for the envelope exp(-pi rho^2) W cut at rho = rc, W the
// smooth window (smooth) or 1: with smooth false and rc large, the Gaussian's closed forms
// (what the tests check the quadrature against).
KernelMoments2D radialMoments2D(double q, bool smooth, double rc);
KernelMoments3D radialMoments3D(double q, bool smooth, double rc);
double radialHankel2D(double nu, bool smooth, double rc);

// rc at a = 1: sqrt(ln 20 / pi).
double unitWindowRadius();

// E_F[integral of g'^2] / E[w^2] of the smooth-windowed filtered kernels of noise p at footprint
// J (J = 0: unfiltered): K^2 / (a^dims sqrt(det N)) E_F[exp(-2 pi F^T M F) E(q)], q^2 = F^T G F /
// a^2, E the 2D (dims 2: plane kernels) or 3D (dims 3: surface kernels, whose window is spherical)
// energy. 0 for non-finite input. (filter_statistics.cpp)
double smoothFilteredEnergy(const GaborParams& p, const glm::dmat2& J, double sigmaPixels,
                            int dims);

}  // namespace gabor::detail
