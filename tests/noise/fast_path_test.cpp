// The SIMD fast paths (evaluate, evaluateRow, gatherNeighbourhood) against the scalar
// reference evaluateScalar: same impulses, same cuts, values equal up to float rounding, for
// every mode, both seedings, sparse to dense kernels, far from the origin and across cell
// boundaries; plus determinism and concurrent use.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <hwy/targets.h>
#include <glm/common.hpp>

#include "../../noise/src/neighbourhood.h"
#include "../../noise/src/noise_simd.h"
#include "gabor/noise.h"
#include "gabor/statistics.h"

namespace gabor {
namespace {

// Agreement required between a fast path and evaluateScalar, in units of the noise's standard
// deviation. Both keep exactly the same impulses (offsets and the r^2 cut are computed with
// the same float operations), so what differs is the float rounding of exp, cos, sin (a few
// ulp each in Highway's versions), and the order of summation: a few 1e-7 of each term, summed
// over at most a few hundred terms. The largest difference measured over these tests is below
// 2e-6 sigma (printed by MaxDifferenceReport); 1e-4 sigma leaves room for other targets and
// compilers while staying far below the jump of a wrongly kept or dropped impulse (up to 5%
// of a kernel, i.e. ~4e-2 sigma at 64 impulses and ~0.3 sigma at 1).
constexpr double kToleranceSigmas = 1e-4;

struct Config {
    NoiseType type;
    Seeding seeding;
    int impulses;
};

std::string configName(const testing::TestParamInfo<Config>& info) {
    return std::string(toString(info.param.type)) + "_" +
           std::string(toString(info.param.seeding)) + "_" + std::to_string(info.param.impulses);
}

GaborParams makeParams(const Config& c) {
    GaborParams p;
    p.type = c.type;
    p.seeding = c.seeding;
    p.impulsesPerKernel = c.impulses;
    p.seed = 12345;
    p.F0 = 0.0625;
    p.w0 = 0.6;
    if (c.type == NoiseType::BandLimited) {
        p.F0Min = 0.03;
        p.F0Max = 0.11;
        p.w0Min = -0.4;
        p.w0Max = 1.9;
    }
    return p;
}

// Running maximum of |fast - scalar| / sigma over the whole test program.
double& maxDifferenceSeen() {
    static double worst = 0.0;
    return worst;
}

class FastPathTest : public testing::TestWithParam<Config> {
protected:
    FastPathTest()
        : noise_(makeParams(GetParam())), sigma_(std::sqrt(analyticVariance(noise_.params()))) {}

    void expectClose(float fast, float scalar, glm::vec2 x, const char* what) {
        const double diff = std::abs(static_cast<double>(fast) - scalar) / sigma_;
        maxDifferenceSeen() = std::max(maxDifferenceSeen(), diff);
        EXPECT_LE(diff, kToleranceSigmas)
            << what << " at (" << x.x << ", " << x.y << "): fast " << fast << ", scalar " << scalar;
    }

    // Points spread over a few cells, far out (up to 1e4 r, both signs), and on cell edges.
    std::vector<glm::vec2> testPoints(std::uint32_t seed) const {
        const float r = noise_.radius();
        std::mt19937 gen(seed);
        std::uniform_real_distribution<float> near(-6.0f * r, 6.0f * r);
        std::uniform_real_distribution<float> far(-1e4f * r, 1e4f * r);
        std::uniform_int_distribution<int> edge(-30, 30);
        std::uniform_real_distribution<float> tiny(-1e-3f, 1e-3f);
        std::vector<glm::vec2> points;
        for (int i = 0; i < 200; ++i)
            points.emplace_back(near(gen), near(gen));
        for (int i = 0; i < 100; ++i)
            points.emplace_back(far(gen), far(gen));
        for (int i = 0; i < 100; ++i) {
            // On and just beside cell boundaries, in x, y or both.
            const float bx = static_cast<float>(edge(gen)) * r,
                        by = static_cast<float>(edge(gen)) * r;
            const float ox = tiny(gen) * r, oy = tiny(gen) * r;
            points.emplace_back(bx, near(gen));
            points.emplace_back(near(gen), by + oy);
            points.emplace_back(bx + ox, by);
            points.emplace_back(std::nextafter(bx, -1e30f), std::nextafter(by, 1e30f));
        }
        return points;
    }

    GaborNoise noise_;
    double sigma_;
};

TEST_P(FastPathTest, EvaluateMatchesScalar) {
    for (glm::vec2 x : testPoints(1))
        expectClose(noise_.evaluate(x), noise_.evaluateScalar(x), x, "evaluate");
}

TEST_P(FastPathTest, RowMatchesScalarAlongX) {
    const float r = noise_.radius();
    struct Row {
        glm::vec2 start;
        float step;
        std::size_t n;
    };
    // Image rows at scale 1 and 2.7, reversed, short and odd lengths, and far from the origin.
    const std::vector<Row> rows = {
        {{0.5f, 0.5f}, 1.0f, 512},           {{-37.25f, -3.1f * r}, 1.0f / 2.7f, 300},
        {{400.0f, 17.0f}, -1.0f, 257},       {{-5e3f * r, 9e3f * r}, 1.0f, 200},
        {{3e3f * r, -1e4f * r}, -0.9f, 131}, {{0.0f, r}, 0.61f * r * 0.5f, 77},
        {{2.0f * r, 0.0f}, 0.01f, 37},       {{12.0f, -40.0f}, 1.0f, 1},
    };
    for (const Row& row : rows) {
        std::vector<float> out(row.n);
        const glm::vec2 step(row.step, 0.0f);
        noise_.evaluateRow(row.start, step, out);
        for (std::size_t i = 0; i < row.n; ++i) {
            const glm::vec2 x = row.start + static_cast<float>(i) * step;
            expectClose(out[i], noise_.evaluateScalar(x), x, "evaluateRow");
        }
    }
}

TEST_P(FastPathTest, RowMatchesScalarForAnyStep) {
    const float r = noise_.radius();
    // Diagonal, vertical, and steps longer than a cell: the per-point path.
    const std::vector<glm::vec2> steps = {
        {0.7f, 0.3f}, {0.0f, 1.0f}, {-1.3f, 2.1f}, {0.9f * r, 0.0f}, {0.0f, 0.0f}};
    for (glm::vec2 step : steps) {
        const glm::vec2 start(-21.5f, 63.25f);
        std::vector<float> out(45);
        noise_.evaluateRow(start, step, out);
        for (std::size_t i = 0; i < out.size(); ++i) {
            const glm::vec2 x = start + static_cast<float>(i) * step;
            expectClose(out[i], noise_.evaluateScalar(x), x, "evaluateRow (general step)");
        }
    }
}

// Each impulse's kernel is cut where its squared distance reaches r^2, where it still has 5%
// of its peak. Walking the query point across that circle, one float at a time, the fast paths
// must switch the kernel off at the same float as the scalar code.
TEST_P(FastPathTest, CutsAtTheSameFloatAsScalar) {
    const float r = noise_.radius();
    // The first non-empty cell along a row of cells (at 1 impulse per kernel most are empty).
    CellImpulses cell;
    glm::ivec2 id(3, -2);
    for (; cell.count == 0; ++id.x)
        noise_.cellImpulses(id, cell);
    --id.x;
    int walked = 0;
    for (int i = 0; i < std::min(cell.count, 6); ++i) {
        const glm::vec2 centre((static_cast<float>(id.x) + cell.u[i]) * r,
                               (static_cast<float>(id.y) + cell.v[i]) * r);
        for (float angle : {0.3f, 2.0f, 4.4f}) {
            const glm::vec2 dir(std::cos(angle), std::sin(angle));
            std::vector<float> xs;
            float t = r * (1.0f - 4e-6f);
            for (int s = 0; s < 160; ++s, t = std::nextafter(t, 2.0f * r))
                xs.push_back(t);
            for (float tt : xs) {
                const glm::vec2 x = centre + tt * dir;
                expectClose(noise_.evaluate(x), noise_.evaluateScalar(x), x, "evaluate at the cut");
            }
            // Along x the row path sees the same crossing.
            const glm::vec2 start = centre + glm::vec2(-r * (1.0f + 1e-6f), 0.0f);
            std::vector<float> out(64);
            const glm::vec2 step(2e-6f * r / 64.0f, 0.0f);
            noise_.evaluateRow(start, step, out);
            for (std::size_t j = 0; j < out.size(); ++j) {
                const glm::vec2 x = start + static_cast<float>(j) * step;
                expectClose(out[j], noise_.evaluateScalar(x), x, "evaluateRow at the cut");
            }
            ++walked;
        }
    }
    EXPECT_GT(walked, 0);
}

TEST_P(FastPathTest, GatherGivesTheScalarImpulses) {
    const float r = noise_.radius();
    detail::NeighbourhoodImpulses gathered;
    CellImpulses cell;
    const auto maxF0 = static_cast<float>(std::max(noise_.params().F0, noise_.params().F0Max));
    for (glm::vec2 x :
         {glm::vec2(13.7f, -2.2f), glm::vec2(-4e3f * r, 77.0f), glm::vec2(0.0f, 0.0f)}) {
        detail::gatherNeighbourhood(noise_, x, std::numeric_limits<float>::infinity(), gathered);
        // evaluateScalar's offsets, cell by cell in the same order.
        const glm::vec2 xc = x / r;
        const glm::vec2 base = glm::floor(xc);
        const glm::vec2 frac = xc - base;
        const glm::ivec2 own(base);
        std::size_t n = 0;
        for (int dj = -1; dj <= 1; ++dj) {
            for (int di = -1; di <= 1; ++di) {
                noise_.cellImpulses(own + glm::ivec2(di, dj), cell);
                for (int i = 0; i < cell.count; ++i, ++n) {
                    ASSERT_LT(n, gathered.count);
                    EXPECT_EQ(gathered.dx()[n], (frac.x - static_cast<float>(di) - cell.u[i]) * r);
                    EXPECT_EQ(gathered.dy()[n], (frac.y - static_cast<float>(dj) - cell.v[i]) * r);
                    EXPECT_EQ(gathered.weight()[n], cell.weight[i]);
                    // Highway's sin/cos against libm's: within a few ulp of |F|.
                    EXPECT_NEAR(gathered.fx()[n], cell.fx[i], 4e-7f * maxF0);
                    EXPECT_NEAR(gathered.fy()[n], cell.fy[i], 4e-7f * maxF0);
                }
            }
        }
        EXPECT_EQ(gathered.count, n);
        ASSERT_EQ(gathered.paddedCount % detail::NeighbourhoodImpulses::kImpulseBlock, 0u);
        for (std::size_t i = gathered.count; i < gathered.paddedCount; ++i)
            EXPECT_EQ(gathered.weight()[i], 0.0f);

        // With the cut at r^2, exactly the impulses the scalar sum uses remain.
        detail::gatherNeighbourhood(noise_, x, r * r, gathered);
        std::size_t inside = 0;
        for (int dj = -1; dj <= 1; ++dj) {
            for (int di = -1; di <= 1; ++di) {
                noise_.cellImpulses(own + glm::ivec2(di, dj), cell);
                for (int i = 0; i < cell.count; ++i) {
                    const float dx = (frac.x - static_cast<float>(di) - cell.u[i]) * r;
                    const float dy = (frac.y - static_cast<float>(dj) - cell.v[i]) * r;
                    inside += dx * dx + dy * dy < r * r ? 1 : 0;
                }
            }
        }
        EXPECT_EQ(gathered.count, inside);
    }
}

TEST_P(FastPathTest, RepeatedCallsAreBitIdentical) {
    const std::vector<glm::vec2> points = testPoints(7);
    std::vector<float> first;
    for (glm::vec2 x : points)
        first.push_back(noise_.evaluate(x));
    std::vector<float> rowA(512), rowB(512);
    noise_.evaluateRow({0.5f, 40.5f}, {1.0f, 0.0f}, rowA);
    // Other work in between must not leave state behind.
    GaborNoise other(makeParams({NoiseType::BandLimited, Seeding::Paper, 16}));
    std::vector<float> scratch(300);
    other.evaluateRow({-3.0f, 2.0f}, {0.5f, 0.0f}, scratch);
    (void)other.evaluate({1.0f, 2.0f});
    for (std::size_t i = 0; i < points.size(); ++i) {
        const float again = noise_.evaluate(points[i]);
        EXPECT_EQ(std::memcmp(&again, &first[i], sizeof(float)), 0) << i;
    }
    noise_.evaluateRow({0.5f, 40.5f}, {1.0f, 0.0f}, rowB);
    EXPECT_EQ(std::memcmp(rowA.data(), rowB.data(), rowA.size() * sizeof(float)), 0);
}

// A pixel's value does not depend on the rest of its row: evaluating a row in pieces (when
// the pieces' pixel positions are the same floats) gives bit-identical pixels.
TEST_P(FastPathTest, RowPiecesMatchWholeRow) {
    std::vector<float> whole(512);
    noise_.evaluateRow({0.5f, 100.5f}, {1.0f, 0.0f}, whole);
    for (std::size_t from : {0u, 1u, 100u, 333u}) {
        for (std::size_t length : {1u, 17u, 150u}) {
            if (from + length > whole.size()) continue;
            std::vector<float> piece(length);
            noise_.evaluateRow({0.5f + static_cast<float>(from), 100.5f}, {1.0f, 0.0f}, piece);
            EXPECT_EQ(std::memcmp(piece.data(), whole.data() + from, length * sizeof(float)), 0)
                << "piece " << from << " + " << length;
        }
    }
}

TEST_P(FastPathTest, ConcurrentUseGivesTheSameValues) {
    const std::vector<glm::vec2> points = testPoints(3);
    std::vector<float> expected;
    for (glm::vec2 x : points)
        expected.push_back(noise_.evaluate(x));
    std::vector<float> expectedRow(384);
    noise_.evaluateRow({-200.5f, 9.5f}, {1.0f, 0.0f}, expectedRow);

    constexpr int kThreads = 4;
    std::vector<std::vector<float>> got(kThreads), gotRows(kThreads);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
        threads.emplace_back([&, t] {
            // A second noise on the same threads exercises the per-thread caches switching.
            GaborNoise other(makeParams({NoiseType::Isotropic, Seeding::Mixed, 4 + t}));
            std::vector<float> tmp(100);
            got[t].resize(points.size());
            for (std::size_t i = 0; i < points.size(); ++i) {
                // Each thread visits every point, in its own order (3 is prime to the count).
                const std::size_t k = (i * 3 + static_cast<std::size_t>(t) * 13) % points.size();
                got[t][k] = noise_.evaluate(points[k]);
                if (i % 50 == 0) other.evaluateRow({1.0f, 1.0f}, {1.0f, 0.0f}, tmp);
            }
            gotRows[t].resize(expectedRow.size());
            noise_.evaluateRow({-200.5f, 9.5f}, {1.0f, 0.0f}, gotRows[t]);
        });
    }
    for (auto& th : threads)
        th.join();
    for (int t = 0; t < kThreads; ++t) {
        EXPECT_EQ(std::memcmp(got[t].data(), expected.data(), expected.size() * sizeof(float)), 0)
            << t;
        EXPECT_EQ(
            std::memcmp(gotRows[t].data(), expectedRow.data(), expectedRow.size() * sizeof(float)),
            0)
            << t;
    }
}

std::vector<Config> allConfigs() {
    std::vector<Config> configs;
    for (NoiseType type : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        for (Seeding seeding : {Seeding::Mixed, Seeding::Paper}) {
            for (int impulses : {1, 4, 64})
                configs.push_back({type, seeding, impulses});
        }
    }
    return configs;
}

INSTANTIATE_TEST_SUITE_P(AllModes, FastPathTest, testing::ValuesIn(allConfigs()), configName);

// The dispatcher picks the best target of the machine running the tests; every other
// target compiled in (SSSE3 to AVX-512 and the scalar fallback on x86) must agree too, since
// another machine will run it.
TEST(FastPathTargets, EveryCompiledTargetMatchesScalar) {
    const std::vector<std::int64_t> targets = hwy::SupportedAndGeneratedTargets();
    ASSERT_FALSE(targets.empty());
    for (std::int64_t target : targets) {
        hwy::SetSupportedTargetsForTest(target);
        EXPECT_STREQ(detail::simdTargetName(), hwy::TargetName(target));
        for (NoiseType type :
             {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
            for (int impulses : {4, 64}) {
                const GaborNoise noise(makeParams({type, Seeding::Mixed, impulses}));
                const double tolerance =
                    kToleranceSigmas * std::sqrt(analyticVariance(noise.params()));
                const float r = noise.radius();
                std::mt19937 gen(static_cast<std::uint32_t>(impulses));
                std::uniform_real_distribution<float> coord(-300.0f * r, 300.0f * r);
                for (int i = 0; i < 60; ++i) {
                    const glm::vec2 x(coord(gen), coord(gen));
                    EXPECT_NEAR(noise.evaluate(x), noise.evaluateScalar(x), tolerance)
                        << hwy::TargetName(target) << " " << toString(type) << " at " << x.x << ", "
                        << x.y;
                }
                std::vector<float> row(70);
                const glm::vec2 start(coord(gen), coord(gen)), step(0.8f, 0.0f);
                noise.evaluateRow(start, step, row);
                for (std::size_t i = 0; i < row.size(); ++i) {
                    const glm::vec2 x = start + static_cast<float>(i) * step;
                    EXPECT_NEAR(row[i], noise.evaluateScalar(x), tolerance)
                        << hwy::TargetName(target) << " " << toString(type) << " row pixel " << i;
                }
            }
        }
    }
    hwy::SetSupportedTargetsForTest(0);
}

// Prints, after all tests of the run, the largest difference they saw (the figure quoted in
// kToleranceSigmas' comment) and the Highway target that produced it.
class MaxDifferenceReport : public testing::Environment {
public:
    void TearDown() override {
        std::printf("fast paths on Highway target %s: max |fast - scalar| = %.3g sigma\n",
                    detail::simdTargetName(), maxDifferenceSeen());
    }
};
TEST(FastPath, PointsFarBeyondTheCellRangeGetTheMean) {
    // Found by fuzz_noise_definition: a uvScale of 1.3e7 put points 4e9 cells out, and the SIMD
    // paths converted the cell index to int (undefined behaviour, garbage seeds). Beyond 2^24
    // cells every evaluator returns the mean, as the filtered one always did.
    GaborParams p;
    p.type = NoiseType::Isotropic;
    p.a = 0.08;
    p.F0 = 0.06;
    const GaborNoise noise(p);
    const float far = 0x1p26f * noise.radius();
    for (const glm::vec2 x : {glm::vec2(far, 0.0f), glm::vec2(0.0f, -far), glm::vec2(1e30f, 3.0f),
                              glm::vec2(std::numeric_limits<float>::infinity(), 0.0f),
                              glm::vec2(std::numeric_limits<float>::quiet_NaN(), 1.0f)}) {
        EXPECT_EQ(noise.evaluate(x), 0.0f) << x.x << ", " << x.y;
        EXPECT_EQ(noise.evaluateScalar(x), 0.0f) << x.x << ", " << x.y;
    }
    // A row from ordinary points out past the limit: the near end unchanged, the far end 0.
    std::vector<float> row(8);
    const glm::vec2 start(3.0f, 5.0f), step(far / 4.0f, 0.0f);
    noise.evaluateRow(start, step, row);
    EXPECT_NEAR(row[0], noise.evaluateScalar(start), 1e-4f);
    EXPECT_EQ(row[7], 0.0f);
    for (float v : row)
        EXPECT_TRUE(std::isfinite(v));
}

[[maybe_unused]] testing::Environment* const kReport =
    testing::AddGlobalTestEnvironment(new MaxDifferenceReport);

}  // namespace
}  // namespace gabor
