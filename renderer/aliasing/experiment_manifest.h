// DIR/manifest.json of `gabortrace compare` and `plane --compare`: what the experiments report
// (experiments/report.py) reads, field by field as docs/compare-manifest.md defines it, and the
// pieces of it that results.json repeats (the machine, the ground truth, each image's files).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "aliasing/crops.h"
#include "aliasing/experiment_metrics.h"

namespace gabortrace {

// The processor's name as /proc/cpuinfo gives it ("unknown" when it cannot be read).
std::string cpuName();

struct MachineInfo {
    std::string cpu;
    int cores = 0;    // what TBB would use by default
    int threads = 0;  // what the run used
    // This machine, for a run on `threads` threads.
    static MachineInfo current(int threads);
};
nlohmann::json machineJson(const MachineInfo& machine);

// One image of the run: its files are <name>.exr and <name>.png.
struct ManifestImage {
    std::string name;
    std::string mode;  // unfiltered or filtered; not written for the ground truth
    int spp = 0;
    double seconds = 0.0;
    std::optional<bool> reused;  // the ground truth of `compare`: kept from an earlier run
    // The ground truth of `compare`: its own seed, so that its noise is independent of the
    // images' (they would otherwise be prefixes of its samples and look better than they are).
    std::optional<std::uint64_t> seed;
};
// {"name", "mode", "spp", "exr", "png", "time_s"}.
nlohmann::json manifestImageJson(const ManifestImage& image);
// {"name", "exr", "png", "spp", "time_s"} and "reused" and "seed" when they are set.
nlohmann::json groundTruthJson(const ManifestImage& groundTruth);

struct ExperimentManifest {
    std::string kind;  // scene or plane
    std::string scene, camera;
    int width = 0, height = 0;
    std::uint64_t seed = 0;
    double pixelFilterSigma = 0.5;
    std::optional<std::string> integrator;  // extra fields of `compare`, which the report
    std::optional<int> maxDepth;            // ignores
    std::string commandLine;
    MachineInfo machine;
    ManifestImage groundTruth;
    std::vector<ManifestImage> images;
    std::vector<std::string> masks;  // region names: files mask_<name>.exr; none: no "masks"
    std::string validMask = "valid.exr";
    std::optional<Crop> crop;
    std::vector<std::pair<std::string, ErrorFigures>> cxxMetrics;  // image name, over `all`

    nlohmann::json toJson() const;
};

}  // namespace gabortrace
