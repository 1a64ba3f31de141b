// The glTF 2.0 metallic-roughness BSDF (spec appendix B): a GGX specular lobe with
// height-correlated Smith masking and Schlick Fresnel, over Lambert diffuse for the
// dielectric (f0 = 0.04) and tinted by the base colour for the metal, mixed by metallic.
// KHR_materials_ior and _specular set the dielectric's f0 colour and weight (fresnel_mix);
// KHR_materials_clearcoat puts a dielectric coat (f0 = 0.04, its own roughness and normal)
// over all of it (fresnel_coat). KHR_materials_transmission mixes the dielectric with a glass
// lobe (bsdf_transmission.h) by its weight; only that lobe reaches below the surface (wi.z < 0).
// KHR_materials_sheen lays a Charlie sheen (bsdf_sheen.h) between the coat and the rest, which it
// scales by min(1 - max(sheenColor) E_sheen(wo), 1 - max(sheenColor) E_sheen(wi)), as the
// specification's albedo scaling; the cosine lobe samples it. KHR_materials_iridescence mixes a
// thin-film Fresnel (thin_film.h) into the dielectric layer's and the metal's, by its weight.
//
// Relief's transferred roughness makes a share of the specular lobe Beckmann (BsdfInputs).
//
// Two departures from appendix B, both so that a white material conserves energy (the
// furnace test): the energy single-scattering GGX loses at high roughness is put back
// by a Kulla-Conty multiple-scattering lobe (2017), and the dielectric's diffuse base is
// weighted by 1 - E_spec (albedo scaling, reciprocal form) instead of 1 - F(v.h), which
// appendix B itself notes is an approximation. The coat is layered the same way, by its
// directional albedo E_coat rather than the reference's F(n.v): the diffuse base by the
// reciprocal product over both directions (exact energy), the specular lobes by
// 1 - max(E_coat(wo), E_coat(wi)) (reciprocal, and exact where a lobe is narrow), and what that
// takes from the metal's broad lobes returned by a reciprocal compensation lobe. Directions
// are in the shading frame: +z is the shading normal, and wo.z > 0 (the caller flips the frame
// to face the viewer).
#pragma once

#include <array>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "sampling/sampling.h"
#include "shading/bsdf_transmission.h"
#include "shading/ggx_tables.h"

namespace gabortrace {

// Roughness below this maps to alpha = kMinAlpha: the lobe stays a (very narrow) GGX
// lobe instead of a delta, which keeps one code path and finite densities.
inline constexpr float kMinAlpha = 1e-3f;

// GGX pieces on their own, for tests and for the tables.
namespace ggx {
float alphaFromRoughness(float roughness);
float ndf(float cosThetaH, float alpha);                                       // D(h)
float lambda(float cosTheta, float alpha);                                     // Smith Lambda
glm::vec3 sampleVisibleNormal(const glm::vec3& wo, float alpha, glm::vec2 u);  // Heitz 2018
float reflectionPdf(const glm::vec3& wo, const glm::vec3& wi, float alpha);    // of wi
// Anisotropic GGX (KHR_materials_anisotropy), in a frame whose x has roughness alphaX.
float ndf(const glm::vec3& h, float alphaX, float alphaY);
float lambda(const glm::vec3& w, float alphaX, float alphaY);
glm::vec3 sampleVisibleNormal(const glm::vec3& wo, float alphaX, float alphaY, glm::vec2 u);
float reflectionPdf(const glm::vec3& wo, const glm::vec3& wi, float alphaX, float alphaY);
// Directional albedo of the single-scattering lobe with F = f0 + (1 - f0)(1 - v.h)^5
// (tabulated once, bilinear in cos(theta_o) and roughness), and its cosine-weighted mean.
float directionalAlbedo(float cosThetaO, float roughness, float f0);
float averageAlbedo(float roughness, float f0);
// The share of a specular lobe's samples best drawn from the visible normals (the rest from
// the cosine lobe): the mixture weight that minimises the variance of f cos / pdf, tabulated
// in cos(theta_o) and roughness for a white metal (with its compensation lobe) and for the
// dielectric layer. Near 1 for smooth lobes; near 0 at high roughness, where f cos is close
// to a cosine and visible normals waste samples below the horizon.
float visibleNormalShare(float cosThetaO, float roughness, bool metal);
}  // namespace ggx

struct BsdfSample {
    glm::vec3 wi{0.0f};
    glm::vec3 weight{0.0f};  // f * cos(theta_i) / pdf
    float pdf = 0.0f;
    bool valid = false;
};

// The inputs of the layered BSDF; the defaults are plain glTF.
struct BsdfInputs {
    glm::vec3 baseColor{1.0f};
    float metallic = 1.0f, roughness = 1.0f;
    // KHR_materials_specular's specular (scales the dielectric's f0 and f90 alike: 0 leaves pure
    // Lambert) and the dielectric's f0 colour, min(((ior - 1) / (ior + 1))^2 specularColor, 1).
    float specularWeight = 1.0f;
    glm::vec3 specularF0{0.04f};
    // KHR_materials_clearcoat: weight 0 is no coat. The coat's normal is in the BSDF's frame
    // (+z = the base's shading normal), on the viewer's side.
    float clearcoat = 0.0f, clearcoatRoughness = 0.0f;
    glm::vec3 clearcoatNormal{0.0f, 0.0f, 1.0f};
    // KHR_materials_transmission: the share of the dielectric that is glass (tinted by the base
    // colour, with the material's roughness); thin without KHR_materials_volume, else a
    // refracting interface of relative index eta (n beyond the surface / n on the viewer's
    // side).
    float transmission = 0.0f;
    bool thinWalled = true;
    float eta = 1.5f;
    // KHR_materials_sheen: colour 0 is no sheen.
    glm::vec3 sheenColor{0.0f};
    float sheenRoughness = 0.0f;
    // KHR_materials_anisotropy: strength 0 is isotropic; the direction (unit, in the frame's xy
    // plane) is the one along which the base's specular lobes are rougher, alpha_t =
    // mix(alpha, 1, strength^2).
    float anisotropy = 0.0f;
    glm::vec2 anisotropyDirection{1.0f, 0.0f};
    // Relief's roughness transfer (docs/relief.md): the share of alpha^2 that is Gabor relief
    // filtered away, whose slopes are Gaussian. That share of the base's specular lobe is
    // Beckmann of the same alpha, the rest GGX; 0 is plain GGX. Isotropic lobes only.
    float reliefShare = 0.0f;
    // KHR_materials_iridescence: weight 0 is no film; its index and thickness (nm).
    float iridescence = 0.0f;
    float iridescenceIor = 1.3f;
    float iridescenceThickness = 400.0f;
};

// Built per path vertex and used by one thread (it memoises lookups for the last wo).
class GltfBsdf {
public:
    explicit GltfBsdf(const BsdfInputs& inputs);
    GltfBsdf(const glm::vec3& baseColor, float metallic, float roughness,
             float specularWeight = 1.0f);

    glm::vec3 eval(const glm::vec3& wo, const glm::vec3& wi) const;  // f, without the cosine
    float pdf(const glm::vec3& wo, const glm::vec3& wi) const;
    BsdfSample sample(const glm::vec3& wo, float uLobe, glm::vec2 u) const;
    // The same from one 2D sample: u.x picks the lobe and is rescaled to the chosen lobe's
    // share of [0, 1), so the pair's stratification serves the lobe choice and the direction
    // together (a separate 1D lobe number leaves their joint distribution unstratified).
    BsdfSample sample(const glm::vec3& wo, glm::vec2 u) const;

    const glm::vec3& baseColor() const { return baseColor_; }
    bool transmits() const { return glassWeight_ > 0.0f; }
    float roughness() const { return roughness_; }

private:
    // Table lookups that depend on wo only, memoised: a path vertex evaluates the BSDF for
    // one wo several times (light sample, BSDF sample, MIS densities).
    struct OutgoingTerms {
        glm::vec3 wo{0.0f, 0.0f, -1.0f};
        float dielectric = 0.0f;  // specular albedo of the dielectric layer at wo (its max f0)
        float metal = 0.0f;       // single-scattering albedo of white metal at wo
        float coat = 0.0f;        // the coat's albedo (times its weight) at wo
        float specularProbability = 0.5f;  // of the base's visible normals
        float coatProbability = 0.0f;      // of the coat's visible normals
        float glassProbability = 0.0f;     // of the glass lobe
        float sheen = 0.0f;                // the sheen's albedo scaling of the rest at wo
        float coatLoss = 0.0f;             // what the coat's attenuation takes from the metal
    };
    const OutgoingTerms& outgoing(const glm::vec3& wo) const;
    // The coat's albedo (times its weight) seen from a direction of cosine mu to its normal.
    float coatAlbedo(float mu) const;
    float coatCosine(const glm::vec3& w) const;  // w . the coat normal
    glm::vec3 toCoat(const glm::vec3& w) const;  // into the coat's frame (+z its normal)
    float basePdf(const OutgoingTerms& o, const glm::vec3& wo, const glm::vec3& wi) const;
    // The dielectric layer's and the metal's Fresnel at v.h (Schlick's, mixed with the film's).
    glm::vec3 dielectricFresnel(float voh) const;
    glm::vec3 metalFresnel(float voh) const;
    // The dielectric layer's albedo at cos(theta) = mu (its strongest channel) from the tables
    // there, the film's part at the lobe's effective v.h (filmAngle).
    float dielectricAlbedo(const ggx::AlbedoTerms& terms, float mu) const;
    // The layers' hemispherical means (diffuse base's share, dielectric and metal albedos, the
    // film's mean Fresnel over metal), integrated at the tables' nodes, and the constants they
    // depend on, by which the constructor remembers the last result per thread.
    struct LayerMeans {
        double diffuse = 0.0, dielectric = 0.0, metal = 0.0;
        glm::dvec3 filmOnMetal{0.0};
    };
    using LayerMeansKey = std::array<float, 18>;
    struct LayerMeansMemo {
        bool valid = false;
        LayerMeansKey key{};
        LayerMeans means;
    };
    LayerMeans integrateLayerMeans(bool filmOnMetal) const;
    // The v.h at which a Schlick Fresnel gives the lobe's albedo: (1 - x)^5 = E(0) / E(1).
    static float filmAngle(const ggx::AlbedoTerms& terms, float mu);

    glm::vec3 baseColor_;
    float metallic_, roughness_, alpha_, specularWeight_;
    glm::vec3 specularF0_;
    float specularF0Max_;  // the diffuse base keeps what the strongest channel leaves
    float clearcoat_, coatRoughness_, coatAlpha_;
    Frame coatFrame_;
    bool coatTilted_;  // the coat's normal differs from +z
    // Per-roughness constants of the compensation lobes.
    float dielectricAvg_, metalAvg_;
    // The cosine-weighted mean of (1 - E_coat)(1 - E_dielectric): the diffuse base's
    // normalisation (1 - dielectricAvg_ without a coat).
    float diffuseAvg_;
    glm::vec3 metalMsScale_;  // Kulla-Conty F_ms / (pi (1 - E_avg))
    // The opaque dielectric's weight, (1 - metallic)(1 - transmission), and the glass lobe's,
    // (1 - metallic) transmission.
    float opaqueWeight_, glassWeight_;
    GlassLobe glass_;
    // The metal's energy the coat's reciprocal attenuation takes (coat_compensation.h): its
    // cosine-weighted mean times the coat weight, and the tint it comes back with.
    // Anisotropy: the base's lobes in the frame of its direction (x rougher).
    glm::vec3 toAnisotropic(const glm::vec3& w) const;
    glm::vec3 fromAnisotropic(const glm::vec3& w) const;
    float specularPdf(const glm::vec3& wo, const glm::vec3& wi) const;
    bool anisotropic_ = false;
    // The roughness whose tables give the base's lobes' visible-normal shares and the coat's
    // loss: the material's, or an anisotropic lobe's mean (sqrt(alpha_t alpha_b)).
    float lobeRoughness_ = 1.0f;
    // The base's specular lobes' albedo terms seen from w (in the shading frame, or in the
    // anisotropic lobe's own): the isotropic tables, or the anisotropic lobe's.
    ggx::AlbedoTerms lobeAlbedo(const glm::vec3& w, bool lobeFrame = false) const;
    float alphaT_ = 1.0f, alphaB_ = 1.0f;
    float reliefShare_ = 0.0f;  // the Beckmann share of the isotropic specular lobe
    glm::vec2 anisotropyDirection_{1.0f, 0.0f};
    float coatLossAvg_ = 0.0f;
    glm::vec3 coatLossTint_{0.0f};
    glm::vec3 sheenColor_;
    float sheenMax_, sheenRoughness_, sheenAlpha_;
    // The film: weight, index, thickness, and the f0 it sees under it in the dielectric
    // (specular times the f0 colour).
    float iridescence_ = 0.0f, filmIor_ = 1.3f, filmThickness_ = 0.0f;
    glm::vec3 dielectricFilmF0_{0.0f};
    mutable OutgoingTerms outgoing_;
};

}  // namespace gabortrace
