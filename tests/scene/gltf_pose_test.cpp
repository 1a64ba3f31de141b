// Posing at load: skins, morph targets and node animations on the scenes of
// tests/scenes/make_geometry_scenes.py, against vertex positions worked out by hand (below,
// beside each expectation), and the refusals of bad poses.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "expect_scene_error.h"
#include "expect_vec_near.h"
#include "gltf_test_builder.h"
#include "scene/gltf_loader.h"

namespace gabortrace {
namespace {

constexpr float kEps = 1e-5f;
const float kS = std::sqrt(0.5f);  // sin 45 = cos 45

std::filesystem::path testScene(const char* name) {
    return std::filesystem::path(GABORTRACE_SOURCE_DIR "/tests/scenes") / name;
}

Scene load(const char* name, const std::string& animation = "", double time = 0.0) {
    GltfLoadOptions options;
    options.animation = animation;
    options.time = time;
    return loadGltf(testScene(name), options);
}

const Instance& instanceOf(const Scene& s, const std::string& node) {
    for (const Instance& i : s.instances)
        if (i.nodeName == node) return i;
    throw std::runtime_error("no instance of node " + node);
}

// Vertex v of the node's instance, in the world.
glm::vec3 worldVertex(const Scene& s, const std::string& node, std::size_t v) {
    const Instance& i = instanceOf(s, node);
    const Mesh& m = s.meshes[static_cast<std::size_t>(i.mesh)];
    return glm::vec3(i.objectToWorld * glm::vec4(m.positions.at(v), 1.0f));
}

const Mesh& meshOf(const Scene& s, const std::string& node) {
    return s.meshes[static_cast<std::size_t>(instanceOf(s, node).mesh)];
}

// ---- skins ----

// At rest every joint matrix is the rig's translation (0, 0, -1): the bind pose has the rig
// at the origin. The skinned node's own translation (5, 0, 0) is ignored.
TEST(GltfSkin, StaticPoseAppliesTheJointsAndIgnoresTheSkinnedNodesTransform) {
    const Scene s = load("skinned_bar.gltf");
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    const glm::vec3 rest[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}, {1, 2, 0}};
    for (std::size_t v = 0; v < 6; ++v)
        EXPECT_VEC_NEAR(worldVertex(s, "bar", v), rest[v] + glm::vec3(0, 0, -1), kEps);
    EXPECT_EQ(instanceOf(s, "bar").objectToWorld, glm::mat4(1.0f));
}

// "bend" at t = 1 turns joint 1 by R = 90 degrees about +X, (x, y, z) -> (x, -z, y), so
// J1 = T(0,0,-1) T(0,1,0) R T(0,-1,0) and J0 = T(0,0,-1):
//   v0 (0,0,0): 0.5 J0 v0 + 0.5 J1 v0 (JOINTS_0 and JOINTS_1) = 0.5 (0,0,-1) + 0.5 (0,1,-2)
//   v1 (1,0,0): J0 -> (1,0,-1);  v2, v3: both joints agree -> (0,1,-1), (1,1,-1)
//   v4 (0,2,0): R (0,1,0) + (0,1,-1) = (0,1,0);  v5 (1,2,0): R (1,1,0) + (0,1,-1) = (1,1,0)
TEST(GltfSkin, BendAtOneSecondMatchesTheHandComputedJoints) {
    const Scene s = load("skinned_bar.gltf", "bend", 1.0);
    const glm::vec3 expected[] = {{0, 0.5f, -1.5f}, {1, 0, -1}, {0, 1, -1},
                                  {1, 1, -1},       {0, 1, 0},  {1, 1, 0}};
    for (std::size_t v = 0; v < 6; ++v)
        EXPECT_VEC_NEAR(worldVertex(s, "bar", v), expected[v], kEps);
    const Mesh& m = meshOf(s, "bar");
    // Normals by the inverse transpose: R (0,0,1) = (0,-1,0) at the top; in the middle row
    // 0.5 (I + R) is sqrt(2)/2 times a 45-degree turn, which turns (0,0,1) to (0,-s,s).
    EXPECT_VEC_NEAR(m.normals[4], glm::vec3(0, -1, 0), kEps);
    EXPECT_VEC_NEAR(m.normals[2], glm::vec3(0, -kS, kS), kEps);
    EXPECT_VEC_NEAR(m.normals[0], glm::vec3(0, -kS, kS), kEps);
    EXPECT_VEC_NEAR(m.normals[1], glm::vec3(0, 0, 1), kEps);
    // Tangents by the blended matrix: (1,0,0) is on the axis of the turn.
    EXPECT_VEC_NEAR(m.tangents[4], glm::vec4(1, 0, 0, 1), kEps);
}

// Half way the quaternions are slerped to 45 degrees: v4 = (0, cos 45, sin 45) + (0,1,-1).
TEST(GltfSkin, BendHalfWaySlerpsTheJointRotation) {
    const Scene s = load("skinned_bar.gltf", "0", 0.5);
    EXPECT_VEC_NEAR(worldVertex(s, "bar", 4), glm::vec3(0, 1 + kS, kS - 1), kEps);
    EXPECT_VEC_NEAR(worldVertex(s, "bar", 5), glm::vec3(1, 1 + kS, kS - 1), kEps);
}

TEST(GltfSkin, JointIndexBeyondTheSkinIsRefused) {
    const auto dir = test::freshTestDir();
    std::ifstream in(testScene("skinned_bar.gltf"));
    nlohmann::json doc = nlohmann::json::parse(in);
    doc["skins"][0]["joints"] = {1};  // vertices still name joint 1
    doc["skins"][0].erase("inverseBindMatrices");
    test::writeText(dir / "bad.gltf", doc.dump());
    test::expectLoadError(dir / "bad.gltf", {"nodes[3]", "JOINTS_1", "names joint 1", "1 joints"});
}

// ---- morph targets ----

// Mesh weights [0.5, 0.25]: target 0 lifts v3 by (0,0,1) and tilts its normal and tangent by
// (0,1,0); target 1 lifts v2 by (0,0,2).
TEST(GltfMorph, DefaultWeightsComeFromTheMeshAndNodeWeightsOverrideThem) {
    const Scene s = load("morph_quad.gltf");
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    EXPECT_VEC_NEAR(worldVertex(s, "default weights", 3), glm::vec3(1, 1, 0.5f), kEps);
    EXPECT_VEC_NEAR(worldVertex(s, "default weights", 2), glm::vec3(0, 1, 0.5f), kEps);
    const Mesh& m = meshOf(s, "default weights");
    const float n = 1.0f / std::sqrt(1.25f);
    EXPECT_VEC_NEAR(m.normals[3], glm::vec3(0, 0.5f * n, n), kEps);
    EXPECT_VEC_NEAR(m.tangents[3], glm::vec4(n, 0.5f * n, 0, 1), kEps);
    // The second node's weights [1, 0], in a mesh of its own, moved by (2, 0, 0).
    EXPECT_NE(instanceOf(s, "own weights").mesh, instanceOf(s, "default weights").mesh);
    EXPECT_VEC_NEAR(worldVertex(s, "own weights", 3), glm::vec3(3, 1, 1), kEps);
    EXPECT_VEC_NEAR(worldVertex(s, "own weights", 2), glm::vec3(2, 1, 0), kEps);
}

// "wave" moves node 0's weights linearly from [0, 0] to [1, 1]: [0.25, 0.25] at t = 0.25.
TEST(GltfMorph, AnimatedWeightsAreInterpolated) {
    const Scene s = load("morph_quad.gltf", "wave", 0.25);
    EXPECT_VEC_NEAR(worldVertex(s, "default weights", 3), glm::vec3(1, 1, 0.25f), kEps);
    EXPECT_VEC_NEAR(worldVertex(s, "default weights", 2), glm::vec3(0, 1, 0.5f), kEps);
    EXPECT_VEC_NEAR(worldVertex(s, "own weights", 3), glm::vec3(3, 1, 1), kEps);
}

TEST(GltfMorph, NodeWeightsOfTheWrongLengthAreRefused) {
    const auto dir = test::freshTestDir();
    std::ifstream in(testScene("morph_quad.gltf"));
    nlohmann::json doc = nlohmann::json::parse(in);
    doc["nodes"][1]["weights"] = {1.0};
    test::writeText(dir / "bad.gltf", doc.dump());
    test::expectLoadError(dir / "bad.gltf", {"nodes[1].weights", "1 weights", "2 morph targets"});
}

// ---- samplers ----

glm::vec3 origin(const Scene& s, const std::string& node) {
    return glm::vec3(instanceOf(s, node).objectToWorld[3]);
}

TEST(GltfAnimation, StepHoldsEachKeyUntilTheNext) {
    EXPECT_VEC_NEAR(origin(load("animated_nodes.gltf", "samplers", 0.5), "step"), glm::vec3(0),
                    kEps);
    EXPECT_VEC_NEAR(origin(load("animated_nodes.gltf", "samplers", 1.0), "step"),
                    glm::vec3(1, 0, 0), kEps);
    EXPECT_VEC_NEAR(origin(load("animated_nodes.gltf", "samplers", 1.99), "step"),
                    glm::vec3(1, 0, 0), kEps);
    EXPECT_VEC_NEAR(origin(load("animated_nodes.gltf", "samplers", 7.0), "step"),
                    glm::vec3(2, 0, 0), kEps);
}

// Keys (0,0,0) at 0 s and (4,2,0) at 2 s; times outside them clamp.
TEST(GltfAnimation, LinearInterpolatesAndClamps) {
    EXPECT_VEC_NEAR(origin(load("animated_nodes.gltf", "samplers", 0.5), "linear"),
                    glm::vec3(1, 0.5f, 0), kEps);
    EXPECT_VEC_NEAR(origin(load("animated_nodes.gltf", "samplers", -3.0), "linear"), glm::vec3(0),
                    kEps);
    EXPECT_VEC_NEAR(origin(load("animated_nodes.gltf", "samplers", 9.0), "linear"),
                    glm::vec3(4, 2, 0), kEps);
}

// Hermite with v0 = 0, out-tangent b0 = 3, v1 = 1, in-tangent a1 = 0, over 1 s:
// p(u) = (u^3 - 2u^2 + u) 3 + (-2u^3 + 3u^2) 1; p(0.5) = 0.375 + 0.5, p(0.25) = 0.421875 +
// 0.15625.
TEST(GltfAnimation, CubicSplineUsesTheKeysTangents) {
    EXPECT_NEAR(origin(load("animated_nodes.gltf", "samplers", 0.5), "cubic").x, 0.875f, kEps);
    EXPECT_NEAR(origin(load("animated_nodes.gltf", "samplers", 0.25), "cubic").x, 0.578125f, kEps);
    EXPECT_NEAR(origin(load("animated_nodes.gltf", "samplers", 1.0), "cubic").x, 1.0f, kEps);
}

// 0, 90, 180 degrees about +Z, the last key stored as -q: half way between the last two the
// node has turned 135 degrees (the shorter arc), not -45 (the longer).
TEST(GltfAnimation, RotationSlerpsAlongTheShorterArc) {
    const auto xAxis = [](const Scene& s) {
        return glm::vec3(instanceOf(s, "spin").objectToWorld * glm::vec4(1, 0, 0, 0));
    };
    EXPECT_VEC_NEAR(xAxis(load("animated_nodes.gltf", "samplers", 0.5)), glm::vec3(kS, kS, 0),
                    kEps);
    EXPECT_VEC_NEAR(xAxis(load("animated_nodes.gltf", "samplers", 1.5)), glm::vec3(-kS, kS, 0),
                    kEps);
    const float c = std::cos(std::numbers::pi_v<float> / 8),
                s = std::sin(std::numbers::pi_v<float> / 8);
    // 22.5 degrees at t = 0.25: slerp keeps the angular speed constant.
    EXPECT_VEC_NEAR(xAxis(load("animated_nodes.gltf", "samplers", 0.25)), glm::vec3(c, s, 0), kEps);
}

TEST(GltfAnimation, UnknownAnimationIsRefusedListingTheFilesOnes) {
    test::expectSceneError([] { load("animated_nodes.gltf", "dance", 0.0); },
                           testScene("animated_nodes.gltf"),
                           {"animations", "no animation 'dance'", "0 'samplers'"});
    test::expectSceneError([] { load("animated_nodes.gltf", "1", 0.0); },
                           testScene("animated_nodes.gltf"), {"no animation '1'"});
}

TEST(GltfAnimation, KeyTimesThatDoNotIncreaseAreRefused) {
    const auto dir = test::freshTestDir();
    test::GltfBuilder b = test::GltfBuilder::triangle();
    const int times = b.addFloats({0.0f, 1.0f, 1.0f}, "SCALAR", 1);
    const int values = b.addFloats({0, 0, 0, 1, 0, 0, 2, 0, 0}, "VEC3", 3);
    b.doc["animations"] = {
        {{"samplers", {{{"input", times}, {"output", values}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}}}};
    const auto file = b.writeEmbedded(dir, "times");
    test::expectSceneError(
        [&] {
            GltfLoadOptions o;
            o.animation = "0";
            loadGltf(file, o);
        },
        file, {"accessors[3]", "not strictly increasing"});
}

TEST(GltfAnimation, OutputCountMustMatchTheKeys) {
    const auto dir = test::freshTestDir();
    test::GltfBuilder b = test::GltfBuilder::triangle();
    const int times = b.addFloats({0.0f, 1.0f}, "SCALAR", 1);
    const int values = b.addFloats({0, 0, 0, 1, 0, 0}, "VEC3", 3);
    b.doc["animations"] = {
        {{"samplers", {{{"input", times}, {"output", values}, {"interpolation", "CUBICSPLINE"}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "scale"}}}}}}}};
    const auto file = b.writeEmbedded(dir, "count");
    test::expectSceneError(
        [&] {
            GltfLoadOptions o;
            o.animation = "0";
            loadGltf(file, o);
        },
        file, {"animations[0].samplers[0].output", "6 values for 2 keys of 9"});
}

}  // namespace
}  // namespace gabortrace
