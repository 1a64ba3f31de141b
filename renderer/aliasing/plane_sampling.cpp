#include "aliasing/plane_sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "gabor/random.h"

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
double unit(std::uint32_t h) { return static_cast<double>(h) * 0x1p-32; }

}  // namespace

double inverseNormalCdf(double p) {
    if (!(p >= 0.0 && p <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
    if (p == 0.0) return -std::numeric_limits<double>::infinity();
    if (p == 1.0) return std::numeric_limits<double>::infinity();
    // Solve on the lower tail q = min(p, 1 - p), where Phi(x) = erfc(-x / sqrt 2) / 2 has no
    // cancellation, then mirror.
    const double q = std::min(p, 1.0 - p);
    // Abramowitz & Stegun 26.2.23 (error below 4.5e-4) as the start.
    const double t = std::sqrt(-2.0 * std::log(q));
    double x = -(t - (2.515517 + t * (0.802853 + t * 0.010328)) /
                         (1.0 + t * (1.432788 + t * (0.189269 + t * 0.001308))));
    // Halley's method on f(x) = Phi(x) - q: x -= e / (1 + x e / 2), e = f / phi(x). Cubic
    // convergence takes the start's 1e-4 to double precision in two steps; a third is cheap.
    for (int k = 0; k < 3; ++k) {
        const double f = 0.5 * std::erfc(-x / std::numbers::sqrt2) - q;
        const double e = f * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
        x -= e / (1.0 + 0.5 * x * e);
    }
    return p < 0.5 ? x : -x;
}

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
