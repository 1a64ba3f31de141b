#include "aliasing/plane_sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "gabor/random.h"
#include "sampling/normal_quantile.h"

namespace gabortrace {
namespace {

// The van der Corput radical inverse in base 2: k's bits mirrored about the binary point.
double radicalInverse2(std::uint32_t k) {
    k = (k << 16) | (k >> 16);
    k = ((k & 0x00ff00ffu) << 8) | ((k & 0xff00ff00u) >> 8);
    k = ((k & 0x0f0f0f0fu) << 4) | ((k & 0xf0f0f0f0u) >> 4);
    k = ((k & 0x33333333u) << 2) | ((k & 0xccccccccu) >> 2);
    k = ((k & 0x55555555u) << 1) | ((k & 0xaaaaaaaau) >> 1);
    return static_cast<double>(k) * 0x1p-32;
}

// Uniform in [0, 1) from 32 hashed bits.
double unit(std::uint32_t h) {
    return static_cast<double>(h) * 0x1p-32;
}

}  // namespace

std::vector<glm::dvec2> pixelFilterOffsets(int n, std::uint32_t seed, double sigma) {
    std::vector<glm::dvec2> out(static_cast<std::size_t>(std::max(n, 0)));
    if (n <= 0) return out;
    // Two independent 32-bit hashes of (n, seed) for the shift.
    const std::uint32_t h1 =
        gabor::mixBits(gabor::mixBits(seed + 0x3c6ef372u) ^ static_cast<std::uint32_t>(n));
    const std::uint32_t h2 = gabor::mixBits(h1 + 0x68e31da4u);
    const double s1 = unit(h1), s2 = unit(h2);
    // Keep Phi^-1 finite: a coordinate of exactly 0 would map to -inf.
    const double lo = 0x1p-40, hi = 1.0 - 0x1p-40;
    for (int k = 0; k < n; ++k) {
        double u = (k + 0.5) / n + s1;
        double v = radicalInverse2(static_cast<std::uint32_t>(k)) + s2;
        u -= std::floor(u);
        v -= std::floor(v);
        out[static_cast<std::size_t>(k)] =
            sigma * glm::dvec2(inverseNormalCdf(std::clamp(u, lo, hi)),
                               inverseNormalCdf(std::clamp(v, lo, hi)));
    }
    return out;
}

}  // namespace gabortrace
