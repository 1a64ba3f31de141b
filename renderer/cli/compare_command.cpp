// `gabortrace compare`: the aliasing experiment on a glTF scene. One scene and camera rendered
// as a supersampled unfiltered ground truth (with a seed of its own), unfiltered at each --spp
// and with the analytic texture filter at each --filtered-spp; masks by pixel footprint, the C++
// metrics (RMSE, relative MSE, PSNR, and for the path integrator the error split into texture
// and lighting) and DIR/manifest.json, then the Python report (SSIM, FLIP, heat maps, montage,
// time-to-quality plot, report.html). Every flag is checked before any work, every output is
// staged and moved into place at the end, and the ground truth is reused when DIR holds one
// rendered with the same inputs.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include "aliasing/compare_image.h"
#include "aliasing/compare_results.h"
#include "aliasing/experiment_manifest.h"
#include "aliasing/experiment_masks.h"
#include "aliasing/ground_truth_cache.h"
#include "command_line.h"
#include "commands.h"
#include "farm_runner.h"
#include "interrupt_scope.h"
#include "output/atomic_outputs.h"
#include "output/image_output.h"
#include "output/render_output.h"
#include "output_files.h"
#include "render/film.h"
#include "render/prepared_scene.h"
#include "render/render.h"
#include "report_runner.h"
#include "scene_setup.h"

namespace gabortrace::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxSpp = 1 << 16;
constexpr int kCompareDefaultHeight = 270;

struct CompareOptions {
    std::string scene, overlay, out, camera;
    EnvironmentFlags env;
    std::string sampler = "sobol";
    std::string integrator = "path";
    int gtSpp = 1024;
    std::vector<int> spp{1, 4, 16, 64};
    std::vector<int> filteredSpp{1, 4};
    std::vector<int> res;
    int threads = 0;
    std::uint64_t seed = 0;
    std::optional<std::uint64_t> gtSeed;
    int maxDepth = 8;
    bool noReport = false, quiet = false;
    // Relief filtered without the roughness transfer (docs/relief.md): the filtered images only;
    // the unfiltered ones and the ground truth (reused from the cache) are the same either way.
    bool noRoughnessTransfer = false;
    // The ground truth on a Dask cluster (farm_runner.h), split into tiles x sample chunks.
    std::string farm;
    std::vector<int> farmSplit{4, 4};
};

std::vector<int> checkSppList(const std::string& flag, const std::vector<int>& list) {
    if (list.empty()) fail(flag + ": expects at least one sample count");
    std::set<int> seen;
    for (int s : list) {
        if (s < 1 || s > kMaxSpp) fail(fmt::format("{} {}: must lie in [1, {}]", flag, s, kMaxSpp));
        if (!seen.insert(s).second) fail(fmt::format("{} {}: given twice", flag, s));
    }
    return {seen.begin(), seen.end()};
}

int runCompare(const CompareOptions& o) {
    // --- every flag, before any work ------------------------------------------------------
    if (o.out.empty()) fail("--out: required (the folder for the experiment's files)");
    const fs::path dir(o.out);
    if (fs::exists(dir) && !fs::is_directory(dir))
        fail("--out " + o.out + ": exists and is not a folder");
    if (o.gtSpp < 1 || o.gtSpp > kMaxSpp)
        fail(fmt::format("--gt-spp = {}: must lie in [1, {}]", o.gtSpp, kMaxSpp));
    const std::vector<int> spp = checkSppList("--spp", o.spp);
    const std::vector<int> filteredSpp = checkSppList("--filtered-spp", o.filteredSpp);
    checkResolutionFlag(o.res);
    checkThreadsFlag(o.threads);
    checkMaxDepthFlag(o.maxDepth);
    const SamplerKind sampler = checkSamplerFlag(o.sampler);
    IntegratorKind integrator = IntegratorKind::Path;
    if (o.integrator == "albedo") {
        integrator = IntegratorKind::Albedo;
    } else if (o.integrator != "path") {
        fail("--integrator " + o.integrator +
             ": expected path or albedo (the texture alone, without lighting noise)");
    }
    if (!o.overlay.empty() && !fs::is_regular_file(o.overlay))
        fail("--overlay " + o.overlay + ": no such file");
    if (!o.farm.empty()) checkFarmFlag(o.farm);
    if (o.farmSplit.size() != 2 || o.farmSplit[0] < 1 || o.farmSplit[1] < 1)
        fail("--farm-split: expects TILES CHUNKS, each >= 1");
    const fs::path scenePath = resolveScenePath(o.scene);
    std::string environmentName = "none";
    std::optional<Environment> environment = loadEnvironmentFlags(o.env, environmentName);

    std::optional<tbb::global_control> threadLimit;
    if (o.threads > 0) {
        threadLimit.emplace(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(o.threads));
    }
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
    // The ground truth's own seed: with the images' seed its first samples would be theirs, so
    // their errors would be correlated with its noise and look smaller than they are.
    const std::uint64_t gtSeed = o.gtSeed.value_or(o.seed + 1);
    if (gtSeed == o.seed) fail(fmt::format("--gt-seed {}: must differ from --seed", gtSeed));

    FolderGuard folders;
    folders.probe("--out", dir / "gt.exr");
    const InterruptScope interrupts;
    try {
        const bool report = !o.noReport;
        const int stages = 1 + static_cast<int>(spp.size() + filteredSpp.size()) + 1 + report;
        int stage = 0;
        auto progress = [&](const std::string& what, double seconds) {
            if (!o.quiet)
                fmt::print(stderr, "compare: [{}/{}] {} ... {:.1f} s\n", ++stage, stages, what,
                           seconds);
        };

        // --- the scene --------------------------------------------------------------------
        SceneSetupOptions so{scenePath, o.overlay,         o.camera,
                             o.res,     /*warnings=*/true, kCompareDefaultHeight};
        SceneSetup setup = setUpScene(so, std::move(environment), environmentName);
        const int w = setup.width, h = setup.height;
        const std::string sceneAbs = fs::absolute(scenePath).lexically_normal().string();
        const std::string overlayAbs =
            o.overlay.empty() ? "" : fs::absolute(o.overlay).lexically_normal().string();
        const std::string cameraName =
            !o.camera.empty()
                ? o.camera
                : (setup.camera.name.empty() ? std::string("(default)") : setup.camera.name);
        const nlohmann::json gtKey = groundTruthKey(
            {scenePath, o.overlay, setup.environmentName, cameraName, w, h, o.gtSpp, gtSeed,
             integratorName(integrator), o.maxDepth, std::string(toString(sampler))});
        const std::string key = gtKey.dump();

        std::unique_ptr<PreparedScene> prepared[2];  // [0] unfiltered, [1] filtered
        auto scene = [&](bool filtered) -> const PreparedScene& {
            auto& p = prepared[filtered ? 1 : 0];
            if (!p) {
                MaterialOptions mo;
                mo.textureFilter = filtered ? TextureFilter::Analytic : TextureFilter::None;
                mo.filterSigmaPixels = kPixelFilterSigma;
                mo.roughnessTransfer = !o.noRoughnessTransfer;
                p = std::make_unique<PreparedScene>(setup.scene, setup.environment, setup.camera, w,
                                                    h, EmbreeOptions{}, mo);
            }
            return *p;
        };

        StagingFolder staging(dir, ".compare-staging-");
        auto metadata = [&](const std::string& mode, const RenderSettings& rs,
                            const RenderStats& stats) {
            const std::uint64_t seed = rs.seed;
            Metadata md;
            md.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
            md.set("gabortrace:version", GABORTRACE_VERSION);
            md.set("gabortrace:commandLine", recordedCommandLine());
            md.set("gabortrace:scene", sceneAbs);
            md.set("gabortrace:spp", rs.spp);
            md.set("gabortrace:seed", std::to_string(seed));
            md.set("gabortrace:resolution", fmt::format("{}x{}", w, h));
            md.set("gabortrace:renderTime", stats.seconds);
            md.set("gabortrace:rays", static_cast<long long>(stats.rays));
            md.set("gabortrace:integrator", integratorName(integrator));
            md.set("gabortrace:maxDepth", o.maxDepth);
            md.set("gabortrace:camera", cameraName);
            md.set("gabortrace:environment", setup.environmentName);
            md.set("gabortrace:pixelFilter", describePixelFilter(rs));
            md.set("gabortrace:sampler", std::string(toString(sampler)));
            md.set("gabortrace:textureFilter", mode == "filtered" ? "analytic" : "none");
            md.set("gabortrace:compareMode", mode);
            if (mode == "filtered" && o.noRoughnessTransfer)
                md.set("gabortrace:roughnessTransfer", "off");
            if (!overlayAbs.empty()) md.set("gabortrace:overlay", overlayAbs);
            md.set("gabortrace:invalidSamples", static_cast<long long>(stats.invalidSamples));
            if (mode == "ground_truth") md.set(kGroundTruthKeyAttribute, key);
            return md;
        };
        auto renderOne = [&](const std::string& name, const std::string& mode, int s) {
            RenderSettings rs;
            rs.width = w;
            rs.height = h;
            rs.window = {0, 0, w, h};
            rs.spp = s;
            rs.seed = mode == "ground_truth" ? gtSeed : o.seed;
            rs.maxDepth = o.maxDepth;
            rs.integrator = integrator;
            rs.threads = o.threads;
            rs.sampler = sampler;
            rs.footprint = mode == "filtered" ? FootprintMode::PixelCentre : FootprintMode::Scaled;
            RenderStats stats;
            const Film film = renderImage(scene(mode == "filtered").context(), rs, nullptr,
                                          InterruptScope::flag(), &stats);
            if (stats.cancelled) fail("interrupted; nothing written");
            writeRenderExr(staging / (name + ".exr"), film, false, metadata(mode, rs, stats));
            writePreviewPng(staging / (name + ".png"), film);
            CompareImage im{name, mode, s, stats.seconds};
            keepLayers(im, film.resolve(), Film::channelNames());
            return im;
        };

        // The ground truth as `gabortrace render` renders it with the same settings: unfiltered
        // noise (which makes the footprint `scaled`), the ground truth's seed; merged from the
        // farm's parts into the film renderOne would have made, bit for bit.
        auto renderGroundTruthOnFarm = [&] {
            std::vector<std::string> args = {"--res",
                                             std::to_string(w),
                                             std::to_string(h),
                                             "--spp",
                                             std::to_string(o.gtSpp),
                                             "--seed",
                                             std::to_string(gtSeed),
                                             "--texture-filter",
                                             "none",
                                             "--integrator",
                                             integratorName(integrator),
                                             "--max-depth",
                                             std::to_string(o.maxDepth),
                                             "--sampler",
                                             std::string(toString(sampler))};
            if (!o.camera.empty()) args.insert(args.end(), {"--camera", o.camera});
            if (!o.overlay.empty()) args.insert(args.end(), {"--overlay", o.overlay});
            if (!o.env.file.empty()) args.insert(args.end(), {"--env", o.env.file});
            if (!o.env.constant.empty()) {
                args.push_back("--env-constant");
                for (float c : o.env.constant)
                    args.push_back(fmt::format("{}", c));
            }
            MergedRender merged = renderOnFarm(o.farm, scenePath.string(), args, o.farmSplit[0],
                                               o.farmSplit[1], o.quiet);
            RenderSettings rs;
            rs.width = w;
            rs.height = h;
            rs.spp = o.gtSpp;
            rs.seed = gtSeed;
            rs.footprint = FootprintMode::Scaled;
            RenderStats stats;
            for (const auto& e : merged.metadata.entries) {
                if (e.name == "gabortrace:renderTime") stats.seconds = e.f;
                if (e.name == "gabortrace:rays")
                    stats.rays = static_cast<std::uint64_t>(e.integer());
                if (e.name == "gabortrace:invalidSamples")
                    stats.invalidSamples = static_cast<std::uint64_t>(e.integer());
            }
            writeRenderExr(staging / "gt.exr", merged.film, false,
                           metadata("ground_truth", rs, stats));
            writePreviewPng(staging / "gt.png", merged.film);
            CompareImage im{"gt", "ground_truth", o.gtSpp, stats.seconds};
            keepLayers(im, merged.film.resolve(), Film::channelNames());
            return im;
        };

        // --- the renders ------------------------------------------------------------------
        StoredGroundTruth stored = readStoredGroundTruth(dir, key, w, h);
        std::optional<CompareImage>& gt = stored.image;
        if (gt) {
            progress(fmt::format("ground truth {} spp: reused from {} (rendered in {:.1f} s)",
                                 gt->spp, (dir / "gt.exr").string(), gt->seconds),
                     0.0);
        } else if (!o.farm.empty()) {
            gt = renderGroundTruthOnFarm();
            progress(fmt::format("ground truth {} spp on the farm {} ({} {}x{}, not reused: {})",
                                 o.gtSpp, o.farm, integratorName(integrator), w, h, stored.whyNot),
                     gt->seconds);
        } else {
            gt = renderOne("gt", "ground_truth", o.gtSpp);
            progress(fmt::format("ground truth {} spp ({} {}x{}, not reused: {})", o.gtSpp,
                                 integratorName(integrator), w, h, stored.whyNot),
                     gt->seconds);
        }
        std::vector<CompareImage> images;
        for (int s : spp) {
            images.push_back(renderOne(fmt::format("unfiltered_{}spp", s), "unfiltered", s));
            progress(fmt::format("unfiltered {} spp", s), images.back().seconds);
        }
        for (int s : filteredSpp) {
            images.push_back(renderOne(fmt::format("filtered_{}spp", s), "filtered", s));
            progress(fmt::format("filtered {} spp", s), images.back().seconds);
        }

        // --- masks ------------------------------------------------------------------------
        const auto started = std::chrono::steady_clock::now();
        const PixelMask hits = hitMask(*gt);
        const PixelMask valid = noiseInteriorMask(*gt, w, h);
        if (countPixels(valid) == 0) {
            fail(scenePath.string() +
                 ": the camera sees no noise-textured surface (give the scene Gabor noise, e.g. "
                 "with --overlay)");
        }
        // Footprints from the render with the fewest samples (the layer holds the whole
        // pixel's footprint at any spp).
        std::vector<NamedMask> masks;
        if (const CompareImage* source = footprintSource(images)) {
            masks = footprintMasks(source->radii, valid);
        } else if (!o.quiet) {
            fmt::print(stderr,
                       "gabortrace: warning: the film has no footprint.radii layer; no footprint "
                       "masks\n");
        }
        for (const NamedMask& m : masks) {
            writeMaskExr(staging / ("mask_" + m.name + ".exr"), m.pixels, w, h, m.meaning);
        }
        writeMaskExr(staging / "valid.exr", valid, w, h, kNoiseInteriorMeaning);

        // --- C++ metrics, manifest.json, results.json ---------------------------------------
        const CompareResults results = measureCompare(
            {recordedCommandLine(), sceneAbs, overlayAbs, cameraName, setup.environmentName, w, h,
             o.seed, gtSeed, integratorName(integrator), o.maxDepth, kPixelFilterSigma,
             MachineInfo::current(threads), gtKey, !o.noRoughnessTransfer},
            *gt, images, valid, hits, std::move(masks));
        writeTextAtomic(staging / "results.json", results.toJson().dump(2) + "\n");
        writeTextAtomic(staging / "manifest.json", results.manifest().toJson().dump(2) + "\n");
        staging.commit(dir, "manifest.json");
        progress("masks, C++ metrics, manifest.json, results.json",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());

        if (!o.quiet) {
            fmt::print(stderr, "compare: RMSE against the ground truth ({} spp{}):\n", gt->spp,
                       gt->reused ? ", reused" : "");
            for (const CompareResultImage& e : results.images) {
                std::string line = fmt::format("  {:<20} {:8.2f} s  all {:.5f}", e.image.name,
                                               e.image.seconds, e.regions.front().figures.rmse);
                for (const RegionFigures& r : e.regions) {
                    if (r.region == "all" || r.region == "hits") continue;
                    const double v = r.figures.rmse;
                    line += std::isfinite(v) ? fmt::format("  {} {:.5f}", r.region, v)
                                             : fmt::format("  {} -", r.region);
                }
                fmt::print(stderr, "{}\n", line);
            }
        }
        if (report) {
            const auto t0 = std::chrono::steady_clock::now();
            const ReportOutcome r = runReport(dir, o.quiet);
            const double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (r.status == ReportStatus::Written) {
                progress(fmt::format("report: {}", (dir / "report.html").string()), s);
            } else if (r.status == ReportStatus::PythonMissing) {
                progress("report skipped", s);
                fmt::print(stderr, "gabortrace: warning: {}\n", r.message);
            } else {
                fail(r.message);
            }
        }
        return 0;
    } catch (...) {
        folders.removeMade();
        throw;
    }
}

}  // namespace

Runner registerCompareCommand(CLI::App& app) {
    auto o = std::make_shared<CompareOptions>();
    CLI::App* sub = app.add_subcommand(
        "compare",
        "the aliasing experiment on a glTF scene: an unfiltered supersampled ground truth, "
        "unfiltered renders at each --spp and filtered ones at each --filtered-spp, masks by "
        "noise footprint, RMSE / relative MSE / PSNR (C++), then the report of "
        "experiments/report.py (SSIM, FLIP, heat maps, montage, plot, report.html)");
    sub->add_option("scene", o->scene, "a .gltf or .glb file (default: scenes/default.gltf)");
    sub->add_option("--out", o->out, "output folder")->required();
    sub->add_option("--overlay", o->overlay,
                    "JSON putting Gabor noise on the scene's materials (docs/gltf-extension.md)");
    sub->add_option("--gt-spp", o->gtSpp, "ground-truth samples per pixel (unfiltered)")
        ->capture_default_str();
    sub->add_option("--spp", o->spp, "unfiltered sample counts, comma-separated")
        ->delimiter(',')
        ->capture_default_str();
    sub->add_option("--filtered-spp", o->filteredSpp, "filtered sample counts, comma-separated")
        ->delimiter(',')
        ->capture_default_str();
    sub->add_option(
           "--res", o->res,
           fmt::format("W H (default: {} high at the camera's aspect)", kCompareDefaultHeight))
        ->expected(2)
        ->type_name("W H");
    sub->add_option("--threads", o->threads, "worker threads, 0 = all cores")
        ->capture_default_str();
    sub->add_option("--seed", o->seed, "random seed of the unfiltered and filtered images")
        ->capture_default_str();
    sub->add_option("--gt-seed", o->gtSeed,
                    "random seed of the ground truth (default: --seed + 1; it must differ, so "
                    "that the images' noise is independent of the ground truth's)");
    sub->add_option("--camera", o->camera, "camera index or name (default: the file's first)");
    sub->add_option("--integrator", o->integrator,
                    "path (beauty) | albedo (the texture alone, no lighting noise)")
        ->capture_default_str();
    sub->add_option("--max-depth", o->maxDepth, "maximum bounces")->capture_default_str();
    addEnvironmentOptions(*sub, o->env);
    addSamplerOption(*sub, o->sampler);
    sub->add_option("--farm", o->farm,
                    "render the ground truth on a Dask cluster: tcp://HOST:PORT (a scheduler) or "
                    "local:K (K local worker processes); needs the venv's dask[distributed]");
    sub->add_option("--farm-split", o->farmSplit, "with --farm: tiles and sample chunks")
        ->expected(2)
        ->type_name("TILES CHUNKS")
        ->capture_default_str();
    sub->add_flag("--no-report", o->noReport, "write the renders and C++ metrics only");
    sub->add_flag(
        "--no-roughness-transfer", o->noRoughnessTransfer,
        "filtered images: relief filtered without the roughness transfer (docs/relief.md)");
    sub->add_flag("-q,--quiet", o->quiet, "no progress lines on stderr");
    return [o] { return runCompare(*o); };
}

}  // namespace gabortrace::cli
