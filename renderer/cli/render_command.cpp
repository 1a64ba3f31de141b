// `gabortrace render`: path traces a glTF scene (by default the project's scenes/default.gltf)
// to a multi-layer EXR and a PNG preview. Every flag is checked, the environment read, the
// outputs probed and the scene loaded before any pixel is traced; Ctrl-C stops the render
// between tiles and writes what is done, marked partial. With --part the output is a part file
// (a tile and/or a sample range of a job, output/part_file.h) for `gabortrace merge`.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/core.h>
#include <fmt/format.h>
#include <tbb/global_control.h>

#include "aliasing/content_hash.h"
#include "command_line.h"
#include "commands.h"
#include "geometry/camera.h"
#include "interrupt_scope.h"
#include "output/part_file.h"
#include "output/render_output.h"
#include "output_files.h"
#include "render/prepared_scene.h"
#include "render/progress.h"
#include "render/render.h"
#include "scene/resources.h"
#include "scene_setup.h"

namespace gabortrace::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxSpp = 1 << 20;

struct RenderOptions {
    std::string scene;
    std::string output = "out/render.exr";
    int spp = 64;
    std::vector<int> res;
    int threads = 0;
    std::uint64_t seed = 0;
    std::string camera;
    std::vector<int> crop;
    // A piece of the job for a farm: sample indices FIRST .. FIRST+COUNT-1 (--samples), and,
    // with --part, the pixels of --tile inside the crop; the output is then a part file.
    std::vector<int> samples, tile;
    bool part = false;
    std::string sceneLabel, overlayLabel;
    int maxDepth = 8;
    std::string integrator = "path";
    EnvironmentFlags env;
    std::string overlay;
    std::string textureFilter = "analytic";
    bool noRoughnessTransfer = false;  // relief filtered without the roughness transfer
    std::string sampler = "sobol";
    std::string footprint;  // empty: centre with the analytic filter, scaled without
    bool half = false, quiet = false, noWarnings = false;
    float clampDirect = 0.0f, clampIndirect = 0.0f;
    // The loader's image limits (GltfLoadOptions), as flags.
    int maxImageSide = GltfLoadOptions{}.maxImageSide;
    int maxImageMib = static_cast<int>(GltfLoadOptions{}.maxImageBytes >> 20);
    // The pose and the material variant (GltfLoadOptions).
    std::string animation;
    double time = 0.0;
    std::string variant;
};

constexpr int kMaxImageMib = 1 << 20;  // 1 TiB: beyond it the flag is surely a typo

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

FootprintMode footprintMode(const RenderOptions& o, TextureFilter filter) {
    if (o.footprint.empty())
        return filter == TextureFilter::Analytic ? FootprintMode::PixelCentre
                                                 : FootprintMode::Scaled;
    const std::optional<FootprintMode> mode = parseFootprintMode(o.footprint);
    if (!mode) fail("--texture-footprint " + o.footprint + ": expected centre, scaled or split");
    if (*mode == FootprintMode::PixelCentre && filter != TextureFilter::Analytic)
        fail(
            "--texture-footprint centre: needs --texture-filter analytic (point-sampled noise "
            "stays at each sample's hit)");
    return *mode;
}

void checkCrop(const std::vector<int>& c, int width, int height) {
    if (c[0] < 0 || c[1] < 0 || c[2] > width || c[3] > height || c[0] >= c[2] || c[1] >= c[3]) {
        fail(fmt::format(
            "--crop {} {} {} {}: must satisfy 0 <= X0 < X1 <= {} and 0 <= Y0 < Y1 <= {}", c[0],
            c[1], c[2], c[3], width, height));
    }
}

// The film and its output copies take about this much memory per pixel (the film's doubles,
// two resolved float copies, and the EXR encoded in memory before it is written; 212 bytes
// before the last matched the 14.2 GB measured at 8192 x 8192). A resolution that needs more
// than half the machine is refused up front rather than swapping or failing with bad_alloc
// mid-way, after minutes of work.
// The film's share is Film::bytesPerPixel(): 240 bytes with the exact sums (136 with the
// former doubles, which this formula counted as 92). A part file adds its exact layers twice
// (the values and the encoded EXR).
constexpr double kBytesPerPixel = Film::bytesPerPixel() + 4 * (12 + 3) * 2 + 4 * 16;
const double kPartBytesPerPixel = 4.0 * Film::exactChannelNames().size() * 2;

void checkMemory(const PixelRect& window, int width, int height, bool part) {
    const double need =
        (kBytesPerPixel + (part ? kPartBytesPerPixel : 0.0)) * window.width() * window.height();
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || pageSize <= 0) return;
    const double have = static_cast<double>(pages) * static_cast<double>(pageSize);
    if (need > 0.5 * have) {
        fail(
            fmt::format("--res {} {}: the film and its outputs need about {:.1f} GB, more than "
                        "half of this machine's {:.1f} GB (render a --crop at a time)",
                        width, height, need / 1e9, have / 1e9));
    }
}

int renderAndWrite(const RenderOptions& o, IntegratorKind integrator, const fs::path& scenePath,
                   const fs::path& exrPath, const fs::path& pngPath,
                   std::optional<Environment> environment, std::string environmentName);

// The environment's content: the image file's bytes (--env, or the scene's hint), else the
// description of the constant or default sky.
std::string environmentHash(const RenderOptions& o, const fs::path& scenePath,
                            const std::string& environmentName) {
    if (!o.env.file.empty()) return fileContentHash(o.env.file);
    if (o.env.constant.empty()) {
        if (const std::optional<fs::path> hint = environmentHint(scenePath);
            hint && fs::is_regular_file(*hint))
            return fileContentHash(*hint);
    }
    return fmt::format("{:016x}", fnv1a(environmentName));
}

int runRender(const RenderOptions& o) {
    // --- flags, before any work -----------------------------------------------------------
    if (o.spp < 1 || o.spp > kMaxSpp) {
        fail(fmt::format("--spp = {}: must lie in [1, {}]", o.spp, kMaxSpp));
    }
    checkResolutionFlag(o.res);
    checkThreadsFlag(o.threads);
    checkMaxDepthFlag(o.maxDepth);
    for (const auto& [flag, value] : {std::pair{"--clamp-direct", o.clampDirect},
                                      std::pair{"--clamp-indirect", o.clampIndirect}}) {
        if (!(std::isfinite(value) && value >= 0.0f))
            fail(fmt::format("{} = {}: must be finite and >= 0 (0 = no clamp)", flag, value));
    }
    if (o.maxImageSide < 1 || o.maxImageSide > (1 << 24))
        fail(fmt::format("--max-image-side = {}: must lie in [1, {}]", o.maxImageSide, 1 << 24));
    if (o.maxImageMib < 1 || o.maxImageMib > kMaxImageMib)
        fail(fmt::format("--max-image-mib = {}: must lie in [1, {}]", o.maxImageMib, kMaxImageMib));
    if (!o.crop.empty() && o.crop.size() != 4) fail("--crop: expects four values, X0 Y0 X1 Y1");
    if (!o.samples.empty() && (o.samples.size() != 2 || o.samples[0] < 0 || o.samples[1] < 1 ||
                               static_cast<long long>(o.samples[0]) + o.samples[1] > o.spp)) {
        fail(
            fmt::format("--samples {}: expects FIRST COUNT with 0 <= FIRST, 1 <= COUNT and "
                        "FIRST + COUNT <= --spp ({})",
                        fmt::join(o.samples, " "), o.spp));
    }
    if (!o.tile.empty() && !o.part) fail("--tile: needs --part (a whole render takes --crop)");
    // With --res given the crop can be checked now; otherwise once the camera sets the size.
    if (!o.crop.empty() && !o.res.empty()) checkCrop(o.crop, o.res[0], o.res[1]);
    IntegratorKind integrator;
    try {
        integrator = parseIntegrator(o.integrator);
    } catch (const std::invalid_argument& e) {
        fail(std::string("--integrator: ") + e.what());
    }
    checkSamplerFlag(o.sampler);
    if (parseTextureFilter(o.textureFilter)) footprintMode(o, *parseTextureFilter(o.textureFilter));
    if (!parseTextureFilter(o.textureFilter))
        fail("--texture-filter " + o.textureFilter + ": expected none or analytic");
    if (!o.overlay.empty()) requireRegularFile("--overlay", o.overlay);
    const fs::path exrPath = o.output;
    if (lower(exrPath.extension().string()) != ".exr") {
        fail("-o " + o.output +
             ": the output must be an .exr file (a .png preview is written beside it)");
    }
    // A part is an intermediate for `merge`, which writes the preview of the whole.
    const fs::path pngPath = o.part ? fs::path() : previewPathFor(exrPath);

    const fs::path scenePath = resolveScenePath(o.scene);

    std::optional<tbb::global_control> threadLimit;
    if (o.threads > 0) {
        threadLimit.emplace(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(o.threads));
    }

    // The environment: --env, else the file's hint, else (decided later) the default sky.
    std::string environmentName = "none";
    std::optional<Environment> environment = loadEnvironmentFlags(o.env, environmentName);
    // Probing the outputs creates missing folders; any failure before the images are
    // written removes the ones made here, so a failed run leaves nothing behind.
    FolderGuard folders;
    folders.probe("-o", exrPath);
    if (!o.part) folders.probe("-o (preview)", pngPath);
    try {
        return renderAndWrite(o, integrator, scenePath, exrPath, pngPath, std::move(environment),
                              environmentName);
    } catch (...) {
        folders.removeMade();
        throw;
    }
}

int renderAndWrite(const RenderOptions& o, IntegratorKind integrator, const fs::path& scenePath,
                   const fs::path& exrPath, const fs::path& pngPath,
                   std::optional<Environment> environment, std::string environmentName) {
    // --- the scene ------------------------------------------------------------------------
    SceneSetupOptions setupOptions{scenePath, o.overlay, o.camera, o.res, !o.noWarnings};
    setupOptions.load.maxImageSide = o.maxImageSide;
    setupOptions.load.maxImageBytes = static_cast<std::uint64_t>(o.maxImageMib) << 20;
    setupOptions.load.animation = o.animation;
    setupOptions.load.time = o.time;
    setupOptions.load.variant = o.variant;
    SceneSetup setup = setUpScene(setupOptions, std::move(environment), std::move(environmentName));
    const Scene& scene = setup.scene;
    const int width = setup.width, height = setup.height;
    const Camera& camera = setup.camera;
    environmentName = setup.environmentName;
    // The scene's environment hint is recorded as an absolute path, like the scene, so that
    // the name does not depend on the folder the command ran in; a farm's copy of the scene
    // records it beside the original (--scene-label).
    if (o.env.file.empty() && o.env.constant.empty()) {
        if (const std::optional<fs::path> hint = environmentHint(scenePath);
            hint && environmentName == hint->string()) {
            environmentName = o.sceneLabel.empty()
                                  ? fs::absolute(*hint).lexically_normal().string()
                                  : (fs::path(o.sceneLabel).parent_path() /
                                     hint->lexically_relative(scenePath.parent_path()))
                                        .lexically_normal()
                                        .string();
        }
    }
    PixelRect window{0, 0, width, height};
    if (!o.crop.empty()) {
        checkCrop(o.crop, width, height);
        window = {o.crop[0], o.crop[1], o.crop[2], o.crop[3]};
    }
    // The part's pixels: a rectangle of the job's window (--crop, or the whole image).
    PixelRect tile = window;
    if (!o.tile.empty()) {
        const std::vector<int>& t = o.tile;
        if (t[0] < window.x0 || t[1] < window.y0 || t[2] > window.x1 || t[3] > window.y1 ||
            t[0] >= t[2] || t[1] >= t[3]) {
            fail(
                fmt::format("--tile {}: must be a non-empty rectangle X0 Y0 X1 Y1 inside the "
                            "crop {} {} {} {}",
                            fmt::join(t, " "), window.x0, window.y0, window.x1, window.y1));
        }
        tile = {t[0], t[1], t[2], t[3]};
    }
    checkMemory(tile, width, height, o.part);

    MaterialOptions materialOptions;
    materialOptions.textureFilter = *parseTextureFilter(o.textureFilter);
    materialOptions.roughnessTransfer = !o.noRoughnessTransfer;
    PreparedScene prepared(scene, std::move(setup.environment), camera, width, height,
                           EmbreeOptions{}, materialOptions);
    if (prepared.usesDefaultEnvironment())
        environmentName = "default sky (the scene has no lights)";

    // --- render ---------------------------------------------------------------------------
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.window = tile;
    settings.spp = o.spp;
    if (!o.samples.empty()) {
        settings.firstSample = o.samples[0];
        settings.sampleCount = o.samples[1];
    }
    settings.seed = o.seed;
    settings.maxDepth = o.maxDepth;
    settings.integrator = integrator;
    settings.threads = o.threads;
    settings.sampler = checkSamplerFlag(o.sampler);
    settings.footprint = footprintMode(o, materialOptions.textureFilter);
    settings.clampDirect = o.clampDirect;
    settings.clampIndirect = o.clampIndirect;

    ProgressBar bar(!o.quiet);
    RenderStats stats;
    Film film = [&] {
        InterruptScope interrupts;
        return renderImage(
            prepared.context(), settings, [&bar](const RenderProgress& p) { bar.update(p); },
            InterruptScope::flag(), &stats);
    }();
    bar.finish(stats);

    // --- output ---------------------------------------------------------------------------
    Metadata md;
    md.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
    md.set("gabortrace:version", GABORTRACE_VERSION);
    md.set("gabortrace:commandLine", recordedCommandLine());
    md.set("gabortrace:scene", o.sceneLabel.empty()
                                   ? fs::absolute(scenePath).lexically_normal().string()
                                   : o.sceneLabel);
    // What the job is, by content (so that a copy of the scene on another machine is the same
    // job): merge refuses parts whose hashes differ.
    md.set("gabortrace:sceneHash", sceneContentHash(scenePath));
    md.set("gabortrace:spp", o.spp);
    md.set("gabortrace:samplesCompleted", static_cast<long long>(film.minSampleCount()));
    md.set("gabortrace:seed", std::to_string(o.seed));
    md.set("gabortrace:resolution", fmt::format("{}x{}", width, height));
    md.set("gabortrace:crop",
           fmt::format("{} {} {} {}", window.x0, window.y0, window.x1, window.y1));
    md.set("gabortrace:renderTime", stats.seconds);
    md.set("gabortrace:rays", static_cast<long long>(stats.rays));
    md.set("gabortrace:integrator", integratorName(integrator));
    md.set("gabortrace:maxDepth", o.maxDepth);
    md.set("gabortrace:clampDirect", o.clampDirect);
    md.set("gabortrace:clampIndirect", o.clampIndirect);
    md.set("gabortrace:camera", camera.name.empty() ? std::string("(unnamed)") : camera.name);
    md.set("gabortrace:environment", environmentName);
    md.set("gabortrace:environmentHash", environmentHash(o, scenePath, environmentName));
    md.set("gabortrace:pixelFilter", describePixelFilter(settings));
    md.set("gabortrace:sampler", std::string(toString(settings.sampler)));
    md.set("gabortrace:textureFootprint", std::string(toString(settings.footprint)));
    md.set("gabortrace:layers",
           "R,G,B: beauty (linear Rec.709); A: fraction of samples whose camera ray hit a surface; "
           "albedo: first-hit base colour; N: first-hit shading normal (world); Z: depth of first "
           "hits along the view axis (0 where none); sampleCount: samples in the pixel; uv: "
           "first-hit TEXCOORD_0 (mean over hits, 0 where none); footprint.noise, "
           "footprint.radii: first-hit pixel footprint of the noise textures read (major axis "
           "of sigma_p*J) in noise units and in kernel radii (mean over hits, 0 where no "
           "noise)");
    md.set("gabortrace:textureFilter", o.textureFilter);
    if (o.noRoughnessTransfer) md.set("gabortrace:roughnessTransfer", "off");
    if (!o.overlay.empty()) {
        md.set("gabortrace:overlay", o.overlayLabel.empty()
                                         ? fs::absolute(o.overlay).lexically_normal().string()
                                         : o.overlayLabel);
        md.set("gabortrace:overlayHash", fileContentHash(o.overlay));
    }
    if (!o.animation.empty()) {
        md.set("gabortrace:animation", o.animation);
        md.set("gabortrace:time", o.time);
    }
    if (!o.variant.empty()) md.set("gabortrace:variant", o.variant);
    md.set("gabortrace:invalidSamples", static_cast<long long>(stats.invalidSamples));
    md.set("gabortrace:partial", stats.cancelled ? 1 : 0);
    if (!o.samples.empty())
        md.set(std::string(kSamplesAttribute), fmt::format("{} {}", o.samples[0], o.samples[1]));
    if (o.part) {
        if (o.samples.empty()) md.set(std::string(kSamplesAttribute), fmt::format("0 {}", o.spp));
        md.set(std::string(kPartAttribute), 1);
        md.set(std::string(kTileAttribute),
               fmt::format("{} {} {} {}", tile.x0, tile.y0, tile.x1, tile.y1));
        md.set("gabortrace:renderId", newRenderId());
        md.set(std::string(kExactLayersAttribute),
               "exact.count, exact.invalid, exact.hits: samples drawn, dropped (non-finite or "
               "untraceable) and whose camera ray hit; exact.<layer>.0..5: the pixel's sum of "
               "that layer's sample values on a grid of 2^-64, a 128-bit two's complement "
               "integer in 24-bit words, least significant first (Film, ExactSum)");
        stagePartExr(exrPath, film, o.half, md).commit();
        if (!o.quiet) {
            fmt::print(stderr, "gabortrace: wrote part {}{}\n", exrPath.string(),
                       stats.cancelled ? " (interrupted: partial, merge will refuse it)" : "");
        }
        return stats.cancelled ? InterruptScope::exitStatus() : 0;
    }
    writeRenderPair(exrPath, pngPath, film, o.half, md);
    if (!o.quiet) {
        fmt::print(stderr, "gabortrace: wrote {} and {}{}\n", exrPath.string(), pngPath.string(),
                   stats.cancelled ? " (interrupted: partial render)" : "");
    }
    return stats.cancelled ? InterruptScope::exitStatus() : 0;  // 130 SIGINT, 143 SIGTERM
}

}  // namespace

Runner registerRenderCommand(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* sub = app.add_subcommand(
        "render", "path trace a glTF 2.0 scene to a multi-layer EXR and a PNG preview");
    sub->add_option("scene", o->scene, "a .gltf or .glb file (default: scenes/default.gltf)");
    sub->add_option("-o,--output", o->output, "output .exr (the .png preview goes beside it)")
        ->capture_default_str();
    sub->add_option("--spp", o->spp, fmt::format("samples per pixel, 1..{}", kMaxSpp))
        ->capture_default_str();
    sub->add_option("--res", o->res,
                    fmt::format("W H, 1..{} each (default: {} high at the camera's aspect)",
                                kMaxResolution, kDefaultHeight))
        ->expected(2)
        ->type_name("W H");
    sub->add_option("--threads", o->threads, "worker threads, 0 = all cores")
        ->capture_default_str();
    addSeedOption(*sub, o->seed, "random seed");
    sub->add_option("--camera", o->camera, "camera index or name (default: the file's first)");
    sub->add_option("--crop", o->crop, "render only pixels X0 <= x < X1, Y0 <= y < Y1")
        ->expected(4)
        ->type_name("X0 Y0 X1 Y1");
    sub->add_option("--samples", o->samples,
                    "draw only sample indices FIRST .. FIRST+COUNT-1 of the --spp (a piece of a "
                    "job split over machines)")
        ->expected(2)
        ->type_name("FIRST COUNT");
    sub->add_flag("--part", o->part,
                  "write a part file for `gabortrace merge` (exact sums, no preview)");
    sub->add_option("--tile", o->tile, "with --part: render only these pixels of the crop")
        ->expected(4)
        ->type_name("X0 Y0 X1 Y1");
    sub->add_option("--scene-label", o->sceneLabel,
                    "what gabortrace:scene records instead of the scene's path, and the "
                    "environment hint's path beside it (a farm's copy of the scene)");
    sub->add_option("--overlay-label", o->overlayLabel,
                    "what gabortrace:overlay records instead of the overlay's path");
    sub->add_option("--max-depth", o->maxDepth, "maximum bounces")->capture_default_str();
    sub->add_option("--clamp-direct", o->clampDirect,
                    "largest RGB component of a sample's direct light, 0 = no clamp (biased)")
        ->capture_default_str();
    sub->add_option("--clamp-indirect", o->clampIndirect,
                    "largest RGB component of a sample's indirect light, 0 = no clamp (biased; "
                    "Cycles' default is 10)")
        ->capture_default_str();
    sub->add_option("--integrator", o->integrator, "path | albedo | normal | depth")
        ->capture_default_str();
    addEnvironmentOptions(*sub, o->env);
    addSamplerOption(*sub, o->sampler);
    sub->add_option("--overlay", o->overlay,
                    "JSON putting Gabor noise on the scene's materials (docs/gltf-extension.md)");
    sub->add_option("--texture-filter", o->textureFilter, "noise textures: none | analytic")
        ->capture_default_str();
    sub->add_flag(
        "--no-roughness-transfer", o->noRoughnessTransfer,
        "relief (height noise on normalTexture) filtered without adding the filtered-away "
        "slope variance to the roughness (experiments; docs/relief.md)");
    sub->add_option("--texture-footprint", o->footprint,
                    "how textures share the pixel filter with the jitter (experiments): centre "
                    "(default with analytic) | scaled (default with none) | split");
    sub->add_option("--max-image-side", o->maxImageSide,
                    "refuse a scene image wider or taller than this, in pixels")
        ->capture_default_str();
    sub->add_option("--max-image-mib", o->maxImageMib,
                    "refuse a scene image that decodes to more than this, in MiB")
        ->capture_default_str();
    auto* animation = sub->add_option("--animation", o->animation,
                                      "pose the scene by this animation (name or index); "
                                      "`gabortrace info SCENE` lists them");
    sub->add_option("--time", o->time, "seconds into --animation (clamped to its keys)")
        ->needs(animation)
        ->capture_default_str();
    sub->add_option("--variant", o->variant,
                    "KHR_materials_variants: the variant's materials (default: the file's)");
    sub->add_flag("--half", o->half, "half-float EXR layers (sampleCount stays float)");
    sub->add_flag("-q,--quiet", o->quiet,
                  "no progress bar or summary on stderr (warnings and errors still show)");
    sub->add_flag("--no-warnings", o->noWarnings, "no warnings on stderr (errors still show)");
    return [o] { return runRender(*o); };
}

}  // namespace gabortrace::cli
