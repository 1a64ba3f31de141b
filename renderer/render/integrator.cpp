#include "render/integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/exponential.hpp>
#include <glm/geometric.hpp>

#include "geometry/ray_differentials.h"
#include "sampling/sampling.h"
#include "shading/bsdf.h"
#include "shading/relief_microsurface.h"

namespace gabortrace {

IntegratorKind parseIntegrator(const std::string& name) {
    if (name == "path") return IntegratorKind::Path;
    if (name == "albedo") return IntegratorKind::Albedo;
    if (name == "normal") return IntegratorKind::Normal;
    if (name == "depth") return IntegratorKind::Depth;
    throw std::invalid_argument("unknown integrator '" + name + "' (path, albedo, normal, depth)");
}

const char* integratorName(IntegratorKind kind) {
    switch (kind) {
        case IntegratorKind::Path:
            return "path";
        case IntegratorKind::Albedo:
            return "albedo";
        case IntegratorKind::Normal:
            return "normal";
        case IntegratorKind::Depth:
            return "depth";
    }
    return "path";
}

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Fixed offsets of each vertex's random numbers (PixelSampler::kDimensionsPerVertex apart):
// 0 the ray's alpha key, 2-3 light choice and position (one pair), 4 the shadow ray's alpha
// key, 8-9 BSDF lobe and direction (one pair), 11 Russian roulette.
constexpr std::uint32_t kLightDimension = 2;
constexpr std::uint32_t kBsdfDimension = 8;
constexpr std::uint32_t kRouletteDimension = 11;

// Closest hit of the camera ray: the one traced by the caller, or a query now.
bool cameraHit(const RenderContext& ctx, const CameraRay& ray, PixelSampler& sampler,
               const PrimaryHit* primary, RayHit& hit) {
    const std::uint64_t key = sampler.nextBits();
    if (primary) {
        hit = primary->rayHit;
        return primary->hit;
    }
    return ctx.embree.intersect(ray.origin, ray.direction, ray.tMin, kInf, key, hit,
                                EmbreeScene::RayKind::Camera);
}

// The camera ray's differentials, scaled for the sample count.
RayDifferential cameraDifferential(const RenderContext& ctx, const CameraRay& ray) {
    RayDifferential rd{ray.origin, ray.direction, ray.dOdx, ray.dOdy, ray.dDdx, ray.dDdy};
    scaleDifferentials(rd, ctx.differentialScale);
    return rd;
}

// Fills the surface point's uv Jacobians (what texture filtering reads) from `ray`.
TextureContext attachDifferentials(const RenderContext& ctx, const RayDifferential& ray,
                                   SurfacePoint& sp) {
    const TextureContext tc = textureContext(ctx.scene, sp, ray);
    applyDifferentials(tc, sp);
    return tc;
}

// With FootprintMode::PixelCentre, moves the first hit's texture lookups to where the ray
// through the pixel centre meets the hit's tangent plane, with that ray's own footprint (J,
// dp/dx, dp/dy): exact on a planar triangle, where uv is affine in the point but projective in
// the film position, and where the footprint itself changes across the pixel toward a grazing
// horizon. Returns false, with `sp` untouched, where the centre ray misses the plane (or meets
// it beyond the pixel filter's reach); `centre` is then unset.
bool centreFirstHitContext(const RenderContext& ctx, const CameraRay& ray, SurfacePoint& sp,
                           TextureContext& centreContext) {
    const glm::vec3& n = sp.geometricNormal;
    const CameraRay c = ctx.camera.generateRay(ray.filmPosition - ray.pixelOffset);
    const float dn = glm::dot(c.direction, n);
    const float t = std::abs(dn) > 1e-7f ? glm::dot(sp.position - c.origin, n) / dn : -1.0f;
    if (t > 0.0f && std::isfinite(t)) {
        SurfacePoint centre = sp;
        centre.position = c.origin + t * c.direction;
        const RayDifferential rd{c.origin, c.direction, ray.dOdx, ray.dOdy, ray.dDdx, ray.dDdy};
        const TextureContext tc = textureContext(ctx.scene, centre, rd);
        // s = a dp/dx + b dp/dy by least squares (s lies in their plane).
        const glm::vec3 s = centre.position - sp.position;
        const float xx = glm::dot(tc.dpdx, tc.dpdx), xy = glm::dot(tc.dpdx, tc.dpdy),
                    yy = glm::dot(tc.dpdy, tc.dpdy);
        const float det = xx * yy - xy * xy;
        if (tc.hasDifferentials && det > 1e-12f * xx * yy) {
            const float sx = glm::dot(s, tc.dpdx), sy = glm::dot(s, tc.dpdy);
            const glm::vec2 offset((yy * sx - xy * sy) / det, (xx * sy - xy * sx) / det);
            if (glm::dot(offset, offset) < 16.0f) {
                applyDifferentials(tc, sp);
                moveTextureLookups(sp, offset);
                centreContext = tc;
                return true;
            }
        }
    }
    return false;
}

// centreFirstHitContext, or where it fails the first-order move, -pixelOffset through the
// hit's own differentials (already applied to `sp`).
void centreFirstHitLookups(const RenderContext& ctx, const CameraRay& ray, SurfacePoint& sp) {
    TextureContext unused;
    if (!centreFirstHitContext(ctx, ray, sp, unused)) moveTextureLookups(sp, -ray.pixelOffset);
}

// Texture lookups at the pixel centre (FootprintMode::PixelCentre) where the path's
// differentials are exact: the camera ray's hit, and mirror reflections of it (to first order).
void centreTextureLookups(const RenderContext& ctx, const CameraRay& ray, bool exact, int depth,
                          SurfacePoint& sp) {
    // Untextured materials read nothing that depends on where.
    if (!ctx.centreTextureLookups || !exact || !ctx.materials.readsTextures(sp.material)) return;
    if (depth == 0) {
        centreFirstHitLookups(ctx, ray, sp);
    } else {
        moveTextureLookups(sp, -ray.pixelOffset);
    }
}

// The first-hit layers every integrator fills (albedo, normal, depth, uv, footprint).
// `hitUv` is the sample's own TEXCOORD_0, before any lookup moved to the pixel centre: the AOV
// must not depend on whether the material is textured.
void recordFirstHit(const RenderContext& ctx, const SurfacePoint& sp, glm::vec2 hitUv,
                    const ShadingInputs& sh, SampleResult& r) {
    r.hit = true;
    r.albedo = sh.baseColor;
    r.normal = sh.normal;
    r.depth = ctx.camera.viewDepth(sp.position);
    r.uv = hitUv;
    // The whole pixel's footprint, whatever the scale the lookups used.
    r.footprint = sh.noiseFootprint / ctx.differentialScale;
    r.footprintRadii = sh.noiseFootprintRadii / ctx.differentialScale;
}

SampleResult firstHitView(const RenderContext& ctx, IntegratorKind kind, const CameraRay& ray,
                          PixelSampler& sampler, const PrimaryHit* primary) {
    SampleResult r;
    sampler.startVertex(0);
    RayHit hit;
    r.rays = 1;
    r.valid = traceableRay(ray.origin, ray.direction, ray.tMin, kInf);
    if (!cameraHit(ctx, ray, sampler, primary, hit)) return r;
    SurfacePoint sp = ctx.geometry.at(hit, ray.direction);
    const TextureContext tc = attachDifferentials(ctx, cameraDifferential(ctx, ray), sp);
    const glm::vec2 hitUv = sp.uv[0];
    centreTextureLookups(ctx, ray, tc.hasDifferentials, 0, sp);
    const ShadingInputs sh = ctx.materials.evaluate(sp, /*withFootprint=*/true);
    recordFirstHit(ctx, sp, hitUv, sh, r);
    switch (kind) {
        case IntegratorKind::Albedo:
            r.radiance = r.albedo;
            break;
        case IntegratorKind::Normal:
            r.radiance = 0.5f * r.normal + glm::vec3(0.5f);
            break;
        default:
            r.radiance = glm::vec3(r.depth);
            break;
    }
    return r;
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Scales `light` down so that its largest component is at most `limit` (0 = no limit),
// keeping its colour.
glm::vec3 clampLight(const glm::vec3& light, float limit) {
    const float m = maxComponent(light);
    return limit > 0.0f && m > limit ? light * (limit / m) : light;
}

}  // namespace

SampleResult traceSample(const RenderContext& ctx, IntegratorKind kind, int maxDepth,
                         const CameraRay& cameraRay, PixelSampler& sampler,
                         const PrimaryHit* primary) {
    if (kind != IntegratorKind::Path) return firstHitView(ctx, kind, cameraRay, sampler, primary);

    SampleResult r;
    const Environment* env = ctx.lights.environment();
    // Light by the bounce that brings it: [0] emission the camera sees, [1] direct (NEE at the
    // first hit and what its BSDF ray finds), [2] indirect (the rest), for the clamps.
    glm::vec3 light[3] = {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)};
    glm::vec3 beta(1.0f);
    glm::vec3 origin = cameraRay.origin, dir = cameraRay.direction;
    float tMin = cameraRay.tMin;
    float prevPdf = 0.0f;
    glm::vec3 prevPosition(0.0f);
    // Ray differentials along the path: exact through mirror reflections, ray cones after
    // rough bounces (ray_differentials.h); the camera's angular spread per pixel seeds them.
    RayDifferential rd = cameraDifferential(ctx, cameraRay);
    const float cameraSpread = glm::length(rd.dDdy);
    // Only texture lookups read the differentials: a scene without textures skips them.
    bool haveDifferentials = ctx.materials.anyReadsTextures();
    // The differentials are the camera ray's, transferred exactly (mirror bounces only).
    bool exactDifferentials = true;
    // The absorption coefficient of the volume the ray travels in (KHR_materials_volume): set
    // on refracting into a closed mesh, cleared on refracting out; 0 outside every volume.
    glm::vec3 absorption(0.0f);

    for (int depth = 0;; ++depth) {
        sampler.startVertex(depth);
        const std::uint32_t vertexBase = sampler.dimension();
        RayHit hit;
        ++r.rays;
        if (!traceableRay(origin, dir, tMin, kInf)) {
            r.valid = false;
            break;
        }
        const bool found =
            depth == 0 ? cameraHit(ctx, cameraRay, sampler, primary, hit)
                       : ctx.embree.intersect(origin, dir, tMin, kInf, sampler.nextBits(), hit);
        if (absorption != glm::vec3(0.0f)) {
            // Beer-Lambert over the segment; a ray leaving an open "volume" is absorbed.
            if (!found) break;
            beta *= glm::exp(-absorption * hit.t);
        }
        if (!found) {
            if (env) {
                // An environment that next-event estimation never samples (a constant one)
                // is the BSDF's alone: weight 1, and no density to look up.
                const float selection = ctx.lights.environmentSelectionProbability();
                float envPdf = 0.0f;
                const glm::vec3 le =
                    depth > 0 && selection > 0.0f ? env->eval(dir, &envPdf) : env->eval(dir);
                const float w = depth == 0 || selection <= 0.0f
                                    ? 1.0f
                                    : powerHeuristic(prevPdf, selection * envPdf);
                light[std::min(depth, 2)] += beta * le * w;
            }
            break;
        }
        SurfacePoint sp = ctx.geometry.at(hit, dir);
        TextureContext tc;
        const glm::vec2 hitUv = sp.uv[0];
        if (depth == 0 && haveDifferentials && ctx.centreTextureLookups &&
            ctx.materials.readsTextures(sp.material)) {
            // The centre's context serves the lookups and, to first order the same footprint,
            // the next bounce's differentials: the hit's own is computed only as the fallback.
            if (!centreFirstHitContext(ctx, cameraRay, sp, tc)) {
                tc = attachDifferentials(ctx, rd, sp);
                if (tc.hasDifferentials) moveTextureLookups(sp, -cameraRay.pixelOffset);
            }
        } else {
            if (haveDifferentials) tc = attachDifferentials(ctx, rd, sp);
            centreTextureLookups(ctx, cameraRay, exactDifferentials && tc.hasDifferentials, depth,
                                 sp);
        }
        const ShadingInputs sh = ctx.materials.evaluate(sp, /*withFootprint=*/depth == 0);
        if (depth == 0) recordFirstHit(ctx, sp, hitUv, sh, r);
        if (sh.unlit) {
            // KHR_materials_unlit: the base colour is what the surface sends, whatever lights
            // it; it is no light source (next-event estimation never picks it), so weight 1.
            light[std::min(depth, 2)] += beta * sh.baseColor;
            break;
        }
        if (sh.emission != glm::vec3(0.0f)) {
            const float w = depth == 0
                                ? 1.0f
                                : powerHeuristic(prevPdf, ctx.lights.trianglePdf(prevPosition, sp));
            light[std::min(depth, 2)] += beta * sh.emission * w;
        }
        if (depth >= maxDepth) break;

        Frame frame = Frame::fromNormal(sh.normal);
        glm::vec3 wo = frame.toLocal(-dir);
        bool remapped = false;
        // Relief bumps are facets of a microsurface over the smooth normal: weighted by their
        // projected area and masking (shading/relief_microsurface.h); one facing away is
        // hidden behind the bumps in front of it.
        const ReliefMicrosurface relief(-dir, sp.shadingNormal, sh.normal, sh.reliefSlopeVariance);
        if (!relief.visible()) break;
        if (wo.z <= 0.0f) {
            // A normal map can tilt the normal away from the viewer; the interpolated normal
            // is guaranteed to face it.
            frame = Frame::fromNormal(sp.shadingNormal);
            wo = frame.toLocal(-dir);
            remapped = true;
            if (wo.z <= 0.0f) break;
        }
        BsdfInputs bi;
        bi.baseColor = sh.baseColor;
        bi.metallic = sh.metallic;
        bi.roughness = sh.roughness;
        bi.specularWeight = sh.specularWeight;
        bi.specularF0 = sh.specularF0;
        bi.clearcoat = sh.clearcoat;
        bi.clearcoatRoughness = sh.clearcoatRoughness;
        bi.transmission = sh.transmission;
        bi.thinWalled = sh.thinWalled;
        // Entering through the file's front side, leaving through its back.
        bi.eta = sp.frontFacing ? sh.ior : 1.0f / sh.ior;
        bi.sheenColor = sh.sheenColor;
        bi.sheenRoughness = sh.sheenRoughness;
        bi.reliefShare = sh.reliefShare;
        bi.iridescence = sh.iridescence;
        bi.iridescenceIor = sh.iridescenceIor;
        bi.iridescenceThickness = sh.iridescenceThickness;
        if (sh.anisotropy > 0.0f) {
            // The direction in the BSDF's frame, projected on its tangent plane.
            const glm::vec3 d = frame.toLocal(sh.anisotropyDirection);
            bi.anisotropy = sh.anisotropy;
            bi.anisotropyDirection = glm::vec2(d.x, d.y);
        }
        // The coat's normal in the BSDF's frame; exactly +z when it is the frame's own normal,
        // so an unmapped coat takes the BSDF's untilted path.
        const glm::vec3& frameNormal = remapped ? sp.shadingNormal : sh.normal;
        if (sh.clearcoat > 0.0f && sh.clearcoatNormal != frameNormal)
            bi.clearcoatNormal = glm::normalize(frame.toLocal(sh.clearcoatNormal));
        const GltfBsdf bsdf(bi);
        const glm::vec3& ng = sp.geometricNormal;

        // Next-event estimation: one light, one shadow ray.
        if (!ctx.lights.empty()) {
            sampler.setDimension(vertexBase + kLightDimension);
            const LightSample ls = ctx.lights.sample(sp.position, sampler.next2D());
            // Through the surface only for a thin sheet: a shadow ray refracted into a closed
            // volume would find its far wall.
            const float side = glm::dot(ls.direction, ng);
            const bool through = side < 0.0f && bsdf.transmits() && sh.thinWalled;
            if (ls.valid && ls.pdf > 0.0f && maxComponent(ls.radiance) > 0.0f &&
                (side > 0.0f || through)) {
                const glm::vec3 wi = frame.toLocal(ls.direction);
                if (through ? wi.z < 0.0f : wi.z > 0.0f) {
                    const glm::vec3 f = bsdf.eval(wo, wi);
                    if (maxComponent(f) > 0.0f) {
                        const glm::vec3 o = offsetRayOrigin(sp.position, ng, ls.direction);
                        // Stop short of an area light's own surface.
                        const float tMax =
                            std::isinf(ls.distance) ? kInf : ls.distance * (1.0f - 1e-4f);
                        ++r.rays;
                        if (!ctx.embree.occluded(o, ls.direction, 0.0f, tMax, sampler.nextBits())) {
                            const float w =
                                ls.delta ? 1.0f : powerHeuristic(ls.pdf, bsdf.pdf(wo, wi));
                            light[std::min(depth + 1, 2)] +=
                                beta * f *
                                (std::abs(wi.z) * w * relief.weight(ls.direction) / ls.pdf) *
                                ls.radiance;
                        }
                    }
                }
            }
        }
        sampler.setDimension(vertexBase + kBsdfDimension);
        const BsdfSample bs = bsdf.sample(wo, sampler.next2D());
        if (!bs.valid) break;
        const glm::vec3 wiWorld = frame.toWorld(bs.wi);
        const bool transmitted = bs.wi.z < 0.0f;
        // A reflection must leave on the viewer's side of the geometry, a transmission on the
        // other (the shading normal can disagree with the geometric one).
        if (transmitted ? glm::dot(wiWorld, ng) >= 0.0f : glm::dot(wiWorld, ng) <= 0.0f) break;
        if (transmitted && !sh.thinWalled)
            absorption = sp.frontFacing ? sh.absorption : glm::vec3(0.0f);
        beta *= bs.weight * relief.weight(wiWorld);
        if (!finite(beta) || maxComponent(beta) <= 0.0f) break;
        prevPdf = bs.pdf;
        prevPosition = sp.position;
        origin = offsetRayOrigin(sp.position, ng, wiWorld);
        dir = wiWorld;
        tMin = 0.0f;
        if (haveDifferentials && tc.hasDifferentials) {
            // A sample along the mirror (or refracted) direction of the shading normal is a
            // perfect specular bounce: transfer exactly; anything else widens like a ray cone.
            // A thin sheet refracts in and straight back out: eta 1. The bumped normal's
            // derivatives include the relief (none without relief).
            bool exact = false;
            if (!transmitted) {
                if (glm::dot(glm::reflect(rd.direction, sh.normal), wiWorld) > 0.99999f) {
                    tc.normal = sh.normal;
                    ctx.materials.shadingNormalDerivatives(sp, tc.dndx, tc.dndy, tc.dndx, tc.dndy);
                    rd = reflectDifferential(rd, tc);
                    exact = true;
                }
            } else {
                const float etaRel = sh.thinWalled ? 1.0f : 1.0f / bi.eta;
                if (glm::dot(glm::refract(rd.direction, sh.normal, etaRel), wiWorld) > 0.99999f) {
                    tc.normal = sh.normal;
                    ctx.materials.shadingNormalDerivatives(sp, tc.dndx, tc.dndy, tc.dndx, tc.dndy);
                    RayDifferential refracted;
                    exact = refractDifferential(rd, tc, etaRel, refracted);
                    if (exact) rd = refracted;
                }
            }
            if (!exact) {
                rd = roughBounceDifferential(tc, origin, wiWorld, cameraSpread, sh.roughness);
                exactDifferentials = false;
            }
            rd.origin = origin;
            rd.direction = wiWorld;
        } else {
            haveDifferentials = false;
        }

        if (depth >= 2) {
            sampler.setDimension(vertexBase + kRouletteDimension);
            const float m = maxComponent(beta);
            if (m < 1.0f) {
                const float q = std::max(0.0f, 1.0f - m);
                if (sampler.next1D() < q) break;
                beta /= 1.0f - q;
            }
        }
    }
    r.radiance =
        light[0] + clampLight(light[1], ctx.clampDirect) + clampLight(light[2], ctx.clampIndirect);
    return r;
}

}  // namespace gabortrace
