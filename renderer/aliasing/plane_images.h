// The image files of `gabortrace plane`: raw noise values (or errors) as a float EXR whose
// header says how it was made, and 8-bit display PNGs (the noise mapped to grey, or |error| /
// sigma), the sky in a colour of its own so that it never reads as noise.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "aliasing/plane_camera.h"
#include "aliasing/plane_render.h"
#include "output/image_output.h"

namespace gabortrace {

// The view as the flags that make it: "--height H --pitch P --fov F --scale S --res W H".
std::string planeViewFlags(const PlaneView& view);

// What an image's EXR header records about it.
struct PlaneImageInfo {
    std::string commandLine;
    std::string view;             // planeViewFlags
    std::string noiseParameters;  // the noise as flags
    std::string filter;           // none or analytic
    int spp = 1;
    double pixelFilterSigma = 0.5;
    double noiseSigma = 1.0;  // the noise's analytic standard deviation
    double seconds = 0.0;
};
Metadata planeMetadata(const PlaneImageInfo& info);

// Single-channel (Y) float EXR. Atomic; throws std::runtime_error naming the file.
void writePlaneExr(const std::filesystem::path& path, std::span<const float> values, int width,
                   int height, Metadata metadata);
// 8-bit RGB PNG of display values in [0, 1]. Atomic; throws std::runtime_error naming the file.
void writePlanePng(const std::filesystem::path& path, std::span<const float> rgb, int width,
                   int height);

// RGB display values: the noise as grey (displayValue), the sky's colour above the horizon.
std::vector<float> noiseDisplay(const PlaneImage& image, double noiseSigma);
// RGB display values: |error| / sigma as grey, black (0) to white (1 sigma or more).
std::vector<float> errorDisplay(const PlaneImage& image, std::span<const float> absError,
                                double noiseSigma);

}  // namespace gabortrace
