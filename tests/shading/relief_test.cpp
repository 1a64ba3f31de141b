// Relief from Gabor noise (a height noise on normalTexture, docs/relief.md): the slope against
// central differences of the noise value, the bumped normal against the one a height field
// H(x) on the surface has (plain and mirrored uvs, the 3D surface space), unit length and on the
// viewer's side, finite at grazing slopes and across the kernels' cut circles, the roughness
// transfer and its switch, the relief's normal derivatives, and the extension's validation.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "expect_scene_error.h"
#include "gltf_test_builder.h"
#include "noise_test_scenes.h"
#include "scene/gltf_loader.h"
#include "shading/material.h"
#include "shading/textures.h"
#include "texture/noise_relief.h"
#include "texture/noise_texture.h"

namespace gabortrace {
namespace {

using nlohmann::json;
using test::expectLoadError;
using test::GltfBuilder;
constexpr const char* kReliefExt = test::kNoiseExtension;

constexpr float kUvScale = 40.0f;  // noise units per uv unit (and per metre: uv in metres)

NoiseDefinition reliefDefinition(NoiseSpace space = NoiseSpace::Uv, float height = 0.5f) {
    NoiseDefinition d;
    d.params.type = gabor::NoiseType::Isotropic;
    d.params.impulsesPerKernel = 16;
    d.space = space;
    d.uvToNoise = glm::mat3(kUvScale, 0, 0, 0, kUvScale, 0, 0, 0, 1);
    d.scale = kUvScale;
    d.coordinates = NoiseCoordinates::World;
    d.output.kind = NoiseOutput::Kind::Height;
    d.output.height = height;
    return d;
}

Scene reliefScene(const NoiseDefinition& d, float roughness = 0.3f) {
    Scene s;
    s.noises.emplace_back(d);
    Material m;
    m.metallicFactor = 0.0f;
    m.roughnessFactor = roughness;
    m.normalTexture.noise = 0;
    m.normalTexture.texCoord = 0;
    s.materials.push_back(m);
    return s;
}

// A point of the ground y = 0 (normal +Y) at world (x, z), its uv (x, z) or, mirrored, (-x, z).
SurfacePoint groundPoint(float x, float z, bool mirrored) {
    SurfacePoint sp;
    sp.material = 0;
    sp.position = sp.objectPosition = glm::vec3(x, 0.0f, z);
    sp.shadingNormal = sp.geometricNormal = glm::vec3(0.0f, 1.0f, 0.0f);
    sp.dpdu = glm::vec3(mirrored ? -1.0f : 1.0f, 0.0f, 0.0f);
    sp.dpdv = glm::vec3(0.0f, 0.0f, 1.0f);
    sp.uv[0] = glm::vec2(mirrored ? -x : x, z);
    return sp;
}

// The height field H = h N / sigma at world (x, z) of the ground, as the noise value sees it.
double heightAt(const NoiseTexture& tex, float x, float z, bool mirrored) {
    const glm::vec2 uv(mirrored ? -x : x, z);
    return tex.definition().output.height / tex.sigma() *
           tex.value(uv, glm::mat2(0.0f), TextureFilter::None, 0.5f);
}

// The normal of the height field: normalize(n - grad H), grad H per noise unit (the world
// derivative over the noise units per metre). Central differences of H.
glm::vec3 expectedGroundNormal(const NoiseTexture& tex, float x, float z, bool mirrored) {
    const float h = 1e-3f / kUvScale;
    const double dx =
        (heightAt(tex, x + h, z, mirrored) - heightAt(tex, x - h, z, mirrored)) / (2.0 * h);
    const double dz =
        (heightAt(tex, x, z + h, mirrored) - heightAt(tex, x, z - h, mirrored)) / (2.0 * h);
    return glm::normalize(glm::vec3(-dx / kUvScale, 1.0, -dz / kUvScale));
}

TEST(Relief, UvSlopeIsTheHeightFieldsGradientPerNoiseUnit) {
    const NoiseTexture tex(reliefDefinition());
    int checked = 0;
    for (float u : {0.13f, 0.71f, 1.9f, 3.3f}) {
        for (float v : {0.4f, 2.2f, 5.05f}) {
            const NoiseSlope s =
                reliefSlope(tex, {u, v}, glm::mat2(0.0f), TextureFilter::None, 0.5f, true);
            const float h = 1e-3f / kUvScale;
            const double du = (heightAt(tex, u + h, v, false) - heightAt(tex, u - h, v, false)) /
                              (2.0 * h * kUvScale);
            const double dv = (heightAt(tex, u, v + h, false) - heightAt(tex, u, v - h, false)) /
                              (2.0 * h * kUvScale);
            EXPECT_NEAR(s.uv.x, du, 2e-3 + 2e-3 * std::abs(du));
            EXPECT_NEAR(s.uv.y, dv, 2e-3 + 2e-3 * std::abs(dv));
            EXPECT_EQ(s.removedVariance, 0.0f);  // unfiltered: nothing removed
            checked += std::abs(du) > 0.01;
        }
    }
    EXPECT_GT(checked, 4);  // the slopes are not all zero
}

TEST(Relief, BumpedNormalIsTheHeightFieldsNormalWithPlainAndMirroredUvs) {
    const Scene s = reliefScene(reliefDefinition());
    const TextureStore store(s);
    MaterialOptions options;
    options.textureFilter = TextureFilter::None;
    const MaterialSystem materials(s, store, options);
    double maxTilt = 0.0;
    for (bool mirrored : {false, true}) {
        for (float x : {0.21f, 1.37f, 2.9f}) {
            for (float z : {0.05f, 0.77f, 4.4f}) {
                SCOPED_TRACE(::testing::Message()
                             << "mirrored " << mirrored << " at " << x << ", " << z);
                const SurfacePoint sp = groundPoint(x, z, mirrored);
                const glm::vec3 n = materials.evaluate(sp).normal;
                const glm::vec3 e = expectedGroundNormal(s.noises[0], x, z, mirrored);
                EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
                EXPECT_NEAR(n.x, e.x, 2e-3f);
                EXPECT_NEAR(n.y, e.y, 2e-3f);
                EXPECT_NEAR(n.z, e.z, 2e-3f);
                maxTilt = std::max(maxTilt, std::acos(std::min(1.0, double(n.y))));
            }
        }
    }
    EXPECT_GT(maxTilt, 0.05);  // the bumps tilt the normal measurably
}

TEST(Relief, SurfaceSpaceBumpsThroughTheTangentPlane) {
    const Scene s = reliefScene(reliefDefinition(NoiseSpace::Surface));
    const TextureStore store(s);
    MaterialOptions options;
    options.textureFilter = TextureFilter::None;
    const MaterialSystem materials(s, store, options);
    const NoiseTexture& tex = s.noises[0];
    auto height = [&](glm::vec3 p) {
        NoiseGeometry g;
        g.p = p;
        g.normal = glm::vec3(0.0f, 1.0f, 0.0f);
        return tex.definition().output.height / tex.sigma() *
               tex.value(g, TextureFilter::None, 0.5f);
    };
    for (float x : {0.3f, 1.1f, 2.6f}) {
        const SurfacePoint sp = groundPoint(x, 0.4f * x, false);
        const glm::vec3 n = materials.evaluate(sp).normal;
        const float h = 1e-3f / kUvScale;
        const glm::vec3 p = sp.position;
        const double dx =
            (height(p + glm::vec3(h, 0, 0)) - height(p - glm::vec3(h, 0, 0))) / (2 * h);
        const double dz =
            (height(p + glm::vec3(0, 0, h)) - height(p - glm::vec3(0, 0, h))) / (2 * h);
        const glm::vec3 e = glm::normalize(glm::vec3(-dx / kUvScale, 1.0, -dz / kUvScale));
        EXPECT_NEAR(n.x, e.x, 2e-3f);
        EXPECT_NEAR(n.z, e.z, 2e-3f);
        EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
    }
}

// Steep relief (height 1e6 per sigma), seen from both sides: every normal is finite, unit and on
// the geometric normal's side of the viewer (else the unbumped normal). The 2000 points, a few
// hundredths of a kernel radius apart, cross many kernels' cut circles, where the truncated
// kernels step.
TEST(Relief, NormalsStayFiniteUnitAndOnTheViewersSideAtGrazingSlopesAndCuts) {
    for (NoiseSpace space : {NoiseSpace::Uv, NoiseSpace::Surface}) {
        for (float height : {0.5f, 1e6f}) {
            const Scene s = reliefScene(reliefDefinition(space, height));
            const TextureStore store(s);
            for (TextureFilter filter : {TextureFilter::None, TextureFilter::Analytic}) {
                MaterialOptions options;
                options.textureFilter = filter;
                const MaterialSystem materials(s, store, options);
                for (int i = 0; i < 2000; ++i) {
                    SurfacePoint sp = groundPoint(0.013f * i, 0.0071f * i, i % 3 == 0);
                    sp.frontFacing = i % 2 == 0;
                    const float side = sp.frontFacing ? 1.0f : -1.0f;
                    sp.shadingNormal = sp.geometricNormal = side * glm::vec3(0.0f, 1.0f, 0.0f);
                    if (filter == TextureFilter::Analytic) {
                        sp.uvJacobian[0] = glm::mat2(2e-3f, 0.0f, 0.0f, 9e-3f);
                        sp.dpdx = glm::vec3(2e-3f, 0.0f, 0.0f);
                        sp.dpdy = glm::vec3(0.0f, 0.0f, 9e-3f);
                    }
                    const ShadingInputs in = materials.evaluate(sp);
                    ASSERT_TRUE(std::isfinite(in.normal.x) && std::isfinite(in.normal.y) &&
                                std::isfinite(in.normal.z));
                    ASSERT_NEAR(glm::length(in.normal), 1.0f, 1e-4f);
                    ASSERT_GT(glm::dot(in.normal, sp.geometricNormal), 0.0f);
                    ASSERT_TRUE(std::isfinite(in.roughness));
                    ASSERT_LE(in.roughness, 1.0f);
                }
            }
        }
    }
}

TEST(Relief, RoughnessTransferAddsTheFilteredAwaySlopeVarianceToAlphaSquared) {
    const Scene s = reliefScene(reliefDefinition());
    const TextureStore store(s);
    MaterialOptions transfer, plain, none;
    plain.roughnessTransfer = false;
    none.textureFilter = TextureFilter::None;
    const MaterialSystem withTransfer(s, store, transfer), without(s, store, plain),
        unfiltered(s, store, none);
    const NoiseTexture& tex = s.noises[0];
    const double k = tex.definition().output.height / tex.sigma();
    const double everything = k * k * tex.unfilteredGradientTrace();  // K^2 x unfiltered trace
    float previous = 0.0f;
    for (float j : {1e-4f, 2e-3f, 1e-2f, 0.1f, 1.0f, 3.0f}) {
        SCOPED_TRACE(j);
        SurfacePoint sp = groundPoint(1.3f, 0.6f, false);
        sp.uvJacobian[0] = glm::mat2(j, 0.0f, 0.3f * j, 0.8f * j);
        const NoiseSlope slope =
            reliefSlope(tex, sp.uv[0], sp.uvJacobian[0], TextureFilter::Analytic, 0.5f, true);
        EXPECT_GE(slope.removedVariance, previous);  // a larger footprint removes more
        EXPECT_LE(slope.removedVariance, everything * (1.0 + 1e-6));
        previous = slope.removedVariance;
        const float r = s.materials[0].roughnessFactor;
        const ShadingInputs a = withTransfer.evaluate(sp), b = without.evaluate(sp);
        EXPECT_NEAR(a.roughness, std::pow(r * r * r * r + slope.removedVariance, 0.25f), 1e-5f);
        EXPECT_EQ(b.roughness, r);      // filtered, no transfer
        EXPECT_EQ(a.normal, b.normal);  // the transfer leaves the (filtered) normal alone
        EXPECT_EQ(unfiltered.evaluate(sp).roughness, r);
    }
    // At a footprint of several kernels (3 uv units per pixel: 120 noise units, 3 r at sigma_p
    // 0.5) the bumps are filtered flat and almost all of their slope variance has moved into the
    // roughness.
    EXPECT_GT(previous, 0.9 * everything);
}

TEST(Relief, NormalDerivativesIncludeTheBumpsChangeOfNormal) {
    const Scene s = reliefScene(reliefDefinition());
    const TextureStore store(s);
    const MaterialSystem materials(s, store);
    SurfacePoint sp = groundPoint(0.8f, 1.7f, false);
    sp.uvJacobian[0] = glm::mat2(1e-3f, 0.0f, 0.0f, 1e-3f);
    sp.dpdx = glm::vec3(1e-3f, 0.0f, 0.0f);
    sp.dpdy = glm::vec3(0.0f, 0.0f, 1e-3f);
    glm::vec3 dndx, dndy;
    const glm::vec3 gx(0.01f, 0.0f, 0.0f), gy(0.0f, 0.0f, 0.02f);
    materials.shadingNormalDerivatives(sp, gx, gy, dndx, dndy);
    // The relief's part: the bumped normal one pixel along x minus at the point, to first order.
    SurfacePoint moved = sp;
    moveTextureLookups(moved, {1.0f, 0.0f});
    const glm::vec3 step = materials.evaluate(moved).normal - materials.evaluate(sp).normal;
    EXPECT_GT(glm::length(dndx - gx), 1e-4f);
    EXPECT_NEAR(glm::length(dndx - gx - step), 0.0f, 0.2f * glm::length(step) + 1e-5f);
    EXPECT_GT(glm::length(dndy - gy), 1e-4f);
    // Without relief: the mesh's derivatives unchanged.
    Scene plain = s;
    plain.materials[0].normalTexture = TextureRef{};
    const TextureStore plainStore(plain);
    const MaterialSystem plainMaterials(plain, plainStore);
    plainMaterials.shadingNormalDerivatives(sp, gx, gy, dndx, dndy);
    EXPECT_EQ(dndx, gx);
    EXPECT_EQ(dndy, gy);
}

// ---- the extension ----

GltfBuilder reliefQuad() {
    GltfBuilder b;
    test::addTwoQuads(b);
    b.doc["images"] = {{{"uri", test::kGreyPng}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["extensionsUsed"] = {kReliefExt};
    b.doc["extensions"][kReliefExt]["noises"] = {
        {{"type", "isotropic"}, {"uvScale", 16.0}, {"output", {{"height", 0.3}}}},
        {{"type", "isotropic"}, {"output", {{"colors", {{0, 0, 0}, {1, 1, 1}}}}}},
    };
    json info = {{"index", 0}, {"scale", 0.75}, {"extensions", {{kReliefExt, {{"noise", 0}}}}}};
    b.doc["materials"] = {
        {{"name", "On the textureInfo"}, {"normalTexture", info}},
        {{"name", "On the material"},
         {"extensions", {{kReliefExt, {{"normalTexture", {{"noise", 0}, {"scale", -2.0}}}}}}}},
    };
    return b;
}

TEST(ReliefExtension, HeightNoiseOnNormalTextureLandsInTheScene) {
    const Scene s = loadGltf(reliefQuad().writeGltf(test::freshTestDir(), "relief"));
    ASSERT_EQ(s.noises.size(), 2u);
    EXPECT_EQ(s.noises[0].definition().output.kind, NoiseOutput::Kind::Height);
    EXPECT_FLOAT_EQ(s.noises[0].definition().output.height, 0.3f);
    EXPECT_EQ(s.materials[0].normalTexture.noise, 0);
    EXPECT_EQ(s.materials[0].normalTexture.texture, -1);
    EXPECT_FLOAT_EQ(s.materials[0].normalTexture.scale, 0.75f);
    EXPECT_EQ(s.materials[1].normalTexture.noise, 0);
    EXPECT_FLOAT_EQ(s.materials[1].normalTexture.scale, -2.0f);
}

struct ReliefBadCase {
    const char* name;
    std::function<void(json& doc)> edit;
    std::vector<std::string> fragments;
};

TEST(ReliefExtension, BadReliefNamesTheField) {
    const std::string noise0 = "extensions.GABORTRACE_gabor_noise.noises[0]";
    const std::string onMaterial = "materials[1].extensions.GABORTRACE_gabor_noise.normalTexture";
    auto height = [](json v) {
        return [v](json& d) { d["extensions"][kReliefExt]["noises"][0]["output"]["height"] = v; };
    };
    const std::vector<ReliefBadCase> cases = {
        {"height zero", height(0.0), {noise0 + ".output.height: must be finite and in (0, 1e6]"}},
        {"height negative",
         height(-1.0),
         {"output.height: must be finite and in (0, 1e6] (got -1)"}},
        {"height huge", height(1e7), {"output.height: must be finite and in (0, 1e6]"}},
        {"height not a number", height("tall"), {noise0 + ".output.height: expected a number"}},
        {"two output kinds",
         [](json& d) {
             d["extensions"][kReliefExt]["noises"][0]["output"]["range"] = {0, 1};
         },
         {noise0 + ".output: has both"}},
        {"scale not a number",
         [&](json& d) {
             d["materials"][1]["extensions"][kReliefExt]["normalTexture"]["scale"] = "x";
         },
         {onMaterial + ".scale: expected a finite number"}},
        {"scale huge",
         [&](json& d) {
             d["materials"][1]["extensions"][kReliefExt]["normalTexture"]["scale"] = 1e9;
         },
         {onMaterial + ".scale: expected a finite number"}},
        {"unknown field on the reference",
         [&](json& d) { d["materials"][1]["extensions"][kReliefExt]["normalTexture"]["bump"] = 1; },
         {onMaterial + ".bump: unknown field"}},
        {"colour noise on normalTexture",
         [&](json& d) {
             d["materials"][1]["extensions"][kReliefExt]["normalTexture"]["noise"] = 1;
         },
         {"extensions.GABORTRACE_gabor_noise.noises[1].output",
          "normalTexture takes relief only (output {\"height\": h}), not colors"}},
        {"relief on baseColorTexture",
         [&](json& d) {
             d["materials"][1]["extensions"][kReliefExt]["baseColorTexture"] = {{"noise", 0}};
         },
         {noise0 + ".output",
          "baseColorTexture): output height is relief, which only "
          "normalTexture takes"}},
        {"noise on occlusionTexture",
         [](json& d) {
             d["materials"][1]["occlusionTexture"] = {
                 {"index", 0}, {"extensions", {{kReliefExt, {{"noise", 0}}}}}};
         },
         {"materials[1].occlusionTexture.extensions.GABORTRACE_gabor_noise: Gabor noise can stand "
          "in only for baseColorTexture, metallicRoughnessTexture, normalTexture, "
          "transmissionTexture, sheenColorTexture and clearcoatRoughnessTexture"}},
        {"noise on emissiveTexture",
         [](json& d) {
             d["materials"][1]["emissiveTexture"] = {
                 {"index", 0}, {"extensions", {{kReliefExt, {{"noise", 0}}}}}};
         },
         {"materials[1].emissiveTexture.extensions.GABORTRACE_gabor_noise: Gabor noise can stand "
          "in only for"}},
        {"occlusion on the material",
         [](json& d) {
             d["materials"][1]["extensions"][kReliefExt]["occlusionTexture"] = {{"noise", 0}};
         },
         {"materials[1].extensions.GABORTRACE_gabor_noise.occlusionTexture: unknown field"}},
    };
    for (const ReliefBadCase& c : cases) {
        SCOPED_TRACE(c.name);
        GltfBuilder b = reliefQuad();
        c.edit(b.doc);
        expectLoadError(b.writeGltf(test::freshTestDir(), "bad"), c.fragments);
    }
}

TEST(ReliefExtension, ReliefSceneLoadsAndBumpsBothMaterials) {
    const Scene s = loadGltf(GABORTRACE_SOURCE_DIR "/scenes/relief.gltf");
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    ASSERT_EQ(s.noises.size(), 2u);
    int relief = 0;
    for (const Material& m : s.materials)
        relief +=
            m.normalTexture.noise >= 0 &&
            s.noises[static_cast<std::size_t>(m.normalTexture.noise)].definition().output.kind ==
                NoiseOutput::Kind::Height;
    EXPECT_EQ(relief, 2);
    EXPECT_EQ(s.noises[1].space(), NoiseSpace::Surface);
    EXPECT_EQ(s.noises[1].definition().params.type, gabor::NoiseType::Anisotropic);
}

TEST(ReliefExtension, ReliefScenePassesTheKhronosValidator) {
    if (std::system("command -v node > /dev/null 2>&1") != 0) GTEST_SKIP() << "no node";
    const std::string command =
        "node " GABORTRACE_SOURCE_DIR "/tests/image/validate_gltf.js " GABORTRACE_SOURCE_DIR
        "/scenes/relief.gltf 2>&1";
    FILE* pipe = ::popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string output;
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe))
        output += buffer;
    const int status = ::pclose(pipe);
    ASSERT_TRUE(WIFEXITED(status)) << output;
    if (WEXITSTATUS(status) == 77) GTEST_SKIP() << output;
    EXPECT_EQ(WEXITSTATUS(status), 0) << output;
    EXPECT_NE(output.find(": 0 errors, 0 warnings"), std::string::npos) << output;
}

}  // namespace
}  // namespace gabortrace
