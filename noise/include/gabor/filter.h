// Gabor noise filtered by a Gaussian pixel footprint (Heckbert's filter applied per kernel,
// DESIGN.md §4): each kernel convolved with the footprint is again a Gabor kernel, with a full
// 2x2 envelope, so anti-aliased noise is evaluated exactly, in one pass, at 1 sample per pixel.
#pragma once

#include <numbers>
#include <string>

#include <glm/mat2x2.hpp>
#include <glm/vec2.hpp>

#include "gabor/noise.h"
#include "gabor/params.h"

namespace gabor {

struct FilterOptions {
    // Standard deviation of the Gaussian pixel filter, in pixels (its sign is ignored).
    double sigmaPixels = 0.5;
    // Each filtered kernel is cut where its envelope falls below this fraction of its own peak.
    // The unfiltered kernel is cut at 5%; keeping the same relative cut keeps the share of each
    // kernel's energy that truncation drops at 0.25%, and makes the support at J -> 0 exactly
    // the unfiltered one. Tests lower it to compare with the untruncated closed forms. With
    // Window::Smooth each filtered kernel is tapered to zero on its own 5% ellipse whatever this
    // is (the unfiltered window's radius at J -> 0); a cut below it only trims the taper.
    double relativeCut = 0.05;
    // A filtered kernel whose peak K' is below minAmplitude * |K| is dropped, and where it stays
    // above, the kernel is cut where its value falls below minAmplitude * |K| (whichever of this
    // and the 5% relative cut is tighter). When every kernel of the noise falls below it, the
    // point returns the mean 0 without visiting a cell. This is what keeps large footprints
    // cheap; what it drops is bounded in docs/filtering.md and tested in filter_support_test.
    // (A support wider than 1e5 kernel radii, possible only with a far smaller minAmplitude, is
    // answered by the mean too.)
    double minAmplitude = 0.01;
};

// Empty when valid, else one line naming the option.
std::string validateFilterOptions(const FilterOptions& options);

// Covariance of the pixel filter mapped to noise space: Sigma_f = sigma_p^2 J J^T, where J's
// columns are dx/dpx and dx/dpy (noise units per pixel).
glm::dmat2 footprintCovariance(const glm::dmat2& J, double sigmaPixels);

// g'(x) = amplitude * exp(-pi x^T envelope x) * cos(2 pi frequency . x): one Gabor kernel
// K exp(-pi a^2 |x|^2) cos(2 pi F.x) convolved with the normalised Gaussian of covariance
// Sigma_f. With A = I/a^2, P = A + 2 pi Sigma_f: envelope Q = P^-1, frequency F' = Q A F,
// amplitude K' = K exp(-pi (F^T A F - F'^T P F')) / (a^2 sqrt(det P)).
struct FilteredKernel {
    double amplitude = 0.0;
    glm::dmat2 envelope{0.0};
    glm::dvec2 frequency{0.0};
};
FilteredKernel filterKernel(double K, double a, glm::dvec2 F, const glm::dmat2& sigmaF);
double evaluateKernel(const FilteredKernel& kernel, glm::dvec2 x);

// Everything of the filtered evaluation that depends on the footprint alone, computed once per
// point: Q, the map F -> F', the quadratic form giving each kernel's K'/K from its F, the cuts,
// and the support (derived from Q) that decides which cells are visited.
class FootprintFilter {
public:
    enum class Mode {
        Unfiltered,  // Sigma_f = 0 (J = 0 or sigma_p = 0): the unfiltered noise, exactly
        Filtered,
        Mean,  // every kernel's K' < minAmplitude |K|, or J / Sigma_f not finite: returns 0
    };

    // Throws std::invalid_argument when options are invalid (validateFilterOptions).
    FootprintFilter(const GaborNoise& noise, const glm::dmat2& J,
                    const FilterOptions& options = {});

    Mode mode() const { return mode_; }
    // Upper bound of K'/K over every kernel the noise can draw (exact for anisotropic noise);
    // 0 when J is not finite.
    double maxAmplitudeRatio() const;
    double logMaxAmplitudeRatio() const { return logMaxAmplitudeRatio_; }
    // Half-extent, in noise units, of the box around the point that holds every impulse whose
    // filtered kernel reaches it (the support ellipse's bounding box); 0 in Mean mode.
    glm::dvec2 supportHalfExtent() const { return halfExtent_; }
    // Its square, which the route decision reads (no square root on the per-point path).
    glm::dvec2 supportHalfExtent2() const { return halfExtent2_; }
    // Largest semi-axis of the support ellipse: a circle of this radius around the point holds
    // every impulse that counts.
    double supportRadius() const;
    double supportRadius2() const {
        if (mode_ == Mode::Unfiltered) return halfExtent2_.x;
        return mode_ == Mode::Filtered ? support_ * pMax_ : 0.0;
    }
    // Smallest over largest semi-axis of the support ellipse (1 for a round footprint), and
    // its square.
    double supportAxisRatio() const;
    double supportAxisRatio2() const { return mode_ == Mode::Filtered ? pMin_ / pMax_ : 1.0; }
    // Whether that ratio is below `ratio2` (squared), without dividing.
    bool supportThinnerThan(double ratio2) const {
        return mode_ == Mode::Filtered && pMin_ < ratio2 * pMax_;
    }
    // Smallest exponent pi F^T M F of K'/K over every kernel the noise can draw, and
    // |F|max^2 (|pi Mxx| + 2 |pi Mxy| + |pi Myy|), the scale of that form's float rounding (the
    // SIMD path's pre-cuts are made conservative by it).
    double minimumExponent() const { return minExponent_; }
    // The smallest eigenvalues of pi Q and pi M: u >= |d|^2 envelopeFloor() and
    // pi F^T M F >= |F|^2 exponentFloor() for every offset d and frequency F.
    double envelopeFloor() const {
        return mode_ == Mode::Filtered ? std::numbers::pi / pMax_ : 0.0;
    }
    double exponentFloor() const { return piMMin_; }
    double exponentScale() const { return exponentScale_; }
    // Upper bound, relative to the unfiltered noise's standard deviation, of the standard
    // deviation of the filtered noise at this footprint: what returning the mean would miss.
    double maxRelativeDeviation() const;

    // Per-kernel coefficients in float, pi and 2 pi folded in, for the evaluators: with d the
    // offset from impulse to point and F the impulse's frequency vector,
    //   u = q . (dx^2, 2 dx dy, dy^2), keep if u < cutRelative;
    //   t = u + m . (fx^2, 2 fx fy, fy^2), keep if t < cutAbsolute;
    //   value = amplitude * w * exp(-t) * cos(phase), phase = (G F) . d, G = 2 pi Q / a^2.
    struct Coefficients {
        float qxx, qxy, qyy;  // pi Q
        float mxx, mxy, myy;  // pi M, M = A - A Q A: K'/K = amplitude exp(-pi F^T M F)
        float gxx, gxy, gyy;  // 2 pi Q A (symmetric)
        float cutRelative;    // -ln(relativeCut)
        float cutAbsolute;    // ln(amplitude / minAmplitude)
        float amplitude;      // K / sqrt(det(I + a^2 B)): K'/K for F = 0, times K
        // Window::Smooth: 1 / ln 20, and each kernel is multiplied by (1 - min(u window, 1))^2,
        // the smooth window of its own 5% ellipse (docs/relief.md); 0 for Window::Truncated.
        float window = 0.0f;
        // Anisotropic noise: every kernel has the same F, so its phase gradient G F and its
        // exponent pi F^T M F are constants.
        float phaseX = 0.0f, phaseY = 0.0f, exponent = 0.0f;
    };
    const Coefficients& coefficients() const { return c_; }

    // Range of dx (offset from impulse to point, noise units) over which the support ellipse
    // meets the band dyLo <= dy <= dyHi; empty (lo > hi) when it does not.
    void rowExtent(double dyLo, double dyHi, double& dxLo, double& dxHi) const;

private:
    Mode mode_ = Mode::Mean;
    Coefficients c_{};
    double detN_ = 0.0;         // det(I + a^2 B) = det(a^2 P)
    double minExponent_ = 0.0;  // smallest pi F^T M F over the noise's kernels
    double exponentScale_ = 0.0;
    double logMaxAmplitudeRatio_ = 0.0;
    glm::dvec2 halfExtent_{0.0}, halfExtent2_{0.0};
    // Eigenvalues of P = Q^-1: the support's squared semi-axes over support_.
    double pMin_ = 0.0, pMax_ = 0.0;
    double piMMin_ = 0.0;  // pi lambda_min(M)
    // Support ellipse d^T Q d <= support_, for the row extents.
    double sQxx_ = 0.0, sQxy_ = 0.0, sDetQ_ = 0.0, support_ = 0.0;
};

// What one filtered evaluation did: observable so tests can check the support and early exit.
struct FilterStats {
    // Which evaluator summed the kernels: none (the mean, or unfiltered evaluation at J = 0),
    // the scalar walk, or one of the SIMD path's two routes (docs/filtering.md).
    enum class Route { None, ScalarWalk, DiscGather, EllipseWalk };
    int cells = 0;     // cells visited (disc gather: its square of cells; else those drawn)
    int impulses = 0;  // impulses looked at (disc gather: those it kept within its disc)
    int kernels = 0;   // kernels inside their cut, evaluated
    FootprintFilter::Mode mode = FootprintFilter::Mode::Mean;
    Route route = Route::None;
};

// Noise at x filtered by the pixel footprint J (columns dx/dpx, dx/dpy in noise units per
// pixel) and a Gaussian pixel filter of sigmaPixels. J = 0 returns evaluate(x) exactly; a
// rank-1 J is fine; NaN or inf in J or x (or a J so large that sigma_p^2 J J^T overflows, or x
// beyond 2^24 kernel radii from the origin, where float has no fraction of a cell left) returns
// the mean 0. Never NaN. Invalid options (NaN sigmaPixels...) throw std::invalid_argument.
float evaluateFiltered(const GaborNoise& noise, glm::vec2 x, const glm::mat2& J,
                       float sigmaPixels = 0.5f);
float evaluateFiltered(const GaborNoise& noise, glm::vec2 x, const glm::mat2& J,
                       const FilterOptions& options);
// The same with the footprint's set-up done by the caller (it must come from the same noise).
float evaluateFiltered(const GaborNoise& noise, glm::vec2 x, const FootprintFilter& footprint,
                       FilterStats* stats = nullptr);
// The fast path is SIMD (Highway, dynamic dispatch): the cells the support ellipse meets,
// their impulses drawn and cut in lanes. This is the plain one-impulse-at-a-time version of the
// same sum, the reference for the SIMD path.
float evaluateFilteredScalar(const GaborNoise& noise, glm::vec2 x, const FootprintFilter& footprint,
                             FilterStats* stats = nullptr);

// Variance of the filtered noise (the untruncated model): lambda E[w^2] E_F[integral of g'^2],
// integral of g'^2 = K'^2 (1 + exp(-2 pi F'^T P F')) / (4 sqrt(det Q)), averaged over the
// distribution of F (exactly through a Bessel I0 for full-circle orientations, by quadrature
// otherwise). J = 0 gives analyticVariance(params).
double analyticFilteredVariance(const GaborParams& params, const glm::dmat2& J,
                                double sigmaPixels = 0.5);

// Power spectrum of the filtered noise: S(f) |G_filter(f)|^2, with the Gaussian's transform
// G_filter(f) = exp(-2 pi^2 f^T Sigma_f f); f in cycles per noise unit.
double filteredSpectrum(const GaborParams& params, glm::dvec2 f, const glm::dmat2& J,
                        double sigmaPixels = 0.5);

}  // namespace gabor
