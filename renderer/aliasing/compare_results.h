// DIR/results.json as `gabortrace compare` writes it (schema gabortrace-compare-cxx/1): each
// image's RMSE, relative MSE and PSNR per region, the masks with their meaning and size, the
// ground truth's key and the run's settings. The Python report keeps it under "cxx".
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "aliasing/compare_image.h"
#include "aliasing/error_split.h"
#include "aliasing/experiment_manifest.h"
#include "aliasing/experiment_masks.h"
#include "aliasing/experiment_metrics.h"

namespace gabortrace {

inline constexpr const char* kCompareResultsSchema = "gabortrace-compare-cxx/1";

struct RegionFigures {
    std::string region;  // all (the valid mask), a footprint mask's name, or hits
    ErrorFigures figures;
};

// `image` against the ground truth (both w x h RGB) over the valid mask ("all"), each mask in
// `masks`, then every hit pixel ("hits"); PSNR against `peak`.
std::vector<RegionFigures> compareRegionFigures(const CompareImage& image,
                                                const CompareImage& groundTruth, int width,
                                                int height, std::span<const std::uint8_t> valid,
                                                std::span<const NamedMask> masks,
                                                std::span<const std::uint8_t> hits, double peak);

struct RegionSplit {
    std::string region;
    ErrorSplit split;
};

struct CompareResultImage {
    ManifestImage image;
    std::vector<RegionFigures> regions;  // the first is "all"
    // Path-traced runs: each region's error split into texture and lighting (error_split.h).
    std::vector<RegionSplit> splits;
};

// What a run of `compare` is: the fields manifest.json and results.json both record.
struct CompareRun {
    std::string commandLine;
    std::string scene, overlay;  // absolute; overlay empty when none
    std::string camera, environment;
    int width = 0, height = 0;
    std::uint64_t seed = 0;
    std::uint64_t groundTruthSeed = 0;
    std::string integrator;
    int maxDepth = 0;
    double pixelFilterSigma = 0.5;
    MachineInfo machine;
    nlohmann::json groundTruthKey;  // groundTruthKey(...)
    // The filtered images' relief roughness transfer (false with --no-roughness-transfer).
    bool roughnessTransfer = true;
};

struct CompareResults {
    CompareRun run;
    ManifestImage groundTruth;
    double psnrPeak = 1.0;
    std::size_t validPixels = 0;  // valid.exr, meaning kNoiseInteriorMeaning
    std::vector<NamedMask> masks;
    std::vector<CompareResultImage> images;

    nlohmann::json toJson() const;
    // The run's manifest.json: the images with their figures over "all", the masks, and a crop
    // where the last mask (large footprints) is densest.
    ExperimentManifest manifest() const;
};

// Every image against the ground truth over the valid mask, each of `masks` and every hit
// pixel, with PSNR against the ground truth's brightest valid value (1 when none is above 0);
// for the path integrator, with albedo layers in both, the texture/lighting split of each.
CompareResults measureCompare(CompareRun run, const CompareImage& groundTruth,
                              std::span<const CompareImage> images,
                              std::span<const std::uint8_t> valid,
                              std::span<const std::uint8_t> hits, std::vector<NamedMask> masks);

}  // namespace gabortrace
