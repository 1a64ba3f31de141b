// Parameters of a Gabor noise and their validation.
// Every consumer (CLI, glTF extension, tests) validates through validateParams(), so a bad
// value gets the same message everywhere.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace gabor {

enum class NoiseType { Anisotropic, Isotropic, BandLimited };

// Mixed passes the per-cell seed through a 32-bit finaliser before the LCG; Paper uses the
// Morton code plus offset directly, as Lagae et al. 2009 do (and inherits its ~3% variance bias).
enum class Seeding { Mixed, Paper };

// The kernel's envelope beyond the Gaussian. Truncated cuts it at r, 5% of its peak (a step in
// the value and a ridge in the gradient there); Smooth multiplies it by (1 - d^2/r^2)^2 inside
// r, so that the kernel and its first derivative vanish at r (docs/relief.md, "Smooth window").
enum class Window { Truncated, Smooth };

// Largest number of impulses per kernel we accept: past it the cost grows with no visible
// change (the noise is Gaussian long before), and Knuth's Poisson product (exp(-mean), mean =
// N/pi per cell) would approach the end of double's range.
inline constexpr int kMaxImpulsesPerKernel = 1024;

struct GaborParams {
    NoiseType type = NoiseType::Isotropic;
    double K = 1.0;                      // kernel magnitude
    double a = 0.05;                     // envelope width (1 / noise units)
    double F0 = 0.0625;                  // frequency magnitude (cycles / noise unit)
    double w0 = 0.7853981633974483;      // frequency orientation (radians)
    double F0Min = 0.0625, F0Max = 0.0625;  // band-limited: F0 range
    double w0Min = 0.0, w0Max = 6.283185307179586;  // band-limited: orientation range
    int impulsesPerKernel = 64;
    std::uint32_t seed = 1;
    Seeding seeding = Seeding::Mixed;
    Window window = Window::Truncated;
};

// Empty when valid; otherwise one line naming the parameter and what is wrong with it.
std::string validateParams(const GaborParams& params);

std::string_view toString(NoiseType type);
std::optional<NoiseType> parseNoiseType(std::string_view name);
std::string_view toString(Seeding seeding);
std::optional<Seeding> parseSeeding(std::string_view name);
std::string_view toString(Window window);
std::optional<Window> parseWindow(std::string_view name);

}  // namespace gabor
