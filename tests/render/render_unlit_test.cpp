// KHR_materials_unlit in the path tracer: an unlit surface shows its base colour whatever
// lights it, and sends that colour on to the surfaces that see it.
#include <gtest/gtest.h>

#include "render_test_scenes.h"

namespace gabortrace {
namespace {

TEST(RenderUnlit, ShowsItsBaseColourWhateverTheLight) {
    const glm::vec3 colour(0.2f, 0.5f, 0.8f);
    for (float environment : {0.0f, 3.0f}) {
        Scene scene;
        const int mat = testing::addMaterial(scene, colour, 0.0f, 1.0f);
        scene.materials[static_cast<std::size_t>(mat)].unlit = true;
        testing::addInstance(scene, testing::makeSphere(1.0f, 48, 24, mat));
        testing::computeBounds(scene);
        RenderSettings settings;
        settings.width = settings.height = 16;
        settings.spp = 4;
        const auto r = testing::render(scene, Environment::uniform(glm::vec3(environment)),
                                       testing::lookAt({0, 0, 4}, {0, 0, 0}, 0.6f), settings);
        // The centre pixel sees only the sphere: exactly its colour, lit or not.
        for (int c = 0; c < 3; ++c)
            EXPECT_FLOAT_EQ(r.at(8, 8, c), colour[c]) << "environment " << environment;
    }
}

TEST(RenderUnlit, LightsWhatSeesIt) {
    // A white Lambert floor under an unlit hemisphere-filling sphere seen from inside: the
    // floor's radiance is the unlit colour times its albedo (a furnace of the unlit colour).
    Scene scene;
    const int sky = testing::addMaterial(scene, glm::vec3(0.5f), 0.0f, 1.0f);
    scene.materials[static_cast<std::size_t>(sky)].unlit = true;
    scene.materials[static_cast<std::size_t>(sky)].doubleSided = true;
    const int floor = testing::addMaterial(scene, glm::vec3(0.8f), 0.0f, 1.0f);
    testing::addInstance(scene, testing::makeSphere(20.0f, 48, 24, sky));
    testing::addInstance(scene, testing::makePlane(5.0f, floor));
    testing::computeBounds(scene);
    RenderSettings settings;
    settings.width = settings.height = 8;
    settings.spp = 64;
    const auto r = testing::render(scene, std::nullopt,
                                   testing::lookAt({0, 1, 0.01f}, {0, 0, 0}, 0.3f), settings,
                                   MaterialOptions{true});
    double mean = 0.0;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            mean += r.at(x, y, 1) / 64.0;
    EXPECT_NEAR(mean, 0.8 * 0.5, 0.01);
}

}  // namespace
}  // namespace gabortrace
