// The explorer's API against a real server on a free port: every endpoint answers, and what it
// answers is what the shared noise code (output/noise_image.h) computes for those parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include <nlohmann/json.hpp>

#include "explore_test_server.h"
#include "gabor/gradient_statistics.h"
#include "gabor/noise.h"
#include "gabor/statistics.h"
#include "output/noise_image.h"
#include "scene/overlay.h"

namespace gabortrace::test {
namespace {

using Json = nlohmann::json;

std::vector<float> floats(const std::string& body) {
    std::vector<float> v(body.size() / sizeof(float));
    std::memcpy(v.data(), body.data(), v.size() * sizeof(float));
    return v;
}

double stddev(const std::vector<float>& v) {
    double s = 0, s2 = 0;
    for (float x : v) {
        s += x;
        s2 += double(x) * x;
    }
    const double m = s / v.size();
    return std::sqrt(std::max(s2 / v.size() - m * m, 0.0));
}

TEST(ExploreApi, ConfigListsColormapsDefaultsAndTheSceneMaterials) {
    TestServer server;
    auto res = server.client().Get("/api/config");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200);
    const Json c = Json::parse(res->body);
    EXPECT_TRUE(c["colormaps"].contains("deep"));
    EXPECT_EQ(c["defaults"]["impulses"], 64);
    EXPECT_TRUE(c["lookdev"]["available"]);
    const auto materials = c["lookdev"]["materials"];
    EXPECT_NE(std::find(materials.begin(), materials.end(), "ground"), materials.end());
}

TEST(ExploreApi, Float32NoiseIsExactlyTheSharedRenderersRaster) {
    TestServer server;
    auto res = server.client().Get(
        "/api/noise?type=anisotropic&w0=0.4&seed=7&res=96,64&scale=0.5&format=f32");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    EXPECT_EQ(res->get_header_value("X-Width"), "96");
    gabor::GaborParams p;
    p.type = gabor::NoiseType::Anisotropic;
    p.w0 = 0.4;
    p.seed = 7;
    const NoiseRaster expected = renderNoise(gabor::GaborNoise(p), 96, 64, 0.5);
    EXPECT_EQ(floats(res->body), expected.values);
}

TEST(ExploreApi, PngNoiseIsTheDisplayMappingOfThatRaster) {
    TestServer server;
    auto res = server.client().Get("/api/noise?seed=3&res=64&colormap=deep");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200);
    EXPECT_EQ(res->get_header_value("Content-Type"), "image/png");
    const DecodedPng png = decodePng(res->body);
    ASSERT_EQ(png.width, 64);
    ASSERT_EQ(png.channels, 3);
    gabor::GaborParams p;
    p.seed = 3;
    const NoiseRaster raster = renderNoise(gabor::GaborNoise(p), 64, 64, 1.0);
    const auto ramp = namedColorRamp("deep");
    const DisplayImage img = mapNoise(raster, std::sqrt(gabor::analyticVariance(p)), &*ramp);
    for (std::size_t i = 0; i < img.pixels.size(); ++i) {
        ASSERT_NEAR(png.pixels[i], img.pixels[i] * 255.0, 0.51) << "byte " << i;
    }
}

TEST(ExploreApi, PanMovesTheViewByWholePixels) {
    TestServer server;
    auto a = server.client().Get("/api/noise?res=32&format=f32");
    auto b = server.client().Get("/api/noise?res=32&format=f32&x=4&y=2");
    ASSERT_TRUE(a && b);
    const auto va = floats(a->body), vb = floats(b->body);
    // Pixel (i, j) of the panned view is pixel (i + 4, j + 2) of the first.
    for (int j = 0; j < 30; ++j) {
        for (int i = 0; i < 28; ++i) {
            ASSERT_NEAR(vb[j * 32 + i], va[(j + 2) * 32 + i + 4], 1e-4);
        }
    }
}

TEST(ExploreApi, FilteredNoiseFadesWhereTheUnfilteredAliases) {
    TestServer server;
    // 20 noise units per pixel: the 0.0625 cycles/unit band lies far beyond Nyquist.
    auto raw = server.client().Get("/api/noise?res=64&scale=0.05&format=f32");
    auto filtered = server.client().Get("/api/noise?res=64&scale=0.05&format=f32&filter=analytic");
    ASSERT_TRUE(raw && filtered);
    const double sRaw = stddev(floats(raw->body)), sFiltered = stddev(floats(filtered->body));
    EXPECT_GT(sRaw, 0.5);  // sigma is 1.33: aliased, but at full strength
    EXPECT_LT(sFiltered, 0.05 * sRaw);
    // At 1 unit per pixel the filter changes little.
    auto near = server.client().Get("/api/noise?res=64&format=f32&filter=analytic");
    EXPECT_GT(stddev(floats(near->body)), 0.8 * sRaw);
}

TEST(ExploreApi, TiltSqueezesTheViewAndWidensTheFootprint) {
    TestServer server;
    auto flat = server.client().Get("/api/sigma?scale=0.5");
    auto tilted = server.client().Get("/api/sigma?scale=0.5&tilt=80");
    ASSERT_TRUE(flat && tilted);
    EXPECT_LT(Json::parse(tilted->body)["filteredSigma"].get<double>(),
              Json::parse(flat->body)["filteredSigma"].get<double>());
    // cos 60 degrees = 1/2: row j samples y = 2 (j + 0.5).
    auto img = server.client().Get("/api/noise?res=16&format=f32&tilt=60");
    ASSERT_TRUE(img);
    const auto v = floats(img->body);
    const gabor::GaborNoise noise(gabor::GaborParams{});
    for (int j = 0; j < 16; ++j) {
        EXPECT_NEAR(v[j * 16], noise.evaluate({0.5f, float((j + 0.5) * 2.0)}), 1e-3);
    }
}

TEST(ExploreApi, SigmaIsTheAnalyticFormula) {
    TestServer server;
    auto res = server.client().Get("/api/sigma?a=0.1&impulses=16&scale=2");
    ASSERT_TRUE(res);
    const Json s = Json::parse(res->body);
    gabor::GaborParams p;
    p.a = 0.1;
    p.impulsesPerKernel = 16;
    EXPECT_DOUBLE_EQ(s["variance"].get<double>(), gabor::analyticVariance(p));
    EXPECT_DOUBLE_EQ(s["radius"].get<double>(), gabor::kernelRadius(0.1));
    EXPECT_DOUBLE_EQ(s["radiusPixels"].get<double>(), 2.0 * gabor::kernelRadius(0.1));
}

// The orientation of the measured (left) panel's peak, modulo pi (the spectrum of a real
// noise is symmetric): the doubled-angle mean of the brightest bins around the centre.
double spectrumOrientation(const DecodedPng& png) {
    const int panel = (png.width - 2) / 2;
    auto at = [&](int x, int y) {
        return int(png.pixels[(static_cast<std::size_t>(y) * png.width + x) * png.channels]);
    };
    int best = 0;
    for (int y = 0; y < png.height; ++y)
        for (int x = 0; x < panel; ++x)
            best = std::max(best, at(x, y));
    double c = 0, s = 0;
    for (int y = 0; y < png.height; ++y) {
        for (int x = 0; x < panel; ++x) {
            const double dx = x + 0.5 - panel / 2.0, dy = y + 0.5 - png.height / 2.0;
            if (at(x, y) < best - 12 || dx * dx + dy * dy < 16) continue;
            const double angle = std::atan2(dy, dx);
            c += std::cos(2 * angle);
            s += std::sin(2 * angle);
        }
    }
    return 0.5 * std::atan2(s, c);
}

TEST(ExploreApi, SpectrumPeakTurnsWithW0) {
    TestServer server;
    for (double w0 : {0.0, std::numbers::pi / 2, std::numbers::pi / 4, 2.5}) {
        // A narrow band (a well below F0) makes a sharp peak at F = F0 (cos w0, sin w0).
        auto res = server.client().Get(
            ("/api/spectrum?type=anisotropic&a=0.03&F0=0.2&res=256&spectrum-zoom=1&w0=" +
             std::to_string(w0))
                .c_str());
        ASSERT_TRUE(res && res->status == 200);
        const DecodedPng png = decodePng(res->body);
        ASSERT_EQ(png.width, 2 * 256 + 2);
        // The panel's y grows downwards like the image's, as the noise's y does.
        const double diff = std::remainder(spectrumOrientation(png) - w0, std::numbers::pi);
        EXPECT_LT(std::abs(diff), 0.05) << "w0 " << w0;
    }
}

TEST(ExploreApi, SnippetsAreAnOverlayTheRendererAcceptsAndCommandLines) {
    TestServer server;
    auto res = server.client().Get(
        "/api/"
        "snippets?type=bandlimited&F0-range=0.05,0.1&w0-range=0,1&colormap=ember&material=gold&"
        "slot=baseColorTexture&uv-scale=64");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    const Json s = Json::parse(res->body);
    EXPECT_EQ(s["overlay"]["materials"][0]["material"], "gold");
    EXPECT_EQ(s["definition"]["F0Range"][1], 0.1);
    EXPECT_EQ(s["definition"]["uvScale"], 64.0);
    EXPECT_TRUE(s["definition"]["output"].contains("ramp"));
    EXPECT_EQ(s["extension"]["extensionsUsed"][0], "GABORTRACE_gabor_noise");
    const std::string noise = s["commands"]["noise"];
    EXPECT_NE(noise.find("--F0-range 0.05 0.1 --w0-range 0 1"), std::string::npos) << noise;
    EXPECT_NE(noise.find("--colormap ember"), std::string::npos);
    EXPECT_NE(std::string(s["commands"]["render"]).find("--overlay overlay.json"),
              std::string::npos);
    // The overlay applies to the default scene as --overlay would apply it.
    Scene scene = defaultSceneLookDev().scene();
    const std::size_t before = scene.noises.size();
    NoiseOverlay::parse(s["overlay"].dump(), "overlay.json").apply(scene);
    EXPECT_EQ(scene.noises.size(), before + 1);
    // The default window is left out of every snippet.
    EXPECT_FALSE(s["definition"].contains("window"));
    EXPECT_EQ(noise.find("--window"), std::string::npos) << noise;
}

// A smooth window travels into the definition, the overlay and the command line, and the overlay
// gives the renderer a smooth noise.
TEST(ExploreApi, SnippetsCarryTheSmoothWindow) {
    TestServer server;
    auto res = server.client().Get("/api/snippets?type=isotropic&window=smooth&material=gold");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    const Json s = Json::parse(res->body);
    EXPECT_EQ(s["definition"]["window"], "smooth");
    const std::string noise = s["commands"]["noise"];
    EXPECT_NE(noise.find("--window smooth"), std::string::npos) << noise;
    Scene scene = defaultSceneLookDev().scene();
    NoiseOverlay::parse(s["overlay"].dump(), "overlay.json").apply(scene);
    EXPECT_EQ(scene.noises.back().definition().params.window, gabor::Window::Smooth);
}

TEST(ExploreApi, ReliefSnippetsPutAHeightNoiseOnTheNormalTexture) {
    TestServer server;
    auto res = server.client().Get(
        "/api/snippets?material=ground&slot=normalTexture&height=2.5&normal-scale=-0.5&"
        "colormap=ember");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    const Json s = Json::parse(res->body);
    // Relief replaces the colour mapping: the page's colours are not the texel here.
    EXPECT_EQ(s["definition"]["output"], Json::parse(R"({"height": 2.5})"));
    EXPECT_EQ(s["overlay"]["materials"][0]["normalTexture"],
              Json::parse(R"({"noise": 0, "scale": -0.5})"));
    EXPECT_EQ(
        s["extension"]["materials"][0]["extensions"]["GABORTRACE_gabor_noise"]["normalTexture"],
        Json::parse(R"({"noise": 0, "scale": -0.5})"));
    Scene scene = defaultSceneLookDev().scene();
    NoiseOverlay::parse(s["overlay"].dump(), "overlay.json").apply(scene);
    const auto ground = std::find_if(scene.materials.begin(), scene.materials.end(),
                                     [](const Material& m) { return m.name == "ground"; });
    ASSERT_NE(ground, scene.materials.end());
    ASSERT_GE(ground->normalTexture.noise, 0);
    EXPECT_FLOAT_EQ(ground->normalTexture.scale, -0.5f);
    // Other slots keep their colour output and a plain reference.
    res = server.client().Get("/api/snippets?slot=sheenColorTexture&height=2.5");
    ASSERT_TRUE(res && res->status == 200) << (res ? res->body : "");
    const Json sheen = Json::parse(res->body);
    EXPECT_TRUE(sheen["definition"]["output"].contains("range"));
    EXPECT_EQ(sheen["overlay"]["materials"][0]["sheenColorTexture"],
              Json::parse(R"({"noise": 0})"));
}

TEST(ExploreApi, SigmaGivesTheReliefsSlopeUnfilteredAndFiltered) {
    TestServer server;
    auto res =
        server.client().Get("/api/sigma?F0=0.1&slot=normalTexture&height=2&normal-scale=-0.5");
    ASSERT_TRUE(res && res->status == 200);
    Json s = Json::parse(res->body);
    gabor::GaborParams p;
    p.F0 = 0.1;
    const double slope = 0.5 * 2.0 / std::sqrt(gabor::analyticVariance(p));
    EXPECT_NEAR(s["slopeRms"].get<double>(),
                slope * std::sqrt(gabor::analyticGradientVarianceTrace(p)), 1e-12);
    // At scale 1 a pixel is a noise unit: the footprint keeps most of the slope; at 1/50 it
    // spans several kernels and takes nearly all of it.
    EXPECT_GT(s["filteredSlopeRms"].get<double>(), 0.8 * s["slopeRms"].get<double>());
    res = server.client().Get(
        "/api/sigma?F0=0.1&slot=normalTexture&height=2&normal-scale=-0.5&scale=0.02");
    ASSERT_TRUE(res && res->status == 200);
    s = Json::parse(res->body);
    EXPECT_LT(s["filteredSlopeRms"].get<double>(), 0.05 * s["slopeRms"].get<double>());
}

TEST(ExploreApi, ServesThePageAndRefusesEverythingElse) {
    TestServer server;
    auto page = server.client().Get("/");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_NE(page->body.find("<html"), std::string::npos);
    EXPECT_EQ(server.client().Get("/explore.js")->status, 200);
    EXPECT_EQ(server.client().Get("/../etc/passwd")->status, 404);
    EXPECT_EQ(server.client().Get("/api/nothing")->status, 404);
    EXPECT_EQ(server.client().Post("/api/noise", "", "text/plain")->status, 405);
    // DNS rebinding: a loopback server answers only loopback Host names.
    httplib::Headers evil = {{"Host", "evil.example:80"}};
    EXPECT_EQ(server.client().Get("/api/config", evil)->status, 403);
}

}  // namespace
}  // namespace gabortrace::test
