// Sub-pixel samples of the Gaussian pixel filter, as `gabortrace plane` draws them for its
// supersampled images: a low-discrepancy point set shifted per pixel and mapped through the
// inverse normal CDF, so n samples are n draws from N(0, sigma^2 I), spread evenly. Each pixel's
// samples depend only on (pixel, n, seed): images are identical for any thread count.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

namespace gabortrace {

// Phi^-1(p), the standard normal quantile, for p in (0, 1), to about 1e-14 (a rational start
// refined by Halley steps on erfc); -inf / +inf at 0 / 1, NaN outside [0, 1].
double inverseNormalCdf(double p);

// Offsets (pixels) of the n samples of pixel (i, j) from its centre: the Hammersley set
// ((k + 1/2) / n, radical inverse of k in base 2) shifted modulo 1 by a per-pixel random
// vector (a Cranley-Patterson rotation: unbiased for every n; for n a power of 2 every
// elementary dyadic box holds its share of points), each coordinate mapped through Phi^-1 and
// scaled by sigma. n = 1 gives one random draw of the Gaussian. `out` is resized to n.
void pixelFilterOffsets(int i, int j, int n, std::uint32_t seed, double sigma,
                        std::vector<glm::dvec2>& out);

}  // namespace gabortrace
