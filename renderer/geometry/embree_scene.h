// The Embree 3 acceleration structure of a Scene: one triangle geometry per mesh
// primitive, either baked into world space per instance or shared between the instances of
// a mesh through Embree instancing, with alpha (MASK cutout, BLEND stochastic coverage)
// applied by intersection filters. Closest-hit and any-hit queries return what shading
// needs to find the surface again: instance, triangle and barycentrics.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

#include "scene/scene.h"

namespace gabortrace {

enum class Instancing {
    Never,   // every instance baked into world space (fastest traversal, most memory)
    Always,  // every mesh in its own scene, every node an Embree instance
    Auto,    // instance only meshes that several nodes share and that are large
};

struct EmbreeOptions {
    Instancing instancing = Instancing::Auto;
    // Auto instancing pays (memory and build time) once the duplicated triangles exceed this.
    std::size_t autoInstanceTriangles = 4096;
};

struct RayHit {
    float t = 0.0f;
    std::uint32_t instance = 0;   // index into Scene::instances
    std::uint32_t primitive = 0;  // triangle of the instance's mesh
    float u = 0.0f, v = 0.0f;     // barycentrics of the triangle's second and third vertices
};

// Opacity of a surface point in [0, 1] for a non-opaque material (alpha times any
// texture), called by the intersection filters.
using OpacityFunction =
    std::function<float(std::uint32_t instance, std::uint32_t primitive, float u, float v)>;

// Embree ray records (or lane k of a 16-ray packet) filled as every query here wants them: no
// motion blur time, every mask bit, no hit yet. Shared by EmbreeScene's queries and the bare
// Embree loops of bench/render_bench.cpp, which must trace exactly the same rays.
inline void setRtcRay(RTCRay& ray, const glm::vec3& origin, const glm::vec3& direction, float tMin,
                      float tMax, unsigned id = 0) {
    ray.org_x = origin.x;
    ray.org_y = origin.y;
    ray.org_z = origin.z;
    ray.dir_x = direction.x;
    ray.dir_y = direction.y;
    ray.dir_z = direction.z;
    ray.tnear = tMin;
    ray.tfar = tMax;
    ray.time = 0.0f;
    ray.mask = ~0u;
    ray.id = id;
    ray.flags = 0;
}
inline void setRtcRayHit(RTCRayHit& rh, const glm::vec3& origin, const glm::vec3& direction,
                         float tMin, float tMax) {
    setRtcRay(rh.ray, origin, direction, tMin, tMax);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}
inline void setRtcRayHit16(RTCRayHit16& rh, int k, const glm::vec3& origin,
                           const glm::vec3& direction, float tMin, float tMax, unsigned id) {
    rh.ray.org_x[k] = origin.x;
    rh.ray.org_y[k] = origin.y;
    rh.ray.org_z[k] = origin.z;
    rh.ray.dir_x[k] = direction.x;
    rh.ray.dir_y[k] = direction.y;
    rh.ray.dir_z[k] = direction.z;
    rh.ray.tnear[k] = tMin;
    rh.ray.tfar[k] = tMax;
    rh.ray.time[k] = 0.0f;
    rh.ray.mask[k] = ~0u;
    rh.ray.id[k] = id;
    rh.ray.flags[k] = 0;
    rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
}

// Whether Embree may be given this ray. Embree asserts (in debug builds) or misbehaves on
// rays whose origin or direction components exceed FLT_LARGE (1.8e18) or are not finite, or
// whose tnear is NaN; a zero direction or tMin > tMax means nothing. The loader keeps scenes
// within kMaxWorldCoordinate so this holds by construction; EmbreeScene checks it anyway, as
// the last line before Embree, and callers use it to drop (and count) such a sample.
bool traceableRay(const glm::vec3& origin, const glm::vec3& direction, float tMin, float tMax);

class EmbreeScene {
public:
    // `scene` must outlive this object. `opacity` is needed only when some material is
    // not opaque; without it every surface is opaque.
    EmbreeScene(const Scene& scene, const EmbreeOptions& options = {},
                OpacityFunction opacity = nullptr);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    // What a query is for. Camera rays do not see the back faces of single-sided materials
    // (glTF's doubleSided false), as the glTF specification requires; secondary rays
    // (bounces, shadow rays) see both sides, so that light cannot leak through a single-
    // sided wall seen from behind and a mirror shows what the camera would.
    enum class RayKind { Camera, Secondary };

    // Closest hit in (tMin, tMax); an untraceable ray (traceableRay) misses and is counted.
    // `key` seeds the stochastic coverage of BLEND materials,
    // so a ray's decisions depend only on the ray's sample, not on the thread.
    bool intersect(const glm::vec3& origin, const glm::vec3& direction, float tMin, float tMax,
                   std::uint64_t key, RayHit& hit, RayKind kind = RayKind::Secondary) const;
    // Any hit in (tMin, tMax); an untraceable ray counts as occluded (it carries no light).
    bool occluded(const glm::vec3& origin, const glm::vec3& direction, float tMin, float tMax,
                  std::uint64_t key) const;

    // Closest hits of up to 16 coherent camera rays (of a 4x4 pixel block, RayKind::Camera) in one
    // Embree packet query, which is several times faster than 16 single queries for such
    // rays. Rays with active[k] false are ignored; hit[k] says whether ray k hit.
    static constexpr int kPacketSize = 16;
    void intersect16(const bool active[kPacketSize], const glm::vec3 origins[kPacketSize],
                     const glm::vec3 directions[kPacketSize], const float tMin[kPacketSize],
                     const std::uint64_t keys[kPacketSize], RayHit hits[kPacketSize],
                     bool hit[kPacketSize]) const;

    // Rays refused by the queries above because traceableRay failed, since construction.
    std::uint64_t rejectedRays() const { return rejectedRays_.load(std::memory_order_relaxed); }

    RTCScene handle() const { return scene_; }
    RTCDevice device() const { return device_; }
    std::size_t instancedMeshCount() const { return instancedMeshes_; }

    // Extended intersection context: Embree hands it back to the filters.
    struct Context {
        RTCIntersectContext rtc;
        const std::uint64_t* keys;  // indexed by the ray's id (its lane in a packet)
        const EmbreeScene* owner;
    };
    // Whether a candidate hit is kept (public for the filter callbacks only).
    bool acceptHit(std::uint64_t key, std::uint32_t instance, std::uint32_t primitive, float u,
                   float v) const;
    // Whether a camera ray whose direction has this dot product with Embree's geometric
    // normal sees the back of a single-sided surface (public for the filter callbacks only).
    bool isBackFace(std::uint32_t instance, float ngDotDirection) const;

private:
    const Scene& source_;
    OpacityFunction opacity_;
    std::vector<std::uint8_t> alphaMode_;  // per instance, AlphaMode
    std::vector<float> alphaCutoff_;       // per instance
    // Per instance: 0 double-sided, else the sign turning Embree's Ng into the front normal.
    std::vector<std::int8_t> faceSign_;
    bool singleSided_ = false;  // some instance is single-sided
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::vector<RTCScene> meshScenes_;  // per mesh, for instanced meshes (else null)
    std::size_t instancedMeshes_ = 0;
    mutable std::atomic<std::uint64_t> rejectedRays_{0};
};

}  // namespace gabortrace
