// Direct lighting against closed forms: a Lambert plane under a directional light is
// E cos(theta) albedo / pi everywhere; under a point light I cos(theta) / d^2 albedo / pi
// at each pixel; a spot light cuts off outside its cone; an occluder casts a black shadow.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "geometry/camera.h"
#include "render_test_scenes.h"

namespace gabortrace {
namespace {

constexpr float kAlbedo = 0.6f;

Scene litPlane(const Light& light) {
    Scene scene;
    const int mat = testing::addMaterial(scene, glm::vec3(kAlbedo), 0.0f, 1.0f);
    testing::addInstance(scene, testing::makePlane(10.0f, mat));
    scene.lights.push_back(light);
    testing::computeBounds(scene);
    return scene;
}

RenderSettings smallSettings() {
    RenderSettings s;
    s.width = 40;
    s.height = 30;
    s.spp = 8;
    s.maxDepth = 4;
    return s;
}

const Camera kTopCamera = testing::lookAt({0.3f, 6.0f, 2.0f}, {0, 0, 0}, 0.9f);

TEST(RenderDirectLight, DirectionalLightOnLambertPlane) {
    Light sun;
    sun.type = Light::Type::Directional;
    sun.intensity = 2.5f;
    sun.color = glm::vec3(1.0f, 0.8f, 0.6f);
    const float theta = 0.7f;
    sun.direction = -glm::vec3(std::sin(theta), std::cos(theta), 0.0f);  // points down and -x
    const Scene scene = litPlane(sun);
    const auto r =
        testing::render(scene, std::nullopt, kTopCamera, smallSettings(), MaterialOptions{true});
    const glm::vec3 expected = sun.color * sun.intensity * std::cos(theta) * kAlbedo / 3.14159265f;
    int checked = 0;
    for (int y = 0; y < r.height; ++y) {
        for (int x = 0; x < r.width; ++x) {
            if (r.at(x, y, 3) < 1.0f) continue;
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(r.at(x, y, c), expected[c], 0.01f * expected[c]);
            ++checked;
        }
    }
    EXPECT_EQ(checked, r.width * r.height);  // the plane fills the view
}

TEST(RenderDirectLight, PointLightFollowsInverseSquareAndCosine) {
    Light bulb;
    bulb.type = Light::Type::Point;
    bulb.intensity = 30.0f;
    bulb.position = glm::vec3(1.0f, 2.0f, -0.5f);
    const Scene scene = litPlane(bulb);
    RenderSettings settings = smallSettings();
    const auto r =
        testing::render(scene, std::nullopt, kTopCamera, settings, MaterialOptions{true});
    const RenderCamera cam(kTopCamera, settings.width, settings.height);
    // Pixels whose centre sees a known plane point; the Gaussian filter averages over about a
    // pixel, so compare where the irradiance varies slowly (away from the light's foot).
    for (const glm::vec2 xz :
         {glm::vec2(-3.0f, 1.0f), glm::vec2(2.5f, 0.5f), glm::vec2(-1.0f, -3.0f)}) {
        const glm::vec3 p(xz.x, 0.0f, xz.y);
        const auto film = cam.project(p);
        ASSERT_TRUE(film.has_value());
        const int px = static_cast<int>(film->x), py = static_cast<int>(film->y);
        ASSERT_TRUE(px >= 0 && px < r.width && py >= 0 && py < r.height);
        // The plane point under the pixel centre.
        const CameraRay ray = cam.generateRay({px + 0.5f, py + 0.5f});
        const glm::vec3 q = ray.origin + ray.direction * (-ray.origin.y / ray.direction.y);
        const glm::vec3 d = bulb.position - q;
        const float expected =
            bulb.intensity * (d.y / glm::length(d)) / glm::dot(d, d) * kAlbedo / 3.14159265f;
        EXPECT_NEAR(r.at(px, py, 0), expected, 0.02f * expected) << xz.x << "," << xz.y;
    }
}

TEST(RenderDirectLight, SpotLightConeAndShadow) {
    Light spot;
    spot.type = Light::Type::Spot;
    spot.intensity = 40.0f;
    spot.position = glm::vec3(0.0f, 3.0f, 0.0f);
    spot.direction = glm::vec3(0.0f, -1.0f, 0.0f);
    spot.innerConeAngle = 0.3f;
    spot.outerConeAngle = 0.4f;
    Scene scene = litPlane(spot);
    // A small sphere under the light, off the optical axis so its shadow lands inside the cone.
    testing::addInstance(scene, testing::makeSphere(0.25f, 32, 16),
                         glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, 1.5f, 0.0f)));
    testing::computeBounds(scene);
    RenderSettings settings = smallSettings();
    const auto r =
        testing::render(scene, std::nullopt, kTopCamera, settings, MaterialOptions{true});
    const RenderCamera cam(kTopCamera, settings.width, settings.height);
    auto pixelAt = [&](glm::vec3 p) {
        const glm::vec2 f = *cam.project(p);
        const int x = static_cast<int>(f.x), y = static_cast<int>(f.y);
        EXPECT_TRUE(x >= 0 && x < r.width && y >= 0 && y < r.height) << p.x << "," << p.z;
        return r.at(std::clamp(x, 0, r.width - 1), std::clamp(y, 0, r.height - 1), 0);
    };
    const float lit = 40.0f / 9.0f * kAlbedo / 3.14159265f;  // under the light, inside the cone
    EXPECT_NEAR(pixelAt({-0.3f, 0.0f, -0.3f}), lit * std::pow(3.0f / std::sqrt(9.18f), 3.0f),
                0.03f * lit);
    EXPECT_EQ(pixelAt({2.5f, 0.0f, 1.5f}), 0.0f);  // outside the outer cone
    EXPECT_EQ(pixelAt({0.8f, 0.0f, 0.0f}), 0.0f);  // in the sphere's shadow
}

}  // namespace
}  // namespace gabortrace
