// White furnace: inside a uniform environment of radiance 1, energy-conserving white
// materials must look exactly like the environment: a Lambert sphere of albedo 1 and
// white GGX metal spheres at several roughnesses. Any energy lost or gained by the BSDF,
// its sampling or MIS shows up as a visible sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "render_test_scenes.h"

namespace gabortrace {
namespace {

struct FurnaceResult {
    double sphereMean = 0.0;
    double rmsError = 0.0;  // per-pixel deviation from 1 over the whole image
    int spherePixels = 0;
    float minValue = 1e30f, maxValue = -1e30f;
    bool allFinite = true;
};

// `layers` sets the material's extensions (coat, transmission, volume) beyond the core factors.
FurnaceResult furnace(float metallic, float roughness, bool diffuseOnly,
                      const std::function<void(Material&)>& layers = {}) {
    Scene scene;
    const int mat = testing::addMaterial(scene, glm::vec3(1.0f), metallic, roughness);
    if (layers) layers(scene.materials[static_cast<std::size_t>(mat)]);
    testing::addInstance(scene, testing::makeSphere(1.0f, 96, 48, mat));
    testing::computeBounds(scene);
    RenderSettings settings;
    settings.width = settings.height = 32;
    settings.spp = 256;
    settings.maxDepth = 16;
    settings.seed = 7;
    const auto r = testing::render(scene, Environment::uniform(glm::vec3(1.0f)),
                                   testing::lookAt({0, 0, 4}, {0, 0, 0}, 0.6f), settings,
                                   MaterialOptions{diffuseOnly});
    FurnaceResult f;
    EXPECT_EQ(r.stats.invalidSamples, 0u);
    for (int y = 0; y < r.height; ++y) {
        for (int x = 0; x < r.width; ++x) {
            for (std::size_t c = 0; c < Film::channelNames().size(); ++c) {
                if (!std::isfinite(r.at(x, y, static_cast<int>(c)))) f.allFinite = false;
            }
            for (int c = 0; c < 3; ++c) {
                f.rmsError += (r.at(x, y, c) - 1.0) * (r.at(x, y, c) - 1.0);
                f.minValue = std::min(f.minValue, r.at(x, y, c));
                f.maxValue = std::max(f.maxValue, r.at(x, y, c));
            }
            if (r.at(x, y, 3) == 1.0f) {  // every sample hit the sphere
                f.sphereMean += (r.at(x, y, 0) + r.at(x, y, 1) + r.at(x, y, 2)) / 3.0;
                ++f.spherePixels;
            }
        }
    }
    f.sphereMean /= std::max(1, f.spherePixels);
    f.rmsError = std::sqrt(f.rmsError / (3.0 * r.width * r.height));
    return f;
}

void expectFurnace(const FurnaceResult& f, const char* what) {
    EXPECT_TRUE(f.allFinite) << what;
    EXPECT_GT(f.spherePixels, 400) << what;  // the sphere fills most of the frame
    EXPECT_NEAR(f.sphereMean, 1.0, 0.01) << what;
    // Per pixel, 256 samples leave Monte Carlo noise (a few percent for rough metal), but
    // nothing like a visible sphere: a bias would show as a mean offset, a broken
    // estimator as outliers.
    EXPECT_LT(f.rmsError, 0.05) << what;
    EXPECT_GT(f.minValue, 0.8f) << what;
    EXPECT_LT(f.maxValue, 1.2f) << what;
}

TEST(Furnace, LambertSphereOfAlbedoOne) {
    expectFurnace(furnace(0.0f, 1.0f, true), "lambert");
}

TEST(Furnace, WhiteDielectricSphere) {
    // glTF's dielectric (specular layer over diffuse) with a white base is energy-conserving.
    expectFurnace(furnace(0.0f, 0.5f, false), "dielectric r=0.5");
}

TEST(Furnace, ClearcoatOverWhiteDielectric) {
    // KHR_materials_clearcoat over the white dielectric: what the coat reflects the base no
    // longer does, through the whole renderer (the coat's lobe choice and MIS included).
    expectFurnace(furnace(0.0f, 1.0f, false,
                          [](Material& m) {
                              m.clearcoatFactor = 1.0f;
                              m.clearcoatRoughnessFactor = 0.3f;
                          }),
                  "clearcoat r=0.3 over dielectric r=1");
}

// The coat over rough white metal read 0.958 to 0.962 before the compensation of the coat's
// reciprocal attenuation (coat_compensation.h).
TEST(Furnace, ClearcoatOverRoughWhiteMetal) {
    expectFurnace(furnace(1.0f, 1.0f, false,
                          [](Material& m) {
                              m.clearcoatFactor = 1.0f;
                              m.clearcoatRoughnessFactor = 0.1f;
                          }),
                  "clearcoat r=0.1 over metal r=1");
}

// KHR_materials_transmission with KHR_materials_volume: a smooth glass sphere without
// absorption refracts everything it does not reflect, in and out again (the 1 / eta^2 of
// entering undone by leaving), so it vanishes in the furnace.
TEST(Furnace, SmoothGlassSphere) {
    expectFurnace(furnace(0.0f, 0.0f, false,
                          [](Material& m) {
                              m.transmissionFactor = 1.0f;
                              m.thicknessFactor = 1.0f;
                          }),
                  "glass sphere r=0");
}

// Without a volume the sphere is two thin sheets, energy-conserving at any roughness (the
// compensation lobe), here rough, half glass and under a coat.
TEST(Furnace, RoughThinGlassHalfTransmissiveUnderCoat) {
    expectFurnace(furnace(0.0f, 0.6f, false,
                          [](Material& m) {
                              m.transmissionFactor = 0.5f;
                              m.clearcoatFactor = 1.0f;
                              m.clearcoatRoughnessFactor = 0.1f;
                          }),
                  "thin glass r=0.6 t=0.5 under a coat");
}

TEST(Furnace, GgxMetalRoughness01) {
    expectFurnace(furnace(1.0f, 0.1f, false), "ggx r=0.1");
}
TEST(Furnace, GgxMetalRoughness05) {
    expectFurnace(furnace(1.0f, 0.5f, false), "ggx r=0.5");
}
TEST(Furnace, GgxMetalRoughness10) {
    expectFurnace(furnace(1.0f, 1.0f, false), "ggx r=1.0");
}

}  // namespace
}  // namespace gabortrace
