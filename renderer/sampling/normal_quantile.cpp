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

float fastInverseNormalCdf(float u) {
    // erfinv(x) = x p(w), x = 2u - 1, w = -log(1 - x^2); 1 - x^2 = 4u(1 - u) without the
    // cancellation near the tails.
    const float x = 2.0f * u - 1.0f;
    float w = -std::log(4.0f * u * (1.0f - u));
    float p;
    if (w < 5.0f) {
        w -= 2.5f;
        p = 2.81022636e-08f;
        p = 3.43273939e-07f + p * w;
        p = -3.5233877e-06f + p * w;
        p = -4.39150654e-06f + p * w;
        p = 0.00021858087f + p * w;
        p = -0.00125372503f + p * w;
        p = -0.00417768164f + p * w;
        p = 0.246640727f + p * w;
        p = 1.50140941f + p * w;
    } else {
        w = std::sqrt(w) - 3.0f;
        p = -0.000200214257f;
        p = 0.000100950558f + p * w;
        p = 0.00134934322f + p * w;
        p = -0.00367342844f + p * w;
        p = 0.00573950773f + p * w;
        p = -0.0076224613f + p * w;
        p = 0.00943887047f + p * w;
        p = 1.00167406f + p * w;
        p = 2.83297682f + p * w;
    }
    return std::numbers::sqrt2_v<float> * p * x;
}

glm::vec2 squareToSeparableGaussian(glm::vec2 u) {
    // Sobol' and hashed samplers return [0, 1) with 24 bits: 0 is the only value without a
    // finite quantile, and it stands for its cell [0, 2^-24).
    const auto quantile = [](float v) { return fastInverseNormalCdf(std::max(v, 0x1p-25f)); };
    return {quantile(u.x), quantile(u.y)};
}

}  // namespace gabortrace
