// KHR_materials_iridescence's thin-film Fresnel: a dielectric film of a given index and thickness
// over the base, whose two interfaces interfere (Belcour and Barla 2017, as the extension's
// reference writes it: Schlick reflectances at both interfaces, the Airy series in harmonics of the
// interference phase, each integrated over the spectrum in closed form by Gaussian fits of the CIE
// XYZ curves; the reference keeps two harmonics, this sums until they are negligible).
#pragma once

#include <glm/vec3.hpp>

namespace gabortrace::thinfilm {

// Below this thickness (nm) the film fades into the base's own Fresnel (smoothstep), so that a
// film of thickness 0 is no film at all: the reference's Schlick interfaces would still reflect
// at grazing angles there.
inline constexpr float kFadeThickness = 30.0f;

// CIE XYZ of the cosine spectrum cos(2 pi opd / lambda + shift) (opd in nm), normalised so that
// the flat spectrum 1 would be (1, 1, 1): the Fourier transform of the colour matching functions,
// one phase shift per component (the reference's shortcut: X, Y and Z take the R, G and B
// channels' phases).
glm::vec3 sensitivity(float opd, const glm::vec3& shift);

// The film's Fresnel reflectance at cos(theta) (> 0) from air, over a base of normal-incidence
// reflectance baseF0 (per channel, the base index inferred as (1 + sqrt f0) / (1 - sqrt f0)),
// in linear Rec.709, each channel in [0, 1]. The mean over the interference phase is kept as it
// is and only the oscillating part is converted from XYZ, as the reference does, so a film too
// thick to show colours reflects the base's grey mean.
glm::vec3 fresnel(float cosTheta, float filmIor, float thickness, const glm::vec3& baseF0);

// The reference without the fade (for the tests): the mean over the interference phase (C0, per
// channel), and the reflectance, mean plus the Rec.709 of the harmonics, at least 0.
struct FilmTerms {
    glm::vec3 mean{0.0f};
    glm::vec3 rgb{0.0f};
};
FilmTerms filmTerms(float cosTheta, float filmIor, float thickness, const glm::vec3& baseF0);

// XYZ to linear Rec.709 (D65 primaries), the reference's matrix.
glm::vec3 xyzToRec709(const glm::vec3& xyz);

}  // namespace gabortrace::thinfilm
