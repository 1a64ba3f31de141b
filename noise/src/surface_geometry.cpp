// Tangent frames and tangent-plane Jacobians for surface and sliced noise, the validation of a
// surface point, and the per-point frame an evaluation works in.
#include <cmath>
#include <sstream>

#include <glm/geometric.hpp>

#include "gabor/surface_geometry.h"
#include "solid_internal.h"

namespace gabor {
namespace {

bool finite3(glm::dvec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string describe(std::string_view name, glm::vec3 v, std::string_view requirement) {
    std::ostringstream s;
    s << name << " = (" << v.x << ", " << v.y << ", " << v.z << "): " << requirement;
    return s.str();
}

// Ratio below which a field direction counts as parallel to the normal: its tangential part
// would be all rounding error.
constexpr double kParallel = 1e-6;

}  // namespace

TangentFrame tangentFrame(glm::vec3 n) {
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    return {glm::vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x),
            glm::vec3(b, sign + n.y * n.y * a, -n.y)};
}

glm::mat2 tangentJacobian(const TangentFrame& f, glm::vec3 dpdx, glm::vec3 dpdy) {
    return glm::mat2(glm::dot(dpdx, f.t), glm::dot(dpdx, f.b), glm::dot(dpdy, f.t),
                     glm::dot(dpdy, f.b));
}

std::string validateSurfacePoint(const SurfacePoint& s, bool needsDirection) {
    const glm::dvec3 p(s.p), n(s.n), u(s.direction);
    if (!finite3(p)) return describe("position", s.p, "must be finite");
    const double ln = glm::length(n);
    if (!finite3(n) || !(ln > 0.0)) return describe("normal", s.n, "must be finite and non-zero");
    if (!needsDirection) return {};
    const double lu = glm::length(u);
    if (!finite3(u) || !(lu > 0.0)) {
        return describe("direction", s.direction, "must be finite and non-zero");
    }
    const glm::dvec3 nh = n / ln;
    if (!(glm::length(u - glm::dot(u, nh) * nh) > kParallel * lu)) {
        return describe("direction", s.direction,
                        "is parallel to the normal, so it gives no direction in the tangent plane");
    }
    return {};
}

namespace detail {

PlaneFrame planeFrame(const SurfacePoint& s, bool alongDirection) {
    PlaneFrame f;
    const glm::dvec3 p(s.p), n(s.n);
    const double ln = glm::length(n);
    if (!finite3(p) || !finite3(n) || !(ln > 0.0) || !std::isfinite(ln)) return f;
    const glm::dvec3 nh = n / ln;
    if (alongDirection) {
        const glm::dvec3 u(s.direction);
        const double lu = glm::length(u);
        if (!finite3(u) || !(lu > 0.0) || !std::isfinite(lu)) return f;
        const glm::dvec3 ut = u - glm::dot(u, nh) * nh;
        const double lt = glm::length(ut);
        if (!(lt > kParallel * lu)) return f;
        const glm::dvec3 t = ut / lt;
        f.t = glm::vec3(t);
        f.b = glm::vec3(glm::cross(nh, t));
        f.n = glm::vec3(nh);
    } else {
        f.n = glm::vec3(nh);
        const TangentFrame tf = tangentFrame(f.n);
        f.t = tf.t;
        f.b = tf.b;
    }
    f.valid = true;
    return f;
}

glm::dmat2 planeJacobian(const PlaneFrame& f, glm::vec3 dpdx, glm::vec3 dpdy) {
    const glm::dvec3 t(f.t), b(f.b), x(dpdx), y(dpdy);
    return glm::dmat2(glm::dot(x, t), glm::dot(x, b), glm::dot(y, t), glm::dot(y, b));
}

glm::dmat2 planeJacobian(const PlaneFrame& f, const TangentFrame& caller, const glm::mat2& M) {
    // M's rows are coordinates along the caller's t and b; C maps them to this frame's.
    const glm::dvec3 t(f.t), b(f.b), ct(caller.t), cb(caller.b);
    const glm::dmat2 C(glm::dot(t, ct), glm::dot(b, ct), glm::dot(t, cb), glm::dot(b, cb));
    return C * glm::dmat2(M);
}

}  // namespace detail
}  // namespace gabor
