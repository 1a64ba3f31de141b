// The standard normal quantile, and the warp that turns a 2D sample into a draw of the
// Gaussian pixel filter through it: coordinate by coordinate, so that a stratified pair stays
// stratified along x and y (a polar Box-Muller warp keeps strata in radius and angle only).
#pragma once

#include <glm/vec2.hpp>

namespace gabortrace {

// Phi^-1(p), for p in (0, 1), to about 1e-14 (a rational start refined by Halley steps on
// erfc); -inf / +inf at 0 / 1, NaN outside [0, 1].
double inverseNormalCdf(double p);

// Phi^-1(u) in single precision for the camera's hot path: sqrt(2) erfinv(2u - 1) by Giles's
// polynomials in w = -log(4u(1 - u)) ("Approximating the erfinv function", GPU Computing Gems,
// 2011), one log and nine multiply-adds (the double version's erfc dominated a render's CPU
// time on simple scenes). Within 3e-7 |x| + 1e-6 of inverseNormalCdf for u in [2^-24, 1 - 2^-24].
float fastInverseNormalCdf(float u);

// (Phi^-1(u.x), Phi^-1(u.y)) by fastInverseNormalCdf: a standard normal 2D point, monotone in
// each coordinate. u in [0, 1)^2; u = 0 is moved to 2^-25 (about -5.5 sigma).
glm::vec2 squareToSeparableGaussian(glm::vec2 u);

}  // namespace gabortrace
