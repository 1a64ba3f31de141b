// The error of a path-traced image against its ground truth split into what the texture and
// what the lighting contribute, so that an experiment can show the texture filter's gain where
// the lighting's Monte Carlo noise would hide it in the total.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace gabortrace {

// Per pixel and channel, with albedo a (the first-hit base colour layer) and beauty I = a s:
//   I - G = (a_i - a_g) s_g + a_i (s_i - s_g),
// the texture part first, the lighting part second (s_g = G / a_g, and where the ground truth's
// albedo is below 1e-4 everything is lighting). The parts add up to the error exactly; that
// they are the texture's and the lighting's holds to first order, since a pixel's beauty is the
// mean of albedo x shading over its samples, not the product of their means.
struct ErrorSplit {
    double textureRmse = 0.0;   // NaN when the region is empty
    double lightingRmse = 0.0;  // NaN when the region is empty
    std::size_t pixels = 0;
};

// Interleaved RGB of the image and of the ground truth, with their albedo layers (all of one
// size), over the pixels where `region` is non-zero (every pixel when it is empty).
ErrorSplit textureLightingSplit(std::span<const float> rgb, std::span<const float> albedo,
                                std::span<const float> gtRgb, std::span<const float> gtAlbedo,
                                std::span<const std::uint8_t> region);

}  // namespace gabortrace
