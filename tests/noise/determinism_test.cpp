// Determinism and seeding: the same seed gives the same bits in every call, instance and thread;
// different seeds give uncorrelated noise; the paper's seeding is exactly the formula of
// DESIGN.md §3 (Morton code + offset into the LCG x <- 3039177861 x mod 2^32), the mixed one is
// the default and does not share the paper's shifted-copy flaw.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <thread>
#include <vector>

#include "gabor/noise.h"
#include "gabor/random.h"
#include "gabor/statistics.h"
#include "noise_test_util.h"

namespace gabor::test {
namespace {

std::vector<std::uint32_t> bits(const std::vector<float>& v) {
    std::vector<std::uint32_t> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = std::bit_cast<std::uint32_t>(v[i]);
    return out;
}

constexpr int kSide = 48;

// A 48 x 48 image, 0.31 r apart so neighbouring samples share cells (evaluateRow's shared
// impulses are exercised), spanning negative and positive cell indices.
glm::dvec2 imageOrigin(const GaborNoise& n) { return {-20.3 * n.radius(), -7.9 * n.radius()}; }
double imageStep(const GaborNoise& n) { return 0.31 * n.radius(); }

std::vector<float> pointImage(const GaborNoise& n, bool scalar) {
    std::vector<float> out(kSide * kSide);
    const glm::dvec2 o = imageOrigin(n);
    const double d = imageStep(n);
    for (int j = 0; j < kSide; ++j) {
        for (int i = 0; i < kSide; ++i) {
            const glm::vec2 x(o + glm::dvec2(i * d, j * d));
            out[j * kSide + i] = scalar ? n.evaluateScalar(x) : n.evaluate(x);
        }
    }
    return out;
}

std::vector<float> rowImage(const GaborNoise& n) {
    return sampleGrid(n, imageOrigin(n), imageStep(n), kSide, kSide);
}

TEST(NoiseDeterminism, SameSeedSameBitsAcrossCallsAndInstances) {
    for (NoiseType type : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        for (Seeding seeding : {Seeding::Mixed, Seeding::Paper}) {
            GaborParams p = modeParams(type);
            p.seeding = seeding;
            p.seed = 12345;
            const GaborNoise first(p), second(p);
            for (bool scalar : {true, false}) {
                const auto a = bits(pointImage(first, scalar));
                EXPECT_EQ(a, bits(pointImage(first, scalar))) << "repeated call";
                EXPECT_EQ(a, bits(pointImage(second, scalar))) << "second instance";
            }
            const auto rows = bits(rowImage(first));
            EXPECT_EQ(rows, bits(rowImage(first)));
            EXPECT_EQ(rows, bits(rowImage(second)));
        }
    }
}

// Several threads share one GaborNoise; rows are handed out interleaved, so every thread runs
// concurrently on neighbouring data. The result must equal the single-thread image bit for bit.
TEST(NoiseDeterminism, ThreadsGiveTheSingleThreadBits) {
    for (NoiseType type : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        const GaborNoise noise(modeParams(type));
        const auto referenceRows = bits(rowImage(noise));
        const auto referencePoints = bits(pointImage(noise, false));
        for (int threadCount : {2, 3, 4}) {
            std::vector<float> rows(kSide * kSide), points(kSide * kSide);
            std::vector<std::thread> pool;
            for (int t = 0; t < threadCount; ++t) {
                pool.emplace_back([&, t] {
                    const glm::dvec2 o = imageOrigin(noise);
                    const double d = imageStep(noise);
                    for (int j = t; j < kSide; j += threadCount) {
                        noise.evaluateRow(glm::vec2(o + glm::dvec2(0.0, j * d)),
                                          glm::vec2(static_cast<float>(d), 0.0f),
                                          std::span<float>(rows).subspan(j * kSide, kSide));
                        for (int i = 0; i < kSide; ++i) {
                            points[j * kSide + i] =
                                noise.evaluate(glm::vec2(o + glm::dvec2(i * d, j * d)));
                        }
                    }
                });
            }
            for (std::thread& th : pool) th.join();
            EXPECT_EQ(bits(rows), referenceRows) << threadCount << " threads, evaluateRow";
            EXPECT_EQ(bits(points), referencePoints) << threadCount << " threads, evaluate";
        }
    }
}

// Images of different seeds are uncorrelated. Over a 96 x 96 grid 0.93 r apart, the Pearson
// correlation of two independent images has sd sqrt(sum_ij rho_ij^2) / N (gridSamplingError:
// 1.2% anisotropic, 1.0-1.1% otherwise); the bound is 4 sd. Mixed seeding: consecutive seeds,
// also against the other seed's image moved by one cell in x or y (a seed that merely relabelled
// cells would correlate there). Paper seeding: only offsets far apart are independent, see below.
TEST(NoiseDeterminism, DifferentSeedsAreUncorrelated) {
    for (NoiseType type : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        GaborParams p = modeParams(type);
        const double r = kernelRadius(p.a);
        const double d = 0.93 * r;
        const double bound = 4.0 * gridSamplingError(p, d, 96, 96).correlationSd();
        const glm::dvec2 origin(-44.1 * r, -43.7 * r);
        auto image = [&](Seeding seeding, std::uint32_t seed, glm::dvec2 shift) {
            GaborParams q = p;
            q.seeding = seeding;
            q.seed = seed;
            return sampleGrid(GaborNoise(q), origin + shift * r, d, 96, 96);
        };
        const std::vector<float> one = image(Seeding::Mixed, 1, {0, 0});
        const std::vector<float> two = image(Seeding::Mixed, 2, {0, 0});
        const double c12 = pearson(one, two);
        const double c12x = pearson(image(Seeding::Mixed, 1, {1, 0}), two);
        const double c12y = pearson(image(Seeding::Mixed, 1, {0, 1}), two);
        const double cPaperFar = pearson(image(Seeding::Paper, 1, {0, 0}),
                                         image(Seeding::Paper, 1u + 0x9e3779b1u, {0, 0}));
        std::printf("  %s: mixed seeds 1, 2: %+.4f (moved one cell in x %+.4f, in y %+.4f); "
                    "paper offsets far apart %+.4f; bound %.4f\n",
                    std::string(toString(type)).c_str(), c12, c12x, c12y, cPaperFar, bound);
        EXPECT_LT(std::abs(c12), bound);
        EXPECT_LT(std::abs(c12x), bound);
        EXPECT_LT(std::abs(c12y), bound);
        EXPECT_LT(std::abs(cPaperFar), bound);
        EXPECT_NEAR(pearson(one, one), 1.0, 1e-9);  // the statistic itself
    }
}

// The paper seeding's consecutive offsets are not independent: offset s + 1 gives every cell of
// even x the impulses offset s gives its right-hand neighbour (the next Morton code, see
// ConsecutivePaperOffsetsShiftTheCellsAlongTheMortonCurve), so the image of offset 2 repeats
// half of the kernels of offset 1's image moved by one cell: their correlation at that shift is
// about 1/2 (measured 0.47-0.50; bounds [0.35, 0.65]). Even unshifted, consecutive offsets of
// anisotropic noise (whose own correlation at lag r is 0.21) correlated at 0.063 in a 96 x 96
// grid, 5 sd. This is why averages over consecutive paper offsets are not averages over
// independent noises.
TEST(NoiseDeterminism, ConsecutivePaperOffsetsAreCorrelated) {
    for (NoiseType type : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        GaborParams p = modeParams(type);
        p.seeding = Seeding::Paper;
        const double r = kernelRadius(p.a);
        const glm::dvec2 origin(3.3 * r, 5.1 * r);
        p.seed = 1;
        const std::vector<float> one = sampleGrid(GaborNoise(p), origin + glm::dvec2(r, 0.0),
                                                  0.93 * r, 96, 96);
        p.seed = 2;
        const std::vector<float> two = sampleGrid(GaborNoise(p), origin, 0.93 * r, 96, 96);
        const double c = pearson(one, two);
        std::printf("  %s paper: corr(offset 2, offset 1 moved one cell) = %.4f\n",
                    std::string(toString(type)).c_str(), c);
        EXPECT_GT(c, 0.35);
        EXPECT_LT(c, 0.65);
    }
}

// The paper's seeding written out from DESIGN.md §3, independently of gabor/random.h: Morton code
// (x in the even bits, y in the odd ones, of the low 16 bits of each coordinate) plus the offset,
// 0 replaced by 1; x <- 3039177861 x mod 2^32; uniforms x / 2^32; a Poisson count of mean
// impulsesPerKernel / pi by Knuth's product method; then per impulse, in the order of the 2009
// reference code, position u, v in the cell, weight in [-1, 1) and (isotropic) orientation.
struct HandRolledCell {
    int count = 0;
    std::vector<double> u, v, weight, fx, fy;
};

HandRolledCell paperCell(const GaborParams& p, std::int32_t cx, std::int32_t cy) {
    std::uint32_t morton = 0;
    for (int b = 0; b < 16; ++b) {
        morton |= ((static_cast<std::uint32_t>(cx) >> b) & 1u) << (2 * b);
        morton |= ((static_cast<std::uint32_t>(cy) >> b) & 1u) << (2 * b + 1);
    }
    std::uint32_t x = morton + p.seed;
    if (x == 0) x = 1;
    auto next = [&x] {
        x = static_cast<std::uint32_t>(static_cast<std::uint64_t>(x) * 3039177861ull);
        return static_cast<double>(x) / 4294967296.0;
    };
    const double limit = std::exp(-p.impulsesPerKernel / kPi);
    HandRolledCell c;
    for (double t = next(); t > limit; t *= next()) ++c.count;
    for (int i = 0; i < c.count; ++i) {
        c.u.push_back(next());
        c.v.push_back(next());
        c.weight.push_back(-1.0 + 2.0 * next());
        const double w = p.type == NoiseType::Isotropic ? 2.0 * kPi * next() : p.w0;
        c.fx.push_back(p.F0 * std::cos(w));
        c.fy.push_back(p.F0 * std::sin(w));
    }
    return c;
}

TEST(NoiseSeeding, PaperSeedingIsTheDocumentedFormula) {
    EXPECT_EQ(kLcgMultiplier, 3039177861u);
    EXPECT_EQ(mortonCode(3, 5), 0b100111u);  // x = 011 in bits 0, 2, 4; y = 101 in bits 1, 3, 5
    EXPECT_EQ(mortonCode(0xffffu, 0), 0x55555555u);
    for (NoiseType type : {NoiseType::Anisotropic, NoiseType::Isotropic}) {
        // Offsets include one that wraps cell (1, 0) (Morton code 1) to seed 0, which becomes 1.
        for (std::uint32_t offset : {1u, 7u, 123456789u, 0xffffffffu}) {
            GaborParams p = modeParams(type);
            p.seeding = Seeding::Paper;
            p.seed = offset;
            const GaborNoise noise(p);
            CellImpulses got;
            for (glm::ivec2 cell : {glm::ivec2(0, 0), glm::ivec2(1, 0), glm::ivec2(0, 1),
                                    glm::ivec2(5, 3), glm::ivec2(300, 17), glm::ivec2(-1, 2),
                                    glm::ivec2(-40, -41), glm::ivec2(70000, 3)}) {
                noise.cellImpulses(cell, got);
                const HandRolledCell want = paperCell(p, cell.x, cell.y);
                ASSERT_EQ(got.count, want.count)
                    << cell.x << ", " << cell.y << " offset " << offset;
                // Float uniforms are the 32-bit state rounded to 24 bits: within 2^-24 of ours.
                for (int i = 0; i < got.count; ++i) {
                    EXPECT_NEAR(got.u[i], want.u[i], 0x1p-23);
                    EXPECT_NEAR(got.v[i], want.v[i], 0x1p-23);
                    EXPECT_NEAR(got.weight[i], want.weight[i], 0x1p-22);
                    EXPECT_NEAR(got.fx[i], want.fx[i], 1e-6 * p.F0);
                    EXPECT_NEAR(got.fy[i], want.fy[i], 1e-6 * p.F0);
                }
            }
        }
    }
}

bool sameImpulses(const CellImpulses& a, const CellImpulses& b) {
    return a.count == b.count && a.u == b.u && a.v == b.v && a.weight == b.weight &&
           a.fx == b.fx && a.fy == b.fy;
}

// What Morton code + offset does relate (DESIGN.md §3's pitfall blames it for a variance bias,
// which variance_test does not find; this relation it does have): offset s + 1 reproduces
// offset s with every cell moved one step along the Morton curve, so images of consecutive
// offsets are near copies of each other (same cells, rearranged). Mixed seeding has no such
// relation.
TEST(NoiseSeeding, ConsecutivePaperOffsetsShiftTheCellsAlongTheMortonCurve) {
    GaborParams p = isotropicParams();
    p.seeding = Seeding::Paper;
    p.seed = 41;
    const GaborNoise s41(p);
    p.seed = 42;
    const GaborNoise s42(p);
    p.seeding = Seeding::Mixed;
    const GaborNoise m42(p);
    p.seed = 41;
    const GaborNoise m41(p);
    CellImpulses a, b;
    // Morton successors: (0,0) -> (1,0), (1,1) -> (2,0), (3,3) -> (4,0), (6,2) -> (7,2).
    const std::pair<glm::ivec2, glm::ivec2> successors[] = {
        {{0, 0}, {1, 0}}, {{1, 1}, {2, 0}}, {{3, 3}, {4, 0}}, {{6, 2}, {7, 2}}};
    for (const auto& [cell, next] : successors) {
        ASSERT_EQ(mortonCode(next.x, next.y), mortonCode(cell.x, cell.y) + 1);
        s42.cellImpulses(cell, a);
        s41.cellImpulses(next, b);
        EXPECT_TRUE(sameImpulses(a, b)) << "paper, cell " << cell.x << ", " << cell.y;
        m42.cellImpulses(cell, a);
        m41.cellImpulses(next, b);
        EXPECT_FALSE(sameImpulses(a, b)) << "mixed, cell " << cell.x << ", " << cell.y;
    }
}

// Mixed seeding is the default, and it is not the paper's generator. Its cell seeds are distinct
// over a block of cells and for neighbouring offsets (a collision among these 2 x 4096 32-bit
// seeds has probability 0.8%: the fixed seeds below have none).
TEST(NoiseSeeding, MixedSeedingIsTheDefault) {
    EXPECT_EQ(GaborParams{}.seeding, Seeding::Mixed);
    const GaborParams p = isotropicParams();
    ASSERT_EQ(p.seeding, Seeding::Mixed);
    const GaborNoise noise(p);
    int sameAsPaper = 0;
    CellImpulses got;
    for (int cy = -3; cy <= 3; ++cy) {
        for (int cx = -3; cx <= 3; ++cx) {
            noise.cellImpulses({cx, cy}, got);
            const HandRolledCell paper = paperCell(p, cx, cy);
            bool same = got.count == paper.count;
            for (int i = 0; same && i < got.count; ++i)
                same = std::abs(got.u[i] - paper.u[i]) <= 0x1p-23;
            if (same) ++sameAsPaper;
        }
    }
    EXPECT_EQ(sameAsPaper, 0) << "the default noise draws the paper's impulses";
    std::set<std::uint32_t> seeds;
    for (std::uint32_t offset : {1u, 2u}) {
        for (int cy = -32; cy < 32; ++cy) {
            for (int cx = -32; cx < 32; ++cx) {
                seeds.insert(cellSeed2D(cx, cy, offset, Seeding::Mixed));
            }
        }
    }
    EXPECT_EQ(seeds.size(), 2u * 64u * 64u);
}

}  // namespace
}  // namespace gabor::test
