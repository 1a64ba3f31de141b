#include "aliasing/plane_camera.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace gabortrace {
namespace {

constexpr int kMaxResolution = 16384;

}  // namespace

std::string validatePlaneView(const PlaneView& v) {
    std::ostringstream s;
    if (!std::isfinite(v.height) || v.height <= 0.0 || v.height > 1e6) {
        s << "--height = " << v.height << ": must be finite and in (0, 1e6] (world units)";
    } else if (!std::isfinite(v.pitchDegrees) || v.pitchDegrees <= 0.0 || v.pitchDegrees >= 90.0) {
        s << "--pitch = " << v.pitchDegrees
          << ": must lie strictly between 0 and 90 (degrees below the horizon)";
    } else if (!std::isfinite(v.fovDegrees) || v.fovDegrees <= 0.0 || v.fovDegrees >= 180.0) {
        s << "--fov = " << v.fovDegrees << ": must lie strictly between 0 and 180 (degrees)";
    } else if (v.width < 1 || v.width > kMaxResolution || v.heightPixels < 1 ||
               v.heightPixels > kMaxResolution) {
        s << "--res = " << v.width << " " << v.heightPixels << ": each size must lie in [1, "
          << kMaxResolution << "]";
    } else if (!std::isfinite(v.scale) || v.scale <= 0.0 || v.scale > 1e6) {
        s << "--scale = " << v.scale << ": must be finite and in (0, 1e6] (noise units per "
          << "world unit)";
    }
    return s.str();
}

PlaneCamera::PlaneCamera(const PlaneView& view) : view_(view) {
    if (std::string error = validatePlaneView(view); !error.empty()) {
        throw std::invalid_argument(error);
    }
    const double deg = std::numbers::pi / 180.0;
    pixelAngle_ = 2.0 * std::tan(0.5 * view.fovDegrees * deg) / view.width;
    sinPitch_ = std::sin(view.pitchDegrees * deg);
    cosPitch_ = std::cos(view.pitchDegrees * deg);
    // den = 0 where v = -tan(pitch).
    horizonRow_ = 0.5 * view.heightPixels - sinPitch_ / cosPitch_ / pixelAngle_;
}

double PlaneCamera::pixelsBelowHorizon(glm::dvec2 pixel) const {
    return denominator(pixel.y) / (pixelAngle_ * cosPitch_);
}

// The ray through (px, py) has direction D = (u, -(sin p + v cos p), cos p - v sin p) with
// u = offsetRight, v = offsetDown; it meets y = 0 at lambda = height / den, den = sin p + v cos p.
std::optional<glm::dvec2> PlaneCamera::noisePoint(glm::dvec2 pixel) const {
    const double den = denominator(pixel.y);
    if (!(den > 0.0)) return std::nullopt;
    const double lambda = view_.height / den;
    const double X = lambda * offsetRight(pixel.x);
    const double Z = lambda * (cosPitch_ - offsetDown(pixel.y) * sinPitch_);
    return view_.scale * glm::dvec2(X, Z);
}

// X = h u / den, Z = h (cos p - v sin p) / den, with du/dpx = dv/dpy = t and d den/dpy = t cos p:
// dX/dpx = h t / den, dX/dpy = -h u t cos p / den^2, dZ/dpx = 0,
// dZ/dpy = h t (-sin p den - (cos p - v sin p) cos p) / den^2 = -h t / den^2.
glm::dmat2 PlaneCamera::jacobian(glm::dvec2 pixel) const {
    const double den = denominator(pixel.y);
    const double ht = view_.height * pixelAngle_ * view_.scale;
    const double u = offsetRight(pixel.x);
    return glm::dmat2(ht / den, 0.0,                                   // d/dpx
                      -ht * u * cosPitch_ / (den * den), -ht / (den * den));  // d/dpy
}

double PlaneCamera::distance(glm::dvec2 pixel) const {
    const double u = offsetRight(pixel.x), v = offsetDown(pixel.y);
    // |D|^2 = u^2 + (sin p + v cos p)^2 + (cos p - v sin p)^2 = 1 + u^2 + v^2.
    return view_.height * std::sqrt(1.0 + u * u + v * v) / denominator(pixel.y);
}

}  // namespace gabortrace
