#include "shading/coat_compensation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "sampling/sampler.h"
#include "shading/bsdf.h"

namespace gabortrace::coat {
namespace {

constexpr int kLossMuBins = 16;
constexpr int kLossRoughBins = 12;  // base and coat roughness, 0 to 1 at bin edges
constexpr int kLossSamples = 256;

struct LossTable {
    std::array<float, kLossMuBins * kLossRoughBins * kLossRoughBins> loss{};
    std::array<float, kLossRoughBins * kLossRoughBins> average{};
    LossTable() {
        for (int j = 0; j < kLossRoughBins; ++j) {
            for (int k = 0; k < kLossRoughBins; ++k) {
                const float base = static_cast<float>(j) / (kLossRoughBins - 1);
                const float coatR = static_cast<float>(k) / (kLossRoughBins - 1);
                double mean = 0.0;
                for (int i = 0; i < kLossMuBins; ++i) {
                    const float mu = (i + 0.5f) / kLossMuBins;
                    const double l = integrateMetalLoss(mu, base, coatR, kLossSamples);
                    loss[(i * kLossRoughBins + j) * kLossRoughBins + k] = static_cast<float>(l);
                    mean += 2.0 * mu * l / kLossMuBins;
                }
                average[j * kLossRoughBins + k] = static_cast<float>(mean);
            }
        }
    }
};

const LossTable& table() {
    static const LossTable t;
    return t;
}

// Bin coordinate of a roughness, and its lower bin and weight.
void roughBin(float r, int& j, float& f) {
    const float y = std::clamp(r, 0.0f, 1.0f) * (kLossRoughBins - 1);
    j = std::min(static_cast<int>(y), kLossRoughBins - 2);
    f = y - j;
}

}  // namespace

double integrateMetalLoss(float cosThetaO, float baseRoughness, float coatRoughness, int n) {
    const float mu = std::clamp(cosThetaO, 1e-4f, 1.0f);
    const glm::vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
    const GltfBsdf metal(glm::vec3(1.0f), 1.0f, baseRoughness);  // no coat: no recursion here
    const float eo = ggx::directionalAlbedo(mu, coatRoughness, 0.04f);
    double sum = 0.0;
    for (int s = 0; s < n; ++s) {
        // Fixed numbers, so the table is the same in every process.
        PixelSampler rng(41, 7, static_cast<std::uint32_t>(s), 13);
        const BsdfSample bs = metal.sample(wo, rng.next2D());
        if (!bs.valid) continue;
        const float ei = ggx::directionalAlbedo(bs.wi.z, coatRoughness, 0.04f);
        sum += bs.weight.g * std::max(0.0f, ei - eo);
    }
    return sum / n;
}

float metalLoss(float cosThetaO, float baseRoughness, float coatRoughness) {
    const LossTable& t = table();
    const float x = std::clamp(cosThetaO * kLossMuBins - 0.5f, 0.0f, kLossMuBins - 1.0f);
    const int i = std::min(static_cast<int>(x), kLossMuBins - 2);
    const float fx = x - i;
    int j, k;
    float fy, fz;
    roughBin(baseRoughness, j, fy);
    roughBin(coatRoughness, k, fz);
    const auto at = [&](int a, int b, int c) {
        return t.loss[(a * kLossRoughBins + b) * kLossRoughBins + c];
    };
    float out = 0.0f;
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
            for (int c = 0; c < 2; ++c)
                out += (a ? fx : 1 - fx) * (b ? fy : 1 - fy) * (c ? fz : 1 - fz) *
                       at(i + a, j + b, k + c);
    return out;
}

float metalLossAverage(float baseRoughness, float coatRoughness) {
    const LossTable& t = table();
    int j, k;
    float fy, fz;
    roughBin(baseRoughness, j, fy);
    roughBin(coatRoughness, k, fz);
    const auto at = [&](int b, int c) { return t.average[b * kLossRoughBins + c]; };
    return (1 - fy) * ((1 - fz) * at(j, k) + fz * at(j, k + 1)) +
           fy * ((1 - fz) * at(j + 1, k) + fz * at(j + 1, k + 1));
}

}  // namespace gabortrace::coat
