// manifest.json and results.json as the Python report reads them: the fields of
// docs/compare-manifest.md, optional ones only when there is something to say, and figures
// that are not numbers (an empty region) written as null, never as a made-up PSNR.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "aliasing/compare_results.h"
#include "aliasing/experiment_manifest.h"
#include "aliasing/experiment_metrics.h"

namespace gabortrace {
namespace {

using nlohmann::json;

TEST(ExperimentMetrics, EmptyRegionGivesNullFiguresAndARealOneNumbers) {
    const std::vector<float> gt = {0.0f, 1.0f, 2.0f, 3.0f}, im = {0.0f, 1.0f, 2.0f, 5.0f};
    const ImageView gv{2, 2, 1, gt}, iv{2, 2, 1, im};
    const ErrorFigures none = errorFigures(iv, gv, std::vector<std::uint8_t>(4, 0), 3.0);
    EXPECT_TRUE(std::isnan(none.rmse));
    EXPECT_TRUE(std::isnan(none.psnr));
    EXPECT_EQ(none.pixels, 0u);
    EXPECT_EQ(figuresJson(none),
              (json{{"rmse", nullptr}, {"rel_mse", nullptr}, {"psnr", nullptr}}));

    const ErrorFigures last = errorFigures(iv, gv, std::vector<std::uint8_t>{0, 0, 1, 1}, 3.0);
    EXPECT_DOUBLE_EQ(last.rmse, std::sqrt(2.0));  // (0 + 4) / 2
    EXPECT_DOUBLE_EQ(last.psnr, 10.0 * std::log10(9.0 / 2.0));
    EXPECT_EQ(last.pixels, 2u);
    EXPECT_EQ(figuresWithPixelsJson(last)["pixels"], 2);
}

ExperimentManifest planeLike() {
    ExperimentManifest m;
    m.kind = "plane";
    m.scene = "s";
    m.camera = "plane";
    m.width = 4;
    m.height = 3;
    m.seed = 9;
    m.commandLine = "gabortrace plane";
    m.machine = {"cpu", 2, 1};
    m.groundTruth = {"ground_truth", "", 256, 1.5, std::nullopt};
    m.images = {{"filtered_1spp", "filtered", 1, 0.25, std::nullopt}};
    return m;
}

TEST(ExperimentManifest, HoldsTheContractFieldsAndOptionalOnesOnlyWhenSet) {
    ExperimentManifest m = planeLike();
    json j = m.toJson();
    EXPECT_EQ(j["schema"], "gabortrace-compare/1");
    EXPECT_EQ(j["resolution"], json::array({4, 3}));
    EXPECT_EQ(j["machine"], (json{{"cpu", "cpu"}, {"cores", 2}, {"threads", 1}}));
    EXPECT_EQ(j["ground_truth"], (json{{"name", "ground_truth"},
                                       {"exr", "ground_truth.exr"},
                                       {"png", "ground_truth.png"},
                                       {"spp", 256},
                                       {"time_s", 1.5}}));
    EXPECT_EQ(j["images"][0], (json{{"name", "filtered_1spp"},
                                    {"mode", "filtered"},
                                    {"spp", 1},
                                    {"exr", "filtered_1spp.exr"},
                                    {"png", "filtered_1spp.png"},
                                    {"time_s", 0.25}}));
    EXPECT_EQ(j["valid_mask"], "valid.exr");
    EXPECT_EQ(j["cxx_metrics"], json::object());
    for (const char* absent : {"masks", "crops", "integrator", "max_depth"})
        EXPECT_FALSE(j.contains(absent)) << absent;

    m.groundTruth.reused = false;
    m.integrator = "albedo";
    m.maxDepth = 8;
    m.masks = {"far"};
    m.crop = Crop{"far field", 1, 2, 3, 1};
    m.cxxMetrics.emplace_back("filtered_1spp", ErrorFigures{0.5, 0.1, 20.0, 7});
    j = m.toJson();
    EXPECT_EQ(j["ground_truth"]["reused"], false);
    EXPECT_EQ(j["integrator"], "albedo");
    EXPECT_EQ(j["max_depth"], 8);
    EXPECT_EQ(j["masks"], json::array({{{"name", "far"}, {"exr", "mask_far.exr"}}}));
    EXPECT_EQ(j["crops"].size(), 1u);
    EXPECT_EQ(j["crops"][0]["x"], 1);
    EXPECT_EQ(j["cxx_metrics"]["filtered_1spp"],
              (json{{"rmse", 0.5}, {"rel_mse", 0.1}, {"psnr", 20.0}}));
}

TEST(CompareResults, RegionsAreAllThenTheMasksThenHits) {
    CompareImage gt{"gt", "ground_truth", 4, 1.0}, im{"unfiltered_1spp", "unfiltered", 1, 0.1};
    gt.rgb = {0, 0, 0, 1, 1, 1};
    im.rgb = {0, 0, 0, 2, 2, 2};
    const std::vector<NamedMask> masks = {{"small", "first", {1, 0}}, {"large", "second", {0, 1}}};
    const std::vector<RegionFigures> r =
        compareRegionFigures(im, gt, 2, 1, PixelMask{1, 1}, masks, PixelMask{0, 1}, 1.0);
    ASSERT_EQ(r.size(), 4u);
    EXPECT_EQ(r[0].region, "all");
    EXPECT_EQ(r[1].region, "small");
    EXPECT_EQ(r[2].region, "large");
    EXPECT_EQ(r[3].region, "hits");
    EXPECT_DOUBLE_EQ(r[1].figures.rmse, 0.0);
    EXPECT_DOUBLE_EQ(r[2].figures.rmse, 1.0);
    EXPECT_DOUBLE_EQ(r[0].figures.rmse, std::sqrt(0.5));

    CompareRun run;
    run.width = 2;
    run.height = 1;
    run.scene = "/s.gltf";
    const CompareResults results = measureCompare(run, gt, std::vector<CompareImage>{im},
                                                  PixelMask{1, 1}, PixelMask{0, 1}, masks);
    EXPECT_DOUBLE_EQ(results.psnrPeak, 1.0);
    EXPECT_EQ(results.groundTruth.reused, false);
    const json j = results.toJson();
    EXPECT_EQ(j["schema"], "gabortrace-compare-cxx/1");
    EXPECT_EQ(j["valid_mask"]["pixels"], 2);
    EXPECT_EQ(
        j["masks"][1],
        (json{{"name", "large"}, {"exr", "mask_large.exr"}, {"meaning", "second"}, {"pixels", 1}}));
    EXPECT_EQ(j["images"][0]["metrics"]["large"]["pixels"], 1);
    EXPECT_EQ(j["images"][0]["metrics"]["all"]["rmse"], std::sqrt(0.5));
    EXPECT_EQ(j["footprint_thresholds_radii"], json::array({0.05, 0.2}));

    const json m = results.manifest().toJson();
    EXPECT_EQ(m["kind"], "scene");
    EXPECT_EQ(m["scene"], "/s.gltf");
    EXPECT_EQ(m["masks"].size(), 2u);
    EXPECT_EQ(m["cxx_metrics"]["unfiltered_1spp"]["rmse"], std::sqrt(0.5));
    EXPECT_FALSE(m.contains("crops"));  // the large mask has 1 pixel, too few for a zoom
}

TEST(CompareResults, PeakIsTheBrightestValidValueAndOneWhenNoneIsAboveZero) {
    CompareImage gt{"gt", "ground_truth", 4, 1.0}, im{"filtered_1spp", "filtered", 1, 0.1};
    gt.rgb = {0.25f, 0.5f, 0.0f, 9.0f, 9.0f, 9.0f};
    im.rgb = gt.rgb;
    CompareRun run;
    run.width = 2;
    run.height = 1;
    const std::vector<CompareImage> images = {im};
    EXPECT_DOUBLE_EQ(measureCompare(run, gt, images, PixelMask{1, 0}, PixelMask{1, 1}, {}).psnrPeak,
                     0.5);
    gt.rgb = {0.0f, 0.0f, 0.0f, 9.0f, 9.0f, 9.0f};
    EXPECT_DOUBLE_EQ(measureCompare(run, gt, images, PixelMask{1, 0}, PixelMask{1, 1}, {}).psnrPeak,
                     1.0);
}

}  // namespace
}  // namespace gabortrace
