// `gabortrace render` writes the uv and footprint layers: on the default scene the noise-
// textured ground has a positive footprint growing toward the horizon, the sky rows have none,
// and the layer description in the header names them.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

int channelOf(const OIIO::ImageSpec& spec, const std::string& name) {
    for (int c = 0; c < spec.nchannels; ++c)
        if (spec.channelnames[c] == name) return c;
    return -1;
}

TEST(RenderAovCli, DefaultSceneExrHasUvAndFootprintLayers) {
    ScratchFolder dir("render_aov");
    const RunResult r = runGabortrace(
        {"render", "--res", "48", "27", "--spp", "1", "--integrator", "albedo", "--quiet"},
        dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const ReadImage img = readImage(dir / "out/render.exr");
    const int u = channelOf(img.spec, "uv.U"), v = channelOf(img.spec, "uv.V"),
              f = channelOf(img.spec, "footprint.noise"),
              fr = channelOf(img.spec, "footprint.radii"), a = channelOf(img.spec, "A");
    ASSERT_GE(u, 0);
    ASSERT_GE(v, 0);
    ASSERT_GE(f, 0);
    ASSERT_GE(fr, 0);
    ASSERT_GE(a, 0);
    const std::string layers = img.spec.get_string_attribute("gabortrace:layers");
    EXPECT_NE(layers.find("uv"), std::string::npos) << layers;
    EXPECT_NE(layers.find("footprint.noise"), std::string::npos) << layers;
    // Top row: sky, nothing hit. Bottom row: the ground near the camera (uv in metres: v
    // is world z, a few metres in front of the camera, so negative).
    for (int x = 0; x < img.spec.width; ++x) {
        EXPECT_EQ(img.at(x, 0, a), 0.0f);
        EXPECT_EQ(img.at(x, 0, f), 0.0f);
        EXPECT_EQ(img.at(x, 0, u), 0.0f);
    }
    const int bottom = img.spec.height - 1;
    const int mid = img.spec.width / 2;
    EXPECT_LT(img.at(mid, bottom, v), 0.0f);
    EXPECT_GT(img.at(mid, bottom, f), 0.0f);
    EXPECT_GT(img.at(mid, bottom, fr), 0.0f);
    // Toward the horizon (up the image) the same pixel covers more of the ground.
    int row = bottom;
    while (row > 0 && img.at(0, row - 1, a) == 1.0f)
        --row;
    ASSERT_LT(row, bottom - 2);
    EXPECT_GT(img.at(0, row, f), 4.0f * img.at(0, bottom, f));
}

}  // namespace
}  // namespace gabortrace::test
