// glTF's doubleSided (false by default): camera rays do not see the back of a single-sided
// triangle, where the front is the counter-clockwise side, or the clockwise side under a
// transform with a negative determinant (the glTF rule that keeps mirrored meshes facing out);
// secondary rays see both sides. Baked and Embree-instanced meshes agree.
#include <gtest/gtest.h>

#include <limits>

#include <glm/gtc/matrix_transform.hpp>

#include "geometry/embree_scene.h"
#include "render_test_scenes.h"

namespace gabortrace {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
using RayKind = EmbreeScene::RayKind;

// The unit triangle (0,0,0), (1,0,0), (0,1,0): counter-clockwise seen from +Z.
Scene triangle(bool doubleSided, const glm::mat4& toWorld) {
    Scene scene;
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.normals.assign(3, glm::vec3(0, 0, 1));
    m.indices = {0, 1, 2};
    m.material = testing::addMaterial(scene, glm::vec3(0.5f), 0.0f, 1.0f);
    scene.materials[0].doubleSided = doubleSided;
    testing::addInstance(scene, m, toWorld);
    testing::addInstance(scene, m, glm::translate(toWorld, glm::vec3(5, 0, 0)));  // a second use
    testing::computeBounds(scene);
    return scene;
}

bool hits(const EmbreeScene& bvh, float fromZ, RayKind kind) {
    RayHit hit;
    return bvh.intersect({0.2f, 0.2f, fromZ}, {0.0f, 0.0f, -fromZ}, 0.0f, kInf, 0, hit, kind);
}

// Lane 0 from +Z, lane 1 from -Z; the others inactive.
std::pair<bool, bool> packetHits(const EmbreeScene& bvh) {
    bool active[EmbreeScene::kPacketSize] = {true, true}, hit[EmbreeScene::kPacketSize];
    glm::vec3 origins[EmbreeScene::kPacketSize], dirs[EmbreeScene::kPacketSize];
    float tMin[EmbreeScene::kPacketSize] = {};
    std::uint64_t keys[EmbreeScene::kPacketSize] = {};
    RayHit records[EmbreeScene::kPacketSize];
    origins[0] = {0.2f, 0.2f, 1.0f};
    dirs[0] = {0, 0, -1};
    origins[1] = {0.2f, 0.2f, -1.0f};
    dirs[1] = {0, 0, 1};
    bvh.intersect16(active, origins, dirs, tMin, keys, records, hit);
    return {hit[0], hit[1]};
}

TEST(DoubleSided, SingleSidedBackFacesAreCulledForCameraRays) {
    // z -> -z keeps the triangle where it is but makes its front face -Z (clockwise winding).
    const glm::mat4 mirror = glm::scale(glm::mat4(1.0f), glm::vec3(1, 1, -1));
    for (const Instancing instancing : {Instancing::Never, Instancing::Always}) {
        for (const bool mirrored : {false, true}) {
            SCOPED_TRACE(::testing::Message() << "instanced " << (instancing == Instancing::Always)
                                              << " mirrored " << mirrored);
            const Scene single = triangle(false, mirrored ? mirror : glm::mat4(1.0f));
            const EmbreeScene bvh(single, {instancing});
            const float front = mirrored ? -1.0f : 1.0f;
            EXPECT_TRUE(hits(bvh, front, RayKind::Camera));
            EXPECT_FALSE(hits(bvh, -front, RayKind::Camera));
            EXPECT_TRUE(hits(bvh, -front, RayKind::Secondary));
            EXPECT_TRUE(hits(bvh, front, RayKind::Secondary));
            const auto [fromPlus, fromMinus] = packetHits(bvh);
            EXPECT_EQ(fromPlus, !mirrored);
            EXPECT_EQ(fromMinus, mirrored);

            const Scene both = triangle(true, mirrored ? mirror : glm::mat4(1.0f));
            const EmbreeScene bvh2(both, {instancing});
            EXPECT_TRUE(hits(bvh2, 1.0f, RayKind::Camera));
            EXPECT_TRUE(hits(bvh2, -1.0f, RayKind::Camera));
            EXPECT_EQ(packetHits(bvh2), std::make_pair(true, true));
        }
    }
}

}  // namespace
}  // namespace gabortrace
