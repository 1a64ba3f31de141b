// The scene set-up shared by `gabortrace render` and `gabortrace compare`: flag checks for the
// resolution and threads, the scene path (default scene included), the overlay, the
// environment (--env or the file's hint), the camera and the image size.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "geometry/camera.h"
#include "render/environment.h"
#include "sampling/sampler.h"
#include "scene/gltf_loader.h"
#include "scene/scene.h"

namespace gabortrace::cli {

inline constexpr int kMaxResolution = 16384;
inline constexpr int kMaxThreads = 1024;
inline constexpr int kMaxDepth = 1024;
inline constexpr int kDefaultHeight = 540;

[[noreturn]] void fail(const std::string& message);

// Flag checks that need no file: throw one line naming the flag.
void checkResolutionFlag(const std::vector<int>& res);  // empty = the camera's default
void checkThreadsFlag(int threads);
void checkMaxDepthFlag(int maxDepth);

// The scene file: `scene`, or scenes/default.gltf when empty. Throws when it does not exist.
std::filesystem::path resolveScenePath(const std::string& scene);

// Throws "<flag> <path>: no such file" or "...: not a regular file" (a folder, a device).
void requireRegularFile(const std::string& flag, const std::filesystem::path& path);

// The environment flags of render and compare: a lat-long image, or a constant radiance.
struct EnvironmentFlags {
    std::string file;             // --env FILE
    std::vector<float> constant;  // --env-constant R G B
};
void addEnvironmentOptions(CLI::App& sub, EnvironmentFlags& flags);
// The environment they name, read now (before the slow part), or none; `name` receives what
// the EXR header records. Throws one line naming the flag when a value is unusable.
std::optional<Environment> loadEnvironmentFlags(const EnvironmentFlags& flags, std::string& name);

// --sampler sobol|independent (render and compare).
void addSamplerOption(CLI::App& sub, std::string& sampler);
SamplerKind checkSamplerFlag(const std::string& sampler);

// The lat-long image a file names in its top-level extras
// ({"extras": {"gabortrace": {"environment": "sky.hdr"}}}), relative to the file.
std::optional<std::filesystem::path> environmentHint(const std::filesystem::path& scene);

struct SceneSetupOptions {
    std::filesystem::path scenePath;
    std::string overlay;   // empty = none
    std::string camera;    // index or name; empty = the file's first, else the default camera
    std::vector<int> res;  // W H, or empty for defaultHeight at the camera's aspect
    bool warnings = true;  // the loader's and the set-up's warnings go to stderr
    int defaultHeight = kDefaultHeight;
    GltfLoadOptions load;  // the loader's image limits
};

// A loaded scene with everything a PreparedScene needs besides the material options.
struct SceneSetup {
    Scene scene;
    std::optional<Environment> environment;  // none = PreparedScene decides (default sky)
    std::string environmentName = "none";
    Camera camera;
    int width = 0, height = 0;
};

// Loads the overlay (first: it is quick to reject), the scene, applies the overlay, reads the
// environment hint unless `environment` is given, chooses the camera and the resolution.
SceneSetup setUpScene(const SceneSetupOptions& o, std::optional<Environment> environment,
                      std::string environmentName);

}  // namespace gabortrace::cli
