// Surface points: everything shading needs at a ray hit, reconstructed from the Scene
// (world position, geometric and interpolated normals, texture coordinates, vertex colour,
// tangent), with the normals turned to face the incoming ray (every surface is shaded on
// both sides).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat2x2.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "geometry/embree_scene.h"
#include "scene/scene.h"

namespace gabortrace {

struct TextureContext;  // ray_differentials.h

struct SurfacePoint {
    glm::vec3 position{0.0f};
    glm::vec3 geometricNormal{0.0f, 0.0f, 1.0f};  // unit, facing the incoming ray
    glm::vec3 shadingNormal{0.0f, 0.0f, 1.0f};    // unit, same side as geometricNormal
    glm::vec2 uv[2]{};
    // d(uv)/d(pixel) per set from ray differentials (columns x, y); zero = unfiltered lookups.
    glm::mat2 uvJacobian[2]{glm::mat2(0.0f), glm::mat2(0.0f)};
    glm::vec4 color{1.0f};
    glm::vec4 tangent{0.0f};  // world xyz + handedness; zero when the mesh has none
    // From TEXCOORD_0, filled only where a normal map has no tangents to go with it.
    glm::vec3 dpdu{0.0f}, dpdv{0.0f};
    // Screen derivatives of position (world units per pixel) from ray differentials; zero =
    // unfiltered lookups. What noise in the 3D spaces (NoiseSpace) filters with.
    glm::vec3 dpdx{0.0f}, dpdy{0.0f};
    // The hit in its mesh's own coordinates, and the linear map taking world vectors there
    // (the inverse of the instance's 3x3): noise in object coordinates sticks to the object.
    glm::vec3 objectPosition{0.0f};
    glm::mat3 worldToObject{1.0f};
    // World offset from `position` to the point the 3D-space textures read (moveTextureLookups);
    // zero = the hit itself.
    glm::vec3 textureShift{0.0f};
    bool frontFacing = true;  // the ray hit the side the file's normals point to
    int material = -1;
    std::uint32_t instance = 0, primitive = 0;
};

class SurfaceGeometry {
public:
    explicit SurfaceGeometry(const Scene& scene);  // `scene` must outlive this object

    // The surface at `hit` of a ray travelling along `direction`.
    SurfacePoint at(const RayHit& hit, const glm::vec3& direction) const;

    // World position and unit geometric normal (as wound) at barycentrics of a triangle,
    // and the triangle's world area: what area-light sampling needs.
    void triangle(std::uint32_t instance, std::uint32_t primitive, glm::vec3 p[3]) const;
    // Texture coordinates and vertex colour at barycentrics (the alpha test needs only these).
    glm::vec2 uvAt(std::uint32_t instance, std::uint32_t primitive, int set, float u,
                   float v) const;
    glm::vec4 colorAt(std::uint32_t instance, std::uint32_t primitive, float u, float v) const;

    int materialOf(std::uint32_t instance) const;

private:
    const Scene& scene_;
    std::vector<glm::mat3> normalToWorld_;  // inverse transpose of each instance's 3x3
    std::vector<glm::mat3> worldToObject_;  // inverse of each instance's 3x3
    std::vector<float> handedness_;         // sign of each instance's determinant
    std::vector<std::uint8_t> needsDpdu_;   // per mesh: normal-mapped without tangents
};

// Copies what texture lookups need from the ray differentials at sp (uv Jacobians, dp/dx,
// dp/dy) into sp.
void applyDifferentials(const TextureContext& context, SurfacePoint& sp);

// Moves what texture lookups read by `pixels` along the screen, to first order through the
// differentials already in sp: uv sets by uvJacobian * pixels, the 3D point by
// [dp/dx dp/dy] * pixels (textureShift). The geometry (position, normals) stays at the hit.
void moveTextureLookups(SurfacePoint& sp, glm::vec2 pixels);

// The origin of a ray leaving `p` toward `direction`, pushed off the surface along the
// geometric normal by an amount that grows with the coordinates (float spacing).
glm::vec3 offsetRayOrigin(const glm::vec3& p, const glm::vec3& geometricNormal,
                          const glm::vec3& direction);

}  // namespace gabortrace
