#include "sampling/normal_quantile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace gabortrace {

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

glm::vec2 squareToSeparableGaussian(glm::vec2 u) {
    // The smallest positive float keeps Phi^-1 finite (about -14.6 sigma at 2^-149; a sampler
    // that returns exact zeros does so once per 2^32 draws at most).
    const auto quantile = [](float x) {
        return static_cast<float>(
            inverseNormalCdf(std::max(x, std::numeric_limits<float>::denorm_min())));
    };
    return {quantile(u.x), quantile(u.y)};
}

}  // namespace gabortrace
