// The Gabor noise flags shared by the subcommands that make a noise (--type, --K, --a, --F0,
// --w0, --F0-range, --w0-range, --impulses, --seed, --seeding, --window): one registration and
// one conversion to validated parameters, so every command infers and rejects alike.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "gabor/params.h"
#include "output/noise_request.h"

namespace gabortrace::cli {

struct NoiseFlags {
    gabor::GaborParams defaults;  // what an absent flag means (and --help shows)
    std::string type;
    double K = 0, a = 0, F0 = 0, w0 = 0;
    std::vector<double> F0Range, w0Range;
    int impulses = 0;
    std::uint32_t seed = 0;
    std::string seeding;
    std::string window;
    // Which flags were given, for inference and for rejecting flags the type would ignore.
    CLI::Option *typeOpt = nullptr, *KOpt = nullptr, *aOpt = nullptr, *F0Opt = nullptr,
                *w0Opt = nullptr, *F0RangeOpt = nullptr, *w0RangeOpt = nullptr;
};

// Adds the noise flags to `sub`, bound to `flags` (which must outlive parsing), with `defaults`.
void addNoiseFlags(CLI::App& sub, NoiseFlags& flags, const gabor::GaborParams& defaults);

// The parameters the flags describe. Only range flags given means --type bandlimited; a flag
// the type does not use is an error; every value is checked by gabor::validateParams. Throws
// std::runtime_error with one line naming the flag.
gabor::GaborParams noiseParamsFromFlags(const NoiseFlags& flags);

// Flags that reproduce exactly these parameters (output/noise_request.h, shared with the
// explorer's command-line export).
using gabortrace::noiseFlagsString;

}  // namespace gabortrace::cli
