// Colour ramps: maps from a scalar in [0, 1] to a display colour, used for colour noise,
// spectrum views and error heat maps. The named ramps are defined here by their own control
// points; custom ramps come from "position:#rrggbb,..." strings (the CLI's --ramp).
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace gabortrace {

// Stops hold sRGB-encoded (display) colours and the ramp interpolates linearly in that
// encoding: equal steps of t then give roughly equal steps of perceived lightness, which is
// what a data ramp is for (interpolating in linear light would crowd the dark end).
class ColorRamp {
public:
    struct Stop {
        float position;   // in [0, 1], non-decreasing along the ramp
        glm::vec3 color;  // sRGB-encoded, each channel in [0, 1]
    };

    // Throws std::invalid_argument unless there are at least two stops, positions are finite,
    // in [0, 1] and non-decreasing, and colour channels are finite and in [0, 1]. Two stops at
    // the same position make a hard edge.
    explicit ColorRamp(std::vector<Stop> stops);

    // The colour at t; t is clamped to [0, 1] and NaN maps to the colour at 0. Below the first
    // stop and above the last the end colours extend.
    glm::vec3 operator()(float t) const;

    const std::vector<Stop>& stops() const { return stops_; }

private:
    std::vector<Stop> stops_;
};

// Names accepted by namedColorRamp(), in the order help texts list them.
std::span<const std::string_view> colorRampNames();

// The built-in ramps: "grey" (also "gray"), "deep" (violet, blue, teal, green, yellow: a
// perceptually ordered ramp for data), "ember" (black, purple, red, orange, pale yellow),
// "terrain" (water, sand, grass, rock, snow: height noise as a landscape), "diverge" (blue,
// white, red: for signed data centred on 0.5). Empty for an unknown name.
std::optional<ColorRamp> namedColorRamp(std::string_view name);

// Parses "0:#000000,0.5:#ff8000,1:#ffffff" (spaces around items allowed). Throws
// std::invalid_argument with one line naming the offending stop and what is wrong.
ColorRamp parseColorRamp(std::string_view spec);

// Inverse of linearToSrgb() (IEC 61966-2-1), for values in [0, 1].
float srgbToLinear(float v);

}  // namespace gabortrace
