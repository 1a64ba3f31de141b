// The noise and its analytic gradient in one pass, for relief (bump and normal mapping): 2D,
// surface and sliced noise, unfiltered and filtered. Filtering commutes with differentiation,
// so the filtered gradient is the exact gradient of the filtered noise (each filtered kernel is
// still a Gabor kernel, DESIGN.md §4), and costs one sine per kernel more than the value.
#pragma once

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "gabor/filter.h"
#include "gabor/noise.h"
#include "gabor/solid_noise.h"
#include "gabor/surface_geometry.h"
#include "gabor/surface_noise.h"

namespace gabor {

// N and dN/dx at a 2D point (noise units: the gradient is per noise unit).
struct ValueGradient2 {
    float value = 0.0f;
    glm::vec2 gradient{0.0f};
};

// N and its gradient in the tangent plane at a surface point, as a world (noise-space) vector
// orthogonal to the normal: the derivative along a tangent direction e is dot(gradient, e). It
// is the derivative at a fixed normal (and direction field), i.e. on the tangent plane; the
// change of the frame over a curved surface is a second-order effect the bump ignores.
struct ValueGradient3 {
    float value = 0.0f;
    glm::vec3 gradient{0.0f};
};

// Each kernel w K exp(-pi a^2 |d|^2) cos(2 pi F.d), d = x - x_i, has the gradient
//   w K exp(-pi a^2 |d|^2) (-2 pi a^2 d cos(2 pi F.d) - 2 pi F sin(2 pi F.d)),
// and each filtered kernel w K' exp(-pi d^T Q d) cos(2 pi F'.d)
//   w K' exp(-pi d^T Q d) (-2 pi Q d cos(2 pi F'.d) - 2 pi F' sin(2 pi F'.d)).
// The kernels kept are exactly those the value keeps (the same cuts), so `value` is
// evaluate(x) / evaluateFiltered(x) up to float rounding. Unusable points give {0, 0}.
ValueGradient2 evaluateWithGradient(const GaborNoise& noise, glm::vec2 x);  // SIMD
ValueGradient2 evaluateWithGradientScalar(const GaborNoise& noise, glm::vec2 x);

ValueGradient2 evaluateFilteredWithGradient(const GaborNoise& noise, glm::vec2 x,
                                            const FootprintFilter& footprint);  // SIMD
ValueGradient2 evaluateFilteredWithGradientScalar(const GaborNoise& noise, glm::vec2 x,
                                                  const FootprintFilter& footprint);
ValueGradient2 evaluateFilteredWithGradient(const GaborNoise& noise, glm::vec2 x,
                                            const glm::mat2& J, const FilterOptions& options = {});

// Surface noise (SurfaceNoise::evaluate / evaluateFiltered) with its tangent-plane gradient.
ValueGradient3 evaluateWithGradient(const SurfaceNoise& noise, const SurfacePoint& s);  // SIMD
ValueGradient3 evaluateWithGradientScalar(const SurfaceNoise& noise, const SurfacePoint& s);
ValueGradient3 evaluateFilteredWithGradient(const SurfaceNoise& noise, const SurfacePoint& s,
                                            glm::vec3 dpdx, glm::vec3 dpdy,
                                            const FilterOptions& options = {});  // SIMD
ValueGradient3 evaluateFilteredWithGradientScalar(const SurfaceNoise& noise, const SurfacePoint& s,
                                                  glm::vec3 dpdx, glm::vec3 dpdy,
                                                  const FilterOptions& options = {});

// Sliced solid noise (SolidNoise::evaluateSliced) with its tangent-plane gradient; a zero
// footprint gives the solid noise and the tangential part of its 3D gradient.
ValueGradient3 evaluateSlicedWithGradient(const SolidNoise& noise, const SurfacePoint& s,
                                          glm::vec3 dpdx, glm::vec3 dpdy,
                                          const FilterOptions& options = {});  // SIMD
ValueGradient3 evaluateSlicedWithGradientScalar(const SolidNoise& noise, const SurfacePoint& s,
                                                glm::vec3 dpdx, glm::vec3 dpdy,
                                                const FilterOptions& options = {});

}  // namespace gabor
