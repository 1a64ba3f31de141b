// Sample clamping (--clamp-direct, --clamp-indirect): off changes nothing, a limit bounds each
// sample's light of its kind and only ever removes energy, and what the camera sees directly
// is never clamped.
#include <gtest/gtest.h>

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include "render_test_scenes.h"

namespace gabortrace {
namespace {

constexpr int kSize = 24;
constexpr int kAlpha = 3;

// A white sphere resting on a white floor in a uniform environment of 1, seen from above at
// an angle with sky around it: direct light everywhere, interreflections where they meet.
testing::TestRender renderScene(float clampDirect, float clampIndirect) {
    Scene scene;
    const int m = testing::addMaterial(scene, glm::vec3(0.8f), 0.0f, 1.0f);
    testing::addInstance(scene, testing::makeSphere(1.0f, 48, 24, m),
                         glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 1.0f, 0.0f)));
    testing::addInstance(scene, testing::makePlane(2.0f, m));
    testing::computeBounds(scene);
    RenderSettings s;
    s.width = s.height = kSize;
    s.spp = 16;
    s.seed = 3;
    s.maxDepth = 6;
    s.threads = 2;
    s.clampDirect = clampDirect;
    s.clampIndirect = clampIndirect;
    return testing::render(scene, Environment::uniform(glm::vec3(1.0f)),
                           testing::lookAt({0.0f, 4.0f, 5.0f}, {0.0f, 0.5f, 0.0f}, 0.9f), s);
}

double meanBeauty(const testing::TestRender& r) {
    double sum = 0.0;
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x)
            sum += r.at(x, y, 0) + r.at(x, y, 1) + r.at(x, y, 2);
    }
    return sum / (3.0 * kSize * kSize);
}

TEST(RenderClamp, OffOrOutOfReachChangesNothing) {
    const testing::TestRender off = renderScene(0.0f, 0.0f), far = renderScene(1e30f, 1e30f);
    ASSERT_EQ(off.pixels.size(), far.pixels.size());
    for (std::size_t i = 0; i < off.pixels.size(); ++i)
        ASSERT_EQ(off.pixels[i], far.pixels[i]) << "value " << i;
}

TEST(RenderClamp, LimitsEachSampleAndOnlyRemovesEnergy) {
    const testing::TestRender off = renderScene(0.0f, 0.0f);
    const testing::TestRender indirect = renderScene(0.0f, 0.02f);
    const testing::TestRender both = renderScene(0.05f, 0.05f);
    int covered = 0, sky = 0;
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            for (int c = 0; c < 3; ++c) {
                // The same samples trace the same paths; a clamp can only scale light down.
                EXPECT_LE(indirect.at(x, y, c), off.at(x, y, c) + 1e-6f) << x << "," << y;
                EXPECT_LE(both.at(x, y, c), off.at(x, y, c) + 1e-6f) << x << "," << y;
            }
            if (off.at(x, y, kAlpha) == 1.0f) {
                // Every sample hit the scene: each sample's light is at most 0.05 + 0.05.
                ++covered;
                EXPECT_LE(both.at(x, y, 0), 0.1f + 1e-5f) << x << "," << y;
            } else if (off.at(x, y, kAlpha) == 0.0f) {
                // Only the sky, seen directly: never clamped.
                ++sky;
                EXPECT_EQ(both.at(x, y, 0), 1.0f) << x << "," << y;
            }
        }
    }
    EXPECT_GT(covered, kSize * kSize / 8);
    EXPECT_GT(sky, 0);
    // Interreflections of albedo 0.8 carry far more than 0.02 per sample where sphere and
    // floor meet: clamping them removes energy the unclamped render has.
    EXPECT_LT(meanBeauty(indirect), meanBeauty(off) - 0.01);
    EXPECT_GT(meanBeauty(indirect), meanBeauty(both));
}

}  // namespace
}  // namespace gabortrace
