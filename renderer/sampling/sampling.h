// Small sampling helpers shared by the camera, BSDFs and lights: warps from the unit square
// to disks, hemispheres and spheres with their densities, an orthonormal frame, and the
// power heuristic of multiple importance sampling.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace gabortrace {

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 1.0f / kPi;

// An orthonormal frame around a unit normal, branch-free and continuous except where
// n.z = -0 (Duff et al. 2017, "Building an orthonormal basis, revisited").
struct Frame {
    glm::vec3 t, b, n;

    static Frame fromNormal(const glm::vec3& n) {
        const float sign = std::copysign(1.0f, n.z);
        const float a = -1.0f / (sign + n.z);
        const float c = n.x * n.y * a;
        return {{1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x},
                {c, sign + n.y * n.y * a, -n.y},
                n};
    }
    glm::vec3 toLocal(const glm::vec3& v) const {
        return {glm::dot(v, t), glm::dot(v, b), glm::dot(v, n)};
    }
    glm::vec3 toWorld(const glm::vec3& v) const { return v.x * t + v.y * b + v.z * n; }
};

// Concentric map of the unit square onto the unit disk (Shirley and Chiu 1997): it keeps
// strata compact, unlike the polar map.
inline glm::vec2 squareToDisk(glm::vec2 u) {
    const float a = 2.0f * u.x - 1.0f, b = 2.0f * u.y - 1.0f;
    if (a == 0.0f && b == 0.0f) return {0.0f, 0.0f};
    float r, phi;
    if (std::abs(a) > std::abs(b)) {
        r = a;
        phi = (kPi / 4.0f) * (b / a);
    } else {
        r = b;
        phi = (kPi / 2.0f) - (kPi / 4.0f) * (a / b);
    }
    return {r * std::cos(phi), r * std::sin(phi)};
}

// Cosine-weighted directions about +z; density cos(theta) / pi.
inline glm::vec3 squareToCosineHemisphere(glm::vec2 u) {
    const glm::vec2 d = squareToDisk(u);
    const float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
    return {d.x, d.y, z};
}
inline float cosineHemispherePdf(float cosTheta) {
    return cosTheta > 0.0f ? cosTheta * kInvPi : 0.0f;
}

// Uniform directions on the sphere; density 1 / (4 pi).
inline glm::vec3 squareToUniformSphere(glm::vec2 u) {
    const float z = 1.0f - 2.0f * u.x;
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const float phi = 2.0f * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline constexpr float kUniformSpherePdf = 1.0f / (4.0f * kPi);

// Uniform points on a triangle as barycentrics (b1, b2) of vertices 1 and 2, by folding
// the unit square (area-preserving, so the density is 1 / area).
inline glm::vec2 squareToTriangle(glm::vec2 u) {
    if (u.x + u.y > 1.0f) return {1.0f - u.x, 1.0f - u.y};
    return u;
}

// Veach's power heuristic (beta = 2) for one sample from each of two strategies.
inline float powerHeuristic(float pdfA, float pdfB) {
    const float a = pdfA * pdfA, b = pdfB * pdfB;
    if (!(a > 0.0f)) return 0.0f;
    if (std::isinf(a)) return 1.0f;
    return a / (a + b);
}

inline float luminance(const glm::vec3& c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}
inline float maxComponent(const glm::vec3& c) {
    return std::max(c.r, std::max(c.g, c.b));
}

}  // namespace gabortrace
