// What a request for a noise image says, checked once for every front end: `gabortrace noise`
// (flags) and `gabortrace explore` (its HTTP API) both fill these fields and get the same
// parameters, or the same one-line message naming the field, from the functions below.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "gabor/params.h"
#include "output/noise_image.h"
#include "texture/color_ramp.h"

namespace gabortrace {

// The noise's fields as given; an absent field means the default. Names in messages are the
// flag names (type, K, a, F0, w0, F0-range, w0-range, impulses, seed, seeding, window)
// behind a prefix: "--" on the command line, "" in the HTTP API.
struct NoiseFields {
    std::optional<std::string> type;
    std::optional<double> K, a, F0, w0;
    std::optional<std::array<double, 2>> F0Range, w0Range;
    std::optional<int> impulses;
    std::optional<std::uint32_t> seed;
    std::optional<std::string> seeding;
    std::optional<std::string> window;
};

// The parameters the fields describe. Only a range given means bandlimited; a field the type
// does not use is an error; every value is checked by gabor::validateParams. Throws
// std::runtime_error with one line naming the field.
gabor::GaborParams noiseParamsFromFields(const NoiseFields& fields,
                                         const gabor::GaborParams& defaults,
                                         std::string_view prefix);

// The image's own fields: size, scale (pixels per noise unit), spectrum zoom and colouring.
struct NoiseImageFields {
    int width = 512, height = 512;
    std::optional<double> scale, spectrumZoom;
    std::optional<std::string> colormap, ramp;
};

struct NoiseImageSettings {
    int width = 0, height = 0;
    double scale = 1.0;
    SpectrumViewOptions spectrum;  // zoom chosen automatically when not given
    std::optional<ColorRamp> ramp;
};

// Checks the image fields for `params` (each size in [1, maxResolution], a finite positive
// scale that keeps the image within 2^24 kernel radii, zoom >= 1, one of colormap and ramp).
// Throws std::runtime_error with one line naming the field (behind `prefix`).
NoiseImageSettings noiseImageSettings(const NoiseImageFields& fields,
                                      const gabor::GaborParams& params, int maxResolution,
                                      std::string_view prefix);

// `gabortrace noise` flags that reproduce exactly these parameters (shortest round-trip
// decimal forms; --window only when it is not the default, truncated).
std::string noiseFlagsString(const gabor::GaborParams& params);

// The names of the built-in colour maps, comma-separated, for messages.
std::string colorRampNameList();

}  // namespace gabortrace
