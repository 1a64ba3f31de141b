#include "geometry/embree_scene.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "sampling/sampler.h"

namespace gabortrace {
namespace {

void throwOnError(RTCDevice device, const char* what) {
    const RTCError err = rtcGetDeviceError(device);
    if (err != RTC_ERROR_NONE) {
        throw std::runtime_error(std::string("Embree: ") + what + " failed (error " +
                                 std::to_string(static_cast<int>(err)) + ")");
    }
}

void filterFunction(const RTCFilterFunctionNArguments* args) {
    const auto* ctx = reinterpret_cast<const EmbreeScene::Context*>(args->context);
    const auto instanceOfGeometry =
        static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(args->geometryUserPtr));
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const std::uint32_t inst = RTCHitN_instID(args->hit, args->N, i, 0);
        const std::uint32_t instance = inst != RTC_INVALID_GEOMETRY_ID ? inst : instanceOfGeometry;
        const std::uint64_t key = ctx->keys[RTCRayN_id(args->ray, args->N, i)];
        if (!ctx->owner->acceptHit(key, instance, RTCHitN_primID(args->hit, args->N, i),
                                   RTCHitN_u(args->hit, args->N, i),
                                   RTCHitN_v(args->hit, args->N, i))) {
            args->valid[i] = 0;
        }
    }
}

// The context filter of camera-ray queries: drops hits on the back of single-sided
// materials (glTF's doubleSided false, its default), as the specification requires for what
// the camera sees.
void cullBackFaces(const RTCFilterFunctionNArguments* args) {
    const auto* ctx = reinterpret_cast<const EmbreeScene::Context*>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const std::uint32_t inst = RTCHitN_instID(args->hit, args->N, i, 0);
        const std::uint32_t instance =
            inst != RTC_INVALID_GEOMETRY_ID ? inst : RTCHitN_geomID(args->hit, args->N, i);
        const float facing =
            RTCHitN_Ng_x(args->hit, args->N, i) * RTCRayN_dir_x(args->ray, args->N, i) +
            RTCHitN_Ng_y(args->hit, args->N, i) * RTCRayN_dir_y(args->ray, args->N, i) +
            RTCHitN_Ng_z(args->hit, args->N, i) * RTCRayN_dir_z(args->ray, args->N, i);
        if (ctx->owner->isBackFace(instance, facing)) args->valid[i] = 0;
    }
}

RTCGeometry makeTriangles(RTCDevice device, const Mesh& mesh, const glm::mat4* toWorld) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree allocates these with the padding it reads past the last element.
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          mesh.positions.size()));
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 p =
            toWorld ? glm::vec3(*toWorld * glm::vec4(mesh.positions[i], 1.0f)) : mesh.positions[i];
        v[3 * i] = p.x;
        v[3 * i + 1] = p.y;
        v[3 * i + 2] = p.z;
    }
    auto* idx = static_cast<std::uint32_t*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(std::uint32_t), mesh.triangleCount()));
    std::copy(mesh.indices.begin(), mesh.indices.begin() + 3 * mesh.triangleCount(), idx);
    return geom;
}

}  // namespace

EmbreeScene::EmbreeScene(const Scene& scene, const EmbreeOptions& options, OpacityFunction opacity)
    : source_(scene), opacity_(std::move(opacity)) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("Embree: cannot create a device");
    scene_ = rtcNewScene(device_);
    // Lets camera-ray queries carry the back-face filter in their context; other queries
    // carry none and pay nothing.
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);

    const std::size_t nInst = scene.instances.size();
    alphaMode_.assign(nInst, static_cast<std::uint8_t>(AlphaMode::Opaque));
    alphaCutoff_.assign(nInst, 0.5f);
    faceSign_.assign(nInst, 0);
    std::vector<int> uses(scene.meshes.size(), 0);
    for (const Instance& inst : scene.instances) {
        if (inst.mesh >= 0 && static_cast<std::size_t>(inst.mesh) < scene.meshes.size()) {
            ++uses[inst.mesh];
        }
    }
    auto meshIsInstanced = [&](int m) {
        switch (options.instancing) {
            case Instancing::Never:
                return false;
            case Instancing::Always:
                return true;
            case Instancing::Auto:
                return uses[m] > 1 && scene.meshes[m].triangleCount() * (uses[m] - 1) >=
                                          options.autoInstanceTriangles;
        }
        return false;
    };

    // High-quality (spatial split) builds trace a little faster but take seconds past a
    // million triangles (7 s for 2.4 M, measured); above that, the medium builder.
    std::size_t flatTriangles = 0;
    for (const Instance& inst : scene.instances) {
        if (inst.mesh >= 0 && static_cast<std::size_t>(inst.mesh) < scene.meshes.size() &&
            !meshIsInstanced(inst.mesh)) {
            flatTriangles += scene.meshes[inst.mesh].triangleCount();
        }
    }
    rtcSetSceneBuildQuality(scene_, flatTriangles < (std::size_t{1} << 20)
                                        ? RTC_BUILD_QUALITY_HIGH
                                        : RTC_BUILD_QUALITY_MEDIUM);
    meshScenes_.assign(scene.meshes.size(), nullptr);
    for (std::size_t i = 0; i < nInst; ++i) {
        const Instance& inst = scene.instances[i];
        if (inst.mesh < 0 || static_cast<std::size_t>(inst.mesh) >= scene.meshes.size()) continue;
        const Mesh& mesh = scene.meshes[inst.mesh];
        if (mesh.triangleCount() == 0) continue;
        const Material* mat =
            mesh.material >= 0 && static_cast<std::size_t>(mesh.material) < scene.materials.size()
                ? &scene.materials[mesh.material]
                : nullptr;
        const bool cutout = opacity_ && mat && mat->alphaMode != AlphaMode::Opaque;
        if (mat) {
            alphaMode_[i] = static_cast<std::uint8_t>(mat->alphaMode);
            alphaCutoff_[i] = mat->alphaCutoff;
        }
        // glTF's default material is single-sided too. Embree's Ng follows the vertex order
        // in the space it traces the triangle in: world space for baked instances, where a
        // transform with a negative determinant reverses the order (glTF: the winding is
        // then clockwise), object space for Embree instances, where it does not.
        const bool instanced = meshIsInstanced(inst.mesh);
        if (!mat || !mat->doubleSided) {
            const bool mirrored = glm::determinant(glm::mat3(inst.objectToWorld)) < 0.0f;
            faceSign_[i] = !instanced && mirrored ? -1 : 1;
            singleSided_ = true;
        }
        auto attachFilter = [&](RTCGeometry g) {
            if (!cutout) return;
            rtcSetGeometryIntersectFilterFunction(g, filterFunction);
            rtcSetGeometryOccludedFilterFunction(g, filterFunction);
        };

        RTCGeometry geom;
        if (instanced) {
            RTCScene& ms = meshScenes_[inst.mesh];
            if (!ms) {
                ms = rtcNewScene(device_);
                rtcSetSceneFlags(ms, RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
                rtcSetSceneBuildQuality(ms, RTC_BUILD_QUALITY_HIGH);
                RTCGeometry tri = makeTriangles(device_, mesh, nullptr);
                rtcSetGeometryUserData(tri, reinterpret_cast<void*>(std::uintptr_t{0}));
                attachFilter(tri);
                rtcCommitGeometry(tri);
                rtcAttachGeometry(ms, tri);
                rtcReleaseGeometry(tri);
                rtcCommitScene(ms);
                throwOnError(device_, "building a mesh");
                ++instancedMeshes_;
            }
            geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
            rtcSetGeometryInstancedScene(geom, ms);
            rtcSetGeometryTransform(geom, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR,
                                    &inst.objectToWorld[0][0]);
        } else {
            geom = makeTriangles(device_, mesh, &inst.objectToWorld);
            rtcSetGeometryUserData(geom, reinterpret_cast<void*>(static_cast<std::uintptr_t>(i)));
            attachFilter(geom);
        }
        rtcCommitGeometry(geom);
        // geomID = instance index, so a hit names its instance directly.
        rtcAttachGeometryByID(scene_, geom, static_cast<unsigned>(i));
        rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene_);
    throwOnError(device_, "building the scene");
}

EmbreeScene::~EmbreeScene() {
    if (scene_) rtcReleaseScene(scene_);
    for (RTCScene s : meshScenes_) {
        if (s) rtcReleaseScene(s);
    }
    if (device_) rtcReleaseDevice(device_);
}

bool EmbreeScene::acceptHit(std::uint64_t key, std::uint32_t instance, std::uint32_t primitive,
                            float u, float v) const {
    if (instance >= alphaMode_.size() || !opacity_) return true;
    const auto mode = static_cast<AlphaMode>(alphaMode_[instance]);
    if (mode == AlphaMode::Opaque) return true;
    const float alpha = opacity_(instance, primitive, u, v);
    if (mode == AlphaMode::Mask) return alpha >= alphaCutoff_[instance];
    // Stochastic coverage: a hash of the ray's key and the triangle, so the same ray always
    // makes the same choice and separate rays make independent ones.
    const std::uint64_t h =
        mixBits(key ^ mixBits((static_cast<std::uint64_t>(instance) << 32) | primitive));
    return PixelSampler::toUnit(h) < alpha;
}

bool traceableRay(const glm::vec3& origin, const glm::vec3& direction, float tMin, float tMax) {
    // Embree's own bound (FLT_LARGE in its common/math/constants.h).
    constexpr float kLarge = 1.844e18f;
    for (int k = 0; k < 3; ++k)
        if (!(std::abs(origin[k]) <= kLarge) || !(std::abs(direction[k]) <= kLarge)) return false;
    if (direction.x == 0.0f && direction.y == 0.0f && direction.z == 0.0f) return false;
    return tMin >= 0.0f && tMin <= tMax;  // false for NaN; tMax may be +inf
}

bool EmbreeScene::isBackFace(std::uint32_t instance, float ngDotDirection) const {
    // Embree's Ng is the counter-clockwise normal (v1 - v0) x (v2 - v0) (checked by
    // DoubleSided.SingleSidedBackFacesAreCulledForCameraRays): a ray along it sees the back.
    return instance < faceSign_.size() && faceSign_[instance] * ngDotDirection > 0.0f;
}

bool EmbreeScene::intersect(const glm::vec3& origin, const glm::vec3& direction, float tMin,
                            float tMax, std::uint64_t key, RayHit& hit, RayKind kind) const {
    if (!traceableRay(origin, direction, tMin, tMax)) {
        rejectedRays_.fetch_add(1, std::memory_order_relaxed);
        return false;
    }
    Context ctx;
    rtcInitIntersectContext(&ctx.rtc);
    if (kind == RayKind::Camera && singleSided_) ctx.rtc.filter = cullBackFaces;
    ctx.keys = &key;
    ctx.owner = this;
    RTCRayHit rh;
    setRtcRayHit(rh, origin, direction, tMin, tMax);
    rtcIntersect1(scene_, &ctx.rtc, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    hit.t = rh.ray.tfar;
    hit.instance = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
    hit.primitive = rh.hit.primID;
    hit.u = rh.hit.u;
    hit.v = rh.hit.v;
    return true;
}

bool EmbreeScene::occluded(const glm::vec3& origin, const glm::vec3& direction, float tMin,
                           float tMax, std::uint64_t key) const {
    if (!traceableRay(origin, direction, tMin, tMax)) {
        rejectedRays_.fetch_add(1, std::memory_order_relaxed);
        return true;
    }
    Context ctx;
    rtcInitIntersectContext(&ctx.rtc);
    ctx.keys = &key;
    ctx.owner = this;
    RTCRay ray;
    setRtcRay(ray, origin, direction, tMin, tMax);
    rtcOccluded1(scene_, &ctx.rtc, &ray);
    return ray.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

void EmbreeScene::intersect16(const bool active[kPacketSize], const glm::vec3 origins[kPacketSize],
                              const glm::vec3 directions[kPacketSize],
                              const float tMin[kPacketSize], const std::uint64_t keys[kPacketSize],
                              RayHit hits[kPacketSize], bool hit[kPacketSize]) const {
    Context ctx;
    rtcInitIntersectContext(&ctx.rtc);
    ctx.rtc.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    if (singleSided_) ctx.rtc.filter = cullBackFaces;
    ctx.keys = keys;
    ctx.owner = this;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[kPacketSize];
    constexpr float kInf = std::numeric_limits<float>::infinity();
    bool traced[kPacketSize];
    for (int k = 0; k < kPacketSize; ++k) {
        traced[k] = active[k] && traceableRay(origins[k], directions[k], tMin[k], kInf);
        if (active[k] && !traced[k]) rejectedRays_.fetch_add(1, std::memory_order_relaxed);
        valid[k] = traced[k] ? -1 : 0;
        // Inactive lanes still hold a well-formed ray: Embree may read them.
        const glm::vec3 o = traced[k] ? origins[k] : glm::vec3(0.0f);
        const glm::vec3 d = traced[k] ? directions[k] : glm::vec3(0.0f, 0.0f, 1.0f);
        setRtcRayHit16(rh, k, o, d, traced[k] ? tMin[k] : 0.0f, kInf, static_cast<unsigned>(k));
    }
    rtcIntersect16(valid, scene_, &ctx.rtc, &rh);
    for (int k = 0; k < kPacketSize; ++k) {
        hit[k] = traced[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
        if (!hit[k]) continue;
        hits[k].t = rh.ray.tfar[k];
        hits[k].instance =
            rh.hit.instID[0][k] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0][k] : rh.hit.geomID[k];
        hits[k].primitive = rh.hit.primID[k];
        hits[k].u = rh.hit.u[k];
        hits[k].v = rh.hit.v[k];
    }
}

}  // namespace gabortrace
