#include "noise_options.h"

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <utility>

#include <fmt/core.h>

#include "command_line.h"

namespace gabortrace::cli {
namespace {

[[noreturn]] void fail(const std::string& message) {
    throw std::runtime_error(message);
}

bool given(const CLI::Option* opt) {
    return opt != nullptr && opt->count() > 0;
}

void requireFinite(const std::string& flag, std::initializer_list<double> values) {
    for (double v : values) {
        if (!std::isfinite(v)) fail(fmt::format("{} = {}: must be a finite number", flag, v));
    }
}

}  // namespace

void addNoiseFlags(CLI::App& sub, NoiseFlags& f, const gabor::GaborParams& d) {
    f.defaults = d;
    f.type = std::string(gabor::toString(d.type));
    f.K = d.K;
    f.a = d.a;
    f.F0 = d.F0;
    f.w0 = d.w0;
    f.impulses = d.impulsesPerKernel;
    f.seed = d.seed;
    f.seeding = std::string(gabor::toString(d.seeding));
    f.typeOpt = sub.add_option("--type", f.type,
                               "anisotropic | isotropic | bandlimited (bandlimited when only a "
                               "range is given)")
                    ->capture_default_str();
    f.KOpt = sub.add_option("--K", f.K, "kernel magnitude")->capture_default_str();
    f.aOpt =
        sub.add_option("--a", f.a, "envelope width, 1 / noise units (> 0)")->capture_default_str();
    f.F0Opt = sub.add_option("--F0", f.F0, "frequency, cycles per noise unit (>= 0)")
                  ->capture_default_str();
    f.w0Opt =
        sub.add_option("--w0", f.w0, "orientation, radians (anisotropic)")->capture_default_str();
    f.F0RangeOpt = sub.add_option("--F0-range", f.F0Range,
                                  "bandlimited: frequency range MIN MAX (default F0 F0)")
                       ->expected(2)
                       ->type_name("MIN MAX");
    f.w0RangeOpt = sub.add_option("--w0-range", f.w0Range,
                                  "bandlimited: orientation range MIN MAX (default 0 2pi)")
                       ->expected(2)
                       ->type_name("MIN MAX");
    sub.add_option("--impulses", f.impulses,
                   fmt::format("impulses per kernel, 1..{}", gabor::kMaxImpulsesPerKernel))
        ->capture_default_str();
    addSeedOption(sub, f.seed, "random seed (0..4294967295)");
    sub.add_option("--seeding", f.seeding,
                   "mixed (hashed per-cell seeds) | paper (Morton code + seed, as in 2009)")
        ->capture_default_str();
}

gabor::GaborParams noiseParamsFromFlags(const NoiseFlags& o) {
    if (given(o.KOpt)) requireFinite("--K", {o.K});
    if (given(o.aOpt)) requireFinite("--a", {o.a});
    if (given(o.F0Opt)) requireFinite("--F0", {o.F0});
    if (given(o.w0Opt)) requireFinite("--w0", {o.w0});
    if (given(o.F0RangeOpt)) requireFinite("--F0-range", {o.F0Range[0], o.F0Range[1]});
    if (given(o.w0RangeOpt)) requireFinite("--w0-range", {o.w0Range[0], o.w0Range[1]});

    gabor::GaborParams p = o.defaults;
    const bool rangeGiven = given(o.F0RangeOpt) || given(o.w0RangeOpt);
    if (given(o.typeOpt)) {
        const auto t = gabor::parseNoiseType(o.type);
        if (!t) {
            fail(
                fmt::format("--type: unknown noise type '{}' (anisotropic, isotropic, "
                            "bandlimited)",
                            o.type));
        }
        p.type = *t;
    } else if (rangeGiven) {
        p.type = gabor::NoiseType::BandLimited;  // a range only means something there
    }
    const auto seeding = gabor::parseSeeding(o.seeding);
    if (!seeding) fail(fmt::format("--seeding: unknown seeding '{}' (mixed, paper)", o.seeding));
    p.seeding = *seeding;

    // A flag the chosen type ignores would silently give a different noise than asked for.
    const std::string typeName(gabor::toString(p.type));
    if (p.type != gabor::NoiseType::BandLimited) {
        for (const auto& [opt, flag] :
             {std::pair{o.F0RangeOpt, "--F0-range"}, std::pair{o.w0RangeOpt, "--w0-range"}}) {
            if (given(opt)) {
                fail(fmt::format("{}: only used by --type bandlimited, not {}", flag, typeName));
            }
        }
    } else {
        if (given(o.F0Opt)) fail("--F0: bandlimited noise takes its frequencies from --F0-range");
        if (given(o.w0Opt)) fail("--w0: bandlimited noise takes its orientations from --w0-range");
    }
    if (p.type == gabor::NoiseType::Isotropic && given(o.w0Opt)) {
        fail(
            "--w0: isotropic noise draws every impulse's orientation uniformly; use --type "
            "anisotropic, or bandlimited with --w0-range");
    }

    p.K = o.K;
    p.a = o.a;
    p.F0 = o.F0;
    p.w0 = o.w0;
    if (given(o.F0RangeOpt)) {
        p.F0Min = o.F0Range[0];
        p.F0Max = o.F0Range[1];
    }
    if (given(o.w0RangeOpt)) {
        p.w0Min = o.w0Range[0];
        p.w0Max = o.w0Range[1];
    }
    p.impulsesPerKernel = o.impulses;
    p.seed = o.seed;
    if (std::string error = gabor::validateParams(p); !error.empty()) fail("--" + error);
    return p;
}

std::string noiseFlagsString(const gabor::GaborParams& p) {
    std::string s = fmt::format("--type {} --K {} --a {}", gabor::toString(p.type), p.K, p.a);
    if (p.type == gabor::NoiseType::BandLimited) {
        s += fmt::format(" --F0-range {} {} --w0-range {} {}", p.F0Min, p.F0Max, p.w0Min, p.w0Max);
    } else {
        s += fmt::format(" --F0 {}", p.F0);
        if (p.type == gabor::NoiseType::Anisotropic) s += fmt::format(" --w0 {}", p.w0);
    }
    s += fmt::format(" --impulses {} --seed {} --seeding {}", p.impulsesPerKernel, p.seed,
                     gabor::toString(p.seeding));
    return s;
}

}  // namespace gabortrace::cli
