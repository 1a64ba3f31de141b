// `gabortrace plane`: Gabor noise on an infinite plane seen by a pinhole camera, unfiltered
// (supersampled from the Gaussian pixel filter) or filtered analytically at 1 sample per pixel;
// with --compare DIR, the aliasing experiment: a supersampled ground truth, unfiltered 1, 4 and
// 16 spp and filtered 1 spp, their error images, and results.json with RMSE per distance band.
// Every input is checked, and every output path probed, before any noise is evaluated.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <nlohmann/json.hpp>

#include "aliasing/plane_camera.h"
#include "aliasing/plane_experiment.h"
#include "aliasing/plane_images.h"
#include "aliasing/plane_render.h"
#include "command_line.h"
#include "commands.h"
#include "gabor/noise.h"
#include "gabor/statistics.h"
#include "noise_options.h"
#include "output/atomic_outputs.h"
#include "output_files.h"
#include "report_runner.h"

namespace gabortrace::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxThreads = 1024;
constexpr int kMaxSpp = 4096;

// The default scene: anisotropic stripes running across the view (F close to the depth axis),
// a low camera looking 8 degrees down. Near the bottom a stripe spans about 15 pixels; toward
// the horizon the footprint grows without bound and unfiltered sampling aliases into moire.
gabor::GaborParams planeNoiseDefaults() {
    gabor::GaborParams p;
    p.type = gabor::NoiseType::Anisotropic;
    p.a = 0.025;  // a narrow band (F0 / a = 2.5): coherent stripes, whose aliasing is moire
    p.w0 = 1.2;   // radians from the x axis: mostly along the depth, so the far band aliases
    return p;
}

struct PlaneOptions {
    NoiseFlags noise;
    PlaneView view;
    std::vector<int> res{PlaneView{}.width, PlaneView{}.heightPixels};
    int threads = 0;
    std::string output = "plane.png";
    std::string filter = "analytic";
    int spp = 1;
    std::string compare;
    int gtSpp = 256;
    bool noPreview = false, quiet = false, noReport = false;
    CLI::Option *noReportOpt = nullptr, *outputOpt = nullptr, *filterOpt = nullptr,
                *sppOpt = nullptr, *gtSppOpt = nullptr, *noPreviewOpt = nullptr;
};

[[noreturn]] void fail(const std::string& message) {
    throw std::runtime_error(message);
}

bool given(const CLI::Option* opt) {
    return opt != nullptr && opt->count() > 0;
}

std::string lowerExtension(const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

int runCompare(const PlaneOptions& o, const gabor::GaborParams& params, const PlaneCamera& camera,
               tbb::task_arena& arena, int threads) {
    const fs::path dir(o.compare);
    if (fs::exists(dir) && !fs::is_directory(dir)) {
        fail(fmt::format("--compare {}: exists and is not a folder", o.compare));
    }
    FolderGuard folders;  // a failed probe removes the folders the earlier ones made
    const std::vector<std::string> files = planeExperimentFiles();
    for (const std::string& name : files) {
        if (!name.ends_with(".json")) folders.probe("--compare", dir / name);
    }
    // The image probes made the folder and checked it is writable; the JSON files go there too.
    for (const std::string& name : files) {
        if (name.ends_with(".json") && fs::is_directory(dir / name)) {
            fail(fmt::format("--compare {}: {} is a folder", o.compare, (dir / name).string()));
        }
    }

    const nlohmann::json results = runPlaneExperiment(
        camera, {params, noiseFlagsString(params), o.gtSpp, threads, recordedCommandLine()}, arena,
        dir);
    const PlaneView& v = camera.view();
    if (!o.quiet) {
        fmt::print(stderr,
                   "gabortrace plane --compare: {}x{}, ground truth {} spp; RMSE / sigma "
                   "against it (all / near / middle / far):\n",
                   v.width, v.heightPixels, o.gtSpp);
        for (const nlohmann::json& e : results["images"]) {
            if (!e.contains("rmseOverSigma")) {
                fmt::print(stderr, "  {:<18} {:8.3f} s\n", e["name"].get<std::string>(),
                           e["seconds"].get<double>());
                continue;
            }
            const auto& rel = e["rmseOverSigma"];
            auto num = [](const nlohmann::json& x) { return x.is_null() ? NAN : x.get<double>(); };
            fmt::print(stderr, "  {:<18} {:8.3f} s   {:.4f} / {:.4f} / {:.4f} / {:.4f}\n",
                       e["name"].get<std::string>(), e["seconds"].get<double>(), num(rel["all"]),
                       num(rel["near"]), num(rel["middle"]), num(rel["far"]));
        }
        fmt::print(stderr, "  -> {}\n", (dir / "results.json").string());
    }
    if (!o.noReport) {
        const ReportOutcome r = runReport(dir, o.quiet);
        if (r.status == ReportStatus::PythonMissing) {
            fmt::print(stderr, "gabortrace: warning: {}\n", r.message);
        } else if (r.status == ReportStatus::Failed) {
            fail(r.message);
        }
    }
    return 0;
}

int runPlane(const PlaneOptions& o) {
    // --- Everything is checked before any noise is evaluated. ---
    const gabor::GaborParams params = noiseParamsFromFlags(o.noise);
    PlaneView view = o.view;
    if (o.res.size() != 2) fail("--res: expects two sizes, W H");
    view.width = o.res[0];
    view.heightPixels = o.res[1];
    if (std::string error = validatePlaneView(view); !error.empty()) fail(error);
    if (o.threads < 0 || o.threads > kMaxThreads) {
        fail(fmt::format("--threads = {}: must lie in [0, {}] (0 = all cores)", o.threads,
                         kMaxThreads));
    }
    const PlaneCamera camera(view);
    const int threads = o.threads == 0 ? tbb::info::default_concurrency() : o.threads;
    tbb::task_arena arena(threads);

    if (!o.compare.empty()) {
        for (const auto& [opt, flag] :
             {std::pair{o.outputOpt, "-o"}, std::pair{o.filterOpt, "--filter"},
              std::pair{o.sppOpt, "--spp"}, std::pair{o.noPreviewOpt, "--no-preview"}}) {
            if (given(opt)) {
                fail(
                    fmt::format("{}: not used with --compare (it renders every variant into "
                                "its folder)",
                                flag));
            }
        }
        if (o.gtSpp < 1 || o.gtSpp > kMaxSpp) {
            fail(fmt::format("--gt-spp = {}: must lie in [1, {}]", o.gtSpp, kMaxSpp));
        }
        return runCompare(o, params, camera, arena, threads);
    }
    if (given(o.gtSppOpt)) fail("--gt-spp: only used with --compare DIR");
    if (given(o.noReportOpt)) fail("--no-report: only used with --compare DIR");
    PlaneFilter filter;
    if (o.filter == "none") {
        filter = PlaneFilter::None;
    } else if (o.filter == "analytic") {
        filter = PlaneFilter::Analytic;
    } else {
        fail(fmt::format("--filter: unknown filter '{}' (none, analytic)", o.filter));
    }
    if (o.spp < 1 || o.spp > kMaxSpp) {
        fail(fmt::format("--spp = {}: must lie in [1, {}]", o.spp, kMaxSpp));
    }
    if (filter == PlaneFilter::Analytic && o.spp != 1) {
        fail(
            fmt::format("--spp = {}: analytic filtering evaluates once per pixel; use --spp 1 "
                        "or --filter none",
                        o.spp));
    }
    const fs::path out(o.output);
    const std::string ext = lowerExtension(out);
    std::optional<fs::path> exr, png;
    if (ext == ".exr") {
        exr = out;
        if (!o.noPreview) png = fs::path(out).replace_extension(".png");
    } else if (ext == ".png") {
        png = out;
        if (o.noPreview) fail("--no-preview: only used with an .exr output (-o " + o.output + ")");
    } else {
        fail(fmt::format("-o {}: unsupported extension '{}' (use .exr or .png)", o.output,
                         out.extension().string()));
    }
    FolderGuard folders;
    if (exr) folders.probe("-o", *exr);
    if (png) folders.probe(exr ? "-o (preview)" : "-o", *png);

    // --- The work. ---
    const gabor::GaborNoise noise(params);
    const double sigma = std::sqrt(gabor::analyticVariance(params));
    const PlaneRendered r = renderPlaneTimed(arena, camera, noise, "plane", filter, o.spp);
    OutputSet outputs;
    if (exr) {
        outputs.write(*exr, [&] {
            writePlaneExr(*exr, r.image.values, view.width, view.heightPixels,
                          planeMetadata({recordedCommandLine(), planeViewFlags(view),
                                         noiseFlagsString(params), o.filter, o.spp,
                                         kPlanePixelFilterSigma, sigma, r.seconds}));
        });
    }
    if (png) {
        outputs.write(*png, [&] {
            writePlanePng(*png, noiseDisplay(r.image, sigma), view.width, view.heightPixels);
        });
    }
    if (!o.quiet) {
        std::string files;
        for (const fs::path& p : outputs.written()) {
            files += (files.empty() ? "" : ", ") + p.string();
        }
        fmt::print(stderr,
                   "gabortrace plane: {}x{}, filter {}, {} spp, {:.3f} s on {} thread{} -> {}\n",
                   view.width, view.heightPixels, o.filter, o.spp, r.seconds, threads,
                   threads == 1 ? "" : "s", files);
    }
    return 0;
}

}  // namespace

Runner registerPlaneCommand(CLI::App& app) {
    auto o = std::make_shared<PlaneOptions>();
    CLI::App* sub = app.add_subcommand(
        "plane",
        "Gabor noise on the infinite plane y = 0 under a pinhole camera, with the pixel-to-plane "
        "map and its Jacobian in closed form: an aliasing test bed.\nUnfiltered images average "
        "--spp samples of the Gaussian pixel filter (sigma 0.5 px); analytic filtering evaluates "
        "the filtered noise once per pixel. Pixels above the horizon show the sky (0 in EXR).\n"
        "--compare DIR writes the ground truth, unfiltered 1/4/16 spp and filtered 1 spp (EXR "
        "and PNG), error images, results.json (RMSE per near/middle/far distance band) and "
        "manifest.json, then runs the experiments report on it (report.html; results.json then "
        "keeps these figures under \"cxx\").");
    addNoiseFlags(*sub, o->noise, planeNoiseDefaults());
    sub->add_option("--height", o->view.height, "camera height above the plane, world units")
        ->capture_default_str();
    sub->add_option("--pitch", o->view.pitchDegrees,
                    "view direction below the horizon, degrees, (0, 90)")
        ->capture_default_str();
    sub->add_option("--fov", o->view.fovDegrees, "horizontal field of view, degrees, (0, 180)")
        ->capture_default_str();
    sub->add_option("--scale", o->view.scale, "noise units per world unit (> 0)")
        ->capture_default_str();
    sub->add_option("--res", o->res, "image size W H, 1..16384 each")
        ->expected(2)
        ->type_name("W H")
        ->capture_default_str();
    sub->add_option("--threads", o->threads, "worker threads, 0 = all cores")
        ->capture_default_str();
    o->outputOpt =
        sub->add_option("-o,--output", o->output, ".exr (raw float, plus a .png preview) or .png")
            ->capture_default_str();
    o->filterOpt = sub->add_option("--filter", o->filter, "none | analytic")->capture_default_str();
    o->sppOpt = sub->add_option("--spp", o->spp,
                                "samples per pixel from the Gaussian pixel filter (--filter "
                                "none), 1..4096")
                    ->capture_default_str();
    sub->add_option("--compare", o->compare,
                    "folder for the aliasing experiment (ground truth, 1/4/16 spp, filtered, "
                    "errors, results.json)");
    o->gtSppOpt = sub->add_option("--gt-spp", o->gtSpp,
                                  "ground-truth samples per pixel with --compare, 1..4096")
                      ->capture_default_str();
    o->noPreviewOpt =
        sub->add_flag("--no-preview", o->noPreview, "with .exr output, write no .png preview");
    o->noReportOpt =
        sub->add_flag("--no-report", o->noReport,
                      "with --compare, skip the Python report (experiments/report.py)");
    sub->add_flag("-q,--quiet", o->quiet, "no summary on stderr");
    return [o] { return runPlane(*o); };
}

}  // namespace gabortrace::cli
