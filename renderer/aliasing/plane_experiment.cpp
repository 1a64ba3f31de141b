#include "aliasing/plane_experiment.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <utility>

#include "aliasing/crops.h"
#include "aliasing/experiment_manifest.h"
#include "aliasing/experiment_masks.h"
#include "aliasing/experiment_metrics.h"
#include "aliasing/plane_images.h"
#include "gabor/statistics.h"
#include "output/atomic_outputs.h"
#include "output/image_metrics.h"

namespace gabortrace {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::array<const char*, 3> kBandNames = {"near", "middle", "far"};

struct Job {
    std::string name;
    PlaneFilter filter;
    int spp;
};

// The variants, the ground truth first.
std::vector<Job> jobs(int groundTruthSpp) {
    return {{"ground_truth", PlaneFilter::None, groundTruthSpp},
            {"unfiltered_1spp", PlaneFilter::None, 1},
            {"unfiltered_4spp", PlaneFilter::None, 4},
            {"unfiltered_16spp", PlaneFilter::None, 16},
            {"filtered_1spp", PlaneFilter::Analytic, 1}};
}

}  // namespace

PlaneRendered renderPlaneTimed(tbb::task_arena& arena, const PlaneCamera& camera,
                               const gabor::GaborNoise& noise, std::string name, PlaneFilter filter,
                               int spp) {
    PlaneRenderSettings s;
    s.filter = filter;
    s.samplesPerPixel = spp;
    s.sigmaPixels = kPlanePixelFilterSigma;
    s.sampleSeed = noise.params().seed;
    PlaneRendered r{std::move(name), filter, spp, {}, 0.0};
    const auto t0 = std::chrono::steady_clock::now();
    arena.execute([&] { r.image = renderPlane(camera, noise, s); });
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

const char* planeFilterName(PlaneFilter f) {
    return f == PlaneFilter::None ? "none" : "analytic";
}

std::vector<std::string> planeExperimentFiles() {
    std::vector<std::string> files;
    for (const Job& j : jobs(1)) {
        files.push_back(j.name + ".exr");
        files.push_back(j.name + ".png");
        if (j.name != "ground_truth") {
            files.push_back("error_" + j.name + ".exr");
            files.push_back("error_" + j.name + ".png");
        }
    }
    for (const char* mask : {"valid", "mask_near", "mask_middle", "mask_far"})
        files.push_back(std::string(mask) + ".exr");
    files.push_back("results.json");
    files.push_back("manifest.json");
    return files;
}

json runPlaneExperiment(const PlaneCamera& camera, const PlaneExperimentSettings& settings,
                        tbb::task_arena& arena, const fs::path& dir) {
    const gabor::GaborParams& params = settings.params;
    const gabor::GaborNoise noise(params);
    const double sigma = std::sqrt(gabor::analyticVariance(params));
    std::vector<PlaneRendered> images;
    for (const Job& j : jobs(settings.groundTruthSpp)) {
        images.push_back(renderPlaneTimed(arena, camera, noise, j.name, j.filter, j.spp));
    }
    const PlaneRendered& gt = images.front();
    const PlaneView& v = camera.view();
    const std::string viewFlags = planeViewFlags(v);
    auto metadata = [&](const PlaneRendered& r) {
        return planeMetadata({settings.commandLine, viewFlags, settings.noiseParameters,
                              planeFilterName(r.filter), r.spp, kPlanePixelFilterSigma, sigma,
                              r.seconds});
    };

    const PixelMask mask = planeMetricMask(camera, kPlanePixelFilterSigma);
    const std::vector<double> distance = planeDistances(camera, mask);
    const Banding bands = quantileBands(distance, static_cast<int>(kBandNames.size()));

    json results;
    // report.py keeps this file under "cxx" of the results.json it writes (compare-manifest.md).
    results["schema"] = "gabortrace-compare-cxx/1";
    results["command"] = settings.commandLine;
    results["scene"] = {{"plane", viewFlags},
                        {"noise", settings.noiseParameters},
                        {"pixelFilterSigma", kPlanePixelFilterSigma},
                        {"noiseSigma", sigma},
                        {"kernelRadius", noise.radius()},
                        {"horizonRow", camera.horizonRow()},
                        {"threads", settings.threads}};
    results["metricPixels"] = countPixels(mask);
    results["metricNote"] =
        "pixels whose centre is at least 4 sigma_p below the horizon; sky and the horizon's "
        "margin are left out of every metric";
    json bandList = json::array();
    for (std::size_t k = 0; k < kBandNames.size(); ++k) {
        bandList.push_back({{"name", kBandNames[k]},
                            {"minDistance", numberOrNull(bands.edges[k])},
                            {"maxDistance", numberOrNull(bands.edges[k + 1])},
                            {"pixels", std::count(bands.labels.begin(), bands.labels.end(),
                                                  static_cast<int>(k))}});
    }
    results["bands"] = bandList;
    results["distanceUnit"] = "world units from the camera";

    OutputSet outputs;
    json list = json::array();
    const ImageView gtView{v.width, v.heightPixels, 1, gt.image.values};
    const double peak = maxValue(gtView, mask);
    ExperimentManifest manifest{
        .kind = "plane",
        .scene = viewFlags + " " + settings.noiseParameters,
        .camera = "plane",
        .width = v.width,
        .height = v.heightPixels,
        .seed = params.seed,
        .pixelFilterSigma = kPlanePixelFilterSigma,
        .commandLine = settings.commandLine,
        .machine = MachineInfo::current(settings.threads),
        .groundTruth = {gt.name, "", gt.spp, gt.seconds, std::nullopt, std::nullopt},
        .masks = std::vector<std::string>(kBandNames.begin(), kBandNames.end()),
        .crop = belowFirstRowCrop(mask, v.width, v.heightPixels)};
    for (const PlaneRendered& r : images) {
        const std::string filter = planeFilterName(r.filter);
        outputs.write(dir / (r.name + ".exr"), [&] {
            writePlaneExr(dir / (r.name + ".exr"), r.image.values, v.width, v.heightPixels,
                          metadata(r));
        });
        outputs.write(dir / (r.name + ".png"), [&] {
            writePlanePng(dir / (r.name + ".png"), noiseDisplay(r.image, sigma), v.width,
                          v.heightPixels);
        });
        json entry = {{"name", r.name},       {"filter", filter},       {"spp", r.spp},
                      {"seconds", r.seconds}, {"exr", r.name + ".exr"}, {"png", r.name + ".png"}};
        if (&r != &gt) {
            const ImageView view{v.width, v.heightPixels, 1, r.image.values};
            const std::vector<float> err = absoluteDifference(view, gtView);
            outputs.write(dir / ("error_" + r.name + ".exr"), [&] {
                writePlaneExr(dir / ("error_" + r.name + ".exr"), err, v.width, v.heightPixels,
                              metadata(r));
            });
            outputs.write(dir / ("error_" + r.name + ".png"), [&] {
                writePlanePng(dir / ("error_" + r.name + ".png"), errorDisplay(r.image, err, sigma),
                              v.width, v.heightPixels);
            });
            const ErrorFigures all = errorFigures(view, gtView, mask, peak);
            const BandErrors be =
                bandRmse(view, gtView, bands.labels, static_cast<int>(kBandNames.size()));
            json rm = {{"all", numberOrNull(all.rmse)}};
            json rel = {{"all", numberOrNull(all.rmse / sigma)}};
            for (std::size_t k = 0; k < kBandNames.size(); ++k) {
                rm[kBandNames[k]] = numberOrNull(be.rmse[k]);
                rel[kBandNames[k]] = numberOrNull(be.rmse[k] / sigma);
            }
            entry["rmse"] = rm;
            entry["rmseOverSigma"] = rel;
            entry["errorPng"] = "error_" + r.name + ".png";
            manifest.images.push_back({r.name,
                                       r.filter == PlaneFilter::None ? "unfiltered" : "filtered",
                                       r.spp, r.seconds, std::nullopt});
            manifest.cxxMetrics.emplace_back(r.name, all);
        }
        list.push_back(entry);
    }
    results["groundTruth"] = gt.name;
    results["images"] = list;

    // The masks and manifest of docs/compare-manifest.md, so the experiments report
    // (experiments/report.py DIR) can add PSNR, SSIM and FLIP to these figures.
    for (std::size_t k = 0; k < kBandNames.size(); ++k) {
        const PixelMask bandPixels = bandMask(bands.labels, static_cast<int>(k));
        const fs::path path = dir / (std::string("mask_") + kBandNames[k] + ".exr");
        outputs.write(path, [&] { writeMaskExr(path, bandPixels, v.width, v.heightPixels); });
    }
    outputs.write(dir / "valid.exr",
                  [&] { writeMaskExr(dir / "valid.exr", mask, v.width, v.heightPixels); });
    outputs.write(dir / "manifest.json", [&] {
        writeTextAtomic(dir / "manifest.json", manifest.toJson().dump(2) + "\n");
    });
    outputs.write(dir / "results.json",
                  [&] { writeTextAtomic(dir / "results.json", results.dump(2) + "\n"); });
    return results;
}

}  // namespace gabortrace
