// An order-independent sum of float samples, for the film: each sample is rounded once onto a
// fixed-point grid of 2^-64 and added as a 128-bit integer, so that sums of parts of a render
// (tiles, sample ranges rendered on other machines) add up to exactly the single render's sum.
#pragma once

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

namespace gabortrace {

class ExactSum {
public:
    // The grid: multiples of 2^-kFractionBits. A float at or above 2^-41 in magnitude lands on
    // it exactly (its 24 significant bits end above the grid); smaller ones round to nearest.
    static constexpr int kFractionBits = 64;
    // Samples are clamped to +-2^42 (4.4e12) so that 2^20 of them (the most a pixel takes)
    // cannot overflow the 128 bits: 2^(42 + 64 + 20) < 2^127.
    static constexpr double kLimit = 0x1p42;
    // The sum as float-sized words for a file: 24 bits each (a float holds integers below
    // 2^24 exactly), least significant first, of the 128-bit two's complement.
    static constexpr int kWords = 6;
    static constexpr int kWordBits = 24;

    void add(float x) {
        // Straight from the float's bits: |x| = m 2^(e - 150), so on the 2^-64 grid it is
        // m 2^(e - 86), a shift of its 24-bit significand, rounded to nearest even when the
        // shift is to the right. The same integer as nearbyint(ldexp(x, 64)) (tested), without
        // the libm calls and the double-to-__int128 conversion: those made a Box sample 18%
        // dearer than the double sums before (callgrind), this 5%.
        const auto bits = std::bit_cast<std::uint32_t>(x);
        const int e = static_cast<int>((bits >> 23) & 0xffu);
        if (e == 0) return;  // zero or subnormal: below half the grid's step
        Int128 v;
        if (e >= 127 + 42) {  // |x| >= 2^42 (and infinities): clamped, see kLimit
            v = static_cast<Int128>(1) << (42 + kFractionBits);
        } else {
            const std::uint32_t m = (bits & 0x7fffffu) | 0x800000u;
            const int shift = e - 86;
            if (shift >= 0) {
                v = static_cast<Int128>(m) << shift;
            } else if (shift >= -24) {
                const int s = -shift;
                const std::uint32_t q = m >> s, rest = m & ((1u << s) - 1), half = 1u << (s - 1);
                v = q + ((rest > half || (rest == half && (q & 1u))) ? 1 : 0);
            } else {
                return;  // below half the grid's step
            }
        }
        value_ += (bits >> 31) ? -v : v;
    }
    // Sums of one job cannot overflow (see kLimit); sums read from a damaged part file might,
    // so the addition wraps (unsigned) rather than being undefined.
    ExactSum& operator+=(const ExactSum& other) {
        value_ =
            static_cast<Int128>(static_cast<UInt128>(value_) + static_cast<UInt128>(other.value_));
        return *this;
    }
    bool operator==(const ExactSum& other) const { return value_ == other.value_; }

    // The sum rounded once to the nearest double.
    double value() const { return std::ldexp(static_cast<double>(value_), -kFractionBits); }

    std::array<float, kWords> words() const {
        std::array<float, kWords> w{};
        const auto bits = static_cast<UInt128>(value_);
        for (int k = 0; k < kWords; ++k)
            w[k] = static_cast<float>(static_cast<std::uint32_t>(bits >> (k * kWordBits)) &
                                      ((1u << kWordBits) - 1));
        return w;
    }
    // The inverse of words(); false (and no change) when a word is not an integer in
    // [0, 2^24) or the top word has bits beyond the 128.
    bool setWords(const float* w) {
        UInt128 bits = 0;
        for (int k = 0; k < kWords; ++k) {
            const float v = w[k];
            if (!(v >= 0.0f && v < 0x1p24f) || v != std::floor(v)) return false;
            const auto word = static_cast<UInt128>(static_cast<std::uint32_t>(v));
            if (k == kWords - 1 && (word >> (128 - k * kWordBits)) != 0) return false;
            bits |= word << (k * kWordBits);
        }
        value_ = static_cast<Int128>(bits);
        return true;
    }

private:
    __extension__ typedef __int128 Int128;
    __extension__ typedef unsigned __int128 UInt128;
    Int128 value_ = 0;
};

}  // namespace gabortrace
