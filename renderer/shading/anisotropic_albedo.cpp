#include "shading/anisotropic_albedo.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "sampling/sampler.h"
#include "sampling/sampling.h"
#include "shading/bsdf.h"

namespace gabortrace::ggx {
namespace {

constexpr int kMu = 16;     // cos(theta) at bin centres
constexpr int kPhi = 16;    // azimuth over [0, pi/2] at bin centres
constexpr int kRough = 12;  // sqrt(alpha) from 0 to 1, edges
constexpr int kStrata = 12;

struct Table {
    std::vector<float> a, b;
    int at(int i, int j, int t, int s) const { return ((i * kPhi + j) * kRough + t) * kRough + s; }
};

float roughnessNode(int k) {
    return static_cast<float>(k) / (kRough - 1);
}

const Table& table() {
    static const Table t = [] {
        Table out;
        out.a.resize(kMu * kPhi * kRough * kRough);
        out.b.resize(out.a.size());
        // Swapping the two roughnesses turns the lobe by a quarter turn, which maps the azimuth
        // centres onto each other: half the entries are the others'.
        for (int i = 0; i < kMu; ++i)
            for (int j = 0; j < kPhi; ++j)
                for (int r = 0; r < kRough; ++r)
                    for (int s = 0; s <= r; ++s) {
                        const float mu = (static_cast<float>(i) + 0.5f) / kMu;
                        const float phi = (static_cast<float>(j) + 0.5f) * (0.5f * kPi / kPhi);
                        const AlbedoTerms e = integrateAnisotropicAlbedo(
                            mu, phi, alphaFromRoughness(roughnessNode(r)),
                            alphaFromRoughness(roughnessNode(s)), kStrata);
                        for (const int k : {out.at(i, j, r, s), out.at(i, kPhi - 1 - j, s, r)}) {
                            out.a[k] = e.a;
                            out.b[k] = e.b;
                        }
                    }
        return out;
    }();
    return t;
}

// Index and fraction along one axis of nodes: centres (x in bin units less 0.5) or edges.
void locate(float x, int n, int& i0, float& f) {
    x = std::clamp(x, 0.0f, static_cast<float>(n - 1));
    i0 = std::min(static_cast<int>(x), n - 2);
    f = x - static_cast<float>(i0);
}

}  // namespace

AlbedoTerms integrateAnisotropicAlbedo(float mu, float phi, float alphaT, float alphaB,
                                       int strata) {
    const float st = std::sqrt(std::max(0.0f, 1.0f - mu * mu));
    const glm::vec3 wo(st * std::cos(phi), st * std::sin(phi), mu);
    const float lo = lambda(wo, alphaT, alphaB);
    double ea = 0.0, eb = 0.0;
    const std::uint64_t seed = mixBits(static_cast<std::uint64_t>(mu * 1e6f) * 0x9e3779b9ull +
                                       static_cast<std::uint64_t>(phi * 1e6f) * 0x85ebca6bull +
                                       static_cast<std::uint64_t>(alphaT * 1e6f) * 0xc2b2ae35ull +
                                       static_cast<std::uint64_t>(alphaB * 1e6f));
    for (int k = 0; k < strata * strata; ++k) {
        const std::uint64_t bits = mixBits(seed + static_cast<std::uint64_t>(k));
        const glm::vec2 u(
            (static_cast<float>(k % strata) + PixelSampler::toUnit(bits)) / strata,
            (static_cast<float>(k / strata) + PixelSampler::toUnit(mixBits(bits))) / strata);
        const glm::vec3 h = sampleVisibleNormal(wo, alphaT, alphaB, u);
        const float voh = glm::dot(wo, h);
        const glm::vec3 wi = 2.0f * voh * h - wo;
        if (wi.z <= 0.0f || voh <= 0.0f) continue;
        // f cos / pdf of the visible normals: G2 / G1.
        const float w = (1.0f + lo) / (1.0f + lo + lambda(wi, alphaT, alphaB));
        ea += w;
        eb += w * std::pow(1.0f - voh, 5.0f);
    }
    const double n = static_cast<double>(strata) * strata;
    return {static_cast<float>(ea / n), static_cast<float>(eb / n)};
}

AlbedoTerms anisotropicAlbedoTerms(float mu, float phi, float alphaT, float alphaB) {
    const Table& t = table();
    // The lobe is symmetric under x -> -x and y -> -y: fold the azimuth into [0, pi/2].
    float p = std::fmod(std::abs(phi), kPi);
    if (p > 0.5f * kPi) p = kPi - p;
    int i, j, r, s;
    float fi, fj, fr, fs;
    locate(mu * kMu - 0.5f, kMu, i, fi);
    locate(p / (0.5f * kPi) * kPhi - 0.5f, kPhi, j, fj);
    locate(std::sqrt(std::clamp(alphaT, 0.0f, 1.0f)) * (kRough - 1), kRough, r, fr);
    locate(std::sqrt(std::clamp(alphaB, 0.0f, 1.0f)) * (kRough - 1), kRough, s, fs);
    AlbedoTerms out;
    for (int c = 0; c < 16; ++c) {
        const int di = c & 1, dj = (c >> 1) & 1, dr = (c >> 2) & 1, ds = (c >> 3) & 1;
        const float w = (di ? fi : 1.0f - fi) * (dj ? fj : 1.0f - fj) * (dr ? fr : 1.0f - fr) *
                        (ds ? fs : 1.0f - fs);
        const int k = t.at(i + di, j + dj, r + dr, s + ds);
        out.a += w * t.a[k];
        out.b += w * t.b[k];
    }
    return out;
}

}  // namespace gabortrace::ggx
