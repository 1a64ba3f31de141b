#include "geometry/surface.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "geometry/ray_differentials.h"

namespace gabortrace {

SurfaceGeometry::SurfaceGeometry(const Scene& scene) : scene_(scene) {
    normalToWorld_.reserve(scene.instances.size());
    handedness_.reserve(scene.instances.size());
    for (const Instance& inst : scene.instances) {
        const glm::mat3 m(inst.objectToWorld);
        const float det = glm::determinant(m);
        normalToWorld_.push_back(det != 0.0f ? glm::transpose(glm::inverse(m)) : m);
        worldToObject_.push_back(det != 0.0f ? glm::inverse(m) : glm::mat3(0.0f));
        handedness_.push_back(det < 0.0f ? -1.0f : 1.0f);
    }
    needsDpdu_.reserve(scene.meshes.size());
    for (const Mesh& mesh : scene.meshes) {
        // A normal map, or relief from a uv-space height noise (docs/relief.md): both bend the
        // normal in the uv frame.
        const bool material =
            mesh.material >= 0 && static_cast<std::size_t>(mesh.material) < scene.materials.size();
        const TextureRef* normal =
            material ? &scene.materials[mesh.material].normalTexture : nullptr;
        const bool relief =
            normal && normal->noise >= 0 &&
            static_cast<std::size_t>(normal->noise) < scene.noises.size() &&
            scene.noises[static_cast<std::size_t>(normal->noise)].space() == NoiseSpace::Uv;
        const bool mapped = normal && (normal->present() || relief);
        needsDpdu_.push_back(mapped && mesh.tangents.empty() && !mesh.texcoords[0].empty());
    }
}

int SurfaceGeometry::materialOf(std::uint32_t instance) const {
    return scene_.meshes[scene_.instances[instance].mesh].material;
}

void SurfaceGeometry::triangle(std::uint32_t instance, std::uint32_t primitive,
                               glm::vec3 p[3]) const {
    const Instance& inst = scene_.instances[instance];
    const Mesh& mesh = scene_.meshes[inst.mesh];
    for (int k = 0; k < 3; ++k) {
        p[k] = glm::vec3(inst.objectToWorld *
                         glm::vec4(mesh.positions[mesh.indices[3 * primitive + k]], 1.0f));
    }
}

glm::vec2 SurfaceGeometry::uvAt(std::uint32_t instance, std::uint32_t primitive, int set, float u,
                                float v) const {
    const Mesh& mesh = scene_.meshes[scene_.instances[instance].mesh];
    const auto& tc = mesh.texcoords[set & 1];
    if (tc.empty()) return glm::vec2(0.0f);
    const std::uint32_t* i = &mesh.indices[3 * primitive];
    return (1.0f - u - v) * tc[i[0]] + u * tc[i[1]] + v * tc[i[2]];
}

glm::vec4 SurfaceGeometry::colorAt(std::uint32_t instance, std::uint32_t primitive, float u,
                                   float v) const {
    const Mesh& mesh = scene_.meshes[scene_.instances[instance].mesh];
    if (mesh.colors.empty()) return glm::vec4(1.0f);
    const std::uint32_t* i = &mesh.indices[3 * primitive];
    return (1.0f - u - v) * mesh.colors[i[0]] + u * mesh.colors[i[1]] + v * mesh.colors[i[2]];
}

SurfacePoint SurfaceGeometry::at(const RayHit& hit, const glm::vec3& direction) const {
    const Instance& inst = scene_.instances[hit.instance];
    const Mesh& mesh = scene_.meshes[inst.mesh];
    const std::uint32_t* idx = &mesh.indices[3 * hit.primitive];
    const float b0 = 1.0f - hit.u - hit.v, b1 = hit.u, b2 = hit.v;
    const glm::mat3 linear(inst.objectToWorld);
    const glm::mat3& nmat = normalToWorld_[hit.instance];

    SurfacePoint sp;
    sp.instance = hit.instance;
    sp.primitive = hit.primitive;
    sp.material = mesh.material;
    const glm::vec3& p0 = mesh.positions[idx[0]];
    const glm::vec3& p1 = mesh.positions[idx[1]];
    const glm::vec3& p2 = mesh.positions[idx[2]];
    sp.objectPosition = b0 * p0 + b1 * p1 + b2 * p2;
    sp.position = glm::vec3(inst.objectToWorld * glm::vec4(sp.objectPosition, 1.0f));
    sp.worldToObject = worldToObject_[hit.instance];
    const glm::vec3 e1 = linear * (p1 - p0), e2 = linear * (p2 - p0);
    glm::vec3 ng = glm::cross(e1, e2);
    const float ngLen = glm::length(ng);
    ng = ngLen > 0.0f ? ng / ngLen : -direction;

    glm::vec3 ns = ng;
    if (!mesh.normals.empty()) {
        const glm::vec3 n = nmat * (b0 * mesh.normals[idx[0]] + b1 * mesh.normals[idx[1]] +
                                    b2 * mesh.normals[idx[2]]);
        const float len = glm::length(n);
        if (len > 0.0f && std::isfinite(len)) ns = n / len;
    }
    // The winding may disagree with the file's normals (mirroring transforms, sloppy
    // exports): the normals say which side is the front.
    if (glm::dot(ng, ns) < 0.0f) ng = -ng;
    sp.frontFacing = glm::dot(ng, direction) < 0.0f;
    if (!sp.frontFacing) {
        ng = -ng;
        ns = -ns;
    }
    // An interpolated normal can face away from the viewer near silhouettes; shading with it
    // would put the viewer below the surface.
    if (glm::dot(ns, -direction) <= 1e-4f) ns = ng;
    sp.geometricNormal = ng;
    sp.shadingNormal = ns;

    for (int set = 0; set < 2; ++set) {
        const auto& tc = mesh.texcoords[set];
        if (!tc.empty()) sp.uv[set] = b0 * tc[idx[0]] + b1 * tc[idx[1]] + b2 * tc[idx[2]];
    }
    if (!mesh.colors.empty()) {
        sp.color = b0 * mesh.colors[idx[0]] + b1 * mesh.colors[idx[1]] + b2 * mesh.colors[idx[2]];
    }
    if (!mesh.tangents.empty()) {
        const glm::vec4 t =
            b0 * mesh.tangents[idx[0]] + b1 * mesh.tangents[idx[1]] + b2 * mesh.tangents[idx[2]];
        sp.tangent = glm::vec4(linear * glm::vec3(t),
                               (t.w < 0.0f ? -1.0f : 1.0f) * handedness_[hit.instance]);
    }
    const auto& tc = mesh.texcoords[0];
    if (needsDpdu_[inst.mesh]) {
        const glm::vec2 d1 = tc[idx[1]] - tc[idx[0]], d2 = tc[idx[2]] - tc[idx[0]];
        const float det = d1.x * d2.y - d1.y * d2.x;
        if (std::abs(det) > 1e-20f) {
            sp.dpdu = (d2.y * e1 - d1.y * e2) / det;
            sp.dpdv = (d1.x * e2 - d2.x * e1) / det;
        }
    }
    return sp;
}

void applyDifferentials(const TextureContext& context, SurfacePoint& sp) {
    sp.uvJacobian[0] = context.J[0];
    sp.uvJacobian[1] = context.J[1];
    sp.dpdx = context.dpdx;
    sp.dpdy = context.dpdy;
}

void moveTextureLookups(SurfacePoint& sp, glm::vec2 pixels) {
    for (int set = 0; set < 2; ++set)
        sp.uv[set] += sp.uvJacobian[set] * pixels;
    sp.textureShift += sp.dpdx * pixels.x + sp.dpdy * pixels.y;
}

glm::vec3 offsetRayOrigin(const glm::vec3& p, const glm::vec3& geometricNormal,
                          const glm::vec3& direction) {
    const float scale = std::max({1.0f, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    const float eps = 2e-5f * scale;
    return p + (glm::dot(direction, geometricNormal) >= 0.0f ? eps : -eps) * geometricNormal;
}

}  // namespace gabortrace
