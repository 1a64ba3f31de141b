// Test helpers for BSDFs: a direction from (cos theta, phi), and a midpoint rule over the
// hemisphere with nodes concentrated toward the pole, where narrow GGX lobes live.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/vec3.hpp>

namespace gabortrace::test {

inline glm::vec3 direction(float cosTheta, float phi) {
    const float s = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
    return {s * std::cos(phi), s * std::sin(phi), cosTheta};
}

// Integrates g(wi) over the hemisphere with a stratified midpoint rule in (cos theta, phi),
// denser near grazing and normal incidence where the GGX lobe is sharp.
template <typename G>
double integrateHemisphere(G&& g, int nMu = 1024, int nPhi = 512) {
    double sum = 0.0;
    for (int i = 0; i < nMu; ++i) {
        // mu = t^2 concentrates nodes near the pole where narrow lobes live.
        const double t0 = static_cast<double>(i) / nMu, t1 = static_cast<double>(i + 1) / nMu;
        const double mu = 0.25 * (t0 + t1) * (t0 + t1);
        const double dmu = t1 * t1 - t0 * t0;
        for (int j = 0; j < nPhi; ++j) {
            const double phi = 2.0 * M_PI * (j + 0.5) / nPhi;
            sum += g(direction(static_cast<float>(1.0 - mu), static_cast<float>(phi))) * dmu *
                   (2.0 * M_PI / nPhi);
        }
    }
    return sum;
}

}  // namespace gabortrace::test
