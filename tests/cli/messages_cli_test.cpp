// What `gabortrace render` says about scenes that would render dark or blank without a word
// (only emissive lights and no environment, no geometry, zfar before znear), and who hears it:
// --quiet hides the progress bar and the summary but never a warning; --no-warnings does.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_util.h"
#include "gltf_test_builder.h"

namespace gabortrace::test {
namespace {

using Args = std::vector<std::string>;

Args quickRender(const std::string& scene, Args extra = {}) {
    Args a{"render", scene, "--res", "8", "8", "--spp", "1", "-o", "o.exr"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

// A triangle whose only light is its own emission.
fs::path emissiveOnly(const fs::path& dir) {
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["materials"] = {{{"emissiveFactor", {1.0, 0.5, 0.2}}}};
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    return b.writeGltf(dir, "glow");
}

TEST(RenderMessages, EmissiveOnlySceneWarnsAndNamesEnv) {
    ScratchFolder dir("emissive_only");
    const fs::path scene = emissiveOnly(dir.path());
    const RunResult quiet = runGabortrace(quickRender(scene.string(), {"--quiet"}), dir.path());
    ASSERT_EQ(quiet.exitCode, 0) << quiet.err;
    EXPECT_NE(quiet.err.find("warning"), std::string::npos) << quiet.err;
    EXPECT_NE(quiet.err.find("emissive"), std::string::npos) << quiet.err;
    EXPECT_NE(quiet.err.find("--env"), std::string::npos) << quiet.err;
    // The summary ("wrote ...") is what --quiet hides.
    EXPECT_EQ(quiet.err.find("wrote"), std::string::npos) << quiet.err;
    const RunResult silent =
        runGabortrace(quickRender(scene.string(), {"--quiet", "--no-warnings"}), dir.path());
    ASSERT_EQ(silent.exitCode, 0) << silent.err;
    EXPECT_EQ(silent.err, "");
    // With an environment there is nothing to warn about.
    const RunResult lit = runGabortrace(
        quickRender(scene.string(),
                    {"--quiet", "--env", GABORTRACE_SOURCE_DIR "/tests/scenes/white.hdr"}),
        dir.path());
    ASSERT_EQ(lit.exitCode, 0) << lit.err;
    EXPECT_EQ(lit.err, "");
}

TEST(RenderMessages, EmptySceneAndZfarBeforeZnearWarn) {
    ScratchFolder dir("empty_scene");
    writeText(dir / "empty.gltf",
              R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": []}]})");
    const RunResult r =
        runGabortrace(quickRender((dir / "empty.gltf").string(), {"-q"}), dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("no geometry"), std::string::npos) << r.err;

    GltfBuilder b = GltfBuilder::triangle();
    b.doc["cameras"] = {{{"type", "perspective"},
                         {"perspective", {{"yfov", 0.5}, {"znear", 10.0}, {"zfar", 1.0}}}}};
    b.addNode({{"camera", 0}, {"translation", {0.3, 0.3, 3.0}}});
    b.doc["scenes"][0]["nodes"] = {0, 1};
    const RunResult z =
        runGabortrace(quickRender(b.writeGltf(dir.path(), "z").string(), {"-q"}), dir.path());
    ASSERT_EQ(z.exitCode, 0) << z.err;
    EXPECT_NE(z.err.find("cameras[0].perspective: zfar 1 is not beyond znear 10"),
              std::string::npos)
        << z.err;
}

TEST(RenderMessages, WrongJsonTypesAndNonRegularFilesAreRefused) {
    ScratchFolder dir("wrong_types");
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["materials"] = {{{"pbrMetallicRoughness", {{"metallicFactor", "x"}}}}};
    const RunResult metal =
        runGabortrace(quickRender(b.writeGltf(dir.path(), "m").string()), dir.path());
    EXPECT_NE(metal.exitCode, 0);
    EXPECT_NE(metal.err.find("materials[0].pbrMetallicRoughness.metallicFactor: expected a "
                             "number, got \"x\""),
              std::string::npos)
        << metal.err;
    b.doc["materials"] = {{{"doubleSided", "x"}}};
    const RunResult sided =
        runGabortrace(quickRender(b.writeGltf(dir.path(), "d").string()), dir.path());
    EXPECT_NE(sided.exitCode, 0);
    EXPECT_NE(sided.err.find("materials[0].doubleSided: expected true or false"), std::string::npos)
        << sided.err;
    for (const std::string scene : {"/dev/zero", "/tmp"}) {
        const RunResult r = runGabortrace(quickRender(scene), dir.path());
        EXPECT_NE(r.exitCode, 0);
        EXPECT_EQ(r.err.find("no such"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(scene + ": not a regular file"), std::string::npos) << r.err;
    }
}

// tests/scenes/double_sided.gltf: five quads in a row, seen by an orthographic camera that
// spans x in [-5, 5]; quad i is centred on x = 2i - 4, pixel column 8 + 16i of 80.
TEST(RenderMessages, SingleSidedBackFacesAreNotDrawn) {
    ScratchFolder dir("double_sided");
    const RunResult r = runGabortrace(
        {"render", GABORTRACE_SOURCE_DIR "/tests/scenes/double_sided.gltf", "--res", "80", "16",
         "--spp", "4", "--integrator", "albedo", "--quiet", "-o", "o.exr"},
        dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const ReadImage img = readImage(dir / "o.exr");
    int albedo = -1;
    for (int c = 0; c < img.spec.nchannels; ++c)
        if (img.spec.channelnames[c] == "albedo.R") albedo = c;
    ASSERT_GE(albedo, 0);
    // green, culled, blue (double-sided), green (mirrored: glTF reverses its winding), culled
    const float expected[5][3] = {{0, 1, 0}, {0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 0, 0}};
    for (int i = 0; i < 5; ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(img.at(8 + 16 * i, 8, albedo + c), expected[i][c], 1e-3f)
                << "quad " << i << " channel " << c;
}

}  // namespace
}  // namespace gabortrace::test
