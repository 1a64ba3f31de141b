// Gabor noise as a material texture (the GABORTRACE_gabor_noise glTF extension, docs/gltf-
// extension.md): a validated noise definition, where it lives (uv, or the 3D point on the
// surface: docs/surface-noise.md), and the mapping of the noise value to a linear RGB texel.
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
#include "gabor/solid_noise.h"
#include "gabor/surface_noise.h"
#include "texture/color_ramp.h"

namespace gabortrace {

// How texture lookups use the pixel footprint (--texture-filter). None evaluates the noise at
// the hit point only; Analytic convolves each kernel with the footprint's Gaussian (filter.h).
enum class TextureFilter { None, Analytic };

std::string_view toString(TextureFilter filter);
std::optional<TextureFilter> parseTextureFilter(std::string_view name);

// Where the noise is evaluated: the mesh's texture coordinates (2D noise), or the 3D shading
// point, which needs no uv: surface noise (gabor::SurfaceNoise, Lagae et al. 2009), sliced
// solid noise (gabor::SolidNoise::evaluateSliced, Lagae & Drettakis 2011) or plain solid noise
// at the point (gabor::SolidNoise::evaluate, never filtered: a volume has no footprint plane).
enum class NoiseSpace { Uv, Surface, Sliced, Solid };
// The 3D spaces' coordinate system: the mesh's own (the pattern moves with the object) or the
// world's (objects move through a fixed pattern).
enum class NoiseCoordinates { Object, World };
// Where oriented kernels take their direction from in the 3D spaces.
enum class NoiseDirection {
    None,      // not read: isotropic noise, band-limited noise over the whole w0 circle
    Constant,  // NoiseDefinition::direction, in the noise's coordinates
    Tangent,   // the mesh's TANGENT attribute (surface space only)
};

std::string_view toString(NoiseSpace space);
std::string_view toString(NoiseCoordinates coordinates);
// True for the spaces evaluated from the 3D point.
inline bool isVolumetric(NoiseSpace space) {
    return space != NoiseSpace::Uv;
}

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
//  - Height: relief, read only by normalTexture (noise_relief.h): the height field
//    H = height N / sigma, in noise units (so `height` is the bump's height per standard
//    deviation of the noise, in the noise's own units). As a texel (never read) it maps as Range
//    [0, 1] would.
struct NoiseOutput {
    enum class Kind { Colors, Ramp, Range, Height };
    Kind kind = Kind::Colors;
    glm::vec3 colors[2] = {glm::vec3(0.0f), glm::vec3(1.0f)};
    std::vector<ColorRamp::Stop> ramp;
    float range[2] = {0.0f, 1.0f};
    float height = 1.0f;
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
    // The 3D spaces: noise point = scale * (point in `coordinates`).
    NoiseCoordinates coordinates = NoiseCoordinates::Object;
    float scale = 1.0f;  // noise units per object or world unit
    NoiseDirection directionSource = NoiseDirection::None;
    glm::vec3 direction{0.0f};  // NoiseDirection::Constant, in `coordinates`
    NoiseOutput output;
};

// True when kernels of this definition are oriented by a direction (anisotropic noise, and
// band-limited noise with a partial w0 range, in surface space; anisotropic noise in the sliced
// and solid spaces, whose kernels all point along one 3D direction).
bool needsDirection(const NoiseDefinition& definition);

// The shading point a 3D-space noise reads, already in the definition's coordinates (object or
// world) but not yet scaled to noise units. dpdx, dpdy are the point's screen derivatives
// (ray differentials; zero = unfiltered). normal: the front-side shading normal (any length);
// tangent: the mesh's TANGENT there (zero when it has none).
struct NoiseGeometry {
    glm::vec3 p{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    glm::vec3 tangent{0.0f};
    glm::vec3 dpdx{0.0f}, dpdy{0.0f};
};

// Empty when valid; otherwise one line naming the field (as the extension spells it) and
// what is wrong: the noise parameters through gabor::validateParams (and
// gabor::validateSolidParams for the sliced and solid spaces), texCoord, a finite and
// invertible uvToNoise, a finite scale > 0, a finite non-zero direction where one is read (and
// none where none is), output colours and range values finite and in [0, 1], a ramp of at
// least two stops with non-decreasing positions in [0, 1].
std::string validateNoiseDefinition(const NoiseDefinition& definition);

class NoiseTexture {
public:
    // Throws std::invalid_argument with validateNoiseDefinition()'s message.
    explicit NoiseTexture(NoiseDefinition definition);

    const NoiseDefinition& definition() const { return definition_; }
    NoiseSpace space() const { return definition_.space; }
    // The 2D noise of the parameters (what uv space evaluates; its radius() is every space's r).
    const gabor::GaborNoise& noise() const { return noise_; }
    // Standard deviation of the unfiltered noise in its space (gabor::analyticVariance,
    // analyticSurfaceVariance or analyticSolidVariance): the 3-sigma normalisation keeps using
    // it under filtering, so a large footprint fades to the mean.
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
    // The 3D spaces. The noise value N at g (NoiseGeometry: object or world coordinates, as the
    // definition says), scaled to noise units; Analytic filtering convolves it with the pixel
    // filter mapped by the tangent-plane Jacobian of (dpdx, dpdy) (surface and sliced spaces;
    // solid space is never filtered). A bad point (non-finite, zero normal, missing or
    // normal-parallel direction) gives the mean 0.
    float value(const NoiseGeometry& g, TextureFilter filter, float sigmaPixels) const;
    // The gabor::SurfacePoint that value(g, ...) evaluates (noise units).
    gabor::SurfacePoint surfacePoint(const NoiseGeometry& g) const;
    // M = [dpdx.t dpdy.t; dpdx.b dpdy.b] in noise units, (t, b) = gabor::tangentFrame(n): the
    // footprint in the tangent plane (what the footprint AOV measures for the 3D spaces).
    glm::mat2 tangentJacobian(const NoiseGeometry& g) const;

    // The evaluators of the 3D spaces (surface: surface space; solid: sliced and solid spaces),
    // null in the others: for the relief's gradient (noise_relief.h).
    const gabor::SurfaceNoise* surfaceNoise() const { return surface_ ? &*surface_ : nullptr; }
    const gabor::SolidNoise* solidNoise() const { return solid_ ? &*solid_ : nullptr; }
    // Output Height only (else 0): the unfiltered noise's gradient covariance in noise units
    // (uv space: the 2x2 matrix; the 3D spaces: its trace, the same in every tangent frame), what
    // the roughness transfer subtracts the filtered one from.
    const glm::dmat2& unfilteredGradientCovariance() const { return gradientCovariance_; }
    double unfilteredGradientTrace() const { return gradientTrace_; }

    // t = clamp(0.5 + 0.5 N / (3 sigma), 0, 1).
    float normalize(float noiseValue) const;
    // The linear RGB texel at normalised value t (NoiseOutput).
    glm::vec3 map(float t) const;

    // map(normalize(value(...))): what a material reads in place of an image texel.
    glm::vec3 evaluate(glm::vec2 uv, const glm::mat2& uvJacobian, TextureFilter filter,
                       float sigmaPixels) const;
    glm::vec3 evaluate(const NoiseGeometry& g, TextureFilter filter, float sigmaPixels) const;

private:
    NoiseDefinition definition_;
    gabor::GaborNoise noise_;
    std::optional<gabor::SurfaceNoise> surface_;  // surface space
    std::optional<gabor::SolidNoise> solid_;      // sliced and solid spaces
    std::optional<ColorRamp> ramp_;
    double sigma_ = 1.0;
    float inverseThreeSigma_ = 1.0f;
    glm::dmat2 gradientCovariance_{0.0};
    double gradientTrace_ = 0.0;
};

}  // namespace gabortrace
