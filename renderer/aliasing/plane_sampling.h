// Sub-pixel samples of the Gaussian pixel filter, as `gabortrace plane` draws them for its
// supersampled images: a low-discrepancy point set, randomly shifted, mapped through the
// inverse normal CDF, so n samples are n draws from N(0, sigma^2 I), spread evenly. The same
// offsets serve every pixel of an image, as a renderer without per-pixel jitter samples: each
// sub-sample is a regular grid, so aliasing shows as the moire it is rather than as noise.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "sampling/normal_quantile.h"  // inverseNormalCdf, which the offsets map through

namespace gabortrace {

// The n sample offsets (pixels) from a pixel's centre: the Hammersley set ((k + 1/2) / n,
// radical inverse of k in base 2) shifted modulo 1 by a random vector drawn from the seed (a
// Cranley-Patterson rotation: unbiased for every n; for n a power of 2 every elementary dyadic
// box holds its share of points), each coordinate mapped through Phi^-1 and scaled by sigma.
// n = 1 gives one random draw of the Gaussian. Depends only on (n, seed).
std::vector<glm::dvec2> pixelFilterOffsets(int n, std::uint32_t seed, double sigma);

}  // namespace gabortrace
