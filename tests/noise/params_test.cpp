// Parameter validation: every bad value is rejected with one line that names the parameter (the
// CLI prefixes "--" to it to name the flag), good ones pass, GaborNoise refuses what validation
// refuses, and the names of types and seedings round-trip.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "gabor/noise.h"
#include "gabor/params.h"
#include "noise_test_util.h"

namespace gabor::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct BadCase {
    std::string what;                        // for failure messages
    std::function<void(GaborParams&)> spoil;  // makes valid parameters invalid
    std::string name;                         // the parameter the message must start with
};

std::vector<BadCase> badCases() {
    std::vector<BadCase> cases;
    auto add = [&](std::string what, std::function<void(GaborParams&)> f, std::string name) {
        cases.push_back({std::move(what), std::move(f), std::move(name)});
    };
    for (double v : {0.0, -0.05, kNaN, kInf, -kInf, 1e-9, 1e9}) {
        add("a = " + std::to_string(v), [v](GaborParams& p) { p.a = v; }, "a");
    }
    for (double v : {kNaN, kInf, -kInf}) {
        add("K = " + std::to_string(v), [v](GaborParams& p) { p.K = v; }, "K");
    }
    for (int n : {0, -1, -64, kMaxImpulsesPerKernel + 1, 1 << 30}) {
        add("impulses = " + std::to_string(n), [n](GaborParams& p) { p.impulsesPerKernel = n; },
            "impulses");
    }
    for (NoiseType t : {NoiseType::Anisotropic, NoiseType::Isotropic}) {
        const std::string type(toString(t));
        for (double v : {-0.01, -kInf, kNaN, kInf}) {
            add(type + " F0 = " + std::to_string(v),
                [v, t](GaborParams& p) {
                    p.type = t;
                    p.F0 = v;
                },
                "F0");
        }
        for (double v : {kNaN, kInf}) {
            add(type + " w0 = " + std::to_string(v),
                [v, t](GaborParams& p) {
                    p.type = t;
                    p.w0 = v;
                },
                "w0");
        }
    }
    auto bandLimited = [](std::function<void(GaborParams&)> f) {
        return [f](GaborParams& p) {
            p = bandLimitedParams();
            f(p);
        };
    };
    for (double v : {-0.01, kNaN, kInf}) {
        add("F0 min = " + std::to_string(v), bandLimited([v](GaborParams& p) { p.F0Min = v; }),
            "F0-range min");
        add("F0 max = " + std::to_string(v), bandLimited([v](GaborParams& p) { p.F0Max = v; }),
            "F0-range max");
    }
    for (double v : {kNaN, kInf, -kInf}) {
        add("w0 min = " + std::to_string(v), bandLimited([v](GaborParams& p) { p.w0Min = v; }),
            "w0-range min");
        add("w0 max = " + std::to_string(v), bandLimited([v](GaborParams& p) { p.w0Max = v; }),
            "w0-range max");
    }
    add("F0 range reversed", bandLimited([](GaborParams& p) { std::swap(p.F0Min, p.F0Max); }),
        "F0-range");
    add("w0 range reversed", bandLimited([](GaborParams& p) { std::swap(p.w0Min, p.w0Max); }),
        "w0-range");
    // NaN or inf anywhere is bad, also in a field the chosen type does not read: it can only
    // come from a bug or bad input, and would surface the day the type changes.
    add("band-limited with F0 = NaN", bandLimited([](GaborParams& p) { p.F0 = kNaN; }), "F0");
    add("band-limited with w0 = inf", bandLimited([](GaborParams& p) { p.w0 = kInf; }), "w0");
    add("isotropic with F0 min = NaN", [](GaborParams& p) { p.F0Min = kNaN; }, "F0-range min");
    add("anisotropic with w0 max = inf",
        [](GaborParams& p) {
            p.type = NoiseType::Anisotropic;
            p.w0Max = kInf;
        },
        "w0-range max");
    return cases;
}

TEST(NoiseParams, DefaultsAndTestModesAreValid) {
    EXPECT_EQ(validateParams(GaborParams{}), "");
    EXPECT_EQ(validateParams(anisotropicParams()), "");
    EXPECT_EQ(validateParams(isotropicParams()), "");
    EXPECT_EQ(validateParams(bandLimitedParams()), "");
    // Edges that are valid: F0 = 0 (a Gaussian blob noise), K = 0 or negative, one impulse and
    // the maximum, a degenerate range, a reversed range in a type that does not use ranges.
    GaborParams p;
    p.F0 = 0.0;
    p.K = -2.0;
    p.impulsesPerKernel = 1;
    EXPECT_EQ(validateParams(p), "");
    p.K = 0.0;
    p.impulsesPerKernel = kMaxImpulsesPerKernel;
    EXPECT_EQ(validateParams(p), "");
    GaborParams b = bandLimitedParams();
    b.F0Min = b.F0Max = 0.05;
    b.w0Min = b.w0Max = 1.0;
    EXPECT_EQ(validateParams(b), "");
    EXPECT_NO_THROW({
        const GaborNoise noise(b);
        (void)noise;
    });
}

TEST(NoiseParams, EachBadValueIsRejectedWithAMessageNamingIt) {
    for (const BadCase& c : badCases()) {
        GaborParams p;
        c.spoil(p);
        const std::string message = validateParams(p);
        ASSERT_FALSE(message.empty()) << c.what << " was accepted";
        // "<name> = <value>: <requirement>", one line.
        EXPECT_EQ(message.rfind(c.name + " = ", 0), 0u) << c.what << ": \"" << message << "\"";
        EXPECT_EQ(message.find('\n'), std::string::npos) << c.what;
        EXPECT_GT(message.size(), c.name.size() + 6) << c.what << ": says what is wrong";
    }
}

TEST(NoiseParams, ConstructorThrowsTheValidationMessage) {
    for (const BadCase& c : badCases()) {
        GaborParams p;
        c.spoil(p);
        const std::string expected = validateParams(p);
        try {
            const GaborNoise noise(p);
            ADD_FAILURE() << c.what << ": constructed";
        } catch (const std::invalid_argument& e) {
            EXPECT_EQ(std::string(e.what()), expected) << c.what;
        } catch (...) {
            ADD_FAILURE() << c.what << ": threw something other than std::invalid_argument";
        }
    }
}

TEST(NoiseParams, NamesRoundTrip) {
    for (NoiseType t : {NoiseType::Anisotropic, NoiseType::Isotropic, NoiseType::BandLimited}) {
        const auto parsed = parseNoiseType(toString(t));
        ASSERT_TRUE(parsed.has_value()) << toString(t);
        EXPECT_EQ(*parsed, t);
    }
    EXPECT_EQ(toString(NoiseType::Anisotropic), "anisotropic");
    EXPECT_EQ(toString(NoiseType::Isotropic), "isotropic");
    EXPECT_EQ(toString(NoiseType::BandLimited), "bandlimited");
    EXPECT_EQ(parseNoiseType("band-limited"), NoiseType::BandLimited);
    for (const char* bad : {"", "gaussian", "iso", "anisotropic "}) {
        EXPECT_FALSE(parseNoiseType(bad).has_value()) << "'" << bad << "'";
    }
    for (Seeding s : {Seeding::Mixed, Seeding::Paper}) {
        const auto parsed = parseSeeding(toString(s));
        ASSERT_TRUE(parsed.has_value()) << toString(s);
        EXPECT_EQ(*parsed, s);
    }
    EXPECT_EQ(toString(Seeding::Mixed), "mixed");
    EXPECT_EQ(toString(Seeding::Paper), "paper");
    for (const char* bad : {"", "morton", "hash"}) {
        EXPECT_FALSE(parseSeeding(bad).has_value()) << "'" << bad << "'";
    }
}

}  // namespace
}  // namespace gabor::test
