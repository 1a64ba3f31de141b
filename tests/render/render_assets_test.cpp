// The shared Khronos sample assets (../shared/assets/gltf) through loader and renderer:
// every file renders at 64x64 with finite pixels and something in view, Cameras renders
// from each of its cameras, and TextureCoordinateTest shows each quad's own corner of its
// texture (which a flipped or swapped texture coordinate would get wrong). Skipped when
// the assets are absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/gltf_loader.h"
#include "render_test_scenes.h"

namespace gabortrace {
namespace {

namespace fs = std::filesystem;

fs::path assetsDir() {
    return fs::path(GABORTRACE_SHARED_DIR) / "assets" / "gltf";
}

#define SKIP_WITHOUT_ASSETS()                                                  \
    if (!fs::is_directory(assetsDir())) {                                      \
        GTEST_SKIP() << "shared assets not found at " << assetsDir().string(); \
    }

RenderSettings tiny(int w = 64, int h = 64, int spp = 4) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.spp = spp;
    s.maxDepth = 4;
    return s;
}

TEST(RenderAssets, EverySharedAssetRendersAt64x64) {
    SKIP_WITHOUT_ASSETS();
    int files = 0;
    for (const auto& entry : fs::directory_iterator(assetsDir())) {
        const fs::path p = entry.path();
        if (p.extension() != ".gltf" && p.extension() != ".glb") continue;
        SCOPED_TRACE(p.filename().string());
        ++files;
        const Scene scene = loadGltf(p);
        ASSERT_FALSE(scene.worldBounds.empty());
        const Camera cam = selectCamera(scene, "", 1.0f);
        const auto r = testing::render(scene, std::nullopt, cam, tiny());
        EXPECT_EQ(r.stats.invalidSamples, 0u);
        int covered = 0;
        double sum = 0.0;
        bool finite = true;
        for (int y = 0; y < r.height; ++y) {
            for (int x = 0; x < r.width; ++x) {
                for (std::size_t c = 0; c < Film::channelNames().size(); ++c) {
                    finite = finite && std::isfinite(r.at(x, y, static_cast<int>(c)));
                }
                if (r.at(x, y, 3) > 0.5f) ++covered;
                sum += r.at(x, y, 0) + r.at(x, y, 1) + r.at(x, y, 2);
            }
        }
        EXPECT_TRUE(finite);
        // The model is in view and takes a fair part of the frame, and the image is lit.
        EXPECT_GT(covered, 64 * 64 / 20);
        EXPECT_GT(sum, 0.0);
    }
    EXPECT_GE(files, 9);
}

TEST(RenderAssets, CamerasRendersFromEachCamera) {
    SKIP_WITHOUT_ASSETS();
    const Scene scene = loadGltf(assetsDir() / "Cameras.gltf");
    ASSERT_EQ(scene.cameras.size(), 2u);
    std::vector<std::vector<float>> alphas;
    for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
        SCOPED_TRACE(i);
        const Camera cam = selectCamera(scene, std::to_string(i), 1.0f);
        EXPECT_EQ(cam.type, i == 0 ? Camera::Type::Perspective : Camera::Type::Orthographic);
        const auto r = testing::render(scene, std::nullopt, cam, tiny());
        std::vector<float> alpha;
        int covered = 0;
        for (int y = 0; y < r.height; ++y) {
            for (int x = 0; x < r.width; ++x) {
                alpha.push_back(r.at(x, y, 3));
                if (r.at(x, y, 3) > 0.5f) ++covered;
            }
        }
        // The quad is in front of both cameras and covers part, not all, of the view.
        EXPECT_GT(covered, 100);
        EXPECT_LT(covered, 64 * 64);
        alphas.push_back(alpha);
    }
    // Perspective and orthographic projections of one quad cover different pixels.
    int differing = 0;
    for (std::size_t k = 0; k < alphas[0].size(); ++k) {
        if (std::abs(alphas[0][k] - alphas[1][k]) > 0.5f) ++differing;
    }
    EXPECT_GT(differing, 20);
}

float srgbDecode(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        ma += a[i];
        mb += b[i];
    }
    ma /= a.size();
    mb /= b.size();
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb + 1e-30);
}

TEST(RenderAssets, TextureCoordinateTestShowsEachQuadsLabel) {
    SKIP_WITHOUT_ASSETS();
    const Scene scene = loadGltf(assetsDir() / "TextureCoordinateTest.gltf");
    ASSERT_EQ(scene.images.size(), 1u);
    const Image& img = scene.images[0];
    ASSERT_EQ(img.bitsPerChannel, 8);
    ASSERT_EQ(img.width, 512);
    ASSERT_EQ(img.height, 512);

    // Front-on orthographic view of the 2.4 m model at 200 pixels per metre: about one pixel
    // per texel on the quads.
    Camera cam;
    cam.type = Camera::Type::Orthographic;
    cam.xmag = cam.ymag = 1.28f;
    cam.cameraToWorld = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, 5.0f));
    RenderSettings settings = tiny(512, 512, 4);
    settings.integrator = IntegratorKind::Albedo;
    const auto r = testing::render(scene, std::nullopt, cam, settings);
    const RenderCamera rc(cam, settings.width, settings.height);

    // The sample's description: each coloured quad shows, the right way up, the label of its
    // own corner of the texture ("Top Left" on the top-left quad, ...), because uv (0, 0) is
    // the image's top-left corner. Each quad is 1 m square and shows 0.4 x 0.4 of the image.
    struct Quad {
        const char* name;
        glm::vec2 topLeft;  // of the quad in the model plane (x, y)
        glm::vec2 uv0;      // uv there
        int label[4];       // texel box around the quad's label: x0 y0 x1 y1
    };
    const Quad quads[] = {
        {"TopLeft", {-1.2f, 1.2f}, {0.0f, 0.0f}, {30, 40, 130, 80}},
        {"TopRight", {0.2f, 1.2f}, {0.6f, 0.0f}, {370, 40, 480, 80}},
        {"BottomLeft", {-1.2f, -0.2f}, {0.0f, 0.6f}, {30, 415, 120, 475}},
        {"BottomRight", {0.2f, -0.2f}, {0.6f, 0.6f}, {390, 415, 480, 475}},
    };
    auto texel = [&](int x, int y) {
        const std::uint8_t* p =
            &img.data[(static_cast<std::size_t>(y) * img.width + x) * img.channels];
        return 0.2126 * srgbDecode(p[0] / 255.0f) + 0.7152 * srgbDecode(p[1] / 255.0f) +
               0.0722 * srgbDecode(p[2] / 255.0f);
    };
    for (const Quad& q : quads) {
        SCOPED_TRACE(q.name);
        std::vector<double> rendered, expected, flippedV, flippedU;
        for (int ty = q.label[1]; ty < q.label[3]; ++ty) {
            for (int tx = q.label[0]; tx < q.label[2]; ++tx) {
                const glm::vec2 uv((tx + 0.5f) / img.width, (ty + 0.5f) / img.height);
                const glm::vec3 p(q.topLeft.x + (uv.x - q.uv0.x) / 0.4f,
                                  q.topLeft.y - (uv.y - q.uv0.y) / 0.4f, 0.0f);
                const glm::vec2 film = *rc.project(p);
                const int px = static_cast<int>(film.x), py = static_cast<int>(film.y);
                ASSERT_TRUE(px >= 0 && px < r.width && py >= 0 && py < r.height);
                rendered.push_back(0.2126 * r.at(px, py, 4) + 0.7152 * r.at(px, py, 5) +
                                   0.0722 * r.at(px, py, 6));
                expected.push_back(texel(tx, ty));
                flippedV.push_back(texel(tx, img.height - 1 - ty));
                flippedU.push_back(texel(img.width - 1 - tx, ty));
            }
        }
        // The rendered label matches the texture's (blurred only by the pixel filter) ...
        EXPECT_GT(correlation(rendered, expected), 0.8);
        // ... and not what a flipped v or u would have put there (the other labels).
        EXPECT_LT(correlation(rendered, flippedV), 0.6);
        EXPECT_LT(correlation(rendered, flippedU), 0.6);
    }
    // The quads keep their colours: the albedo at each quad's centre is its base colour
    // factor (the texture is plain white there, between label and cross).
    const glm::vec3 tints[4] = {
        {0.8f, 0.8f, 0.0f}, {0.8f, 0.08f, 0.0f}, {0.0f, 0.16f, 0.8f}, {0.0f, 0.8f, 0.0f}};
    for (int k = 0; k < 4; ++k) {
        const glm::vec2 c = quads[k].topLeft + glm::vec2(0.5f, -0.5f);  // plain white texels
        const glm::vec2 film = *rc.project({c.x, c.y, 0.0f});
        for (int ch = 0; ch < 3; ++ch) {
            EXPECT_NEAR(r.at(static_cast<int>(film.x), static_cast<int>(film.y), 4 + ch),
                        tints[k][ch], 0.02f)
                << quads[k].name;
        }
    }
}

}  // namespace
}  // namespace gabortrace
