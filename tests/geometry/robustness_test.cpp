// The last line before Embree (issue #15): a ray with a non-finite or out-of-range origin or
// direction, or tMin > tMax, never reaches it; the sample that needed it is dropped and
// counted, and no output layer holds a NaN or an infinity, whatever the scene's numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "geometry/embree_scene.h"
#include "gltf_test_builder.h"
#include "noise_test_scenes.h"
#include "render_test_scenes.h"
#include "scene/gltf_loader.h"

namespace gabortrace {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(TraceableRay, FiniteInRangeNonZeroOrdered) {
    const glm::vec3 o(0.0f), d(0.0f, 0.0f, -1.0f);
    EXPECT_TRUE(traceableRay(o, d, 0.0f, kInf));
    EXPECT_TRUE(traceableRay(glm::vec3(1e18f), d, 0.0f, 1.0f));
    // Tiny but non-zero directions are directions.
    EXPECT_TRUE(traceableRay(o, glm::vec3(1e-30f, 0.0f, 0.0f), 0.0f, kInf));
    EXPECT_FALSE(traceableRay(glm::vec3(kNaN, 0, 0), d, 0.0f, kInf));
    EXPECT_FALSE(traceableRay(glm::vec3(0, kInf, 0), d, 0.0f, kInf));
    EXPECT_FALSE(traceableRay(glm::vec3(0, 0, 1e19f), d, 0.0f, kInf));
    EXPECT_FALSE(traceableRay(o, glm::vec3(0, 0, kNaN), 0.0f, kInf));
    EXPECT_FALSE(traceableRay(o, glm::vec3(1e30f, 0, 0), 0.0f, kInf));
    EXPECT_FALSE(traceableRay(o, glm::vec3(0.0f), 0.0f, kInf));
    EXPECT_FALSE(traceableRay(o, d, 2.0f, 1.0f));
    EXPECT_FALSE(traceableRay(o, d, kNaN, kInf));
    EXPECT_FALSE(traceableRay(o, d, -1.0f, kInf));
}

Scene planeScene() {
    Scene scene;
    testing::addInstance(scene, testing::makePlane(1.0f));
    testing::computeBounds(scene);
    return scene;
}

TEST(TraceableRay, EmbreeSceneRefusesAndCountsUntraceableRays) {
    const Scene scene = planeScene();
    const EmbreeScene bvh(scene);
    const glm::vec3 down(0.0f, -1.0f, 0.0f);
    RayHit hit;
    EXPECT_TRUE(bvh.intersect(glm::vec3(0, 1, 0), down, 0.0f, kInf, 1, hit));
    EXPECT_FALSE(bvh.intersect(glm::vec3(0, 1e30f, 0), down, 0.0f, kInf, 1, hit));
    EXPECT_FALSE(bvh.intersect(glm::vec3(0, 1, 0), glm::vec3(kNaN), 0.0f, kInf, 1, hit));
    EXPECT_TRUE(bvh.occluded(glm::vec3(0, 1, 0), down, 5.0f, 1.0f, 1));  // carries no light
    EXPECT_EQ(bvh.rejectedRays(), 3u);

    bool active[EmbreeScene::kPacketSize], hits[EmbreeScene::kPacketSize];
    glm::vec3 origins[EmbreeScene::kPacketSize], directions[EmbreeScene::kPacketSize];
    float tMin[EmbreeScene::kPacketSize];
    std::uint64_t keys[EmbreeScene::kPacketSize];
    RayHit records[EmbreeScene::kPacketSize];
    for (int k = 0; k < EmbreeScene::kPacketSize; ++k) {
        active[k] = true;
        origins[k] = glm::vec3(0.05f * k - 0.4f, 1.0f, 0.0f);
        directions[k] = down;
        tMin[k] = 0.0f;
        keys[k] = static_cast<std::uint64_t>(k);
    }
    origins[3].x = kInf;
    directions[7] = glm::vec3(0.0f);
    tMin[9] = kNaN;
    bvh.intersect16(active, origins, directions, tMin, keys, records, hits);
    for (int k = 0; k < EmbreeScene::kPacketSize; ++k)
        EXPECT_EQ(hits[k], k != 3 && k != 7 && k != 9) << k;
    EXPECT_EQ(bvh.rejectedRays(), 6u);
}

// Renders with the path and albedo integrators; every value of every layer must be finite.
// Returns the invalid samples of each.
std::vector<std::uint64_t> renderFinite(const Scene& scene, const Camera& camera, int size,
                                        int spp) {
    RenderSettings settings;
    settings.width = settings.height = size;
    settings.spp = spp;
    std::vector<std::uint64_t> invalid;
    for (IntegratorKind kind : {IntegratorKind::Path, IntegratorKind::Albedo}) {
        settings.integrator = kind;
        const testing::TestRender r = testing::render(scene, std::nullopt, camera, settings);
        for (float v : r.pixels) {
            if (!std::isfinite(v)) {
                ADD_FAILURE() << "non-finite value " << v << " (integrator " << integratorName(kind)
                              << ")";
                break;
            }
        }
        invalid.push_back(r.stats.invalidSamples);
    }
    return invalid;
}

TEST(TraceableRay, ACameraBeyondTheRangeRendersNoRayAndCountsEverySample) {
    // Built in code, so no loader check stands in front: the guard alone keeps Embree safe.
    const Scene scene = planeScene();
    const Camera camera = testing::lookAt({0.0f, 1e30f, 1.0f}, {0.0f, 0.0f, 0.0f}, 0.8f);
    EXPECT_EQ(renderFinite(scene, camera, 4, 2), (std::vector<std::uint64_t>{32, 32}));
}

TEST(TraceableRay, HugeTextureCoordinatesLeaveEveryLayerFinite) {
    // A textured triangle whose TEXCOORD_0 is 3.4e38 (finite, near FLT_MAX) at one vertex.
    test::GltfBuilder b = test::GltfBuilder::triangle();
    const int uv = b.addFloats({0.0f, 0.0f, 3.4e38f, 0.0f, 0.0f, 3.4e38f}, "VEC2", 2);
    b.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = uv;
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    b.doc["images"] = {{{"uri", test::kGreyPng}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    const Scene scene = loadGltf(b.writeGltf(test::freshTestDir(), "huge_uv"));
    renderFinite(scene, testing::lookAt({0.3f, 0.3f, 2.0f}, {0.3f, 0.3f, 0.0f}, 0.5f), 8, 4);
}

}  // namespace
}  // namespace gabortrace
