// `gabortrace render` with Gabor noise textures: the example scene (GABORTRACE_gabor_noise)
// renders, in both --texture-filter modes, with the noise visible in the albedo layer; an
// --overlay changes what a material shows; a malformed overlay, a missing one or a bad
// --texture-filter is refused with one line and leaves no file behind.
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

using Args = std::vector<std::string>;

const fs::path kExample = fs::path(GABORTRACE_SOURCE_DIR) / "scenes" / "noise-example.gltf";

int channel(const OIIO::ImageSpec& spec, const std::string& name) {
    for (int c = 0; c < spec.nchannels; ++c)
        if (spec.channelnames[c] == name) return c;
    return -1;
}

void writeFile(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

TEST(RenderNoiseCli, ExampleSceneRendersInBothFilterModes) {
    for (const char* mode : {"analytic", "none"}) {
        SCOPED_TRACE(mode);
        ScratchFolder dir("render_noise");
        const RunResult r = runGabortrace({"render", kExample.string(), "--res", "32", "24",
                                           "--spp", "1", "--texture-filter", mode, "-o",
                                           "noise.exr", "--quiet"},
                                          dir.path());
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_TRUE(r.err.empty()) << r.err;
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"noise.exr", "noise.png"}));
        const ReadImage img = readImage(dir / "noise.exr");
        EXPECT_EQ(img.spec.get_string_attribute("gabortrace:textureFilter"), mode);
        // The ground fills the bottom rows; its albedo is the noise between two colours, so it
        // varies along a row (a constant would mean the fallback or no texture was used).
        const int ar = channel(img.spec, "albedo.R");
        ASSERT_GE(ar, 0);
        float lo = 1.0f, hi = 0.0f;
        for (int y = 20; y < 24; ++y)
            for (int x = 0; x < 32; ++x) {
                lo = std::min(lo, img.at(x, y, ar));
                hi = std::max(hi, img.at(x, y, ar));
            }
        EXPECT_GT(hi - lo, 0.1f) << "lo " << lo << " hi " << hi;
        EXPECT_GE(lo, 0.06f - 1e-3f);  // within the ground's two colours (linear R 0.06..0.62)
        EXPECT_LE(hi, 0.62f + 1e-3f);
    }
}

TEST(RenderNoiseCli, OverlayChangesAMaterial) {
    ScratchFolder dir("render_overlay");
    const nlohmann::json overlay = {
        {"noises",
         {{{"type", "isotropic"},
           {"uvScale", 40},
           {"output", {{"colors", {{0.9, 0.1, 0.05}, {0.9, 0.3, 0.05}}}}}}}},
        {"materials", {{{"material", "noisy ground"}, {"baseColorTexture", {{"noise", 0}}}}}}};
    writeFile(dir / "red.json", overlay.dump(2));
    const RunResult r = runGabortrace({"render", kExample.string(), "--res", "32", "24", "--spp",
                                       "1", "--overlay", "red.json", "-o", "red.exr", "--quiet"},
                                      dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const ReadImage img = readImage(dir / "red.exr");
    EXPECT_TRUE(std::string(img.spec.get_string_attribute("gabortrace:overlay")).ends_with(
        "red.json"));
    const int ar = channel(img.spec, "albedo.R"), ag = channel(img.spec, "albedo.G"),
              ab = channel(img.spec, "albedo.B");
    for (int x = 0; x < 32; x += 5) {
        EXPECT_NEAR(img.at(x, 23, ar), 0.9f, 1e-3f) << x;
        EXPECT_GE(img.at(x, 23, ag), 0.1f - 1e-3f) << x;
        EXPECT_LE(img.at(x, 23, ag), 0.3f + 1e-3f) << x;
        EXPECT_NEAR(img.at(x, 23, ab), 0.05f, 1e-3f) << x;
    }
}

TEST(RenderNoiseCli, BadOverlayOrFilterIsOneLineAndNoFile) {
    struct Case {
        std::string overlayText;  // written to bad.json when not empty
        Args flags;
        std::vector<std::string> mentions;
    };
    const std::string badField =
        R"({"noises": [{"type": "isotropic", "a": -1, "output": {"range": [0, 1]}}],
            "materials": [{"material": "noisy ground", "baseColorTexture": {"noise": 0}}]})";
    const std::string badName =
        R"({"noises": [{"type": "isotropic", "output": {"range": [0, 1]}}],
            "materials": [{"material": "no such material", "baseColorTexture": {"noise": 0}}]})";
    const std::vector<Case> cases = {
        {badField, {"--overlay", "bad.json"}, {"bad.json: noises[0].a: must be finite and > 0"}},
        {badName,
         {"--overlay", "bad.json"},
         {"bad.json: materials[0].material: no material named 'no such material'"}},
        {"{\"materials\": [", {"--overlay", "bad.json"}, {"bad.json: invalid JSON"}},
        {"", {"--overlay", "absent.json"}, {"--overlay absent.json: no such file"}},
        {"", {"--texture-filter", "bilinear"}, {"--texture-filter bilinear"}},
    };
    for (const Case& c : cases) {
        ScratchFolder dir("render_bad_overlay");
        if (!c.overlayText.empty()) writeFile(dir / "bad.json", c.overlayText);
        Args args = {"render", kExample.string(), "--res", "32", "24", "--spp", "1", "-o",
                     "made/by/render.exr"};
        args.insert(args.end(), c.flags.begin(), c.flags.end());
        const RunResult r = runGabortrace(args, dir.path());
        SCOPED_TRACE(r.err);
        EXPECT_NE(r.exitCode, 0);
        EXPECT_LT(r.exitCode, 128) << "crashed";
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
        EXPECT_EQ(r.err.rfind("gabortrace: error: ", 0), 0u);
        for (const std::string& m : c.mentions) EXPECT_NE(r.err.find(m), std::string::npos) << m;
        std::vector<std::string> expected;
        if (!c.overlayText.empty()) expected.push_back("bad.json");
        EXPECT_EQ(dir.entries(), expected);  // no image, no folder left behind
    }
}

}  // namespace
}  // namespace gabortrace::test
