#include "shading/material.h"

#include <algorithm>
#include <cmath>

#include <glm/exponential.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "geometry/ray_differentials.h"
#include "texture/noise_relief.h"

namespace gabortrace {
namespace {

glm::vec2 transformUv(const TextureRef& ref, glm::vec2 uv) {
    const glm::vec3 t = ref.uvTransform * glm::vec3(uv, 1.0f);
    return {t.x, t.y};
}

// d(uv)/d(pixel) of uv set `set` at the shading point, from the ray differentials (zero where
// the integrator has none, which evaluates textures unfiltered).
glm::mat2 uvJacobianAt(const SurfacePoint& sp, int set) {
    return sp.uvJacobian[set & 1];
}

NoiseGeometry noiseGeometry(const SurfacePoint& sp, NoiseCoordinates coordinates) {
    // The file's front side: the pattern must not change with the side a ray sees.
    const glm::vec3 n = sp.frontFacing ? sp.shadingNormal : -sp.shadingNormal;
    NoiseGeometry g;
    if (coordinates == NoiseCoordinates::World) {
        g.p = sp.position + sp.textureShift;
        g.normal = n;
        g.tangent = glm::vec3(sp.tangent);
        g.dpdx = sp.dpdx;
        g.dpdy = sp.dpdy;
        return g;
    }
    const glm::mat3& w = sp.worldToObject;
    g.p = sp.objectPosition + w * sp.textureShift;
    g.tangent = w * glm::vec3(sp.tangent);
    g.dpdx = w * sp.dpdx;
    g.dpdy = w * sp.dpdy;
    // Normals map by the inverse transpose: the cross product of two mapped tangents gives it
    // without inverting w (times det w, whose sign mirroring flips).
    const glm::vec3 helper = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 t = glm::cross(n, helper), b = glm::cross(n, t);
    g.normal = glm::cross(w * t, w * b) * (glm::determinant(w) < 0.0f ? -1.0f : 1.0f);
    return g;
}

void recordFootprint(float axis, const NoiseTexture& noise, ShadingInputs* footprint) {
    if (footprint && std::isfinite(axis) && axis > footprint->noiseFootprint) {
        footprint->noiseFootprint = axis;
        footprint->noiseFootprintRadii = axis / noise.noise().radius();
    }
}

// The slope variances of a relief whose slopes `scale` multiplies.
void scaleVariances(const NoiseSlope& slope, float scale, NoiseSlope& out) {
    out.removedVariance = scale * scale * slope.removedVariance;
    out.resolvedVariance = scale * scale * slope.resolvedVariance;
}

}  // namespace

MaterialSystem::MaterialSystem(const Scene& scene, const TextureStore& textures,
                               const MaterialOptions& options)
    : scene_(scene), textures_(textures), options_(options) {
    for (std::size_t i = 0; i < scene.materials.size(); ++i)
        anyReadsTextures_ = anyReadsTextures_ || readsTextures(static_cast<int>(i));
}

const Material& MaterialSystem::material(int index) const {
    if (index < 0 || static_cast<std::size_t>(index) >= scene_.materials.size()) return default_;
    return scene_.materials[index];
}

glm::vec3 MaterialSystem::emissiveFactor(int index) const {
    const Material& m = material(index);
    return glm::max(m.emissiveFactor * m.emissiveStrength, glm::vec3(0.0f));
}

bool MaterialSystem::emissive(int index) const {
    return glm::length(emissiveFactor(index)) > 0.0f;
}

glm::vec4 MaterialSystem::sample(const TextureRef& ref, const SurfacePoint& sp, ColorEncoding enc,
                                 ShadingInputs* footprint) const {
    if (ref.noise >= 0) return sampleNoise(ref, sp, uvJacobianAt(sp, ref.texCoord & 1), footprint);
    if (!ref.present()) return glm::vec4(1.0f);
    // KHR_texture_transform maps the footprint by its linear part.
    return textures_.lookup(ref.texture, transformUv(ref, sp.uv[ref.texCoord & 1]), enc,
                            glm::mat2(ref.uvTransform) * uvJacobianAt(sp, ref.texCoord & 1));
}

glm::vec4 MaterialSystem::sampleNoise(const TextureRef& ref, const SurfacePoint& sp,
                                      const glm::mat2& uvJacobian, ShadingInputs* footprint) const {
    const NoiseTexture& noise = scene_.noises[static_cast<std::size_t>(ref.noise)];
    const float sigma = options_.filterSigmaPixels;
    if (isVolumetric(noise.space())) {
        const NoiseGeometry g = noiseGeometry(sp, noise.definition().coordinates);
        // In noise units, the tangent-plane Jacobian's major axis (what the filter sees).
        if (footprint)
            recordFootprint(footprintMajorAxis(noise.tangentJacobian(g), sigma), noise, footprint);
        return glm::vec4(noise.evaluate(g, options_.textureFilter, sigma), 1.0f);
    }
    if (footprint)
        recordFootprint(footprintMajorAxis(noise.noiseJacobian(uvJacobian), sigma), noise,
                        footprint);
    return glm::vec4(
        noise.evaluate(sp.uv[ref.texCoord & 1], uvJacobian, options_.textureFilter, sigma), 1.0f);
}

glm::vec3 MaterialSystem::emission(const SurfacePoint& sp) const {
    const Material& m = material(sp.material);
    glm::vec3 e = emissiveFactor(sp.material);
    if (e == glm::vec3(0.0f)) return e;
    if (m.emissiveTexture.present())
        e *= glm::vec3(sample(m.emissiveTexture, sp, ColorEncoding::Srgb));
    return e;
}

float MaterialSystem::opacity(const SurfaceGeometry& geometry, std::uint32_t instance,
                              std::uint32_t primitive, float u, float v) const {
    const int index = geometry.materialOf(instance);
    const Material& m = material(index);
    float a = m.baseColorFactor.a * geometry.colorAt(instance, primitive, u, v).a;
    if (m.baseColorTexture.present()) {
        SurfacePoint sp;
        sp.uv[0] = geometry.uvAt(instance, primitive, 0, u, v);
        sp.uv[1] = geometry.uvAt(instance, primitive, 1, u, v);
        a *= sample(m.baseColorTexture, sp, ColorEncoding::Srgb).a;
    }
    return std::clamp(a, 0.0f, 1.0f);
}

bool MaterialSystem::readsTextures(int index) const {
    const Material& m = material(index);
    for (const TextureRef* ref :
         {&m.baseColorTexture, &m.metallicRoughnessTexture, &m.normalTexture, &m.emissiveTexture,
          &m.specularTexture, &m.specularColorTexture, &m.clearcoatTexture,
          &m.clearcoatRoughnessTexture, &m.clearcoatNormalTexture, &m.transmissionTexture,
          &m.sheenColorTexture, &m.sheenRoughnessTexture, &m.anisotropyTexture,
          &m.iridescenceTexture, &m.iridescenceThicknessTexture}) {
        if (ref->present() || ref->noise >= 0) return true;
    }
    return false;
}

ShadingInputs MaterialSystem::evaluate(const SurfacePoint& sp, bool withFootprint) const {
    const Material& m = material(sp.material);
    ShadingInputs s;
    ShadingInputs* footprint = withFootprint ? &s : nullptr;
    glm::vec4 base = m.baseColorFactor * sp.color;
    if (m.baseColorTexture.present() || m.baseColorTexture.noise >= 0)
        base *= sample(m.baseColorTexture, sp, ColorEncoding::Srgb, footprint);
    s.baseColor = glm::clamp(glm::vec3(base), glm::vec3(0.0f), glm::vec3(1.0f));
    s.opacity = std::clamp(base.a, 0.0f, 1.0f);
    s.metallic = m.metallicFactor;
    s.roughness = m.roughnessFactor;
    if (m.metallicRoughnessTexture.present() || m.metallicRoughnessTexture.noise >= 0) {
        const glm::vec4 mr =
            sample(m.metallicRoughnessTexture, sp, ColorEncoding::Linear, footprint);
        s.roughness *= mr.g;
        s.metallic *= mr.b;
    }
    s.metallic = std::clamp(s.metallic, 0.0f, 1.0f);
    s.roughness = std::clamp(s.roughness, 0.0f, 1.0f);
    if (options_.diffuseOnly) s.metallic = 0.0f;
    s.unlit = m.unlit;
    s.emission = emission(sp);

    // KHR_materials_ior and _specular (fresnel_mix): the f0 colour is clamped per channel
    // before the specular weight applies. ior 1.5 gives 0.04 to the float.
    const double iorRatio = (static_cast<double>(m.ior) - 1.0) / (static_cast<double>(m.ior) + 1.0);
    glm::vec3 specularColor = m.specularColorFactor;
    if (m.specularColorTexture.present() || m.specularColorTexture.noise >= 0)
        specularColor *=
            glm::vec3(sample(m.specularColorTexture, sp, ColorEncoding::Srgb, footprint));
    s.specularF0 =
        glm::min(static_cast<float>(iorRatio * iorRatio) * specularColor, glm::vec3(1.0f));
    float specular = m.specularFactor;
    if (m.specularTexture.present() || m.specularTexture.noise >= 0)
        specular *= sample(m.specularTexture, sp, ColorEncoding::Linear, footprint).a;
    s.specularWeight = options_.diffuseOnly ? 0.0f : std::clamp(specular, 0.0f, 1.0f);

    const bool relief = m.normalTexture.noise >= 0;
    if (m.normalTexture.present() || relief) {
        NoiseSlope variances;
        s.normal = mappedNormal(m.normalTexture, sp, sp.shadingNormal,
                                relief ? &variances : nullptr, footprint);
        s.reliefSlopeVariance = variances.resolvedVariance;
        // The roughness transfer: alpha^2 += trace of the slope covariance filtered away
        // (2 sigma^2 per axis; alpha = roughness^2), that share of the lobe Beckmann (Gaussian
        // slopes, docs/relief.md).
        const float removed = variances.removedVariance;
        if (removed > 0.0f && options_.roughnessTransfer &&
            options_.textureFilter == TextureFilter::Analytic) {
            const float a2 = s.roughness * s.roughness * s.roughness * s.roughness + removed;
            s.roughness = std::min(1.0f, std::sqrt(std::sqrt(a2)));
            s.reliefShare = std::clamp(removed / a2, 0.0f, 1.0f);
        }
    } else {
        s.normal = sp.shadingNormal;
    }

    // KHR_materials_clearcoat: without a clearcoatNormalTexture the coat is not normal mapped,
    // even where the base is.
    float coat = m.clearcoatFactor;
    if (coat > 0.0f && (m.clearcoatTexture.present() || m.clearcoatTexture.noise >= 0))
        coat *= sample(m.clearcoatTexture, sp, ColorEncoding::Linear, footprint).r;
    s.clearcoat = options_.diffuseOnly ? 0.0f : std::clamp(coat, 0.0f, 1.0f);
    if (s.clearcoat > 0.0f) {
        float coatRoughness = m.clearcoatRoughnessFactor;
        if (m.clearcoatRoughnessTexture.present() || m.clearcoatRoughnessTexture.noise >= 0)
            coatRoughness *=
                sample(m.clearcoatRoughnessTexture, sp, ColorEncoding::Linear, footprint).g;
        s.clearcoatRoughness = std::clamp(coatRoughness, 0.0f, 1.0f);
        s.clearcoatNormal = m.clearcoatNormalTexture.present()
                                ? mappedNormal(m.clearcoatNormalTexture, sp, sp.shadingNormal)
                                : sp.shadingNormal;
    }

    // KHR_materials_transmission and _volume. Whether the surface is thin is the material's
    // (thicknessFactor), not per point: a path must enter and leave the volume it refracts into.
    // The thickness texture is for rasterisers, which cannot trace the distance inside.
    float transmission = m.transmissionFactor;
    if (transmission > 0.0f &&
        (m.transmissionTexture.present() || m.transmissionTexture.noise >= 0))
        transmission *= sample(m.transmissionTexture, sp, ColorEncoding::Linear, footprint).r;
    // ior 0 (f0 = 1) reflects everything: nothing is left to transmit.
    s.transmission =
        options_.diffuseOnly || m.ior < 1.0f ? 0.0f : std::clamp(transmission, 0.0f, 1.0f);
    s.thinWalled = !(m.thicknessFactor > 0.0f);
    s.ior = std::max(m.ior, 1.0f);
    if (!s.thinWalled && std::isfinite(m.attenuationDistance))
        s.absorption =
            -glm::log(glm::max(m.attenuationColor, glm::vec3(1e-30f))) / m.attenuationDistance;

    // KHR_materials_sheen.
    glm::vec3 sheenColor = m.sheenColorFactor;
    if (sheenColor != glm::vec3(0.0f) &&
        (m.sheenColorTexture.present() || m.sheenColorTexture.noise >= 0))
        sheenColor *= glm::vec3(sample(m.sheenColorTexture, sp, ColorEncoding::Srgb, footprint));
    s.sheenColor = options_.diffuseOnly ? glm::vec3(0.0f)
                                        : glm::clamp(sheenColor, glm::vec3(0.0f), glm::vec3(1.0f));
    if (s.sheenColor != glm::vec3(0.0f)) {
        float sheenRoughness = m.sheenRoughnessFactor;
        if (m.sheenRoughnessTexture.present() || m.sheenRoughnessTexture.noise >= 0)
            sheenRoughness *=
                sample(m.sheenRoughnessTexture, sp, ColorEncoding::Linear, footprint).a;
        s.sheenRoughness = std::clamp(sheenRoughness, 0.0f, 1.0f);
    }

    // KHR_materials_anisotropy: the direction from the texture's RG (the tangent where there
    // is none), rotated, in the file's tangent frame; the texture's B scales the strength.
    float anisotropy = m.anisotropyStrength;
    glm::vec2 direction(1.0f, 0.0f);
    if (anisotropy > 0.0f && (m.anisotropyTexture.present() || m.anisotropyTexture.noise >= 0)) {
        const glm::vec4 a = sample(m.anisotropyTexture, sp, ColorEncoding::Linear, footprint);
        direction = glm::vec2(a.r, a.g) * 2.0f - glm::vec2(1.0f);
        anisotropy *= a.b;
    }
    glm::vec3 t, b;
    if (!options_.diffuseOnly && anisotropy > 0.0f && glm::length(direction) > 1e-6f &&
        tangentFrame(sp, t, b)) {
        const float c = std::cos(m.anisotropyRotation), si = std::sin(m.anisotropyRotation);
        direction = glm::normalize(
            glm::vec2(c * direction.x - si * direction.y, si * direction.x + c * direction.y));
        s.anisotropy = std::clamp(anisotropy, 0.0f, 1.0f);
        s.anisotropyDirection = glm::normalize(direction.x * t + direction.y * b);
    }

    // KHR_materials_iridescence (a film over the dielectric's and the metal's specular only).
    float iridescence = m.iridescenceFactor;
    if (iridescence > 0.0f && m.iridescenceTexture.present())
        iridescence *= sample(m.iridescenceTexture, sp, ColorEncoding::Linear, footprint).r;
    s.iridescence = options_.diffuseOnly || m.unlit ? 0.0f : std::clamp(iridescence, 0.0f, 1.0f);
    if (s.iridescence > 0.0f) {
        float thickness = m.iridescenceThicknessMaximum;
        if (m.iridescenceThicknessTexture.present()) {
            const float g =
                sample(m.iridescenceThicknessTexture, sp, ColorEncoding::Linear, footprint).g;
            thickness = m.iridescenceThicknessMinimum +
                        (m.iridescenceThicknessMaximum - m.iridescenceThicknessMinimum) * g;
        }
        s.iridescenceThickness = std::max(thickness, 0.0f);
        s.iridescenceIor = m.iridescenceIor;
    }
    return s;
}

bool MaterialSystem::tangentFrame(const SurfacePoint& sp, glm::vec3& t, glm::vec3& b) const {
    const float side = sp.frontFacing ? 1.0f : -1.0f;
    const glm::vec3 n = side * sp.shadingNormal;
    t = glm::vec3(0.0f);
    float w = 1.0f;
    if (sp.tangent != glm::vec4(0.0f)) {
        t = glm::vec3(sp.tangent);
        w = sp.tangent.w;
    } else if (glm::length(sp.dpdu) > 0.0f) {
        // glTF's v runs down the image while the map's +Y is up: +Y is along -dp/dv.
        t = sp.dpdu;
        w = glm::dot(glm::cross(n, t), -sp.dpdv) < 0.0f ? -1.0f : 1.0f;
    }
    t -= n * glm::dot(n, t);
    const float tl = glm::length(t);
    if (!(tl > 1e-12f)) return false;
    t /= tl;
    b = glm::cross(n, t) * w;
    return true;
}

glm::vec3 MaterialSystem::mappedNormal(const TextureRef& map, const SurfacePoint& sp,
                                       const glm::vec3& fallback, NoiseSlope* variances,
                                       ShadingInputs* footprint) const {
    // The tangent frame as the file defines it (front side), then flipped with the
    // surface, so a normal map bumps the same way seen from either side.
    const float side = sp.frontFacing ? 1.0f : -1.0f;
    const glm::vec3 n = side * sp.shadingNormal;
    const NoiseTexture* reliefNoise =
        map.noise >= 0 ? &scene_.noises[static_cast<std::size_t>(map.noise)] : nullptr;
    if (reliefNoise && isVolumetric(reliefNoise->space())) {
        // The 3D spaces: the tangent plane directly, no uv frame (surface and sliced noise need
        // none); the slope comes in the noise's coordinates, made a world vector here.
        const NoiseDefinition& d = reliefNoise->definition();
        const NoiseGeometry g = noiseGeometry(sp, d.coordinates);
        if (footprint)
            recordFootprint(
                footprintMajorAxis(reliefNoise->tangentJacobian(g), options_.filterSigmaPixels),
                *reliefNoise, footprint);
        const NoiseSlope slope = reliefSlope(*reliefNoise, g, options_.textureFilter,
                                             options_.filterSigmaPixels, variances != nullptr);
        glm::vec3 worldSlope = slope.tangent;
        if (d.coordinates == NoiseCoordinates::Object) {
            // A gradient maps by the transpose of world-to-object; over |det|^(1/3) a uniformly
            // scaled object keeps the relief's shape (slopes in noise units per noise unit).
            const glm::mat3& wo = sp.worldToObject;
            const float det = std::abs(glm::determinant(wo));
            worldSlope = glm::transpose(wo) * slope.tangent / std::cbrt(det > 0.0f ? det : 1.0f);
        }
        worldSlope -= n * glm::dot(n, worldSlope);
        const glm::vec3 bumped = bumpedNormal(n, map.scale * worldSlope);
        if (variances) scaleVariances(slope, map.scale, *variances);
        const glm::vec3 mapped = side * bumped;
        return glm::dot(mapped, sp.geometricNormal) > 0.0f ? mapped : fallback;
    }
    glm::vec3 t, b;
    if (!tangentFrame(sp, t, b)) return fallback;
    glm::vec3 tn;
    if (reliefNoise) {
        // uv space, as a normal map: +X along +u, +Y (b) along -v, so the tangent-space normal
        // of the height field is (-dH/du, +dH/dv, 1). Mirrored uvs flip b with w, as for a map.
        const int set = map.texCoord & 1;
        if (footprint)
            recordFootprint(footprintMajorAxis(reliefNoise->noiseJacobian(uvJacobianAt(sp, set)),
                                               options_.filterSigmaPixels),
                            *reliefNoise, footprint);
        const NoiseSlope slope =
            reliefSlope(*reliefNoise, sp.uv[set], uvJacobianAt(sp, set), options_.textureFilter,
                        options_.filterSigmaPixels, variances != nullptr);
        tn = glm::vec3(-slope.uv.x, slope.uv.y, 1.0f);
        if (variances) scaleVariances(slope, map.scale, *variances);
    } else {
        tn = glm::vec3(sample(map, sp, ColorEncoding::Linear)) * 2.0f - glm::vec3(1.0f);
    }
    tn.x *= map.scale;
    tn.y *= map.scale;
    glm::vec3 mapped = tn.x * t + tn.y * b + tn.z * n;
    const float ml = glm::length(mapped);
    if (!(ml > 1e-12f && std::isfinite(ml))) return fallback;
    mapped = side * mapped / ml;
    // Keep the viewer-side convention of the geometry.
    return glm::dot(mapped, sp.geometricNormal) > 0.0f ? mapped : fallback;
}

void MaterialSystem::shadingNormalDerivatives(const SurfacePoint& sp, glm::vec3 geometricDndx,
                                              glm::vec3 geometricDndy, glm::vec3& dndx,
                                              glm::vec3& dndy) const {
    dndx = geometricDndx;
    dndy = geometricDndy;
    const Material& m = material(sp.material);
    if (m.normalTexture.noise < 0) return;
    // The relief's own change: the bumped normal half a pixel either way with the mesh's normal
    // held fixed (its change is the geometric term), a central difference over one pixel.
    auto bumpedAt = [&](glm::vec2 pixels) {
        SurfacePoint q = sp;
        moveTextureLookups(q, pixels);
        return mappedNormal(m.normalTexture, q, sp.shadingNormal);
    };
    const glm::vec3 ddx = bumpedAt({0.5f, 0.0f}) - bumpedAt({-0.5f, 0.0f});
    const glm::vec3 ddy = bumpedAt({0.0f, 0.5f}) - bumpedAt({0.0f, -0.5f});
    auto finite3 = [](glm::vec3 v) {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    if (finite3(ddx) && finite3(ddy)) {
        dndx += ddx;
        dndy += ddy;
    }
}

}  // namespace gabortrace
