// A smooth glass sphere (KHR_materials_transmission + _volume) in front of an unlit
// checkerboard, against the closed form: each pixel's ray refracted into the sphere and out
// again by Snell's law, meeting the board where the render must show that square, dimmed by the
// two interfaces' Fresnel transmittance; and Beer-Lambert absorption along the centre ray.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include "geometry/ray_differentials.h"
#include "render_test_scenes.h"
#include "shading/bsdf_transmission.h"

namespace gabortrace {
namespace {

constexpr float kIor = 1.5f;
constexpr float kBoardZ = -3.0f;   // the board's plane, behind the unit sphere at the origin
constexpr float kSquare = 0.5f;    // side of a checker square
constexpr int kBoardSquares = 24;  // per side, centred on the axis
constexpr int kSide = 48;          // image pixels per side

// The board's colour at (x, y): white where the squares' parity is even. Squares are offset
// by half a side so that the axis meets the middle of a white one.
bool whiteAt(float x, float y) {
    const int i = static_cast<int>(std::floor(x / kSquare + 0.5f));
    const int j = static_cast<int>(std::floor(y / kSquare + 0.5f));
    return ((i + j) & 1) == 0;
}

// The checkerboard as quads of two unlit materials, facing +z at z = kBoardZ.
void addBoard(Scene& scene) {
    Mesh board;
    board.name = "board";
    for (int colour = 0; colour < 2; ++colour) {
        Material m;
        m.baseColorFactor = glm::vec4(glm::vec3(colour == 0 ? 1.0f : 0.0f), 1.0f);
        m.unlit = true;
        scene.materials.push_back(m);
        Mesh mesh;
        mesh.material = static_cast<int>(scene.materials.size()) - 1;
        for (int i = -kBoardSquares / 2; i < kBoardSquares / 2; ++i) {
            for (int j = -kBoardSquares / 2; j < kBoardSquares / 2; ++j) {
                if ((((i + j) & 1) == 0) != (colour == 0)) continue;
                const float x0 = (i - 0.5f) * kSquare, y0 = (j - 0.5f) * kSquare;
                const std::uint32_t base = static_cast<std::uint32_t>(mesh.positions.size());
                mesh.positions.insert(mesh.positions.end(), {{x0, y0, kBoardZ},
                                                             {x0 + kSquare, y0, kBoardZ},
                                                             {x0 + kSquare, y0 + kSquare, kBoardZ},
                                                             {x0, y0 + kSquare, kBoardZ}});
                mesh.normals.insert(mesh.normals.end(), 4, glm::vec3(0, 0, 1));
                mesh.indices.insert(mesh.indices.end(),
                                    {base, base + 1, base + 2, base, base + 2, base + 3});
            }
        }
        testing::addInstance(scene, std::move(mesh));
    }
}

struct Traced {
    bool throughSphere = false;
    glm::vec2 board{0.0f};       // where the ray meets the board
    float transmittance = 1.0f;  // the two interfaces' Fresnel transmittance
    float insideLength = 0.0f;
};

// Entry point of a ray into the unit sphere at the origin (smaller root), or t < 0.
float sphereEntry(const glm::vec3& o, const glm::vec3& d) {
    const float b = glm::dot(o, d), c = glm::dot(o, o) - 1.0f;
    const float disc = b * b - c;
    return disc > 0.0f ? -b - std::sqrt(disc) : -1.0f;
}

Traced traceClosedForm(const glm::vec3& origin, const glm::vec3& dir) {
    Traced out;
    glm::vec3 o = origin, d = dir;
    const float t0 = sphereEntry(o, d);
    if (t0 > 0.0f) {
        out.throughSphere = true;
        const glm::vec3 p0 = o + t0 * d, n0 = glm::normalize(p0);
        out.transmittance *= 1.0f - dielectricFresnel(-glm::dot(d, n0), kIor);
        const glm::vec3 d1 = glm::refract(d, n0, 1.0f / kIor);
        // Inside, the far intersection is the larger root from p0.
        const float t1 = -2.0f * glm::dot(p0, d1);
        const glm::vec3 p1 = p0 + t1 * d1, n1 = glm::normalize(p1);
        out.insideLength = t1;
        out.transmittance *= 1.0f - dielectricFresnel(glm::dot(d1, n1), 1.0f / kIor);
        o = p1;
        d = glm::refract(d1, -n1, kIor);
    }
    const float t = (kBoardZ - o.z) / d.z;
    out.board = glm::vec2(o + t * d);
    return out;
}

Camera glassCamera() {
    return testing::lookAt({0, 0, 4}, {0, 0, 0}, 0.6f);
}

testing::TestRender renderGlass(const glm::vec3& attenuationColor, int spp) {
    Scene scene;
    Material glass;
    glass.metallicFactor = 0.0f;
    glass.roughnessFactor = 0.0f;
    glass.transmissionFactor = 1.0f;
    glass.thicknessFactor = 1.0f;
    glass.attenuationColor = attenuationColor;
    glass.attenuationDistance = 1.0f;
    scene.materials.push_back(glass);
    testing::addInstance(scene, testing::makeSphere(1.0f, 192, 96, 0));
    addBoard(scene);
    testing::computeBounds(scene);
    RenderSettings settings;
    settings.width = settings.height = kSide;
    settings.spp = spp;
    settings.maxDepth = 12;
    settings.seed = 3;
    // Black surroundings (without any, the renderer would light the scene with its default
    // sky): the board is all the light there is.
    return testing::render(scene, Environment::uniform(glm::vec3(0.0f)), glassCamera(), settings);
}

TEST(RenderGlass, SphereRefractsTheCheckerboardAsSnellSays) {
    const testing::TestRender r = renderGlass(glm::vec3(1.0f), 256);
    const Camera camera = glassCamera();
    int tested = 0, white = 0, black = 0;
    for (int y = 0; y < kSide; ++y) {
        for (int x = 0; x < kSide; ++x) {
            // Only pixels whose whole filter footprint (+-1.5 pixels) sees one square through
            // the sphere: the closed form is for a ray, the pixel a Gaussian-weighted average.
            bool uniform = true, isWhite = false, through = true;
            float transmittance = 0.0f;
            for (int k = 0; k < 25 && uniform; ++k) {
                const glm::vec2 film(x + 0.5f + 0.75f * (k % 5 - 2),
                                     y + 0.5f + 0.75f * (k / 5 - 2));
                const RayDifferential ray = cameraRayDifferential(camera, kSide, kSide, film);
                const Traced t = traceClosedForm(ray.origin, ray.direction);
                const bool w = whiteAt(t.board.x, t.board.y);
                if (k == 0) isWhite = w;
                uniform = w == isWhite && t.throughSphere;
                through = through && t.throughSphere;
                if (k == 12) transmittance = t.transmittance;
            }
            if (!uniform || !through) continue;
            ++tested;
            (isWhite ? white : black)++;
            const float want = isWhite ? transmittance : 0.0f;
            // 256 samples, each choosing reflection (into the black surroundings) at either
            // interface about 4% of the time: within 2% (internal reflections add less).
            EXPECT_NEAR(r.at(x, y, 1), want, 0.02f) << "pixel " << x << ", " << y;
        }
    }
    // The ball lens inverts and magnifies: most of its disc is tested, in both colours.
    EXPECT_GT(tested, 150);
    EXPECT_GT(white, 40);
    EXPECT_GT(black, 40);
}

TEST(RenderGlass, VolumeAbsorbsAlongThePathInside) {
    // attenuationColor c at attenuationDistance 1: the centre ray crosses 2 units of glass, so
    // the centre pixel keeps c^2 of the clear sphere's light, per channel.
    const glm::vec3 colour(0.8f, 0.5f, 0.3f);
    const testing::TestRender clear = renderGlass(glm::vec3(1.0f), 64);
    const testing::TestRender tinted = renderGlass(colour, 64);
    const int c = kSide / 2;
    const RayDifferential ray =
        cameraRayDifferential(glassCamera(), kSide, kSide, glm::vec2(c + 0.5f, c + 0.5f));
    const Traced t = traceClosedForm(ray.origin, ray.direction);
    ASSERT_TRUE(whiteAt(t.board.x, t.board.y));
    EXPECT_NEAR(t.insideLength, 2.0f, 1e-3f);
    double sumClear[3] = {0, 0, 0}, sumTinted[3] = {0, 0, 0};
    for (int y = c - 1; y <= c; ++y) {
        for (int x = c - 1; x <= c; ++x) {
            for (int k = 0; k < 3; ++k) {
                sumClear[k] += clear.at(x, y, k);
                sumTinted[k] += tinted.at(x, y, k);
            }
        }
    }
    for (int k = 0; k < 3; ++k) {
        const double want = std::pow(colour[k], t.insideLength);
        EXPECT_NEAR(sumTinted[k] / sumClear[k], want, 0.04 * want + 0.005) << "channel " << k;
    }
}

}  // namespace
}  // namespace gabortrace
