// `gabortrace render` on scenes/relief.gltf (docs/relief.md): the relief scene renders in the
// three relief modes (--texture-filter none, analytic, analytic --no-roughness-transfer), the
// last recorded in the EXR's metadata; the relief bends the first-hit normals, and the
// transfer changes the beauty but not the normals; and `gabortrace compare` on it, with and
// without the transfer.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

const fs::path kRelief = fs::path(GABORTRACE_SOURCE_DIR) / "scenes" / "relief.gltf";

int reliefChannel(const OIIO::ImageSpec& spec, const std::string& name) {
    for (int c = 0; c < spec.nchannels; ++c)
        if (spec.channelnames[c] == name) return c;
    return -1;
}

ReadImage renderRelief(ScratchFolder& dir, const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"render", kRelief.string(), "--res",  "48", "27", "--spp", "1",
                                     "-o",     "relief.exr",     "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = runGabortrace(args, dir.path());
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    return readImage(dir / "relief.exr");
}

TEST(RenderReliefCli, ReliefSceneRendersInEachModeAndRecordsTheTransfer) {
    ScratchFolder a("render_relief_a"), b("render_relief_b"), c("render_relief_c");
    const ReadImage none = renderRelief(a, {"--texture-filter", "none"});
    const ReadImage analytic = renderRelief(b, {});
    const ReadImage plain = renderRelief(c, {"--no-roughness-transfer"});
    EXPECT_EQ(plain.spec.get_string_attribute("gabortrace:roughnessTransfer"), "off");
    EXPECT_EQ(analytic.spec.get_string_attribute("gabortrace:roughnessTransfer"), "");
    const int nx = reliefChannel(none.spec, "N.X"), red = reliefChannel(none.spec, "R");
    ASSERT_GE(nx, 0);
    ASSERT_GE(red, 0);
    // The ground (bottom rows) is bumped: its normals lean, unfiltered and filtered.
    double lean = 0.0, normalDiff = 0.0, beautyDiff = 0.0;
    for (int y = 20; y < 27; ++y) {
        for (int x = 0; x < 48; ++x) {
            lean += std::abs(none.at(x, y, nx));
            normalDiff += std::abs(analytic.at(x, y, nx) - plain.at(x, y, nx));
        }
    }
    for (int y = 0; y < 27; ++y)
        for (int x = 0; x < 48; ++x)
            beautyDiff += std::abs(analytic.at(x, y, red) - plain.at(x, y, red));
    EXPECT_GT(lean / (7 * 48), 0.02);
    EXPECT_EQ(normalDiff, 0.0);  // the transfer leaves the filtered normals alone
    EXPECT_GT(beautyDiff, 0.0);  // and changes the shading
}

// The experiment's two runs (docs/relief.md): compare sees the relief (its footprint masks read
// the relief's noise like any noise texture; it once refused the scene for want of one), and the
// second run, without the transfer, reuses the first's ground truth and records the flag.
TEST(RenderReliefCli, CompareRunsOnTheReliefSceneWithAndWithoutTheTransfer) {
    ScratchFolder dir("compare_relief");
    const std::vector<std::string> args = {
        "compare", kRelief.string(), "--out", "cmp",   "--res", "32",
        "18",      "--gt-spp",       "4",     "--spp", "1",     "--filtered-spp",
        "1",       "--no-report"};
    const RunResult first = runGabortrace(args, dir.path());
    ASSERT_EQ(first.exitCode, 0) << first.err;
    auto transferRecorded = [&] {
        return nlohmann::json::parse(readWhole(dir / "cmp" / "results.json"))
            .at("roughness_transfer")
            .get<bool>();
    };
    EXPECT_TRUE(transferRecorded());
    std::vector<std::string> second = args;
    second.push_back("--no-roughness-transfer");
    const RunResult r = runGabortrace(second, dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("reused"), std::string::npos) << r.err;
    const ReadImage filtered = readImage(dir / "cmp" / "filtered_1spp.exr");
    EXPECT_EQ(filtered.spec.get_string_attribute("gabortrace:roughnessTransfer"), "off");
    EXPECT_EQ(filtered.spec.get_string_attribute("gabortrace:compareMode"), "filtered");
    EXPECT_FALSE(transferRecorded());  // results.json records the flag too
}

}  // namespace
}  // namespace gabortrace::test
