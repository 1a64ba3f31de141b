#include "geometry/camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace gabortrace {

RenderCamera::RenderCamera(const Camera& camera, int width, int height)
    : type_(camera.type), width_(width), height_(height) {
    const glm::mat4& m = camera.cameraToWorld;
    position_ = glm::vec3(m[3]);
    // Node transforms may scale; the camera frame keeps only the rotation.
    right_ = glm::normalize(glm::vec3(m[0]));
    up_ = glm::normalize(glm::vec3(m[1]));
    forward_ = -glm::normalize(glm::vec3(m[2]));
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    if (type_ == Camera::Type::Perspective) {
        halfHeight_ = std::tan(0.5f * camera.yfov);
        halfWidth_ = halfHeight_ * aspect;
    } else {
        // glTF gives both magnifications; keep ymag and follow the image's aspect so pixels
        // stay square whatever --res says.
        halfHeight_ = camera.ymag;
        halfWidth_ = camera.ymag * aspect;
    }
    znear_ = std::max(0.0f, camera.znear);
}

CameraRay RenderCamera::generateRay(glm::vec2 film) const {
    const float sx = (2.0f * film.x / width_ - 1.0f) * halfWidth_;
    const float sy = (1.0f - 2.0f * film.y / height_) * halfHeight_;
    CameraRay ray;
    const glm::vec3 ex = (2.0f * halfWidth_ / width_) * right_;
    const glm::vec3 ey = (-2.0f * halfHeight_ / height_) * up_;
    if (type_ == Camera::Type::Perspective) {
        const glm::vec3 d = sx * right_ + sy * up_ + forward_;
        const float len = glm::length(d);
        ray.origin = position_;
        ray.direction = d / len;
        ray.tMin = znear_ * len;  // the near plane is at depth znear along the axis
        ray.dDdx = (ex - ray.direction * glm::dot(ray.direction, ex)) / len;
        ray.dDdy = (ey - ray.direction * glm::dot(ray.direction, ey)) / len;
    } else {
        ray.origin = position_ + sx * right_ + sy * up_;
        ray.direction = forward_;
        ray.tMin = 0.0f;  // glTF's orthographic znear may be 0; rays start on the lens plane
        ray.dOdx = ex;
        ray.dOdy = ey;
    }
    return ray;
}

std::optional<glm::vec2> RenderCamera::project(const glm::vec3& world) const {
    const glm::vec3 d = world - position_;
    const float z = glm::dot(d, forward_);
    float sx = glm::dot(d, right_), sy = glm::dot(d, up_);
    if (type_ == Camera::Type::Perspective) {
        if (z <= 0.0f) return std::nullopt;
        sx /= z;
        sy /= z;
    }
    return glm::vec2((sx / halfWidth_ + 1.0f) * 0.5f * width_,
                     (1.0f - sy / halfHeight_) * 0.5f * height_);
}

float RenderCamera::viewDepth(const glm::vec3& world) const {
    return glm::dot(world - position_, forward_);
}

Camera defaultCamera(const Bounds& bounds, float aspect) {
    Camera cam;
    cam.name = "default";
    cam.type = Camera::Type::Perspective;
    cam.yfov = 0.6f;  // about 34 degrees
    glm::vec3 centre(0.0f), extent(1.0f);
    if (!bounds.empty()) {
        centre = 0.5f * (bounds.lo + bounds.hi);
        extent = bounds.hi - bounds.lo;
    }
    const float radius = std::max(0.5f * glm::length(extent), 1e-3f);
    const float halfFov =
        0.5f *
        std::min(cam.yfov, 2.0f * std::atan(std::tan(0.5f * cam.yfov) * std::max(aspect, 1e-3f)));
    const float distance = radius / std::sin(halfFov) * 1.02f;
    // From the front (+Z), turned 25 degrees to the right and raised 20 degrees.
    const float yaw = 0.436f, pitch = 0.349f;
    const glm::vec3 back(std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                         std::cos(yaw) * std::cos(pitch));
    const glm::vec3 right = glm::normalize(glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), back));
    const glm::vec3 up = glm::cross(back, right);
    const glm::vec3 eye = centre + distance * back;
    cam.cameraToWorld = glm::mat4(glm::vec4(right, 0.0f), glm::vec4(up, 0.0f),
                                  glm::vec4(back, 0.0f), glm::vec4(eye, 1.0f));
    cam.znear = std::max(1e-4f, (distance - radius) * 0.5f);
    return cam;
}

Camera selectCamera(const Scene& scene, const std::string& spec, float aspect) {
    if (spec.empty()) {
        return scene.cameras.empty() ? defaultCamera(scene.worldBounds, aspect) : scene.cameras[0];
    }
    const bool numeric =
        std::all_of(spec.begin(), spec.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (numeric && spec.size() < 10) {
        const std::size_t i = std::stoul(spec);
        if (i < scene.cameras.size()) return scene.cameras[i];
    }
    for (const Camera& c : scene.cameras) {
        if (c.name == spec) return c;
    }
    std::string names;
    for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
        names += (i ? ", " : "") + std::to_string(i) +
                 (scene.cameras[i].name.empty() ? "" : " '" + scene.cameras[i].name + "'");
    }
    throw std::runtime_error(
        "--camera: no camera '" + spec + "' in " + scene.source.string() +
        (scene.cameras.empty() ? " (it has no cameras)" : " (it has " + names + ")"));
}

}  // namespace gabortrace
