// `gabortrace info` and the pose and variant flags of `gabortrace render`, on the project's
// geometry test scenes (tests/scenes/make_geometry_scenes.py).
#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace gabortrace {
namespace {

namespace fs = std::filesystem;

std::string scene(const char* name) {
    return (fs::path(GABORTRACE_SOURCE_DIR) / "tests/scenes" / name).string();
}

TEST(InfoCli, ListsAnimationsVariantsCamerasAndExtensions) {
    test::ScratchFolder dir("info");
    const test::RunResult skin =
        test::runGabortrace({"info", scene("skinned_bar.gltf")}, dir.path());
    ASSERT_EQ(skin.exitCode, 0) << skin.err;
    EXPECT_NE(skin.out.find("animations (1):\n    0 'bend' 1 s, 1 channels"), std::string::npos)
        << skin.out;
    EXPECT_NE(skin.out.find("cameras (1):"), std::string::npos) << skin.out;
    EXPECT_NE(skin.out.find("4 triangles placed"), std::string::npos) << skin.out;
    const test::RunResult variants =
        test::runGabortrace({"info", scene("variants.gltf")}, dir.path());
    ASSERT_EQ(variants.exitCode, 0) << variants.err;
    EXPECT_NE(variants.out.find("variants (2):\n    0 'Blue'\n    1 'Green'"), std::string::npos)
        << variants.out;
    EXPECT_NE(variants.out.find("extensions used: KHR_materials_variants\n"), std::string::npos)
        << variants.out;
    EXPECT_NE(variants.out.find("unsupported (ignored): none"), std::string::npos) << variants.out;
    EXPECT_TRUE(dir.entries().empty());
}

TEST(InfoCli, NamesUnsupportedExtensions) {
    test::ScratchFolder dir("info");
    std::ifstream in(scene("variants.gltf"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string used = "\"extensionsUsed\": [";
    text.replace(text.find(used), used.size(), used + "\"KHR_materials_diffuse_transmission\", ");
    std::ofstream(dir / "unsupported.gltf") << text;
    const test::RunResult r = test::runGabortrace({"info", "unsupported.gltf"}, dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("unsupported (ignored): KHR_materials_diffuse_transmission\n"),
              std::string::npos)
        << r.out;
}

TEST(RenderPoseCli, BadPoseAndVariantFlagsAreRefusedInOneLine) {
    test::expectEachRefused(
        {"render", scene("skinned_bar.gltf"), "--res", "8", "8", "--spp", "1", "-o", "x.exr"},
        {{{"--time", "1"}, "--animation"},
         {{"--animation", "walk"}, "no animation 'walk' (the file has 0 'bend')"},
         {{"--variant", "Blue"}, "no variant 'Blue': the file defines no variants"}});
}

TEST(RenderPoseCli, PosedSceneRenders) {
    test::ScratchFolder dir("pose");
    const test::RunResult r =
        test::runGabortrace({"render", scene("skinned_bar.gltf"), "--animation", "bend", "--time",
                             "0.5", "--res", "16", "16", "--spp", "1", "--quiet", "-o", "pose.exr"},
                            dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_TRUE(fs::exists(dir / "pose.exr"));
}

}  // namespace
}  // namespace gabortrace
