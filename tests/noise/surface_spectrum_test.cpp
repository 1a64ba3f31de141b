// On a plane, anisotropic surface noise oriented by a constant field is 2D anisotropic Gabor
// noise in the plane's coordinates (t along the field's tangential part, b = n x t): the same
// spectral peak at +-F = +-F0 (cos w0, sin w0). Measured on periodograms of tiles sampled in the
// plane, beside tiles of the 2D noise with the same parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <glm/glm.hpp>

#include "gabor/noise.h"
#include "gabor/spectrum.h"
#include "gabor/surface_noise.h"
#include "surface_test_util.h"

namespace gabor::test {
namespace {

constexpr int kSide = 128;
constexpr double kSpacing = 4.0;  // noise units per sample: Nyquist 0.125 > F0 = 0.0625
constexpr int kTiles = 6;

// The periodogram averaged over tiles (Bartlett): one tile's is exponentially distributed in
// every bin, too noisy to locate a peak on.
// fill(seed, tile) samples one tile of the noise with that seed, row-major.
template <class Fill>
SpectrumImage averagedSpectrum(Fill&& fill) {
    SpectrumImage sum;
    std::vector<float> tile(static_cast<std::size_t>(kSide) * kSide);
    for (int t = 0; t < kTiles; ++t) {
        fill(1u + 7919u * static_cast<std::uint32_t>(t), tile);
        SpectrumImage s = measureSpectrum(tile, kSide, kSide, 1.0 / kSpacing);
        if (t == 0) {
            sum = std::move(s);
            continue;
        }
        for (std::size_t k = 0; k < s.density.size(); ++k) sum.density[k] += s.density[k];
    }
    return sum;
}

// The peak: the bin of largest power after a 5 x 5 box blur, refined to the power-weighted
// centroid of the bins within 3 standard deviations of the Gabor peak's width (a / (2 sqrt pi)
// cycles per unit, 7 bins here) around it. Returns a frequency.
glm::dvec2 peak(const SpectrumImage& s, double a) {
    int bi = 0, bj = 0;
    double best = -1.0;
    for (int j = 2; j < s.height - 2; ++j) {
        for (int i = 2; i < s.width - 2; ++i) {
            double v = 0.0;
            for (int dj = -2; dj <= 2; ++dj) {
                for (int di = -2; di <= 2; ++di) v += s.at(i + di, j + dj);
            }
            if (v > best) {
                best = v;
                bi = i;
                bj = j;
            }
        }
    }
    const double width = a / (2.0 * std::sqrt(std::numbers::pi)) / s.binWidth.x;
    const int R = static_cast<int>(std::ceil(3.0 * width));
    glm::dvec2 centroid(0.0);
    double total = 0.0;
    for (int j = std::max(0, bj - R); j <= std::min(s.height - 1, bj + R); ++j) {
        for (int i = std::max(0, bi - R); i <= std::min(s.width - 1, bi + R); ++i) {
            if ((i - bi) * (i - bi) + (j - bj) * (j - bj) > R * R) continue;
            centroid += s.at(i, j) * s.frequency(i, j);
            total += s.at(i, j);
        }
    }
    return centroid / total;
}

// Distance from f to the nearer of +-F, in bins.
double binsFrom(glm::dvec2 f, glm::dvec2 F, double bin) {
    return std::min(glm::length(f - F), glm::length(f + F)) / bin;
}

TEST(SurfaceSpectrum, FixedFieldPeakMatches2DAnisotropicNoise) {
    GaborParams p = surfaceParams(SurfaceMode::Anisotropic);  // w0 = 30 degrees
    const glm::dvec2 F = p.F0 * glm::dvec2(std::cos(p.w0), std::sin(p.w0));
    const glm::dvec3 field(0.2, 1.0, -0.4);
    const PlaneBasis f = planeBasis(glm::dvec3(0.5, -0.3, 0.81), field);
    const glm::dvec3 origin(-311.0, 95.0, 402.0);
    using Tile = std::vector<float>;
    const SpectrumImage surface = averagedSpectrum([&](std::uint32_t seed, Tile& tile) {
        GaborParams q = p;
        q.seed = seed;
        const SurfaceNoise noise(q);
        for (int j = 0; j < kSide; ++j) {
            for (int i = 0; i < kSide; ++i) {
                const glm::dvec3 x = origin + kSpacing * (double(i) * f.t + double(j) * f.b);
                tile[static_cast<std::size_t>(j) * kSide + i] =
                    noise.evaluate({glm::vec3(x), glm::vec3(f.n), glm::vec3(field)});
            }
        }
    });
    const SpectrumImage plane = averagedSpectrum([&](std::uint32_t seed, Tile& tile) {
        GaborParams q = p;
        q.seed = seed;
        const GaborNoise noise(q);
        for (int j = 0; j < kSide; ++j) {
            for (int i = 0; i < kSide; ++i) {
                tile[static_cast<std::size_t>(j) * kSide + i] =
                    noise.evaluate(glm::vec2(kSpacing * i - 200.0, kSpacing * j + 60.0));
            }
        }
    });
    const double bin = surface.binWidth.x;
    const glm::dvec2 ps = peak(surface, p.a), pp = peak(plane, p.a);
    std::printf("  F = (%.5f, %.5f); surface peak (%.5f, %.5f), %.2f bins off; 2D peak (%.5f, "
                "%.5f), %.2f bins off (bin %.5f)\n",
                F.x, F.y, ps.x, ps.y, binsFrom(ps, F, bin), pp.x, pp.y, binsFrom(pp, F, bin), bin);
    EXPECT_LT(binsFrom(ps, F, bin), 1.0);
    EXPECT_LT(binsFrom(pp, F, bin), 1.0);
    // A swapped or mirrored frame would put the peak at (sin w0, cos w0) F0 or (cos, -sin) F0:
    // 11 and 15 bins away.
    EXPECT_GT(binsFrom(glm::dvec2(F.y, F.x), F, bin), 5.0);
}

}  // namespace
}  // namespace gabor::test
