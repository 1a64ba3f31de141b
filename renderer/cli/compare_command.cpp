// `gabortrace compare`: the aliasing experiment on a glTF scene. One scene, camera and seed
// rendered as a supersampled unfiltered ground truth, unfiltered at each --spp and with the
// analytic texture filter at each --filtered-spp; masks by pixel footprint, the C++ metrics
// (RMSE, relative MSE, PSNR) and DIR/manifest.json, then the Python report (SSIM, FLIP, heat
// maps, montage, time-to-quality plot, report.html). Every flag is checked before any work,
// every output is staged and moved into place at the end, and the ground truth is reused when
// DIR holds one rendered with the same inputs.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <fmt/core.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <nlohmann/json.hpp>

#include "command_line.h"
#include "commands.h"
#include "render/film.h"
#include "output/image_metrics.h"
#include "output/image_output.h"
#include "render/prepared_scene.h"
#include "render/render.h"
#include "output/render_output.h"
#include "interrupt_scope.h"
#include "output_files.h"
#include "report_runner.h"
#include "scene_setup.h"

namespace gabortrace::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kMaxSpp = 1 << 16;
constexpr int kCompareDefaultHeight = 270;
constexpr const char* kResultsSchema = "gabortrace-compare-cxx/1";
constexpr const char* kGroundTruthKey = "gabortrace:compareGroundTruth";

// Footprint masks, in kernel radii r of the noise read at the first hit (the footprint.radii
// layer: major axis of sigma_p J). A pixel (2 sigma_p) reaches the Nyquist limit when the
// footprint passes a quarter period: 0.2 r for the library's default F0 = 1.25 a, 0.08 r for
// the default scene's ground (F0 = 3.1 a). Below 0.05 r the noise is well sampled for both;
// from 0.2 r on, unfiltered sampling aliases for both (docs/compare-manifest.md).
constexpr double kSmallBelow = 0.05;
constexpr double kLargeFrom = 0.2;

struct CompareOptions {
    std::string scene, overlay, out, camera, env;
    std::string integrator = "path";
    int gtSpp = 1024;
    std::vector<int> spp{1, 4, 16, 64};
    std::vector<int> filteredSpp{1, 4};
    std::vector<int> res;
    int threads = 0;
    std::uint64_t seed = 0;
    int maxDepth = 8;
    bool noReport = false, quiet = false;
};

// FNV-1a, 64 bits: enough to tell whether an input file changed between two runs.
std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h = 14695981039346656037ull) {
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

std::string readFile(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// The scene file and, for a .gltf, the external buffers and images it names: a change to any
// of them invalidates a stored ground truth.
std::string contentHash(const fs::path& scene) {
    const std::string text = readFile(scene);
    std::uint64_t h = fnv1a(text);
    const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (!j.is_discarded() && j.is_object()) {
        for (const char* key : {"buffers", "images"}) {
            const auto list = j.find(key);
            if (list == j.end() || !list->is_array()) continue;
            for (const json& item : *list) {
                if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string())
                    continue;
                const std::string uri = item["uri"].get<std::string>();
                if (uri.rfind("data:", 0) == 0) continue;
                h = fnv1a(uri, h);
                h = fnv1a(readFile(scene.parent_path() / uri), h);
            }
        }
    }
    return fmt::format("{:016x}", h);
}

std::vector<int> checkSppList(const std::string& flag, const std::vector<int>& list) {
    if (list.empty()) fail(flag + ": expects at least one sample count");
    std::set<int> seen;
    for (int s : list) {
        if (s < 1 || s > kMaxSpp) fail(fmt::format("{} {}: must lie in [1, {}]", flag, s, kMaxSpp));
        if (!seen.insert(s).second) fail(fmt::format("{} {}: given twice", flag, s));
    }
    return {seen.begin(), seen.end()};
}

// One render of the run, held as linear RGB; the ground truth also keeps the layers the
// valid mask is made of (alpha, normal, noise footprint), the others the footprint alone.
struct Image {
    std::string name, mode;  // mode: ground_truth, unfiltered, filtered
    int spp = 0;
    double seconds = 0.0;
    std::vector<float> rgb;
    std::vector<float> alpha, normal, radii;  // normal: 3 per pixel; empty unless kept
    bool reused = false;
};

// Interleaved channels `names` of a W x H image whose channel list is `all`; empty when one
// of them is missing.
std::vector<float> pickChannels(const std::vector<float>& data, const std::vector<std::string>& all,
                                std::initializer_list<const char*> names) {
    std::vector<int> index;
    for (const char* n : names) {
        const auto it = std::find(all.begin(), all.end(), n);
        if (it == all.end()) return {};
        index.push_back(static_cast<int>(it - all.begin()));
    }
    const std::size_t stride = all.size(), pixels = data.size() / stride;
    std::vector<float> out(pixels * index.size());
    for (std::size_t p = 0; p < pixels; ++p) {
        for (std::size_t c = 0; c < index.size(); ++c) {
            out[p * index.size() + c] = data[p * stride + index[c]];
        }
    }
    return out;
}

void keepLayers(Image& im, const std::vector<float>& data, const std::vector<std::string>& names) {
    im.rgb = pickChannels(data, names, {"R", "G", "B"});
    im.radii = pickChannels(data, names, {"footprint.radii"});
    if (im.mode == "ground_truth") {
        im.alpha = pickChannels(data, names, {"A"});
        im.normal = pickChannels(data, names, {"N.X", "N.Y", "N.Z"});
    }
}

// A stored ground truth whose recorded key matches, read back; nullopt (and `why`) when there
// is none, it does not match, or it cannot be read.
std::optional<Image> storedGroundTruth(const fs::path& dir, const std::string& key, int w, int h,
                                       std::string& why) {
    const fs::path exr = dir / "gt.exr", png = dir / "gt.png";
    if (!fs::is_regular_file(exr) || !fs::is_regular_file(png)) {
        why = "none in the folder";
        return std::nullopt;
    }
    auto in = OIIO::ImageInput::open(exr.string());
    if (!in) {
        why = "gt.exr unreadable";
        return std::nullopt;
    }
    const OIIO::ImageSpec spec = in->spec();
    if (spec.get_string_attribute(kGroundTruthKey) != key) {
        why = "its inputs differ";
        return std::nullopt;
    }
    if (spec.width != w || spec.height != h || spec.x != 0 || spec.y != 0) {
        why = "its size differs";
        return std::nullopt;
    }
    std::vector<float> all(static_cast<std::size_t>(w) * h * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data())) {
        why = "gt.exr unreadable";
        return std::nullopt;
    }
    Image gt{"gt", "ground_truth", spec.get_int_attribute("gabortrace:spp", 0),
             spec.get_float_attribute("gabortrace:renderTime", 0.0f)};
    keepLayers(gt, all, spec.channelnames);
    if (gt.rgb.empty() || gt.alpha.empty() || gt.normal.empty()) {
        why = "gt.exr lacks R, G, B, A or N";
        return std::nullopt;
    }
    gt.reused = true;
    return gt;
}

// The pixels the metrics count: the inside of noise-textured surfaces. The pixel and its 8
// neighbours were hit by every ground-truth sample, read a noise texture, and have normals
// within about 25 degrees of each other; that leaves out the sky and the silhouettes, whose
// geometric aliasing no texture filter addresses (compare with --integrator albedo and the
// "hits" figures of results.json, which count every hit pixel).
std::vector<std::uint8_t> noiseInteriorMask(const Image& gt, int w, int h) {
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h, 0);
    const bool haveNoise = !gt.radii.empty();
    auto full = [&](std::size_t p) {
        return gt.alpha[p] > 0.999f && (!haveNoise || gt.radii[p] > 0.0f);
    };
    auto unit = [&](std::size_t p) {
        const float* n = &gt.normal[3 * p];
        const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        return len > 0.0f ? std::array<float, 3>{n[0] / len, n[1] / len, n[2] / len}
                          : std::array<float, 3>{0, 0, 0};
    };
    for (int y = 1; y + 1 < h; ++y) {
        for (int x = 1; x + 1 < w; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * w + x;
            if (!full(p)) continue;
            const auto np = unit(p);
            bool keep = true;
            for (int dy = -1; dy <= 1 && keep; ++dy) {
                for (int dx = -1; dx <= 1 && keep; ++dx) {
                    const std::size_t q = static_cast<std::size_t>(y + dy) * w + (x + dx);
                    const auto nq = unit(q);
                    keep = full(q) && np[0] * nq[0] + np[1] * nq[1] + np[2] * nq[2] > 0.9f;
                }
            }
            mask[p] = keep ? 1 : 0;
        }
    }
    return mask;
}

void writeMaskExr(const fs::path& path, const std::vector<std::uint8_t>& mask, int w, int h,
                  const std::string& meaning) {
    std::vector<float> values(mask.size());
    for (std::size_t p = 0; p < mask.size(); ++p)
        values[p] = mask[p] ? 1.0f : 0.0f;
    ImageSpecOut spec;
    spec.width = w;
    spec.height = h;
    spec.channels = {"Y"};
    spec.metadata.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
    spec.metadata.set("gabortrace:mask", meaning);
    writeImageAtomic(path, spec, values);
}

json finiteOrNull(double v) {
    return std::isfinite(v) ? json(v) : json(nullptr);
}

// A zoom on the large-footprint pixels for the montage: a quarter of the image in each
// direction (at least 8 px), placed where it holds the most of the mask.
std::optional<json> farCrop(const std::vector<std::uint8_t>& mask, int w, int h) {
    const int cw = std::min(w, std::max(8, w / 4)), ch = std::min(h, std::max(8, h / 4));
    // Summed-area table: sum[(y)(w + 1) + x] = mask pixels above and left of (x, y).
    std::vector<long> sum(static_cast<std::size_t>(w + 1) * (h + 1), 0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            sum[(y + 1) * (w + 1) + x + 1] = mask[static_cast<std::size_t>(y) * w + x] +
                                             sum[y * (w + 1) + x + 1] + sum[(y + 1) * (w + 1) + x] -
                                             sum[y * (w + 1) + x];
        }
    }
    long best = 0;
    int bx = 0, by = 0;
    for (int y = 0; y + ch <= h; ++y) {
        for (int x = 0; x + cw <= w; ++x) {
            const long n = sum[(y + ch) * (w + 1) + x + cw] - sum[y * (w + 1) + x + cw] -
                           sum[(y + ch) * (w + 1) + x] + sum[y * (w + 1) + x];
            if (n > best) best = n, bx = x, by = y;
        }
    }
    if (best < 16) return std::nullopt;
    return json{{"name", "far field"}, {"x", bx}, {"y", by}, {"w", cw}, {"h", ch}};
}

class Staging {
public:
    explicit Staging(const fs::path& dir)
        : path_(dir / (".compare-staging-" + std::to_string(::getpid()))) {
        std::error_code ec;
        fs::remove_all(path_, ec);
        fs::create_directories(path_);
    }
    ~Staging() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    Staging(const Staging&) = delete;
    Staging& operator=(const Staging&) = delete;
    fs::path operator/(const std::string& name) const { return path_ / name; }
    // Moves every staged file into `dir`, manifest.json last: when it is there, so is all it
    // names.
    void commit(const fs::path& dir) {
        std::vector<fs::path> files;
        for (const auto& e : fs::directory_iterator(path_))
            files.push_back(e.path());
        std::stable_partition(files.begin(), files.end(),
                              [](const fs::path& p) { return p.filename() != "manifest.json"; });
        for (const fs::path& f : files)
            fs::rename(f, dir / f.filename());
    }

private:
    fs::path path_;
};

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
    IntegratorKind integrator = IntegratorKind::Path;
    if (o.integrator == "albedo") {
        integrator = IntegratorKind::Albedo;
    } else if (o.integrator != "path") {
        fail("--integrator " + o.integrator +
             ": expected path or albedo (the texture alone, without lighting noise)");
    }
    if (!o.overlay.empty() && !fs::is_regular_file(o.overlay))
        fail("--overlay " + o.overlay + ": no such file");
    const fs::path scenePath = resolveScenePath(o.scene);
    std::string environmentName = "none";
    std::optional<Environment> environment = loadEnvironmentFlag(o.env, environmentName);

    std::optional<tbb::global_control> threadLimit;
    if (o.threads > 0) {
        threadLimit.emplace(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(o.threads));
    }
    const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();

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
        const json gtKey = {
            {"scene", sceneAbs},
            {"scene_hash", contentHash(scenePath)},
            {"overlay", overlayAbs},
            {"overlay_hash",
             o.overlay.empty() ? "" : fmt::format("{:016x}", fnv1a(readFile(o.overlay)))},
            {"environment", setup.environmentName},
            {"environment_hash",
             fs::is_regular_file(setup.environmentName)
                 ? fmt::format("{:016x}", fnv1a(readFile(setup.environmentName)))
                 : ""},
            {"camera", cameraName},
            {"resolution", {w, h}},
            {"gt_spp", o.gtSpp},
            {"seed", std::to_string(o.seed)},
            {"integrator", integratorName(integrator)},
            {"max_depth", o.maxDepth},
            {"software", GABORTRACE_VERSION}};
        const std::string key = gtKey.dump();

        std::unique_ptr<PreparedScene> prepared[2];  // [0] unfiltered, [1] filtered
        auto scene = [&](bool filtered) -> const PreparedScene& {
            auto& p = prepared[filtered ? 1 : 0];
            if (!p) {
                MaterialOptions mo;
                mo.textureFilter = filtered ? TextureFilter::Analytic : TextureFilter::None;
                mo.filterSigmaPixels = kPixelFilterSigma;
                p = std::make_unique<PreparedScene>(setup.scene, setup.environment, setup.camera, w,
                                                    h, EmbreeOptions{}, mo);
            }
            return *p;
        };

        Staging staging(dir);
        auto metadata = [&](const std::string& mode, int s, const RenderStats& stats) {
            Metadata md;
            md.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
            md.set("gabortrace:version", GABORTRACE_VERSION);
            md.set("gabortrace:commandLine", recordedCommandLine());
            md.set("gabortrace:scene", sceneAbs);
            md.set("gabortrace:spp", s);
            md.set("gabortrace:seed", std::to_string(o.seed));
            md.set("gabortrace:resolution", fmt::format("{}x{}", w, h));
            md.set("gabortrace:renderTime", stats.seconds);
            md.set("gabortrace:rays", static_cast<long long>(stats.rays));
            md.set("gabortrace:integrator", integratorName(integrator));
            md.set("gabortrace:maxDepth", o.maxDepth);
            md.set("gabortrace:camera", cameraName);
            md.set("gabortrace:environment", setup.environmentName);
            md.set("gabortrace:pixelFilter", "gaussian sigma 0.5 px");
            md.set("gabortrace:textureFilter", mode == "filtered" ? "analytic" : "none");
            md.set("gabortrace:compareMode", mode);
            if (!overlayAbs.empty()) md.set("gabortrace:overlay", overlayAbs);
            md.set("gabortrace:invalidSamples", static_cast<long long>(stats.invalidSamples));
            if (mode == "ground_truth") md.set(kGroundTruthKey, key);
            return md;
        };
        auto renderOne = [&](const std::string& name, const std::string& mode, int s) {
            RenderSettings rs;
            rs.width = w;
            rs.height = h;
            rs.window = {0, 0, w, h};
            rs.spp = s;
            rs.seed = o.seed;
            rs.maxDepth = o.maxDepth;
            rs.integrator = integrator;
            rs.threads = o.threads;
            rs.splitPixelFilter = mode == "filtered";
            RenderStats stats;
            const Film film = renderImage(scene(mode == "filtered").context(), rs, nullptr,
                                          InterruptScope::flag(), &stats);
            if (stats.cancelled) fail("interrupted; nothing written");
            writeRenderExr(staging / (name + ".exr"), film, false, metadata(mode, s, stats));
            writePreviewPng(staging / (name + ".png"), film);
            Image im{name, mode, s, stats.seconds};
            keepLayers(im, film.resolve(), Film::channelNames());
            return im;
        };

        // --- the renders ------------------------------------------------------------------
        std::string why;
        std::optional<Image> gt = storedGroundTruth(dir, key, w, h, why);
        if (gt) {
            progress(fmt::format("ground truth {} spp: reused from {} (rendered in {:.1f} s)",
                                 gt->spp, (dir / "gt.exr").string(), gt->seconds),
                     0.0);
        } else {
            gt = renderOne("gt", "ground_truth", o.gtSpp);
            progress(fmt::format("ground truth {} spp ({} {}x{}, not reused: {})", o.gtSpp,
                                 integratorName(integrator), w, h, why),
                     gt->seconds);
        }
        std::vector<Image> images;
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
        const std::size_t pixels = static_cast<std::size_t>(w) * h;
        std::vector<std::uint8_t> hits(pixels);
        for (std::size_t p = 0; p < pixels; ++p)
            hits[p] = gt->alpha[p] > 0.5f ? 1 : 0;
        const std::vector<std::uint8_t> valid = noiseInteriorMask(*gt, w, h);
        if (std::count(valid.begin(), valid.end(), 1) == 0) {
            fail(scenePath.string() +
                 ": the camera sees no noise-textured surface (give the scene Gabor noise, e.g. "
                 "with --overlay)");
        }
        // Footprints from the render with the fewest samples: its ray differentials are
        // scaled by max(1/8, 1/sqrt(spp)), which is undone so a mask means one pixel's size.
        const Image* footprintSource = nullptr;
        for (const Image& im : images) {
            if (!im.radii.empty() && (!footprintSource || im.spp < footprintSource->spp))
                footprintSource = &im;
        }
        struct Mask {
            std::string name, meaning;
            std::vector<std::uint8_t> pixels;
        };
        std::vector<Mask> masks;
        if (footprintSource) {
            const double unscale = std::min(8.0, std::sqrt(double(footprintSource->spp)));
            masks = {{"small", fmt::format("noise footprint below {} kernel radii", kSmallBelow),
                      std::vector<std::uint8_t>(pixels)},
                     {"medium",
                      fmt::format("noise footprint {} to {} kernel radii", kSmallBelow, kLargeFrom),
                      std::vector<std::uint8_t>(pixels)},
                     {"large", fmt::format("noise footprint {} kernel radii or more", kLargeFrom),
                      std::vector<std::uint8_t>(pixels)}};
            for (std::size_t p = 0; p < pixels; ++p) {
                const double r = footprintSource->radii[p] * unscale;
                if (!valid[p] || !(r > 0.0)) continue;
                masks[r < kSmallBelow ? 0 : (r < kLargeFrom ? 1 : 2)].pixels[p] = 1;
            }
        } else if (!o.quiet) {
            fmt::print(stderr,
                       "gabortrace: warning: the film has no footprint.radii layer; no footprint "
                       "masks\n");
        }
        for (const Mask& m : masks) {
            writeMaskExr(staging / ("mask_" + m.name + ".exr"), m.pixels, w, h, m.meaning);
        }
        const std::string validMeaning =
            "inside of noise-textured surfaces: the pixel and its 8 neighbours fully hit, read "
            "noise, normals within 25 degrees (no sky, no silhouettes)";
        writeMaskExr(staging / "valid.exr", valid, w, h, validMeaning);

        // --- C++ metrics ------------------------------------------------------------------
        const ImageView gtView{w, h, 3, gt->rgb};
        const double peakRaw = maxValue(gtView, valid);
        const double peak = peakRaw > 0.0 ? peakRaw : 1.0;
        json cxx = json::object(), resultImages = json::array(), manifestImages = json::array();
        for (const Image& im : images) {
            const ImageView view{w, h, 3, im.rgb};
            auto figures = [&](const std::vector<std::uint8_t>& region) {
                const double e = rmse(view, gtView, region);
                return json{{"rmse", finiteOrNull(e)},
                            {"rel_mse", finiteOrNull(relativeMse(view, gtView, region))},
                            {"psnr", std::isfinite(e) ? json(psnr(e * e, peak)) : json(nullptr)},
                            {"pixels", std::count(region.begin(), region.end(), 1)}};
            };
            json metrics = {{"all", figures(valid)}};
            for (const Mask& m : masks)
                metrics[m.name] = figures(m.pixels);
            metrics["hits"] = figures(hits);  // C++ only: every hit pixel, silhouettes included
            cxx[im.name] = {{"rmse", metrics["all"]["rmse"]},
                            {"rel_mse", metrics["all"]["rel_mse"]},
                            {"psnr", metrics["all"]["psnr"]}};
            resultImages.push_back({{"name", im.name},
                                    {"mode", im.mode},
                                    {"spp", im.spp},
                                    {"time_s", im.seconds},
                                    {"exr", im.name + ".exr"},
                                    {"png", im.name + ".png"},
                                    {"metrics", metrics}});
            manifestImages.push_back({{"name", im.name},
                                      {"mode", im.mode},
                                      {"spp", im.spp},
                                      {"exr", im.name + ".exr"},
                                      {"png", im.name + ".png"},
                                      {"time_s", im.seconds}});
        }
        const json machine = {
            {"cpu", cpuName()}, {"cores", tbb::info::default_concurrency()}, {"threads", threads}};
        const json groundTruth = {{"name", "gt"},          {"exr", "gt.exr"},
                                  {"png", "gt.png"},       {"spp", gt->spp},
                                  {"time_s", gt->seconds}, {"reused", gt->reused}};
        json maskList = json::array(), maskInfo = json::array();
        for (const Mask& m : masks) {
            maskList.push_back({{"name", m.name}, {"exr", "mask_" + m.name + ".exr"}});
            maskInfo.push_back({{"name", m.name},
                                {"exr", "mask_" + m.name + ".exr"},
                                {"meaning", m.meaning},
                                {"pixels", std::count(m.pixels.begin(), m.pixels.end(), 1)}});
        }
        json manifest = {{"schema", "gabortrace-compare/1"},
                         {"kind", "scene"},
                         {"scene", o.overlay.empty() ? sceneAbs : sceneAbs + " + " + overlayAbs},
                         {"camera", cameraName},
                         {"resolution", {w, h}},
                         {"seed", o.seed},
                         {"pixel_filter_sigma", kPixelFilterSigma},
                         {"integrator", integratorName(integrator)},
                         {"max_depth", o.maxDepth},
                         {"command_line", recordedCommandLine()},
                         {"software", std::string("gabortrace ") + GABORTRACE_VERSION},
                         {"machine", machine},
                         {"ground_truth", groundTruth},
                         {"images", manifestImages},
                         {"valid_mask", "valid.exr"},
                         {"cxx_metrics", cxx}};
        if (!masks.empty()) {
            manifest["masks"] = maskList;
            if (auto crop = farCrop(masks.back().pixels, w, h))
                manifest["crops"] = json::array({*crop});
        }
        const json results = {
            {"schema", kResultsSchema},
            {"note",
             "the C++ figures of gabortrace compare; the Python report (report.py) keeps this "
             "whole object under the key 'cxx' of the results.json it writes"},
            {"command_line", recordedCommandLine()},
            {"software", std::string("gabortrace ") + GABORTRACE_VERSION},
            {"scene", sceneAbs},
            {"overlay", overlayAbs},
            {"camera", cameraName},
            {"environment", setup.environmentName},
            {"resolution", {w, h}},
            {"seed", o.seed},
            {"integrator", integratorName(integrator)},
            {"max_depth", o.maxDepth},
            {"pixel_filter_sigma", kPixelFilterSigma},
            {"machine", machine},
            {"ground_truth", groundTruth},
            {"ground_truth_key", gtKey},
            {"psnr_peak", peak},
            {"valid_mask",
             {{"exr", "valid.exr"},
              {"meaning", validMeaning},
              {"pixels", std::count(valid.begin(), valid.end(), 1)}}},
            {"regions_note",
             "'all' is the valid mask; small/medium/large are footprint masks within it; 'hits' "
             "is every pixel most ground-truth samples hit (silhouettes included), C++ only"},
            {"masks", maskInfo},
            {"footprint_thresholds_radii", {kSmallBelow, kLargeFrom}},
            {"images", resultImages}};
        writeTextAtomic(staging / "results.json", results.dump(2) + "\n");
        writeTextAtomic(staging / "manifest.json", manifest.dump(2) + "\n");
        staging.commit(dir);
        progress("masks, C++ metrics, manifest.json, results.json",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());

        if (!o.quiet) {
            fmt::print(stderr, "compare: RMSE against the ground truth ({} spp{}):\n", gt->spp,
                       gt->reused ? ", reused" : "");
            for (const json& e : resultImages) {
                std::string line = fmt::format(
                    "  {:<20} {:8.2f} s  all {:.5f}", e["name"].get<std::string>(),
                    e["time_s"].get<double>(), e["metrics"]["all"]["rmse"].get<double>());
                for (const Mask& m : masks) {
                    const json& v = e["metrics"][m.name]["rmse"];
                    line += v.is_null() ? fmt::format("  {} -", m.name)
                                        : fmt::format("  {} {:.5f}", m.name, v.get<double>());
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
    sub->add_option("--seed", o->seed, "random seed (the same for every image)")
        ->capture_default_str();
    sub->add_option("--camera", o->camera, "camera index or name (default: the file's first)");
    sub->add_option("--integrator", o->integrator,
                    "path (beauty) | albedo (the texture alone, no lighting noise)")
        ->capture_default_str();
    sub->add_option("--max-depth", o->maxDepth, "maximum bounces")->capture_default_str();
    sub->add_option("--env", o->env, "lat-long environment image (.exr, .hdr)");
    sub->add_flag("--no-report", o->noReport, "write the renders and C++ metrics only");
    sub->add_flag("-q,--quiet", o->quiet, "no progress lines on stderr");
    return [o] { return runCompare(*o); };
}

}  // namespace gabortrace::cli
