// The analytic aliasing test bed of `gabortrace plane`: a pinhole camera above the infinite
// plane y = 0, with the pixel-to-plane mapping and its Jacobian in closed form (no ray tracing),
// so that the pixel footprint is known exactly from tiny (near) to unbounded (the horizon).
#pragma once

#include <optional>
#include <string>

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>

namespace gabortrace {

// World: y up, the camera at (0, height, 0) looking along +z, tilted down by the pitch; the
// image x axis is world +x. Noise coordinates on the plane are scale * (X, Z): noise x to the
// right, noise y away from the camera.
struct PlaneView {
    double height = 1.0;        // camera height above the plane, world units (> 0)
    double pitchDegrees = 8.0;  // angle of the view direction below the horizon, (0, 90)
    double fovDegrees = 60.0;   // horizontal field of view, (0, 180)
    int width = 256, heightPixels = 144;
    double scale = 50.0;  // noise units per world unit (> 0)
};

// Empty when valid, else one line naming the flag (--height, --pitch, --fov, --res, --scale).
std::string validatePlaneView(const PlaneView& view);

// Pixel coordinates are continuous: pixel (i, j) covers [i, i + 1) x [j, j + 1), its centre is
// (i + 0.5, j + 0.5), row 0 is the top of the image.
class PlaneCamera {
public:
    // Throws std::invalid_argument with validatePlaneView's message.
    explicit PlaneCamera(const PlaneView& view);

    const PlaneView& view() const { return view_; }

    // Signed distance of the pixel position below the horizon line, in pixels (measured along
    // the image's y axis); the ray through it meets the plane exactly when it is > 0.
    double pixelsBelowHorizon(glm::dvec2 pixel) const;
    // The image row (continuous y) of the horizon; may lie outside the image.
    double horizonRow() const { return horizonRow_; }

    // The noise-space point the ray through `pixel` hits, or nothing above the horizon.
    std::optional<glm::dvec2> noisePoint(glm::dvec2 pixel) const;
    // d(noise point) / d(pixel) in closed form: column 0 is d/dpx, column 1 d/dpy (noise units
    // per pixel). Only meaningful below the horizon.
    glm::dmat2 jacobian(glm::dvec2 pixel) const;
    // Distance from the camera to the hit point along the ray, world units (below the horizon).
    double distance(glm::dvec2 pixel) const;

private:
    // v = (py - H/2) t is the ray's image-plane offset down; den = sin(pitch) + v cos(pitch).
    double offsetRight(double px) const { return (px - 0.5 * view_.width) * pixelAngle_; }
    double offsetDown(double py) const { return (py - 0.5 * view_.heightPixels) * pixelAngle_; }
    double denominator(double py) const { return sinPitch_ + offsetDown(py) * cosPitch_; }

    PlaneView view_;
    double pixelAngle_;  // t = 2 tan(fov / 2) / width: image-plane units per pixel at distance 1
    double sinPitch_, cosPitch_;
    double horizonRow_;
};

}  // namespace gabortrace
