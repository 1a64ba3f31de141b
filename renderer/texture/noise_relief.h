// Relief from Gabor noise (a noise with output {"height": h} on normalTexture, docs/relief.md):
// the slope of the height field H = h N / sigma at a shading point, from the noise's analytic
// gradient (filtered by the pixel footprint under --texture-filter analytic), and the slope
// variance that the footprint filtered away, which the material adds to its roughness.
#pragma once

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "texture/noise_texture.h"

namespace gabortrace {

// Slopes are in noise units of height per noise unit of run (dimensionless), so the relief keeps
// its shape whatever the noise's scale on the surface, as a normal map does.
struct NoiseSlope {
    // uv space: (dH/du, dH/dv) with u, v measured in noise units (the uv-to-noise map's linear
    // part L, divided by sqrt |det L| so that an isotropic uvScale does not change the slopes).
    glm::vec2 uv{0.0f};
    // The 3D spaces: the tangent-plane gradient of H, in the definition's coordinates (object or
    // world), perpendicular to the normal the noise was evaluated with.
    glm::vec3 tangent{0.0f};
    // trace(Cov_unfiltered - Cov_filtered) of the slope (>= 0): twice the per-axis slope variance
    // that filtering removed at this footprint, what alpha^2 gains (the roughness transfer). 0
    // unfiltered, when not asked for, and in the sliced and solid spaces (see docs/relief.md).
    float removedVariance = 0.0f;
    // trace(Cov_filtered) of the slope: the variance the bumped normal still carries (the
    // unfiltered one's under None), what masks it as a microsurface
    // (shading/relief_microsurface.h). 0 when not asked for, and in the sliced and solid spaces.
    float resolvedVariance = 0.0f;
};

// uv space. uvJacobian is d(uv)/d(pixel); Analytic filtering uses it, None evaluates at uv.
NoiseSlope reliefSlope(const NoiseTexture& noise, glm::vec2 uv, const glm::mat2& uvJacobian,
                       TextureFilter filter, float sigmaPixels, bool withVariances);
// The 3D spaces, at g (as NoiseTexture::value(g, ...)).
NoiseSlope reliefSlope(const NoiseTexture& noise, const NoiseGeometry& g, TextureFilter filter,
                       float sigmaPixels, bool withVariances);

// The bumped unit normal of a height field with tangent-plane slope vector `slope` (a tangent
// vector, the gradient of H) over unit normal n: normalize(n - slope). Never NaN: a slope that
// is not finite gives n.
glm::vec3 bumpedNormal(glm::vec3 n, glm::vec3 slope);

}  // namespace gabortrace
