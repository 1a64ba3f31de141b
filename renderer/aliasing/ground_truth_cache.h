// The ground truth of `gabortrace compare` is the slowest image of a run. It is stored as
// DIR/gt.exr with the key of its inputs in the header, and a later run whose key is the same
// (scene, overlay and environment by content, camera, size, samples, seed, integrator) reuses it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "aliasing/compare_image.h"

namespace gabortrace {

// The EXR header attribute that holds the key (as groundTruthKey(...).dump()).
inline constexpr const char* kGroundTruthKeyAttribute = "gabortrace:compareGroundTruth";

struct GroundTruthInputs {
    std::filesystem::path scene;    // as given; the key records it absolute
    std::filesystem::path overlay;  // empty: none
    std::string environment;        // the environment's name: a file's path, or e.g. "none"
    std::string camera;
    int width = 0, height = 0;
    int spp = 0;
    std::uint64_t seed = 0;
    std::string integrator;
    int maxDepth = 0;
    std::string sampler;  // --sampler
};

// The key as results.json records it ("ground_truth_key"): absolute paths with content hashes
// (sceneContentHash for the scene, the file's bytes for the overlay and an environment file),
// the render's settings and the software version.
nlohmann::json groundTruthKey(const GroundTruthInputs& inputs);

// What readStoredGroundTruth found: the image, or why there is none to reuse (one phrase for
// the progress line: "none in the folder", "its inputs differ", ...).
struct StoredGroundTruth {
    std::optional<CompareImage> image;
    std::string whyNot;
};

// DIR/gt.exr (with DIR/gt.png beside it) read back when its recorded key is `key` and its size
// width x height; the image is marked reused, with the spp and render time it was made with.
StoredGroundTruth readStoredGroundTruth(const std::filesystem::path& dir, const std::string& key,
                                        int width, int height);

}  // namespace gabortrace
