// The per-point set-up of filtered surface and sliced noise: the 2D filter of DESIGN §4 in the
// tangent plane (FootprintFilter, fed the tangent-plane Jacobian), and the support ellipsoid in
// 3D that the cell walk covers.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "solid_internal.h"

namespace gabor::detail {
namespace {

// log of a cut option, the defaults as constants (the set-up runs once per point).
double logOfOption(double v) {
    if (v == 0.05) return -2.995732273553991;  // log(0.05)
    if (v == 0.01) return -4.605170185988091;  // log(0.01)
    return std::log(v);
}

}  // namespace

PlaneFootprint planeFootprint(const GaborNoise& plane, const PlaneFrame& f, const glm::dmat2& M,
                              const FilterOptions& options) {
    constexpr double kPi = std::numbers::pi;
    const FootprintFilter filter(plane, M, options);
    PlaneFootprint fp;
    fp.mode = filter.mode();
    if (fp.mode != FootprintFilter::Mode::Filtered) return fp;
    fp.c = filter.coefficients();
    const double a = plane.params().a, a2 = a * a;
    fp.piA2 = static_cast<float>(kPi * a2);

    // A kept kernel has pi a^2 h^2 + pi d_t^T Q d_t below S, the smaller of the relative cut and
    // the absolute one less the smallest frequency term (FootprintFilter's own support bound;
    // adding the h term only shrinks each kernel's share of it).
    const double S =
        std::min(-logOfOption(options.relativeCut),
                 std::log(filter.maxAmplitudeRatio()) - logOfOption(options.minAmplitude));
    const double s = std::max(S, 0.0) / kPi;
    // P = Q^-1 = I / a^2 + 2 pi Sigma_f, Sigma_f = sigma^2 M M^T: the in-plane ellipse d^T Q d <= s
    // has semi-axes sqrt(s lambda(P)) along P's eigenvectors; the h axis is sqrt(s) / a.
    const double sigma2 = options.sigmaPixels * options.sigmaPixels;
    const glm::dmat2 S2 = sigma2 * (M * glm::transpose(M));
    const double pxx = 1.0 / a2 + 2.0 * kPi * S2[0][0];
    const double pyy = 1.0 / a2 + 2.0 * kPi * S2[1][1];
    const double pxy = 2.0 * kPi * 0.5 * (S2[1][0] + S2[0][1]);
    const double mid = 0.5 * (pxx + pyy), half = 0.5 * (pxx - pyy);
    const double spread = std::hypot(half, pxy);
    const double l1 = mid + spread, l2 = std::max(mid - spread, 0.0);
    // The eigenvector of l1: (l1 - pyy, pxy) or (pxy, l1 - pxx), whichever is longer (they are
    // parallel; the longer one is the better conditioned), in-plane coordinates.
    glm::dvec2 v1(l1 - pyy, pxy);
    const glm::dvec2 alt(pxy, l1 - pxx);
    if (glm::dot(alt, alt) > glm::dot(v1, v1)) v1 = alt;
    const double len1 = glm::length(v1);
    v1 = len1 > 0.0 ? v1 / len1 : glm::dvec2(1.0, 0.0);  // round: any axes do
    const glm::dvec3 t(f.t), b(f.b), n(f.n);
    const glm::dvec3 e1 = v1.x * t + v1.y * b;
    const glm::dvec3 e2 = -v1.y * t + v1.x * b;
    const double margin = 1.0 + 1e-6;  // for the float rounding of offsets and cuts
    fp.axis[0] = n;
    fp.axis[1] = e1;
    fp.axis[2] = e2;
    fp.reach[0] = std::sqrt(s) / a * margin;
    fp.reach[1] = std::sqrt(s * l1) * margin;
    fp.reach[2] = std::sqrt(s * l2) * margin;
    fp.radius = std::max(fp.reach[0], fp.reach[1]);
    // Bounding box of the ellipsoid s R diag(P, 1/a^2) R^T, R = [t b n]: half-extent sqrt(E_kk).
    for (int k = 0; k < 3; ++k) {
        const double ekk = pxx * t[k] * t[k] + 2.0 * pxy * t[k] * b[k] + pyy * b[k] * b[k] +
                           n[k] * n[k] / a2;
        fp.halfExtent[k] = std::sqrt(s * ekk) * (1.0 + 1e-6) + 1e-6 * plane.radius();
    }
    return fp;
}

}  // namespace gabor::detail
