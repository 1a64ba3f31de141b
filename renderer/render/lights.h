// The lights of a render: KHR_lights_punctual point, spot and directional lights,
// emissive triangles as area lights (uniform by area), and an optional environment. Next-
// event estimation picks one light by estimated power and samples a direction toward it;
// the same densities are given back for MIS when a BSDF-sampled ray finds an emitter.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "geometry/surface.h"
#include "render/environment.h"
#include "sampling/distribution.h"
#include "scene/scene.h"
#include "shading/material.h"

namespace gabortrace {

struct LightSample {
    glm::vec3 direction{0.0f};  // unit, from the shading point toward the light
    float distance = std::numeric_limits<float>::infinity();
    glm::vec3 radiance{0.0f};  // arriving at the shading point (irradiance scale for deltas)
    float pdf = 0.0f;          // solid angle density times selection probability; for
                               // delta lights the selection probability alone
    bool delta = false;
    bool valid = false;
};

class LightSet {
public:
    // Every reference must outlive this object; `environment` may be null.
    LightSet(const Scene& scene, const SurfaceGeometry& geometry, const MaterialSystem& materials,
             const Environment* environment);

    bool empty() const { return entries_.empty(); }
    std::size_t size() const { return entries_.size(); }

    // One light chosen by u.x (which is then rescaled within the chosen light's share of
    // [0, 1), so the pair stays stratified) and a point or direction on it from the pair.
    LightSample sample(const glm::vec3& p, glm::vec2 u) const;

    // Density with which sample() would have produced direction `direction` from `p` toward
    // the emissive triangle hit at `hitPoint`, or toward the environment.
    float trianglePdf(const glm::vec3& p, const SurfacePoint& hitPoint) const;
    float environmentPdf(const glm::vec3& direction) const;
    // The environment's share of light selection (its pdf is this times Environment::pdf).
    float environmentSelectionProbability() const;

    const Environment* environment() const { return environment_; }

private:
    struct Entry {
        enum class Kind { Punctual, Triangle, Environment } kind;
        std::uint32_t index;      // into Scene::lights, or the instance
        std::uint32_t primitive;  // triangle
        float area = 0.0f;
    };

    const Scene& scene_;
    const SurfaceGeometry& geometry_;
    const MaterialSystem& materials_;
    const Environment* environment_;
    std::vector<Entry> entries_;
    Distribution1D selection_;
    std::vector<std::int64_t> triangleBase_;  // per instance: entry of its triangle 0, or -1
    std::int64_t environmentEntry_ = -1;
};

// A punctual light's radiance scale toward `p` (irradiance for directional lights,
// intensity over distance squared with glTF's range window for the others).
LightSample samplePunctual(const Light& light, const glm::vec3& p);

}  // namespace gabortrace
