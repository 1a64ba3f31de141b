#include "shading/thin_film.h"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/mat3x3.hpp>

namespace gabortrace::thinfilm {
namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr int kMaxHarmonics = 16;

float schlick(float f0, float cosTheta) {
    const float m = 1.0f - cosTheta;
    const float m2 = m * m;
    return f0 + (1.0f - f0) * m2 * m2 * m;
}

float reflectanceAtNormal(float n1, float n2) {
    const float r = (n2 - n1) / (n2 + n1);
    return r * r;
}

// One Gaussian of the fit, transformed: amplitude times the Gaussian's integral, a cosine at its
// centre frequency, damped by its width (phase in radians per metre of path difference).
float gaussianTerm(float amplitude, float centre, float variance, float phase, float shift) {
    return amplitude * std::sqrt(2.0f * kPi * variance) * std::cos(centre * phase + shift) *
           std::exp(-variance * phase * phase);
}

}  // namespace

glm::vec3 sensitivity(float opd, const glm::vec3& shift) {
    // The fit is over wavenumber (per metre); the transform's variable is the path difference in
    // metres. X has a second, blue lobe.
    const float phase = 2.0f * kPi * opd * 1e-9f;
    glm::vec3 xyz(gaussianTerm(5.4856e-13f, 1.6810e6f, 4.3278e9f, phase, shift.x) +
                      gaussianTerm(9.7470e-14f, 2.2399e6f, 4.5282e9f, phase, shift.x),
                  gaussianTerm(4.4201e-13f, 1.7953e6f, 9.3046e9f, phase, shift.y),
                  gaussianTerm(5.2481e-13f, 2.2084e6f, 6.6121e9f, phase, shift.z));
    // The integral of the fitted Y curve (metres): the flat spectrum's Y.
    return xyz / 1.0685e-7f;
}

glm::vec3 xyzToRec709(const glm::vec3& xyz) {
    // Columns (glm is column-major).
    const glm::mat3 m(glm::vec3(3.2404542f, -0.9692660f, 0.0556434f),
                      glm::vec3(-1.5371385f, 1.8760108f, -0.2040259f),
                      glm::vec3(-0.4985314f, 0.0415560f, 1.0572252f));
    return m * xyz;
}

FilmTerms filmTerms(float cosTheta, float filmIor, float thickness, const glm::vec3& baseF0) {
    FilmTerms t;
    const float cos1 = std::clamp(cosTheta, 0.0f, 1.0f);
    const float n2 = std::max(filmIor, 1.0f);
    // Into the film (from air, so no total internal reflection: n2 >= 1).
    const float sin2Sq = (1.0f - cos1 * cos1) / (n2 * n2);
    const float cos2 = std::sqrt(std::max(0.0f, 1.0f - sin2Sq));

    // Air to film: the film is denser, so its reflection from air has no phase shift in the
    // reference's convention and the one from inside the film is shifted by pi.
    const float r12 = schlick(reflectanceAtNormal(1.0f, n2), cos1);
    const float t121 = 1.0f - r12;
    const float phi21 = kPi;

    glm::vec3 phi, cm, r123;
    for (int c = 0; c < 3; ++c) {
        // Film to base, the base's index from its f0 as if it bordered air (1 for f0 = 0; metals
        // get a real index, their extinction unknown from f0).
        const float s = std::sqrt(std::clamp(baseF0[c], 0.0f, 0.9999f));
        const float n3 = (1.0f + s) / (1.0f - s);
        const float r23 = schlick(reflectanceAtNormal(n2, n3), cos2);
        phi[c] = phi21 + (n3 < n2 ? kPi : 0.0f);
        // The Airy series: the incoherent sum is the mean; harmonic m has amplitude
        // (Rs - T121) r123^m.
        const float r123Sq = std::clamp(r12 * r23, 1e-5f, 0.9999f);
        const float rs = t121 * t121 * r23 / (1.0f - r123Sq);
        t.mean[c] = r12 + rs;
        r123[c] = std::sqrt(r123Sq);
        cm[c] = (rs - t121) * r123[c];
    }
    const float opd = 2.0f * n2 * std::max(thickness, 0.0f) * cos2;
    glm::vec3 rgb = t.mean;
    glm::vec3 amplitude = cm;
    // The reference stops at the second harmonic; over a strongly reflecting base at grazing
    // angles r123 nears 0.5 and the third still carries 0.1 (measured against the brute force of
    // tests/shading/thin_film_test.cpp), so the series runs until its amplitudes are below 1e-4.
    for (int m = 1; m <= kMaxHarmonics; ++m) {
        // A pair of Diracs at +-m OPD in the spectrum's Fourier domain: twice the real part.
        const glm::vec3 s = 2.0f * xyzToRec709(sensitivity(m * opd, static_cast<float>(m) * phi));
        rgb += amplitude * s;
        amplitude *= r123;
        if (m >= 2 &&
            std::max({std::abs(amplitude.x), std::abs(amplitude.y), std::abs(amplitude.z)}) < 1e-4f)
            break;
    }
    t.rgb = glm::max(rgb, glm::vec3(0.0f));
    return t;
}

glm::vec3 fresnel(float cosTheta, float filmIor, float thickness, const glm::vec3& baseF0) {
    const float cos1 = std::clamp(cosTheta, 0.0f, 1.0f);
    const glm::vec3 f0 = glm::clamp(baseF0, glm::vec3(0.0f), glm::vec3(1.0f));
    const float m = 1.0f - cos1, m5 = m * m * m * m * m;
    const glm::vec3 base = f0 + (glm::vec3(1.0f) - f0) * m5;
    if (!(thickness > 0.0f)) return base;
    const glm::vec3 film = glm::min(filmTerms(cos1, filmIor, thickness, f0).rgb, glm::vec3(1.0f));
    if (thickness >= kFadeThickness) return film;
    const float x = thickness / kFadeThickness;
    return glm::mix(base, film, x * x * (3.0f - 2.0f * x));
}

}  // namespace gabortrace::thinfilm
