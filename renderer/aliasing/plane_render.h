// Images of Gabor noise on the plane of `gabortrace plane`: unfiltered, supersampled with
// samples of the Gaussian pixel filter (the ground truth when the count is large), or filtered
// analytically at 1 sample per pixel from the camera's closed-form Jacobian.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "gabor/noise.h"
#include "aliasing/plane_camera.h"

namespace gabortrace {

enum class PlaneFilter { None, Analytic };

struct PlaneRenderSettings {
    PlaneFilter filter = PlaneFilter::Analytic;
    int samplesPerPixel = 1;  // None: samples drawn from the pixel filter; Analytic: must be 1
    double sigmaPixels = 0.5;  // the Gaussian pixel filter's standard deviation, pixels
    std::uint32_t sampleSeed = 1;
};

// Raw noise values, row-major, row 0 at the top. Pixels whose centre is above the horizon
// hold 0 (the noise's mean) and are marked in `sky`.
struct PlaneImage {
    int width = 0, height = 0;
    std::vector<float> values;
    std::vector<std::uint8_t> sky;
};

// Renders on the calling thread's TBB arena, a row per task; every pixel depends only on its
// own position and the settings, so the image is the same for any number of threads.
// Unfiltered: the mean of noise.evaluate over the samples (pixelFilterOffsets, the same
// offsets in every pixel), a
// sample whose ray misses the plane, or lands beyond 2^24 kernel radii where float positions
// lose their fraction of a cell, counting as the mean 0. Analytic: evaluateFiltered at the
// pixel centre with the camera's Jacobian. Throws std::invalid_argument on bad settings.
PlaneImage renderPlane(const PlaneCamera& camera, const gabor::GaborNoise& noise,
                       const PlaneRenderSettings& settings);

// The pixels every metric counts: those whose centre lies at least 4 sigma_p below the horizon,
// so that the pixel filter's samples (which a far pixel's value averages) stay on the plane.
std::vector<std::uint8_t> planeMetricMask(const PlaneCamera& camera, double sigmaPixels);

// Distance (world units) from the camera to each pixel centre's point on the plane; NaN where
// the mask is 0.
std::vector<double> planeDistances(const PlaneCamera& camera, std::span<const std::uint8_t> mask);

}  // namespace gabortrace
