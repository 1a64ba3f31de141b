// `gabortrace plane`: Gabor noise on an infinite plane seen by a pinhole camera, unfiltered
// (supersampled from the Gaussian pixel filter) or filtered analytically at 1 sample per pixel;
// with --compare DIR, the aliasing experiment: a supersampled ground truth, unfiltered 1, 4 and
// 16 spp and filtered 1 spp, their error images, and results.json with RMSE per distance band.
// Every input is checked, and every output path probed, before any noise is evaluated.
#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "command_line.h"
#include "commands.h"
#include "gabor/noise.h"
#include "gabor/statistics.h"
#include "output/image_metrics.h"
#include "output/image_output.h"
#include "output/noise_image.h"
#include "aliasing/plane_camera.h"
#include "aliasing/plane_render.h"
#include "noise_options.h"
#include "output_files.h"
#include "report_runner.h"

namespace gabortrace::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxThreads = 1024;
constexpr int kMaxSpp = 4096;
constexpr double kSigmaPixels = 0.5;  // the Gaussian pixel filter (DESIGN §4)
constexpr std::array<const char*, 3> kBandNames = {"near", "middle", "far"};
// Display colour of pixels above the horizon (sRGB-encoded), so the sky never reads as noise.
constexpr float kSky[3] = {0.62f, 0.74f, 0.88f};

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

std::string viewFlags(const PlaneView& v) {
    return fmt::format("--height {} --pitch {} --fov {} --scale {} --res {} {}", v.height,
                       v.pitchDegrees, v.fovDegrees, v.scale, v.width, v.heightPixels);
}

Metadata planeMetadata(const gabor::GaborParams& p, const PlaneView& v, const std::string& filter,
                       int spp, double sigma, double seconds) {
    Metadata m;
    m.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
    m.set("gabortrace:commandLine", recordedCommandLine());
    m.set("gabortrace:plane", viewFlags(v));
    m.set("gabor:parameters", noiseFlagsString(p));
    m.set("gabortrace:filter", filter);
    m.set("gabortrace:spp", spp);
    m.set("gabortrace:pixelFilterSigma", kSigmaPixels);
    m.set("gabor:analyticVariance", sigma * sigma);
    m.set("gabortrace:renderSeconds", seconds);
    m.set("gabortrace:sky", std::string("pixels above the horizon hold 0"));
    return m;
}

// Grey display values where the plane is, the sky colour elsewhere: 3 channels.
std::vector<float> displayPixels(const PlaneImage& img, const std::vector<float>& grey) {
    std::vector<float> rgb(grey.size() * 3);
    for (std::size_t p = 0; p < grey.size(); ++p) {
        for (int c = 0; c < 3; ++c)
            rgb[3 * p + c] = img.sky[p] ? kSky[c] : grey[p];
    }
    return rgb;
}

std::vector<float> noiseDisplay(const PlaneImage& img, double sigma) {
    std::vector<float> grey(img.values.size());
    for (std::size_t p = 0; p < grey.size(); ++p)
        grey[p] = displayValue(img.values[p], sigma);
    return displayPixels(img, grey);
}

// |error| / sigma, black (0) to white (1 sigma or more).
std::vector<float> errorDisplay(const PlaneImage& img, const std::vector<float>& absError,
                                double sigma) {
    std::vector<float> grey(absError.size());
    for (std::size_t p = 0; p < grey.size(); ++p) {
        grey[p] = static_cast<float>(std::clamp(absError[p] / sigma, 0.0, 1.0));
    }
    return displayPixels(img, grey);
}

void writeFloatImage(const fs::path& path, const std::vector<float>& values, int w, int h,
                     Metadata metadata) {
    ImageSpecOut spec;
    spec.width = w;
    spec.height = h;
    spec.channels = {"Y"};
    spec.type = PixelType::Float;
    spec.metadata = std::move(metadata);
    writeImageAtomic(path, spec, values);
}

void writeDisplayImage(const fs::path& path, const std::vector<float>& rgb, int w, int h) {
    ImageSpecOut spec;
    spec.width = w;
    spec.height = h;
    spec.channels = {"R", "G", "B"};
    spec.type = PixelType::UInt8;
    spec.metadata.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
    writeImageAtomic(path, spec, rgb);
}

// A 0/1 mask as a single-channel EXR (the report counts a pixel where it is > 0.5).
void writeMask(const fs::path& path, const std::vector<std::uint8_t>& mask, int w, int h) {
    std::vector<float> values(mask.size());
    for (std::size_t p = 0; p < mask.size(); ++p)
        values[p] = mask[p] ? 1.0f : 0.0f;
    Metadata m;
    m.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
    writeFloatImage(path, values, w, h, std::move(m));
}

struct Rendered {
    std::string name;
    PlaneFilter filter;
    int spp;
    PlaneImage image;
    double seconds = 0.0;
};

Rendered render(tbb::task_arena& arena, const PlaneCamera& camera, const gabor::GaborNoise& noise,
                std::string name, PlaneFilter filter, int spp) {
    PlaneRenderSettings s;
    s.filter = filter;
    s.samplesPerPixel = spp;
    s.sigmaPixels = kSigmaPixels;
    s.sampleSeed = noise.params().seed;
    Rendered r{std::move(name), filter, spp, {}, 0.0};
    const auto t0 = std::chrono::steady_clock::now();
    arena.execute([&] { r.image = renderPlane(camera, noise, s); });
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

const char* filterName(PlaneFilter f) {
    return f == PlaneFilter::None ? "none" : "analytic";
}

nlohmann::json finiteOrNull(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nullptr;
}

int runCompare(const PlaneOptions& o, const gabor::GaborParams& params, const PlaneCamera& camera,
               tbb::task_arena& arena, int threads) {
    const fs::path dir(o.compare);
    if (fs::exists(dir) && !fs::is_directory(dir)) {
        fail(fmt::format("--compare {}: exists and is not a folder", o.compare));
    }
    struct Job {
        std::string name;
        PlaneFilter filter;
        int spp;
    };
    const std::vector<Job> jobs = {{"ground_truth", PlaneFilter::None, o.gtSpp},
                                   {"unfiltered_1spp", PlaneFilter::None, 1},
                                   {"unfiltered_4spp", PlaneFilter::None, 4},
                                   {"unfiltered_16spp", PlaneFilter::None, 16},
                                   {"filtered_1spp", PlaneFilter::Analytic, 1}};
    FolderGuard folders;  // a failed probe removes the folders the earlier ones made
    for (const Job& j : jobs) {
        folders.probe("--compare", dir / (j.name + ".exr"));
        folders.probe("--compare", dir / (j.name + ".png"));
        if (j.name != "ground_truth") {
            folders.probe("--compare", dir / ("error_" + j.name + ".exr"));
            folders.probe("--compare", dir / ("error_" + j.name + ".png"));
        }
    }
    for (const char* mask : {"valid", "mask_near", "mask_middle", "mask_far"}) {
        folders.probe("--compare", dir / (std::string(mask) + ".exr"));
    }
    // The image probes made the folder and checked it is writable; the JSON files go there too.
    for (const char* name : {"results.json", "manifest.json"}) {
        if (fs::is_directory(dir / name)) {
            fail(fmt::format("--compare {}: {} is a folder", o.compare, (dir / name).string()));
        }
    }

    const gabor::GaborNoise noise(params);
    const double sigma = std::sqrt(gabor::analyticVariance(params));
    std::vector<Rendered> images;
    for (const Job& j : jobs) {
        images.push_back(render(arena, camera, noise, j.name, j.filter, j.spp));
    }
    const Rendered& gt = images.front();
    const PlaneView& v = camera.view();

    const std::vector<std::uint8_t> mask = planeMetricMask(camera, kSigmaPixels);
    const std::vector<double> distance = planeDistances(camera, mask);
    const Banding bands = quantileBands(distance, static_cast<int>(kBandNames.size()));

    nlohmann::json results;
    // report.py keeps this file under "cxx" of the results.json it writes (compare-manifest.md).
    results["schema"] = "gabortrace-compare-cxx/1";
    results["command"] = recordedCommandLine();
    results["scene"] = {{"plane", viewFlags(v)},
                        {"noise", noiseFlagsString(params)},
                        {"pixelFilterSigma", kSigmaPixels},
                        {"noiseSigma", sigma},
                        {"kernelRadius", noise.radius()},
                        {"horizonRow", camera.horizonRow()},
                        {"threads", threads}};
    const auto metricPixels = static_cast<std::size_t>(std::count(mask.begin(), mask.end(), 1));
    results["metricPixels"] = metricPixels;
    results["metricNote"] =
        "pixels whose centre is at least 4 sigma_p below the horizon; sky and the horizon's "
        "margin are left out of every metric";
    nlohmann::json bandList = nlohmann::json::array();
    for (std::size_t k = 0; k < kBandNames.size(); ++k) {
        bandList.push_back({{"name", kBandNames[k]},
                            {"minDistance", finiteOrNull(bands.edges[k])},
                            {"maxDistance", finiteOrNull(bands.edges[k + 1])},
                            {"pixels", std::count(bands.labels.begin(), bands.labels.end(),
                                                  static_cast<int>(k))}});
    }
    results["bands"] = bandList;
    results["distanceUnit"] = "world units from the camera";

    OutputSet outputs;
    nlohmann::json list = nlohmann::json::array();
    const ImageView gtView{v.width, v.heightPixels, 1, gt.image.values};
    for (const Rendered& r : images) {
        const std::string filter = filterName(r.filter);
        outputs.write(dir / (r.name + ".exr"), [&] {
            writeFloatImage(dir / (r.name + ".exr"), r.image.values, v.width, v.heightPixels,
                            planeMetadata(params, v, filter, r.spp, sigma, r.seconds));
        });
        outputs.write(dir / (r.name + ".png"), [&] {
            writeDisplayImage(dir / (r.name + ".png"), noiseDisplay(r.image, sigma), v.width,
                              v.heightPixels);
        });
        nlohmann::json entry = {{"name", r.name},         {"filter", filter},
                                {"spp", r.spp},           {"seconds", r.seconds},
                                {"exr", r.name + ".exr"}, {"png", r.name + ".png"}};
        if (&r != &gt) {
            const ImageView view{v.width, v.heightPixels, 1, r.image.values};
            const std::vector<float> err = absoluteDifference(view, gtView);
            outputs.write(dir / ("error_" + r.name + ".exr"), [&] {
                writeFloatImage(dir / ("error_" + r.name + ".exr"), err, v.width, v.heightPixels,
                                planeMetadata(params, v, filter, r.spp, sigma, r.seconds));
            });
            outputs.write(dir / ("error_" + r.name + ".png"), [&] {
                writeDisplayImage(dir / ("error_" + r.name + ".png"),
                                  errorDisplay(r.image, err, sigma), v.width, v.heightPixels);
            });
            const double all = rmse(view, gtView, mask);
            const BandErrors be =
                bandRmse(view, gtView, bands.labels, static_cast<int>(kBandNames.size()));
            nlohmann::json rm = {{"all", finiteOrNull(all)}};
            nlohmann::json rel = {{"all", finiteOrNull(all / sigma)}};
            for (std::size_t k = 0; k < kBandNames.size(); ++k) {
                rm[kBandNames[k]] = finiteOrNull(be.rmse[k]);
                rel[kBandNames[k]] = finiteOrNull(be.rmse[k] / sigma);
            }
            entry["rmse"] = rm;
            entry["rmseOverSigma"] = rel;
            entry["errorPng"] = "error_" + r.name + ".png";
        }
        list.push_back(entry);
    }
    results["groundTruth"] = gt.name;
    results["images"] = list;

    // The masks and manifest of docs/compare-manifest.md, so the experiments report
    // (experiments/report.py DIR) can add PSNR, SSIM and FLIP to these figures.
    std::vector<std::uint8_t> bandMask(mask.size());
    for (std::size_t k = 0; k < kBandNames.size(); ++k) {
        for (std::size_t p = 0; p < mask.size(); ++p) {
            bandMask[p] = bands.labels[p] == static_cast<int>(k) ? 1 : 0;
        }
        const fs::path path = dir / (std::string("mask_") + kBandNames[k] + ".exr");
        outputs.write(path, [&] { writeMask(path, bandMask, v.width, v.heightPixels); });
    }
    outputs.write(dir / "valid.exr",
                  [&] { writeMask(dir / "valid.exr", mask, v.width, v.heightPixels); });
    const double peak = maxValue(gtView, mask);
    nlohmann::json manifestImages = nlohmann::json::array();
    nlohmann::json cxx = nlohmann::json::object();
    for (const Rendered& r : images) {
        if (&r == &gt) continue;
        const ImageView view{v.width, v.heightPixels, 1, r.image.values};
        const char* mode = r.filter == PlaneFilter::None ? "unfiltered" : "filtered";
        manifestImages.push_back({{"name", r.name},
                                  {"mode", mode},
                                  {"spp", r.spp},
                                  {"exr", r.name + ".exr"},
                                  {"png", r.name + ".png"},
                                  {"time_s", r.seconds}});
        const double e = rmse(view, gtView, mask);
        cxx[r.name] = {{"rmse", finiteOrNull(e)},
                       {"rel_mse", finiteOrNull(relativeMse(view, gtView, mask))},
                       {"psnr", finiteOrNull(psnr(e * e, peak))}};
    }
    // A zoom on the far band for the report's montage: the rows just below the horizon margin.
    int firstRow = 0;
    while (firstRow < v.heightPixels && !mask[static_cast<std::size_t>(firstRow) * v.width]) {
        ++firstRow;
    }
    const int cropH = std::max(1, std::min((v.heightPixels - firstRow) / 4, v.heightPixels / 6));
    nlohmann::json manifest = {
        {"schema", "gabortrace-compare/1"},
        {"kind", "plane"},
        {"scene", viewFlags(v) + " " + noiseFlagsString(params)},
        {"camera", "plane"},
        {"resolution", {v.width, v.heightPixels}},
        {"seed", params.seed},
        {"pixel_filter_sigma", kSigmaPixels},
        {"command_line", recordedCommandLine()},
        {"software", std::string("gabortrace ") + GABORTRACE_VERSION},
        {"machine",
         {{"cpu", cpuName()}, {"cores", tbb::info::default_concurrency()}, {"threads", threads}}},
        {"ground_truth",
         {{"name", gt.name},
          {"exr", gt.name + ".exr"},
          {"png", gt.name + ".png"},
          {"spp", gt.spp},
          {"time_s", gt.seconds}}},
        {"images", manifestImages},
        {"masks",
         {{{"name", "near"}, {"exr", "mask_near.exr"}},
          {{"name", "middle"}, {"exr", "mask_middle.exr"}},
          {{"name", "far"}, {"exr", "mask_far.exr"}}}},
        {"valid_mask", "valid.exr"},
        {"cxx_metrics", cxx}};
    if (firstRow < v.heightPixels) {
        manifest["crops"] = {{{"name", "far field"},
                              {"x", v.width / 4},
                              {"y", firstRow},
                              {"w", std::max(1, v.width / 2)},
                              {"h", cropH}}};
    }
    outputs.write(dir / "manifest.json",
                  [&] { writeTextAtomic(dir / "manifest.json", manifest.dump(2) + "\n"); });
    outputs.write(dir / "results.json",
                  [&] { writeTextAtomic(dir / "results.json", results.dump(2) + "\n"); });

    if (!o.quiet) {
        fmt::print(stderr,
                   "gabortrace plane --compare: {}x{}, ground truth {} spp; RMSE / sigma "
                   "against it (all / near / middle / far):\n",
                   v.width, v.heightPixels, o.gtSpp);
        for (const nlohmann::json& e : list) {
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
    const Rendered r = render(arena, camera, noise, "plane", filter, o.spp);
    OutputSet outputs;
    if (exr) {
        outputs.write(*exr, [&] {
            writeFloatImage(*exr, r.image.values, view.width, view.heightPixels,
                            planeMetadata(params, view, o.filter, o.spp, sigma, r.seconds));
        });
    }
    if (png) {
        outputs.write(*png, [&] {
            writeDisplayImage(*png, noiseDisplay(r.image, sigma), view.width, view.heightPixels);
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
