#include "texture/color_ramp.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gabortrace {
namespace {

constexpr std::array<std::string_view, 5> kRampNames = {"grey", "deep", "ember", "terrain",
                                                        "diverge"};

constexpr glm::vec3 hex(unsigned rgb) {
    return {static_cast<float>((rgb >> 16) & 0xffu) / 255.0f,
            static_cast<float>((rgb >> 8) & 0xffu) / 255.0f,
            static_cast<float>(rgb & 0xffu) / 255.0f};
}

std::string_view trim(std::string_view s) {
    const auto isSpace = [](char c) { return c == ' ' || c == '\t'; };
    while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
    while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
    return s;
}

int hexDigit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

[[noreturn]] void badStop(int index, std::string_view item, const std::string& what) {
    throw std::invalid_argument("stop " + std::to_string(index + 1) + " '" + std::string(item) +
                                "': " + what);
}

}  // namespace

ColorRamp::ColorRamp(std::vector<Stop> stops) : stops_(std::move(stops)) {
    if (stops_.size() < 2) throw std::invalid_argument("a colour ramp needs at least two stops");
    for (std::size_t k = 0; k < stops_.size(); ++k) {
        const Stop& s = stops_[k];
        const std::string which = "stop " + std::to_string(k + 1);
        if (!std::isfinite(s.position) || s.position < 0.0f || s.position > 1.0f) {
            throw std::invalid_argument(which + ": position must lie in [0, 1]");
        }
        if (k > 0 && s.position < stops_[k - 1].position) {
            throw std::invalid_argument(which + ": positions must not decrease");
        }
        for (int c = 0; c < 3; ++c) {
            if (!std::isfinite(s.color[c]) || s.color[c] < 0.0f || s.color[c] > 1.0f) {
                throw std::invalid_argument(which + ": colour channels must lie in [0, 1]");
            }
        }
    }
}

glm::vec3 ColorRamp::operator()(float t) const {
    if (!(t >= 0.0f)) t = 0.0f;  // also catches NaN
    t = std::min(t, 1.0f);
    if (t <= stops_.front().position) return stops_.front().color;
    if (t >= stops_.back().position) return stops_.back().color;
    // First stop strictly beyond t: the segment [hi - 1, hi] contains t, and at a hard edge
    // (equal positions) the upper side's colour wins at the edge itself.
    const auto hi = std::upper_bound(stops_.begin(), stops_.end(), t,
                                     [](float v, const Stop& s) { return v < s.position; });
    const Stop& b = *hi;
    const Stop& a = *(hi - 1);
    const float span = b.position - a.position;
    const float u = span > 0.0f ? (t - a.position) / span : 1.0f;
    return a.color + (b.color - a.color) * u;
}

std::span<const std::string_view> colorRampNames() { return kRampNames; }

std::optional<ColorRamp> namedColorRamp(std::string_view name) {
    using S = ColorRamp::Stop;
    if (name == "grey" || name == "gray") {
        return ColorRamp({S{0.0f, hex(0x000000)}, S{1.0f, hex(0xffffff)}});
    }
    if (name == "deep") {
        return ColorRamp({S{0.0f, hex(0x3b0f5c)}, S{0.25f, hex(0x3a4f8e)},
                          S{0.5f, hex(0x23838c)}, S{0.75f, hex(0x4fbe6a)},
                          S{1.0f, hex(0xf2e33a)}});
    }
    if (name == "ember") {
        return ColorRamp({S{0.0f, hex(0x05030f)}, S{0.25f, hex(0x3d1266)},
                          S{0.5f, hex(0x9a2c6e)}, S{0.75f, hex(0xf2694c)},
                          S{1.0f, hex(0xfcf3c0)}});
    }
    if (name == "terrain") {
        return ColorRamp({S{0.0f, hex(0x142f5c)}, S{0.38f, hex(0x3f7fbf)},
                          S{0.45f, hex(0xe3d49c)}, S{0.5f, hex(0x78b356)},
                          S{0.68f, hex(0x3d7a2f)}, S{0.8f, hex(0x876846)},
                          S{0.9f, hex(0xa8a39a)}, S{0.96f, hex(0xf4f4f4)},
                          S{1.0f, hex(0xffffff)}});
    }
    if (name == "diverge") {
        return ColorRamp({S{0.0f, hex(0x2b4fa3)}, S{0.5f, hex(0xf2f2f2)},
                          S{1.0f, hex(0xb2262e)}});
    }
    return std::nullopt;
}

ColorRamp parseColorRamp(std::string_view spec) {
    std::vector<ColorRamp::Stop> stops;
    int index = 0;
    std::string_view rest = spec;
    if (trim(spec).empty()) throw std::invalid_argument("empty ramp, expected pos:#rrggbb,...");
    while (true) {
        const std::size_t comma = rest.find(',');
        const std::string_view item = trim(rest.substr(0, comma));
        const std::size_t colon = item.find(':');
        if (colon == std::string_view::npos) badStop(index, item, "expected position:#rrggbb");
        const std::string_view pos = trim(item.substr(0, colon));
        const std::string_view col = trim(item.substr(colon + 1));

        float position = 0.0f;
        const auto [end, ec] = std::from_chars(pos.data(), pos.data() + pos.size(), position);
        if (pos.empty() || ec != std::errc() || end != pos.data() + pos.size()) {
            badStop(index, item, "position '" + std::string(pos) + "' is not a number");
        }
        if (!std::isfinite(position) || position < 0.0f || position > 1.0f) {
            badStop(index, item, "position must lie in [0, 1]");
        }
        if (!stops.empty() && position < stops.back().position) {
            badStop(index, item, "positions must not decrease");
        }
        if (col.size() != 7 || col[0] != '#' ||
            !std::all_of(col.begin() + 1, col.end(), [](char c) { return hexDigit(c) >= 0; })) {
            badStop(index, item, "colour '" + std::string(col) + "' is not #rrggbb");
        }
        glm::vec3 color;
        for (int c = 0; c < 3; ++c) {
            const int byte = hexDigit(col[1 + 2 * c]) * 16 + hexDigit(col[2 + 2 * c]);
            color[c] = static_cast<float>(byte) / 255.0f;
        }
        stops.push_back({position, color});
        ++index;
        if (comma == std::string_view::npos) break;
        rest = rest.substr(comma + 1);
    }
    if (stops.size() < 2) {
        throw std::invalid_argument("a ramp needs at least two stops, e.g. 0:#000000,1:#ffffff");
    }
    return ColorRamp(std::move(stops));
}

float srgbToLinear(float v) {
    if (!(v > 0.0f)) return 0.0f;
    if (v >= 1.0f) return 1.0f;
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

}  // namespace gabortrace
