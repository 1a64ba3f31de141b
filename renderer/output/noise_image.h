// Images of a Gabor noise: rendering a pixel grid in parallel, and the display views of
// `gabortrace noise` (grey or colour mapping, a lit height field, and the measured-versus-
// analytic power spectrum panel of the source document's Figure 1).
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>

#include <glm/vec3.hpp>

#include "gabor/noise.h"
#include "gabor/params.h"
#include "texture/color_ramp.h"

namespace gabortrace {

// Raw noise samples, row-major, row 0 at the top of the image.
struct NoiseRaster {
    int width = 0, height = 0;
    std::vector<float> values;

    float at(int i, int j) const { return values[static_cast<std::size_t>(j) * width + i]; }
};

// The centre of pixel (i, j) is at ((i + 0.5) / scale, (j + 0.5) / scale) in noise units
// (scale = pixels per noise unit), so noise-space y grows down the image. Rows are spread over
// the calling thread's TBB arena; each row is one GaborNoise::evaluateRow call, which makes
// the result independent of the number of threads and of how rows are scheduled.
NoiseRaster renderNoise(const gabor::GaborNoise& noise, int width, int height, double scale);

// A view of the noise plane more general than renderNoise's: pixel (i, j) samples
//   origin + ((i + 0.5) / scale, (j + 0.5) stretch / scale)
// so `stretch` > 1 squeezes the plane vertically, as a plane tilted away from the viewer by
// acos(1 / stretch) looks under an orthographic camera; the footprint of a pixel is then
// J = diag(1, stretch) / scale (noise units per pixel, columns dx/dpx, dx/dpy).
struct NoiseViewport {
    glm::dvec2 origin{0.0};
    double scale = 1.0;     // pixels per noise unit (along x)
    double stretch = 1.0;   // >= 1
    bool filtered = false;  // each pixel filtered by its footprint (gabor::evaluateFiltered)

    glm::dmat2 footprint() const;
};

// renderNoise through a viewport; unfiltered, origin 0 and stretch 1 give renderNoise's values
// exactly. `cancelled` is polled between rows: once it returns true the remaining rows are
// skipped and the result is empty. Throws std::invalid_argument for a bad size or viewport.
std::optional<NoiseRaster> renderNoiseView(const gabor::GaborNoise& noise, int width, int height,
                                           const NoiseViewport& view,
                                           const std::function<bool()>& cancelled = {});

// 0.5 + 0.5 n / (3 sigma), clamped to [0, 1]; 0.5 when sigma is not positive. The result is a
// display value (an sRGB-encoded grey), as in the paper's figures: it is written to 8-bit
// files as it is, not passed through the sRGB transfer function again.
float displayValue(float n, double sigma);

// Display-referred pixels (sRGB-encoded, in [0, 1]), row-major and channel-interleaved,
// ready for an 8-bit PNG: 1 channel (grey) or 3 (RGB).
struct DisplayImage {
    int width = 0, height = 0, channels = 0;
    std::vector<float> pixels;
};

// Grey (1 channel) when ramp is null, otherwise RGB: the ramp at displayValue(n, sigma).
DisplayImage mapNoise(const NoiseRaster& raster, double sigma, const ColorRamp* ramp);

struct HeightShading {
    // Towards the light, in image axes: x right, y down, z out of the picture (the usual
    // top-left light of relief maps).
    glm::vec3 toLight{-1.0f, -1.0f, 1.4f};
    float ambient = 0.3f;
    // The relief's heights are n / sigma scaled so that the RMS slope over the image is this
    // (1 = 45 degrees); normalising by the measured slope keeps the look the same whatever
    // the frequency and the scale.
    float rmsSlope = 0.8f;
    // Surface colour when no ramp is given (display value).
    float grey = 0.8f;
};

// The noise seen as a lit height field: normals from the gradient by central differences of
// neighbouring samples (one-sided at the border), Lambert shading of a directional light plus
// an ambient term, normalised so a flat patch shows its surface colour. The surface colour is
// the ramp at displayValue(n, sigma) when a ramp is given (3 channels), else a constant grey
// (1 channel). Shading is applied in linear light and the result sRGB-encoded.
DisplayImage shadeHeightField(const NoiseRaster& raster, double sigma, const ColorRamp* ramp,
                              const HeightShading& shading = {});

struct SpectrumViewOptions {
    // Each panel shows the central 1/zoom of the frequency plane (zoom >= 1), bins drawn as
    // zoom x zoom blocks.
    double zoom = 1.0;
    // Decades of density below the analytic peak between white (the peak) and black.
    double decades = 5.0;
    int separatorWidth = 2;
};

// Largest tile side the spectrum view measures; larger images are measured on their central
// tile of this size (a 16384^2 periodogram would need gigabytes for no visible gain).
inline constexpr int kMaxSpectrumTile = 4096;

// A zoom that keeps the band of the noise, up to (largest F0) + 3a, inside the panels with a
// margin: the largest integer zoom that does, at most min(width, height) / 32 so at least 32
// bins remain across a panel, and at least 1.
double automaticSpectrumZoom(const gabor::GaborParams& params, double scale, int width, int height);

// The periodogram of the raster (gabor::measureSpectrum of the Hann-windowed, RMS-normalised
// tile, so the image's edges leak no cross of power along the axes) beside the analytic
// spectrum on the same frequency grid, both on a log scale (SpectrumViewOptions::decades
// below the analytic peak), DC at the centre of each panel, frequency y growing downwards
// like the image's y, separated by a thin white line. Grey when ramp is null, else RGB
// through the ramp.
DisplayImage spectrumView(const NoiseRaster& raster, const gabor::GaborParams& params, double scale,
                          const SpectrumViewOptions& options, const ColorRamp* ramp);

}  // namespace gabortrace
