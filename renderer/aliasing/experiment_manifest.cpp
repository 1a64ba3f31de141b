#include "aliasing/experiment_manifest.h"

#include <fstream>

#include <tbb/info.h>

namespace gabortrace {

using nlohmann::json;

std::string cpuName() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon == std::string::npos) continue;
            const auto start = line.find_first_not_of(' ', colon + 1);
            if (start != std::string::npos) return line.substr(start);
        }
    }
    return "unknown";
}

MachineInfo MachineInfo::current(int threads) {
    return {cpuName(), tbb::info::default_concurrency(), threads};
}

json machineJson(const MachineInfo& m) {
    return {{"cpu", m.cpu}, {"cores", m.cores}, {"threads", m.threads}};
}

json manifestImageJson(const ManifestImage& im) {
    return {{"name", im.name},         {"mode", im.mode},         {"spp", im.spp},
            {"exr", im.name + ".exr"}, {"png", im.name + ".png"}, {"time_s", im.seconds}};
}

json groundTruthJson(const ManifestImage& gt) {
    json j = {{"name", gt.name},
              {"exr", gt.name + ".exr"},
              {"png", gt.name + ".png"},
              {"spp", gt.spp},
              {"time_s", gt.seconds}};
    if (gt.reused) j["reused"] = *gt.reused;
    if (gt.seed) j["seed"] = *gt.seed;
    return j;
}

json ExperimentManifest::toJson() const {
    json imageList = json::array();
    for (const ManifestImage& im : images)
        imageList.push_back(manifestImageJson(im));
    json cxx = json::object();
    for (const auto& [name, figures] : cxxMetrics)
        cxx[name] = figuresJson(figures);
    json j = {{"schema", "gabortrace-compare/1"},
              {"kind", kind},
              {"scene", scene},
              {"camera", camera},
              {"resolution", {width, height}},
              {"seed", seed},
              {"pixel_filter_sigma", pixelFilterSigma},
              {"command_line", commandLine},
              {"software", std::string("gabortrace ") + GABORTRACE_VERSION},
              {"machine", machineJson(machine)},
              {"ground_truth", groundTruthJson(groundTruth)},
              {"images", imageList},
              {"valid_mask", validMask},
              {"cxx_metrics", cxx}};
    if (integrator) j["integrator"] = *integrator;
    if (maxDepth) j["max_depth"] = *maxDepth;
    if (!masks.empty()) {
        json maskList = json::array();
        for (const std::string& m : masks)
            maskList.push_back({{"name", m}, {"exr", "mask_" + m + ".exr"}});
        j["masks"] = maskList;
    }
    if (crop) j["crops"] = json::array({cropJson(*crop)});
    return j;
}

}  // namespace gabortrace
