#include "noise_options.h"

#include <array>

#include <fmt/core.h>

#include "command_line.h"
#include "output/noise_request.h"

namespace gabortrace::cli {
namespace {

bool given(const CLI::Option* opt) {
    return opt != nullptr && opt->count() > 0;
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
    f.window = std::string(gabor::toString(d.window));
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
    sub.add_option("--window", f.window,
                   "kernel envelope: truncated (cut at 5% of its peak) | smooth (tapered by "
                   "(1 - d^2/r^2)^2, no step at the radius; docs/relief.md)")
        ->capture_default_str();
}

gabor::GaborParams noiseParamsFromFlags(const NoiseFlags& o) {
    // The checks themselves are shared with the explorer's HTTP API (output/noise_request.h).
    NoiseFields f;
    if (given(o.typeOpt)) f.type = o.type;
    if (given(o.KOpt)) f.K = o.K;
    if (given(o.aOpt)) f.a = o.a;
    if (given(o.F0Opt)) f.F0 = o.F0;
    if (given(o.w0Opt)) f.w0 = o.w0;
    if (given(o.F0RangeOpt)) f.F0Range = std::array<double, 2>{o.F0Range[0], o.F0Range[1]};
    if (given(o.w0RangeOpt)) f.w0Range = std::array<double, 2>{o.w0Range[0], o.w0Range[1]};
    f.impulses = o.impulses;
    f.seed = o.seed;
    f.seeding = o.seeding;
    f.window = o.window;
    return noiseParamsFromFields(f, o.defaults, "--");
}

}  // namespace gabortrace::cli
