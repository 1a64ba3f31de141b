// Integrators: what one camera sample sees. `path` is unidirectional path tracing with
// next-event estimation (punctual lights, emissive triangles, environment), MIS with the
// power heuristic between BSDF and light sampling, and Russian roulette; `albedo`,
// `normal` and `depth` are quick views of the first hit.
#pragma once

#include <cstdint>
#include <string>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "geometry/camera.h"
#include "geometry/embree_scene.h"
#include "geometry/surface.h"
#include "render/lights.h"
#include "sampling/sampler.h"
#include "shading/material.h"

namespace gabortrace {

enum class IntegratorKind { Path, Albedo, Normal, Depth };
// "path", "albedo", "normal", "depth"; throws std::invalid_argument otherwise.
IntegratorKind parseIntegrator(const std::string& name);
const char* integratorName(IntegratorKind kind);

// Everything a sample reads; the render owns these and they outlive the render.
struct RenderContext {
    const Scene& scene;
    const EmbreeScene& embree;
    const SurfaceGeometry& geometry;
    const MaterialSystem& materials;
    const LightSet& lights;
    const RenderCamera& camera;
    // Scale of the camera rays' differentials (1, or max(1/8, 1/sqrt(spp))), set by renderImage
    // from its FootprintMode.
    float differentialScale = 1.0f;
    // Texture lookups moved back to the pixel centre (FootprintMode::PixelCentre) wherever the
    // path's differentials are exact: the camera ray's hit and mirror reflections of it.
    bool centreTextureLookups = false;
    SamplerKind sampler = SamplerKind::Sobol;
    // Sample clamping (Cycles' "clamp direct / indirect"): a path's direct light (next-event
    // estimation at the first hit, and what the first hit's BSDF ray finds) and its indirect
    // light (everything later) are each scaled down so that no RGB component exceeds the
    // value; 0 leaves it alone. Emission the camera sees directly is never clamped. Biased:
    // it trades the rare bright paths (a diffuse bounce into a glossy highlight of the sun)
    // for energy, so ground truths and furnace tests leave it off.
    float clampDirect = 0.0f, clampIndirect = 0.0f;
};

struct SampleResult {
    glm::vec3 radiance{0.0f};  // the beauty value of the chosen integrator
    bool hit = false;          // the camera ray found a surface
    glm::vec3 albedo{0.0f};    // first-hit base colour
    glm::vec3 normal{0.0f};    // first-hit shading normal (world)
    float depth = 0.0f;        // first-hit depth along the view axis
    glm::vec2 uv{0.0f};        // first-hit TEXCOORD_0
    // First-hit pixel footprint of the noise textures read (ShadingInputs::noiseFootprint) for
    // the whole pixel, whatever the differentials' scale: in noise units and in kernel radii;
    // 0 where no noise is read.
    float footprint = 0.0f;
    float footprintRadii = 0.0f;
    std::uint64_t rays = 0;  // rays traced, shadow rays included
    // False when a ray of the path could not be traced (traceableRay): the film drops the
    // sample and counts it, like one with non-finite values.
    bool valid = true;
};

// The camera ray's closest hit, when the caller has traced it already (in a packet).
struct PrimaryHit {
    bool hit = false;
    RayHit rayHit;
};

// One camera sample. `sampler` must be at the state the render loop leaves it in (film
// dimensions drawn); with `primary`, the camera ray is not traced again.
SampleResult traceSample(const RenderContext& ctx, IntegratorKind kind, int maxDepth,
                         const CameraRay& ray, PixelSampler& sampler,
                         const PrimaryHit* primary = nullptr);

}  // namespace gabortrace
