// ExactSum, the film's sums: the same samples give the same bits however they are split and
// ordered (what merging part files relies on), its words survive a float file, and the sum
// rounds to the nearest double once.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "render/exact_sum.h"

namespace gabortrace {
namespace {

std::vector<float> wideSamples() {
    // Values over 30 orders of magnitude, both signs, where a double sum would round.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> exponent(-25.0f, 12.0f), sign(-1.0f, 1.0f);
    std::vector<float> v(4000);
    for (float& x : v)
        x = std::copysign(std::pow(10.0f, exponent(rng)), sign(rng));
    return v;
}

TEST(ExactSum, SplitsAndOrdersGiveTheSameBits) {
    const std::vector<float> v = wideSamples();
    ExactSum whole;
    for (float x : v)
        whole.add(x);
    std::vector<float> shuffled = v;
    std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(3));
    ExactSum a, b, c;
    for (std::size_t i = 0; i < shuffled.size(); ++i)
        (i < 1000 ? a : i < 2500 ? b : c).add(shuffled[i]);
    ExactSum merged = c;
    merged += a;
    merged += b;
    EXPECT_TRUE(merged == whole);
    EXPECT_EQ(merged.value(), whole.value());
    // A double sum in two orders differs here, which is why the film does not use one.
    double forward = 0.0, backward = 0.0;
    for (float x : v)
        forward += x;
    for (auto it = shuffled.rbegin(); it != shuffled.rend(); ++it)
        backward += *it;
    EXPECT_NE(forward, backward);
}

TEST(ExactSum, WordsRoundTripAndRejectNonWords) {
    ExactSum s;
    for (float x : wideSamples())
        s.add(x);
    s.add(-3e12f);
    const auto w = s.words();
    ExactSum back;
    ASSERT_TRUE(back.setWords(w.data()));
    EXPECT_TRUE(back == s);
    for (const float bad : {-1.0f, 0.5f, 0x1p24f, NAN}) {
        auto v = w;
        v[2] = bad;
        ExactSum t = s;
        EXPECT_FALSE(t.setWords(v.data())) << bad;
        EXPECT_TRUE(t == s);
    }
    auto top = w;
    top[ExactSum::kWords - 1] = 256.0f;  // bit 128
    EXPECT_FALSE(ExactSum().setWords(top.data()));
}

TEST(ExactSum, RoundsOnceAndClampsHugeSamples) {
    ExactSum s;
    s.add(1.0f);
    s.add(0x1p-30f);
    s.add(-1.0f);
    EXPECT_EQ(s.value(), 0x1p-30);
    ExactSum tiny;
    tiny.add(0x1p-70f);  // below the grid: rounds to 0
    EXPECT_EQ(tiny.value(), 0.0);
    ExactSum huge;
    huge.add(3.4e38f);
    EXPECT_EQ(huge.value(), ExactSum::kLimit);
    ExactSum many;
    for (int i = 0; i < (1 << 20); ++i)
        many.add(-3.4e38f);
    EXPECT_EQ(many.value(), -ExactSum::kLimit * (1 << 20));
}

// add() works on the float's bits; it must give the integer the definition gives, each sample
// rounded once to nearest (ties to even) on the 2^-64 grid and clamped at kLimit.
TEST(ExactSum, EachSampleIsTheNearestGridPointOfItsValue) {
    __extension__ typedef __int128 Int128;
    __extension__ typedef unsigned __int128 UInt128;
    auto expected = [](float x) {
        ExactSum s;
        if (x == 0.0f) return s.words();
        const double d = std::clamp(static_cast<double>(x), -ExactSum::kLimit, ExactSum::kLimit);
        const auto v = static_cast<Int128>(std::nearbyint(std::ldexp(d, ExactSum::kFractionBits)));
        const auto bits = static_cast<UInt128>(v);
        std::array<float, ExactSum::kWords> w{};
        for (int k = 0; k < ExactSum::kWords; ++k)
            w[k] =
                static_cast<float>(static_cast<std::uint32_t>(bits >> (k * ExactSum::kWordBits)) &
                                   ((1u << ExactSum::kWordBits) - 1));
        return w;
    };
    std::vector<float> samples = {0x1p-65f,       0x1.8p-65f, 0x1.000002p-65f, 0x1.8p-64f,
                                  0x1.4p-63f,     0x1p-66f,   0x1p-149f,       0x1p42f,
                                  0x1.fffffep41f, INFINITY,   -INFINITY,       -0.0f};
    for (int e = -70; e < 45; ++e)
        for (int k = -3; k <= 3; ++k)
            samples.push_back(std::ldexp(1.0f + k * 0x1p-23f, e) * (k & 1 ? -1.0f : 1.0f));
    std::mt19937 rng(11);
    while (samples.size() < 200000) {
        const float x = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
        if (!std::isnan(x)) samples.push_back(x);
    }
    int wrong = 0;
    for (const float x : samples) {
        ExactSum s;
        s.add(x);
        if (s.words() != expected(x) && ++wrong <= 5)
            ADD_FAILURE() << "sample " << std::hexfloat << x;
    }
    EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace gabortrace
