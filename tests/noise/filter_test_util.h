// Independent references for the filtered-noise tests: an untruncated unfiltered noise built
// from the same impulses (what the closed-form filtered kernel filters), and the noise modes.
#pragma once

#include <cmath>
#include <stdexcept>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

#include "gabor/filter.h"
#include "gabor/noise.h"
#include "gabor/params.h"

namespace gabor::test {

inline GaborParams filterTestParams(NoiseType type) {
    GaborParams p;
    p.type = type;
    p.w0 = 0.5;
    if (type == NoiseType::BandLimited) {
        p.F0Min = 0.03;
        p.F0Max = 0.09;
        p.w0Min = 0.2;
        p.w0Max = 2.5;
    }
    return p;
}

// sum_i w_i K exp(-pi a^2 |d|^2) cos(2 pi F_i . d) over every impulse within 2.5 r of y, with
// no 5% cut: the kernel is below 1e-8 K beyond 2.5 r, so this is the untruncated noise to that
// accuracy. The cells of a square around `centre` are generated once, since a Monte Carlo
// average revisits the same few; points must stay `reach` noise units from it.
class UntruncatedNoise {
public:
    UntruncatedNoise(const GaborNoise& noise, glm::dvec2 centre, double reach)
        : noise_(noise),
          origin_(glm::floor(centre / static_cast<double>(noise.radius()))),
          half_(static_cast<int>(std::ceil(reach / noise.radius())) + 4),
          cells_(static_cast<std::size_t>(2 * half_ + 1) * (2 * half_ + 1)) {
        for (int j = -half_; j <= half_; ++j) {
            for (int i = -half_; i <= half_; ++i) {
                noise_.cellImpulses(origin_ + glm::ivec2(i, j), cells_[index(i, j)]);
            }
        }
    }

    double operator()(glm::dvec2 y) const {
        const double r = noise_.radius(), a = noise_.params().a;
        const double piA2 = std::numbers::pi * a * a, twoPi = 2.0 * std::numbers::pi;
        const glm::ivec2 c = glm::ivec2(glm::floor(y / r)) - origin_;
        double sum = 0.0;
        for (int j = c.y - 3; j <= c.y + 3; ++j) {
            for (int i = c.x - 3; i <= c.x + 3; ++i) {
                if (std::abs(i) > half_ || std::abs(j) > half_) {
                    throw std::out_of_range("UntruncatedNoise: point beyond the cached cells");
                }
                const CellImpulses& imp = cells_[index(i, j)];
                const glm::dvec2 corner = r * glm::dvec2(origin_ + glm::ivec2(i, j));
                for (int k = 0; k < imp.count; ++k) {
                    const glm::dvec2 d = y - corner - r * glm::dvec2(imp.u[k], imp.v[k]);
                    const double d2 = glm::dot(d, d);
                    if (d2 > 6.25 * r * r) continue;
                    sum += imp.weight[k] * std::exp(-piA2 * d2) *
                           std::cos(twoPi * (imp.fx[k] * d.x + imp.fy[k] * d.y));
                }
            }
        }
        return noise_.params().K * sum;
    }

private:
    std::size_t index(int i, int j) const {
        return static_cast<std::size_t>(j + half_) * (2 * half_ + 1) + (i + half_);
    }

    const GaborNoise& noise_;
    glm::ivec2 origin_;
    int half_;
    std::vector<CellImpulses> cells_;
};

// Options under which filtered evaluation is the untruncated closed form (to 1e-9 of K).
inline FilterOptions untruncatedOptions() {
    FilterOptions o;
    o.relativeCut = 1e-9;
    o.minAmplitude = 1e-9;
    return o;
}

}  // namespace gabor::test
