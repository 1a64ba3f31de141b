// The Sobol' sampler's guarantees: each pair of dimensions of one pixel's samples is a
// (0,2)-sequence (every power-of-two prefix puts exactly one point in each elementary interval),
// 1D draws are stratified, other prefixes stay well spread, pixels are decorrelated, and the
// independent kind still gives the hashes it always gave.
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "sampling/sampler.h"
#include "sampling/sobol.h"

namespace gabortrace {
namespace {

// The 2D point of dimensions (d, d+1) of sample `index` at pixel (px, py).
glm::vec2 pointAt(std::uint32_t px, std::uint32_t py, std::uint32_t index, std::uint32_t d,
                  SamplerKind kind = SamplerKind::Sobol, std::uint64_t seed = 1) {
    PixelSampler s(px, py, index, seed, kind);
    s.setDimension(d);
    return s.next2D();
}

// Whether n = 2^m points put exactly one point in every elementary interval of every shape
// 2^a x 2^(m-a).
bool isZeroNet(const std::vector<glm::vec2>& points, int m) {
    for (int a = 0; a <= m; ++a) {
        const int nx = 1 << a, ny = 1 << (m - a);
        std::vector<int> count(static_cast<std::size_t>(nx) * ny, 0);
        for (const glm::vec2& p : points) {
            const int ix = static_cast<int>(p.x * nx), iy = static_cast<int>(p.y * ny);
            if (ix < 0 || ix >= nx || iy < 0 || iy >= ny) return false;
            ++count[static_cast<std::size_t>(iy) * nx + ix];
        }
        for (int c : count) {
            if (c != 1) return false;
        }
    }
    return true;
}

TEST(SobolSampler, EveryPowerOfTwoPrefixOfAPairIsAZeroNet) {
    // The film pair, a vertex's light pair and its BSDF pair, at two pixels and two seeds.
    for (std::uint32_t d : {0u, 5u, 13u, 61u}) {
        for (std::uint64_t seed : {1ull, 77ull}) {
            for (int m = 0; m <= 10; ++m) {
                std::vector<glm::vec2> points;
                for (std::uint32_t i = 0; i < (1u << m); ++i)
                    points.push_back(pointAt(17, 3, i, d, SamplerKind::Sobol, seed));
                EXPECT_TRUE(isZeroNet(points, m))
                    << "dimension " << d << ", seed " << seed << ", 2^" << m << " samples";
            }
        }
    }
}

TEST(SobolSampler, IndependentSamplesAreNotNets) {
    // The test above must be able to fail: hashed points are no (0,m,2)-net.
    int nets = 0;
    for (int m = 4; m <= 8; ++m) {
        std::vector<glm::vec2> points;
        for (std::uint32_t i = 0; i < (1u << m); ++i)
            points.push_back(pointAt(17, 3, i, 0, SamplerKind::Independent));
        nets += isZeroNet(points, m);
    }
    EXPECT_EQ(nets, 0);
}

TEST(SobolSampler, OneDimensionalDrawsAreStratified) {
    for (int m = 0; m <= 12; ++m) {
        std::set<int> strata;
        for (std::uint32_t i = 0; i < (1u << m); ++i) {
            PixelSampler s(5, 9, i, 3);
            s.setDimension(11);
            strata.insert(static_cast<int>(s.next1D() * static_cast<float>(1 << m)));
        }
        EXPECT_EQ(strata.size(), std::size_t{1} << m) << "2^" << m << " samples";
    }
}

TEST(SobolSampler, NonPowerOfTwoPrefixesStaySpread) {
    // 100 samples: the first 64 form a net and the other 36 belong to the next one, so every
    // cell of an 8 x 8 grid holds one or two points (independent points leave some empty).
    for (std::uint32_t d : {0u, 5u}) {
        std::vector<int> count(64, 0);
        for (std::uint32_t i = 0; i < 100; ++i) {
            const glm::vec2 p = pointAt(40, 2, i, d);
            ++count[static_cast<int>(p.y * 8) * 8 + static_cast<int>(p.x * 8)];
        }
        for (int c : count) {
            EXPECT_GE(c, 1);
            EXPECT_LE(c, 2);
        }
    }
}

TEST(SobolSampler, PixelsAreDecorrelated) {
    // The first sample of 4096 pixels: uniform over 16 x 16 cells (chi-square, 255 degrees of
    // freedom; 330 is beyond its 99.9th percentile). A pattern shared by pixels would pile
    // them into one cell.
    std::vector<int> count(256, 0);
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            const glm::vec2 p = pointAt(x, y, 0, 0);
            ++count[static_cast<int>(p.y * 16) * 16 + static_cast<int>(p.x * 16)];
        }
    }
    double chi2 = 0.0;
    for (int c : count)
        chi2 += (c - 16.0) * (c - 16.0) / 16.0;
    EXPECT_LT(chi2, 330.0);
}

TEST(SobolSampler, PairsOfOneSampleAreDecorrelated) {
    // Dimension 0 against dimension 2 over 1024 samples of one pixel: a shared scramble or
    // shuffle would correlate them.
    double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
    const int n = 1024;
    for (int i = 0; i < n; ++i) {
        PixelSampler s(8, 8, static_cast<std::uint32_t>(i), 5);
        s.setDimension(0);
        const float a = s.next2D().x;
        const float b = s.next2D().x;
        sx += a, sy += b, sxy += a * b, sxx += a * a, syy += b * b;
    }
    const double cov = sxy / n - sx / n * sy / n;
    const double corr = cov / std::sqrt((sxx / n - sx / n * sx / n) * (syy / n - sy / n * sy / n));
    EXPECT_LT(std::abs(corr), 0.1);
}

TEST(SobolSampler, DeterministicPerPixelIndexSeedAndDimension) {
    EXPECT_EQ(pointAt(3, 4, 7, 9), pointAt(3, 4, 7, 9));
    EXPECT_NE(pointAt(3, 4, 7, 9), pointAt(4, 4, 7, 9));
    EXPECT_NE(pointAt(3, 4, 7, 9), pointAt(3, 4, 8, 9));
    EXPECT_NE(pointAt(3, 4, 7, 9), pointAt(3, 4, 7, 9, SamplerKind::Sobol, 2));
}

TEST(SobolSampler, IndependentKindKeepsItsHashes) {
    // The independent sampler is the renderer's former one, bit for bit.
    const std::uint64_t seed = 12, px = 31, py = 7, index = 5;
    const std::uint64_t key =
        mixBits(mixBits(mixBits(seed + 0x2545f4914f6cdd1dULL) ^ ((py << 32) | px)) ^ index);
    PixelSampler s(static_cast<std::uint32_t>(px), static_cast<std::uint32_t>(py),
                   static_cast<std::uint32_t>(index), seed, SamplerKind::Independent);
    s.setDimension(6);
    EXPECT_EQ(s.next1D(), PixelSampler::toUnit(mixBits(key ^ (6 * 0x9e3779b97f4a7c15ULL))));
    const glm::vec2 u = s.next2D();
    EXPECT_EQ(u.x, PixelSampler::toUnit(mixBits(key ^ (7 * 0x9e3779b97f4a7c15ULL))));
    EXPECT_EQ(u.y, PixelSampler::toUnit(mixBits(key ^ (8 * 0x9e3779b97f4a7c15ULL))));
}

TEST(Sobol, SecondDimensionMatchesItsDirectionNumbers) {
    // Sobol' dimension 2 (polynomial x + 1) by the definition: the xor of v_k over the index's
    // set bits, v_k the rows of Pascal's triangle mod 2 read as binary fractions.
    for (std::uint32_t index : {1u, 2u, 3u, 6u, 255u, 256u, 0x12345u, 0xdeadbeefu}) {
        std::uint32_t y = 0, v = 0x80000000u;
        for (int k = 0; k < 32; ++k) {
            if (index & (1u << k)) y ^= v;
            v ^= v >> 1;
        }
        EXPECT_EQ(sobol::secondDimension(index), y) << index;
    }
    EXPECT_EQ(sobol::secondDimension(1), 0x80000000u);
    EXPECT_EQ(sobol::secondDimension(2), 0xc0000000u);
    EXPECT_EQ(sobol::secondDimension(3), 0x40000000u);
}

TEST(Sobol, ScramblesAreBijectionsThatKeepPrefixes) {
    // An Owen scramble flips digit d by a function of the digits before it: values that share
    // their first k digits still share them after it.
    for (std::uint32_t seed : {1u, 0x9e3779b9u}) {
        const std::uint32_t a = 0xabcd1234u, b = 0xabcdffffu;  // share 16 leading bits
        EXPECT_EQ(sobol::owenScramble(a, seed) >> 16, sobol::owenScramble(b, seed) >> 16);
        std::set<std::uint32_t> image;
        for (std::uint32_t i = 0; i < 4096; ++i)
            image.insert(sobol::owenScramble(i << 20, seed) >> 20);
        EXPECT_EQ(image.size(), 4096u);
    }
}

TEST(SamplerKind, NamesRoundTrip) {
    EXPECT_EQ(parseSamplerKind("sobol"), SamplerKind::Sobol);
    EXPECT_EQ(parseSamplerKind("independent"), SamplerKind::Independent);
    EXPECT_FALSE(parseSamplerKind("halton").has_value());
    EXPECT_EQ(toString(SamplerKind::Sobol), "sobol");
    EXPECT_EQ(toString(SamplerKind::Independent), "independent");
}

}  // namespace
}  // namespace gabortrace
