// The film: per-pixel accumulation of camera samples into the layers the EXR carries
// (beauty RGBA, albedo, normal, depth, sample count, uv, noise footprint). Samples are
// drawn from the Gaussian pixel filter (sigma 0.5 px) around each pixel's centre and land in
// that pixel with weight one, so pixels are independent and need no locking.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "render/integrator.h"

namespace gabortrace {

inline constexpr float kPixelFilterSigma = 0.5f;

// A pixel rectangle [x0, x1) x [y0, y1) of the full image.
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool empty() const { return x1 <= x0 || y1 <= y0; }
};

class Film {
public:
    Film(int fullWidth, int fullHeight, PixelRect window);

    int fullWidth() const { return fullWidth_; }
    int fullHeight() const { return fullHeight_; }
    const PixelRect& window() const { return window_; }

    // Adds one sample to absolute pixel (x, y), which must lie in the window. A sample with a
    // non-finite value in any layer, or one whose path held an untraceable ray
    // (SampleResult::valid), is not accumulated; it is counted (invalidSamples).
    void add(int x, int y, const SampleResult& s);

    // Channel names and interleaved values (the window only, row 0 at the top) of every
    // layer: R G B A, albedo.R/G/B, N.X/Y/Z, Z, sampleCount, uv.U/V (first-hit TEXCOORD_0),
    // footprint.noise/radii (first-hit noise footprint in noise units and kernel radii).
    static const std::vector<std::string>& channelNames();
    std::vector<float> resolve() const;

    std::uint64_t invalidSamples() const;
    std::uint32_t minSampleCount() const;
    std::uint32_t sampleCount(int x, int y) const;

private:
    struct Pixel {
        double rgb[3] = {0, 0, 0};
        double alpha = 0;
        double albedo[3] = {0, 0, 0};
        double normal[3] = {0, 0, 0};
        double depth = 0;
        double uv[2] = {0, 0};
        double footprint = 0, footprintRadii = 0;
        std::uint32_t hits = 0;
        std::uint32_t count = 0;
        std::uint32_t invalid = 0;
    };
    Pixel& at(int x, int y) {
        return pixels_[static_cast<std::size_t>(y - window_.y0) * window_.width() +
                       (x - window_.x0)];
    }
    const Pixel& at(int x, int y) const {
        return pixels_[static_cast<std::size_t>(y - window_.y0) * window_.width() +
                       (x - window_.x0)];
    }

    int fullWidth_, fullHeight_;
    PixelRect window_;
    std::vector<Pixel> pixels_;
};

}  // namespace gabortrace
