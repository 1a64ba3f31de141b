// `gabortrace render` run as a user would: bad flags are refused with one line naming the
// flag and leave nothing behind; the default scene renders to out/render.exr and
// out/render.png with every layer and the metadata; the thread count and the crop change
// no pixel; --half, $OCIO and Ctrl-C do what they say.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

using Args = std::vector<std::string>;

const fs::path kSource = GABORTRACE_SOURCE_DIR;
const fs::path kAssets = fs::path(GABORTRACE_SHARED_DIR) / "assets" / "gltf";

Args renderArgs(Args extra) {
    Args a{"render"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

std::string joined(const Args& args) {
    std::string s;
    for (const auto& a : args)
        s += a + " ";
    return s;
}

int channelIndex(const OIIO::ImageSpec& spec, const std::string& name) {
    for (int c = 0; c < spec.nchannels; ++c) {
        if (spec.channelnames[c] == name) return c;
    }
    return -1;
}

struct BadCase {
    Args args;
    std::string mentions;  // the flag (or file) the message must name
};

TEST(RenderCli, BadInputIsRefusedWithOneLineAndNoOutput) {
    const std::string furnace = (kSource / "tests/scenes/furnace_spheres.gltf").string();
    const std::vector<BadCase> cases = {
        {{"--res", "0", "48"}, "--res"},
        {{"--res", "64", "16385"}, "--res"},
        {{"--res", "64"}, "--res"},
        {{"--spp", "0"}, "--spp"},
        {{"--spp", "1048577"}, "--spp"},
        {{"--spp", "many"}, "--spp"},
        {{"--threads", "-1"}, "--threads"},
        {{"--max-depth", "-3"}, "--max-depth"},
        {{"--integrator", "bidirectional"}, "--integrator"},
        {{"--res", "64", "48", "--crop", "0", "0", "65", "48"}, "--crop"},
        {{"--res", "64", "48", "--crop", "10", "10", "10", "20"}, "--crop"},
        {{"--res", "64", "48", "--crop", "-1", "0", "8", "8"}, "--crop"},
        {{"--env", "no_such_sky.hdr"}, "--env"},
        {{"--camera", "nonexistent"}, "--camera"},
        {{"--camera", "7"}, "--camera"},
        {{furnace, "--camera", "2"}, "--camera"},
        {{"no_such_scene.gltf"}, "no_such_scene.gltf"},
        {{"-o", "picture.png"}, "-o"},
    };
    std::vector<BadCase> all = cases;
    // A resolution the machine cannot hold in memory (about 57 GB of film at 16384^2) is
    // refused before any allocation; only checkable where memory is below that.
    if (static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * ::sysconf(_SC_PAGE_SIZE) < 60e9) {
        all.push_back({{"--res", "16384", "16384"}, "--res"});
    }
    // 8192^2 needs about 18.5 GB with the encoded EXR: more than half of a 24 GB machine.
    if (static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * ::sysconf(_SC_PAGE_SIZE) < 36e9) {
        all.push_back({{"--res", "8192", "8192"}, "--res"});
    }
    all.push_back({{"--max-image-mib", "0"}, "--max-image-mib"});
    all.push_back({{"--max-image-side", "0"}, "--max-image-side"});
    for (const BadCase& c : all) {
        ScratchFolder dir("render_bad");
        // Write into a folder that does not exist yet: a refused run must not create it.
        Args args = renderArgs(c.args);
        args.insert(args.end(), {"-o", "made/by/render.exr"});
        if (c.mentions == "-o") args.back() = "picture.png";
        const RunResult r = runGabortrace(args, dir.path());
        SCOPED_TRACE(joined(args) + "\n" + r.err);
        EXPECT_NE(r.exitCode, 0);
        EXPECT_LT(r.exitCode, 128) << "crashed";
        EXPECT_NE(r.err.find(c.mentions), std::string::npos);
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
        EXPECT_TRUE(dir.entries().empty());
    }
}

TEST(RenderCli, DefaultSceneWritesOutRenderExrAndPng) {
    ScratchFolder dir("render_default");
    const RunResult r =
        runGabortrace(renderArgs({"--res", "48", "27", "--spp", "2", "--quiet"}), dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet
    ASSERT_TRUE(fs::exists(dir / "out/render.exr"));
    ASSERT_TRUE(fs::exists(dir / "out/render.png"));
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"out"});

    const ReadImage exr = readImage(dir / "out/render.exr");
    EXPECT_EQ(exr.spec.width, 48);
    EXPECT_EQ(exr.spec.height, 27);
    for (const char* ch : {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B", "N.X", "N.Y",
                           "N.Z", "Z", "sampleCount"}) {
        EXPECT_GE(channelIndex(exr.spec, ch), 0) << ch;
    }
    const auto& s = exr.spec;
    EXPECT_EQ(s.get_int_attribute("gabortrace:spp"), 2);
    EXPECT_EQ(s.get_int_attribute("gabortrace:samplesCompleted"), 2);
    EXPECT_EQ(s.get_int_attribute("gabortrace:partial", -1), 0);
    EXPECT_EQ(s.get_string_attribute("gabortrace:seed"), "0");
    EXPECT_EQ(s.get_string_attribute("gabortrace:resolution"), "48x27");
    EXPECT_EQ(s.get_string_attribute("gabortrace:version"), GABORTRACE_VERSION);
    EXPECT_GT(s.get_float_attribute("gabortrace:renderTime"), 0.0f);
    EXPECT_NE(std::string(s.get_string_attribute("gabortrace:commandLine"))
                  .find("render --res 48 27 --spp 2"),
              std::string::npos);
    EXPECT_TRUE(
        std::string(s.get_string_attribute("gabortrace:scene")).ends_with("scenes/default.gltf"));
    EXPECT_TRUE(std::string(s.get_string_attribute("gabortrace:environment")).ends_with("sky.hdr"));
    EXPECT_EQ(s.get_string_attribute("gabortrace:camera"), "grazing");

    // Every pixel got its samples; sky pixels have alpha 0, ground pixels 1; the ground
    // faces up, so its normal layer is +Y.
    const int a = channelIndex(s, "A"), n = channelIndex(s, "sampleCount"),
              ny = channelIndex(s, "N.Y"), z = channelIndex(s, "Z");
    EXPECT_EQ(exr.at(10, 0, a), 0.0f);
    EXPECT_EQ(exr.at(10, 26, a), 1.0f);
    EXPECT_NEAR(exr.at(10, 26, ny), 1.0f, 1e-4f);
    EXPECT_GT(exr.at(10, 26, z), 0.5f);
    for (int y = 0; y < 27; ++y) {
        for (int x = 0; x < 48; ++x)
            ASSERT_EQ(exr.at(x, y, n), 2.0f);
    }

    const ReadImage png = readImage(dir / "out/render.png");
    EXPECT_EQ(png.spec.width, 48);
    EXPECT_EQ(png.spec.height, 27);
    EXPECT_EQ(png.spec.nchannels, 3);
}

TEST(RenderCli, ThreadCountChangesNoPixel) {
    ScratchFolder dir("render_threads");
    const Args common{"--res", "40", "24", "--spp", "3", "--quiet"};
    Args one = renderArgs(common), two = renderArgs(common);
    one.insert(one.end(), {"--threads", "1", "-o", "one.exr"});
    two.insert(two.end(), {"--threads", "2", "-o", "two.exr"});
    ASSERT_EQ(runGabortrace(one, dir.path()).exitCode, 0);
    ASSERT_EQ(runGabortrace(two, dir.path()).exitCode, 0);
    const ReadImage a = readImage(dir / "one.exr"), b = readImage(dir / "two.exr");
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    // Bit-identical pixels in every layer (the headers differ: command line, render time).
    EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)), 0);
}

TEST(RenderCli, CropRendersTheSamePixelsAsTheFullFrame) {
    ScratchFolder dir("render_crop");
    const Args common{"--res", "48", "32", "--spp", "2", "--quiet", "--seed", "11"};
    Args full = renderArgs(common), crop = renderArgs(common);
    full.insert(full.end(), {"-o", "full.exr"});
    crop.insert(crop.end(), {"--crop", "8", "4", "40", "30", "-o", "crop.exr"});
    ASSERT_EQ(runGabortrace(full, dir.path()).exitCode, 0);
    ASSERT_EQ(runGabortrace(crop, dir.path()).exitCode, 0);
    const ReadImage f = readImage(dir / "full.exr"), c = readImage(dir / "crop.exr");
    // The crop is the EXR's data window inside the full display window.
    EXPECT_EQ(c.spec.x, 8);
    EXPECT_EQ(c.spec.y, 4);
    EXPECT_EQ(c.spec.width, 32);
    EXPECT_EQ(c.spec.height, 26);
    EXPECT_EQ(c.spec.full_width, 48);
    EXPECT_EQ(c.spec.full_height, 32);
    EXPECT_EQ(readImage(dir / "crop.png").spec.width, 32);
    ASSERT_EQ(f.spec.nchannels, c.spec.nchannels);
    for (int y = 0; y < 26; ++y) {
        for (int x = 0; x < 32; ++x) {
            for (int ch = 0; ch < f.spec.nchannels; ++ch) {
                ASSERT_EQ(c.at(x, y, ch), f.at(x + 8, y + 4, ch)) << x << "," << y << "," << ch;
            }
        }
    }
}

TEST(RenderCli, HalfKeepsSampleCountFloat) {
    ScratchFolder dir("render_half");
    ASSERT_EQ(runGabortrace(renderArgs({"--res", "16", "9", "--spp", "1", "--quiet", "--half", "-o",
                                        "h.exr"}),
                            dir.path())
                  .exitCode,
              0);
    auto in = OIIO::ImageInput::open((dir / "h.exr").string());
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& s = in->spec();
    ASSERT_EQ(static_cast<int>(s.channelformats.size()), s.nchannels);
    for (int c = 0; c < s.nchannels; ++c) {
        EXPECT_EQ(s.channelformats[c],
                  s.channelnames[c] == "sampleCount" ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF)
            << s.channelnames[c];
    }
}

TEST(RenderCli, IntegratorViewsAndAnUnlitSceneGetsTheDefaultSky) {
    if (!fs::exists(kAssets / "Box.gltf")) GTEST_SKIP() << "shared assets absent";
    ScratchFolder dir("render_views");
    const std::string box = (kAssets / "Box.gltf").string();
    ASSERT_EQ(runGabortrace(renderArgs({box, "--res", "32", "32", "--spp", "2", "--quiet",
                                        "--integrator", "albedo", "-o", "albedo.exr"}),
                            dir.path())
                  .exitCode,
              0);
    const ReadImage img = readImage(dir / "albedo.exr");
    EXPECT_NE(
        std::string(img.spec.get_string_attribute("gabortrace:environment")).find("default sky"),
        std::string::npos);
    EXPECT_EQ(img.spec.get_string_attribute("gabortrace:integrator"), "albedo");
    // Box.gltf's material is baseColorFactor (0.8, 0, 0): the albedo view at the centre.
    EXPECT_NEAR(img.at(16, 16, 0), 0.8f, 1e-3f);
    EXPECT_NEAR(img.at(16, 16, 1), 0.0f, 1e-3f);
}

TEST(RenderCli, PreviewFollowsTheOcioConfig) {
    ScratchFolder dir("render_ocio");
    const Args args = renderArgs(
        {"--res", "24", "16", "--spp", "1", "--quiet", "--integrator", "albedo", "-o", "a.exr"});
    ASSERT_EQ(runGabortrace(args, dir.path()).exitCode, 0);
    // A config whose only view is the raw one: the PNG then holds linear values.
    const std::string shipped = readWhole(kSource / "scenes/ocio/config.ocio");
    std::string raw = shipped;
    const std::string standard = "    - !<View> {name: Standard, colorspace: srgb}\n";
    ASSERT_NE(raw.find(standard), std::string::npos);
    raw.erase(raw.find(standard), standard.size());
    raw.replace(raw.find("active_views: [Standard, Raw]"), 29, "active_views: [Raw]");
    { std::ofstream(dir / "raw.ocio") << raw; }
    fs::create_directory(dir / "b");
    ::setenv("OCIO", (dir / "raw.ocio").c_str(), 1);
    Args rawArgs = args;
    rawArgs.back() = "b/b.exr";
    const RunResult r = runGabortrace(rawArgs, dir.path());
    ::unsetenv("OCIO");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const ReadImage lin = readImage(dir / "a.exr");
    const ReadImage srgbPng = readImage(dir / "a.png"), rawPng = readImage(dir / "b/b.png");
    // Bottom row: the grey ground, a mid-grey albedo where the two encodings differ most.
    const float v = lin.at(12, 15, 0);
    ASSERT_GT(v, 0.1f);
    ASSERT_LT(v, 0.9f);
    EXPECT_NEAR(rawPng.at(12, 15, 0), v, 1.0f / 255.0f);
    const float encoded = 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    EXPECT_NEAR(srgbPng.at(12, 15, 0), encoded, 1.0f / 255.0f);
}

// Starts a long render, sends `sig` once the progress bar shows, and checks what a signal
// that interrupts must leave: a partial render, marked so, and exit status 128 + sig.
void expectPartialRenderOn(int sig) {
    ScratchFolder dir("render_sigint");
    ScratchFolder io("render_sigint_io");
    const fs::path errPath = io / "stderr";
    // Press Ctrl-C (or send `sig`) once the render has started.
    const pid_t pid = startRender(
        {"render", "--res", "64", "36", "--spp", "1000000", "-o", "p.exr"}, dir.path(), errPath);
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_NE(readWhole(errPath).find("interrupted"), std::string::npos);
    const ReadImage img = readImage(dir / "p.exr");
    EXPECT_EQ(img.spec.get_int_attribute("gabortrace:partial"), 1);
    EXPECT_LT(img.spec.get_int_attribute("gabortrace:samplesCompleted", 1000000), 1000000);
    EXPECT_TRUE(fs::exists(dir / "p.png"));
    // Every pixel holds a mean of the samples it got: finite, and counted.
    const int n = channelIndex(img.spec, "sampleCount");
    for (int y = 0; y < img.spec.height; ++y) {
        for (int x = 0; x < img.spec.width; ++x) {
            EXPECT_TRUE(std::isfinite(img.at(x, y, 0)));
            EXPECT_LT(img.at(x, y, n), 1000000.0f);
        }
    }
}

TEST(RenderCli, InterruptWritesAPartialRender) {
    expectPartialRenderOn(SIGINT);
}

// What `timeout`, systemd and render farms send.
TEST(RenderCli, TerminateWritesAPartialRender) {
    expectPartialRenderOn(SIGTERM);
}

}  // namespace
}  // namespace gabortrace::test
