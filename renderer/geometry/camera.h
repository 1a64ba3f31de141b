// Cameras for rendering: glTF perspective and orthographic cameras turned into ray
// generators for an image of a given resolution, the default camera that frames a scene
// without one, and `--camera INDEX|NAME` resolution.
#pragma once

#include <optional>
#include <string>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "scene/scene.h"

namespace gabortrace {

struct CameraRay {
    glm::vec3 origin{0.0f};
    glm::vec3 direction{0.0f, 0.0f, -1.0f};  // unit length
    float tMin = 0.0f;                       // the near plane along this ray
    // Change of origin and direction per pixel in x and y (ray_differentials.h).
    glm::vec3 dOdx{0.0f}, dOdy{0.0f}, dDdx{0.0f}, dDdy{0.0f};
    // The film position's offset from its pixel's centre, in pixels (the pixel filter's
    // jitter), set by the render loop: texture lookups moved back to the pixel centre
    // (FootprintMode::PixelCentre) trace the ray through filmPosition - pixelOffset.
    glm::vec2 pixelOffset{0.0f};
    glm::vec2 filmPosition{0.0f};
};

class RenderCamera {
public:
    RenderCamera(const Camera& camera, int width, int height);

    // A ray through film position `film`, in pixels from the top-left corner of the full
    // image (pixel (i, j) covers [i, i+1) x [j, j+1)).
    CameraRay generateRay(glm::vec2 film) const;
    // The film position a world point projects to, or nothing when it is behind the camera.
    std::optional<glm::vec2> project(const glm::vec3& world) const;

    const glm::vec3& position() const { return position_; }
    const glm::vec3& forward() const { return forward_; }
    // Depth of a point along the viewing axis (what the depth layer records).
    float viewDepth(const glm::vec3& world) const;

private:
    Camera::Type type_;
    int width_, height_;
    glm::vec3 position_, right_, up_, forward_;
    float halfHeight_, halfWidth_;  // tangents (perspective) or extents (orthographic)
    float znear_;
};

// A perspective camera looking at the centre of `bounds` from the front, a little from the
// right and above, far enough that the bounding sphere fits in the view.
Camera defaultCamera(const Bounds& bounds, float aspect);

// The scene's camera chosen by `spec` (an index, or a name), or the default camera when
// spec is empty and the scene has none (the first camera when it has some). Throws
// std::runtime_error naming --camera when spec matches nothing.
Camera selectCamera(const Scene& scene, const std::string& spec, float aspect);

}  // namespace gabortrace
