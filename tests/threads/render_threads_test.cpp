// The render loop with several threads: what scripts/test runs under ThreadSanitizer (its
// TSan tree builds only this executable). Each test also holds without TSan: the image does
// not depend on the thread count, and a render cancelled from a worker's progress callback
// stops cleanly with finite values.
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "geometry/camera.h"
#include "render_test_scenes.h"
#include "scene/gltf_loader.h"

namespace gabortrace {
namespace {

constexpr int kThreads = 4;

RenderSettings smallRender(int threads) {
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.spp = 2;
    s.seed = 3;
    s.threads = threads;
    s.tileSize = 8;
    return s;
}

// Noise textures (the default scene) and an image texture through OIIO's TextureSystem, whose
// per-thread caches every worker shares (the quad), with the default sky.
void expectSameImageForOneAndManyThreads(const std::filesystem::path& file) {
    const Scene scene = loadGltf(file);
    const Camera camera = defaultCamera(scene.worldBounds, 32.0f / 24.0f);
    const auto one = testing::render(scene, std::nullopt, camera, smallRender(1));
    const auto many = testing::render(scene, std::nullopt, camera, smallRender(kThreads));
    ASSERT_EQ(one.pixels.size(), many.pixels.size());
    EXPECT_EQ(std::memcmp(one.pixels.data(), many.pixels.data(), one.pixels.size() * sizeof(float)),
              0)
        << file;
}

TEST(RenderThreads, DefaultSceneIsTheSameOnOneAndFourThreads) {
    expectSameImageForOneAndManyThreads(GABORTRACE_SOURCE_DIR "/scenes/default.gltf");
}

TEST(RenderThreads, ImageTexturedQuadIsTheSameOnOneAndFourThreads) {
    expectSameImageForOneAndManyThreads(GABORTRACE_SOURCE_DIR "/tests/data/gltf/quad/quad.gltf");
}

// Glass (transmission, refraction, absorption, the medium a path is in) and sheen (its table,
// built on first use by whichever thread gets there) under a sun.
TEST(RenderThreads, GlassAndSheenScenesAreTheSameOnOneAndFourThreads) {
    expectSameImageForOneAndManyThreads(GABORTRACE_SOURCE_DIR "/tests/scenes/glass.gltf");
    expectSameImageForOneAndManyThreads(GABORTRACE_SOURCE_DIR "/tests/scenes/sheen.gltf");
}

// Cancellation as SIGINT does it: a flag set while workers run (here by the progress
// callback, itself called from the workers), read between tiles.
TEST(RenderThreads, CancelFromAWorkerStopsBetweenTiles) {
    const Scene scene = loadGltf(GABORTRACE_SOURCE_DIR "/scenes/default.gltf");
    const Camera camera = defaultCamera(scene.worldBounds, 32.0f / 24.0f);
    RenderSettings settings = smallRender(kThreads);
    settings.spp = 16;
    PreparedScene prepared(scene, std::nullopt, camera, settings.width, settings.height);
    std::atomic<bool> cancel{false};
    std::atomic<int> calls{0};
    RenderStats stats;
    const Film film = renderImage(
        prepared.context(), settings,
        [&](const RenderProgress&) {
            if (calls.fetch_add(1) == 2) cancel.store(true);
        },
        &cancel, &stats);
    EXPECT_TRUE(stats.cancelled);
    EXPECT_LT(stats.samples, std::uint64_t{32 * 24 * 16});
    for (float v : film.resolve())
        ASSERT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace gabortrace
