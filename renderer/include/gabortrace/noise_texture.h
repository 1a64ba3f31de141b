// Gabor noise as a material texture (the GABORTRACE_gabor_noise glTF extension, docs/gltf-
// extension.md): a validated noise definition, the map from a mesh's uv to noise space, and
// the mapping of the noise value to the linear RGB texel that stands in for an image's.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat2x2.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "gabor/noise.h"
#include "gabor/params.h"
#include "gabortrace/color_ramp.h"

namespace gabortrace {

// How texture lookups use the pixel footprint (--texture-filter). None evaluates the noise at
// the hit point only; Analytic convolves each kernel with the footprint's Gaussian (filter.h).
enum class TextureFilter { None, Analytic };

std::string_view toString(TextureFilter filter);
std::optional<TextureFilter> parseTextureFilter(std::string_view name);

// Where the noise is evaluated. Only the mesh's texture coordinates today; surface, sliced and
// solid noise (gabor/surface_noise.h, solid_noise.h) will join as further values.
enum class NoiseSpace { Uv };

// From the noise value to the texel. Each kind reads the normalised value
// t = clamp(0.5 + 0.5 N / (3 sigma), 0, 1), sigma the unfiltered noise's standard deviation,
// so t = 0 at N = -3 sigma and 1 at +3 sigma:
//  - Colors: colors[0] + t (colors[1] - colors[0]), linear RGB.
//  - Ramp: the piecewise-linear ramp at t, its stops' colours linear RGB (ColorRamp is used
//    as a plain interpolator here; its stops are not sRGB-encoded as elsewhere).
//  - Range: the grey texel (v, v, v), v = range[0] + t (range[1] - range[0]).
// Colors and Range are affine in N between -3 sigma and +3 sigma, so mapping the filtered
// noise equals filtering the mapped noise wherever the clamp is inactive (all but about 0.3%
// of the values of Gaussian noise, fewer after filtering, which only shrinks the variance).
// A ramp is not linear: ramp(filtered N) only approximates the filtered ramp.
struct NoiseOutput {
    enum class Kind { Colors, Ramp, Range };
    Kind kind = Kind::Colors;
    glm::vec3 colors[2] = {glm::vec3(0.0f), glm::vec3(1.0f)};
    std::vector<ColorRamp::Stop> ramp;
    float range[2] = {0.0f, 1.0f};
};

std::string_view toString(NoiseOutput::Kind kind);

// Everything a definition says, before validation.
struct NoiseDefinition {
    std::string name;
    gabor::GaborParams params;
    NoiseSpace space = NoiseSpace::Uv;
    int texCoord = 0;  // TEXCOORD_n the noise reads; 0 or 1 (the loader keeps two sets)
    // uv -> noise units, affine, for column vectors (u, v, 1): the definition's uvScale after
    // its uvTransform.
    glm::mat3 uvToNoise{1.0f};
    NoiseOutput output;
};

// Empty when valid; otherwise one line naming the field (as the extension spells it) and
// what is wrong: the noise parameters through gabor::validateParams, texCoord, a finite and
// invertible uvToNoise, output colours and range values finite and in [0, 1], a ramp of at
// least two stops with non-decreasing positions in [0, 1].
std::string validateNoiseDefinition(const NoiseDefinition& definition);

class NoiseTexture {
public:
    // Throws std::invalid_argument with validateNoiseDefinition()'s message.
    explicit NoiseTexture(NoiseDefinition definition);

    const NoiseDefinition& definition() const { return definition_; }
    const gabor::GaborNoise& noise() const { return noise_; }
    // Standard deviation of the unfiltered noise (gabor::analyticVariance): the 3-sigma
    // normalisation keeps using it under filtering, so a large footprint fades to the mean.
    double sigma() const { return sigma_; }

    glm::vec2 noisePoint(glm::vec2 uv) const;
    // d(noise)/d(pixel) = (linear part of uvToNoise) * d(uv)/d(pixel).
    glm::mat2 noiseJacobian(const glm::mat2& uvJacobian) const;

    // The noise value N at uv. uvJacobian is d(uv)/d(pixel) (columns d(uv)/dpx, d(uv)/dpy);
    // with Analytic filtering the noise is convolved with the pixel filter (a Gaussian of
    // sigmaPixels) mapped through it, and a zero Jacobian gives the unfiltered value exactly.
    // Non-finite uv gives the mean, 0.
    float value(glm::vec2 uv, const glm::mat2& uvJacobian, TextureFilter filter,
                float sigmaPixels) const;
    // t = clamp(0.5 + 0.5 N / (3 sigma), 0, 1).
    float normalize(float noiseValue) const;
    // The linear RGB texel at normalised value t (NoiseOutput).
    glm::vec3 map(float t) const;

    // map(normalize(value(...))): what a material reads in place of an image texel.
    glm::vec3 evaluate(glm::vec2 uv, const glm::mat2& uvJacobian, TextureFilter filter,
                       float sigmaPixels) const;

private:
    NoiseDefinition definition_;
    gabor::GaborNoise noise_;
    std::optional<ColorRamp> ramp_;
    double sigma_ = 1.0;
    float inverseThreeSigma_ = 1.0f;
};

}  // namespace gabortrace
