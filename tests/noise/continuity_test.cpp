// Continuity across cell boundaries: the noise is a sum of smooth kernels, each cut at the radius
// r. Moving the evaluation point across a cell boundary changes which 3 x 3 cells are visited but
// must not change the value beyond what the smooth kernels and the 5% cut allow.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gabor/noise.h"
#include "gabor/statistics.h"
#include "noise_test_util.h"

namespace gabor::test {
namespace {

struct Impulse {
    glm::dvec2 position;
    double weight;
    glm::dvec2 frequency;
};

// Every impulse of the 5 x 5 cells around x: a superset of those within r of any point less than
// a cell away from x.
std::vector<Impulse> impulsesAround(const GaborNoise& noise, glm::dvec2 x) {
    const double r = noise.radius();
    const glm::ivec2 cell(static_cast<int>(std::floor(x.x / r)),
                          static_cast<int>(std::floor(x.y / r)));
    std::vector<Impulse> out;
    CellImpulses imp;
    for (int dj = -2; dj <= 2; ++dj) {
        for (int di = -2; di <= 2; ++di) {
            const glm::ivec2 c = cell + glm::ivec2(di, dj);
            noise.cellImpulses(c, imp);
            for (int i = 0; i < imp.count; ++i) {
                out.push_back({(glm::dvec2(c) + glm::dvec2(imp.u[i], imp.v[i])) * r,
                               imp.weight[i], glm::dvec2(imp.fx[i], imp.fy[i])});
            }
        }
    }
    return out;
}

double distanceToSegment(glm::dvec2 q, glm::dvec2 p0, glm::dvec2 p1) {
    const glm::dvec2 s = p1 - p0, t = q - p0;
    const double u = std::clamp((t.x * s.x + t.y * s.y) / (s.x * s.x + s.y * s.y), 0.0, 1.0);
    const glm::dvec2 d = t - u * s;
    return std::sqrt(d.x * d.x + d.y * d.y);
}

double length(glm::dvec2 v) { return std::sqrt(v.x * v.x + v.y * v.y); }

// What |N(p1) - N(p0)| may be, impulse by impulse, for one float evaluator:
//  - gradient: a kernel g(d) = K exp(-pi a^2 |d|^2) cos(2 pi F.d) has
//    |grad g| <= K exp(-pi a^2 rho^2) (2 pi a^2 rho + 2 pi |F|) at distance rho, so over the
//    segment it moves by at most |p1 - p0| K |w| exp(-pi a^2 rhoMin^2) (2 pi a^2 rhoMax + 2 pi |F|)
//    (rhoMax capped at r: beyond it the kernel is cut);
//  - cut: a kernel whose distance crosses r on the segment appears or vanishes, a jump of at
//    most K |w| exp(-pi a^2 r^2) = 0.05 K |w| (taken at r - eps, eps the float error of a
//    distance);
//  - rounding: each evaluation's float error, K |w| ((2 pi |F| + 2 pi a^2 r) e + 2^-20) per
//    kernel, where e = (|x| + 2r) 2^-22 bounds the error of the offset computed from x / r in
//    float (and of a row's positions start + i step).
struct StepBound {
    double gradient = 0.0, cut = 0.0, rounding = 0.0;
    double total() const { return gradient + cut + rounding; }
};

StepBound stepBound(const GaborParams& p, double r, const std::vector<Impulse>& impulses,
                    glm::dvec2 p0, glm::dvec2 p1) {
    const double a2 = p.a * p.a;
    const double e = (std::max(std::abs(p0.x), std::abs(p0.y)) + 2.0 * r) * 0x1p-22;
    StepBound b;
    for (const Impulse& imp : impulses) {
        const double rhoMin = distanceToSegment(imp.position, p0, p1);
        const double rhoMax = std::max(length(imp.position - p0), length(imp.position - p1));
        if (rhoMin > r + e) continue;
        const double kw = p.K * std::abs(imp.weight);
        const double f = length(imp.frequency);
        b.gradient += length(p1 - p0) * kw * std::exp(-kPi * a2 * rhoMin * rhoMin) *
                      (2.0 * kPi * a2 * std::min(rhoMax, r) + 2.0 * kPi * f);
        if (rhoMax >= r - e) b.cut += kw * std::exp(-kPi * a2 * (r - e) * (r - e));
        b.rounding += 2.0 * kw * ((2.0 * kPi * f + 2.0 * kPi * a2 * r) * e + 0x1p-20);
    }
    return b;
}

// Points where lines cross cell boundaries: vertical boundaries x = k r crossed along +x,
// horizontal ones y = k r along +y, and corners crossed diagonally, for k from -40 to 40 (so
// negative cell indices and cell 0 are included) at pseudo-random positions along the boundary.
struct Crossing {
    glm::dvec2 point, direction;
};

std::vector<Crossing> crossings(double r) {
    std::vector<Crossing> out;
    const std::array<int, 9> ks = {-40, -7, -2, -1, 0, 1, 2, 5, 39};
    int n = 0;
    for (int k : ks) {
        for (int m : {-3, 0, 2}) {
            const double along = m + std::fmod(0.618034 * ++n, 1.0);  // position inside the cell
            out.push_back({glm::dvec2(k, along) * r, {1.0, 0.0}});
            out.push_back({glm::dvec2(along, k) * r, {0.0, 1.0}});
            out.push_back({glm::dvec2(k, m) * r, glm::dvec2(1.0, 1.0) / std::sqrt(2.0)});
        }
    }
    return out;
}

enum class Evaluator { Scalar, Point, Row };

void samplesAlong(const GaborNoise& noise, Evaluator which, glm::dvec2 start, glm::dvec2 step,
                  std::span<float> out) {
    switch (which) {
        case Evaluator::Scalar:
            for (std::size_t j = 0; j < out.size(); ++j)
                out[j] = noise.evaluateScalar(glm::vec2(start + static_cast<double>(j) * step));
            break;
        case Evaluator::Point:
            for (std::size_t j = 0; j < out.size(); ++j)
                out[j] = noise.evaluate(glm::vec2(start + static_cast<double>(j) * step));
            break;
        case Evaluator::Row: noise.evaluateRow(glm::vec2(start), glm::vec2(step), out); break;
    }
}

class NoiseContinuity : public ::testing::TestWithParam<NoiseType> {};

// Six samples 1e-4 r apart straddle each crossing (the boundary lies between samples 2 and 3).
// Two checks, for evaluateScalar, evaluate and evaluateRow:
//  1. every step |N(x_j+1) - N(x_j)| is within stepBound() (gradient + cut + rounding), which for
//     these parameters is ~0.01 sigma while a kernel dropped or doubled at the boundary (a wrong
//     cell offset, floor vs truncation at negative indices) jumps by up to K|w|;
//  2. the step across the boundary matches its neighbours: |D2 - (D1 + D3) / 2| is half a third
//     difference, h^3 |N'''| / 2 ~ 1e-10 for a smooth function, so only rounding (4 rounding
//     bounds, the third difference having coefficients 1, 3, 3, 1) and cuts within the three
//     steps may account for it.
TEST_P(NoiseContinuity, NoJumpAtCellBoundaries) {
    const GaborParams p = modeParams(GetParam());
    const GaborNoise noise(p);
    const double r = noise.radius();
    const double sigma = std::sqrt(analyticVariance(p));
    const double h = 1e-4 * r;
    double worstStep = 0.0, worstSecond = 0.0, typicalBound = 0.0;
    int steps = 0, stepsWithCut = 0;
    for (const Crossing& c : crossings(r)) {
        const glm::dvec2 start = c.point - 2.5 * h * c.direction;
        const std::vector<Impulse> impulses = impulsesAround(noise, c.point);
        std::array<glm::dvec2, 6> x;
        for (int j = 0; j < 6; ++j) x[j] = start + (j * h) * c.direction;
        std::array<StepBound, 5> bound;
        for (int j = 0; j < 5; ++j) bound[j] = stepBound(p, r, impulses, x[j], x[j + 1]);
        for (Evaluator which : {Evaluator::Scalar, Evaluator::Point, Evaluator::Row}) {
            std::array<float, 6> v;
            samplesAlong(noise, which, start, h * c.direction, v);
            std::array<double, 5> delta;
            for (int j = 0; j < 5; ++j) {
                delta[j] = static_cast<double>(v[j + 1]) - v[j];
                EXPECT_LE(std::abs(delta[j]), bound[j].total())
                    << "step " << j << " at (" << x[j].x << ", " << x[j].y << "), evaluator "
                    << static_cast<int>(which);
                worstStep = std::max(worstStep, std::abs(delta[j]) / bound[j].total());
                typicalBound += bound[j].total() / sigma;
                ++steps;
                if (bound[j].cut > 0.0) ++stepsWithCut;
            }
            const double second = std::abs(delta[2] - 0.5 * (delta[1] + delta[3]));
            const double allowed = 4.0 * bound[2].rounding + bound[1].cut + bound[2].cut +
                                   bound[3].cut;
            EXPECT_LE(second, allowed)
                << "boundary at (" << c.point.x << ", " << c.point.y << "), evaluator "
                << static_cast<int>(which) << ": D = " << delta[1] << ", " << delta[2] << ", "
                << delta[3];
            worstSecond = std::max(worstSecond, second / allowed);
        }
    }
    std::printf("  %s: %d steps (%d with a cut kernel), bound ~%.4f sigma per step; worst "
                "|step| / bound = %.3f, worst boundary second difference / allowance = %.3f\n",
                std::string(toString(p.type)).c_str(), steps, stepsWithCut, typicalBound / steps,
                worstStep, worstSecond);
}

INSTANTIATE_TEST_SUITE_P(Modes, NoiseContinuity,
                         ::testing::Values(NoiseType::Anisotropic, NoiseType::Isotropic,
                                           NoiseType::BandLimited),
                         ModeName());

}  // namespace
}  // namespace gabor::test
