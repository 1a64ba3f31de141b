// Material evaluation at a surface point: the glTF metallic-roughness inputs (factors times
// textures times vertex colour), the ior / specular / clearcoat layers' inputs, opacity for
// the alpha modes, emission, and the normals after normal mapping. The BSDF (bsdf.h) is built
// from what this returns. occlusionTexture is not applied: baked ambient occlusion would darken
// what path tracing already occludes.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/mat2x2.hpp>
#include <glm/vec3.hpp>

#include "geometry/surface.h"
#include "scene/scene.h"
#include "shading/textures.h"

namespace gabortrace {

struct NoiseSlope;  // texture/noise_relief.h

struct ShadingInputs {
    glm::vec3 baseColor{1.0f};
    float opacity = 1.0f;
    float metallic = 1.0f, roughness = 1.0f;
    float specularWeight = 1.0f;  // KHR_materials_specular's specular; 0 in clay shading
    glm::vec3 specularF0{0.04f};  // the dielectric's f0 from the ior and specularColor
    float clearcoat = 0.0f, clearcoatRoughness = 0.0f;
    glm::vec3 clearcoatNormal{0.0f, 0.0f, 1.0f};  // world, unit, on the viewer's side
    // KHR_materials_transmission and _volume: the glass share of the dielectric, whether the
    // surface is a thin sheet (no volume, or thicknessFactor 0), the index of refraction, and
    // the volume's absorption coefficient -ln(attenuationColor) / attenuationDistance (per
    // metre, per channel; 0 without absorption).
    float transmission = 0.0f;
    bool thinWalled = true;
    float ior = 1.5f;
    glm::vec3 absorption{0.0f};
    glm::vec3 sheenColor{0.0f};  // KHR_materials_sheen; 0 = none
    float sheenRoughness = 0.0f;
    // KHR_materials_anisotropy: strength, and the direction (world, unit, in the tangent plane).
    float anisotropy = 0.0f;
    glm::vec3 anisotropyDirection{0.0f};
    // KHR_materials_iridescence: the film's weight (0 = none), index and thickness (nm).
    float iridescence = 0.0f;
    float iridescenceIor = 1.3f;
    float iridescenceThickness = 0.0f;
    bool unlit = false;  // KHR_materials_unlit: baseColor is the radiance, nothing scatters
    glm::vec3 emission{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};  // world, unit, on the viewer's side
    // Relief (docs/relief.md): the trace of the bump slopes' covariance that `normal` carries
    // (the footprint resolved it; > 0 makes the point a facet of a microsurface the integrator
    // weights, shading/relief_microsurface.h), and the share of alpha^2 = roughness^4 that the
    // roughness transfer added (its Beckmann share, BsdfInputs::reliefShare).
    float reliefSlopeVariance = 0.0f;
    float reliefShare = 0.0f;
    // The pixel footprint seen by the noise textures read here (the "footprint" AOVs): the
    // largest major axis of sigma_p * J over them, in noise units and in kernel radii r of
    // that noise. 0 where no noise texture is read.
    float noiseFootprint = 0.0f;
    float noiseFootprintRadii = 0.0f;
};

struct MaterialOptions {
    // Shade every material as Lambert with its base colour (no specular, no metal): a clay
    // view for looking at lighting, and the reference case of the direct-light tests.
    bool diffuseOnly = false;
    // Gabor noise textures (--texture-filter): filtered by the pixel footprint, or evaluated at
    // the hit point only. sigma is the pixel filter's, in pixels (the film's Gaussian).
    TextureFilter textureFilter = TextureFilter::Analytic;
    float filterSigmaPixels = 0.5f;
    // Relief (a height noise on normalTexture) under Analytic filtering: add the slope variance
    // the footprint filtered away to the GGX alpha^2 (docs/relief.md). Off only for experiments
    // (--no-roughness-transfer): filtered bumps then lose the sparkles' energy far away.
    bool roughnessTransfer = true;
};

class MaterialSystem {
public:
    // Both must outlive this object.
    MaterialSystem(const Scene& scene, const TextureStore& textures,
                   const MaterialOptions& options = {});

    // `withFootprint` fills ShadingInputs::noiseFootprint*; only the first hit's is recorded (the
    // footprint AOVs), so deeper path vertices skip its singular value decomposition.
    ShadingInputs evaluate(const SurfacePoint& sp, bool withFootprint = false) const;
    // The shading normal's derivatives per pixel with the relief's change of normal added to
    // the mesh's (geometricDndx, geometricDndy: the vertex normals' own, from the ray
    // differentials), for specular ray differentials: the bumped normal at the point moved by
    // half a pixel each way (its uv by half the uv Jacobian), differenced. The mesh's derivatives
    // unchanged where the material has no relief.
    void shadingNormalDerivatives(const SurfacePoint& sp, glm::vec3 geometricDndx,
                                  glm::vec3 geometricDndy, glm::vec3& dndx, glm::vec3& dndy) const;
    glm::vec3 emission(const SurfacePoint& sp) const;
    // Alpha (factor x texture x vertex colour) at barycentrics, for the intersection filter.
    float opacity(const SurfaceGeometry& geometry, std::uint32_t instance, std::uint32_t primitive,
                  float u, float v) const;

    const Material& material(int index) const;  // -1 (or out of range) = glTF default
    const MaterialOptions& options() const { return options_; }
    bool emissive(int index) const;
    // Whether shading a point of the material reads any image or noise texture (so moving its
    // lookups can change anything).
    bool readsTextures(int index) const;
    // Whether any material of the scene does: without one, ray differentials serve nothing.
    bool anyReadsTextures() const { return anyReadsTextures_; }
    // The emitted radiance of a material without its texture (light selection weights).
    glm::vec3 emissiveFactor(int index) const;

private:
    // `footprint` (optional) records what a noise texture read sees (ShadingInputs).
    glm::vec4 sample(const TextureRef& ref, const SurfacePoint& sp, ColorEncoding enc,
                     ShadingInputs* footprint = nullptr) const;
    // A noise texel (linear RGB, alpha 1); uvJacobian is d(uv)/d(pixel) of the ref's uv set.
    glm::vec4 sampleNoise(const TextureRef& ref, const SurfacePoint& sp,
                          const glm::mat2& uvJacobian, ShadingInputs* footprint) const;
    // The shading normal bent by a tangent-space normal map, or by relief from a height noise
    // (`fallback` where it cannot be). For relief, *variances (when given) receives the slope
    // variances filtered away and kept, scaled by map.scale^2 (NoiseSlope::removedVariance,
    // resolvedVariance), and `footprint` (when given) what the relief's noise sees, as for any
    // noise texture read.
    glm::vec3 mappedNormal(const TextureRef& map, const SurfacePoint& sp, const glm::vec3& fallback,
                           NoiseSlope* variances = nullptr,
                           ShadingInputs* footprint = nullptr) const;
    // The file's tangent frame at `sp` (front side): tangent and bitangent, false where there is
    // none (no TANGENT and no uv derivatives).
    bool tangentFrame(const SurfacePoint& sp, glm::vec3& t, glm::vec3& b) const;

    const Scene& scene_;
    const TextureStore& textures_;
    MaterialOptions options_;
    Material default_;
    bool anyReadsTextures_ = false;
};

}  // namespace gabortrace
