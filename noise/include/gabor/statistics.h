// Closed-form second-order statistics of Gabor noise: variance and power spectrum.
// These are what the tests and the CLI's spectrum view compare measurements against
// (DESIGN.md §3; note the minus sign in the variance's exponent).
#pragma once

#include <glm/vec2.hpp>

#include "gabor/params.h"

namespace gabor {

// Impulse density lambda = impulses per kernel / (pi r^2).
double impulseDensity(const GaborParams& params);

// sigma^2 = lambda E[w^2] K^2/(4a^2) (1 + exp(-2 pi F0^2 / a^2)), with E[w^2] = 1/3;
// band-limited noise averages the bracket over F0 uniform in [F0min, F0max] (exactly, by erf).
// Window::Smooth: lambda E[w^2] K^2 / a^2 E_F[E(|F| / a)], E the windowed kernel's energy at
// a = 1, a radial integral (quadrature, tabulated in |F| / a; docs/relief.md).
double analyticVariance(const GaborParams& params);

// S(f) = lambda E[w^2] |G(f)|^2 at frequency f (cycles per noise unit), averaged over the
// distribution of the frequency vector F: exact for anisotropic and isotropic noise
// (the latter through a scaled Bessel I0), Gauss-Legendre quadrature for band-limited noise.
// Window::Smooth: the windowed envelope's Hankel transform (tabulated) in place of the Gaussian's,
// its average over orientations by quadrature.
double analyticSpectrum(const GaborParams& params, glm::dvec2 f);

// exp(-|x|) I0(x), the exponentially scaled modified Bessel function of order 0.
double besselI0Scaled(double x);

}  // namespace gabor
