// The standard normal quantile, and the warp that turns a 2D sample into a draw of the
// Gaussian pixel filter through it: coordinate by coordinate, so that a stratified pair stays
// stratified along x and y (a polar Box-Muller warp keeps strata in radius and angle only).
#pragma once

#include <glm/vec2.hpp>

namespace gabortrace {

// Phi^-1(p), for p in (0, 1), to about 1e-14 (a rational start refined by Halley steps on
// erfc); -inf / +inf at 0 / 1, NaN outside [0, 1].
double inverseNormalCdf(double p);

// (Phi^-1(u.x), Phi^-1(u.y)): a standard normal 2D point, monotone in each coordinate. u in
// [0, 1)^2; u = 0 is moved to the first representable float above it.
glm::vec2 squareToSeparableGaussian(glm::vec2 u);

}  // namespace gabortrace
