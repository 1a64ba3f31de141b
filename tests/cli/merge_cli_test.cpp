// Splitting a render over machines as a farm does: parts rendered with `render --part` (tiles
// of the crop, ranges of the sample indices) and put together by `gabortrace merge` give the
// single render's EXR bit for bit, every layer and every header attribute but the times, the
// command line and the render id; merge refuses, with one line naming the part and the field,
// anything that is not the parts of one job covering it exactly once, and then writes nothing.
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

const fs::path kSource = GABORTRACE_SOURCE_DIR;
const fs::path kShared = GABORTRACE_SHARED_DIR;

// Every header attribute as text, but those that legitimately differ between two runs.
std::map<std::string, std::string> comparableHeader(const OIIO::ImageSpec& spec) {
    std::map<std::string, std::string> out;
    for (const OIIO::ParamValue& p : spec.extra_attribs) {
        const std::string name = p.name().string();
        if (name == "gabortrace:renderTime" || name == "gabortrace:commandLine" ||
            name == "gabortrace:renderId" || name == "DateTime")
            continue;
        out[name] = p.get_string();
    }
    return out;
}

// The two EXRs hold the same channels, windows, pixel bits and comparable header.
void expectSameRender(const fs::path& expected, const fs::path& actual) {
    const ReadImage a = readImage(expected), b = readImage(actual);
    ASSERT_EQ(a.spec.channelnames, b.spec.channelnames);
    for (int c = 0; c < a.spec.nchannels; ++c)
        EXPECT_EQ(a.spec.channelformat(c), b.spec.channelformat(c)) << a.spec.channelnames[c];
    EXPECT_EQ(a.spec.x, b.spec.x);
    EXPECT_EQ(a.spec.y, b.spec.y);
    EXPECT_EQ(a.spec.width, b.spec.width);
    EXPECT_EQ(a.spec.height, b.spec.height);
    EXPECT_EQ(a.spec.full_width, b.spec.full_width);
    EXPECT_EQ(a.spec.full_height, b.spec.full_height);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    // Bits, not values: a NaN or -0 would compare wrongly as floats.
    for (int c = 0; c < a.spec.nchannels; ++c) {
        int differing = 0;
        for (std::size_t i = c; i < a.pixels.size(); i += a.spec.nchannels)
            differing += std::memcmp(&a.pixels[i], &b.pixels[i], sizeof(float)) != 0;
        EXPECT_EQ(differing, 0) << actual << ": channel " << a.spec.channelnames[c];
    }
    EXPECT_EQ(comparableHeader(a.spec), comparableHeader(b.spec)) << actual;
    EXPECT_GT(a.spec.get_int_attribute("gabortrace:spp"), 0);
}

struct Piece {
    std::vector<int> tile;     // empty: the whole crop
    std::vector<int> samples;  // empty: all of them
};

RunResult renderPart(const std::vector<std::string>& job, const Piece& piece,
                     const std::string& out, const fs::path& dir) {
    std::vector<std::string> args = job;
    args.insert(args.end(), {"--part", "-q", "-o", out});
    if (!piece.tile.empty()) {
        args.push_back("--tile");
        for (int v : piece.tile)
            args.push_back(std::to_string(v));
    }
    if (!piece.samples.empty()) {
        args.push_back("--samples");
        for (int v : piece.samples)
            args.push_back(std::to_string(v));
    }
    return runGabortrace(args, dir);
}

// Renders `job` whole and as `pieces`, merges the pieces, and compares.
void expectMergeIsSingleRender(const std::vector<std::string>& job,
                               const std::vector<Piece>& pieces) {
    ScratchFolder dir("merge");
    std::vector<std::string> single = job;
    single.insert(single.end(), {"-q", "-o", "single.exr"});
    const RunResult s = runGabortrace(single, dir.path());
    ASSERT_EQ(s.exitCode, 0) << s.err;
    std::vector<std::string> merge = {"merge"};
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        const std::string name = "part" + std::to_string(i) + ".exr";
        const RunResult r = renderPart(job, pieces[i], name, dir.path());
        ASSERT_EQ(r.exitCode, 0) << r.err;
        EXPECT_FALSE(fs::exists(dir / ("part" + std::to_string(i) + ".png")));
        merge.push_back(name);
    }
    // The parts in another order than rendered: merging must not depend on it.
    std::reverse(merge.begin() + 1, merge.end());
    merge.insert(merge.end(), {"-q", "-o", "merged/out.exr"});
    const RunResult m = runGabortrace(merge, dir.path());
    ASSERT_EQ(m.exitCode, 0) << m.err;
    expectSameRender(dir / "single.exr", dir / "merged/out.exr");
    // The preview as `render` writes it, beside the EXR.
    const ReadImage a = readImage(dir / "single.png"), b = readImage(dir / "merged/out.png");
    EXPECT_EQ(a.pixels, b.pixels);
}

// 2 x 2 tiles (uneven) by 3 uneven sample ranges of 7 samples.
std::vector<Piece> tilesBySamples(int width, int height, int spp) {
    const int xm = width / 2 - 3, ym = height / 2 + 1;
    const std::vector<std::vector<int>> tiles = {
        {0, 0, xm, ym}, {xm, 0, width, ym}, {0, ym, xm, height}, {xm, ym, width, height}};
    const std::vector<std::vector<int>> ranges = {
        {0, 1}, {1, spp / 2}, {1 + spp / 2, spp - 1 - spp / 2}};
    std::vector<Piece> pieces;
    for (const auto& t : tiles)
        for (const auto& r : ranges)
            pieces.push_back({t, r});
    return pieces;
}

TEST(MergeCli, TilesAndSampleRangesOfTheDefaultSceneMergeToTheSingleRender) {
    const std::vector<std::string> job = {"render", (kSource / "scenes/default.gltf").string(),
                                          "--res",  "32",
                                          "18",     "--spp",
                                          "7",      "--threads",
                                          "2"};
    expectMergeIsSingleRender(job, tilesBySamples(32, 18, 7));
}

TEST(MergeCli, NoiseAndImageTexturesMergeToTheSingleRenderInEveryLayer) {
    // Gabor noise and image textures (the footprint and uv layers are not zero here), with
    // the half-float layers, the point-sampled noise and a split pixel filter.
    const std::string scene = (kSource / "scenes/noise-example.gltf").string();
    expectMergeIsSingleRender({"render", scene, "--res", "32", "18", "--spp", "5", "--half"},
                              tilesBySamples(32, 18, 5));
    expectMergeIsSingleRender({"render", scene, "--res", "32", "18", "--spp", "4",
                               "--texture-filter", "none", "--seed", "9"},
                              {{{}, {0, 3}}, {{}, {3, 1}}});
    expectMergeIsSingleRender(
        {"render", scene, "--res", "32", "18", "--spp", "6", "--texture-footprint", "split"},
        {{{0, 0, 32, 5}, {}}, {{0, 5, 32, 18}, {0, 2}}, {{0, 5, 32, 18}, {2, 4}}});
}

TEST(MergeCli, ACropJobAndAnotherIntegratorMergeToTheSingleRender) {
    const std::string scene = (kSource / "tests/scenes/furnace_spheres.gltf").string();
    expectMergeIsSingleRender(
        {"render", scene, "--res", "40", "20", "--spp", "6", "--crop", "5", "3", "37", "19",
         "--env-constant", "1", "1", "1"},
        {{{5, 3, 21, 19}, {0, 6}}, {{21, 3, 37, 19}, {0, 2}}, {{21, 3, 37, 19}, {2, 4}}});
    expectMergeIsSingleRender({"render", scene, "--res", "16", "16", "--spp", "3", "--integrator",
                               "albedo", "--env-constant", "1", "1", "1"},
                              {{{}, {0, 1}}, {{}, {1, 1}}, {{}, {2, 1}}});
}

TEST(MergeCli, AnOverlayOnASharedAssetMergesToTheSingleRender) {
    const fs::path box = kShared / "assets/gltf/BoxTextured.gltf";
    if (!fs::exists(box)) GTEST_SKIP() << box << " is absent (../shared/assets)";
    const std::string overlay = (kSource / "experiments/overlays/box-textured-noise.json").string();
    expectMergeIsSingleRender(
        {"render", box.string(), "--overlay", overlay, "--res", "24", "24", "--spp", "4"},
        {{{0, 0, 24, 10}, {0, 4}}, {{0, 10, 24, 24}, {0, 1}}, {{0, 10, 24, 24}, {1, 3}}});
}

// A folder holding the parts of one small job: a (left tile, samples 0..1), b (left, 2..3),
// c (right tile, all 4 samples).
class MergeRefusals : public ::testing::Test {
protected:
    void SetUp() override {
        for (const auto& [name, piece] :
             std::vector<std::pair<std::string, Piece>>{{"a.exr", {{0, 0, 8, 8}, {0, 2}}},
                                                        {"b.exr", {{0, 0, 8, 8}, {2, 2}}},
                                                        {"c.exr", {{8, 0, 16, 8}, {}}},
                                                        {"seed.exr", {{8, 0, 16, 8}, {}}},
                                                        {"spp.exr", {{8, 0, 16, 8}, {}}},
                                                        {"over.exr", {{0, 0, 8, 8}, {1, 2}}}}) {
            std::vector<std::string> job = kJob;
            if (name == "seed.exr") job.insert(job.end(), {"--seed", "3"});
            if (name == "spp.exr") job[6] = "5";
            const RunResult r = renderPart(job, piece, name, dir_.path());
            ASSERT_EQ(r.exitCode, 0) << name << ": " << r.err;
        }
        std::vector<std::string> whole = kJob;
        whole.insert(whole.end(), {"-q", "-o", "whole.exr"});
        ASSERT_EQ(runGabortrace(whole, dir_.path()).exitCode, 0);
        const std::string bytes = readWhole(dir_ / "c.exr");
        std::ofstream(dir_ / "truncated.exr", std::ios::binary)
            << bytes.substr(0, bytes.size() * 2 / 3);
        std::ofstream(dir_ / "text.exr") << "not an image\n";
    }

    // Merging `parts` fails with one line naming `file` and `field`, and writes nothing.
    void expectRefused(const std::vector<std::string>& parts, const std::string& file,
                       const std::string& field, const std::string& out = "out/merged.exr") {
        std::vector<std::string> args = {"merge"};
        args.insert(args.end(), parts.begin(), parts.end());
        args.insert(args.end(), {"-o", out});
        const auto before = dir_.entries();
        const RunResult r = runGabortrace(args, dir_.path());
        std::string shown;
        for (const auto& p : parts)
            shown += p + " ";
        EXPECT_NE(r.exitCode, 0) << shown;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << shown << "-> " << r.err;
        EXPECT_NE(r.err.find(file), std::string::npos) << shown << "-> " << r.err;
        EXPECT_NE(r.err.find(field), std::string::npos) << shown << "-> " << r.err;
        EXPECT_EQ(dir_.entries(), before) << shown;
    }

    const std::vector<std::string> kJob = {
        "render", (kSource / "scenes/default.gltf").string(), "--res", "16", "8", "--spp", "4"};
    ScratchFolder dir_{"merge_refusals"};
};

TEST_F(MergeRefusals, TheRightPartsMergeAndEveryWrongSetIsRefusedWithOneLine) {
    // The parts themselves are fine.
    const RunResult ok = runGabortrace(
        {"merge", "a.exr", "b.exr", "c.exr", "-q", "-o", "ok/merged.exr"}, dir_.path());
    ASSERT_EQ(ok.exitCode, 0) << ok.err;
    expectSameRender(dir_ / "whole.exr", dir_ / "ok/merged.exr");
    fs::remove_all(dir_ / "ok");

    expectRefused({"a.exr", "b.exr", "seed.exr"}, "seed.exr", "gabortrace:seed");
    expectRefused({"a.exr", "b.exr", "spp.exr"}, "spp.exr", "gabortrace:spp");
    expectRefused({"a.exr", "b.exr", "over.exr", "c.exr"}, "over.exr", "gabortrace:samples");
    expectRefused({"a.exr", "b.exr"}, "a.exr", "gabortrace:tile");     // no right tile
    expectRefused({"a.exr", "c.exr"}, "a.exr", "gabortrace:samples");  // samples 2..3 missing
    expectRefused({"b.exr", "c.exr"}, "b.exr", "gabortrace:samples");  // samples 0..1 missing
    expectRefused({"a.exr", "b.exr", "c.exr", "c.exr"}, "c.exr", "file");
    expectRefused({"a.exr", "b.exr", "truncated.exr"}, "truncated.exr", "pixels");
    expectRefused({"a.exr", "b.exr", "text.exr"}, "text.exr", "file");
    expectRefused({"a.exr", "b.exr", "whole.exr"}, "whole.exr", "gabortrace:part");
    expectRefused({"a.exr", "b.exr", "whole.png"}, "whole.png", "file");
    expectRefused({"a.exr", "b.exr", "absent.exr"}, "absent.exr", "file");
    // Never over a part, nor to something that is not an EXR.
    expectRefused({"a.exr", "b.exr", "c.exr"}, "c.exr", "-o", "c.exr");
    expectRefused({"a.exr", "b.exr", "c.exr"}, "merged.png", "-o", "merged.png");
}

TEST(MergeCli, BadPartFlagsAreOneLineAndWriteNothing) {
    const std::vector<std::string> base = {"render", "--res", "8",  "8",
                                           "--spp",  "4",     "-o", "made/out.exr"};
    expectEachRefused(
        base,
        {
            {{"--samples", "2", "3"}, "--samples"},
            {{"--samples", "-1", "2"}, "--samples"},
            {{"--samples", "0", "0"}, "--samples"},
            {{"--samples", "1"}, "--samples"},
            {{"--tile", "0", "0", "4", "4"}, "--tile"},
            {{"--part", "--tile", "0", "0", "9", "4"}, "--tile"},
            {{"--part", "--crop", "2", "2", "6", "6", "--tile", "0", "0", "4", "4"}, "--tile"},
            {{"--part", "--tile", "3", "0", "3", "4"}, "--tile"},
        });
}

}  // namespace
}  // namespace gabortrace::test
