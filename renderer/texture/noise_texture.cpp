#include "texture/noise_texture.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "gabor/filter.h"
#include "gabor/gradient_statistics.h"
#include "gabor/solid_noise.h"
#include "gabor/statistics.h"
#include "gabor/surface_geometry.h"
#include "gabor/surface_noise.h"

namespace gabortrace {
namespace {

bool finite(double v) {
    return std::isfinite(v);
}

bool unitInterval(double v) {
    return finite(v) && v >= 0.0 && v <= 1.0;
}

// The first problem with the colour, or empty.
std::string checkColor(const glm::vec3& c, const std::string& field) {
    for (int k = 0; k < 3; ++k)
        if (!unitInterval(c[k]))
            return fmt::format("{}[{}]: must be finite and in [0, 1] (got {})", field, k, c[k]);
    return {};
}

std::string checkParams(const gabor::GaborParams& p) {
    using gabor::NoiseType;
    if (!finite(p.K) || p.K <= 0.0) return fmt::format("K: must be finite and > 0 (got {})", p.K);
    if (!finite(p.a) || p.a <= 0.0) return fmt::format("a: must be finite and > 0 (got {})", p.a);
    if (p.a < 1e-6 || p.a > 1e6) return fmt::format("a: must lie in [1e-6, 1e6] (got {})", p.a);
    if (p.impulsesPerKernel < 1 || p.impulsesPerKernel > gabor::kMaxImpulsesPerKernel)
        return fmt::format("impulses: must be an integer in [1, {}] (got {})",
                           gabor::kMaxImpulsesPerKernel, p.impulsesPerKernel);
    if (!finite(p.F0) || p.F0 < 0.0)
        return fmt::format("F0: must be finite and >= 0 (got {})", p.F0);
    if (!finite(p.w0)) return fmt::format("w0: must be finite (got {})", p.w0);
    if (!finite(p.F0Min) || p.F0Min < 0.0)
        return fmt::format("F0Range[0]: must be finite and >= 0 (got {})", p.F0Min);
    if (!finite(p.F0Max) || p.F0Max < 0.0)
        return fmt::format("F0Range[1]: must be finite and >= 0 (got {})", p.F0Max);
    if (p.F0Min > p.F0Max) return fmt::format("F0Range: min {} exceeds max {}", p.F0Min, p.F0Max);
    if (!finite(p.w0Min)) return fmt::format("w0Range[0]: must be finite (got {})", p.w0Min);
    if (!finite(p.w0Max)) return fmt::format("w0Range[1]: must be finite (got {})", p.w0Max);
    if (p.w0Min > p.w0Max) return fmt::format("w0Range: min {} exceeds max {}", p.w0Min, p.w0Max);
    // The library's own check stays the authority (the checks above only name fields the way
    // the extension spells them).
    if (std::string m = gabor::validateParams(p); !m.empty()) return m;
    return {};
}

std::string checkOutput(const NoiseOutput& o) {
    switch (o.kind) {
        case NoiseOutput::Kind::Colors:
            for (int k = 0; k < 2; ++k)
                if (std::string m = checkColor(o.colors[k], fmt::format("output.colors[{}]", k));
                    !m.empty())
                    return m;
            return {};
        case NoiseOutput::Kind::Ramp:
            if (o.ramp.size() < 2)
                return fmt::format("output.ramp: needs at least 2 stops (got {})", o.ramp.size());
            for (std::size_t i = 0; i < o.ramp.size(); ++i) {
                const float t = o.ramp[i].position;
                if (!unitInterval(t))
                    return fmt::format(
                        "output.ramp[{}][0]: position must be finite and in "
                        "[0, 1] (got {})",
                        i, t);
                if (i > 0 && t < o.ramp[i - 1].position)
                    return fmt::format(
                        "output.ramp[{}][0]: position {} is below the previous "
                        "stop's {}",
                        i, t, o.ramp[i - 1].position);
                if (std::string m =
                        checkColor(o.ramp[i].color, fmt::format("output.ramp[{}][1]", i));
                    !m.empty())
                    return m;
            }
            return {};
        case NoiseOutput::Kind::Range:
            for (int k = 0; k < 2; ++k)
                if (!unitInterval(o.range[k]))
                    return fmt::format("output.range[{}]: must be finite and in [0, 1] (got {})", k,
                                       o.range[k]);
            return {};
        case NoiseOutput::Kind::Height:
            // Past 1e6 noise units per sigma every slope is a wall; the bound keeps squares finite.
            if (!finite(o.height) || !(o.height > 0.0f) || o.height > 1e6f)
                return fmt::format("output.height: must be finite and in (0, 1e6] (got {})",
                                   o.height);
            return {};
    }
    return "output: unknown kind";
}

const NoiseDefinition& validated(const NoiseDefinition& d) {
    if (std::string m = validateNoiseDefinition(d); !m.empty()) throw std::invalid_argument(m);
    return d;
}

glm::mat2 linearPart(const glm::mat3& m) {
    return glm::mat2(glm::vec2(m[0]), glm::vec2(m[1]));
}

// As gabor's surface noise decides (SurfaceNoise::usesDirection): a w0 range short of the
// whole circle orients band-limited kernels from the direction field.
bool partialCircle(const gabor::GaborParams& p) {
    return p.w0Max - p.w0Min < 2.0 * 3.14159265358979323846 * (1.0 - 1e-12);
}

gabor::SolidParams solidParams(const NoiseDefinition& d) {
    gabor::SolidParams sp;
    sp.noise = d.params;
    if (d.directionSource == NoiseDirection::Constant) sp.direction = glm::dvec3(d.direction);
    return sp;
}

std::string checkSpace(const NoiseDefinition& d) {
    if (!isVolumetric(d.space)) {
        if (d.directionSource != NoiseDirection::None)
            return "direction: applies only to the surface, sliced and solid spaces";
        return {};
    }
    if (!finite(d.scale) || !(d.scale > 0.0f))
        return fmt::format("scale: must be finite and > 0 (got {})", d.scale);
    const bool needs = needsDirection(d);
    if (needs && d.directionSource == NoiseDirection::None)
        return fmt::format(
            "direction: missing (required by {} noise in {} space: a vector "
            "[x, y, z]{})",
            gabor::toString(d.params.type), toString(d.space),
            d.space == NoiseSpace::Surface ? " or \"tangent\"" : "");
    if (!needs && d.directionSource != NoiseDirection::None)
        return fmt::format(
            "direction: not read by {} noise in {} space (only oriented kernels "
            "use one)",
            gabor::toString(d.params.type), toString(d.space));
    if (d.directionSource == NoiseDirection::Tangent && d.space != NoiseSpace::Surface)
        return fmt::format(
            "direction: \"tangent\" applies only to surface space ({} noise "
            "points every kernel along one constant 3D direction)",
            toString(d.space));
    if (d.directionSource == NoiseDirection::Constant) {
        const glm::vec3& v = d.direction;
        const float len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
        if (!finite(len) || !(len > 0.0f))
            return fmt::format("direction: must be finite and non-zero (got [{}, {}, {}])", v.x,
                               v.y, v.z);
    }
    if (d.space != NoiseSpace::Surface) {
        if (d.params.type == gabor::NoiseType::BandLimited && partialCircle(d.params))
            return fmt::format(
                "w0Range: {} noise draws its kernel directions over the whole "
                "sphere, so the range must span 2 pi (got [{}, {}])",
                toString(d.space), d.params.w0Min, d.params.w0Max);
        if (std::string m = gabor::validateSolidParams(solidParams(d)); !m.empty()) return m;
    }
    return {};
}

}  // namespace

bool needsDirection(const NoiseDefinition& d) {
    using gabor::NoiseType;
    switch (d.space) {
        case NoiseSpace::Uv:
            return false;
        case NoiseSpace::Surface:
            return d.params.type == NoiseType::Anisotropic ||
                   (d.params.type == NoiseType::BandLimited && partialCircle(d.params));
        case NoiseSpace::Sliced:
        case NoiseSpace::Solid:
            return d.params.type == NoiseType::Anisotropic;
    }
    return false;
}

std::string_view toString(NoiseSpace space) {
    switch (space) {
        case NoiseSpace::Uv:
            return "uv";
        case NoiseSpace::Surface:
            return "surface";
        case NoiseSpace::Sliced:
            return "sliced";
        case NoiseSpace::Solid:
            return "solid";
    }
    return "unknown";
}

std::string_view toString(NoiseCoordinates coordinates) {
    return coordinates == NoiseCoordinates::Object ? "object" : "world";
}

std::string_view toString(TextureFilter filter) {
    return filter == TextureFilter::None ? "none" : "analytic";
}

std::optional<TextureFilter> parseTextureFilter(std::string_view name) {
    if (name == "none") return TextureFilter::None;
    if (name == "analytic") return TextureFilter::Analytic;
    return std::nullopt;
}

std::string_view toString(NoiseOutput::Kind kind) {
    switch (kind) {
        case NoiseOutput::Kind::Colors:
            return "colors";
        case NoiseOutput::Kind::Ramp:
            return "ramp";
        case NoiseOutput::Kind::Range:
            return "range";
        case NoiseOutput::Kind::Height:
            return "height";
    }
    return "unknown";
}

std::string validateNoiseDefinition(const NoiseDefinition& d) {
    if (std::string m = checkParams(d.params); !m.empty()) return m;
    if (d.texCoord < 0 || d.texCoord > 1)
        return fmt::format("texCoord: must be 0 or 1 (got {})", d.texCoord);
    if (std::string m = checkSpace(d); !m.empty()) return m;
    const glm::mat3& m = d.uvToNoise;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            if (!finite(m[c][r]))
                return "uvTransform: the uv-to-noise map (uvScale after uvTransform) must be "
                       "finite";
    if (m[0][2] != 0.0f || m[1][2] != 0.0f || m[2][2] != 1.0f)
        return "uvTransform: the uv-to-noise map must be affine (last row 0 0 1)";
    const double det =
        static_cast<double>(m[0][0]) * m[1][1] - static_cast<double>(m[1][0]) * m[0][1];
    if (!(std::abs(det) > 0.0) || !finite(det))
        return "uvTransform: the uv-to-noise map (uvScale after uvTransform) must be invertible";
    return checkOutput(d.output);
}

NoiseTexture::NoiseTexture(NoiseDefinition definition)
    : definition_(std::move(definition)), noise_(validated(definition_).params) {
    if (definition_.output.kind == NoiseOutput::Kind::Ramp) ramp_.emplace(definition_.output.ramp);
    switch (definition_.space) {
        case NoiseSpace::Uv:
            sigma_ = std::sqrt(gabor::analyticVariance(definition_.params));
            break;
        case NoiseSpace::Surface:
            surface_.emplace(definition_.params);
            // needsDirection() mirrors the library's rule; a disagreement would silently give
            // the mean everywhere (no direction) or ignore the one given.
            if (surface_->usesDirection() != needsDirection(definition_))
                throw std::invalid_argument(
                    "direction: the definition and gabor::SurfaceNoise "
                    "disagree on whether a direction is read");
            sigma_ = std::sqrt(gabor::analyticSurfaceVariance(definition_.params));
            break;
        case NoiseSpace::Sliced:
        case NoiseSpace::Solid:
            solid_.emplace(solidParams(definition_));
            sigma_ = std::sqrt(gabor::analyticSolidVariance(solid_->params()));
            break;
    }
    inverseThreeSigma_ = static_cast<float>(1.0 / (3.0 * sigma_));
    if (definition_.output.kind == NoiseOutput::Kind::Height) {
        // The unfiltered covariance's trace is the same in every tangent frame and, for surface
        // noise, on every plane: any normal and any in-plane field give it.
        const glm::dvec3 n(0.0, 0.0, 1.0), zero(0.0), direction(1.0, 0.0, 0.0);
        switch (definition_.space) {
            case NoiseSpace::Uv:
                gradientCovariance_ = gabor::analyticGradientCovariance(definition_.params);
                gradientTrace_ = gradientCovariance_[0][0] + gradientCovariance_[1][1];
                break;
            case NoiseSpace::Surface: {
                const glm::dmat3 c = gabor::analyticSurfaceGradientCovariance(
                    definition_.params, n, direction, zero, zero);
                gradientTrace_ = c[0][0] + c[1][1] + c[2][2];
                break;
            }
            case NoiseSpace::Sliced:
            case NoiseSpace::Solid: {
                // Sliced noise on a plane whose normal is perpendicular to the constant
                // direction would differ from one along it; the trace over a plane normal to z is
                // what the transfer uses (sliced noise takes no transfer per hit, see
                // noise_relief.h), recorded for the tests and the docs' figures.
                const glm::dmat3 c =
                    gabor::analyticSlicedGradientCovariance(solid_->params(), n, zero, zero);
                gradientTrace_ = c[0][0] + c[1][1] + c[2][2];
                break;
            }
        }
    }
}

glm::vec2 NoiseTexture::noisePoint(glm::vec2 uv) const {
    const glm::vec3 x = definition_.uvToNoise * glm::vec3(uv, 1.0f);
    return {x.x, x.y};
}

glm::mat2 NoiseTexture::noiseJacobian(const glm::mat2& uvJacobian) const {
    return linearPart(definition_.uvToNoise) * uvJacobian;
}

float NoiseTexture::value(glm::vec2 uv, const glm::mat2& uvJacobian, TextureFilter filter,
                          float sigmaPixels) const {
    const glm::vec2 x = noisePoint(uv);
    if (!std::isfinite(x.x) || !std::isfinite(x.y)) return 0.0f;
    if (filter == TextureFilter::None) return noise_.evaluate(x);
    return gabor::evaluateFiltered(noise_, x, noiseJacobian(uvJacobian), sigmaPixels);
}

gabor::SurfacePoint NoiseTexture::surfacePoint(const NoiseGeometry& g) const {
    gabor::SurfacePoint s;
    s.p = definition_.scale * g.p;
    s.n = g.normal;
    if (definition_.directionSource == NoiseDirection::Constant)
        s.direction = definition_.direction;
    else if (definition_.directionSource == NoiseDirection::Tangent)
        s.direction = g.tangent;
    return s;
}

glm::mat2 NoiseTexture::tangentJacobian(const NoiseGeometry& g) const {
    const float len = glm::length(g.normal);
    if (!(len > 0.0f) || !std::isfinite(len)) return glm::mat2(0.0f);
    return gabor::tangentJacobian(gabor::tangentFrame(g.normal / len), definition_.scale * g.dpdx,
                                  definition_.scale * g.dpdy);
}

float NoiseTexture::value(const NoiseGeometry& g, TextureFilter filter, float sigmaPixels) const {
    const gabor::SurfacePoint s = surfacePoint(g);
    gabor::FilterOptions options;
    options.sigmaPixels = sigmaPixels;
    const glm::vec3 dpdx = definition_.scale * g.dpdx, dpdy = definition_.scale * g.dpdy;
    switch (definition_.space) {
        case NoiseSpace::Uv:
            return 0.0f;  // a uv noise has no 3D point
        case NoiseSpace::Surface:
            return filter == TextureFilter::None
                       ? surface_->evaluate(s)
                       : surface_->evaluateFiltered(s, dpdx, dpdy, options);
        case NoiseSpace::Sliced:
            // A zero footprint gives solid_->evaluate(p) exactly (solid_noise.h).
            return filter == TextureFilter::None
                       ? solid_->evaluateSliced(s, glm::vec3(0.0f), glm::vec3(0.0f), options)
                       : solid_->evaluateSliced(s, dpdx, dpdy, options);
        case NoiseSpace::Solid:
            return solid_->evaluate(s.p);
    }
    return 0.0f;
}

glm::vec3 NoiseTexture::evaluate(const NoiseGeometry& g, TextureFilter filter,
                                 float sigmaPixels) const {
    return map(normalize(value(g, filter, sigmaPixels)));
}

float NoiseTexture::normalize(float noiseValue) const {
    const float t = 0.5f + 0.5f * noiseValue * inverseThreeSigma_;
    if (!(t >= 0.0f)) return 0.0f;  // also NaN
    return std::min(t, 1.0f);
}

glm::vec3 NoiseTexture::map(float t) const {
    const NoiseOutput& o = definition_.output;
    switch (o.kind) {
        case NoiseOutput::Kind::Colors:
            return o.colors[0] + t * (o.colors[1] - o.colors[0]);
        case NoiseOutput::Kind::Ramp:
            return (*ramp_)(t);
        case NoiseOutput::Kind::Range:
            return glm::vec3(o.range[0] + t * (o.range[1] - o.range[0]));
        case NoiseOutput::Kind::Height:
            return glm::vec3(t);
    }
    return glm::vec3(0.0f);
}

glm::vec3 NoiseTexture::evaluate(glm::vec2 uv, const glm::mat2& uvJacobian, TextureFilter filter,
                                 float sigmaPixels) const {
    return map(normalize(value(uv, uvJacobian, filter, sigmaPixels)));
}

}  // namespace gabortrace
