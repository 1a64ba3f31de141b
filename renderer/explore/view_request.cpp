#include "explore/view_request.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/core.h>

#include "explore/request_gate.h"
#include "scene/noise_json.h"

namespace gabortrace::explore {
namespace {

// Points beyond this many kernel radii from the origin lose whole cells to float rounding
// (the same bound as `gabortrace noise`'s image span).
constexpr double kMaxReachInRadii = 16777216.0;
constexpr double kMaxTiltDegrees = 89.0;

const std::initializer_list<std::string_view> kFields = {"type",
                                                         "K",
                                                         "a",
                                                         "F0",
                                                         "w0",
                                                         "F0-range",
                                                         "w0-range",
                                                         "impulses",
                                                         "seed",
                                                         "seeding",
                                                         "window",
                                                         "res",
                                                         "scale",
                                                         "x",
                                                         "y",
                                                         "tilt",
                                                         "filter",
                                                         "colormap",
                                                         "ramp",
                                                         "spectrum-zoom",
                                                         "format",
                                                         "shading",
                                                         "channel",
                                                         "material",
                                                         "slot",
                                                         "uv-scale",
                                                         "height",
                                                         "normal-scale",
                                                         "spp",
                                                         "name"};

[[noreturn]] void badRequest(const std::string& message) {
    throw RequestError(message);
}

// "N" or "W,H".
std::pair<int, int> parseRes(const std::string& s) {
    auto whole = [&](std::string_view t) -> std::optional<int> {
        if (t.empty() || t.size() > 9 ||
            !std::all_of(t.begin(), t.end(), [](char c) { return c >= '0' && c <= '9'; }))
            return std::nullopt;
        return std::stoi(std::string(t));
    };
    const auto comma = s.find(',');
    const auto w = whole(std::string_view(s).substr(0, comma));
    const auto h = comma == std::string::npos ? w : whole(std::string_view(s).substr(comma + 1));
    if (!w || !h) badRequest(fmt::format("res = '{}': expected N or W,H (whole numbers)", s));
    return {*w, *h};
}

}  // namespace

ViewRequest parseViewRequest(const QueryParams& params, int maxResolution,
                             const std::string& channel) {
    const QueryFields q(params, kFields);
    ViewRequest r;
    r.params = noiseParamsFromFields(noiseFieldsFrom(q), gabor::GaborParams{}, "");

    NoiseImageFields f;
    if (const auto res = q.text("res")) std::tie(f.width, f.height) = parseRes(*res);
    f.scale = q.number("scale");
    f.spectrumZoom = q.number("spectrum-zoom");
    f.colormap = q.text("colormap");
    f.ramp = q.text("ramp");
    r.image = noiseImageSettings(f, r.params, maxResolution, "");
    r.colouring = {f.colormap, f.ramp};

    r.tiltDegrees = q.number("tilt").value_or(0.0);
    if (!std::isfinite(r.tiltDegrees) || r.tiltDegrees < 0.0 || r.tiltDegrees > kMaxTiltDegrees) {
        badRequest(
            fmt::format("tilt = {}: must lie in [0, {}] degrees", r.tiltDegrees, kMaxTiltDegrees));
    }
    r.viewport.scale = r.image.scale;
    r.viewport.stretch = 1.0 / std::cos(r.tiltDegrees * std::numbers::pi / 180.0);
    r.viewport.origin = {q.number("x").value_or(0.0), q.number("y").value_or(0.0)};
    const double radius = gabor::kernelRadius(r.params.a);
    for (const auto& [name, v] :
         {std::pair{"x", r.viewport.origin.x}, std::pair{"y", r.viewport.origin.y}}) {
        const double span =
            std::max(r.image.width, r.image.height) * r.viewport.stretch / r.image.scale;
        const double reach = (std::abs(v) + span) / radius;
        if (!std::isfinite(v) || !(reach <= kMaxReachInRadii)) {
            badRequest(fmt::format(
                "{} = {}: the view would reach {:.3g} kernel radii from the origin (at most "
                "{:.3g})",
                name, v, reach, kMaxReachInRadii));
        }
    }
    const std::string filter = q.text("filter").value_or("none");
    if (filter != "none" && filter != "analytic") {
        badRequest("filter = '" + filter + "': expected none or analytic");
    }
    r.viewport.filtered = filter == "analytic";

    const std::string format = q.text("format").value_or("png");
    if (format != "png" && format != "f32") {
        badRequest("format = '" + format + "': expected png or f32");
    }
    r.format = format == "png" ? ImageFormat::Png : ImageFormat::Float32;
    const std::string shading = q.text("shading").value_or("flat");
    if (shading != "flat" && shading != "height") {
        badRequest("shading = '" + shading + "': expected flat or height");
    }
    r.height = shading == "height";
    r.channel = q.text("channel").value_or(channel);
    RequestGate::checkChannelName(r.channel);

    if (const auto m = q.text("material")) {
        const bool digits =
            !m->empty() && m->size() <= 9 &&
            std::all_of(m->begin(), m->end(), [](char c) { return c >= '0' && c <= '9'; });
        if (digits) {
            r.target.material = static_cast<std::size_t>(std::stoul(*m));
        } else {
            r.target.material = *m;
        }
    }
    if (const auto s = q.text("slot")) {
        const bool known =
            std::any_of(std::begin(noisejson::kSlots), std::end(noisejson::kSlots),
                        [&](noisejson::Slot slot) { return noisejson::slotKey(slot) == *s; });
        if (!known) badRequest("slot = '" + *s + "': expected " + noisejson::slotList());
        r.target.slot = *s;
    }
    // The relief's limits are the extension's (docs/relief.md), checked here so that the page
    // hears of them at once, not when the preview applies the overlay.
    if (const auto h = q.number("height")) {
        if (!std::isfinite(*h) || *h <= 0.0 || *h > 1e6) {
            badRequest(fmt::format("height = {}: must be finite, > 0 and at most 1e6", *h));
        }
        r.target.height = *h;
    }
    if (const auto n = q.number("normal-scale")) {
        if (!std::isfinite(*n) || std::abs(*n) > 1e6) {
            badRequest(fmt::format("normal-scale = {}: must be finite, |scale| <= 1e6", *n));
        }
        r.target.normalScale = *n;
    }
    if (const auto u = q.number("uv-scale")) {
        if (!std::isfinite(*u) || *u <= 0.0 || *u > 1e6) {
            badRequest(fmt::format("uv-scale = {}: must be finite, > 0 and at most 1e6", *u));
        }
        r.target.uvScale = *u;
    }
    r.haveSpp = q.integer("spp").value_or(0);
    if (r.haveSpp < 0) badRequest(fmt::format("spp = {}: must be >= 0", r.haveSpp));
    r.name = q.text("name").value_or("");
    return r;
}

}  // namespace gabortrace::explore
