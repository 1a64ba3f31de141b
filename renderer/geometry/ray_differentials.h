// Ray differentials (Igehy 1999; DESIGN section 6): camera rays carry the change of origin and
// direction for +1 pixel in x and y, a hit turns them into dp/dx, dp/dy and the uv Jacobian of
// each UV set (what filtered textures need), and specular bounces transfer them exactly.
#pragma once

#include <cstdint>

#include <glm/mat2x2.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "scene/scene.h"
#include "geometry/surface.h"

namespace gabortrace {

// A ray and its derivatives with respect to the film position (per pixel).
struct RayDifferential {
    glm::vec3 origin{0.0f}, direction{0.0f, 0.0f, -1.0f};  // direction unit length
    glm::vec3 dOdx{0.0f}, dOdy{0.0f};                      // d(origin)/d(pixel x, y)
    glm::vec3 dDdx{0.0f}, dDdy{0.0f};                      // d(direction)/d(pixel x, y)
};

// The camera ray through film position `film` (pixels from the top-left corner, as
// RenderCamera::generateRay) with its analytic derivatives, for perspective and
// orthographic glTF cameras. Origin and direction equal RenderCamera's.
RayDifferential cameraRayDifferential(const Camera& camera, int width, int height,
                                      glm::vec2 film);

// Scales the derivatives (not the ray): with n samples per pixel each sample stands for a
// smaller part of the pixel, by max(1/8, 1/sqrt(n)) (the clamp keeps some filtering so very
// high sample counts still converge to the box-filtered texture, not to point samples).
float differentialScaleForSamples(int samplesPerPixel);
void scaleDifferentials(RayDifferential& ray, float scale);

// What a texture lookup is given: the point, the shading frame, uv per set and how they
// change per pixel. J[set] columns are d(uv)/dx and d(uv)/dy (uv units per pixel).
struct TextureContext {
    glm::vec3 p{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f}, tangent{1.0f, 0.0f, 0.0f}, bitangent{0.0f, 1.0f, 0.0f};
    glm::vec2 uv[2]{};
    glm::mat2 J[2]{glm::mat2(0.0f), glm::mat2(0.0f)};
    // False when the set is absent or its uv triangle is degenerate (zero area in uv): then
    // J is 0 and lookups are unfiltered.
    bool jacobianValid[2]{false, false};
    glm::vec3 dpdx{0.0f}, dpdy{0.0f};
    // Shading-normal derivatives (from the triangle's vertex normals) for specular transfer.
    glm::vec3 dndx{0.0f}, dndy{0.0f};
    bool hasDifferentials = false;  // false when the ray is parallel to the surface
};

// Builds the context at `sp` (from SurfaceGeometry::at for `ray`) of `scene`: dp/dx, dp/dy
// by intersecting the offset rays with the tangent plane, then least squares against the
// triangle's dp/du, dp/dv for each UV set. Never produces NaN: degenerate cases give zeros.
TextureContext textureContext(const Scene& scene, const SurfacePoint& sp,
                              const RayDifferential& ray);

// J of a texture read through KHR_texture_transform: its linear part times J.
glm::mat2 transformJacobian(const glm::mat3& uvTransform, const glm::mat2& J);

// The ray leaving `ctx.p` along the mirror direction of `ray` about the shading normal, with
// its differentials transferred exactly (Igehy's formula with the normal-derivative term).
RayDifferential reflectDifferential(const RayDifferential& ray, const TextureContext& ctx);
// Refraction with relative index eta = n_incident / n_transmitted; returns false (leaving
// `out` untouched) at total internal reflection.
bool refractDifferential(const RayDifferential& ray, const TextureContext& ctx, float eta,
                         RayDifferential& out);

// After a rough or diffuse bounce the exact transfer is meaningless (the new direction does
// not depend smoothly on the pixel). Approximation (ray cones, Akenine-Moller et al. 2019):
// the new ray keeps the footprint it arrived with at ctx.p (dp/dx, dp/dy as origin
// derivatives) and spreads it by the camera's pixel spread angle widened by the lobe width,
// spread = cameraSpread + roughness^2 (the GGX alpha, about the lobe's angular radius).
// The direction derivatives are perpendicular to `newDirection`, along the old footprint.
RayDifferential roughBounceDifferential(const TextureContext& ctx, const glm::vec3& newOrigin,
                                        const glm::vec3& newDirection, float cameraSpread,
                                        float roughness);
// The camera's spread angle per pixel (radians): 2 tan(yfov/2) / height for perspective,
// 0 for orthographic.
float cameraSpreadAngle(const Camera& camera, int height);

// The length of the major axis of the footprint J * sigma (the columns of J scaled by
// sigma): the larger singular value. What the "footprint" AOV records.
float footprintMajorAxis(const glm::mat2& J, float sigma);

}  // namespace gabortrace
