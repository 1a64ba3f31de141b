// The masks of the aliasing experiments (docs/compare-manifest.md): which pixels the metrics
// count (the inside of noise-textured surfaces of a scene's ground truth), the classes of noise
// footprint and the distance bands within them, and their single-channel EXR files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "aliasing/compare_image.h"

namespace gabortrace {

// One entry per pixel, row-major: 1 where the pixel counts, 0 elsewhere.
using PixelMask = std::vector<std::uint8_t>;

struct NamedMask {
    std::string name;     // the region's name in the metrics, the file mask_<name>.exr
    std::string meaning;  // one line, recorded in the file and in results.json
    PixelMask pixels;
};

// How many pixels the mask keeps.
std::size_t countPixels(std::span<const std::uint8_t> mask);

// The pixels most ground-truth samples hit (alpha > 0.5), silhouettes included.
PixelMask hitMask(const CompareImage& groundTruth);

// What noiseInteriorMask keeps, as the valid mask's meaning.
extern const char* const kNoiseInteriorMeaning;

// How far (pixels) a silhouette reaches into its neighbours: a sample of the Gaussian pixel
// filter (sigma 0.5 px) lands up to about 3 sigma = 1.5 px from its pixel's centre.
inline constexpr int kNoiseInteriorReach = 2;

// The pixels the metrics count: the inside of noise-textured surfaces. Every pixel within
// kNoiseInteriorReach of it (a 5 x 5 block) was hit by every ground-truth sample, read a noise
// texture (footprint.radii > 0, when the image has that layer), and has a normal within about
// 25 degrees of its own; that leaves out the sky and the silhouettes, whose geometric aliasing
// no texture filter addresses (and whose jittered samples reach that far).
// Throws std::invalid_argument when the ground truth's alpha or normal layer is not w x h.
PixelMask noiseInteriorMask(const CompareImage& groundTruth, int width, int height);

// Footprint classes in kernel radii r of the noise read at the first hit (the footprint.radii
// layer: major axis of sigma_p J). A pixel (2 sigma_p) reaches the Nyquist limit when the
// footprint passes a quarter period: 0.2 r for the library's default F0 = 1.25 a, 0.08 r for
// the default scene's ground (F0 = 3.1 a). Below 0.05 r the noise is well sampled for both;
// from 0.2 r on, unfiltered sampling aliases for both (docs/compare-manifest.md).
inline constexpr double kFootprintSmallBelow = 0.05;
inline constexpr double kFootprintLargeFrom = 0.2;

// The images' one with a footprint layer and the fewest samples (nullptr when none has one):
// the masks are read from it.
const CompareImage* footprintSource(std::span<const CompareImage> images);

// The masks small, medium and large within `valid`, from each pixel's footprint radius (the
// footprint.radii layer: the whole pixel's, whatever the render's sample count). Pixels without
// a footprint are in none.
std::vector<NamedMask> footprintMasks(std::span<const float> radii,
                                      std::span<const std::uint8_t> valid);

// The pixels whose label is `band` (labels as quantileBands gives them).
PixelMask bandMask(std::span<const int> labels, int band);

// The mask as a single-channel float EXR (channel Y, 1 or 0; the report counts a pixel where it
// is > 0.5), with `meaning`, when not empty, in the header as gabortrace:mask. Atomic; throws
// std::runtime_error naming the file.
void writeMaskExr(const std::filesystem::path& path, std::span<const std::uint8_t> mask, int width,
                  int height, const std::string& meaning = "");

}  // namespace gabortrace
