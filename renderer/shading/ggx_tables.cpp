#include "shading/ggx_tables.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include <glm/geometric.hpp>

#include "sampling/sampler.h"
#include "sampling/sampling.h"
#include "shading/bsdf.h"

namespace gabortrace::ggx {

namespace {

constexpr int kAlbedoStrata = 32;  // kAlbedoStrata^2 stratified samples per albedo entry
constexpr int kShareStrata = 32;
constexpr int kShareCandidates = 21;

// Jittered stratum s of a kStrata x kStrata grid, with a fixed hash so the tables reproduce.
glm::vec2 stratum(std::uint64_t seed, int s, int strata) {
    const std::uint64_t bits = mixBits(seed + static_cast<std::uint64_t>(s));
    return {
        (static_cast<float>(s % strata) + PixelSampler::toUnit(bits)) / static_cast<float>(strata),
        (static_cast<float>(s / strata) + PixelSampler::toUnit(mixBits(bits))) /
            static_cast<float>(strata)};
}

void computeAlbedo(GgxTables& t) {
    for (int j = 0; j < kRoughBins; ++j) {
        const float alpha = alphaFromRoughness(static_cast<float>(j) / (kRoughBins - 1));
        double sumA = 0.0, sumB = 0.0;
        for (int i = 0; i < kMuBins; ++i) {
            const float mu = (static_cast<float>(i) + 0.5f) / kMuBins;
            const glm::vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
            const float lo = lambda(mu, alpha);
            double ea = 0.0, eb = 0.0;
            for (int s = 0; s < kAlbedoStrata * kAlbedoStrata; ++s) {
                const glm::vec2 u = stratum(0x51ed27ull * (i * kRoughBins + j), s, kAlbedoStrata);
                const glm::vec3 h = sampleVisibleNormal(wo, alpha, u);
                const float voh = glm::dot(wo, h);
                const glm::vec3 wi = 2.0f * voh * h - wo;
                if (wi.z <= 0.0f || voh <= 0.0f) continue;
                const float w = (1.0f + lo) / (1.0f + lo + lambda(wi.z, alpha));
                const float c = std::pow(1.0f - voh, 5.0f);
                ea += w;
                eb += w * c;
            }
            const double n = kAlbedoStrata * kAlbedoStrata;
            t.a[i * kRoughBins + j] = static_cast<float>(ea / n);
            t.b[i * kRoughBins + j] = static_cast<float>(eb / n);
            sumA += 2.0 * mu * ea / n / kMuBins;
            sumB += 2.0 * mu * eb / n / kMuBins;
        }
        t.aAvg[j] = static_cast<float>(sumA);
        t.bAvg[j] = static_cast<float>(sumB);
    }
}

double shareCandidate(int k) {
    return static_cast<double>(k) / (kShareCandidates - 1);
}

// The specular lobes' mixture weights, of a white metal (single scattering with Schlick's
// Fresnel of f0 = 1, plus the compensation lobe) or of the dielectric layer (f0 = 0.04, single
// scattering: its diffuse base is sampled by the cosine lobe anyway). For each entry, stratified
// directions from an even mixture m = (p_vndf + p_cos) / 2 estimate the second moment of every
// candidate mixture q at once, M(q) = E_m[g^2 / (p_q m)] with g = f cos and p_q = q p_vndf + (1 -
// q) p_cos; the table keeps the q of least M (the variance is M minus the albedo squared, the
// same for all q). Reads the albedo tables of `t`, so they come first.
void computeShare(GgxTables& t, bool metal) {
    const float f0 = metal ? 1.0f : 0.04f;
    auto& q = metal ? t.metalShare : t.dielectricShare;
    for (int j = 0; j < kShareRoughBins; ++j) {
        const float roughness = static_cast<float>(j) / (kShareRoughBins - 1);
        const float alpha = alphaFromRoughness(roughness);
        const float eAvg = averageAlbedo(t, roughness, 1.0f);
        const float msScale = 1.0f / (kPi * std::max(1.0f - eAvg, 1e-6f));
        for (int i = 0; i < kShareMuBins; ++i) {
            const float mu = (static_cast<float>(i) + 0.5f) / kShareMuBins;
            const glm::vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
            const float eo = directionalAlbedo(t, mu, roughness, 1.0f);
            const float lo = lambda(mu, alpha);
            std::array<double, kShareCandidates> moment{};
            for (int s = 0; s < kShareStrata * kShareStrata; ++s) {
                const glm::vec2 u =
                    stratum(0x3c6ef3ull * (i * kShareRoughBins + j), s, kShareStrata);
                glm::vec3 wi;
                if (s % 2 == 0) {
                    const glm::vec3 h = sampleVisibleNormal(wo, alpha, u);
                    wi = 2.0f * glm::dot(wo, h) * h - wo;
                } else {
                    wi = squareToCosineHemisphere(u);
                }
                if (wi.z <= 0.0f) continue;
                const glm::vec3 h = glm::normalize(wo + wi);
                const float g2 = 1.0f / (1.0f + lo + lambda(wi.z, alpha));
                const float fresnel =
                    f0 + (1.0f - f0) * std::pow(1.0f - std::max(0.0f, glm::dot(wo, h)), 5.0f);
                const float single = fresnel * ndf(h.z, alpha) * g2 / (4.0f * mu);
                const float multiple =
                    metal ? msScale * std::max(0.0f, 1.0f - eo) *
                                std::max(0.0f, 1.0f - directionalAlbedo(t, wi.z, roughness, 1.0f)) *
                                wi.z
                          : 0.0f;
                const double g = single + multiple;
                const double pv = reflectionPdf(wo, wi, alpha), pc = cosineHemispherePdf(wi.z);
                const double m = 0.5 * (pv + pc);
                for (int k = 0; k < kShareCandidates; ++k) {
                    const double qk = shareCandidate(k);
                    moment[k] += g * g / ((qk * pv + (1.0 - qk) * pc) * m);
                }
            }
            int best = kShareCandidates - 1;
            for (int k = 0; k < kShareCandidates; ++k) {
                if (moment[k] < moment[best]) best = k;
            }
            q[i * kShareRoughBins + j] = static_cast<float>(shareCandidate(best));
        }
    }
}

// Bilinear in cos(theta_o) (bin centres) and roughness (bin edges) of a row-major table.
template <int MuBins, int RoughBins>
float lerpTable(const std::array<float, MuBins * RoughBins>& t, float mu, float roughness) {
    const float x = std::clamp(mu * MuBins - 0.5f, 0.0f, MuBins - 1.0f);
    const float y = std::clamp(roughness, 0.0f, 1.0f) * (RoughBins - 1);
    const int x0 = std::min(static_cast<int>(x), MuBins - 2);
    const int y0 = std::min(static_cast<int>(y), RoughBins - 2);
    const float fx = x - x0, fy = y - y0;
    auto at = [&](int i, int j) { return t[i * RoughBins + j]; };
    return (1 - fx) * ((1 - fy) * at(x0, y0) + fy * at(x0, y0 + 1)) +
           fx * ((1 - fy) * at(x0 + 1, y0) + fy * at(x0 + 1, y0 + 1));
}

float lerpAverage(const std::array<float, kRoughBins>& t, float roughness) {
    const float y = std::clamp(roughness, 0.0f, 1.0f) * (kRoughBins - 1);
    const int y0 = std::min(static_cast<int>(y), kRoughBins - 2);
    const float fy = y - y0;
    return (1 - fy) * t[y0] + fy * t[y0 + 1];
}

template <std::size_t N>
void writeArray(std::ostringstream& out, const char* name, const std::array<float, N>& values) {
    out << "    // " << name << "\n    {{";
    for (std::size_t i = 0; i < N; ++i) {
        char text[32];
        std::snprintf(text, sizeof text, "%#.9gf,", static_cast<double>(values[i]));
        out << (i % 6 == 0 ? "\n        " : " ") << text;
    }
    out << "\n    }},\n";
}

}  // namespace

GgxTables computeTables() {
    GgxTables t;
    computeAlbedo(t);
    computeShare(t, /*metal=*/true);
    computeShare(t, /*metal=*/false);
    return t;
}

std::string tablesSource(const GgxTables& t) {
    std::ostringstream out;
    out << "// The GGX tables of ggx_tables.h as computeTables() gives them; do not edit. Written\n"
           "// by the test GgxTables.ShippedTablesAreTheComputedOnes when they differ.\n"
           "// clang-format off\n"
           "#include \"shading/ggx_tables.h\"\n\n"
           "namespace gabortrace::ggx {\n\n"
           "namespace {\n"
           "constexpr GgxTables kShipped = {\n";
    writeArray(out, "a", t.a);
    writeArray(out, "b", t.b);
    writeArray(out, "aAvg", t.aAvg);
    writeArray(out, "bAvg", t.bAvg);
    writeArray(out, "metalShare", t.metalShare);
    writeArray(out, "dielectricShare", t.dielectricShare);
    out << "};\n}  // namespace\n\n"
           "const GgxTables& shippedTables() {\n    return kShipped;\n}\n\n"
           "}  // namespace gabortrace::ggx\n";
    return out.str();
}

AlbedoTerms albedoTerms(const GgxTables& t, float cosThetaO, float roughness) {
    return {lerpTable<kMuBins, kRoughBins>(t.a, cosThetaO, roughness),
            lerpTable<kMuBins, kRoughBins>(t.b, cosThetaO, roughness)};
}

float directionalAlbedo(const GgxTables& t, float cosThetaO, float roughness, float f0) {
    return albedoTerms(t, cosThetaO, roughness).at(f0);
}

float averageAlbedo(const GgxTables& t, float roughness, float f0) {
    const float a = lerpAverage(t.aAvg, roughness);
    const float b = lerpAverage(t.bAvg, roughness);
    return f0 * (a - b) + b;
}

float visibleNormalShare(const GgxTables& t, float cosThetaO, float roughness, bool metal) {
    return lerpTable<kShareMuBins, kShareRoughBins>(metal ? t.metalShare : t.dielectricShare,
                                                    cosThetaO, roughness);
}

}  // namespace gabortrace::ggx
