#include "aliasing/compare_results.h"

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
        imageList.push_back(entry);
    }
    return {{"schema", kCompareResultsSchema},
            {"note",
             "the C++ figures of gabortrace compare; the Python report (report.py) keeps this "
             "whole object under the key 'cxx' of the results.json it writes"},
            {"command_line", commandLine},
            {"software", std::string("gabortrace ") + GABORTRACE_VERSION},
            {"scene", scene},
            {"overlay", overlay},
            {"camera", camera},
            {"environment", environment},
            {"resolution", {width, height}},
            {"seed", seed},
            {"integrator", integrator},
            {"max_depth", maxDepth},
            {"pixel_filter_sigma", pixelFilterSigma},
            {"machine", machineJson(machine)},
            {"ground_truth", groundTruthJson(groundTruth)},
            {"ground_truth_key", groundTruthKey},
            {"psnr_peak", psnrPeak},
            {"valid_mask",
             {{"exr", "valid.exr"}, {"meaning", kNoiseInteriorMeaning}, {"pixels", validPixels}}},
            {"regions_note",
             "'all' is the valid mask; small/medium/large are footprint masks within it; 'hits' "
             "is every pixel most ground-truth samples hit (silhouettes included), C++ only"},
            {"masks", maskInfo},
            {"footprint_thresholds_radii", {kFootprintSmallBelow, kFootprintLargeFrom}},
            {"images", imageList}};
}

}  // namespace gabortrace
