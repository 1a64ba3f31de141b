// Closed-form covariance of the gradient of 2D, surface and sliced noise, unfiltered and
// filtered (gabor/gradient_statistics.h): the spectrum of each filtered kernel weighted by
// 4 pi^2 f f^T, averaged over the noise's frequencies by Gauss-Legendre quadrature.
#include "gabor/gradient_statistics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "gabor/noise.h"
#include "gabor/statistics.h"
#include "gabor/surface_geometry.h"
#include "gabor/surface_noise.h"
#include "quadrature.h"
#include "window_statistics.h"

namespace gabor {
namespace {

constexpr double kPiG = std::numbers::pi;

// The 2D filter's matrices for footprint J (filter.h): B = 2 pi sigma^2 J J^T, N = I + a^2 B,
// G = N^-1 = Q / a^2, M = G B.
struct GradientForms {
    bool ok = false;
    double a2 = 0.0, detN = 1.0;
    glm::dmat2 G{1.0}, M{0.0};
};

GradientForms gradientForms(double a, const glm::dmat2& J, double sigmaPixels) {
    GradientForms f;
    f.a2 = a * a;
    const glm::dmat2 B = 2.0 * kPiG * sigmaPixels * sigmaPixels * (J * glm::transpose(J));
    const double nxx = 1.0 + f.a2 * B[0][0], nyy = 1.0 + f.a2 * B[1][1];
    const double nxy = f.a2 * 0.5 * (B[1][0] + B[0][1]);
    f.detN = nxx * nyy - nxy * nxy;
    if (!std::isfinite(f.detN) || !(f.detN > 0.0) || !std::isfinite(sigmaPixels)) return f;
    f.G = glm::dmat2(nyy, -nxy, -nxy, nxx) / f.detN;
    f.M = f.G * B;
    f.ok = true;
    return f;
}

double form(const glm::dmat2& X, glm::dvec2 F) {
    return glm::dot(F, X * F);
}

// One kernel of (tangential) frequency F, K^2 and lambda E[w^2] aside:
// exp(-2 pi F^T M F) (G F (G F)^T + (1 + cross exp(-2 pi F^T G F / a^2)) a^2 G / (4 pi)), where
// cross = 1 for 2D and surface kernels and exp(-2 pi F_n^2 / a^2) for sliced ones.
glm::dmat2 kernelTerm(const GradientForms& f, glm::dvec2 F, double cross) {
    const glm::dvec2 Fp = f.G * F;
    const double bracket = 1.0 + cross * std::exp(-2.0 * kPiG * form(f.G, F) / f.a2);
    return std::exp(-2.0 * kPiG * form(f.M, F)) *
           (glm::outerProduct(Fp, Fp) + bracket * f.a2 / (4.0 * kPiG) * f.G);
}

// kernelTerm for the smooth window, from the windowed kernel's moments in its envelope's metric
// (window_statistics.h): exp(-2 pi F^T M F) s (c0 a^2 G + c1 / q^2 G F (G F)^T), q^2 = (F^T G F +
// Fn2) / a^2, with the 2D moments and s = 1 / pi^2 for 2D kernels, the 3D ones (spherical window)
// and s = sqrt 2 / pi^2 for surface and sliced kernels (Fn2 = F_n^2, 0 for surface kernels).
// With the Gaussian's moments it is kernelTerm.
glm::dmat2 smoothKernelTerm(const GradientForms& f, glm::dvec2 F, double Fn2, int dims) {
    const glm::dvec2 Fp = f.G * F;
    const double q2 = std::max(0.0, (form(f.G, F) + Fn2) / f.a2);
    double c0, c1, s;
    if (dims == 2) {
        const detail::KernelMoments2D m = detail::smoothMoments2D(std::sqrt(q2));
        c0 = m.c0;
        c1 = m.c1;
        s = 1.0 / (kPiG * kPiG);
    } else {
        const detail::KernelMoments3D m = detail::smoothMoments3D(std::sqrt(q2));
        c0 = m.d0;
        c1 = m.d1;
        s = std::numbers::sqrt2 / (kPiG * kPiG);
    }
    // c1 = O(q^2) as q -> 0, where G F vanishes too.
    const double c1q = q2 > 1e-12 ? c1 / q2 : 0.0;
    return std::exp(-2.0 * kPiG * form(f.M, F)) * s *
           (c0 * f.a2 * f.G + c1q * glm::outerProduct(Fp, Fp));
}

// Panels for an angle integrand exp(-2 pi F0^2 (half + amp cos(2 w - phase))) times smooth terms.
int anglePanels(const GradientForms& f, double range, double fMax) {
    const double amp = std::hypot(0.5 * (f.M[0][0] - f.M[1][1]), 0.5 * (f.M[1][0] + f.M[0][1]));
    const double z = 2.0 * kPiG * fMax * fMax * amp;
    return std::clamp(static_cast<int>(std::ceil(2.0 * range * (1.0 + std::sqrt(z)))), 8, 512);
}

// Mean of the matrix g(x) over [lo, hi] (quadrature.h's meanOver, for a matrix integrand: one
// pass rather than one per entry, since the renderer's roughness transfer calls this per hit).
template <class G>
glm::dmat2 meanMatrixOver(double lo, double hi, int panels, G&& g) {
    if (!(hi > lo)) return g(lo);
    const double h = (hi - lo) / panels;
    glm::dmat2 sum(0.0);
    for (int p = 0; p < panels; ++p) {
        const double mid = lo + (p + 0.5) * h;
        for (std::size_t k = 0; k < detail::kGaussLegendreNodes.size(); ++k)
            sum += detail::kGaussLegendreWeights[k] *
                   g(mid + 0.5 * h * detail::kGaussLegendreNodes[k]);
    }
    return sum / (2.0 * panels);
}

// E_F[kernelTerm(F, 1)] over the 2D noise's distribution of frequency vectors (the smooth
// window's term of `dims` for Window::Smooth).
glm::dmat2 meanKernelTerm(const GaborParams& p, const GradientForms& f, int dims = 2) {
    const bool smooth = p.window == Window::Smooth;
    auto at = [&](double F0, double w) {
        const glm::dvec2 F = F0 * glm::dvec2(std::cos(w), std::sin(w));
        return smooth ? smoothKernelTerm(f, F, 0.0, dims) : kernelTerm(f, F, 1.0);
    };
    if (p.type == NoiseType::Anisotropic) return at(p.F0, p.w0);
    const double fLo = p.type == NoiseType::BandLimited ? p.F0Min : p.F0;
    const double fHi = p.type == NoiseType::BandLimited ? p.F0Max : p.F0;
    const double wLo = p.type == NoiseType::BandLimited ? p.w0Min : 0.0;
    const double wHi = p.type == NoiseType::BandLimited ? p.w0Max : 2.0 * kPiG;
    // The smooth window's terms take the quadrature per hit in the renderer's roughness transfer
    // (no Bessel shortcut), so they get a quarter of the panels: the integrand is as smooth in w,
    // and 8 nodes per quarter turn still resolve exp(-2 pi F^T M F) (checked against sampled
    // gradients at 3%, gradient_variance_test).
    const int panelsW = smooth ? std::max(2, (anglePanels(f, wHi - wLo, fHi) + 3) / 4)
                               : anglePanels(f, wHi - wLo, fHi);
    const double mMax = std::max(std::abs(f.M[0][0]) + std::abs(f.M[1][0]),
                                 std::abs(f.M[1][1]) + std::abs(f.M[0][1]));
    // (The smooth window's moments have features of width about a / 8 in |F|.)
    const double windowPanels = smooth ? 8.0 * (fHi - fLo) / p.a : 0.0;
    const int panelsF = std::clamp(
        static_cast<int>(std::ceil(2.0 * (fHi - fLo) * std::sqrt(2.0 * kPiG * (mMax + 1.0 / f.a2)) +
                                   windowPanels + 1.0)),
        1, 256);
    return meanMatrixOver(fLo, fHi, panelsF, [&](double F0) {
        return meanMatrixOver(wLo, wHi, panelsW, [&](double w) { return at(F0, w); });
    });
}

bool finiteVec(glm::dvec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool frameFreeSurface(const GaborParams& p) {
    return p.type == NoiseType::Isotropic ||
           (p.type == NoiseType::BandLimited && p.w0Max - p.w0Min >= 2.0 * kPiG * (1.0 - 1e-12));
}

glm::dmat3 toWorld(const glm::dmat2& C, glm::dvec3 t, glm::dvec3 b) {
    const glm::dmat3x2 T = glm::transpose(glm::dmat2x3(t, b));  // rows t, b: 2x3
    return glm::transpose(T) * C * T;
}

// An exactly orthonormal frame in double: t along `hint`'s tangential part (or tangentFrame's).
bool planeFrameD(glm::dvec3 n, glm::dvec3 hint, bool useHint, glm::dvec3& nh, glm::dvec3& t,
                 glm::dvec3& b) {
    const double ln = glm::length(n);
    if (!finiteVec(n) || !(ln > 0.0) || !std::isfinite(ln)) return false;
    nh = n / ln;
    glm::dvec3 u = useHint ? hint : glm::dvec3(tangentFrame(glm::vec3(nh)).t);
    u -= glm::dot(u, nh) * nh;
    const double lu = glm::length(u);
    if (!finiteVec(u) || !(lu > 1e-6 * (useHint ? glm::length(hint) : 1.0))) return false;
    t = u / lu;
    b = glm::cross(nh, t);
    return true;
}

// exp(-|x|) I1(x) (odd in x): the power series below 30, the asymptotic series above.
double besselI1Scaled(double x) {
    const double ax = std::abs(x);
    double v;
    if (ax < 30.0) {
        const double q = 0.25 * ax * ax;
        double term = 1.0, sum = 1.0;  // sum (x^2/4)^k / (k! (k+1)!)
        for (int k = 1; k < 200 && term > 1e-17 * sum; ++k) {
            term *= q / (static_cast<double>(k) * (k + 1));
            sum += term;
        }
        v = 0.5 * ax * sum * std::exp(-ax);
    } else {
        // 1/sqrt(2 pi x) sum_k (-1)^k prod_j (4 - (2j-1)^2) / (k! (8x)^k).
        double term = 1.0, sum = 1.0;
        for (int k = 1; k <= 8; ++k) {
            const double odd = 2.0 * k - 1.0;
            term *= -(4.0 - odd * odd) / (k * 8.0 * ax);
            sum += term;
        }
        v = sum / std::sqrt(2.0 * kPiG * ax);
    }
    return x < 0.0 ? -v : v;
}

// The eigenvalues (b1, b2) of the symmetric B = 2 pi sigma^2 J J^T, and from them G's and M's:
// g = 1 / (1 + a^2 b), m = g b, in B's eigenbasis (where both are diagonal).
struct DiagonalForms {
    bool ok = false;
    double a2 = 0.0, detN = 1.0;
    double g[2]{1.0, 1.0}, m[2]{0.0, 0.0};
};

DiagonalForms diagonalForms(double a, const glm::dmat2& J, double sigmaPixels) {
    DiagonalForms d;
    d.a2 = a * a;
    const glm::dmat2 B = 2.0 * kPiG * sigmaPixels * sigmaPixels * (J * glm::transpose(J));
    const double bxy = 0.5 * (B[1][0] + B[0][1]);
    const double mid = 0.5 * (B[0][0] + B[1][1]), half = 0.5 * (B[0][0] - B[1][1]);
    const double spread = std::hypot(half, bxy);
    const double b[2] = {mid + spread, std::max(0.0, mid - spread)};
    if (!std::isfinite(b[0]) || !std::isfinite(sigmaPixels)) return d;
    d.detN = 1.0;
    for (int k = 0; k < 2; ++k) {
        d.g[k] = 1.0 / (1.0 + d.a2 * b[k]);
        d.m[k] = d.g[k] * b[k];
        d.detN *= 1.0 + d.a2 * b[k];
    }
    d.ok = std::isfinite(d.detN);
    return d;
}

// The trace of kernelTerm averaged over the whole circle of orientations at |F| = F0:
// exp(-2 pi F^T M F) (F^T G^2 F + (1 + exp(-2 pi F^T G F / a^2)) a^2 tr(G) / (4 pi)) with every
// form F0^2 (mean + dif cos 2w), and mean_w exp(-z cos 2w) = I0(z), of exp(-z cos 2w) cos 2w
// = -I1(z).
double circleTrace(const DiagonalForms& d, double F0) {
    const double f2 = F0 * F0, c = 2.0 * kPiG * f2;
    const double mMean = 0.5 * (d.m[0] + d.m[1]), mDif = 0.5 * (d.m[0] - d.m[1]);
    const double g2Mean = 0.5 * (d.g[0] * d.g[0] + d.g[1] * d.g[1]);
    const double g2Dif = 0.5 * (d.g[0] * d.g[0] - d.g[1] * d.g[1]);
    const double gMean = 0.5 * (d.g[0] + d.g[1]), gDif = 0.5 * (d.g[0] - d.g[1]);
    const double trG = d.g[0] + d.g[1];
    const double z = c * mDif;
    // exp(-c mMean) I(z) = exp(-c mMean + |z|) I_scaled(z), the exponent <= 0 (M >= 0).
    const double e1 = std::exp(-c * mMean + std::abs(z));
    const double t1 = f2 * e1 * (g2Mean * besselI0Scaled(z) - g2Dif * besselI1Scaled(z));
    const double t2 = d.a2 * trG / (4.0 * kPiG) * e1 * besselI0Scaled(z);
    const double z3 = c * (mDif + gDif / d.a2);
    const double t3 = d.a2 * trG / (4.0 * kPiG) *
                      std::exp(-c * (mMean + gMean / d.a2) + std::abs(z3)) * besselI0Scaled(z3);
    return t1 + t2 + t3;
}

}  // namespace

double analyticGradientVarianceTrace(const GaborParams& p, const glm::dmat2& J,
                                     double sigmaPixels) {
    const bool full =
        p.type == NoiseType::Isotropic ||
        (p.type == NoiseType::BandLimited && p.w0Max - p.w0Min >= 2.0 * kPiG * (1.0 - 1e-12));
    // The smooth window's angular means have no Bessel shortcut: the quadrature's trace.
    if (!full || p.window == Window::Smooth) {
        const glm::dmat2 c = analyticGradientCovariance(p, J, sigmaPixels);
        return c[0][0] + c[1][1];
    }
    const DiagonalForms d = diagonalForms(p.a, J, sigmaPixels);
    if (!d.ok) return 0.0;
    const double scale =
        impulseDensity(p) / 3.0 * 4.0 * kPiG * kPiG * p.K * p.K / (4.0 * d.a2 * std::sqrt(d.detN));
    if (p.type == NoiseType::Isotropic) return scale * circleTrace(d, p.F0);
    const double mMax = std::max(d.m[0], d.m[1]);
    const int panelsF = std::clamp(
        static_cast<int>(std::ceil(
            2.0 * (p.F0Max - p.F0Min) * std::sqrt(2.0 * kPiG * (mMax + 1.0 / d.a2)) + 1.0)),
        1, 256);
    return scale * detail::meanOver(p.F0Min, p.F0Max, panelsF,
                                    [&](double F0) { return circleTrace(d, F0); });
}

namespace {

// analyticGradientCovariance with the smooth window's moments of `dims` (3 for surface kernels,
// whose window is spherical).
glm::dmat2 gradientCovariance(const GaborParams& p, const glm::dmat2& J, double sigmaPixels,
                              int dims) {
    const GradientForms f = gradientForms(p.a, J, sigmaPixels);
    if (!f.ok) return glm::dmat2(0.0);
    // lambda E[w^2] 4 pi^2 K'^2 / (4 sqrt(det Q)), K'^2 / sqrt(det Q) = K^2 exp(..) /
    // (a^2 sqrt(det N)), the exponential being in kernelTerm.
    const double scale =
        impulseDensity(p) / 3.0 * 4.0 * kPiG * kPiG * p.K * p.K / (4.0 * f.a2 * std::sqrt(f.detN));
    return scale * meanKernelTerm(p, f, dims);
}

}  // namespace

glm::dmat2 analyticGradientCovariance(const GaborParams& p, const glm::dmat2& J,
                                      double sigmaPixels) {
    return gradientCovariance(p, J, sigmaPixels, 2);
}

glm::dmat3 analyticSurfaceGradientCovariance(const GaborParams& p, glm::dvec3 n,
                                             glm::dvec3 direction, glm::dvec3 dpdx, glm::dvec3 dpdy,
                                             double sigmaPixels) {
    glm::dvec3 nh, t, b;
    if (!finiteVec(dpdx) || !finiteVec(dpdy) ||
        !planeFrameD(n, direction, !frameFreeSurface(p), nh, t, b)) {
        return glm::dmat3(0.0);
    }
    const glm::dmat2 M(glm::dot(dpdx, t), glm::dot(dpdx, b), glm::dot(dpdy, t), glm::dot(dpdy, b));
    // What turns the 2D formulas into the surface ones (surface_statistics.cpp): the density
    // lambda_3 / (a sqrt 2) of the plane's kernels and E[s^2].
    const double r = kernelRadius(p.a);
    const double lambda3 = p.impulsesPerKernel / (4.0 / 3.0 * kPiG * r * r * r);
    const double scale =
        lambda3 / (p.a * std::numbers::sqrt2) * surfaceWeightMeanSquare(p) / impulseDensity(p);
    return toWorld(scale * gradientCovariance(p, M, sigmaPixels, 3), t, b);
}

double analyticSurfaceGradientVarianceTrace(const GaborParams& p, glm::dvec3 n,
                                            glm::dvec3 direction, glm::dvec3 dpdx, glm::dvec3 dpdy,
                                            double sigmaPixels) {
    glm::dvec3 nh, t, b;
    if (!finiteVec(dpdx) || !finiteVec(dpdy) ||
        !planeFrameD(n, direction, !frameFreeSurface(p), nh, t, b)) {
        return 0.0;
    }
    const glm::dmat2 M(glm::dot(dpdx, t), glm::dot(dpdx, b), glm::dot(dpdy, t), glm::dot(dpdy, b));
    const double r = kernelRadius(p.a);
    const double lambda3 = p.impulsesPerKernel / (4.0 / 3.0 * kPiG * r * r * r);
    const double scale =
        lambda3 / (p.a * std::numbers::sqrt2) * surfaceWeightMeanSquare(p) / impulseDensity(p);
    if (p.window == Window::Smooth) {
        const glm::dmat2 c = gradientCovariance(p, M, sigmaPixels, 3);
        return scale * (c[0][0] + c[1][1]);
    }
    return scale * analyticGradientVarianceTrace(p, M, sigmaPixels);
}

glm::dmat3 analyticSlicedGradientCovariance(const SolidParams& sp, glm::dvec3 n, glm::dvec3 dpdx,
                                            glm::dvec3 dpdy, double sigmaPixels) {
    const GaborParams& p = sp.noise;
    glm::dvec3 nh, t, b;
    if (!finiteVec(dpdx) || !finiteVec(dpdy) || !planeFrameD(n, glm::dvec3(0.0), false, nh, t, b)) {
        return glm::dmat3(0.0);
    }
    const glm::dmat2 M(glm::dot(dpdx, t), glm::dot(dpdx, b), glm::dot(dpdy, t), glm::dot(dpdy, b));
    const GradientForms f = gradientForms(p.a, M, sigmaPixels);
    if (!f.ok) return glm::dmat3(0.0);
    auto term = [&](glm::dvec3 F) {
        const double Fn = glm::dot(F, nh);
        const glm::dvec2 Ft(glm::dot(F, t), glm::dot(F, b));
        if (p.window == Window::Smooth) return smoothKernelTerm(f, Ft, Fn * Fn, 3);
        return kernelTerm(f, Ft, std::exp(-2.0 * kPiG * Fn * Fn / f.a2));
    };
    glm::dmat2 mean(0.0);
    if (p.type == NoiseType::Anisotropic) {
        mean = term(p.F0 * glm::normalize(sp.direction));
    } else {
        // F = |F| v, v uniform on the sphere: z = v.n uniform in [-1, 1], the azimuth uniform.
        const double fLo = p.type == NoiseType::BandLimited ? p.F0Min : p.F0;
        const double fHi = p.type == NoiseType::BandLimited ? p.F0Max : p.F0;
        const int panelsZ = std::clamp(static_cast<int>(std::ceil(4.0 * fHi / p.a)) + 4, 4, 256);
        const int panelsF =
            std::clamp(static_cast<int>(std::ceil(8.0 * (fHi - fLo) / p.a)) + 1, 1, 128);
        const int panelsW = anglePanels(f, 2.0 * kPiG, fHi);
        mean = meanMatrixOver(fLo, fHi, panelsF, [&](double m) {
            return meanMatrixOver(-1.0, 1.0, 2 * panelsZ, [&](double z) {
                const double rho = m * std::sqrt(std::max(0.0, 1.0 - z * z));
                return meanMatrixOver(0.0, 2.0 * kPiG, panelsW, [&](double w) {
                    return term(rho * (std::cos(w) * t + std::sin(w) * b) + m * z * nh);
                });
            });
        });
    }
    // Solid density lambda_3 integrated against exp(-2 pi a^2 h^2) over h: lambda_3 / (a sqrt 2).
    const double r = kernelRadius(p.a);
    const double lambda3 = p.impulsesPerKernel / (4.0 / 3.0 * kPiG * r * r * r);
    const double scale = lambda3 / (p.a * std::numbers::sqrt2) / 3.0 * 4.0 * kPiG * kPiG * p.K *
                         p.K / (4.0 * f.a2 * std::sqrt(f.detN));
    return toWorld(scale * mean, t, b);
}

}  // namespace gabor
