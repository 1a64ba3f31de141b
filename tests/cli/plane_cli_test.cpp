// `gabortrace plane` as a user runs it: the default --compare experiment at a small size
// (filtered 1 spp must beat unfiltered 16 spp far away and unfiltered 1 spp everywhere),
// thread-count independence, the single-image outputs, and every bad flag.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

// The C++ figures: the file itself, or its copy under "cxx" once the report has run.
const nlohmann::json& cxxResults(const nlohmann::json& results) {
    return results.contains("cxx") ? results["cxx"] : results;
}

const nlohmann::json& imageEntry(const nlohmann::json& all, const std::string& name) {
    const nlohmann::json& results = cxxResults(all);
    for (const nlohmann::json& e : results["images"]) {
        if (e["name"] == name) return e;
    }
    throw std::runtime_error("results.json has no image " + name);
}

// Standard deviation of the raw values of rows [j0, j1) of an EXR, over sigma.
double rowSpread(const ReadImage& img, int j0, int j1) {
    double s = 0.0, s2 = 0.0;
    int n = 0;
    for (int j = j0; j < j1; ++j) {
        for (int i = 0; i < img.spec.width; ++i) {
            s += img.at(i, j);
            s2 += img.at(i, j) * img.at(i, j);
            ++n;
        }
    }
    const double mean = s / n;
    return std::sqrt(std::max(0.0, s2 / n - mean * mean));
}

TEST(PlaneCli, DefaultCompareShowsFilteringBeatsSupersampling) {
    ScratchFolder dir("plane_compare");
    const RunResult r = runGabortrace(
        {"plane", "--compare", "out", "--res", "128", "72", "--quiet", "--no-report"}, dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const fs::path out = dir / "out";
    for (const char* name : {"ground_truth", "unfiltered_1spp", "unfiltered_4spp",
                             "unfiltered_16spp", "filtered_1spp"}) {
        EXPECT_TRUE(fs::exists(out / (std::string(name) + ".exr"))) << name;
        EXPECT_TRUE(fs::exists(out / (std::string(name) + ".png"))) << name;
    }
    EXPECT_TRUE(fs::exists(out / "error_filtered_1spp.png"));
    const nlohmann::json results = nlohmann::json::parse(readWhole(out / "results.json"));
    EXPECT_EQ(results["schema"], "gabortrace-compare-cxx/1");
    EXPECT_FALSE(fs::exists(out / "report.html"));  // --no-report
    EXPECT_EQ(imageEntry(results, "ground_truth")["spp"], 256);
    ASSERT_EQ(results["bands"].size(), 3u);
    for (const nlohmann::json& b : results["bands"])
        EXPECT_GT(b["pixels"].get<int>(), 500);

    const auto& filtered = imageEntry(results, "filtered_1spp")["rmse"];
    const auto& u1 = imageEntry(results, "unfiltered_1spp")["rmse"];
    const auto& u16 = imageEntry(results, "unfiltered_16spp")["rmse"];
    // Far away, one filtered evaluation beats 16 unfiltered samples of the pixel filter.
    EXPECT_LT(filtered["far"].get<double>(), u16["far"].get<double>());
    for (const char* band : {"all", "near", "middle", "far"}) {
        EXPECT_LT(filtered[band].get<double>(), u1[band].get<double>()) << band;
    }
    // The pictures' claim, in numbers: just below the horizon the unfiltered image is moire of
    // full contrast, the filtered one nearly flat grey (as is the ground truth).
    // The manifest of docs/compare-manifest.md, for the experiments report.
    const nlohmann::json manifest = nlohmann::json::parse(readWhole(out / "manifest.json"));
    EXPECT_EQ(manifest["schema"], "gabortrace-compare/1");
    EXPECT_EQ(manifest["kind"], "plane");
    EXPECT_EQ(manifest["images"].size(), 4u);
    for (const char* mask : {"valid.exr", "mask_near.exr", "mask_middle.exr", "mask_far.exr"}) {
        EXPECT_TRUE(fs::exists(out / mask)) << mask;
    }
    EXPECT_DOUBLE_EQ(manifest["cxx_metrics"]["filtered_1spp"]["rmse"].get<double>(),
                     filtered["all"].get<double>());

    const double sigma = results["scene"]["noiseSigma"].get<double>();
    const int j0 = static_cast<int>(std::ceil(results["scene"]["horizonRow"].get<double>())) + 2;
    const double moire = rowSpread(readImage(out / "unfiltered_1spp.exr"), j0, j0 + 6) / sigma;
    const double grey = rowSpread(readImage(out / "filtered_1spp.exr"), j0, j0 + 6) / sigma;
    EXPECT_GT(moire, 0.5);
    EXPECT_LT(grey, 0.1);
}

TEST(PlaneCli, OutputDoesNotDependOnThreads) {
    ScratchFolder dir("plane_threads");
    for (const std::string filter : {"analytic", "none"}) {
        std::vector<std::string> base = {"plane",    "--res", "64",      "40",
                                         "--filter", filter,  "--quiet", "--no-preview"};
        if (filter == "none") base.insert(base.end(), {"--spp", "4"});
        auto one = base, two = base;
        one.insert(one.end(), {"--threads", "1", "-o", "one.exr"});
        two.insert(two.end(), {"--threads", "2", "-o", "two.exr"});
        ASSERT_EQ(runGabortrace(one, dir.path()).exitCode, 0);
        ASSERT_EQ(runGabortrace(two, dir.path()).exitCode, 0);
        EXPECT_EQ(readImage(dir / "one.exr").pixels, readImage(dir / "two.exr").pixels) << filter;
    }
}

TEST(PlaneCli, ExrHoldsRawValuesWithSkyAtZeroAndAPreview) {
    ScratchFolder dir("plane_exr");
    const RunResult r =
        runGabortrace({"plane", "--res", "64", "48", "-o", "p.exr", "--quiet"}, dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"p.exr", "p.png"}));
    const ReadImage exr = readImage(dir / "p.exr");
    EXPECT_EQ(exr.spec.get_string_attribute("gabortrace:filter"), "analytic");
    EXPECT_EQ(exr.at(10, 0), 0.0f);  // the top row is sky at the default 8 degree pitch
    EXPECT_NE(exr.at(10, 47), 0.0f);
    const ReadImage png = readImage(dir / "p.png");
    EXPECT_EQ(png.spec.nchannels, 3);
    EXPECT_GT(png.at(10, 0, 2), png.at(10, 0, 0));  // the sky is blue, not grey
}

TEST(PlaneCli, BadInputNamesTheFlagAndWritesNothing) {
    const std::vector<RefusedCase> cases = {
        {{"--pitch", "0"}, "--pitch"},
        {{"--pitch", "90"}, "--pitch"},
        {{"--pitch", "nan"}, "--pitch"},
        {{"--fov", "0"}, "--fov"},
        {{"--fov", "180"}, "--fov"},
        {{"--height", "-1"}, "--height"},
        {{"--height", "inf"}, "--height"},
        {{"--scale", "0"}, "--scale"},
        {{"--res", "0", "10"}, "--res"},
        {{"--res", "20000", "10"}, "--res"},
        {{"--threads", "-1"}, "--threads"},
        {{"--spp", "0", "--filter", "none"}, "--spp"},
        {{"--spp", "5000", "--filter", "none"}, "--spp"},
        {{"--spp", "4"}, "--spp"},
        {{"--filter", "box"}, "--filter"},
        {{"--gt-spp", "64"}, "--gt-spp"},
        {{"--no-report"}, "--no-report"},
        {{"--compare", "c", "--gt-spp", "0"}, "--gt-spp"},
        {{"--compare", "c", "--gt-spp", "5000"}, "--gt-spp"},
        {{"--compare", "c", "-o", "x.png"}, "-o"},
        {{"--compare", "c", "--spp", "4"}, "--spp"},
        {{"-o", "x.txt"}, "-o"},
        {{"--a", "0"}, "--a"},
        {{"--K", "nan"}, "--K"},
        {{"--type", "plaid"}, "--type"},
        {{"--type", "isotropic", "--w0", "1"}, "--w0"},
        {{"--F0-range", "0.1", "0.05"}, "--F0-range"},
        {{"--impulses", "0"}, "--impulses"},
        {{"--seeding", "random"}, "--seeding"},
    };
    expectEachRefused({"plane", "--res", "32", "20"}, cases);
}

}  // namespace
}  // namespace gabortrace::test
