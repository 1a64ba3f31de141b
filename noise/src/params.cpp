#include "gabor/params.h"

#include <cmath>
#include <sstream>

namespace gabor {
namespace {

bool finite(double v) { return std::isfinite(v); }

std::string describe(std::string_view name, double value, std::string_view requirement) {
    std::ostringstream s;
    s << name << " = " << value << ": " << requirement;
    return s.str();
}

}  // namespace

std::string validateParams(const GaborParams& p) {
    if (!finite(p.K)) return describe("K", p.K, "must be a finite number");
    if (!finite(p.a) || p.a <= 0.0) return describe("a", p.a, "must be finite and > 0");
    if (p.a < 1e-6 || p.a > 1e6) return describe("a", p.a, "must lie in [1e-6, 1e6]");
    if (p.impulsesPerKernel <= 0 || p.impulsesPerKernel > kMaxImpulsesPerKernel) {
        return describe("impulses", p.impulsesPerKernel,
                        "must lie in [1, " + std::to_string(kMaxImpulsesPerKernel) + "]");
    }
    // NaN or inf is bad input in every field, also in one the chosen type does not read: it can
    // only come from a bug or a bad value, and would surface the day the type changes.
    if (!finite(p.F0)) return describe("F0", p.F0, "must be finite and >= 0");
    if (!finite(p.w0)) return describe("w0", p.w0, "must be a finite number");
    if (!finite(p.F0Min)) return describe("F0-range min", p.F0Min, "must be finite and >= 0");
    if (!finite(p.F0Max)) return describe("F0-range max", p.F0Max, "must be finite and >= 0");
    if (!finite(p.w0Min)) return describe("w0-range min", p.w0Min, "must be finite");
    if (!finite(p.w0Max)) return describe("w0-range max", p.w0Max, "must be finite");
    switch (p.type) {
        case NoiseType::Anisotropic:
        case NoiseType::Isotropic:
            if (p.F0 < 0.0) return describe("F0", p.F0, "must be finite and >= 0");
            break;
        case NoiseType::BandLimited:
            if (p.F0Min < 0.0) return describe("F0-range min", p.F0Min, "must be finite and >= 0");
            if (p.F0Max < 0.0) return describe("F0-range max", p.F0Max, "must be finite and >= 0");
            if (p.F0Min > p.F0Max)
                return describe("F0-range", p.F0Min, "min must not exceed max " +
                                                         std::to_string(p.F0Max));
            if (p.w0Min > p.w0Max)
                return describe("w0-range", p.w0Min, "min must not exceed max " +
                                                         std::to_string(p.w0Max));
            break;
    }
    return {};
}

std::string_view toString(NoiseType type) {
    switch (type) {
        case NoiseType::Anisotropic: return "anisotropic";
        case NoiseType::Isotropic: return "isotropic";
        case NoiseType::BandLimited: return "bandlimited";
    }
    return "unknown";
}

std::optional<NoiseType> parseNoiseType(std::string_view name) {
    if (name == "anisotropic") return NoiseType::Anisotropic;
    if (name == "isotropic") return NoiseType::Isotropic;
    if (name == "bandlimited" || name == "band-limited") return NoiseType::BandLimited;
    return std::nullopt;
}

std::string_view toString(Seeding seeding) {
    return seeding == Seeding::Mixed ? "mixed" : "paper";
}

std::optional<Seeding> parseSeeding(std::string_view name) {
    if (name == "mixed") return Seeding::Mixed;
    if (name == "paper") return Seeding::Paper;
    return std::nullopt;
}

std::string_view toString(Window window) {
    return window == Window::Truncated ? "truncated" : "smooth";
}

std::optional<Window> parseWindow(std::string_view name) {
    if (name == "truncated") return Window::Truncated;
    if (name == "smooth") return Window::Smooth;
    return std::nullopt;
}

}  // namespace gabor
