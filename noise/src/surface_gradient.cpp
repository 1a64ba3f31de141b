// Surface and sliced noise with their tangent-plane gradients: the scalar references (the same
// walks and cuts as SurfaceNoise::evaluateScalar, SolidNoise::evaluateScalar and the filtered
// plane sum) and the set-up of the SIMD jobs (surface_gradient_fast.cpp).
#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "gabor/gradient.h"
#include "solid_internal.h"
#include "surface_filtered.h"
#include "surface_gradient_simd.h"

namespace gabor {
namespace {

constexpr float kTwoPiG = 2.0f * std::numbers::pi_v<float>;

glm::vec3 tangential(glm::vec3 v, glm::vec3 n) {
    return v - glm::dot(v, n) * n;
}

// An unfiltered kernel's window W and the radial factor of its envelope's gradient,
// grad(e W) = e radial d: -2 pi a^2 truncated; with the smooth window W = m^2, m = 1 - d^2/r^2,
// m (-2 pi a^2 m - 4 / r^2).
struct WindowTerms {
    float window, radial;
};

WindowTerms windowTerms(const detail::Lattice3D& l, float d2, float piA2) {
    if (!l.smooth) return {1.0f, -2.0f * piA2};
    const float m = std::max(1.0f - d2 * l.invR2, 0.0f);
    return {m * m, m * (m * (-2.0f * piA2) - 4.0f * l.invR2)};
}

// The scalar filtered plane sum (detail::filteredPlaneSum) with the gradient: in the frame,
// -2 pi Q (x, y) cos - (px, py) sin per kernel, the phase's extra term (sliced noise's
// 2 pi F_n h) constant along the plane.
template <class KernelFn>
ValueGradient3 filteredPlaneGradientSum(const detail::Lattice3D& lattice, glm::vec3 p,
                                        const detail::PlaneFrame& f,
                                        const detail::PlaneFootprint& fp, KernelFn&& kernel) {
    const FootprintFilter::Coefficients& c = fp.c;
    const float r = lattice.r;
    float sum = 0.0f, gx = 0.0f, gy = 0.0f;
    detail::forEachSupportCell3D(p, r, fp, [&](glm::ivec3 cell, glm::vec3 o) {
        int count = 0;
        Lcg rng = detail::cellStream(lattice, cell, count);
        for (int i = 0; i < count; ++i) {
            const detail::RawImpulse imp = detail::drawImpulse(lattice, rng);
            const glm::vec3 d = (o - glm::vec3(imp.u, imp.v, imp.w)) * r;
            const float x = glm::dot(d, f.t), y = glm::dot(d, f.b), h = glm::dot(d, f.n);
            const float u = c.qxx * x * x + 2.0f * c.qxy * x * y + c.qyy * y * y + fp.piA2 * h * h;
            if (u >= c.cutRelative) continue;
            detail::PlaneKernel k;
            if (!kernel(imp, h, k)) continue;
            const float fx = k.fx, fy = k.fy;
            const float t = u + c.mxx * fx * fx + 2.0f * c.mxy * fx * fy + c.myy * fy * fy;
            if (t >= c.cutAbsolute) continue;
            const float px = c.gxx * fx + c.gxy * fy, py = c.gxy * fx + c.gyy * fy;
            const float phase = px * x + py * y + k.phase;
            const float we = k.amplitude * std::exp(-t);
            const float cs = std::cos(phase), sn = std::sin(phase);
            // As the 2D filtered gradient: the smooth window of u and its in-plane gradient (h,
            // the rest of u, is constant along the plane).
            float radial = -2.0f, window = 1.0f;
            if (c.window > 0.0f) {
                const float m = std::max(1.0f - u * c.window, 0.0f);
                window = m * m;
                radial = -2.0f * m * (m + 2.0f * c.window);
            }
            sum += we * window * cs;
            gx += we * (radial * (c.qxx * x + c.qxy * y) * cs - window * px * sn);
            gy += we * (radial * (c.qxy * x + c.qyy * y) * cs - window * py * sn);
        }
    });
    return {c.amplitude * sum, c.amplitude * (gx * f.t + gy * f.b)};
}

// filteredInPlane (surface_filtered.h) for value and gradient.
template <class UnfilteredFn, class FastFn, class KernelFn>
ValueGradient3 filteredGradientInPlane(const detail::Lattice3D& lattice, const GaborNoise& plane,
                                       glm::vec3 p, const detail::PlaneFrame& f,
                                       const glm::dmat2& M, const FilterOptions& options,
                                       bool scalar, UnfilteredFn&& unfiltered, FastFn&& fast,
                                       KernelFn&& kernel) {
    if (!f.valid || !detail::usablePoint3(p, lattice.r)) return {};
    const detail::PlaneFootprint fp = detail::planeFootprint(plane, f, M, options);
    if (fp.mode == FootprintFilter::Mode::Mean) return {};
    if (fp.mode == FootprintFilter::Mode::Unfiltered) return unfiltered();
    if (!scalar) return fast(fp);
    return filteredPlaneGradientSum(lattice, p, f, fp, kernel);
}

ValueGradient3 surfaceFilteredGradient(const SurfaceNoise& noise, const SurfacePoint& s,
                                       glm::vec3 dpdx, glm::vec3 dpdy, const FilterOptions& options,
                                       bool scalar) {
    const detail::PlaneFrame f = detail::planeFrame(s, noise.usesDirection());
    const glm::dmat2 M = f.valid ? detail::planeJacobian(f, dpdx, dpdy) : glm::dmat2(0.0);
    const detail::Lattice3D& l = noise.lattice();
    const float fx0 = l.magnitude * std::cos(l.fixedAngle);
    const float fy0 = l.magnitude * std::sin(l.fixedAngle);
    return filteredGradientInPlane(
        l, noise.planeNoise(), s.p, f, M, options, scalar,
        [&] {
            return scalar ? evaluateWithGradientScalar(noise, s) : evaluateWithGradient(noise, s);
        },
        [&](const detail::PlaneFootprint& fp) {
            detail::Job3D job = detail::surfaceJob(noise.params(), noise.lattice(), f, s.p);
            job.kind = detail::Job3DKind::SurfaceFiltered;
            job.footprint = &fp;
            return detail::evaluate3DGradient(l, job);
        },
        [&](const detail::RawImpulse& imp, float, detail::PlaneKernel& k) {
            return detail::surfacePlaneKernel(l, f, imp, fx0, fy0, k);
        });
}

// The solid noise's value and 3D gradient at p, the gradient then made tangential to n.
ValueGradient3 solidGradientScalar(const SolidNoise& noise, glm::vec3 p, glm::vec3 n) {
    const detail::Lattice3D& l = noise.lattice();
    if (!detail::usablePoint3(p, l.r)) return {};
    const GaborParams& params = noise.params().noise;
    const auto piA2 = static_cast<float>(std::numbers::pi * params.a * params.a);
    const bool fixed = l.orientation == ImpulseOrientation::Fixed;
    const glm::vec3 direction = noise.unitDirection();
    float sum = 0.0f;
    glm::vec3 g(0.0f);
    detail::forEachNearImpulse(l, p, [&](const detail::RawImpulse& imp, glm::vec3 d, float d2) {
        const glm::vec3 dir = fixed ? direction : detail::sphereDirection(imp.o0, imp.o1);
        const float phase = kTwoPiG * imp.magnitude * glm::dot(dir, d);
        const float we = imp.weight * std::exp(-piA2 * d2);
        const float cs = std::cos(phase), sn = std::sin(phase);
        const WindowTerms w = windowTerms(l, d2, piA2);
        sum += we * w.window * cs;
        g += we * (w.radial * cs * d - w.window * kTwoPiG * imp.magnitude * sn * dir);
    });
    const auto K = static_cast<float>(params.K);
    return {K * sum, K * tangential(g, n)};
}

ValueGradient3 slicedGradient(const SolidNoise& noise, const SurfacePoint& s, glm::vec3 dpdx,
                              glm::vec3 dpdy, const FilterOptions& options, bool scalar) {
    const detail::PlaneFrame f = detail::planeFrame(s, false);
    const glm::dmat2 M = f.valid ? detail::planeJacobian(f, dpdx, dpdy) : glm::dmat2(0.0);
    const detail::Lattice3D& l = noise.lattice();
    const bool fixed = l.orientation == ImpulseOrientation::Fixed;
    const glm::vec3 direction = noise.unitDirection();
    auto job = [&](detail::Job3DKind kind) {
        const GaborParams& p = noise.params().noise;
        detail::Job3D j;
        j.kind = kind;
        j.p = s.p;
        j.t = f.t;
        j.b = f.b;
        j.n = f.n;
        j.K = static_cast<float>(p.K);
        j.piA2 = static_cast<float>(std::numbers::pi * p.a * p.a);
        j.magnitude = l.magnitude;
        j.direction = direction;
        return j;
    };
    return filteredGradientInPlane(
        l, noise.planeNoise(), s.p, f, M, options, scalar,
        [&] {
            if (scalar) return solidGradientScalar(noise, s.p, f.n);
            return detail::evaluate3DGradient(l, job(detail::Job3DKind::SolidUnfiltered));
        },
        [&](const detail::PlaneFootprint& fp) {
            detail::Job3D j = job(detail::Job3DKind::SlicedFiltered);
            j.footprint = &fp;
            return detail::evaluate3DGradient(l, j);
        },
        [&](const detail::RawImpulse& imp, float h, detail::PlaneKernel& k) {
            const glm::vec3 F =
                imp.magnitude * (fixed ? direction : detail::sphereDirection(imp.o0, imp.o1));
            k.amplitude = imp.weight;
            k.fx = glm::dot(F, f.t);
            k.fy = glm::dot(F, f.b);
            k.phase = kTwoPiG * glm::dot(F, f.n) * h;
            return true;
        });
}

}  // namespace

ValueGradient3 evaluateWithGradientScalar(const SurfaceNoise& noise, const SurfacePoint& s) {
    const detail::Lattice3D& l = noise.lattice();
    const detail::PlaneFrame f = detail::planeFrame(s, noise.usesDirection());
    if (!f.valid || !detail::usablePoint3(s.p, l.r)) return {};
    const GaborParams& params = noise.params();
    const auto piA2 = static_cast<float>(std::numbers::pi * params.a * params.a);
    const float fx0 = l.magnitude * std::cos(l.fixedAngle);
    const float fy0 = l.magnitude * std::sin(l.fixedAngle);
    const glm::vec3 n = f.n;
    float sum = 0.0f;
    glm::vec3 g(0.0f);
    detail::forEachNearImpulse(l, s.p, [&](const detail::RawImpulse& imp, glm::vec3 d, float d2) {
        float amplitude = imp.weight, phase = 0.0f;
        glm::vec3 F(0.0f);  // the kernel's frequency, a tangent vector
        switch (l.orientation) {
            case ImpulseOrientation::Sphere: {
                // As SurfaceNoise::evaluateScalar, frame-free.
                const glm::vec3 v = detail::sphereDirection(imp.o0, imp.o1);
                const float vn = glm::dot(v, n);
                const float s2 = glm::dot(v, v) - vn * vn;
                if (!(s2 > 0.0f)) return;
                const float sv = std::sqrt(s2);
                amplitude *= sv;
                phase = kTwoPiG * imp.magnitude * (glm::dot(v, d) - vn * glm::dot(d, n)) / sv;
                F = imp.magnitude / sv * (v - vn * n);
                break;
            }
            case ImpulseOrientation::Fixed:
                phase = kTwoPiG * (fx0 * glm::dot(d, f.t) + fy0 * glm::dot(d, f.b));
                F = fx0 * f.t + fy0 * f.b;
                break;
            case ImpulseOrientation::PlaneAngle:
                phase = kTwoPiG * imp.magnitude *
                        (std::cos(imp.o0) * glm::dot(d, f.t) + std::sin(imp.o0) * glm::dot(d, f.b));
                F = imp.magnitude * (std::cos(imp.o0) * f.t + std::sin(imp.o0) * f.b);
                break;
        }
        const float we = amplitude * std::exp(-piA2 * d2);
        const float cs = std::cos(phase), sn = std::sin(phase);
        const WindowTerms w = windowTerms(l, d2, piA2);
        sum += we * w.window * cs;
        // Along the plane the distance h to it is constant: only d_t moves.
        g += we * (w.radial * cs * tangential(d, n) - w.window * kTwoPiG * sn * F);
    });
    const auto K = static_cast<float>(params.K);
    return {K * sum, K * g};
}

ValueGradient3 evaluateWithGradient(const SurfaceNoise& noise, const SurfacePoint& s) {
    const detail::PlaneFrame f = detail::planeFrame(s, noise.usesDirection());
    if (!f.valid || !detail::usablePoint3(s.p, noise.radius())) return {};
    detail::Job3D job = detail::surfaceJob(noise.params(), noise.lattice(), f, s.p);
    job.kind = detail::Job3DKind::SurfaceUnfiltered;
    return detail::evaluate3DGradient(noise.lattice(), job);
}

ValueGradient3 evaluateFilteredWithGradient(const SurfaceNoise& noise, const SurfacePoint& s,
                                            glm::vec3 dpdx, glm::vec3 dpdy,
                                            const FilterOptions& options) {
    return surfaceFilteredGradient(noise, s, dpdx, dpdy, options, false);
}

ValueGradient3 evaluateFilteredWithGradientScalar(const SurfaceNoise& noise, const SurfacePoint& s,
                                                  glm::vec3 dpdx, glm::vec3 dpdy,
                                                  const FilterOptions& options) {
    return surfaceFilteredGradient(noise, s, dpdx, dpdy, options, true);
}

ValueGradient3 evaluateSlicedWithGradient(const SolidNoise& noise, const SurfacePoint& s,
                                          glm::vec3 dpdx, glm::vec3 dpdy,
                                          const FilterOptions& options) {
    return slicedGradient(noise, s, dpdx, dpdy, options, false);
}

ValueGradient3 evaluateSlicedWithGradientScalar(const SolidNoise& noise, const SurfacePoint& s,
                                                glm::vec3 dpdx, glm::vec3 dpdy,
                                                const FilterOptions& options) {
    return slicedGradient(noise, s, dpdx, dpdy, options, true);
}

}  // namespace gabor
