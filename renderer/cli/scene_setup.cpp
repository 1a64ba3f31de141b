#include "scene_setup.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "render/prepared_scene.h"
#include "scene/gltf_loader.h"
#include "scene/overlay.h"
#include "scene/resources.h"

namespace gabortrace::cli {

namespace fs = std::filesystem;

void fail(const std::string& message) {
    throw std::runtime_error(message);
}

void checkResolutionFlag(const std::vector<int>& res) {
    if (res.empty()) return;
    if (res.size() != 2) fail("--res: expects two values, W H");
    for (int v : res) {
        if (v < 1 || v > kMaxResolution) {
            fail(fmt::format("--res {} {}: each must lie in [1, {}]", res[0], res[1],
                             kMaxResolution));
        }
    }
}

void checkThreadsFlag(int threads) {
    if (threads < 0 || threads > kMaxThreads) {
        fail(fmt::format("--threads = {}: must lie in [0, {}] (0 = all cores)", threads,
                         kMaxThreads));
    }
}

void checkMaxDepthFlag(int maxDepth) {
    if (maxDepth < 0 || maxDepth > kMaxDepth) {
        fail(fmt::format("--max-depth = {}: must lie in [0, {}]", maxDepth, kMaxDepth));
    }
}

fs::path resolveScenePath(const std::string& scene) {
    const bool defaultScene = scene.empty();
    const fs::path path = defaultScene ? scenesDirectory() / "default.gltf" : fs::path(scene);
    if (!fs::exists(path)) {
        fail(path.string() + ": no such scene file" +
             (defaultScene ? " (the default scene; set $GABORTRACE_SCENES to the scenes folder)"
                           : ""));
    }
    if (!fs::is_regular_file(path)) fail(path.string() + ": not a regular file");
    return path;
}

void requireRegularFile(const std::string& flag, const fs::path& path) {
    std::error_code ec;
    const auto status = fs::status(path, ec);
    if (ec || !fs::exists(status)) fail(flag + " " + path.string() + ": no such file");
    // A folder or a device (/dev/zero, which never ends) is not something to read whole.
    if (!fs::is_regular_file(status)) fail(flag + " " + path.string() + ": not a regular file");
}

void addEnvironmentOptions(CLI::App& sub, EnvironmentFlags& flags) {
    sub.add_option("--env", flags.file, "lat-long environment image (.exr, .hdr)");
    sub.add_option("--env-constant", flags.constant,
                   "a constant environment of linear radiance R G B instead (e.g. 1 1 1)")
        ->expected(3)
        ->type_name("R G B");
}

std::optional<Environment> loadEnvironmentFlags(const EnvironmentFlags& flags, std::string& name) {
    if (!flags.constant.empty()) {
        if (!flags.file.empty()) fail("--env-constant: give either --env or --env-constant");
        const std::vector<float>& c = flags.constant;
        for (float v : c) {
            if (!std::isfinite(v) || v < 0.0f || v > 1e6f) {
                fail(
                    fmt::format("--env-constant {} {} {}: each value must be finite and lie in "
                                "[0, 1e6]",
                                c[0], c[1], c[2]));
            }
        }
        name = fmt::format("constant {} {} {}", c[0], c[1], c[2]);
        return Environment::uniform({c[0], c[1], c[2]});
    }
    if (flags.file.empty()) return std::nullopt;
    requireRegularFile("--env", flags.file);
    try {
        std::optional<Environment> e = Environment::fromFile(flags.file);
        name = flags.file;
        return e;
    } catch (const std::exception& e) {
        fail(std::string("--env: ") + e.what());
    }
}

void addSamplerOption(CLI::App& sub, std::string& sampler) {
    sub.add_option("--sampler", sampler,
                   "sobol (Owen-scrambled Sobol', stratified) | independent (hashed)")
        ->capture_default_str();
}

SamplerKind checkSamplerFlag(const std::string& sampler) {
    const std::optional<SamplerKind> kind = parseSamplerKind(sampler);
    if (!kind) fail("--sampler " + sampler + ": expected sobol or independent");
    return *kind;
}

// Anything unreadable here is ignored: the loader has already vetted the file.
std::optional<fs::path> environmentHint(const fs::path& scene) {
    std::ifstream f(scene, std::ios::binary);
    if (!f) return std::nullopt;
    std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (text.size() >= 20 && text.compare(0, 4, "glTF") == 0) {
        // .glb: the JSON chunk follows the 12-byte header and its own 8-byte header.
        std::uint32_t length = 0;
        std::copy_n(text.data() + 12, 4, reinterpret_cast<char*>(&length));
        if (text.compare(16, 4, "JSON") != 0 || length > text.size() - 20) return std::nullopt;
        text = text.substr(20, length);
    }
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) return std::nullopt;
    const auto extras = j.find("extras");
    if (extras == j.end() || !extras->is_object()) return std::nullopt;
    const auto ours = extras->find("gabortrace");
    if (ours == extras->end() || !ours->is_object()) return std::nullopt;
    const auto env = ours->find("environment");
    if (env == ours->end() || !env->is_string()) return std::nullopt;
    return scene.parent_path() / env->get<std::string>();
}

SceneSetup setUpScene(const SceneSetupOptions& o, std::optional<Environment> environment,
                      std::string environmentName) {
    std::optional<NoiseOverlay> overlay;
    if (!o.overlay.empty()) overlay = NoiseOverlay::load(o.overlay);
    SceneSetup s;
    s.scene = loadGltf(o.scenePath, o.load);
    if (overlay) overlay->apply(s.scene);

    if (!environment) {
        if (const auto hint = environmentHint(o.scenePath)) {
            try {
                environment = Environment::fromFile(*hint);
            } catch (const std::exception& e) {
                fail(o.scenePath.string() + ": extras.gabortrace.environment: " + e.what());
            }
            environmentName = hint->string();
        }
    }
    // Scenes lit only by what glows (DamagedHelmet, WaterBottle, ...) get no default sky, by
    // the rule that a scene with lights of its own is lit by them: say so, or the render is
    // black without a word.
    if (!environment && !sceneHasPunctualLights(s.scene) && sceneHasEmissiveSurfaces(s.scene))
        s.scene.warnings.push_back(
            o.scenePath.string() +
            ": the scene's only lights are emissive surfaces and it names no environment, so "
            "it gets no default sky and renders dark but for what glows; add one with --env "
            "FILE.hdr (or extras.gabortrace.environment in the file)");
    if (s.scene.instances.empty())
        s.scene.warnings.push_back(o.scenePath.string() +
                                   ": the scene has no geometry; the image shows only the "
                                   "environment");
    if (o.warnings) {
        for (const std::string& w : s.scene.warnings)
            fmt::print(stderr, "gabortrace: warning: {}\n", w);
    }
    s.environment = std::move(environment);
    s.environmentName = std::move(environmentName);

    std::optional<Camera> fileCamera;
    if (!o.camera.empty() || !s.scene.cameras.empty())
        fileCamera = selectCamera(s.scene, o.camera, 1.0f);
    if (!o.res.empty()) {
        s.width = o.res[0];
        s.height = o.res[1];
    } else {
        const float aspect =
            fileCamera && fileCamera->aspectRatio > 0.0f ? fileCamera->aspectRatio : 16.0f / 9.0f;
        s.height = o.defaultHeight;
        s.width =
            std::clamp(static_cast<int>(std::lround(o.defaultHeight * aspect)), 1, kMaxResolution);
    }
    s.camera = fileCamera ? *fileCamera
                          : defaultCamera(s.scene.worldBounds, static_cast<float>(s.width) /
                                                                   static_cast<float>(s.height));
    return s;
}

}  // namespace gabortrace::cli
