// Closed-form covariance of the noise's gradient, unfiltered and filtered: what relief needs to
// know how much slope a footprint filters away (the roughness transfer), and what the tests hold
// the computed gradients' sample covariance against.
#pragma once

#include <glm/mat2x2.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "gabor/params.h"
#include "gabor/solid_noise.h"

namespace gabor {

// Cov(grad N) of the untruncated 2D noise, filtered by the footprint J (J = 0: unfiltered):
//   4 pi^2 lambda E[w^2] E_F[ integral of grad g' grad g'^T ], which from the spectrum of one
// filtered kernel g' = K' exp(-pi x^T Q x) cos(2 pi F'.x) is
//   K'^2 / (4 sqrt(det Q)) (F' F'^T + (1 + exp(-2 pi F'^T P F')) Q / (4 pi)),
// unfiltered (Q = I / a^2, F' = F, K' = K): K^2 / (4 a^2) (F F^T + (1 + exp(-2 pi F0^2 / a^2))
// a^2 I / (4 pi)). Averaged over the noise's frequencies by quadrature (exact for anisotropic
// noise). Non-finite input gives 0.
// These are the untruncated kernels' figures. The evaluators cut each kernel at 5% of its peak,
// which removes 0.25% of the frequency part of the gradient's energy (as of the value's) but more
// of the envelope part (-2 pi a^2 d cos): (1 + 2 ln 20) / 400 = 1.7% in 2D and the surface's plane,
// Gamma(5/2, 2 ln 20) / Gamma(5/2) = 3.5% for solid kernels. The envelope part is a^2 / (4 pi F0^2)
// of the total (6% at F0 / a = 1.25), so the computed gradients' variance is 0.3 to 0.5% below
// these for such noise, more for low frequencies or sliced kernels whose F is nearly normal.
glm::dmat2 analyticGradientCovariance(const GaborParams& params,
                                      const glm::dmat2& J = glm::dmat2(0.0),
                                      double sigmaPixels = 0.5);

// trace(analyticGradientCovariance(params, J, sigmaPixels)), cheaper (what the renderer's
// roughness transfer needs per hit): G and M are functions of one matrix B and share its
// eigenvectors, so over a whole circle of orientations each quadratic form of F is
// F0^2 (mean + half-difference cos 2w), and the angular mean is closed, through the scaled
// Bessel functions I0 and I1. Anisotropic noise is a single term; band-limited noise over a full
// circle takes quadrature in F0 only; a partial w0 range falls back to the full quadrature.
double analyticGradientVarianceTrace(const GaborParams& params,
                                     const glm::dmat2& J = glm::dmat2(0.0),
                                     double sigmaPixels = 0.5);

// Surface noise on a plane of normal n: the 2D covariance in the plane's frame (t along the
// direction field's tangential part for oriented modes), scaled as analyticSurfaceVariance, as a
// world tensor T C T^T (T = [t b]) so that it does not depend on the frame. Zero footprint:
// unfiltered.
glm::dmat3 analyticSurfaceGradientCovariance(const GaborParams& params, glm::dvec3 n,
                                             glm::dvec3 direction, glm::dvec3 dpdx, glm::dvec3 dpdy,
                                             double sigmaPixels = 0.5);

// The trace of analyticSurfaceGradientCovariance, by analyticGradientVarianceTrace in the
// plane's frame.
double analyticSurfaceGradientVarianceTrace(const GaborParams& params, glm::dvec3 n,
                                            glm::dvec3 direction, glm::dvec3 dpdx, glm::dvec3 dpdy,
                                            double sigmaPixels = 0.5);

// Sliced solid noise on a plane of normal n: each kernel's tangential frequency F_t, the cross
// term weighted by exp(-2 pi F_n^2 / a^2) as in analyticSlicedVariance, averaged over the sphere.
glm::dmat3 analyticSlicedGradientCovariance(const SolidParams& params, glm::dvec3 n,
                                            glm::dvec3 dpdx, glm::dvec3 dpdy,
                                            double sigmaPixels = 0.5);

}  // namespace gabor
