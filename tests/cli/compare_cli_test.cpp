// `gabortrace compare` as a user runs it: a small run of the default scene (every field of
// results.json; filtered 1 spp beats unfiltered 16 spp on RMSE, and on FLIP when the report's
// venv is there; report.html names only files that exist), ground-truth reuse and its refusal
// when an input changes, the warning path without Python, and every bad flag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

const fs::path kVenvPython = fs::path(GABORTRACE_SOURCE_DIR) / ".venv" / "bin" / "python";

// The texture alone (albedo): the path tracer's lighting noise would swamp the texture
// aliasing at these sample counts (docs/experiments.md).
const std::vector<std::string> kSmallRun = {
    "compare",        "--res", "64",           "48",     "--gt-spp",  "256", "--spp", "1,4,16",
    "--filtered-spp", "1",     "--integrator", "albedo", "--threads", "2",   "--out", "out"};

// Sets an environment variable for the commands run in one scope (the child inherits it).
class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        ::setenv(name, value, 1);
    }
    ~ScopedEnv() {
        if (old_.empty()) {
            ::unsetenv(name_);
        } else {
            ::setenv(name_, old_.c_str(), 1);
        }
    }

private:
    const char* name_;
    std::string old_;
};

const nlohmann::json& image(const nlohmann::json& list, const std::string& name) {
    for (const nlohmann::json& e : list) {
        if (e["name"] == name) return e;
    }
    throw std::runtime_error("no image " + name);
}

void expectCxxResults(const nlohmann::json& cxx) {
    EXPECT_EQ(cxx["schema"], "gabortrace-compare-cxx/1");
    for (const char* key : {"command_line", "software", "scene", "camera", "environment",
                            "resolution", "seed", "integrator", "max_depth", "pixel_filter_sigma",
                            "machine", "ground_truth", "ground_truth_key", "psnr_peak",
                            "valid_mask", "masks", "footprint_thresholds_radii", "images"}) {
        EXPECT_TRUE(cxx.contains(key)) << key;
    }
    EXPECT_EQ(cxx["integrator"], "albedo");
    EXPECT_EQ(cxx["resolution"], nlohmann::json::array({64, 48}));
    EXPECT_EQ(cxx["ground_truth"]["spp"], 256);
    EXPECT_GT(cxx["valid_mask"]["pixels"].get<int>(), 64 * 48 / 4);
    ASSERT_EQ(cxx["masks"].size(), 3u);
    ASSERT_EQ(cxx["images"].size(), 4u);
    for (const nlohmann::json& e : cxx["images"]) {
        EXPECT_GE(e["time_s"].get<double>(), 0.0);
        for (const char* region : {"all", "small", "medium", "large", "hits"}) {
            ASSERT_TRUE(e["metrics"].contains(region)) << e["name"] << " " << region;
            EXPECT_TRUE(e["metrics"][region].contains("pixels")) << region;
        }
        for (const char* f : {"rmse", "rel_mse", "psnr"}) {
            EXPECT_TRUE(e["metrics"]["all"][f].is_number()) << e["name"] << " " << f;
        }
    }
}

// Every src= and href= of the page, which must all be relative files that exist.
void expectPageReferencesExistingFiles(const fs::path& dir) {
    const std::string page = readWhole(dir / "report.html");
    const std::regex ref(R"re((?:src|href)\s*=\s*"([^"]*)")re");
    int count = 0;
    for (auto it = std::sregex_iterator(page.begin(), page.end(), ref);
         it != std::sregex_iterator(); ++it) {
        const std::string target = (*it)[1].str();
        if (target.empty() || target[0] == '#') continue;
        ++count;
        EXPECT_EQ(target.find("://"), std::string::npos) << target;
        EXPECT_TRUE(fs::exists(dir / target)) << target;
    }
    EXPECT_GT(count, 5);
}

TEST(CompareCli, SmallDefaultSceneRunFilteredBeatsSupersampling) {
    ScratchFolder dir("compare_small");
    const RunResult r = runGabortrace(kSmallRun, dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // A progress line per stage.
    for (const char* stage : {"compare: [1/", "ground truth 256 spp", "unfiltered 16 spp",
                              "filtered 1 spp", "masks, C++ metrics"}) {
        EXPECT_NE(r.err.find(stage), std::string::npos) << stage << "\n" << r.err;
    }
    const fs::path out = dir / "out";
    for (const char* f : {"gt.exr", "gt.png", "unfiltered_1spp.exr", "unfiltered_16spp.png",
                          "filtered_1spp.exr", "filtered_1spp.png", "valid.exr", "mask_small.exr",
                          "mask_medium.exr", "mask_large.exr", "manifest.json", "results.json"}) {
        EXPECT_TRUE(fs::exists(out / f)) << f;
    }
    const nlohmann::json manifest = nlohmann::json::parse(readWhole(out / "manifest.json"));
    EXPECT_EQ(manifest["schema"], "gabortrace-compare/1");
    EXPECT_EQ(manifest["kind"], "scene");
    EXPECT_EQ(manifest["images"].size(), 4u);

    const nlohmann::json results = nlohmann::json::parse(readWhole(out / "results.json"));
    const bool reported = results.value("schema", "") == "gabortrace-compare-results/1";
    const nlohmann::json& cxx = reported ? results["cxx"] : results;
    expectCxxResults(cxx);
    const double filtered = image(cxx["images"], "filtered_1spp")["metrics"]["all"]["rmse"];
    const double u16 = image(cxx["images"], "unfiltered_16spp")["metrics"]["all"]["rmse"];
    const double u1 = image(cxx["images"], "unfiltered_1spp")["metrics"]["all"]["rmse"];
    EXPECT_LT(filtered, u16);
    EXPECT_LT(u16, u1);  // the unfiltered series converges
    EXPECT_DOUBLE_EQ(manifest["cxx_metrics"]["filtered_1spp"]["rmse"].get<double>(), filtered);

    if (!fs::exists(kVenvPython)) {
        EXPECT_NE(r.err.find("scripts/setup-python"), std::string::npos) << r.err;
        GTEST_SKIP() << "no " << kVenvPython << " (scripts/setup-python): FLIP and report.html "
                     << "not checked";
    }
    ASSERT_TRUE(reported) << "the venv exists but results.json is not the report's";
    const double flipFiltered =
        image(results["images"], "filtered_1spp")["metrics"]["all"]["flip_hdr"];
    const double flip16 =
        image(results["images"], "unfiltered_16spp")["metrics"]["all"]["flip_hdr"];
    EXPECT_LT(flipFiltered, flip16);
    for (const nlohmann::json& e : results["images"]) {
        for (const char* f : {"rmse", "rel_mse", "psnr"}) {
            EXPECT_LT(std::abs(e["cxx_check"][f]["rel_diff"].get<double>()), 1e-3)
                << e["name"] << " " << f;
        }
    }
    EXPECT_TRUE(fs::exists(out / "report.html"));
    expectPageReferencesExistingFiles(out);
}

std::vector<std::string> tinyRun(const std::string& seed) {
    return {"compare",     "--res",          "32", "24",           "--gt-spp", "16",     "--spp",
            "1",           "--filtered-spp", "1",  "--integrator", "albedo",   "--seed", seed,
            "--no-report", "--out",          "out"};
}

TEST(CompareCli, GroundTruthIsReusedOnlyWhenItsInputsMatch) {
    ScratchFolder dir("compare_reuse");
    RunResult r = runGabortrace(tinyRun("1"), dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("not reused: none in the folder"), std::string::npos) << r.err;
    const auto firstWrite = fs::last_write_time(dir / "out" / "gt.exr");
    const std::string firstResults = readWhole(dir / "out" / "results.json");

    r = runGabortrace(tinyRun("1"), dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("ground truth 16 spp: reused"), std::string::npos) << r.err;
    EXPECT_EQ(fs::last_write_time(dir / "out" / "gt.exr"), firstWrite);
    const nlohmann::json again = nlohmann::json::parse(readWhole(dir / "out" / "results.json"));
    EXPECT_TRUE(again["ground_truth"]["reused"].get<bool>());
    // Same inputs, same seed: the same figures.
    const nlohmann::json first = nlohmann::json::parse(firstResults)["images"];
    ASSERT_EQ(again["images"].size(), first.size());
    for (std::size_t i = 0; i < first.size(); ++i) {
        EXPECT_EQ(again["images"][i]["metrics"], first[i]["metrics"]) << i;
    }

    r = runGabortrace(tinyRun("2"), dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("not reused: its inputs differ"), std::string::npos) << r.err;
    const nlohmann::json third = nlohmann::json::parse(readWhole(dir / "out" / "results.json"));
    EXPECT_FALSE(third["ground_truth"]["reused"].get<bool>());
    // The ground truth has a seed of its own, --seed + 1 unless --gt-seed says otherwise.
    EXPECT_EQ(third["ground_truth_key"]["seed"], "3");
    EXPECT_EQ(third["ground_truth_seed"], 3);
    EXPECT_EQ(third["seed"], 2);
    // No staging folder is left behind.
    for (const auto& e : fs::directory_iterator(dir / "out")) {
        EXPECT_EQ(e.path().filename().string().rfind(".compare-staging", 0), std::string::npos)
            << e.path();
    }
}

// With its own seed the ground truth shares no samples with the images: an unfiltered image of
// as many samples differs from it (with one seed for both it was the same image, error 0).
TEST(CompareCli, TheGroundTruthsNoiseIsIndependentOfTheImages) {
    ScratchFolder dir("compare_gt_seed");
    std::vector<std::string> args = tinyRun("4");
    args[std::find(args.begin(), args.end(), "--gt-spp") - args.begin() + 1] = "1";
    RunResult r = runGabortrace(args, dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    nlohmann::json results = nlohmann::json::parse(readWhole(dir / "out" / "results.json"));
    EXPECT_EQ(results["ground_truth_seed"], 5);
    EXPECT_GT(image(results["images"], "unfiltered_1spp")["metrics"]["all"]["rmse"].get<double>(),
              0.01);
    args.insert(args.end(), {"--gt-seed", "9"});
    r = runGabortrace(args, dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    results = nlohmann::json::parse(readWhole(dir / "out" / "results.json"));
    EXPECT_EQ(results["ground_truth_seed"], 9);
    EXPECT_EQ(results["ground_truth_key"]["seed"], "9");
}

// The path-traced run splits each image's error into the texture's part and the lighting's:
// the analytic filter removes most of the texture part at 1 spp, not the lighting part.
TEST(CompareCli, PathTracedErrorIsSplitIntoTextureAndLighting) {
    ScratchFolder dir("compare_split");
    const RunResult r =
        runGabortrace({"compare", "--res", "64", "36", "--gt-spp", "64", "--spp", "1",
                       "--filtered-spp", "1", "--threads", "2", "--no-report", "--out", "out"},
                      dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const nlohmann::json results = nlohmann::json::parse(readWhole(dir / "out" / "results.json"));
    EXPECT_EQ(results["integrator"], "path");
    double texture[2] = {0, 0}, lighting[2] = {0, 0};
    for (int filtered = 0; filtered < 2; ++filtered) {
        const nlohmann::json& e =
            image(results["images"], filtered ? "filtered_1spp" : "unfiltered_1spp");
        ASSERT_TRUE(e.contains("texture_lighting_split")) << e.dump();
        for (const char* region : {"all", "small", "medium", "large", "hits"}) {
            ASSERT_TRUE(e["texture_lighting_split"].contains(region)) << region;
        }
        texture[filtered] = e["texture_lighting_split"]["all"]["texture_rmse"].get<double>();
        lighting[filtered] = e["texture_lighting_split"]["all"]["lighting_rmse"].get<double>();
        EXPECT_GT(lighting[filtered], 0.0);
    }
    EXPECT_LT(texture[1], 0.5 * texture[0]);
    EXPECT_LT(lighting[1], 2.0 * lighting[0]);
    // The albedo integrator has no split (its image is the texture).
    const RunResult albedo = runGabortrace(tinyRun("1"), dir.path());
    ASSERT_EQ(albedo.exitCode, 0) << albedo.err;
    const nlohmann::json a = nlohmann::json::parse(readWhole(dir / "out" / "results.json"));
    EXPECT_FALSE(a["images"][0].contains("texture_lighting_split"));
}

TEST(CompareCli, WithoutPythonItWarnsAndKeepsTheCxxMetrics) {
    ScratchFolder dir("compare_nopython");
    ScopedEnv env("GABORTRACE_PYTHON", "/nonexistent/python");
    std::vector<std::string> args = tinyRun("1");
    args.erase(std::find(args.begin(), args.end(), "--no-report"));
    const RunResult r = runGabortrace(args, dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find("gabortrace: warning: no Python for the report at /nonexistent/python"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("scripts/setup-python"), std::string::npos) << r.err;
    const nlohmann::json results = nlohmann::json::parse(readWhole(dir / "out" / "results.json"));
    EXPECT_EQ(results["schema"], "gabortrace-compare-cxx/1");
    EXPECT_FALSE(fs::exists(dir / "out" / "report.html"));
}

TEST(CompareCli, BadInputIsOneLineAndWritesNothing) {
    ScratchFolder assets("compare_assets");
    { std::ofstream(assets / "bad_overlay.json") << "{\"noises\": 3}"; }
    const std::string badOverlay = (assets / "bad_overlay.json").string();
    const std::vector<RefusedCase> cases = {
        {{"--out", "out", "--gt-spp", "0"}, "--gt-spp"},
        {{"--out", "out", "--spp", "0"}, "--spp"},
        {{"--out", "out", "--spp", "4,4"}, "--spp"},
        {{"--out", "out", "--filtered-spp", "-1"}, "--filtered-spp"},
        {{"--out", "out", "--res", "0", "10"}, "--res"},
        {{"--out", "out", "--threads", "-1"}, "--threads"},
        {{"--out", "out", "--max-depth", "-1"}, "--max-depth"},
        {{"--out", "out", "--integrator", "normal"}, "--integrator"},
        {{"--out", "out", "--overlay", "missing.json"}, "--overlay"},
        {{"--out", "out", "--overlay", badOverlay}, "bad_overlay.json"},
        {{"--out", "out", "--camera", "nobody"}, "--camera"},
        {{"--out", "out", "--env", "missing.hdr"}, "--env"},
        {{"missing.gltf", "--out", "out"}, "missing.gltf"},
        {{"--spp", "1"}, "--out"},
        {{"--out", "out", "--spp", "x"}, "--spp"},
        {{"--out", "out", "--seed", "5", "--gt-seed", "5"}, "--gt-seed"},
    };
    expectEachRefused({"compare", "--res", "16", "12", "--gt-spp", "4"}, cases);
    // --out naming a file.
    ScratchFolder dir("compare_bad_out");
    { std::ofstream(dir / "file") << "x"; }
    const RunResult r = runGabortrace({"compare", "--out", "file"}, dir.path());
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find("--out file: exists and is not a folder"), std::string::npos) << r.err;
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"file"});
}

// The Python the command runs its helpers with: $GABORTRACE_PYTHON, else the source tree's venv.
fs::path helperPython() {
    if (const char* env = std::getenv("GABORTRACE_PYTHON"); env && *env) return env;
    return kVenvPython;
}

TEST(CompareCli, AGroundTruthRenderedOnTheFarmIsTheOneCompareRenders) {
    const fs::path python = helperPython();
    ScratchFolder probe("farm_probe");
    if (!fs::exists(python) ||
        runProgram(python.string(), {"-c", "import distributed"}, probe.path()).exitCode != 0)
        GTEST_SKIP() << python << " has no dask[distributed] (scripts/setup-python)";
    ScratchFolder dir("compare_farm");
    const std::vector<std::string> run = {"compare",        "--res", "32",          "18",
                                          "--gt-spp",       "12",    "--spp",       "1",
                                          "--filtered-spp", "1",     "--no-report", "-q"};
    std::vector<std::string> here = run, farm = run;
    here.insert(here.end(), {"--out", "here"});
    farm.insert(farm.end(), {"--farm", "local:2", "--farm-split", "3", "2", "--out", "farm"});
    const RunResult a = runGabortrace(here, dir.path());
    ASSERT_EQ(a.exitCode, 0) << a.err;
    const RunResult b = runGabortrace(farm, dir.path());
    ASSERT_EQ(b.exitCode, 0) << b.err;
    const ReadImage x = readImage(dir / "here/gt.exr"), y = readImage(dir / "farm/gt.exr");
    ASSERT_EQ(x.spec.channelnames, y.spec.channelnames);
    ASSERT_EQ(x.pixels.size(), y.pixels.size());
    EXPECT_EQ(std::memcmp(x.pixels.data(), y.pixels.data(), x.pixels.size() * sizeof(float)), 0);
    EXPECT_EQ(x.spec.get_string_attribute("gabortrace:compareGroundTruth"),
              y.spec.get_string_attribute("gabortrace:compareGroundTruth"));
    // The farm's temporary parts are gone; the folder holds what compare writes.
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir / "farm"))
        names.push_back(e.path().filename().string());
    std::vector<std::string> expected;
    for (const auto& e : fs::directory_iterator(dir / "here"))
        expected.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(names, expected);
}

TEST(CompareCli, BadFarmFlagsAreOneLine) {
    expectEachRefused({"compare", "--res", "8", "8", "--out", "made"},
                      {{{"--farm", "localhost:8786"}, "--farm"},
                       {{"--farm", "local:0"}, "--farm"},
                       {{"--farm", "local:x"}, "--farm"},
                       {{"--farm-split", "0", "2"}, "--farm-split"}});
}

}  // namespace
}  // namespace gabortrace::test
