#include "render/lights.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "sampling/sampling.h"

namespace gabortrace {

LightSample samplePunctual(const Light& light, const glm::vec3& p) {
    LightSample s;
    s.delta = true;
    if (light.type == Light::Type::Directional) {
        const float len = glm::length(light.direction);
        if (!(len > 0.0f)) return s;
        s.direction = -light.direction / len;
        s.radiance = light.color * light.intensity;
        s.valid = true;
        return s;
    }
    const glm::vec3 d = light.position - p;
    const float dist2 = glm::dot(d, d);
    if (!(dist2 > 0.0f)) return s;
    const float dist = std::sqrt(dist2);
    s.direction = d / dist;
    s.distance = dist;
    float scale = light.intensity / dist2;
    if (light.range > 0.0f) {
        // The range window KHR_lights_punctual recommends: smooth to zero at `range`.
        const float r = dist / light.range;
        const float r4 = r * r * r * r;
        scale *= std::clamp(1.0f - r4, 0.0f, 1.0f);
    }
    if (light.type == Light::Type::Spot) {
        const float len = glm::length(light.direction);
        const glm::vec3 axis = len > 0.0f ? light.direction / len : glm::vec3(0.0f, 0.0f, -1.0f);
        const float cd = glm::dot(axis, -s.direction);
        const float cosOuter = std::cos(light.outerConeAngle);
        const float cosInner = std::cos(light.innerConeAngle);
        const float lightAngleScale = 1.0f / std::max(0.001f, cosInner - cosOuter);
        const float t = std::clamp((cd - cosOuter) * lightAngleScale, 0.0f, 1.0f);
        scale *= t * t;
    }
    s.radiance = light.color * scale;
    s.valid = scale > 0.0f;
    return s;
}

LightSet::LightSet(const Scene& scene, const SurfaceGeometry& geometry,
                   const MaterialSystem& materials, const Environment* environment)
    : scene_(scene), geometry_(geometry), materials_(materials), environment_(environment) {
    std::vector<float> power;
    float radius = 1.0f;
    if (!scene.worldBounds.empty()) {
        radius = std::max(1e-3f, 0.5f * glm::length(scene.worldBounds.hi - scene.worldBounds.lo));
    }
    const float disk = kPi * radius * radius;

    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        const Light& l = scene.lights[i];
        const float lum = luminance(l.color) * std::max(0.0f, l.intensity);
        float phi = 0.0f;
        switch (l.type) {
            case Light::Type::Point:
                phi = 4.0f * kPi * lum;
                break;
            case Light::Type::Spot:
                phi = 2.0f * kPi * (1.0f - std::cos(0.5f * (l.innerConeAngle + l.outerConeAngle))) *
                      lum;
                break;
            case Light::Type::Directional:
                phi = disk * lum;
                break;
        }
        if (!(phi > 0.0f)) continue;
        entries_.push_back({Entry::Kind::Punctual, static_cast<std::uint32_t>(i), 0, 0.0f});
        power.push_back(phi);
    }

    triangleBase_.assign(scene.instances.size(), -1);
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& inst = scene.instances[i];
        if (inst.mesh < 0 || static_cast<std::size_t>(inst.mesh) >= scene.meshes.size()) continue;
        const Mesh& mesh = scene.meshes[inst.mesh];
        if (!materials.emissive(mesh.material) || mesh.triangleCount() == 0) continue;
        const float lum = luminance(materials.emissiveFactor(mesh.material));
        triangleBase_[i] = static_cast<std::int64_t>(entries_.size());
        for (std::uint32_t t = 0; t < mesh.triangleCount(); ++t) {
            glm::vec3 p[3];
            geometry.triangle(static_cast<std::uint32_t>(i), t, p);
            const float area = 0.5f * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
            entries_.push_back({Entry::Kind::Triangle, static_cast<std::uint32_t>(i), t, area});
            // Two-sided emitters radiate pi L per unit area from each side.
            power.push_back(2.0f * kPi * area * lum);
        }
    }

    // A constant environment is left to BSDF sampling (Environment::constant).
    if (environment_ && !environment_->constant()) {
        environmentEntry_ = static_cast<std::int64_t>(entries_.size());
        entries_.push_back({Entry::Kind::Environment, 0, 0, 0.0f});
        power.push_back(std::max(4.0f * kPi * disk * environment_->averageLuminance(), 1e-6f));
    }

    if (!entries_.empty()) {
        // Power estimates of different kinds of light are rough; a floor of a tenth of the mean
        // keeps every light sampled now and then.
        double mean = 0.0;
        for (float p : power)
            mean += p;
        mean /= static_cast<double>(power.size());
        for (float& p : power)
            p += static_cast<float>(0.1 * mean);
        selection_ = Distribution1D(power);
    }
}

LightSample LightSet::sample(const glm::vec3& p, glm::vec2 u) const {
    LightSample s;
    if (entries_.empty()) return s;
    float pSelect = 0.0f;
    const Entry& e = entries_[selection_.sampleDiscrete(u.x, &pSelect, &u.x)];
    switch (e.kind) {
        case Entry::Kind::Punctual:
            s = samplePunctual(scene_.lights[e.index], p);
            s.pdf = pSelect;
            return s;
        case Entry::Kind::Environment: {
            float pdf = 0.0f;
            s.direction = environment_->sample(u, &pdf, &s.radiance);
            if (!(pdf > 0.0f)) return s;
            s.pdf = pdf * pSelect;
            s.valid = true;
            return s;
        }
        case Entry::Kind::Triangle: {
            const glm::vec2 b = squareToTriangle(u);
            RayHit hit;
            hit.instance = e.index;
            hit.primitive = e.primitive;
            hit.u = b.x;
            hit.v = b.y;
            glm::vec3 tri[3];
            geometry_.triangle(e.index, e.primitive, tri);
            const glm::vec3 q = (1.0f - b.x - b.y) * tri[0] + b.x * tri[1] + b.y * tri[2];
            const glm::vec3 d = q - p;
            const float dist2 = glm::dot(d, d);
            if (!(dist2 > 0.0f) || !(e.area > 0.0f)) return s;
            const float dist = std::sqrt(dist2);
            s.direction = d / dist;
            const SurfacePoint sp = geometry_.at(hit, s.direction);
            const float cosLight = std::abs(glm::dot(sp.geometricNormal, s.direction));
            if (!(cosLight > 1e-7f)) return s;
            s.distance = dist;
            s.radiance = materials_.emission(sp);
            s.pdf = pSelect * dist2 / (cosLight * e.area);
            s.valid = true;
            return s;
        }
    }
    return s;
}

float LightSet::trianglePdf(const glm::vec3& p, const SurfacePoint& hitPoint) const {
    if (hitPoint.instance >= triangleBase_.size()) return 0.0f;
    const std::int64_t base = triangleBase_[hitPoint.instance];
    if (base < 0) return 0.0f;
    const std::size_t i = static_cast<std::size_t>(base) + hitPoint.primitive;
    const Entry& e = entries_[i];
    const glm::vec3 d = hitPoint.position - p;
    const float dist2 = glm::dot(d, d);
    const float cosLight = std::abs(glm::dot(hitPoint.geometricNormal, d)) / std::sqrt(dist2);
    if (!(cosLight > 1e-7f) || !(e.area > 0.0f)) return 0.0f;
    return selection_.discreteProbability(i) * dist2 / (cosLight * e.area);
}

float LightSet::environmentPdf(const glm::vec3& direction) const {
    if (environmentEntry_ < 0) return 0.0f;
    return selection_.discreteProbability(static_cast<std::size_t>(environmentEntry_)) *
           environment_->pdf(direction);
}

float LightSet::environmentSelectionProbability() const {
    if (environmentEntry_ < 0) return 0.0f;
    return selection_.discreteProbability(static_cast<std::size_t>(environmentEntry_));
}

}  // namespace gabortrace
