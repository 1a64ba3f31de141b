// The lookup tables of the glTF BSDF's GGX lobes: directional albedo split by Fresnel (for the
// Kulla-Conty compensation and the dielectric's albedo scaling) and the least-variance share of
// visible-normal samples. Computing them is seconds of Monte Carlo, so they ship as data
// (ggx_tables_data.cpp) and no process pays for them at start-up; a test recomputes them.
#pragma once

#include <array>
#include <string>

namespace gabortrace::ggx {

// Albedo tables: rows cos(theta_o) at bin centres, columns roughness from 0 to 1 (bin edges).
inline constexpr int kMuBins = 32;
inline constexpr int kRoughBins = 32;
// Share tables: the same layout, coarser.
inline constexpr int kShareMuBins = 16;
inline constexpr int kShareRoughBins = 16;

struct GgxTables {
    // E(f0) = f0 (a - b) + b: a = E[G2/G1], b = E[G2/G1 (1 - v.h)^5] under visible normals.
    std::array<float, kMuBins * kRoughBins> a{}, b{};
    // Their cosine-weighted means over cos(theta_o), per roughness.
    std::array<float, kRoughBins> aAvg{}, bAvg{};
    // The visible-normal share of a white metal (with its compensation lobe) and of the
    // dielectric layer (f0 = 0.04).
    std::array<float, kShareMuBins * kShareRoughBins> metalShare{}, dielectricShare{};
};

// The shipped tables (ggx_tables_data.cpp).
const GgxTables& shippedTables();

// What the shipped tables hold, computed from scratch (stratified, with fixed hashes, so the
// result is reproducible up to the compiler's floating-point choices).
GgxTables computeTables();

// Source text of ggx_tables_data.cpp for `tables` (every float with 9 significant digits, which
// reads back to the same float).
std::string tablesSource(const GgxTables& tables);

// E(f0) = f0 (a - b) + b at one cos(theta_o) and roughness: one lookup serves every f0.
struct AlbedoTerms {
    float a = 0.0f, b = 0.0f;
    float at(float f0) const { return f0 * (a - b) + b; }
};

// Bilinear lookups of one table, clamped at its edges.
AlbedoTerms albedoTerms(const GgxTables& tables, float cosThetaO, float roughness);
float directionalAlbedo(const GgxTables& tables, float cosThetaO, float roughness, float f0);
float averageAlbedo(const GgxTables& tables, float roughness, float f0);
float visibleNormalShare(const GgxTables& tables, float cosThetaO, float roughness, bool metal);

}  // namespace gabortrace::ggx
