// Error measures between two images of the same size, over a mask of the pixels that count
// and per labelled band of pixels. Written for `gabortrace plane --compare` and shaped to be
// reused by `gabortrace compare` (which adds PSNR, SSIM and FLIP on top of the same views).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace gabortrace {

// A read-only view of a row-major, channel-interleaved float image.
struct ImageView {
    int width = 0, height = 0, channels = 1;
    std::span<const float> pixels;

    std::size_t pixelCount() const { return static_cast<std::size_t>(width) * height; }
};

// Root-mean-square of a - b over every channel of the pixels whose mask entry is non-zero
// (an empty mask means every pixel). NaN when no pixel counts. Throws std::invalid_argument
// when the images (or the mask) differ in size.
double rmse(const ImageView& a, const ImageView& b, std::span<const std::uint8_t> mask = {});

// Mean of (test - reference)^2 / (reference^2 + 0.01) over the masked pixels and channels:
// an error relative to the reference's magnitude that stays finite where it is 0. NaN when no
// pixel counts.
double relativeMse(const ImageView& test, const ImageView& reference,
                   std::span<const std::uint8_t> mask = {});

// 10 log10(peak^2 / mse), capped at 100 dB (what identical images give).
double psnr(double mse, double peak);

// The largest value of any channel over the masked pixels (-inf when none counts).
double maxValue(const ImageView& image, std::span<const std::uint8_t> mask = {});

// RMSE per band: labels[p] in [0, bands) puts pixel p in a band, a negative label leaves it
// out. count[k] is the number of pixels of band k; rmse[k] is NaN when it is 0.
struct BandErrors {
    std::vector<double> rmse;
    std::vector<std::size_t> count;
};
BandErrors bandRmse(const ImageView& a, const ImageView& b, std::span<const int> labels,
                    int bands);

// |a - b| per channel, same layout.
std::vector<float> absoluteDifference(const ImageView& a, const ImageView& b);

// Labels pixels into `bands` bands of (as nearly as possible) equal pixel count by a key,
// e.g. distance from the camera: band 0 the smallest keys. Pixels whose key is NaN are left
// out (label -1). edges[k] is the smallest key of band k, edges[bands] the largest key overall.
struct Banding {
    std::vector<int> labels;
    std::vector<double> edges;
};
Banding quantileBands(std::span<const double> key, int bands);

}  // namespace gabortrace
