// Noise in the 3D spaces as the renderer evaluates it: the material reads exactly
// gabor::SurfaceNoise / SolidNoise at the hit point (object or world coordinates, scale, the
// footprint mapped to them), the pattern sticks to a moved object in object coordinates, and
// rendered toward grazing angles the filtered noise fades where the unfiltered one aliases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "gabor/solid_noise.h"
#include "gabor/surface_noise.h"
#include "shading/material.h"
#include "texture/noise_texture.h"
#include "geometry/ray_differentials.h"
#include "geometry/surface.h"
#include "shading/textures.h"
#include "noise_test_scenes.h"
#include "render_test_scenes.h"

namespace gabortrace {
namespace {

using testing::addInstance;
using testing::makePlane;

NoiseDefinition greyDefinition(NoiseSpace space, NoiseCoordinates coordinates, float scale) {
    NoiseDefinition d;
    d.params.type = gabor::NoiseType::Anisotropic;
    d.params.impulsesPerKernel = 16;
    d.params.a = 0.08;
    d.params.F0 = 0.1;
    d.params.w0 = 0.5;
    d.space = space;
    d.coordinates = coordinates;
    d.scale = scale;
    d.directionSource = NoiseDirection::Constant;
    d.direction = glm::vec3(1.0f, 0.0f, 0.2f);
    d.output.kind = NoiseOutput::Kind::Range;  // base colour = t
    return d;
}

// A plane (y = 0 in its object space) under a rotating, scaling, moving transform, with the
// noise on its base colour.
Scene planeScene(const NoiseDefinition& definition, const std::vector<glm::mat4>& transforms) {
    Scene scene;
    scene.noises.emplace_back(definition);
    Material m;
    m.baseColorTexture.noise = 0;
    scene.materials.push_back(m);
    for (const glm::mat4& t : transforms)
        addInstance(scene, makePlane(8.0f, 0), t);
    return scene;
}

glm::mat4 tiltedTransform() {
    glm::mat4 t = glm::translate(glm::mat4(1.0f), glm::vec3(1.5f, -2.0f, 0.75f));
    t = glm::rotate(t, 0.7f, glm::normalize(glm::vec3(1.0f, 1.0f, 0.3f)));
    return glm::scale(t, glm::vec3(2.0f, 0.7f, 1.4f));  // non-uniform: normals need care
}

// The object-space point of barycentrics (u, v) on triangle `primitive` of makePlane(8).
glm::vec3 planePoint(const Scene& scene, std::uint32_t primitive, float u, float v) {
    const Mesh& mesh = scene.meshes[0];
    const std::uint32_t* i = &mesh.indices[3 * primitive];
    return (1.0f - u - v) * mesh.positions[i[0]] + u * mesh.positions[i[1]] +
           v * mesh.positions[i[2]];
}

float normalized(double sigma, float n) {
    return std::clamp(0.5f + 0.5f * n / static_cast<float>(3.0 * sigma), 0.0f, 1.0f);
}

struct Probe {
    std::uint32_t primitive;
    float u, v;
};
const Probe kProbes[] = {{0, 0.1f, 0.2f}, {0, 0.45f, 0.3f},  {1, 0.2f, 0.7f},
                         {1, 0.6f, 0.1f}, {0, 0.33f, 0.33f}, {1, 0.05f, 0.9f}};

// The renderer's value at each probe, with dp/dx, dp/dy given (world units per pixel).
std::vector<float> rendererValues(const Scene& scene, std::uint32_t instance, TextureFilter filter,
                                  glm::vec3 dpdx, glm::vec3 dpdy) {
    const TextureStore textures(scene);
    MaterialOptions options;
    options.textureFilter = filter;
    const MaterialSystem materials(scene, textures, options);
    const SurfaceGeometry geometry(scene);
    const glm::mat3 linear(scene.instances[instance].objectToWorld);
    const glm::vec3 worldNormal =
        glm::normalize(glm::transpose(glm::inverse(linear)) * glm::vec3(0, 1, 0));
    std::vector<float> out;
    for (const Probe& p : kProbes) {
        RayHit hit;
        hit.instance = instance;
        hit.primitive = p.primitive;
        hit.u = p.u;
        hit.v = p.v;
        SurfacePoint sp = geometry.at(hit, -worldNormal);
        TextureContext tc;
        tc.dpdx = dpdx;
        tc.dpdy = dpdy;
        applyDifferentials(tc, sp);
        out.push_back(materials.evaluate(sp).baseColor.r);
    }
    return out;
}

TEST(SurfaceSpaceNoise, MaterialReadsSurfaceNoiseInObjectAndWorldCoordinates) {
    const glm::mat4 toWorld = tiltedTransform();
    const glm::mat3 linear(toWorld), toObject = glm::inverse(linear);
    const glm::vec3 worldNormal =
        glm::normalize(glm::transpose(glm::inverse(linear)) * glm::vec3(0, 1, 0));
    const float scale = 6.0f;
    // A footprint of about a quarter of the kernel radius (r = 10.6 noise units at a = 0.08).
    const glm::vec3 dpdx = 0.45f * glm::normalize(glm::cross(worldNormal, glm::vec3(0, 0, 1)));
    const glm::vec3 dpdy = 0.2f * glm::normalize(glm::cross(worldNormal, dpdx));

    for (NoiseCoordinates coords : {NoiseCoordinates::Object, NoiseCoordinates::World}) {
        SCOPED_TRACE(std::string(toString(coords)));
        const NoiseDefinition d = greyDefinition(NoiseSpace::Surface, coords, scale);
        const Scene scene = planeScene(d, {toWorld});
        const gabor::SurfaceNoise reference(d.params);
        const double sigma = std::sqrt(gabor::analyticSurfaceVariance(d.params));
        const bool object = coords == NoiseCoordinates::Object;
        for (TextureFilter filter : {TextureFilter::None, TextureFilter::Analytic}) {
            const std::vector<float> got = rendererValues(scene, 0, filter, dpdx, dpdy);
            double maxChange = 0.0;
            for (std::size_t k = 0; k < got.size(); ++k) {
                const Probe& pr = kProbes[k];
                const glm::vec3 po = planePoint(scene, pr.primitive, pr.u, pr.v);
                gabor::SurfacePoint s;
                s.p = scale * (object ? po : glm::vec3(toWorld * glm::vec4(po, 1.0f)));
                s.n = object ? glm::vec3(0, 1, 0) : worldNormal;
                s.direction = d.direction;
                const glm::mat3 m = object ? toObject : glm::mat3(1.0f);
                const float unfiltered = reference.evaluate(s);
                const float n =
                    filter == TextureFilter::None
                        ? unfiltered
                        : reference.evaluateFiltered(s, scale * (m * dpdx), scale * (m * dpdy));
                EXPECT_NEAR(got[k], normalized(sigma, n), 2e-4f) << "probe " << k;
                maxChange = std::max(maxChange, std::abs(static_cast<double>(n - unfiltered)));
            }
            // The footprint is large enough to change the values: filtering really happened.
            if (filter == TextureFilter::Analytic) {
                EXPECT_GT(maxChange, 0.05 * sigma);
            }
        }
    }
    // Object and world coordinates are different patterns under this transform.
    const auto a = rendererValues(
        planeScene(greyDefinition(NoiseSpace::Surface, NoiseCoordinates::Object, scale), {toWorld}),
        0, TextureFilter::None, {}, {});
    const auto b = rendererValues(
        planeScene(greyDefinition(NoiseSpace::Surface, NoiseCoordinates::World, scale), {toWorld}),
        0, TextureFilter::None, {}, {});
    double diff = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
        diff = std::max(diff, std::abs(double(a[k] - b[k])));
    EXPECT_GT(diff, 0.05);
}

// "direction": "tangent": the mesh's TANGENT, mapped like any vector into the noise's
// coordinates (object: as stored; world: by the instance's transform).
TEST(SurfaceSpaceNoise, TangentDirectionIsTheMeshTangentInTheNoisesCoordinates) {
    const glm::mat4 toWorld = tiltedTransform();
    const glm::mat3 linear(toWorld);
    const glm::vec3 worldNormal =
        glm::normalize(glm::transpose(glm::inverse(linear)) * glm::vec3(0, 1, 0));
    const glm::vec3 objectTangent = glm::normalize(glm::vec3(1.0f, 0.0f, 0.6f));
    for (NoiseCoordinates coords : {NoiseCoordinates::Object, NoiseCoordinates::World}) {
        SCOPED_TRACE(std::string(toString(coords)));
        NoiseDefinition d = greyDefinition(NoiseSpace::Surface, coords, 5.0f);
        d.directionSource = NoiseDirection::Tangent;
        Scene scene = planeScene(d, {toWorld});
        scene.meshes[0].tangents.assign(4, glm::vec4(objectTangent, 1.0f));
        const gabor::SurfaceNoise reference(d.params);
        const double sigma = std::sqrt(gabor::analyticSurfaceVariance(d.params));
        const bool object = coords == NoiseCoordinates::Object;
        const std::vector<float> got = rendererValues(scene, 0, TextureFilter::None, {}, {});
        for (std::size_t k = 0; k < got.size(); ++k) {
            const Probe& pr = kProbes[k];
            const glm::vec3 po = planePoint(scene, pr.primitive, pr.u, pr.v);
            gabor::SurfacePoint s;
            s.p = 5.0f * (object ? po : glm::vec3(toWorld * glm::vec4(po, 1.0f)));
            s.n = object ? glm::vec3(0, 1, 0) : worldNormal;
            s.direction = object ? objectTangent : linear * objectTangent;
            EXPECT_NEAR(got[k], normalized(sigma, reference.evaluate(s)), 2e-4f) << k;
        }
        // A different field gives a different pattern: the tangent is really read.
        scene.meshes[0].tangents.assign(4, glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));
        const std::vector<float> turned = rendererValues(scene, 0, TextureFilter::None, {}, {});
        double diff = 0.0;
        for (std::size_t k = 0; k < got.size(); ++k)
            diff = std::max(diff, std::abs(double(got[k] - turned[k])));
        EXPECT_GT(diff, 0.05);
    }
}

TEST(SurfaceSpaceNoise, SlicedAndSolidSpacesReadSolidNoise) {
    const glm::mat4 toWorld = tiltedTransform();
    const glm::mat3 toObject = glm::inverse(glm::mat3(toWorld));
    const float scale = 5.0f;
    const glm::vec3 dpdx(0.3f, 0.1f, 0.0f), dpdy(0.0f, 0.05f, 0.25f);
    for (NoiseSpace space : {NoiseSpace::Sliced, NoiseSpace::Solid}) {
        SCOPED_TRACE(std::string(toString(space)));
        NoiseDefinition d = greyDefinition(space, NoiseCoordinates::Object, scale);
        const Scene scene = planeScene(d, {toWorld});
        gabor::SolidParams sp;
        sp.noise = d.params;
        sp.direction = glm::dvec3(d.direction);
        const gabor::SolidNoise reference(sp);
        const double sigma = std::sqrt(gabor::analyticSolidVariance(sp));
        const std::vector<float> got =
            rendererValues(scene, 0, TextureFilter::Analytic, dpdx, dpdy);
        for (std::size_t k = 0; k < got.size(); ++k) {
            const Probe& pr = kProbes[k];
            gabor::SurfacePoint s;
            s.p = scale * planePoint(scene, pr.primitive, pr.u, pr.v);
            s.n = glm::vec3(0, 1, 0);
            // Solid space is never filtered; sliced space filters in the tangent plane.
            const float n = space == NoiseSpace::Solid
                                ? reference.evaluate(s.p)
                                : reference.evaluateSliced(s, scale * (toObject * dpdx),
                                                           scale * (toObject * dpdy));
            EXPECT_NEAR(got[k], normalized(sigma, n), 2e-4f) << "probe " << k;
        }
    }
}

TEST(SurfaceSpaceNoise, ObjectCoordinatesStickToAMovedObject) {
    const glm::mat4 moved = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(30, 4, -7)), 1.9f,
                                        glm::vec3(0, 0, 1));
    for (NoiseCoordinates coords : {NoiseCoordinates::Object, NoiseCoordinates::World}) {
        const Scene scene = planeScene(greyDefinition(NoiseSpace::Surface, coords, 4.0f),
                                       {tiltedTransform(), moved});
        const auto first = rendererValues(scene, 0, TextureFilter::None, {}, {});
        const auto second = rendererValues(scene, 1, TextureFilter::None, {}, {});
        double diff = 0.0;
        for (std::size_t k = 0; k < first.size(); ++k)
            diff = std::max(diff, std::abs(double(first[k] - second[k])));
        if (coords == NoiseCoordinates::Object)
            EXPECT_LT(diff, 2e-4) << "object-space noise moved with its object";
        else
            EXPECT_GT(diff, 0.05) << "world-space noise stays in the world";
    }
}

TEST(SurfaceSpaceNoise, TheFootprintAovUsesTheTangentPlaneJacobianInNoiseUnits) {
    const float scale = 3.0f;
    const Scene scene = planeScene(
        greyDefinition(NoiseSpace::Surface, NoiseCoordinates::World, scale), {glm::mat4(1.0f)});
    const TextureStore textures(scene);
    const MaterialSystem materials(scene, textures);
    const SurfaceGeometry geometry(scene);
    RayHit hit;
    hit.u = hit.v = 0.25f;
    SurfacePoint sp = geometry.at(hit, glm::vec3(0, -1, 0));
    TextureContext tc;
    tc.dpdx = glm::vec3(0.4f, 0.0f, 0.0f);
    tc.dpdy = glm::vec3(0.0f, 0.0f, 0.1f);
    applyDifferentials(tc, sp);
    const ShadingInputs s = materials.evaluate(sp, /*withFootprint=*/true);
    // sigma_p = 0.5 times the larger axis, 0.4 world units = 1.2 noise units.
    EXPECT_NEAR(s.noiseFootprint, 0.5f * 1.2f, 1e-5f);
    EXPECT_NEAR(s.noiseFootprintRadii, 0.6f / scene.noises[0].noise().radius(), 1e-6f);
    // Deeper path vertices ask for no footprint and get none.
    EXPECT_EQ(materials.evaluate(sp).noiseFootprint, 0.0f);
}

// A ground plane seen from 1 m up toward the horizon, its albedo (the noise texel) rendered
// at 1 spp: the pixel-to-pixel spread of the far (grazing) rows and of the near rows.
struct RowSpread {
    double nearRows = 0.0, farRows = 0.0;
};

RowSpread groundSpread(NoiseSpace space, TextureFilter filter) {
    NoiseDefinition d;
    d.params.type = gabor::NoiseType::Isotropic;
    d.params.impulsesPerKernel = 16;
    d.space = space;
    d.coordinates = NoiseCoordinates::World;
    d.scale = 10.0f;  // 10 noise units per metre: a cycle per 1.6 m at F0 0.0625
    d.output.kind = NoiseOutput::Kind::Range;
    Scene scene;
    scene.noises.emplace_back(d);
    Material m;
    m.baseColorTexture.noise = 0;
    scene.materials.push_back(m);
    addInstance(scene, makePlane(400.0f, 0));
    testing::computeBounds(scene);
    const Camera camera = testing::lookAt({0, 1, 0}, {0, 0.6f, -10}, 0.6f);
    const testing::TestRender r = test::renderAlbedo(scene, camera, 48, 48, 1, filter);
    // Rows just below the horizon (grazing, many noise cells per pixel) and the bottom rows.
    const auto spread = [&](int y0, int y1) {
        double sum = 0.0, sum2 = 0.0;
        int n = 0;
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < r.width; ++x) {
                if (r.at(x, y, 3) < 0.999f) continue;  // sky or silhouette
                const double v = r.at(x, y, 0);
                sum += v;
                sum2 += v * v;
                ++n;
            }
        EXPECT_GT(n, r.width) << "rows " << y0 << "-" << y1;
        const double mean = sum / std::max(n, 1);
        return std::sqrt(std::max(0.0, sum2 / std::max(n, 1) - mean * mean));
    };
    int horizon = 0;
    while (horizon < r.height && r.at(r.width / 2, horizon, 3) < 0.999f)
        ++horizon;
    RowSpread out;
    out.farRows = spread(horizon + 1, horizon + 7);
    out.nearRows = spread(r.height - 12, r.height);
    return out;
}

TEST(SurfaceSpaceNoise, FilteringFadesTheNoiseTowardGrazingAnglesOnly) {
    for (NoiseSpace space : {NoiseSpace::Surface, NoiseSpace::Sliced}) {
        SCOPED_TRACE(std::string(toString(space)));
        const RowSpread none = groundSpread(space, TextureFilter::None);
        const RowSpread filtered = groundSpread(space, TextureFilter::Analytic);
        // Unfiltered, the far rows alias: full-contrast noise (sigma of t is 1/6) at every
        // pixel. Filtered, they fade toward the mean.
        EXPECT_GT(none.farRows, 0.1);
        EXPECT_LT(filtered.farRows, 0.5 * none.farRows);
        // Near the camera the footprint is small against the pattern: little changes.
        EXPECT_GT(filtered.nearRows, 0.7 * none.nearRows);
    }
}

}  // namespace
}  // namespace gabortrace
