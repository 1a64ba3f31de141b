#include "geometry/ray_differentials.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace gabortrace {

namespace {

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Any unit vector perpendicular to the unit vector `d`.
glm::vec3 perpendicular(const glm::vec3& d) {
    const glm::vec3 a = std::abs(d.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    return glm::normalize(glm::cross(d, a));
}

// Least-squares coefficients (a, b) of dp ~ a * e1 + b * e2, or false when e1, e2 are
// (nearly) parallel. In double: the Gram determinant cancels badly in float on thin triangles.
bool solve2(const glm::vec3& e1, const glm::vec3& e2, const glm::vec3& dpx, const glm::vec3& dpy,
            glm::dvec2& x, glm::dvec2& y) {
    const glm::dvec3 a(e1), b(e2);
    const double aa = glm::dot(a, a), ab = glm::dot(a, b), bb = glm::dot(b, b);
    const double det = aa * bb - ab * ab;
    if (!(det > 1e-14 * aa * bb) || !std::isfinite(det)) return false;
    auto one = [&](const glm::vec3& dp, glm::dvec2& r) {
        const glm::dvec3 d(dp);
        const double pa = glm::dot(a, d), pb = glm::dot(b, d);
        r = glm::dvec2((bb * pa - ab * pb) / det, (aa * pb - ab * pa) / det);
    };
    one(dpx, x);
    one(dpy, y);
    return true;
}

}  // namespace

RayDifferential cameraRayDifferential(const Camera& camera, int width, int height,
                                      glm::vec2 film) {
    // The same frame and screen mapping as RenderCamera, differentiated.
    const glm::mat4& m = camera.cameraToWorld;
    const glm::vec3 position(m[3]);
    const glm::vec3 right = glm::normalize(glm::vec3(m[0]));
    const glm::vec3 up = glm::normalize(glm::vec3(m[1]));
    const glm::vec3 forward = -glm::normalize(glm::vec3(m[2]));
    const float aspect = static_cast<float>(width) / static_cast<float>(height);
    const bool perspective = camera.type == Camera::Type::Perspective;
    const float halfHeight = perspective ? std::tan(0.5f * camera.yfov) : camera.ymag;
    const float halfWidth = halfHeight * aspect;
    const float sx = (2.0f * film.x / width - 1.0f) * halfWidth;
    const float sy = (1.0f - 2.0f * film.y / height) * halfHeight;
    const glm::vec3 dsx = (2.0f * halfWidth / width) * right;    // d(screen point)/dx
    const glm::vec3 dsy = (-2.0f * halfHeight / height) * up;    // d(screen point)/dy
    RayDifferential ray;
    if (perspective) {
        const glm::vec3 d = sx * right + sy * up + forward;
        const float len = glm::length(d);
        ray.origin = position;
        ray.direction = d / len;
        // d(d/|d|) = (dd - D (D . dd)) / |d|
        ray.dDdx = (dsx - ray.direction * glm::dot(ray.direction, dsx)) / len;
        ray.dDdy = (dsy - ray.direction * glm::dot(ray.direction, dsy)) / len;
    } else {
        ray.origin = position + sx * right + sy * up;
        ray.direction = forward;
        ray.dOdx = dsx;
        ray.dOdy = dsy;
    }
    return ray;
}

float differentialScaleForSamples(int samplesPerPixel) {
    if (samplesPerPixel <= 1) return 1.0f;
    return std::max(0.125f, 1.0f / std::sqrt(static_cast<float>(samplesPerPixel)));
}

void scaleDifferentials(RayDifferential& ray, float scale) {
    ray.dOdx *= scale;
    ray.dOdy *= scale;
    ray.dDdx *= scale;
    ray.dDdy *= scale;
}

TextureContext textureContext(const Scene& scene, const SurfacePoint& sp,
                              const RayDifferential& ray) {
    TextureContext ctx;
    ctx.p = sp.position;
    ctx.normal = sp.shadingNormal;
    ctx.uv[0] = sp.uv[0];
    ctx.uv[1] = sp.uv[1];

    const Instance& inst = scene.instances[sp.instance];
    const Mesh& mesh = scene.meshes[inst.mesh];
    const std::uint32_t* idx = &mesh.indices[3 * sp.primitive];
    const glm::mat3 linear(inst.objectToWorld);
    glm::vec3 p[3];
    for (int k = 0; k < 3; ++k) {
        p[k] = glm::vec3(inst.objectToWorld * glm::vec4(mesh.positions[idx[k]], 1.0f));
    }
    const glm::vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];

    // Shading frame: the mesh tangent when there is one, else dp/du of set 0, else any.
    glm::vec3 t(sp.tangent);
    glm::vec3 dpdu0(0.0f);
    if (!mesh.texcoords[0].empty()) {
        const auto& tc = mesh.texcoords[0];
        const glm::vec2 d1 = tc[idx[1]] - tc[idx[0]], d2 = tc[idx[2]] - tc[idx[0]];
        const float det = d1.x * d2.y - d1.y * d2.x;
        if (std::abs(det) > 1e-20f) dpdu0 = (d2.y * e1 - d1.y * e2) / det;
    }
    if (glm::dot(t, t) == 0.0f || !finite(t)) t = dpdu0;
    t -= ctx.normal * glm::dot(ctx.normal, t);
    const float tl = glm::length(t);
    ctx.tangent = tl > 1e-12f && std::isfinite(tl) ? t / tl : perpendicular(ctx.normal);
    ctx.bitangent = glm::cross(ctx.normal, ctx.tangent);

    // Offset rays against the triangle's plane (Igehy 1999, eq. 10).
    const glm::vec3 n = sp.geometricNormal;
    const float dn = glm::dot(ray.direction, n);
    if (std::abs(dn) < 1e-7f) return ctx;
    const float tHit = glm::dot(sp.position - ray.origin, ray.direction);
    const glm::vec3 ax = ray.dOdx + tHit * ray.dDdx, ay = ray.dOdy + tHit * ray.dDdy;
    ctx.dpdx = ax - ray.direction * (glm::dot(ax, n) / dn);
    ctx.dpdy = ay - ray.direction * (glm::dot(ay, n) / dn);
    if (!finite(ctx.dpdx) || !finite(ctx.dpdy)) {
        ctx.dpdx = ctx.dpdy = glm::vec3(0.0f);
        return ctx;
    }
    ctx.hasDifferentials = true;

    // Barycentric derivatives, for the normal derivatives.
    glm::dvec2 bx, by;
    if (solve2(e1, e2, ctx.dpdx, ctx.dpdy, bx, by) && !mesh.normals.empty()) {
        const glm::mat3 nmat = glm::transpose(glm::inverse(linear));
        const glm::vec3 n0 = nmat * mesh.normals[idx[0]], n1 = nmat * mesh.normals[idx[1]],
                        n2 = nmat * mesh.normals[idx[2]];
        // Barycentrics of the hit from its position (the hit record is not kept here).
        glm::dvec2 bc, unused;
        if (solve2(e1, e2, sp.position - p[0], glm::vec3(0.0f), bc, unused)) {
            const glm::vec3 N = static_cast<float>(1.0 - bc.x - bc.y) * n0 +
                                static_cast<float>(bc.x) * n1 + static_cast<float>(bc.y) * n2;
            const float len = glm::length(N);
            if (len > 0.0f && std::isfinite(len)) {
                glm::vec3 ns = N / len;
                float sign = 1.0f;
                if (glm::dot(ns, ctx.normal) < 0.0f) {
                    sign = -1.0f;
                    ns = -ns;
                }
                // Where SurfaceGeometry replaced the interpolated normal by the geometric one
                // (silhouettes), the shading normal does not vary.
                if (glm::dot(ns, ctx.normal) > 0.9999f) {
                    auto deriv = [&](const glm::dvec2& b) {
                        const glm::vec3 dN = static_cast<float>(b.x) * (n1 - n0) +
                                             static_cast<float>(b.y) * (n2 - n0);
                        return sign * (dN - ns * glm::dot(ns, dN)) / len;
                    };
                    ctx.dndx = deriv(bx);
                    ctx.dndy = deriv(by);
                    if (!finite(ctx.dndx) || !finite(ctx.dndy)) {
                        ctx.dndx = ctx.dndy = glm::vec3(0.0f);
                    }
                }
            }
        }
    }

    // uv derivatives per set: least squares of dp/dx, dp/dy against dp/du, dp/dv.
    for (int set = 0; set < 2; ++set) {
        const auto& tc = mesh.texcoords[set];
        if (tc.empty()) continue;
        const glm::dvec2 d1 = glm::dvec2(tc[idx[1]]) - glm::dvec2(tc[idx[0]]);
        const glm::dvec2 d2 = glm::dvec2(tc[idx[2]]) - glm::dvec2(tc[idx[0]]);
        const double det = d1.x * d2.y - d1.y * d2.x;
        const double scale2 = glm::dot(d1, d1) + glm::dot(d2, d2);
        if (!(std::abs(det) > 1e-10 * scale2) || !std::isfinite(det)) continue;
        const glm::vec3 dpdu = glm::vec3((d2.y * glm::dvec3(e1) - d1.y * glm::dvec3(e2)) / det);
        const glm::vec3 dpdv = glm::vec3((d1.x * glm::dvec3(e2) - d2.x * glm::dvec3(e1)) / det);
        glm::dvec2 ux, uy;
        if (!solve2(dpdu, dpdv, ctx.dpdx, ctx.dpdy, ux, uy)) continue;
        const glm::mat2 J{glm::vec2(ux), glm::vec2(uy)};
        if (!std::isfinite(J[0].x) || !std::isfinite(J[0].y) || !std::isfinite(J[1].x) ||
            !std::isfinite(J[1].y)) {
            continue;
        }
        ctx.J[set] = J;
        ctx.jacobianValid[set] = true;
    }
    return ctx;
}

glm::mat2 transformJacobian(const glm::mat3& uvTransform, const glm::mat2& J) {
    return glm::mat2(uvTransform) * J;
}

RayDifferential reflectDifferential(const RayDifferential& ray, const TextureContext& ctx) {
    const glm::vec3& d = ray.direction;
    const glm::vec3& n = ctx.normal;
    const float dn = glm::dot(d, n);
    RayDifferential out;
    out.origin = ctx.p;
    out.direction = glm::normalize(d - 2.0f * dn * n);
    out.dOdx = ctx.dpdx;
    out.dOdy = ctx.dpdy;
    // R = D - 2 (D.n) n  =>  dR = dD - 2 ((D.n) dn + (dD.n + D.dn) n)   (Igehy 1999, eq. 14)
    auto dR = [&](const glm::vec3& dD, const glm::vec3& dN) {
        return dD - 2.0f * (dn * dN + (glm::dot(dD, n) + glm::dot(d, dN)) * n);
    };
    out.dDdx = dR(ray.dDdx, ctx.dndx);
    out.dDdy = dR(ray.dDdy, ctx.dndy);
    return out;
}

bool refractDifferential(const RayDifferential& ray, const TextureContext& ctx, float eta,
                         RayDifferential& out) {
    const glm::vec3& d = ray.direction;
    glm::vec3 n = ctx.normal;
    glm::vec3 dnx = ctx.dndx, dny = ctx.dndy;
    float c = glm::dot(d, n);
    if (c > 0.0f) {  // the normal must face the incoming ray
        n = -n;
        dnx = -dnx;
        dny = -dny;
        c = -c;
    }
    const float k = 1.0f - eta * eta * (1.0f - c * c);
    if (k <= 0.0f) return false;
    const float cosT = std::sqrt(k);
    // T = eta D + mu n with mu = -eta c - cosT (Igehy 1999, eq. 17-18)
    const float mu = -eta * c - cosT;
    auto dT = [&](const glm::vec3& dD, const glm::vec3& dN) {
        const float dc = glm::dot(dD, n) + glm::dot(d, dN);
        const float dmu = -eta * dc - eta * eta * c * dc / cosT;
        return eta * dD + mu * dN + dmu * n;
    };
    out = RayDifferential{};
    out.origin = ctx.p;
    out.direction = glm::normalize(eta * d + mu * n);
    out.dOdx = ctx.dpdx;
    out.dOdy = ctx.dpdy;
    out.dDdx = dT(ray.dDdx, dnx);
    out.dDdy = dT(ray.dDdy, dny);
    return true;
}

RayDifferential roughBounceDifferential(const TextureContext& ctx, const glm::vec3& newOrigin,
                                        const glm::vec3& newDirection, float cameraSpread,
                                        float roughness) {
    RayDifferential out;
    out.origin = newOrigin;
    out.direction = newDirection;
    out.dOdx = ctx.dpdx;
    out.dOdy = ctx.dpdy;
    const float r = std::clamp(roughness, 0.0f, 1.0f);
    const float spread = std::max(0.0f, cameraSpread) + r * r;
    auto side = [&](const glm::vec3& dp, const glm::vec3& fallback) {
        glm::vec3 s = dp - newDirection * glm::dot(dp, newDirection);
        const float len = glm::length(s);
        return (len > 1e-12f && std::isfinite(len) ? s / len : fallback) * spread;
    };
    const glm::vec3 a = perpendicular(newDirection);
    out.dDdx = side(ctx.dpdx, a);
    out.dDdy = side(ctx.dpdy, glm::cross(newDirection, a));
    return out;
}

float cameraSpreadAngle(const Camera& camera, int height) {
    if (camera.type != Camera::Type::Perspective || height <= 0) return 0.0f;
    return 2.0f * std::tan(0.5f * camera.yfov) / static_cast<float>(height);
}

float footprintMajorAxis(const glm::mat2& J, float sigma) {
    const float a = J[0].x, b = J[1].x, c = J[0].y, d = J[1].y;
    const float sumSq = a * a + b * b + c * c + d * d;
    const float det = a * d - b * c;
    const float disc = std::max(0.0f, sumSq * sumSq - 4.0f * det * det);
    return sigma * std::sqrt(std::max(0.0f, 0.5f * (sumSq + std::sqrt(disc))));
}

}  // namespace gabortrace
