// The sampling flags of `gabortrace render` and `compare` as a user meets them: --sampler,
// --env-constant, --texture-footprint and the clamps are checked before any work with one line
// naming the flag, and what they chose is recorded in the EXR header.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

const fs::path kSource = GABORTRACE_SOURCE_DIR;

TEST(RenderSamplingCli, BadSamplingFlagsAreOneLineAndWriteNothing) {
    const std::vector<std::string> base = {"render", "--res", "8",  "8",
                                           "--spp",  "1",     "-o", "made/out.exr"};
    expectEachRefused(base, {
                                {{"--sampler", "halton"}, "--sampler"},
                                {{"--env-constant", "1", "1"}, "--env-constant"},
                                {{"--env-constant", "-1", "1", "1"}, "--env-constant"},
                                {{"--env-constant", "nan", "1", "1"}, "--env-constant"},
                                {{"--env-constant", "1", "1", "1", "--env",
                                  (kSource / "tests/scenes/white.hdr").string()},
                                 "--env-constant"},
                                {{"--texture-footprint", "wide"}, "--texture-footprint"},
                                {{"--texture-filter", "none", "--texture-footprint", "centre"},
                                 "--texture-footprint"},
                                {{"--clamp-direct", "-1"}, "--clamp-direct"},
                                {{"--clamp-indirect", "inf"}, "--clamp-indirect"},
                                {{"--clamp-indirect", "x"}, "--clamp-indirect"},
                            });
    expectEachRefused({"compare", "--res", "8", "8", "--out", "made"},
                      {{{"--sampler", "halton"}, "--sampler"},
                       {{"--env-constant", "1", "x", "1"}, "--env-constant"}});
}

TEST(RenderSamplingCli, TheHeaderRecordsSamplerFootprintAndEnvironment) {
    ScratchFolder dir("render_sampling");
    const std::string scene = (kSource / "tests/scenes/furnace_spheres.gltf").string();
    struct Case {
        std::vector<std::string> flags;
        std::string sampler, footprint, environment;
    };
    const std::vector<Case> cases = {
        {{}, "sobol", "centre", "constant 1 1 1"},
        {{"--sampler", "independent"}, "independent", "centre", "constant 1 1 1"},
        {{"--texture-filter", "none"}, "sobol", "scaled", "constant 1 1 1"},
        {{"--texture-footprint", "split"}, "sobol", "split", "constant 1 1 1"},
    };
    for (const Case& c : cases) {
        std::vector<std::string> args = {
            "render",         scene, "--res", "8", "8",  "--spp", "2",
            "--env-constant", "1",   "1",     "1", "-q", "-o",    "out.exr"};
        args.insert(args.end(), c.flags.begin(), c.flags.end());
        const RunResult r = runGabortrace(args, dir.path());
        ASSERT_EQ(r.exitCode, 0) << r.err;
        const ReadImage img = readImage(dir.path() / "out.exr");
        EXPECT_EQ(img.spec.get_string_attribute("gabortrace:sampler"), c.sampler);
        EXPECT_EQ(img.spec.get_string_attribute("gabortrace:textureFootprint"), c.footprint);
        EXPECT_EQ(img.spec.get_string_attribute("gabortrace:environment"), c.environment);
        EXPECT_EQ(img.spec.get_float_attribute("gabortrace:clampIndirect", -1.0f), 0.0f);
    }
    const RunResult r =
        runGabortrace({"render", scene, "--res", "8", "8", "--spp", "1", "--clamp-direct", "2.5",
                       "--clamp-indirect", "10", "-q", "-o", "clamped.exr"},
                      dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const ReadImage clamped = readImage(dir.path() / "clamped.exr");
    EXPECT_EQ(clamped.spec.get_float_attribute("gabortrace:clampDirect"), 2.5f);
    EXPECT_EQ(clamped.spec.get_float_attribute("gabortrace:clampIndirect"), 10.0f);
}

TEST(RenderSamplingCli, SamplersGiveDifferentImagesOfTheSameScene) {
    // The flag reaches the render: on the default scene (sun, sky, noise) the two samplers
    // draw different numbers, and estimate the same image on average.
    ScratchFolder dir("render_samplers");
    std::vector<ReadImage> images;
    for (const char* sampler : {"sobol", "independent"}) {
        const RunResult r = runGabortrace({"render", "--res", "32", "18", "--spp", "8", "--sampler",
                                           sampler, "-q", "-o", "out.exr"},
                                          dir.path());
        ASSERT_EQ(r.exitCode, 0) << r.err;
        images.push_back(readImage(dir.path() / "out.exr"));
    }
    ASSERT_EQ(images[0].pixels.size(), images[1].pixels.size());
    int differ = 0;
    double mean[2] = {0.0, 0.0};
    const int n = images[0].spec.width * images[0].spec.height;
    for (int p = 0; p < n; ++p) {
        const float a = images[0].pixels[static_cast<std::size_t>(p) * images[0].spec.nchannels];
        const float b = images[1].pixels[static_cast<std::size_t>(p) * images[1].spec.nchannels];
        differ += a != b;
        mean[0] += a;
        mean[1] += b;
    }
    EXPECT_GT(differ, n / 2);
    EXPECT_NEAR(mean[0] / n, mean[1] / n, 0.1 * mean[1] / n);
}

}  // namespace
}  // namespace gabortrace::test
