// The uv and footprint layers of the film: accumulated over the samples that hit, checked
// against the closed form of `gabortrace plane` (uv at the pixel centre, the footprint's major
// axis from PlaneCamera's J), zero where nothing is hit or no noise is read, and written to
// the EXR with the other layers.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "aliasing/plane_camera.h"
#include "geometry/ray_differentials.h"
#include "output/render_output.h"
#include "render_test_scenes.h"
#include "sampling/sampling.h"

namespace gabortrace {
namespace {

namespace fs = std::filesystem;

int channelOf(const std::string& name) {
    const auto& names = Film::channelNames();
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

TEST(RenderAov, ChannelsIncludeUvAndFootprint) {
    for (const char* name : {"uv.U", "uv.V", "footprint.noise", "footprint.radii"})
        EXPECT_GE(channelOf(name), 0) << name;
    // The layers older readers index by position stay where they were.
    EXPECT_EQ(channelOf("Z"), 10);
    EXPECT_EQ(channelOf("sampleCount"), 11);
}

TEST(RenderAov, FilmAveragesUvAndFootprintOverHitsOnly) {
    Film film(2, 1, {0, 0, 2, 1});
    SampleResult a;
    a.hit = true;
    a.uv = {1.0f, 2.0f};
    a.footprint = 0.5f;
    a.footprintRadii = 0.01f;
    SampleResult b = a;
    b.uv = {3.0f, 6.0f};
    b.footprint = 1.5f;
    b.footprintRadii = 0.03f;
    SampleResult miss;  // a sky sample: must not pull the means toward 0
    miss.uv = {100.0f, 100.0f};
    miss.footprint = 100.0f;
    film.add(0, 0, a);
    film.add(0, 0, miss);
    film.add(0, 0, b);
    film.add(1, 0, miss);
    const std::vector<float> px = film.resolve();
    const std::size_t nc = Film::channelNames().size();
    EXPECT_FLOAT_EQ(px[channelOf("uv.U")], 2.0f);
    EXPECT_FLOAT_EQ(px[channelOf("uv.V")], 4.0f);
    EXPECT_FLOAT_EQ(px[channelOf("footprint.noise")], 1.0f);
    EXPECT_FLOAT_EQ(px[channelOf("footprint.radii")], 0.02f);
    EXPECT_NEAR(px[channelOf("A")], 2.0f / 3.0f, 1e-6f);
    for (const char* name : {"uv.U", "uv.V", "footprint.noise", "footprint.radii", "A"})
        EXPECT_EQ(px[nc + channelOf(name)], 0.0f) << name;
}

// The scene of `gabortrace plane`: the plane y = 0 with uv = scale * (x, z), seen from
// PlaneView's camera, its base colour a Gabor noise with uv scaled by 2 into noise units.
struct PlaneScene {
    PlaneView view;
    Scene scene;
    Camera camera;
    static constexpr float kUvToNoise = 2.0f;

    PlaneScene() {
        view.width = 96;
        view.heightPixels = 54;
        Mesh plane = testing::makePlane(300.0f);
        for (std::size_t k = 0; k < plane.positions.size(); ++k) {
            plane.texcoords[0][k] = static_cast<float>(view.scale) *
                                    glm::vec2(plane.positions[k].x, plane.positions[k].z);
        }
        NoiseDefinition d;
        d.params.type = gabor::NoiseType::Anisotropic;
        d.params.impulsesPerKernel = 4;  // the layers do not depend on the noise's value
        d.uvToNoise = glm::mat3(kUvToNoise);
        d.uvToNoise[2][2] = 1.0f;
        scene.noises.emplace_back(d);
        Material m;
        m.baseColorTexture.noise = 0;
        scene.materials.push_back(m);
        plane.material = 0;
        testing::addInstance(scene, plane);
        testing::computeBounds(scene);
        const double p = view.pitchDegrees * 3.14159265358979 / 180.0;
        const float sp = static_cast<float>(std::sin(p)), cp = static_cast<float>(std::cos(p));
        // Image x is world +x and the view looks along +z pitched down, as PlaneCamera has it.
        camera.cameraToWorld =
            glm::mat4(glm::vec4(1, 0, 0, 0), glm::vec4(0, cp, sp, 0), glm::vec4(0, sp, -cp, 0),
                      glm::vec4(0, static_cast<float>(view.height), 0, 1));
        const double aspect = static_cast<double>(view.width) / view.heightPixels;
        camera.yfov = static_cast<float>(
            2.0 * std::atan(std::tan(0.5 * view.fovDegrees * 3.14159265358979 / 180.0) / aspect));
    }

    testing::TestRender render(int spp) const {
        RenderSettings s;
        s.width = view.width;
        s.height = view.heightPixels;
        s.spp = spp;
        s.integrator = IntegratorKind::Albedo;
        s.threads = 2;
        return testing::render(scene, std::nullopt, camera, s);
    }
};

TEST(RenderAov, PlaneUvAndFootprintMatchTheClosedForm) {
    PlaneScene ps;
    const PlaneCamera closed(ps.view);
    constexpr int kSpp = 64;
    const testing::TestRender img = ps.render(kSpp);
    // The layer holds the whole pixel's footprint whatever the sample count (with the default
    // pixel-centre lookups the textures read it unscaled, too).
    const float radius = static_cast<float>(ps.scene.noises[0].noise().radius());
    const int cu = channelOf("uv.U"), cv = channelOf("uv.V"), cf = channelOf("footprint.noise"),
              cr = channelOf("footprint.radii"), ca = channelOf("A");
    int sky = 0, checked = 0;
    double worstFootprint = 0.0;
    for (int j = 0; j < ps.view.heightPixels; ++j) {
        const glm::dvec2 centre(0.0, j + 0.5);
        const double below = closed.pixelsBelowHorizon(centre);
        for (int i = 0; i < ps.view.width; ++i) {
            if (below < -3.0) {
                // The pixel filter reaches no ground: no hit, and every hit layer is 0.
                ASSERT_EQ(img.at(i, j, ca), 0.0f) << i << "," << j;
                EXPECT_EQ(img.at(i, j, cu), 0.0f);
                EXPECT_EQ(img.at(i, j, cv), 0.0f);
                EXPECT_EQ(img.at(i, j, cf), 0.0f);
                EXPECT_EQ(img.at(i, j, cr), 0.0f);
                ++sky;
                continue;
            }
            // Far enough below the horizon that J barely changes across the pixel filter: J
            // grows like 1 / below^2, so the mean over offsets of sigma 0.5 px differs from
            // J at the centre by about 3 (0.5 / below)^2 (0.2%), and 64 samples leave a
            // spread of about 1 / (8 below) (0.6%).
            if (below < 20.0) continue;
            const glm::dvec2 px(i + 0.5, j + 0.5);
            ASSERT_EQ(img.at(i, j, ca), 1.0f);
            const glm::dvec2 noiseAtCentre = *closed.noisePoint(px);
            const glm::mat2 J(closed.jacobian(px));  // uv per pixel
            const float major = footprintMajorAxis(J, 1.0f);
            // The mean of 64 samples drawn from the pixel filter (sigma 0.5 px): its spread
            // is 0.5 |J| / 8 per axis; 0.35 |J| is more than 5 of those.
            const glm::vec2 uv(img.at(i, j, cu), img.at(i, j, cv));
            EXPECT_NEAR(uv.x, noiseAtCentre.x, 0.35f * major + 1e-4f * std::abs(uv.x))
                << i << "," << j;
            EXPECT_NEAR(uv.y, noiseAtCentre.y, 0.35f * major + 1e-4f * std::abs(uv.y))
                << i << "," << j;
            const float expected =
                footprintMajorAxis(PlaneScene::kUvToNoise * J, kPixelFilterSigma);
            const float got = img.at(i, j, cf);
            const double rel = std::abs(got - expected) / expected;
            worstFootprint = std::max(worstFootprint, rel);
            EXPECT_LT(rel, 0.03) << i << "," << j << ": " << got << " vs " << expected;
            EXPECT_NEAR(img.at(i, j, cr), got / radius, 1e-5f * got / radius);
            ++checked;
        }
    }
    EXPECT_GT(sky, 500);
    EXPECT_GT(checked, 1500);
    std::printf("[ plane AOVs ] %d pixels checked, footprint worst relative error %.4f\n", checked,
                worstFootprint);
}

TEST(RenderAov, FootprintIsZeroWithoutNoiseAndUvUnchanged) {
    PlaneScene ps;
    PlaneScene bare;
    bare.scene.materials[0].baseColorTexture.noise = -1;
    const testing::TestRender with = ps.render(4), without = bare.render(4);
    const int cu = channelOf("uv.U"), cv = channelOf("uv.V"), cf = channelOf("footprint.noise"),
              cr = channelOf("footprint.radii");
    int ground = 0;
    for (int j = 0; j < ps.view.heightPixels; ++j) {
        for (int i = 0; i < ps.view.width; ++i) {
            EXPECT_EQ(without.at(i, j, cf), 0.0f);
            EXPECT_EQ(without.at(i, j, cr), 0.0f);
            // The same samples hit the same points: uv does not depend on the material.
            EXPECT_EQ(without.at(i, j, cu), with.at(i, j, cu));
            EXPECT_EQ(without.at(i, j, cv), with.at(i, j, cv));
            if (with.at(i, j, cf) > 0.0f) ++ground;
        }
    }
    EXPECT_GT(ground, ps.view.width * ps.view.heightPixels / 2);
}

TEST(RenderAov, ExrCarriesTheLayers) {
    PlaneScene ps;
    PreparedScene prepared(ps.scene, std::nullopt, ps.camera, ps.view.width, ps.view.heightPixels);
    RenderSettings s;
    s.width = ps.view.width;
    s.height = ps.view.heightPixels;
    s.spp = 1;
    s.integrator = IntegratorKind::Albedo;
    const Film film = renderImage(prepared.context(), s);
    const fs::path dir = fs::temp_directory_path() /
                         ("gabortrace_aov_" + std::to_string(static_cast<long>(::getpid())));
    fs::create_directories(dir);
    for (const bool half : {false, true}) {
        SCOPED_TRACE(half ? "half" : "float");
        const fs::path path = dir / (half ? "h.exr" : "f.exr");
        writeRenderExr(path, film, half, Metadata{});
        auto in = OIIO::ImageInput::open(path.string());
        ASSERT_TRUE(in);
        const OIIO::ImageSpec spec = in->spec();
        std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height *
                                  spec.nchannels);
        ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
        const std::vector<float> expected = film.resolve();
        const std::size_t nc = Film::channelNames().size();
        ASSERT_EQ(static_cast<std::size_t>(spec.nchannels), nc);
        for (const char* name : {"uv.U", "uv.V", "footprint.noise", "footprint.radii"}) {
            int c = -1;
            for (int k = 0; k < spec.nchannels; ++k)
                if (spec.channelnames[k] == name) c = k;
            ASSERT_GE(c, 0) << name;
            double maxErr = 0.0, maxVal = 0.0;
            for (std::size_t p = 0; p < pixels.size() / nc; ++p) {
                // Half saturates at 65504 (footprints of pixels at the grazing horizon).
                const float raw = expected[p * nc + channelOf(name)];
                const float want = half ? std::clamp(raw, -65504.0f, 65504.0f) : raw;
                ASSERT_TRUE(std::isfinite(pixels[p * nc + c])) << name << " at " << p;
                maxErr = std::max(maxErr, static_cast<double>(std::abs(pixels[p * nc + c] - want)));
                maxVal = std::max(maxVal, static_cast<double>(std::abs(want)));
            }
            EXPECT_GT(maxVal, 0.0) << name;
            // Half keeps 11 significant bits.
            EXPECT_LE(maxErr, half ? maxVal / 1024.0 : 0.0) << name;
        }
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace gabortrace
