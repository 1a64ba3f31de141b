// `gabortrace noise`: renders a Gabor noise image (raw float EXR and/or a display PNG: grey,
// colour ramp or lit height field) and optionally its measured-versus-analytic spectrum.
// Every input is checked, and every output path probed, before any noise is evaluated.
#include <algorithm>
#include <cctype>
#include <chrono>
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

#include "command_line.h"
#include "commands.h"
#include "gabor/noise.h"
#include "gabor/params.h"
#include "gabor/statistics.h"
#include "noise_options.h"
#include "output/atomic_outputs.h"
#include "output/image_output.h"
#include "output/noise_image.h"
#include "output/noise_request.h"
#include "output_files.h"
#include "texture/color_ramp.h"

namespace gabortrace::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxResolution = 16384;
constexpr int kMaxThreads = 1024;

struct NoiseOptions {
    NoiseFlags noise;
    std::vector<int> res{512};
    double scale = 1.0;
    int threads = 0;
    std::string output = "noise.png";
    std::string spectrum;
    double spectrumZoom = 0.0;
    std::string colormap, ramp;
    bool height = false, noPreview = false, quiet = false;

    // Which options the user gave, for rejecting flags that would be ignored.
    CLI::Option *scaleOpt = nullptr, *spectrumZoomOpt = nullptr, *colormapOpt = nullptr,
                *rampOpt = nullptr;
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

// Flags that reproduce exactly this image (shortest round-trip decimal forms).
std::string parameterFlags(const gabor::GaborParams& p, double scale, int w, int h) {
    return noiseFlagsString(p) + fmt::format(" --res {} {} --scale {}", w, h, scale);
}

Metadata noiseMetadata(const gabor::GaborParams& p, double scale, double variance, int w, int h) {
    Metadata m;
    m.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
    m.set("gabortrace:commandLine", recordedCommandLine());
    m.set("gabor:type", std::string(gabor::toString(p.type)));
    m.set("gabor:K", p.K);
    m.set("gabor:a", p.a);
    if (p.type == gabor::NoiseType::BandLimited) {
        m.set("gabor:F0Min", p.F0Min);
        m.set("gabor:F0Max", p.F0Max);
        m.set("gabor:w0Min", p.w0Min);
        m.set("gabor:w0Max", p.w0Max);
    } else {
        m.set("gabor:F0", p.F0);
        if (p.type == gabor::NoiseType::Anisotropic) m.set("gabor:w0", p.w0);
    }
    m.set("gabor:impulsesPerKernel", p.impulsesPerKernel);
    // A string, because EXR int attributes are signed 32-bit and seeds use all 32 bits.
    m.set("gabor:seed", std::to_string(p.seed));
    m.set("gabor:seeding", std::string(gabor::toString(p.seeding)));
    m.set("gabor:window", std::string(gabor::toString(p.window)));
    m.set("gabor:scale", scale);
    m.set("gabor:radius", gabor::kernelRadius(p.a));
    m.set("gabor:analyticVariance", variance);
    // Float attributes round the values above; this string holds them exactly.
    m.set("gabor:parameters", parameterFlags(p, scale, w, h));
    return m;
}

struct OutputPlan {
    std::optional<fs::path> exr, png, spectrum;
};

OutputPlan planOutputs(const NoiseOptions& o, const std::optional<ColorRamp>& ramp) {
    OutputPlan plan;
    const fs::path out(o.output);
    const std::string ext = lowerExtension(out);
    if (ext == ".exr") {
        plan.exr = out;
        if (!o.noPreview) plan.png = fs::path(out).replace_extension(".png");
    } else if (ext == ".png") {
        plan.png = out;
        if (o.noPreview) fail("--no-preview: only used with an .exr output (-o " + o.output + ")");
    } else {
        fail(fmt::format("-o {}: unsupported extension '{}' (use .exr or .png)", o.output,
                         out.extension().string()));
    }
    if (!o.spectrum.empty()) {
        const fs::path sp(o.spectrum);
        if (lowerExtension(sp) != ".png") {
            fail(fmt::format("--spectrum {}: unsupported extension '{}' (use .png)", o.spectrum,
                             sp.extension().string()));
        }
        plan.spectrum = sp;
    } else if (given(o.spectrumZoomOpt)) {
        fail("--spectrum-zoom: only used with --spectrum FILE");
    }
    if (!plan.png && !plan.spectrum && (ramp || o.height)) {
        const char* flag = o.height ? "--height" : given(o.rampOpt) ? "--ramp" : "--colormap";
        fail(std::string(flag) + ": no PNG is written (-o is .exr with --no-preview)");
    }

    auto same = [](const fs::path& x, const fs::path& y) {
        return fs::absolute(x).lexically_normal() == fs::absolute(y).lexically_normal();
    };
    if (plan.spectrum && plan.png && same(*plan.spectrum, *plan.png)) {
        fail(fmt::format("--spectrum {}: the same file as the {} image", o.spectrum,
                         plan.exr ? "preview" : "-o"));
    }
    // Probe every destination before any work, so a bad path costs nothing and writes nothing.
    // Probing creates missing output folders; if a later probe fails, the ones made go again.
    FolderGuard folders;
    if (plan.exr) folders.probe("-o", *plan.exr);
    if (plan.png) folders.probe(plan.exr ? "-o (preview)" : "-o", *plan.png);
    if (plan.spectrum) folders.probe("--spectrum", *plan.spectrum);
    return plan;
}

void writeDisplay(const fs::path& path, const DisplayImage& img) {
    ImageSpecOut spec;
    spec.width = img.width;
    spec.height = img.height;
    spec.channels =
        img.channels == 1 ? std::vector<std::string>{"Y"} : std::vector<std::string>{"R", "G", "B"};
    spec.type = PixelType::UInt8;
    spec.metadata.set("Software", std::string("gabortrace ") + GABORTRACE_VERSION);
    writeImageAtomic(path, spec, img.pixels);
}

int runNoise(const NoiseOptions& o) {
    // --- Everything is checked before any noise is evaluated. ---
    const gabor::GaborParams params = noiseParamsFromFlags(o.noise);

    NoiseImageFields imageFields;
    imageFields.width = o.res[0];
    imageFields.height = o.res.size() > 1 ? o.res[1] : o.res[0];
    if (given(o.scaleOpt)) imageFields.scale = o.scale;
    if (given(o.spectrumZoomOpt)) imageFields.spectrumZoom = o.spectrumZoom;
    if (given(o.colormapOpt)) imageFields.colormap = o.colormap;
    if (given(o.rampOpt)) imageFields.ramp = o.ramp;
    NoiseImageSettings image = noiseImageSettings(imageFields, params, kMaxResolution, "--");
    const int width = image.width, height = image.height;
    if (o.threads < 0 || o.threads > kMaxThreads) {
        fail(fmt::format("--threads = {}: must lie in [0, {}] (0 = all cores)", o.threads,
                         kMaxThreads));
    }
    const SpectrumViewOptions spectrumOptions = image.spectrum;
    const std::optional<ColorRamp>& ramp = image.ramp;
    const OutputPlan plan = planOutputs(o, ramp);

    // --- The work. ---
    const int threads = o.threads == 0 ? tbb::info::default_concurrency() : o.threads;
    tbb::task_arena arena(threads);
    const double variance = gabor::analyticVariance(params);
    const double sigma = std::sqrt(variance);
    const ColorRamp* rampPtr = ramp ? &*ramp : nullptr;

    const gabor::GaborNoise noise(params);
    const auto t0 = std::chrono::steady_clock::now();
    NoiseRaster raster;
    arena.execute([&] { raster = renderNoise(noise, width, height, image.scale); });
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // Outputs go out one by one; if a later one fails (say, the disk fills), the earlier ones
    // go too, so a failed run leaves no output at all.
    OutputSet outputs;
    if (plan.exr)
        outputs.write(*plan.exr, [&] {
            ImageSpecOut spec;
            spec.width = width;
            spec.height = height;
            spec.channels = {"Y"};
            spec.type = PixelType::Float;
            spec.metadata = noiseMetadata(params, image.scale, variance, width, height);
            writeImageAtomic(*plan.exr, spec, raster.values);
        });
    if (plan.png)
        outputs.write(*plan.png, [&] {
            DisplayImage img;
            arena.execute([&] {
                img = o.height ? shadeHeightField(raster, sigma, rampPtr)
                               : mapNoise(raster, sigma, rampPtr);
            });
            writeDisplay(*plan.png, img);
        });
    if (plan.spectrum)
        outputs.write(*plan.spectrum, [&] {
            DisplayImage img;
            arena.execute(
                [&] { img = spectrumView(raster, params, image.scale, spectrumOptions, rampPtr); });
            writeDisplay(*plan.spectrum, img);
        });

    if (!o.quiet) {
        std::string files;
        for (const fs::path& p : outputs.written())
            files += (files.empty() ? "" : ", ") + p.string();
        const double evaluations = static_cast<double>(width) * height;
        fmt::print(stderr,
                   "gabortrace noise: {}x{} {} noise, {} impulses/kernel, {:.3f} s on {} "
                   "thread{} ({:.3g} M evaluations/s), sigma {:.4g} -> {}\n",
                   width, height, gabor::toString(params.type), params.impulsesPerKernel, seconds,
                   threads, threads == 1 ? "" : "s", evaluations / std::max(seconds, 1e-9) * 1e-6,
                   sigma, files);
    }
    return 0;
}

}  // namespace

Runner registerNoiseCommand(CLI::App& app) {
    auto o = std::make_shared<NoiseOptions>();
    CLI::App* sub = app.add_subcommand(
        "noise",
        "Render a 2D Gabor noise image (Lagae et al. 2009) and optionally its power spectrum.\n"
        "Pixel (i, j) samples the noise at ((i + 0.5) / scale, (j + 0.5) / scale); row 0 is the "
        "top.\n.exr output holds the raw float noise (channel Y, parameters in the header) and "
        "gets a .png preview beside it; .png output maps 0.5 + 0.5 N / (3 sigma) to display "
        "grey.");
    addNoiseFlags(*sub, o->noise, gabor::GaborParams{});
    sub->add_option("--res", o->res, fmt::format("N or W H, 1..{} each", kMaxResolution))
        ->expected(1, 2)
        ->type_name("N [H]")
        ->capture_default_str();
    o->scaleOpt =
        sub->add_option("--scale", o->scale, "pixels per noise unit (> 0)")->capture_default_str();
    sub->add_option("--threads", o->threads, "worker threads, 0 = all cores")
        ->capture_default_str();
    sub->add_option("-o,--output", o->output, ".exr (raw float, plus a .png preview) or .png")
        ->capture_default_str();
    sub->add_option("--spectrum", o->spectrum,
                    ".png: measured periodogram | analytic spectrum, log scale, DC centred");
    o->spectrumZoomOpt =
        sub->add_option("--spectrum-zoom", o->spectrumZoom,
                        "magnify the spectrum's centre (>= 1; default: automatic, showing up to "
                        "F0max + 3a)");
    o->colormapOpt = sub->add_option("--colormap", o->colormap,
                                     "colour noise through a named ramp: " + colorRampNameList());
    o->rampOpt = sub->add_option("--ramp", o->ramp,
                                 "colour noise through a custom ramp, e.g. "
                                 "\"0:#000000,0.5:#ff8000,1:#ffffff\"");
    sub->add_flag("--height", o->height, "lit height-field view (combines with a colour map)");
    sub->add_flag("--no-preview", o->noPreview, "with .exr output, write no .png preview");
    sub->add_flag("-q,--quiet", o->quiet, "no summary line on stderr");
    return [o] { return runNoise(*o); };
}

}  // namespace gabortrace::cli
