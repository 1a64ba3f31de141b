// `gabortrace noise` run as a user would: every bad input is refused with one line naming the
// flag and leaves no file behind; good runs write readable EXR/PNG images whose pixels,
// metadata, colour mapping, height shading and spectrum view match what the flags describe.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_util.h"
#include "gabor/noise.h"
#include "gabor/params.h"
#include "gabor/statistics.h"

namespace gabortrace::test {
namespace {

using Args = std::vector<std::string>;

Args noiseArgs(Args extra) {
    Args a{"noise"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

std::string joined(const Args& args) {
    std::string s;
    for (const auto& a : args) s += a + " ";
    return s;
}

double mean(const std::vector<float>& v) {
    double s = 0.0;
    for (float x : v) s += x;
    return s / static_cast<double>(v.size());
}

double variance(const std::vector<float>& v) {
    const double m = mean(v);
    double s = 0.0;
    for (float x : v) s += (x - m) * (x - m);
    return s / static_cast<double>(v.size());
}

double correlation(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
    const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
    double sxy = 0.0, sxx = 0.0, syy = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        sxy += (x[k] - mx) * (y[k] - my);
        sxx += (x[k] - mx) * (x[k] - mx);
        syy += (y[k] - my) * (y[k] - my);
    }
    return sxy / std::sqrt(sxx * syy);
}

float displayOf(float n, double sigma) {
    return std::clamp(static_cast<float>(0.5 + 0.5 * n / (3.0 * sigma)), 0.0f, 1.0f);
}

std::string stringAttribute(const ReadImage& img, const char* name) {
    return std::string(img.spec.get_string_attribute(name));
}

double sigmaOf(const ReadImage& exr) {
    return std::sqrt(exr.spec.get_float_attribute("gabor:analyticVariance", -1.0f));
}

// --- Bad input: non-zero exit, one line naming the flag, nothing written. ---

struct BadInput {
    std::string name;
    Args args;         // after "noise"
    std::string flag;  // must appear in the message
};

std::ostream& operator<<(std::ostream& os, const BadInput& b) { return os << b.name; }

// Every case also asks for an EXR (with preview) and a spectrum, so a wrongly accepted input
// would leave files behind; small images keep a wrongly accepted run quick.
Args withOutputs(Args a) {
    const bool hasRes = std::find(a.begin(), a.end(), "--res") != a.end();
    const bool hasOut = std::find(a.begin(), a.end(), "-o") != a.end();
    const bool hasSpectrum = std::find(a.begin(), a.end(), "--spectrum") != a.end();
    if (!hasRes) a.insert(a.end(), {"--res", "16"});
    if (!hasOut) a.insert(a.end(), {"-o", "out.exr"});
    if (!hasSpectrum) a.insert(a.end(), {"--spectrum", "spectrum.png"});
    return a;
}

std::vector<BadInput> badInputs() {
    const std::string tooMany = std::to_string(gabor::kMaxImpulsesPerKernel + 1);
    return {
        {"AZero", {"--a", "0"}, "--a"},
        {"ANegative", {"--a", "-0.5"}, "--a"},
        {"ANaN", {"--a", "nan"}, "--a"},
        {"AInf", {"--a", "inf"}, "--a"},
        {"KNaN", {"--K", "nan"}, "--K"},
        {"KInf", {"--K", "-inf"}, "--K"},
        {"KOverflowsToInf", {"--K", "1e400"}, "--K"},
        {"F0Negative", {"--type", "anisotropic", "--F0", "-0.1"}, "--F0"},
        {"F0NaN", {"--F0", "nan"}, "--F0"},
        {"W0Inf", {"--type", "anisotropic", "--w0", "inf"}, "--w0"},
        {"ImpulsesZero", {"--impulses", "0"}, "--impulses"},
        {"ImpulsesNegative", {"--impulses", "-4"}, "--impulses"},
        {"ImpulsesAboveMax", {"--impulses", tooMany}, "--impulses"},
        {"ImpulsesNotANumber", {"--impulses", "many"}, "--impulses"},
        {"ResZero", {"--res", "0"}, "--res"},
        {"ResNegative", {"--res", "-8"}, "--res"},
        {"ResAboveMax", {"--res", "16385"}, "--res"},
        {"ResHeightZero", {"--res", "16", "0"}, "--res"},
        {"ResHeightAboveMax", {"--res", "16", "16385"}, "--res"},
        {"ResThreeValues", {"--res", "16", "16", "16"}, "--res"},
        {"ScaleZero", {"--scale", "0"}, "--scale"},
        {"ScaleNegative", {"--scale", "-1"}, "--scale"},
        {"ScaleNaN", {"--scale", "nan"}, "--scale"},
        {"ScaleInf", {"--scale", "inf"}, "--scale"},
        {"ThreadsNegative", {"--threads", "-1"}, "--threads"},
        {"SeedNegative", {"--seed", "-1"}, "--seed"},
        {"F0RangeReversed", {"--type", "bandlimited", "--F0-range", "0.2", "0.1"}, "--F0-range"},
        {"W0RangeReversed", {"--type", "bandlimited", "--w0-range", "2", "1"}, "--w0-range"},
        {"F0RangeNaN", {"--type", "bandlimited", "--F0-range", "nan", "0.1"}, "--F0-range"},
        {"W0RangeInf", {"--type", "bandlimited", "--w0-range", "0", "inf"}, "--w0-range"},
        {"F0RangeOneValue", {"--F0-range", "0.1"}, "--F0-range"},
        {"TypeUnknown", {"--type", "perlin"}, "--type"},
        {"SeedingUnknown", {"--seeding", "random"}, "--seeding"},
        {"WindowUnknown", {"--window", "gaussian"}, "--window"},
        {"FlagUnknown", {"--octaves", "4"}, "--octaves"},
        {"ColormapUnknown", {"--colormap", "rainbow"}, "--colormap"},
        {"RampOneStop", {"--ramp", "0:#000000"}, "--ramp"},
        {"RampBadHex", {"--ramp", "0:#00000g,1:#ffffff"}, "--ramp"},
        {"RampShortHex", {"--ramp", "0:#000,1:#ffffff"}, "--ramp"},
        {"RampNoColon", {"--ramp", "0#000000,1:#ffffff"}, "--ramp"},
        {"RampDecreasing", {"--ramp", "0.5:#000000,0.2:#ffffff"}, "--ramp"},
        {"RampPositionOutside", {"--ramp", "0:#000000,1.5:#ffffff"}, "--ramp"},
        {"RampPositionNaN", {"--ramp", "nan:#000000,1:#ffffff"}, "--ramp"},
        {"RampAndColormap", {"--colormap", "grey", "--ramp", "0:#000000,1:#ffffff"}, "--ramp"},
        {"SpectrumZoomBelowOne", {"--spectrum-zoom", "0.5"}, "--spectrum-zoom"},
        {"SpectrumZoomNaN", {"--spectrum-zoom", "nan"}, "--spectrum-zoom"},
        {"OutputUnknownExtension", {"-o", "out.tif"}, "-o"},
        {"SpectrumNotPng", {"--spectrum", "spectrum.exr"}, "--spectrum"},
        {"SpectrumSameAsPreview", {"-o", "a.exr", "--spectrum", "a.png"}, "--spectrum"},
        {"OutputUnderProc", {"-o", "/proc/gabortrace_noise_test.exr"}, "-o"},
        {"OutputUnderProcFolder", {"-o", "/proc/no_such_folder/out.png"}, "-o"},
        {"SpectrumUnderProc", {"--spectrum", "/proc/gabortrace_spectrum.png"}, "--spectrum"},
        // Flags the chosen type would ignore give a different noise than asked for.
        {"W0WithIsotropic", {"--type", "isotropic", "--w0", "1"}, "--w0"},
        {"F0WithBandlimited", {"--type", "bandlimited", "--F0", "0.1"}, "--F0"},
        {"RangeWithAnisotropic", {"--type", "anisotropic", "--F0-range", "0.1", "0.2"},
         "--F0-range"},
    };
}

class NoiseBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(NoiseBadInput, RefusedWithOneLineAndNoFile) {
    const BadInput& bad = GetParam();
    ScratchFolder dir("bad");
    const Args args = noiseArgs(withOutputs(bad.args));
    const RunResult r = runGabortrace(args, dir.path());
    SCOPED_TRACE(joined(args));
    EXPECT_TRUE(r.exitCode == 1 || r.exitCode == 2) << "exit " << r.exitCode << " (crash?)";
    EXPECT_NE(r.err.find(bad.flag), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
    EXPECT_TRUE(r.err.starts_with("gabortrace: error: ")) << r.err;
    EXPECT_TRUE(dir.entries().empty()) << "left behind: " << dir.entries().front();
}

INSTANTIATE_TEST_SUITE_P(AllFlags, NoiseBadInput, ::testing::ValuesIn(badInputs()),
                         [](const auto& param) { return param.param.name; });

TEST(NoiseCli, OutputFolderBlockedByAFileIsRefused) {
    ScratchFolder dir("blocked");
    { std::ofstream(dir / "blocker") << "x"; }
    const RunResult r =
        runGabortrace(noiseArgs({"--res", "16", "-o", "blocker/out.png"}), dir.path());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_TRUE(r.err.starts_with("gabortrace: error: -o")) << r.err;
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"blocker"});
}

TEST(NoiseCli, ReadOnlyOutputFolderIsRefused) {
    if (::geteuid() == 0) GTEST_SKIP() << "root may write into read-only folders";
    ScratchFolder dir("readonly");
    fs::create_directory(dir / "locked");
    fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec);
    const RunResult r = runGabortrace(
        noiseArgs({"--res", "16", "-o", "locked/out.exr", "--spectrum", "s.png"}), dir.path());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_TRUE(r.err.starts_with("gabortrace: error: -o")) << r.err;
    EXPECT_TRUE(fs::is_empty(dir / "locked"));
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"locked"});
}

TEST(NoiseCli, FolderCreatedForAnOutputIsRemovedWhenAnotherOutputIsRefused) {
    ScratchFolder dir("madefolder");
    const RunResult r = runGabortrace(
        noiseArgs({"--res", "16", "-o", "new/deeper/out.png", "--spectrum", "/proc/s.png"}),
        dir.path());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("--spectrum"), std::string::npos) << r.err;
    EXPECT_TRUE(dir.entries().empty());
}

// --- Good runs. ---

TEST(NoiseCli, ExrHoldsRawNoiseMetadataAndAnalyticVariance) {
    ScratchFolder dir("exr");
    const RunResult r =
        runGabortrace(noiseArgs({"--res", "256", "--scale", "0.25", "-o", "n.exr"}), dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // The preview comes beside it, and no temporary file is left.
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"n.exr", "n.png"}));

    const ReadImage exr = readImage(dir / "n.exr");
    ASSERT_EQ(exr.spec.width, 256);
    ASSERT_EQ(exr.spec.height, 256);
    ASSERT_EQ(exr.spec.nchannels, 1);
    EXPECT_EQ(exr.spec.channelnames[0], "Y");
    EXPECT_EQ(exr.spec.format, OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(stringAttribute(exr, "gabor:type"), "isotropic");
    EXPECT_EQ(stringAttribute(exr, "gabor:seeding"), "mixed");
    EXPECT_EQ(stringAttribute(exr, "gabor:seed"), "1");
    EXPECT_EQ(exr.spec.get_int_attribute("gabor:impulsesPerKernel"), 64);
    EXPECT_FLOAT_EQ(exr.spec.get_float_attribute("gabor:K"), 1.0f);
    EXPECT_FLOAT_EQ(exr.spec.get_float_attribute("gabor:a"), 0.05f);
    EXPECT_FLOAT_EQ(exr.spec.get_float_attribute("gabor:F0"), 0.0625f);
    EXPECT_FLOAT_EQ(exr.spec.get_float_attribute("gabor:scale"), 0.25f);
    EXPECT_TRUE(stringAttribute(exr, "Software").starts_with("gabortrace "));
    EXPECT_NE(stringAttribute(exr, "gabortrace:commandLine").find("noise --res 256"),
              std::string::npos);

    const double analytic = exr.spec.get_float_attribute("gabor:analyticVariance", -1.0f);
    ASSERT_GT(analytic, 0.0);
    // Unnormalised raw values: their variance is the formula's (256^2 px at 4 units per pixel
    // hold about 2600 kernel areas, so a 10% tolerance is some 5 standard errors wide).
    const double var = variance(exr.pixels);
    EXPECT_NEAR(var / analytic, 1.0, 0.10) << "sample " << var << ", analytic " << analytic;
    EXPECT_NEAR(mean(exr.pixels) / std::sqrt(analytic), 0.0, 0.1);

    const ReadImage png = readImage(dir / "n.png");
    EXPECT_EQ(png.spec.width, 256);
    EXPECT_EQ(png.spec.height, 256);
    EXPECT_EQ(png.spec.format, OIIO::TypeDesc::UINT8);
}

TEST(NoiseCli, PixelCentresAndRowOrderFollowTheScale) {
    ScratchFolder dir("pixels");
    ASSERT_EQ(runGabortrace(noiseArgs({"--type", "anisotropic", "--w0", "0.4", "--seed", "7",
                                       "--res", "24", "16", "--scale", "0.37", "-o", "p.exr",
                                       "--no-preview", "-q"}),
                            dir.path())
                  .exitCode,
              0);
    const ReadImage exr = readImage(dir / "p.exr");
    gabor::GaborParams params;
    params.type = gabor::NoiseType::Anisotropic;
    params.w0 = 0.4;
    params.seed = 7;
    const gabor::GaborNoise noise(params);
    const double sigma = std::sqrt(gabor::analyticVariance(params));
    // Pixel (i, j) is the noise at ((i + 0.5) / scale, (j + 0.5) / scale), row 0 first in the
    // file. The command's fast row path may round differently from the scalar reference.
    for (int j = 0; j < 16; ++j) {
        for (int i = 0; i < 24; ++i) {
            const glm::vec2 x((i + 0.5) / 0.37, (j + 0.5) / 0.37);
            ASSERT_NEAR(exr.at(i, j), noise.evaluateScalar(x), 1e-4 * sigma) << i << "," << j;
        }
    }
}

TEST(NoiseCli, HeaderParametersReproduceTheImage) {
    ScratchFolder dir("repro");
    ASSERT_EQ(runGabortrace(noiseArgs({"--F0-range", "0.05", "0.11", "--w0-range", "0.3", "1.9",
                                       "--a", "0.0731", "--K", "2.5", "--impulses", "9",
                                       "--seed", "4000000000", "--seeding", "paper", "--res",
                                       "40", "24", "--scale", "0.7", "--window", "smooth", "-o",
                                       "a.exr", "-q"}),
                            dir.path())
                  .exitCode,
              0);
    const ReadImage a = readImage(dir / "a.exr");
    EXPECT_EQ(stringAttribute(a, "gabor:type"), "bandlimited");  // inferred from ranges
    EXPECT_EQ(stringAttribute(a, "gabor:seed"), "4000000000");
    EXPECT_EQ(stringAttribute(a, "gabor:seeding"), "paper");
    EXPECT_EQ(stringAttribute(a, "gabor:window"), "smooth");
    EXPECT_FLOAT_EQ(a.spec.get_float_attribute("gabor:F0Max"), 0.11f);
    EXPECT_FLOAT_EQ(a.spec.get_float_attribute("gabor:w0Min"), 0.3f);

    std::istringstream flags(stringAttribute(a, "gabor:parameters"));
    Args args{"noise"};
    for (std::string w; flags >> w;) args.push_back(w);
    args.insert(args.end(), {"-o", "b.exr", "-q"});
    ASSERT_EQ(runGabortrace(args, dir.path()).exitCode, 0) << joined(args);
    const ReadImage b = readImage(dir / "b.exr");
    ASSERT_EQ(b.spec.width, 40);
    ASSERT_EQ(b.spec.height, 24);
    EXPECT_EQ(a.pixels, b.pixels);
}

TEST(NoiseCli, ThreadCountDoesNotChangeAPixel) {
    ScratchFolder dir("threads");
    for (const char* t : {"1", "2", "0"}) {
        const RunResult r = runGabortrace(
            noiseArgs({"--type", "anisotropic", "--res", "96", "72", "--scale", "0.5",
                       "--threads", t, "-o", std::string("t") + t + ".exr", "--no-preview", "-q"}),
            dir.path());
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    const ReadImage one = readImage(dir / "t1.exr");
    EXPECT_EQ(one.spec.width, 96);
    EXPECT_EQ(one.spec.height, 72);
    for (const char* name : {"t2.exr", "t0.exr"}) {
        const ReadImage other = readImage(dir / name);
        ASSERT_EQ(other.pixels.size(), one.pixels.size());
        EXPECT_EQ(std::memcmp(other.pixels.data(), one.pixels.data(),
                              one.pixels.size() * sizeof(float)),
                  0)
            << name;
    }
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"t0.exr", "t1.exr", "t2.exr"}));
}

TEST(NoiseCli, DifferentSeedsGiveUncorrelatedImages) {
    ScratchFolder dir("seeds");
    for (const char* s : {"1", "2"}) {
        ASSERT_EQ(runGabortrace(noiseArgs({"--res", "128", "--scale", "0.25", "--seed", s, "-o",
                                           std::string("s") + s + ".exr", "--no-preview", "-q"}),
                                dir.path())
                      .exitCode,
                  0);
    }
    const ReadImage a = readImage(dir / "s1.exr"), b = readImage(dir / "s2.exr");
    const std::vector<double> x(a.pixels.begin(), a.pixels.end());
    const std::vector<double> y(b.pixels.begin(), b.pixels.end());
    EXPECT_LT(std::abs(correlation(x, y)), 0.1);
}

TEST(NoisePng, GreyIsTheDisplayMappingOfTheRawNoise) {
    ScratchFolder dir("png");
    ASSERT_EQ(runGabortrace(noiseArgs({"--res", "128", "--scale", "0.5", "-o", "n.exr", "-q"}),
                            dir.path())
                  .exitCode,
              0);
    ASSERT_EQ(runGabortrace(noiseArgs({"--res", "128", "--scale", "0.5", "-o", "g.png", "-q"}),
                            dir.path())
                  .exitCode,
              0);
    const ReadImage exr = readImage(dir / "n.exr");
    const ReadImage preview = readImage(dir / "n.png");
    const ReadImage direct = readImage(dir / "g.png");
    ASSERT_EQ(preview.spec.nchannels, 1);
    ASSERT_EQ(preview.spec.width, 128);
    EXPECT_EQ(preview.pixels, direct.pixels);  // -o .png and the .exr preview agree

    // 0.5 + 0.5 N / (3 sigma) written as the display value itself (no second sRGB curve).
    const double sigma = sigmaOf(exr);
    float worst = 0.0f;
    for (std::size_t k = 0; k < exr.pixels.size(); ++k) {
        worst = std::max(worst, std::abs(preview.pixels[k] - displayOf(exr.pixels[k], sigma)));
    }
    EXPECT_LE(worst, 0.5f / 255.0f + 1e-6f);
    EXPECT_NEAR(mean(preview.pixels), 0.5, 0.03);
}

TEST(NoisePng, CustomRampColoursTheDisplayValue) {
    ScratchFolder dir("ramp");
    ASSERT_EQ(runGabortrace(noiseArgs({"--res", "64", "--scale", "0.5", "--ramp",
                                       "0:#ff0000, 1:#0000ff", "-o", "c.exr", "-q"}),
                            dir.path())
                  .exitCode,
              0);
    const ReadImage exr = readImage(dir / "c.exr");
    const ReadImage png = readImage(dir / "c.png");
    ASSERT_EQ(png.spec.nchannels, 3);
    const double sigma = sigmaOf(exr);
    for (int j = 0; j < 64; ++j) {
        for (int i = 0; i < 64; ++i) {
            const float t = displayOf(exr.at(i, j), sigma);
            ASSERT_NEAR(png.at(i, j, 0), 1.0f - t, 1.0f / 255.0f) << i << "," << j;
            ASSERT_EQ(png.at(i, j, 1), 0.0f);
            ASSERT_NEAR(png.at(i, j, 2), t, 1.0f / 255.0f);
        }
    }
}

TEST(NoisePng, NamedColormapsGiveColourImages) {
    ScratchFolder dir("colormap");
    for (const char* name : {"grey", "deep", "ember", "terrain", "diverge"}) {
        const RunResult r = runGabortrace(
            noiseArgs({"--res", "32", "--colormap", name, "-o", std::string(name) + ".png", "-q"}),
            dir.path());
        ASSERT_EQ(r.exitCode, 0) << name << ": " << r.err;
        const ReadImage img = readImage(dir / (std::string(name) + ".png"));
        ASSERT_EQ(img.spec.nchannels, 3) << name;
        double chroma = 0.0;
        for (int j = 0; j < 32; ++j) {
            for (int i = 0; i < 32; ++i) {
                chroma += std::abs(img.at(i, j, 0) - img.at(i, j, 1)) +
                          std::abs(img.at(i, j, 1) - img.at(i, j, 2));
            }
        }
        if (std::string(name) == "grey") {
            EXPECT_EQ(chroma, 0.0);
        } else {
            EXPECT_GT(chroma / (32 * 32), 0.05) << name;
        }
    }
}

TEST(NoisePng, HeightViewIsLitFromTheTopLeft) {
    ScratchFolder dir("height");
    ASSERT_EQ(runGabortrace(noiseArgs({"--res", "96", "--height", "-o", "h.exr", "-q"}),
                            dir.path())
                  .exitCode,
              0);
    const ReadImage exr = readImage(dir / "h.exr");
    const ReadImage png = readImage(dir / "h.png");
    ASSERT_EQ(png.spec.nchannels, 1);
    // Slopes rising to the right and downwards face a light at the top left, so brightness
    // follows dN/dx + dN/dy (central differences of the raw noise).
    std::vector<double> slope, brightness;
    for (int j = 1; j < 95; ++j) {
        for (int i = 1; i < 95; ++i) {
            slope.push_back((exr.at(i + 1, j) - exr.at(i - 1, j)) +
                            (exr.at(i, j + 1) - exr.at(i, j - 1)));
            brightness.push_back(png.at(i, j));
        }
    }
    EXPECT_GT(correlation(slope, brightness), 0.8);
    // Not the plain grey mapping: that follows N itself, not its slope.
    std::vector<double> value;
    for (int j = 1; j < 95; ++j) {
        for (int i = 1; i < 95; ++i) value.push_back(exr.at(i, j));
    }
    EXPECT_LT(std::abs(correlation(value, brightness)), 0.3);
}

// --- The spectrum view. ---

struct Panel {
    const ReadImage* img;
    int x0, size;
    double mean(int ci, int cj, int half) const {
        double s = 0.0;
        int n = 0;
        for (int j = cj - half; j <= cj + half; ++j) {
            for (int i = ci - half; i <= ci + half; ++i) {
                s += img->at(x0 + i, j);
                ++n;
            }
        }
        return s / n;
    }
};

// Anisotropic noise with F = (0.125, 0) cycles per unit at 1 px per unit on 128^2: the bins
// are 1/128 wide, so +-F sits 16 bins (times the zoom) right and left of DC at (64, 64).
void expectDotsAtPlusMinusF(const ReadImage& s, int offset) {
    ASSERT_EQ(s.spec.width, 2 * 128 + 2);
    ASSERT_EQ(s.spec.height, 128);
    const Panel measured{&s, 0, 128}, analytic{&s, 130, 128};
    for (const Panel& p : {measured, analytic}) {
        const double plus = p.mean(64 + offset, 64, 2), minus = p.mean(64 - offset, 64, 2);
        const double across = p.mean(64, 64 + offset, 2), dc = p.mean(64, 64, 1);
        EXPECT_GT(plus, 0.7) << "panel at x " << p.x0;
        EXPECT_GT(minus, 0.7) << "panel at x " << p.x0;
        EXPECT_LT(across, 0.3) << "panel at x " << p.x0;
        EXPECT_LT(dc, 0.3) << "panel at x " << p.x0;
    }
    // The analytic panel peaks exactly on the +-F bins.
    float peak = 0.0f;
    for (int j = 0; j < 128; ++j) {
        for (int i = 0; i < 128; ++i) peak = std::max(peak, s.at(130 + i, j));
    }
    EXPECT_EQ(s.at(130 + 64 + offset, 64), peak);
    EXPECT_EQ(s.at(130 + 64 - offset, 64), peak);
    // Separator.
    for (int j = 0; j < 128; ++j) EXPECT_EQ(s.at(128, j), 1.0f);
    // Measured and analytic look alike, bin for bin.
    std::vector<double> m, a;
    for (int j = 0; j < 128; ++j) {
        for (int i = 0; i < 128; ++i) {
            m.push_back(s.at(i, j));
            a.push_back(s.at(130 + i, j));
        }
    }
    EXPECT_GT(correlation(m, a), 0.8);
}

TEST(NoiseSpectrum, AnisotropicShowsTwoDotsAtPlusMinusF) {
    ScratchFolder dir("spectrum");
    const Args base{"--type", "anisotropic", "--F0", "0.125", "--w0", "0",   "--a",
                    "0.03",   "--res",       "128",  "-q",    "-o",  "n.png"};
    Args zoom1 = base, zoom2 = base, automatic = base;
    zoom1.insert(zoom1.end(), {"--spectrum", "z1.png", "--spectrum-zoom", "1"});
    zoom2.insert(zoom2.end(), {"--spectrum", "z2.png", "--spectrum-zoom", "2"});
    automatic.insert(automatic.end(), {"--spectrum", "auto.png"});
    for (const Args& a : {zoom1, zoom2, automatic}) {
        const RunResult r = runGabortrace(noiseArgs(a), dir.path());
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    {
        SCOPED_TRACE("zoom 1");
        expectDotsAtPlusMinusF(readImage(dir / "z1.png"), 16);
    }
    {
        SCOPED_TRACE("zoom 2");
        expectDotsAtPlusMinusF(readImage(dir / "z2.png"), 32);
    }
    // F0 + 3a = 0.215 with a 15% margin fits twice into the Nyquist 0.5: automatic zoom is 2.
    EXPECT_EQ(readImage(dir / "auto.png").pixels, readImage(dir / "z2.png").pixels);
}

TEST(NoiseSpectrum, IsotropicShowsARing) {
    ScratchFolder dir("ring");
    ASSERT_EQ(runGabortrace(noiseArgs({"--F0", "0.125", "--a", "0.03", "--res", "128",
                                       "--spectrum", "s.png", "--spectrum-zoom", "1", "-q", "-o",
                                       "n.png"}),
                            dir.path())
                  .exitCode,
              0);
    const ReadImage s = readImage(dir / "s.png");
    for (const Panel& p : {Panel{&s, 0, 128}, Panel{&s, 130, 128}}) {
        // Bright all round the circle of radius 16 bins, dark at DC and well outside.
        for (int k = 0; k < 8; ++k) {
            const double t = k * 3.14159265358979 / 4.0;
            const int ci = 64 + static_cast<int>(std::lround(16 * std::cos(t)));
            const int cj = 64 + static_cast<int>(std::lround(16 * std::sin(t)));
            EXPECT_GT(p.mean(ci, cj, 2), 0.6) << "panel " << p.x0 << " angle " << k;
        }
        EXPECT_LT(p.mean(64, 64, 1), 0.4);
        EXPECT_LT(p.mean(64 + 45, 64 + 45, 3), 0.3);
    }
}

// --- The command as a whole. ---

TEST(NoiseCli, BareRunWritesThePleasantDefaultImage) {
    ScratchFolder dir("bare");
    const RunResult r = runGabortrace({"noise"}, dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"noise.png"});
    const ReadImage png = readImage(dir / "noise.png");
    EXPECT_EQ(png.spec.width, 512);
    EXPECT_EQ(png.spec.height, 512);
    EXPECT_NEAR(mean(png.pixels), 0.5, 0.03);
    // The one-line summary: size, time, speed, sigma.
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const char* word :
         {"512x512", "isotropic", " s ", "evaluations/s", "sigma", "noise.png"}) {
        EXPECT_NE(r.err.find(word), std::string::npos) << word << " in: " << r.err;
    }
}

TEST(NoiseCli, QuietPrintsNothing) {
    ScratchFolder dir("quiet");
    const RunResult r = runGabortrace(noiseArgs({"--res", "8", "--quiet"}), dir.path());
    ASSERT_EQ(r.exitCode, 0);
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(NoiseCli, HelpListsTheDefaults) {
    ScratchFolder dir("help");
    const RunResult r = runGabortrace({"noise", "--help"}, dir.path());
    ASSERT_EQ(r.exitCode, 0);
    for (const char* text :
         {"--type TEXT=isotropic", "--a FLOAT=0.05", "--F0 FLOAT=0.0625", "--impulses INT=64",
          "--res N [H]=[512]", "--scale FLOAT=1", "noise.png", "--F0-range", "--w0-range",
          "--seeding TEXT=mixed", "--window TEXT=truncated", "--colormap", "--ramp", "--height",
          "--spectrum"}) {
        EXPECT_NE(r.out.find(text), std::string::npos) << text;
    }
    EXPECT_TRUE(dir.entries().empty());
}

}  // namespace
}  // namespace gabortrace::test
