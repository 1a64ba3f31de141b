// The filtered Gabor kernel (DESIGN.md §4) and the per-footprint set-up of filtered evaluation.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "gabor/filter.h"
#include "window.h"

namespace gabor {
namespace {

constexpr double kPi = std::numbers::pi;

// A symmetric 2x2 matrix.
struct Sym2 {
    double xx, xy, yy;
    double det() const { return xx * yy - xy * xy; }
    double form(double x, double y) const { return xx * x * x + 2.0 * xy * x * y + yy * y * y; }
};

// The matrices of DESIGN §4 for B = 2 pi Sigma_f, written so that small footprints lose no
// precision: N = I + a^2 B, G = N^-1 = Q / a^2, Q = a^2 G, M = A - A Q A = G B (G and B commute,
// so M is symmetric), det(a^2 P) = det N = 1 + a^2 tr B + a^4 det B. In scalars, for the
// per-point set-up's sake: it runs in front of every filtered evaluation.
struct FilterMatrices {
    Sym2 B, G, Q, M;
    double detN, invDetN;
};

FilterMatrices filterMatrices(double a, const Sym2& sigmaF, double detSigmaF) {
    const double a2 = a * a;
    FilterMatrices fm;
    const Sym2 B{2.0 * kPi * sigmaF.xx, 2.0 * kPi * sigmaF.xy, 2.0 * kPi * sigmaF.yy};
    fm.B = B;
    const double detB = 4.0 * kPi * kPi * std::max(0.0, detSigmaF);
    fm.detN = 1.0 + a2 * (B.xx + B.yy) + a2 * a2 * detB;
    fm.invDetN = 1.0 / fm.detN;  // the one division
    const double nxx = 1.0 + a2 * B.xx, nyy = 1.0 + a2 * B.yy, nxy = a2 * B.xy;
    fm.G = {nyy * fm.invDetN, -nxy * fm.invDetN, nxx * fm.invDetN};
    fm.Q = {a2 * fm.G.xx, a2 * fm.G.xy, a2 * fm.G.yy};
    // G B; its two off-diagonal products agree in exact arithmetic, their mean in rounding.
    fm.M = {fm.G.xx * B.xx + fm.G.xy * B.xy,
            0.5 * ((fm.G.xx * B.xy + fm.G.xy * B.yy) + (fm.G.xy * B.xx + fm.G.yy * B.xy)),
            fm.G.xy * B.xy + fm.G.yy * B.yy};
    return fm;
}

Sym2 symmetric(const glm::dmat2& m) {
    return {m[0][0], 0.5 * (m[1][0] + m[0][1]), m[1][1]};
}

// Checked per point, so the common case must not build a message.
bool validOptions(const FilterOptions& o) {
    return std::abs(o.sigmaPixels) <= 1e3 && o.relativeCut >= 1e-12 && o.relativeCut < 1.0 &&
           o.minAmplitude >= 1e-9 && o.minAmplitude < 1.0;  // false for NaN too
}

}  // namespace

std::string validateFilterOptions(const FilterOptions& o) {
    if (validOptions(o)) return {};
    std::ostringstream s;
    if (!std::isfinite(o.sigmaPixels) || std::abs(o.sigmaPixels) > 1e3) {
        s << "sigma-pixels = " << o.sigmaPixels << ": must be finite, |sigma| <= 1000";
    } else if (!(o.relativeCut >= 1e-12 && o.relativeCut < 1.0)) {
        s << "relative-cut = " << o.relativeCut << ": must lie in [1e-12, 1)";
    } else if (!(o.minAmplitude >= 1e-9 && o.minAmplitude < 1.0)) {
        s << "min-amplitude = " << o.minAmplitude << ": must lie in [1e-9, 1)";
    }
    return s.str();
}

glm::dmat2 footprintCovariance(const glm::dmat2& J, double sigmaPixels) {
    return sigmaPixels * sigmaPixels * (J * glm::transpose(J));
}

FilteredKernel filterKernel(double K, double a, glm::dvec2 F, const glm::dmat2& sigmaF) {
    const Sym2 S = symmetric(sigmaF);
    const FilterMatrices fm = filterMatrices(a, S, S.det());
    FilteredKernel k;
    k.envelope = glm::dmat2(fm.Q.xx, fm.Q.xy, fm.Q.xy, fm.Q.yy);
    k.frequency =
        glm::dvec2(fm.G.xx * F.x + fm.G.xy * F.y, fm.G.xy * F.x + fm.G.yy * F.y);  // Q A F
    // F^T A F - F'^T P F' = F^T M F; K' = K exp(-pi F^T M F) / sqrt(det(a^2 P)).
    k.amplitude = K * std::exp(-kPi * fm.M.form(F.x, F.y)) / std::sqrt(fm.detN);
    return k;
}

double evaluateKernel(const FilteredKernel& k, glm::dvec2 x) {
    return k.amplitude * std::exp(-kPi * symmetric(k.envelope).form(x.x, x.y)) *
           std::cos(2.0 * kPi * (k.frequency.x * x.x + k.frequency.y * x.y));
}

namespace {

// A support wider than this many kernel radii is answered by the mean rather than walked.
constexpr double kMaxSupportInRadii = 1e5;

// log of a cut option: the defaults are constants, since the set-up runs once per point.
double logOfOption(double v) {
    if (v == 0.05) return -2.995732273553991;  // log(0.05)
    if (v == 0.01) return -4.605170185988091;  // log(0.01)
    return std::log(v);
}

// 1 / a^2, remembered per thread (a division per point otherwise).
double inverseSquare(double a) {
    thread_local double lastA = 0.0, last = 0.0;
    if (a != lastA) {
        lastA = a;
        last = 1.0 / (a * a);
    }
    return last;
}

// The anisotropic kernels' frequency vector, remembered per thread (two libm calls per point
// otherwise).
glm::dvec2 frequencyVector(double F0, double w0) {
    thread_local double lastF0 = 0.0, lastW0 = 0.0;
    thread_local double lastX = 0.0, lastY = 0.0;  // plain doubles: no TLS constructor guard
    if (F0 != lastF0 || w0 != lastW0) {
        lastF0 = F0;
        lastW0 = w0;
        lastX = F0 * std::cos(w0);
        lastY = F0 * std::sin(w0);
    }
    return {lastX, lastY};
}

}  // namespace

FootprintFilter::FootprintFilter(const GaborNoise& noise, const glm::dmat2& J,
                                 const FilterOptions& options) {
    if (!validOptions(options)) throw std::invalid_argument(validateFilterOptions(options));
    const GaborParams& p = noise.params();
    // Sigma_f = sigma_p^2 J J^T (J's columns are dx/dpx and dx/dpy).
    const double sigma2 = options.sigmaPixels * options.sigmaPixels;
    const double jxx = J[0][0], jyx = J[0][1], jxy = J[1][0], jyy = J[1][1];
    const Sym2 S{sigma2 * (jxx * jxx + jxy * jxy), sigma2 * (jxx * jyx + jxy * jyy),
                 sigma2 * (jyx * jyx + jyy * jyy)};
    const double detJ = jxx * jyy - jxy * jyx;
    const double detS = sigma2 * sigma2 * detJ * detJ;
    // One test for NaN or inf anywhere in J, or an overflow in S: the sum of magnitudes is
    // non-finite exactly then (or when it overflows itself, as large as S's overflow).
    if (!std::isfinite(std::abs(jxx) + std::abs(jyx) + std::abs(jxy) + std::abs(jyy) + S.xx + S.yy +
                       detS)) {
        mode_ = Mode::Mean;
        return;
    }
    if (S.xx == 0.0 && S.yy == 0.0) {  // S is positive semi-definite: S = 0
        mode_ = Mode::Unfiltered;
        halfExtent_ = glm::dvec2(noise.radius());
        halfExtent2_ = halfExtent_ * halfExtent_;
        return;
    }

    // S's eigenvalues (one square root) give the exponent bound, the support's radius and its
    // axis ratio, so that the route decision needs no further square root or division.
    const double mid = 0.5 * (S.xx + S.yy), half = 0.5 * (S.xx - S.yy);
    const double spread = std::sqrt(half * half + S.xy * S.xy);
    // For a nearly rank-1 S, mid - spread cancels to within 1e-16 mid of the truth; the
    // exponent bound it feeds is loosened by far more than that for float rounding (eSlack).
    const double sMax = mid + spread, sMin = std::max(0.0, mid - spread);

    const double a = p.a;
    const FilterMatrices fm = filterMatrices(a, S, detS);
    detN_ = fm.detN;
    glm::dvec2 F(0.0);  // anisotropic noise: the one frequency vector
    // M = B (I + a^2 B)^-1 has eigenvalues beta / (1 + a^2 beta), beta = 2 pi lambda(S); the
    // smaller is beta_min (1 + a^2 beta_max) / det N.
    const double a2 = a * a, bMin = 2.0 * kPi * sMin, bMax = 2.0 * kPi * sMax;
    const double mMin = bMin * (1.0 + a2 * bMax) * fm.invDetN;
    piMMin_ = kPi * mMin;
    switch (p.type) {  // the smallest pi F^T M F over the kernels the noise can draw
        case NoiseType::Anisotropic:
            F = frequencyVector(p.F0, p.w0);
            minExponent_ = kPi * fm.M.form(F.x, F.y);
            break;
        case NoiseType::Isotropic:
            minExponent_ = kPi * p.F0 * p.F0 * mMin;
            break;
        case NoiseType::BandLimited:
        default:
            minExponent_ = kPi * p.F0Min * p.F0Min * mMin;
            break;
    }

    const double cutRelative = -logOfOption(options.relativeCut);
    // log(K'/K at F = 0) = -log(det N) / 2; a kernel is kept while log(K'/K) > log(minAmplitude).
    const double logRatioAtZero = -0.5 * std::log(fm.detN);
    logMaxAmplitudeRatio_ = logRatioAtZero - minExponent_;
    const double cutAbsolute = logRatioAtZero - logOfOption(options.minAmplitude);
    // The largest exponent u = pi d^T Q d any kept kernel can have.
    const double support = std::min(cutRelative, cutAbsolute - minExponent_);
    if (!(support > 0.0)) {
        mode_ = Mode::Mean;
        return;
    }
    support_ = support * (1.0 / kPi);  // the ellipse d^T Q d <= support_
    // Bounding box of d^T Q d <= s: half-extents sqrt(s P_ii), P = Q^-1 = I / a^2 + B; its
    // semi-axes are sqrt(s lambda(P)), lambda(P) = 1 / a^2 + beta.
    const double invA2 = inverseSquare(a);
    pMin_ = invA2 + bMin;
    pMax_ = invA2 + bMax;
    halfExtent2_ = support_ * glm::dvec2(invA2 + fm.B.xx, invA2 + fm.B.yy);
    const double maxSupport = kMaxSupportInRadii * noise.radius();
    if (std::max(halfExtent2_.x, halfExtent2_.y) > maxSupport * maxSupport) {
        halfExtent2_ = glm::dvec2(0.0);  // reachable only with minAmplitude far below its default
        return;
    }
    mode_ = Mode::Filtered;
    halfExtent_ = glm::dvec2(std::sqrt(halfExtent2_.x), std::sqrt(halfExtent2_.y));
    sQxx_ = fm.Q.xx;
    sQxy_ = fm.Q.xy;
    sDetQ_ = fm.Q.det();

    const double fMax = p.type == NoiseType::BandLimited ? std::max(p.F0Min, p.F0Max) : p.F0;
    exponentScale_ =
        kPi * fMax * fMax * (std::abs(fm.M.xx) + 2.0 * std::abs(fm.M.xy) + std::abs(fm.M.yy));

    const auto f = [](double v) { return static_cast<float>(v); };
    c_.qxx = f(kPi * fm.Q.xx);
    c_.qxy = f(kPi * fm.Q.xy);
    c_.qyy = f(kPi * fm.Q.yy);
    c_.mxx = f(kPi * fm.M.xx);
    c_.mxy = f(kPi * fm.M.xy);
    c_.myy = f(kPi * fm.M.yy);
    c_.gxx = f(2.0 * kPi * fm.G.xx);
    c_.gxy = f(2.0 * kPi * fm.G.xy);
    c_.gyy = f(2.0 * kPi * fm.G.yy);
    c_.cutRelative = f(cutRelative);
    c_.cutAbsolute = f(cutAbsolute);
    c_.amplitude = f(p.K * std::sqrt(fm.invDetN));
    c_.window = p.window == Window::Smooth ? detail::kInverseWindowExponent : 0.0f;
    if (p.type == NoiseType::Anisotropic) {
        c_.phaseX = f(2.0 * kPi * (fm.G.xx * F.x + fm.G.xy * F.y));
        c_.phaseY = f(2.0 * kPi * (fm.G.xy * F.x + fm.G.yy * F.y));
        c_.exponent = f(minExponent_);
    }
}

double FootprintFilter::supportRadius() const {
    return std::sqrt(supportRadius2());
}

double FootprintFilter::supportAxisRatio() const {
    return std::sqrt(supportAxisRatio2());
}

double FootprintFilter::maxAmplitudeRatio() const {
    if (mode_ == Mode::Unfiltered) return 1.0;
    return detN_ > 0.0 ? std::exp(logMaxAmplitudeRatio_) : 0.0;
}

double FootprintFilter::maxRelativeDeviation() const {
    // sigma^2 >= lambda E[w^2] K^2 / (4 a^2), and each filtered kernel's energy is at most
    // K'max^2 integral exp(-2 pi d^T Q d) = K'max^2 sqrt(det P) / 2, so sigma'^2 / sigma^2 <=
    // 2 (K'max/K)^2 a^2 sqrt(det P) = 2 (K'max/K)^2 sqrt(det N).
    if (mode_ == Mode::Unfiltered) return 1.0;
    return maxAmplitudeRatio() * std::sqrt(2.0 * std::sqrt(detN_));
}

void FootprintFilter::rowExtent(double dyLo, double dyHi, double& dxLo, double& dxHi) const {
    dyLo = std::max(dyLo, -halfExtent_.y);
    dyHi = std::min(dyHi, halfExtent_.y);
    if (mode_ != Mode::Filtered || dyLo > dyHi) {
        dxLo = 1.0;
        dxHi = -1.0;
        return;
    }
    // For a given dy the ellipse spans dx = c(dy) +- w(dy): c linear, w concave, largest at dy = 0.
    const double slope = -sQxy_ / sQxx_;
    const double dyNearest = std::clamp(0.0, dyLo, dyHi);
    const double w =
        std::sqrt(std::max(0.0, sQxx_ * support_ - sDetQ_ * dyNearest * dyNearest)) / sQxx_;
    const double c0 = slope * dyLo, c1 = slope * dyHi;
    dxLo = std::max(std::min(c0, c1) - w, -halfExtent_.x);
    dxHi = std::min(std::max(c0, c1) + w, halfExtent_.x);
}

}  // namespace gabor
