// The film: per-pixel accumulation of camera samples into the layers the EXR carries
// (beauty RGBA, albedo, normal, depth, sample count, uv, noise footprint). Samples are
// drawn from the Gaussian pixel filter (sigma 0.5 px) around each pixel's centre and land in
// that pixel with weight one, so pixels are independent and need no locking. The sums are
// exact (ExactSum), so films of tiles and sample ranges merge into the single render's bits.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "render/exact_sum.h"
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

    // The exact per-pixel state (window only, row 0 at the top), for part files: channels
    // exact.count, exact.invalid, exact.hits, then ExactSum::kWords words of each summed layer
    // (exact.R.0 ... exact.footprint.radii.5); every value an integer below 2^24.
    static const std::vector<std::string>& exactChannelNames();
    std::vector<float> exactState() const;
    // Adds exactState() values of the rectangle `rect` (absolute pixels inside the window), as
    // another film of those pixels holds them; returns false, changing nothing, when a value is
    // not a valid word or count.
    bool addExactState(const PixelRect& rect, std::span<const float> state);

    // Film memory per pixel, for the command's up-front memory check.
    static constexpr std::size_t bytesPerPixel();

    std::uint64_t invalidSamples() const;
    std::uint32_t minSampleCount() const;
    std::uint32_t sampleCount(int x, int y) const;

private:
    // The summed layers, in channelNames() order without A (which is hits / valid samples)
    // and sampleCount.
    static constexpr int kRgb = 0, kAlbedo = 3, kNormal = 6, kDepth = 9, kUv = 10, kFootprint = 12,
                         kFootprintRadii = 13, kSums = 14;
    struct Pixel {
        ExactSum sum[kSums];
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

constexpr std::size_t Film::bytesPerPixel() {
    return sizeof(Pixel);
}

}  // namespace gabortrace
