#include "aliasing/compare_results.h"

#include <utility>

#include "aliasing/crops.h"

namespace gabortrace {

using nlohmann::json;

std::vector<RegionFigures> compareRegionFigures(const CompareImage& image, const CompareImage& gt,
                                                int w, int h, std::span<const std::uint8_t> valid,
                                                std::span<const NamedMask> masks,
                                                std::span<const std::uint8_t> hits, double peak) {
    const ImageView view{w, h, 3, image.rgb}, gtView{w, h, 3, gt.rgb};
    std::vector<RegionFigures> regions = {{"all", errorFigures(view, gtView, valid, peak)}};
    for (const NamedMask& m : masks)
        regions.push_back({m.name, errorFigures(view, gtView, m.pixels, peak)});
    regions.push_back({"hits", errorFigures(view, gtView, hits, peak)});
    return regions;
}

CompareResults measureCompare(CompareRun run, const CompareImage& gt,
                              std::span<const CompareImage> images,
                              std::span<const std::uint8_t> valid,
                              std::span<const std::uint8_t> hits, std::vector<NamedMask> masks) {
    const int w = run.width, h = run.height;
    const double peakRaw = maxValue(ImageView{w, h, 3, gt.rgb}, valid);
    const std::uint64_t gtSeed = run.groundTruthSeed;
    CompareResults r{std::move(run),
                     {gt.name, "", gt.spp, gt.seconds, gt.reused, gtSeed},
                     peakRaw > 0.0 ? peakRaw : 1.0,
                     countPixels(valid),
                     std::move(masks),
                     {}};
    const bool split = r.run.integrator == "path" && !gt.albedo.empty();
    for (const CompareImage& im : images) {
        CompareResultImage entry{
            {im.name, im.mode, im.spp, im.seconds, std::nullopt, std::nullopt},
            compareRegionFigures(im, gt, w, h, valid, r.masks, hits, r.psnrPeak),
            {}};
        if (split && im.albedo.size() == gt.albedo.size()) {
            auto add = [&](const std::string& name, std::span<const std::uint8_t> region) {
                entry.splits.push_back(
                    {name, textureLightingSplit(im.rgb, im.albedo, gt.rgb, gt.albedo, region)});
            };
            add("all", valid);
            for (const NamedMask& m : r.masks)
                add(m.name, m.pixels);
            add("hits", hits);
        }
        r.images.push_back(std::move(entry));
    }
    return r;
}

ExperimentManifest CompareResults::manifest() const {
    ExperimentManifest m{.kind = "scene",
                         .scene = run.overlay.empty() ? run.scene : run.scene + " + " + run.overlay,
                         .camera = run.camera,
                         .width = run.width,
                         .height = run.height,
                         .seed = run.seed,
                         .pixelFilterSigma = run.pixelFilterSigma,
                         .integrator = run.integrator,
                         .maxDepth = run.maxDepth,
                         .commandLine = run.commandLine,
                         .machine = run.machine,
                         .groundTruth = groundTruth};
    for (const CompareResultImage& im : images) {
        m.images.push_back(im.image);
        m.cxxMetrics.emplace_back(im.image.name, im.regions.front().figures);
    }
    for (const NamedMask& mask : masks)
        m.masks.push_back(mask.name);
    if (!masks.empty()) m.crop = densestCrop(masks.back().pixels, run.width, run.height);
    return m;
}

json CompareResults::toJson() const {
    json maskInfo = json::array();
    for (const NamedMask& m : masks) {
        maskInfo.push_back({{"name", m.name},
                            {"exr", "mask_" + m.name + ".exr"},
                            {"meaning", m.meaning},
                            {"pixels", countPixels(m.pixels)}});
    }
    json imageList = json::array();
    for (const CompareResultImage& im : images) {
        json metrics = json::object();
        for (const RegionFigures& r : im.regions)
            metrics[r.region] = figuresWithPixelsJson(r.figures);
        json entry = manifestImageJson(im.image);
        entry["metrics"] = metrics;
        if (!im.splits.empty()) {
            json split = json::object();
            for (const RegionSplit& s : im.splits) {
                split[s.region] = {{"texture_rmse", numberOrNull(s.split.textureRmse)},
                                   {"lighting_rmse", numberOrNull(s.split.lightingRmse)}};
            }
            entry["texture_lighting_split"] = split;
        }
        imageList.push_back(entry);
    }
    return {{"schema", kCompareResultsSchema},
            {"note",
             "the C++ figures of gabortrace compare; the Python report (report.py) keeps this "
             "whole object under the key 'cxx' of the results.json it writes"},
            {"command_line", run.commandLine},
            {"software", std::string("gabortrace ") + GABORTRACE_VERSION},
            {"scene", run.scene},
            {"overlay", run.overlay},
            {"camera", run.camera},
            {"environment", run.environment},
            {"resolution", {run.width, run.height}},
            {"seed", run.seed},
            {"ground_truth_seed", run.groundTruthSeed},
            {"integrator", run.integrator},
            {"max_depth", run.maxDepth},
            {"pixel_filter_sigma", run.pixelFilterSigma},
            {"roughness_transfer", run.roughnessTransfer},
            {"machine", machineJson(run.machine)},
            {"ground_truth", groundTruthJson(groundTruth)},
            {"ground_truth_key", run.groundTruthKey},
            {"psnr_peak", psnrPeak},
            {"valid_mask",
             {{"exr", "valid.exr"}, {"meaning", kNoiseInteriorMeaning}, {"pixels", validPixels}}},
            {"split_note",
             "path integrator: texture_lighting_split holds, per region, the RMSE of the "
             "texture part (a_i - a_g) G / a_g and of the lighting part (the rest) of the "
             "error, a being the albedo layer; the two parts add up to the error"},
            {"regions_note",
             "'all' is the valid mask; small/medium/large are footprint masks within it; 'hits' "
             "is every pixel most ground-truth samples hit (silhouettes included), C++ only"},
            {"masks", maskInfo},
            {"footprint_thresholds_radii", {kFootprintSmallBelow, kFootprintLargeFrom}},
            {"images", imageList}};
}

}  // namespace gabortrace
