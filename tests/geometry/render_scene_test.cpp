// Tracing and shading pieces against closed forms: Embree hits on a sphere, instanced and
// flattened BVHs agreeing ray for ray, alpha cutout and stochastic coverage, an emissive
// disk lighting a plane (NEE + MIS against the disk's form factor), textures through OIIO
// (sRGB decoding, wrap modes, grey images), normal mapping, the default camera's framing,
// and thread- and tile-independent images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "geometry/camera.h"
#include "geometry/embree_scene.h"
#include "shading/material.h"
#include "geometry/surface.h"
#include "shading/textures.h"
#include "render_test_scenes.h"

namespace gabortrace {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

Scene sphereGrid(int n) {
    // n x n copies of one sphere mesh (shared), plus one unshared plane.
    Scene scene;
    scene.meshes.push_back(testing::makeSphere(0.4f, 32, 16));
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            Instance inst;
            inst.mesh = 0;
            inst.objectToWorld =
                glm::translate(glm::mat4(1.0f), glm::vec3(i - n / 2.0f, 0.5f, -j - 2.0f));
            scene.instances.push_back(inst);
        }
    }
    testing::addInstance(scene, testing::makePlane(50.0f));
    testing::computeBounds(scene);
    return scene;
}

TEST(RenderEmbree, SphereHitDistanceMatchesGeometry) {
    Scene scene;
    testing::addInstance(scene, testing::makeSphere(1.0f, 256, 128),
                         glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -5)));
    const EmbreeScene bvh(scene);
    RayHit hit;
    ASSERT_TRUE(bvh.intersect({0, 0, 0}, {0, 0, -1}, 0.0f, kInf, 0, hit));
    EXPECT_NEAR(hit.t, 4.0f, 1e-3f);
    EXPECT_EQ(hit.instance, 0u);
    EXPECT_FALSE(bvh.intersect({0, 0, 0}, {0, 1, 0}, 0.0f, kInf, 0, hit));
    EXPECT_TRUE(bvh.occluded({0, 0, 0}, {0, 0, -1}, 0.0f, 10.0f, 0));
    EXPECT_FALSE(bvh.occluded({0, 0, 0}, {0, 0, -1}, 0.0f, 3.9f, 0));  // stops short
    // The surface point the shading reconstructs lies on the sphere, normal outward.
    const SurfaceGeometry geo(scene);
    const SurfacePoint sp = geo.at(hit, {0, 0, -1});
    EXPECT_NEAR(sp.position.z, -4.0f, 1e-3f);
    EXPECT_NEAR(sp.shadingNormal.z, 1.0f, 1e-3f);
    EXPECT_TRUE(sp.frontFacing);
}

TEST(RenderEmbree, InstancingModesAgreeRayForRay) {
    const Scene scene = sphereGrid(6);
    EmbreeOptions never, always, autoMode;
    never.instancing = Instancing::Never;
    always.instancing = Instancing::Always;
    autoMode.autoInstanceTriangles = 1;  // the shared sphere qualifies
    const EmbreeScene a(scene, never), b(scene, always), c(scene, autoMode);
    EXPECT_EQ(a.instancedMeshCount(), 0u);
    EXPECT_EQ(b.instancedMeshCount(), 2u);  // the sphere and the plane each get a scene
    EXPECT_EQ(c.instancedMeshCount(), 1u);  // only the shared sphere
    int hits = 0;
    for (int s = 0; s < 4000; ++s) {
        PixelSampler rng(s, 0, 0, 2);
        const glm::vec2 u = rng.next2D();
        const glm::vec3 o(0.0f, 1.5f, 2.0f);
        const glm::vec3 d = glm::normalize(glm::vec3(u.x * 2 - 1, u.y * 1.2f - 1.0f, -1.0f));
        RayHit ha, hb, hc;
        const bool ba = a.intersect(o, d, 0.0f, kInf, 0, ha);
        ASSERT_EQ(ba, b.intersect(o, d, 0.0f, kInf, 0, hb));
        ASSERT_EQ(ba, c.intersect(o, d, 0.0f, kInf, 0, hc));
        if (!ba) continue;
        ++hits;
        EXPECT_EQ(ha.instance, hb.instance);
        EXPECT_EQ(ha.instance, hc.instance);
        EXPECT_EQ(ha.primitive, hb.primitive);
        EXPECT_NEAR(ha.t, hb.t, 1e-4f * ha.t);
        EXPECT_NEAR(ha.t, hc.t, 1e-4f * ha.t);
    }
    EXPECT_GT(hits, 3000);
}

// A camera-facing quad at z = -2 (in front of a far wall at z = -10) with the given alpha.
Scene alphaScene(AlphaMode mode, float alpha) {
    Scene scene;
    Material m;
    m.alphaMode = mode;
    m.baseColorFactor = glm::vec4(1, 1, 1, alpha);
    m.alphaCutoff = 0.5f;
    scene.materials.push_back(m);
    Mesh quad = testing::makePlane(1.0f, 0);
    testing::addInstance(scene, quad,
                         glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -2)) *
                             glm::rotate(glm::mat4(1.0f), 1.5707963f, glm::vec3(1, 0, 0)));
    testing::addInstance(scene, testing::makePlane(20.0f),
                         glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -10)) *
                             glm::rotate(glm::mat4(1.0f), 1.5707963f, glm::vec3(1, 0, 0)));
    return scene;
}

float quadHitFraction(const Scene& scene, bool shadowRays) {
    TextureStore textures(scene);
    MaterialSystem materials(scene, textures);
    SurfaceGeometry geometry(scene);
    const EmbreeScene bvh(scene, {}, [&](std::uint32_t i, std::uint32_t p, float u, float v) {
        return materials.opacity(geometry, i, p, u, v);
    });
    int quad = 0;
    const int n = 20000;
    for (int s = 0; s < n; ++s) {
        const std::uint64_t key = mixBits(static_cast<std::uint64_t>(s) + 1);
        if (shadowRays) {
            if (bvh.occluded({0.1f, 0.1f, 0}, {0, 0, -1}, 0.0f, 5.0f, key)) ++quad;
        } else {
            RayHit hit;
            EXPECT_TRUE(bvh.intersect({0.1f, 0.1f, 0}, {0, 0, -1}, 0.0f, kInf, key, hit));
            if (hit.instance == 0) ++quad;
        }
    }
    return static_cast<float>(quad) / n;
}

TEST(RenderAlpha, MaskIsACutout) {
    EXPECT_EQ(quadHitFraction(alphaScene(AlphaMode::Mask, 0.3f), false), 0.0f);
    EXPECT_EQ(quadHitFraction(alphaScene(AlphaMode::Mask, 0.7f), false), 1.0f);
    EXPECT_EQ(quadHitFraction(alphaScene(AlphaMode::Mask, 0.3f), true), 0.0f);
    EXPECT_EQ(quadHitFraction(alphaScene(AlphaMode::Opaque, 0.1f), false), 1.0f);
}

TEST(RenderAlpha, BlendIsStochasticCoverage) {
    for (float alpha : {0.25f, 0.6f}) {
        EXPECT_NEAR(quadHitFraction(alphaScene(AlphaMode::Blend, alpha), false), alpha, 0.015f);
        EXPECT_NEAR(quadHitFraction(alphaScene(AlphaMode::Blend, alpha), true), alpha, 0.015f);
    }
}

TEST(RenderAreaLight, EmissiveDiskMatchesItsFormFactor) {
    // A Lambert floor under a horizontal emissive disk of radius R at height h: below the
    // centre the irradiance is pi L R^2 / (R^2 + h^2), so the floor's radiance there is
    // albedo L R^2 / (R^2 + h^2). Both light sampling and BSDF sampling find the disk.
    const float R = 0.6f, h = 1.0f, L = 5.0f, albedo = 0.5f;
    Scene scene;
    const int floorMat = testing::addMaterial(scene, glm::vec3(albedo), 0.0f, 1.0f);
    Material glow;
    glow.baseColorFactor = glm::vec4(0, 0, 0, 1);
    glow.emissiveFactor = glm::vec3(1.0f);
    glow.emissiveStrength = L;
    scene.materials.push_back(glow);
    testing::addInstance(scene, testing::makePlane(10.0f, floorMat));
    Mesh disk;
    disk.material = 1;
    disk.positions.push_back({0, h, 0});
    disk.normals.push_back({0, -1, 0});
    const int seg = 256;
    for (int k = 0; k < seg; ++k) {
        const float a = 2.0f * 3.14159265f * k / seg;
        disk.positions.push_back({R * std::cos(a), h, R * std::sin(a)});
        disk.normals.push_back({0, -1, 0});
        disk.indices.insert(disk.indices.end(), {0u, 1u + static_cast<std::uint32_t>(k),
                                                 1u + static_cast<std::uint32_t>((k + 1) % seg)});
    }
    testing::addInstance(scene, disk);
    testing::computeBounds(scene);
    const Camera cam = testing::lookAt({0, 0.5f, 1.2f}, {0, 0, 0}, 0.7f);
    RenderSettings settings;
    settings.width = settings.height = 33;
    settings.spp = 256;
    settings.maxDepth = 1;  // direct light only: the closed form has no interreflection
    const auto r = testing::render(scene, std::nullopt, cam, settings, MaterialOptions{true});
    EXPECT_EQ(r.stats.invalidSamples, 0u);
    const RenderCamera rc(cam, settings.width, settings.height);
    const glm::vec2 f = *rc.project({0, 0, 0});
    // Polygon area instead of the circle's: the 256-gon's form factor.
    const float area = 0.5f * seg * R * R * std::sin(2.0f * 3.14159265f / seg);
    const float r2 = area / 3.14159265f;
    const float expected = albedo * L * r2 / (r2 + h * h);
    double mean = 0.0;
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx)
            mean += r.at(static_cast<int>(f.x) + dx, static_cast<int>(f.y) + dy, 0);
    }
    EXPECT_NEAR(mean / 9.0, expected, 0.015 * expected);
    // Looking up at the disk's underside gives its radiance (emission only: depth 0).
    settings.maxDepth = 0;
    settings.spp = 1;
    const auto up =
        testing::render(scene, std::nullopt, testing::lookAt({0, 0.2f, 0.3f}, {0, h, -0.1f}, 0.3f),
                        settings, MaterialOptions{true});
    EXPECT_FLOAT_EQ(up.at(16, 16, 0), L);
}

Scene textureScene(int bits, int channels, WrapMode wrap) {
    Scene scene;
    Image img;
    img.name = "checker";
    img.width = 2;
    img.height = 2;
    img.channels = channels;
    img.bitsPerChannel = bits;
    // Texel values (before any decoding), row 0 at the top: 0.2 0.4 / 0.6 0.8 (+ channel offsets).
    const float base[4] = {0.2f, 0.4f, 0.6f, 0.8f};
    img.data.resize(4 * channels * bits / 8);
    for (int t = 0; t < 4; ++t) {
        for (int c = 0; c < channels; ++c) {
            const float v = std::min(1.0f, base[t] + 0.05f * c);
            const std::size_t i = static_cast<std::size_t>(t) * channels + c;
            if (bits == 8) img.data[i] = static_cast<std::uint8_t>(std::lround(v * 255));
            if (bits == 16) {
                const auto q = static_cast<std::uint16_t>(std::lround(v * 65535));
                std::memcpy(&img.data[2 * i], &q, 2);
            }
            if (bits == 32) std::memcpy(&img.data[4 * i], &v, 4);
        }
    }
    scene.images.push_back(img);
    Texture tex;
    tex.image = 0;
    tex.sampler.wrapS = tex.sampler.wrapT = wrap;
    tex.sampler.nearestMag = true;
    scene.textures.push_back(tex);
    return scene;
}

float srgb(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

TEST(RenderTextures, TexelsDecodedAndWrapped) {
    for (int bits : {8, 16, 32}) {
        SCOPED_TRACE(bits);
        const Scene scene = textureScene(bits, 4, WrapMode::Repeat);
        const TextureStore store(scene);
        const float tol = bits == 8 ? 1.0f / 255.0f : 1e-4f;
        // uv (0.25, 0.25) is the top-left texel, (0.75, 0.75) the bottom-right.
        glm::vec4 t = store.lookup(0, {0.25f, 0.25f}, ColorEncoding::Linear);
        EXPECT_NEAR(t.r, 0.2f, tol);
        EXPECT_NEAR(t.g, 0.25f, tol);
        EXPECT_NEAR(t.a, 0.35f, tol);
        t = store.lookup(0, {0.75f, 0.75f}, ColorEncoding::Linear);
        EXPECT_NEAR(t.r, 0.8f, tol);
        t = store.lookup(0, {0.75f, 0.25f}, ColorEncoding::Linear);
        EXPECT_NEAR(t.r, 0.4f, tol);
        // sRGB decoding applies to colour, not to alpha.
        t = store.lookup(0, {0.75f, 0.25f}, ColorEncoding::Srgb);
        EXPECT_NEAR(t.r, srgb(0.4f), tol);
        EXPECT_NEAR(t.b, srgb(0.5f), tol);
        EXPECT_NEAR(t.a, 0.55f, tol);
        // Repeat: uv + 1 is the same texel.
        EXPECT_NEAR(store.lookup(0, {1.75f, -0.75f}, ColorEncoding::Linear).r, 0.4f, tol);
    }
    const Scene clamp = textureScene(8, 3, WrapMode::ClampToEdge);
    const TextureStore cs(clamp);
    EXPECT_NEAR(cs.lookup(0, {3.0f, 0.25f}, ColorEncoding::Linear).r, 0.4f, 1.0f / 255);
    EXPECT_FLOAT_EQ(cs.lookup(0, {0.25f, 0.25f}, ColorEncoding::Linear).a, 1.0f);  // RGB: opaque
    const Scene mirror = textureScene(8, 3, WrapMode::MirroredRepeat);
    const TextureStore ms(mirror);
    EXPECT_NEAR(ms.lookup(0, {1.25f, 0.25f}, ColorEncoding::Linear).r, 0.4f, 1.0f / 255);
    const Scene grey = textureScene(8, 1, WrapMode::Repeat);
    const TextureStore gs(grey);
    const glm::vec4 g = gs.lookup(0, {0.75f, 0.75f}, ColorEncoding::Linear);
    EXPECT_NEAR(g.r, 0.8f, 1.0f / 255);
    EXPECT_EQ(g.r, g.b);
}

TEST(RenderMaterial, FactorsTexturesVertexColourAndNormalMap) {
    Scene scene = textureScene(8, 4, WrapMode::Repeat);
    Material m;
    m.baseColorFactor = glm::vec4(0.5f, 1.0f, 1.0f, 1.0f);
    m.baseColorTexture.texture = 0;
    m.metallicFactor = 0.5f;
    m.roughnessFactor = 1.0f;
    m.metallicRoughnessTexture.texture = 0;  // G = roughness, B = metallic
    scene.materials.push_back(m);
    const TextureStore store(scene);
    const MaterialSystem materials(scene, store);
    SurfacePoint sp;
    sp.material = 0;
    sp.uv[0] = {0.75f, 0.75f};
    sp.color = glm::vec4(1.0f, 0.5f, 1.0f, 1.0f);
    const ShadingInputs s = materials.evaluate(sp);
    EXPECT_NEAR(s.baseColor.r, 0.5f * srgb(0.8f), 0.005f);
    EXPECT_NEAR(s.baseColor.g, 0.5f * srgb(0.85f), 0.005f);
    EXPECT_NEAR(s.roughness, 0.85f, 0.005f);
    EXPECT_NEAR(s.metallic, 0.5f * 0.9f, 0.005f);

    // A normal map texel (0.5 + 0.5 sin a, 0.5, 0.5 + 0.5 cos a) tilts the normal by a toward
    // the tangent.
    Scene nscene;
    Image img;
    img.width = img.height = 1;
    img.channels = 3;
    const float a = 0.5f;
    img.data = {static_cast<std::uint8_t>(std::lround((0.5f + 0.5f * std::sin(a)) * 255)), 128,
                static_cast<std::uint8_t>(std::lround((0.5f + 0.5f * std::cos(a)) * 255))};
    nscene.images.push_back(img);
    nscene.textures.push_back({0, {}});
    Material nm;
    nm.normalTexture.texture = 0;
    nscene.materials.push_back(nm);
    const TextureStore ns(nscene);
    const MaterialSystem nmat(nscene, ns);
    SurfacePoint p;
    p.material = 0;
    p.geometricNormal = p.shadingNormal = {0, 1, 0};
    p.tangent = {1, 0, 0, 1};
    const glm::vec3 n = nmat.evaluate(p).normal;
    EXPECT_NEAR(n.x, std::sin(a), 0.01f);
    EXPECT_NEAR(n.y, std::cos(a), 0.01f);
    EXPECT_NEAR(n.z, 0.0f, 0.01f);
    // Scale 0 flattens the map.
    nscene.materials[0].normalTexture.scale = 0.0f;
    EXPECT_NEAR(MaterialSystem(nscene, ns).evaluate(p).normal.y, 1.0f, 1e-4f);
}

TEST(RenderCamera, DefaultCameraFramesTheBounds) {
    Bounds b;
    b.lo = {-3, 0, -1};
    b.hi = {5, 2, 4};
    for (float aspect : {16.0f / 9.0f, 1.0f, 0.5f}) {
        const int w = static_cast<int>(200 * aspect), h = 200;
        const RenderCamera cam(defaultCamera(b, aspect), w, h);
        for (int k = 0; k < 8; ++k) {
            const glm::vec3 corner((k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y,
                                   (k & 4) ? b.hi.z : b.lo.z);
            const auto f = cam.project(corner);
            ASSERT_TRUE(f.has_value());
            EXPECT_GT(f->x, 0.0f);
            EXPECT_LT(f->x, static_cast<float>(w));
            EXPECT_GT(f->y, 0.0f);
            EXPECT_LT(f->y, static_cast<float>(h));
        }
        // The centre of the bounds is at the centre of the image.
        const glm::vec2 c = *cam.project(0.5f * (b.lo + b.hi));
        EXPECT_NEAR(c.x, w / 2.0f, 0.01f * w);
        EXPECT_NEAR(c.y, h / 2.0f, 0.01f * h);
    }
    // project() inverts generateRay().
    const RenderCamera cam(defaultCamera(b, 1.5f), 300, 200);
    const CameraRay ray = cam.generateRay({37.5f, 150.25f});
    const glm::vec2 back = *cam.project(ray.origin + 7.0f * ray.direction);
    EXPECT_NEAR(back.x, 37.5f, 1e-3f);
    EXPECT_NEAR(back.y, 150.25f, 1e-3f);
}

TEST(RenderCamera, SelectByIndexOrName) {
    Scene scene;
    Camera a, b;
    a.name = "front";
    b.name = "side";
    b.type = Camera::Type::Orthographic;
    scene.cameras = {a, b};
    EXPECT_EQ(selectCamera(scene, "1", 1.0f).name, "side");
    EXPECT_EQ(selectCamera(scene, "front", 1.0f).name, "front");
    EXPECT_EQ(selectCamera(scene, "", 1.0f).name, "front");
    EXPECT_THROW(selectCamera(scene, "2", 1.0f), std::runtime_error);
    EXPECT_THROW(selectCamera(scene, "top", 1.0f), std::runtime_error);
    scene.cameras.clear();
    EXPECT_EQ(selectCamera(scene, "", 1.0f).name, "default");
}

TEST(RenderDeterminism, ThreadsAndTilesChangeNoBit) {
    const Scene scene = sphereGrid(3);
    const Camera cam = testing::lookAt({0, 1.5f, 3}, {0, 0.5f, -3}, 0.8f);
    RenderSettings s;
    s.width = 48;
    s.height = 32;
    s.spp = 5;
    s.seed = 42;
    s.threads = 1;
    const auto one = testing::render(scene, std::nullopt, cam, s);
    s.threads = 2;
    s.tileSize = 7;
    const auto two = testing::render(scene, std::nullopt, cam, s);
    ASSERT_EQ(one.pixels.size(), two.pixels.size());
    EXPECT_EQ(std::memcmp(one.pixels.data(), two.pixels.data(), one.pixels.size() * sizeof(float)),
              0);
    s.seed = 43;
    const auto other = testing::render(scene, std::nullopt, cam, s);
    EXPECT_NE(
        std::memcmp(one.pixels.data(), other.pixels.data(), one.pixels.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace gabortrace
