#include "output/noise_request.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <utility>

#include <fmt/core.h>

namespace gabortrace {
namespace {

// Noise coordinates are floats and cell indices ints: keep the image within this many kernel
// radii so both stay exact enough (2^24 is where float stops resolving whole cells).
constexpr double kMaxSpanInRadii = 16777216.0;

[[noreturn]] void failField(const std::string& message) {
    throw std::runtime_error(message);
}

void requireFiniteField(const std::string& field, std::initializer_list<double> values) {
    for (double v : values) {
        if (!std::isfinite(v)) failField(fmt::format("{} = {}: must be a finite number", field, v));
    }
}

}  // namespace

std::string colorRampNameList() {
    std::string names;
    for (std::string_view n : colorRampNames()) {
        names += (names.empty() ? "" : ", ") + std::string(n);
    }
    return names;
}

gabor::GaborParams noiseParamsFromFields(const NoiseFields& o, const gabor::GaborParams& defaults,
                                         std::string_view prefix) {
    const std::string pre(prefix);
    if (o.K) requireFiniteField(pre + "K", {*o.K});
    if (o.a) requireFiniteField(pre + "a", {*o.a});
    if (o.F0) requireFiniteField(pre + "F0", {*o.F0});
    if (o.w0) requireFiniteField(pre + "w0", {*o.w0});
    if (o.F0Range) requireFiniteField(pre + "F0-range", {(*o.F0Range)[0], (*o.F0Range)[1]});
    if (o.w0Range) requireFiniteField(pre + "w0-range", {(*o.w0Range)[0], (*o.w0Range)[1]});

    gabor::GaborParams p = defaults;
    const bool rangeGiven = o.F0Range || o.w0Range;
    if (o.type) {
        const auto t = gabor::parseNoiseType(*o.type);
        if (!t) {
            failField(
                fmt::format("{}type: unknown noise type '{}' (anisotropic, isotropic, bandlimited)",
                            pre, *o.type));
        }
        p.type = *t;
    } else if (rangeGiven) {
        p.type = gabor::NoiseType::BandLimited;  // a range only means something there
    }
    if (o.seeding) {
        const auto seeding = gabor::parseSeeding(*o.seeding);
        if (!seeding) {
            failField(
                fmt::format("{}seeding: unknown seeding '{}' (mixed, paper)", pre, *o.seeding));
        }
        p.seeding = *seeding;
    }
    if (o.window) {
        const auto window = gabor::parseWindow(*o.window);
        if (!window) {
            failField(
                fmt::format("{}window: unknown window '{}' (truncated, smooth)", pre, *o.window));
        }
        p.window = *window;
    }

    // A field the chosen type ignores would silently give a different noise than asked for.
    const std::string typeName(gabor::toString(p.type));
    const std::string typeField = pre + "type";
    if (p.type != gabor::NoiseType::BandLimited) {
        for (const auto& [given, name] : {std::pair{o.F0Range.has_value(), "F0-range"},
                                          std::pair{o.w0Range.has_value(), "w0-range"}}) {
            if (given) {
                failField(fmt::format("{}{}: only used by {} bandlimited, not {}", pre, name,
                                      typeField, typeName));
            }
        }
    } else {
        if (o.F0)
            failField(pre + "F0: bandlimited noise takes its frequencies from " + pre + "F0-range");
        if (o.w0)
            failField(pre + "w0: bandlimited noise takes its orientations from " + pre +
                      "w0-range");
    }
    if (p.type == gabor::NoiseType::Isotropic && o.w0) {
        failField(
            fmt::format("{}w0: isotropic noise draws every impulse's orientation uniformly; use {} "
                        "anisotropic, or bandlimited with {}w0-range",
                        pre, typeField, pre));
    }

    if (o.K) p.K = *o.K;
    if (o.a) p.a = *o.a;
    if (o.F0) p.F0 = *o.F0;
    if (o.w0) p.w0 = *o.w0;
    if (o.F0Range) {
        p.F0Min = (*o.F0Range)[0];
        p.F0Max = (*o.F0Range)[1];
    }
    if (o.w0Range) {
        p.w0Min = (*o.w0Range)[0];
        p.w0Max = (*o.w0Range)[1];
    }
    if (o.impulses) p.impulsesPerKernel = *o.impulses;
    if (o.seed) p.seed = *o.seed;
    if (std::string error = gabor::validateParams(p); !error.empty()) failField(pre + error);
    return p;
}

NoiseImageSettings noiseImageSettings(const NoiseImageFields& f, const gabor::GaborParams& params,
                                      int maxResolution, std::string_view prefix) {
    const std::string pre(prefix);
    NoiseImageSettings s;
    for (int v : {f.width, f.height}) {
        if (v < 1 || v > maxResolution) {
            failField(
                fmt::format("{}res = {}: each size must lie in [1, {}]", pre, v, maxResolution));
        }
    }
    s.width = f.width;
    s.height = f.height;
    s.scale = f.scale.value_or(1.0);
    if (!std::isfinite(s.scale) || s.scale <= 0.0) {
        failField(fmt::format("{}scale = {}: must be finite and > 0 (pixels per noise unit)", pre,
                              s.scale));
    }
    const double spanInRadii =
        std::max(s.width, s.height) / s.scale / gabor::kernelRadius(params.a);
    if (spanInRadii > kMaxSpanInRadii) {
        failField(
            fmt::format("{}scale = {}: the image would span {:.3g} kernel radii (at most {:.3g}); "
                        "raise {}scale or lower {}a",
                        pre, s.scale, spanInRadii, kMaxSpanInRadii, pre, pre));
    }
    if (f.spectrumZoom) {
        if (!std::isfinite(*f.spectrumZoom) || *f.spectrumZoom < 1.0) {
            failField(
                fmt::format("{}spectrum-zoom = {}: must be finite and >= 1", pre, *f.spectrumZoom));
        }
        s.spectrum.zoom = *f.spectrumZoom;
    } else {
        s.spectrum.zoom =
            automaticSpectrumZoom(params, s.scale, std::min(s.width, kMaxSpectrumTile),
                                  std::min(s.height, kMaxSpectrumTile));
    }
    if (f.colormap && f.ramp) failField(pre + "ramp: cannot be combined with " + pre + "colormap");
    if (f.colormap) {
        s.ramp = namedColorRamp(*f.colormap);
        if (!s.ramp) {
            failField(fmt::format("{}colormap: unknown colour map '{}' ({})", pre, *f.colormap,
                                  colorRampNameList()));
        }
    } else if (f.ramp) {
        try {
            s.ramp = parseColorRamp(*f.ramp);
        } catch (const std::invalid_argument& e) {
            failField(fmt::format("{}ramp: {}", pre, e.what()));
        }
    }
    return s;
}

std::string noiseFlagsString(const gabor::GaborParams& p) {
    std::string s = fmt::format("--type {} --K {} --a {}", gabor::toString(p.type), p.K, p.a);
    if (p.type == gabor::NoiseType::BandLimited) {
        s += fmt::format(" --F0-range {} {} --w0-range {} {}", p.F0Min, p.F0Max, p.w0Min, p.w0Max);
    } else {
        s += fmt::format(" --F0 {}", p.F0);
        if (p.type == gabor::NoiseType::Anisotropic) s += fmt::format(" --w0 {}", p.w0);
    }
    s += fmt::format(" --impulses {} --seed {} --seeding {}", p.impulsesPerKernel, p.seed,
                     gabor::toString(p.seeding));
    if (p.window != gabor::Window::Truncated) {
        s += fmt::format(" --window {}", gabor::toString(p.window));
    }
    return s;
}

}  // namespace gabortrace
