#include "gabor/noise.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/common.hpp>

#include "filtered_noise_internal.h"  // usablePoint
#include "gabor/random.h"
#include "window.h"

namespace gabor {

double kernelRadius(double a) {
    return std::sqrt(-std::log(0.05) / std::numbers::pi) / a;
}

GaborNoise::GaborNoise(const GaborParams& params) : params_(params) {
    if (std::string error = validateParams(params); !error.empty()) {
        throw std::invalid_argument(error);
    }
    const double r = kernelRadius(params.a);
    radius_ = static_cast<float>(r);
    density_ = params.impulsesPerKernel / (std::numbers::pi * r * r);
    meanPerCell_ = density_ * r * r;  // = impulses per kernel / pi
    expMinusMean_ = std::exp(-meanPerCell_);
    // Poisson tail: P(count > mean + 12 sqrt(mean) + 16) is far below 1e-20.
    maxPerCell_ = static_cast<int>(std::ceil(meanPerCell_ + 12.0 * std::sqrt(meanPerCell_) + 16.0));
}

void GaborNoise::cellImpulses(glm::ivec2 cell, CellImpulses& out) const {
    Lcg rng(cellSeed2D(cell.x, cell.y, params_.seed, params_.seeding));
    const int n = rng.poisson(expMinusMean_, maxPerCell_);
    out.u.resize(n);
    out.v.resize(n);
    out.weight.resize(n);
    out.fx.resize(n);
    out.fy.resize(n);
    out.count = n;
    const float twoPi = 2.0f * std::numbers::pi_v<float>;
    const auto F0 = static_cast<float>(params_.F0);
    const auto w0 = static_cast<float>(params_.w0);
    for (int i = 0; i < n; ++i) {
        out.u[i] = rng.uniform();
        out.v[i] = rng.uniform();
        out.weight[i] = rng.uniform(-1.0f, 1.0f);
        float f = F0, w = w0;
        switch (params_.type) {
            case NoiseType::Anisotropic:
                break;
            case NoiseType::Isotropic:
                w = rng.uniform(0.0f, twoPi);
                break;
            case NoiseType::BandLimited:
                f = rng.uniform(static_cast<float>(params_.F0Min),
                                static_cast<float>(params_.F0Max));
                w = rng.uniform(static_cast<float>(params_.w0Min),
                                static_cast<float>(params_.w0Max));
                break;
        }
        out.fx[i] = f * std::cos(w);
        out.fy[i] = f * std::sin(w);
    }
}

float GaborNoise::evaluateScalar(glm::vec2 x) const {
    if (!usablePoint(x, radius_)) return 0.0f;  // as evaluate
    const float r = radius_;
    const glm::vec2 xc = x / r;
    const glm::vec2 base = glm::floor(xc);
    const glm::vec2 frac = xc - base;
    const glm::ivec2 cell(base);
    const float r2 = r * r;
    const float piA2 = std::numbers::pi_v<float> * static_cast<float>(params_.a * params_.a);
    const float twoPi = 2.0f * std::numbers::pi_v<float>;
    const bool smooth = detail::smoothWindow(params_);
    const float invR2 = 1.0f / r2;
    CellImpulses impulses;
    float sum = 0.0f;
    for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
            cellImpulses(cell + glm::ivec2(di, dj), impulses);
            for (int i = 0; i < impulses.count; ++i) {
                const float dx = (frac.x - static_cast<float>(di) - impulses.u[i]) * r;
                const float dy = (frac.y - static_cast<float>(dj) - impulses.v[i]) * r;
                const float d2 = dx * dx + dy * dy;
                if (d2 >= r2) continue;
                float envelope = std::exp(-piA2 * d2);
                if (smooth) {
                    const float m = detail::windowComplement(d2 * invR2);
                    envelope *= m * m;
                }
                sum += impulses.weight[i] * envelope *
                       std::cos(twoPi * (impulses.fx[i] * dx + impulses.fy[i] * dy));
            }
        }
    }
    return static_cast<float>(params_.K) * sum;
}

}  // namespace gabor
