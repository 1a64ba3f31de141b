// The plane test bed's camera: the closed-form Jacobian against finite differences of the
// pixel-to-plane mapping, the mapping against the geometry it describes, and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include <glm/glm.hpp>

#include "aliasing/plane_camera.h"

namespace gabortrace {
namespace {

TEST(PlaneCamera, JacobianMatchesFiniteDifferences) {
    for (const PlaneView& view :
         {PlaneView{}, PlaneView{2.5, 30.0, 90.0, 320, 240, 7.0},
          PlaneView{0.3, 3.0, 20.0, 64, 400, 120.0}, PlaneView{1.0, 75.0, 150.0, 100, 100, 1.0}}) {
        const PlaneCamera camera(view);
        int checked = 0;
        for (int j = 0; j < view.heightPixels; j += 3) {
            for (int i = 0; i < view.width; i += 7) {
                const glm::dvec2 p(i + 0.5, j + 0.5);
                // Keep the central difference's reach (h = 1e-3 px) well below the horizon.
                if (camera.pixelsBelowHorizon(p) < 0.05) continue;
                const double h = 1e-3;
                const glm::dvec2 dx = (*camera.noisePoint(p + glm::dvec2(h, 0)) -
                                       *camera.noisePoint(p - glm::dvec2(h, 0))) / (2 * h);
                const glm::dvec2 dy = (*camera.noisePoint(p + glm::dvec2(0, h)) -
                                       *camera.noisePoint(p - glm::dvec2(0, h))) / (2 * h);
                const glm::dmat2 J = camera.jacobian(p);
                // Relative to the Jacobian's size (its entries may be 0, as dZ/dpx is).
                const double scale = std::max({glm::length(J[0]), glm::length(J[1])});
                EXPECT_LT(glm::length(J[0] - dx), 1e-3 * scale) << "pixel " << i << "," << j;
                EXPECT_LT(glm::length(J[1] - dy), 1e-3 * scale) << "pixel " << i << "," << j;
                ++checked;
            }
        }
        EXPECT_GT(checked, 100);
    }
}

TEST(PlaneCamera, CentreRayHitsWhereThePitchSays) {
    const PlaneView view{2.0, 20.0, 60.0, 200, 100, 10.0};
    const PlaneCamera camera(view);
    const double p = 20.0 * std::numbers::pi / 180.0;
    const glm::dvec2 centre(100.0, 50.0);
    const glm::dvec2 hit = *camera.noisePoint(centre);
    EXPECT_NEAR(hit.x, 0.0, 1e-12);
    EXPECT_NEAR(hit.y, 10.0 * 2.0 / std::tan(p), 1e-9);  // ground distance h / tan(pitch)
    EXPECT_NEAR(camera.distance(centre), 2.0 / std::sin(p), 1e-12);
    // The right edge of the centre row is tan(fov / 2) across per unit of depth along the ray.
    const glm::dvec2 edge = *camera.noisePoint(glm::dvec2(200.0, 50.0));
    EXPECT_NEAR(edge.x, 10.0 * camera.distance(centre) * std::tan(30.0 * std::numbers::pi / 180),
                1e-9);
    // Distance is the length of the ray to the hit: sqrt(X^2 + h^2 + Z^2).
    const glm::dvec2 q(37.5, 88.5);
    const glm::dvec2 w = *camera.noisePoint(q) / view.scale;
    EXPECT_NEAR(camera.distance(q), std::sqrt(w.x * w.x + 4.0 + w.y * w.y), 1e-12);
}

TEST(PlaneCamera, HorizonSeparatesPlaneFromSky) {
    const PlaneView view{1.0, 8.0, 60.0, 256, 144, 50.0};
    const PlaneCamera camera(view);
    const double t = 2.0 * std::tan(30.0 * std::numbers::pi / 180.0) / 256.0;
    EXPECT_NEAR(camera.horizonRow(), 72.0 - std::tan(8.0 * std::numbers::pi / 180.0) / t, 1e-9);
    EXPECT_NEAR(camera.pixelsBelowHorizon(glm::dvec2(10.0, camera.horizonRow())), 0.0, 1e-9);
    EXPECT_FALSE(camera.noisePoint(glm::dvec2(10.0, camera.horizonRow() - 0.5)).has_value());
    EXPECT_TRUE(camera.noisePoint(glm::dvec2(10.0, camera.horizonRow() + 0.5)).has_value());
    EXPECT_NEAR(camera.pixelsBelowHorizon(glm::dvec2(3.0, camera.horizonRow() + 2.0)), 2.0, 1e-9);
    // Toward the horizon the footprint grows without bound.
    const double nearSize = std::abs(glm::determinant(camera.jacobian(glm::dvec2(128, 143.5))));
    const glm::dvec2 nearHorizon(128, camera.horizonRow() + 1);
    const double farSize = std::abs(glm::determinant(camera.jacobian(nearHorizon)));
    EXPECT_GT(farSize, 1000.0 * nearSize);
}

TEST(PlaneCamera, ValidationNamesTheFlag) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto message = [](PlaneView v) { return validatePlaneView(v); };
    EXPECT_EQ(message(PlaneView{}), "");
    PlaneView v;
    for (double bad : {0.0, -1.0, nan}) {
        v = PlaneView{};
        v.height = bad;
        EXPECT_EQ(message(v).rfind("--height", 0), 0u) << bad;
    }
    for (double bad : {0.0, 90.0, -5.0, 120.0, nan}) {
        v = PlaneView{};
        v.pitchDegrees = bad;
        EXPECT_EQ(message(v).rfind("--pitch", 0), 0u) << bad;
    }
    for (double bad : {0.0, 180.0, 200.0, nan}) {
        v = PlaneView{};
        v.fovDegrees = bad;
        EXPECT_EQ(message(v).rfind("--fov", 0), 0u) << bad;
    }
    for (int bad : {0, -3, 16385}) {
        v = PlaneView{};
        v.width = bad;
        EXPECT_EQ(message(v).rfind("--res", 0), 0u) << bad;
    }
    v = PlaneView{};
    v.scale = std::numeric_limits<double>::infinity();
    EXPECT_EQ(message(v).rfind("--scale", 0), 0u);
    EXPECT_THROW(PlaneCamera{v}, std::invalid_argument);
}

}  // namespace
}  // namespace gabortrace
