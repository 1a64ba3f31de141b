// Gabor noise textures in glTF (GABORTRACE_gabor_noise): the texture's evaluation (uv to noise
// map, 3-sigma normalisation, the three output mappings, filtered against unfiltered), the
// extension's values landing in the Scene, every kind of malformed definition or reference
// failing with one line naming the file and the field, the material system reading the noise,
// and the example scene under scenes/ loading.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "expect_scene_error.h"
#include "gabor/filter.h"
#include "gabor/solid_noise.h"
#include "gabor/statistics.h"
#include "gabor/surface_noise.h"
#include "gltf_test_builder.h"
#include "noise_test_scenes.h"
#include "scene/gltf_loader.h"
#include "shading/material.h"
#include "shading/textures.h"
#include "texture/noise_texture.h"

namespace gabortrace {
namespace {

using nlohmann::json;
using test::expectLoadError;
using test::GltfBuilder;

using test::kGreyPng;
constexpr const char* kExt = test::kNoiseExtension;

NoiseDefinition colorsDefinition() {
    NoiseDefinition d;
    d.params.type = gabor::NoiseType::Anisotropic;
    d.params.impulsesPerKernel = 16;
    d.output.kind = NoiseOutput::Kind::Colors;
    d.output.colors[0] = glm::vec3(0.1f, 0.2f, 0.3f);
    d.output.colors[1] = glm::vec3(0.9f, 0.6f, 0.5f);
    return d;
}

// ---- the texture itself ----

TEST(NoiseTexture, NormalisationUsesThreeSigmaOfTheUnfilteredNoise) {
    const NoiseTexture tex(colorsDefinition());
    EXPECT_DOUBLE_EQ(tex.sigma(), std::sqrt(gabor::analyticVariance(tex.definition().params)));
    const float s3 = static_cast<float>(3.0 * tex.sigma());
    EXPECT_NEAR(tex.normalize(-s3), 0.0f, 1e-6f);
    EXPECT_NEAR(tex.normalize(s3), 1.0f, 1e-6f);
    EXPECT_NEAR(tex.normalize(0.0f), 0.5f, 1e-6f);
    EXPECT_NEAR(tex.normalize(s3 / 3.0f), 0.5f + 0.5f / 3.0f, 1e-6f);
    EXPECT_EQ(tex.normalize(-10.0f * s3), 0.0f);  // clamped
    EXPECT_EQ(tex.normalize(10.0f * s3), 1.0f);
    EXPECT_EQ(tex.normalize(std::numeric_limits<float>::quiet_NaN()), 0.0f);
}

TEST(NoiseTexture, TwoColoursAtMinusAndPlusThreeSigma) {
    const NoiseTexture tex(colorsDefinition());
    const float s3 = static_cast<float>(3.0 * tex.sigma());
    const glm::vec3 lo = tex.map(tex.normalize(-s3)), hi = tex.map(tex.normalize(s3));
    const glm::vec3 mid = tex.map(tex.normalize(0.0f));
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(lo[c], tex.definition().output.colors[0][c], 1e-6f);
        EXPECT_NEAR(hi[c], tex.definition().output.colors[1][c], 1e-6f);
        EXPECT_NEAR(mid[c], 0.5f * (lo[c] + hi[c]), 1e-6f);
    }
    // Linear in N between the two: a quarter of the way.
    const glm::vec3 q = tex.map(tex.normalize(-0.5f * s3));
    EXPECT_NEAR(q.r, lo.r + 0.25f * (hi.r - lo.r), 1e-6f);
}

TEST(NoiseTexture, ScalarRangeGivesAGreyTexel) {
    NoiseDefinition d = colorsDefinition();
    d.output.kind = NoiseOutput::Kind::Range;
    d.output.range[0] = 0.2f;
    d.output.range[1] = 0.7f;
    const NoiseTexture tex(d);
    const float s3 = static_cast<float>(3.0 * tex.sigma());
    EXPECT_NEAR(tex.map(tex.normalize(-s3)).g, 0.2f, 1e-6f);
    EXPECT_NEAR(tex.map(tex.normalize(s3)).g, 0.7f, 1e-6f);
    const glm::vec3 v = tex.map(tex.normalize(0.4f * s3));
    EXPECT_NEAR(v.g, 0.2f + 0.5f * (0.5f + 0.2f), 1e-6f);
    EXPECT_EQ(v.r, v.g);
    EXPECT_EQ(v.b, v.g);
    // An inverted range runs the other way.
    d.output.range[0] = 0.9f;
    d.output.range[1] = 0.1f;
    EXPECT_NEAR(NoiseTexture(d).map(1.0f).g, 0.1f, 1e-6f);
}

TEST(NoiseTexture, RampInterpolatesItsStopsLinearly) {
    NoiseDefinition d = colorsDefinition();
    d.output.kind = NoiseOutput::Kind::Ramp;
    d.output.ramp = {
        {0.0f, {0.0f, 0.0f, 0.0f}}, {0.25f, {1.0f, 0.0f, 0.0f}}, {1.0f, {1.0f, 1.0f, 0.5f}}};
    const NoiseTexture tex(d);
    EXPECT_NEAR(tex.map(0.25f).r, 1.0f, 1e-6f);
    EXPECT_NEAR(tex.map(0.125f).r, 0.5f, 1e-6f);
    EXPECT_NEAR(tex.map(0.625f).g, 0.5f, 1e-6f);
    EXPECT_NEAR(tex.map(0.625f).b, 0.25f, 1e-6f);
    // At the normalised values of -3 sigma and +3 sigma: the end stops.
    const float s3 = static_cast<float>(3.0 * tex.sigma());
    EXPECT_NEAR(tex.map(tex.normalize(-s3)).r, 0.0f, 1e-6f);
    EXPECT_NEAR(tex.map(tex.normalize(s3)).b, 0.5f, 1e-6f);
}

TEST(NoiseTexture, UvScaleAppliesAfterUvTransformAndScalesTheJacobian) {
    NoiseDefinition d = colorsDefinition();
    // uvTransform: rotate by 90 degrees and offset (0.5, 0.25); uvScale (8, 4) afterwards.
    glm::mat3 t(1.0f);
    t[0] = glm::vec3(0.0f, 1.0f, 0.0f);
    t[1] = glm::vec3(-1.0f, 0.0f, 0.0f);
    t[2] = glm::vec3(0.5f, 0.25f, 1.0f);
    glm::mat3 s(1.0f);
    s[0][0] = 8.0f;
    s[1][1] = 4.0f;
    d.uvToNoise = s * t;
    const NoiseTexture tex(d);
    const glm::vec2 x = tex.noisePoint({0.1f, 0.3f});
    EXPECT_NEAR(x.x, 8.0f * (-0.3f + 0.5f), 1e-5f);
    EXPECT_NEAR(x.y, 4.0f * (0.1f + 0.25f), 1e-5f);
    const glm::mat2 juv(glm::vec2(0.01f, 0.002f), glm::vec2(-0.003f, 0.02f));
    const glm::mat2 j = tex.noiseJacobian(juv);
    // Column 0 is d(noise)/dpx = S R (du/dpx, dv/dpx).
    EXPECT_NEAR(j[0][0], 8.0f * -0.002f, 1e-7f);
    EXPECT_NEAR(j[0][1], 4.0f * 0.01f, 1e-7f);
    EXPECT_NEAR(j[1][0], 8.0f * -0.02f, 1e-7f);
    EXPECT_NEAR(j[1][1], 4.0f * -0.003f, 1e-7f);
    // The filtered value goes through that Jacobian.
    for (float u : {0.05f, 0.4f, 0.77f}) {
        const glm::vec2 uv(u, 1.0f - u);
        EXPECT_EQ(tex.value(uv, juv, TextureFilter::Analytic, 0.5f),
                  gabor::evaluateFiltered(tex.noise(), tex.noisePoint(uv), j, 0.5f));
        EXPECT_EQ(tex.value(uv, juv, TextureFilter::None, 0.5f),
                  tex.noise().evaluate(tex.noisePoint(uv)));
    }
}

TEST(NoiseTexture, ZeroJacobianIsUnfilteredAndHugeFootprintGivesTheMeanColour) {
    NoiseDefinition d = colorsDefinition();
    d.uvToNoise = glm::mat3(glm::vec3(64.0f, 0, 0), glm::vec3(0, 64.0f, 0), glm::vec3(0, 0, 1));
    const NoiseTexture tex(d);
    const glm::mat2 zero(0.0f);
    const glm::mat2 huge(glm::vec2(1e4f, 0.0f), glm::vec2(0.0f, 1e4f));
    const glm::vec3 mean = 0.5f * (d.output.colors[0] + d.output.colors[1]);
    double spread = 0.0;
    for (int i = 0; i < 64; ++i) {
        const glm::vec2 uv(0.013f * i, 0.29f + 0.007f * i);
        const glm::vec3 unfiltered = tex.evaluate(uv, zero, TextureFilter::None, 0.5f);
        const glm::vec3 filtered0 = tex.evaluate(uv, zero, TextureFilter::Analytic, 0.5f);
        EXPECT_EQ(filtered0, unfiltered) << i;
        spread += std::abs(unfiltered.r - mean.r);
        const glm::vec3 blurred = tex.evaluate(uv, huge, TextureFilter::Analytic, 0.5f);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(blurred[c], mean[c], 1e-4f) << i;
        // None ignores the footprint entirely.
        EXPECT_EQ(tex.evaluate(uv, huge, TextureFilter::None, 0.5f), unfiltered);
    }
    EXPECT_GT(spread / 64.0, 0.03) << "the unfiltered noise should not sit at its mean";
    // A moderate footprint lies in between: smaller deviations than unfiltered.
    const glm::mat2 mid(glm::vec2(0.05f, 0.0f), glm::vec2(0.0f, 0.05f));  // 3.2 noise units/px
    double devUnfiltered = 0.0, devFiltered = 0.0;
    for (int i = 0; i < 256; ++i) {
        const glm::vec2 uv(0.0371f * i, 0.0113f * i);
        devUnfiltered += std::pow(tex.value(uv, zero, TextureFilter::Analytic, 0.5f), 2.0);
        devFiltered += std::pow(tex.value(uv, mid, TextureFilter::Analytic, 0.5f), 2.0);
    }
    EXPECT_LT(devFiltered, 0.8 * devUnfiltered);
    EXPECT_GT(devFiltered, 0.0);
    // Non-finite uv: the mean.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(tex.value({nan, 0.0f}, zero, TextureFilter::None, 0.5f), 0.0f);
}

TEST(NoiseTexture, InvalidDefinitionsThrowNamingTheField) {
    const auto expectInvalid = [](const NoiseDefinition& d, const std::string& field) {
        SCOPED_TRACE(field);
        EXPECT_NE(validateNoiseDefinition(d).rfind(field + ":", 0), std::string::npos)
            << validateNoiseDefinition(d);
        EXPECT_THROW(NoiseTexture{d}, std::invalid_argument);
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(validateNoiseDefinition(colorsDefinition()), "");
    NoiseDefinition d = colorsDefinition();
    d.params.a = nan;
    expectInvalid(d, "a");
    d = colorsDefinition();
    d.params.a = -1.0;
    expectInvalid(d, "a");
    d = colorsDefinition();
    d.params.K = 0.0;
    expectInvalid(d, "K");
    d = colorsDefinition();
    d.params.F0 = nan;
    expectInvalid(d, "F0");
    d = colorsDefinition();
    d.params.w0Min = nan;  // NaN is refused even where the type does not read it
    expectInvalid(d, "w0Range[0]");
    d = colorsDefinition();
    d.params.impulsesPerKernel = 0;
    expectInvalid(d, "impulses");
    d = colorsDefinition();
    d.texCoord = 2;
    expectInvalid(d, "texCoord");
    d = colorsDefinition();
    d.uvToNoise[1][1] = 0.0f;  // singular
    expectInvalid(d, "uvTransform");
    d = colorsDefinition();
    d.uvToNoise[2][0] = static_cast<float>(nan);
    expectInvalid(d, "uvTransform");
    d = colorsDefinition();
    d.output.colors[1].g = static_cast<float>(nan);
    expectInvalid(d, "output.colors[1][1]");
    d = colorsDefinition();
    d.output.kind = NoiseOutput::Kind::Range;
    d.output.range[1] = 1.5f;
    expectInvalid(d, "output.range[1]");
    d = colorsDefinition();
    d.output.kind = NoiseOutput::Kind::Ramp;
    d.output.ramp = {{0.5f, glm::vec3(0.0f)}};
    expectInvalid(d, "output.ramp");
    d.output.ramp = {{0.5f, glm::vec3(0.0f)}, {0.4f, glm::vec3(1.0f)}};
    expectInvalid(d, "output.ramp[1][0]");
}

TEST(NoiseTexture, TextureFilterNames) {
    EXPECT_EQ(parseTextureFilter("none"), TextureFilter::None);
    EXPECT_EQ(parseTextureFilter("analytic"), TextureFilter::Analytic);
    EXPECT_FALSE(parseTextureFilter("Analytic"));
    EXPECT_FALSE(parseTextureFilter(""));
    EXPECT_EQ(toString(TextureFilter::None), "none");
    EXPECT_EQ(toString(TextureFilter::Analytic), "analytic");
}

// ---- the glTF extension ----

// A unit quad in the XY plane with TEXCOORD_0 = (x, y), two materials (the first with a
// fallback base colour texture), and two noise definitions referenced from them.
GltfBuilder noiseQuad() {
    GltfBuilder b;
    test::addTwoQuads(b);
    b.doc["images"] = {{{"uri", kGreyPng}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["extensionsUsed"] = {kExt};
    b.doc["extensions"][kExt]["noises"] = {
        {{"name", "stripes"},
         {"type", "anisotropic"},
         {"K", 2.0},
         {"a", 0.04},
         {"F0", 0.1},
         {"w0", 0.3},
         {"impulses", 24},
         {"seed", 4000000000u},
         {"seeding", "paper"},
         {"window", "smooth"},
         {"space", "uv"},
         {"texCoord", 0},
         {"uvScale", {16.0, 8.0}},
         {"uvTransform", {0.0, 1.0, -1.0, 0.0, 0.5, 0.25}},
         {"output", {{"colors", {{0.1, 0.2, 0.3}, {0.9, 0.8, 0.7}}}}}},
        {{"type", "bandlimited"},
         {"F0Range", {0.05, 0.1}},
         {"w0Range", {0.0, 1.0}},
         {"uvScale", 32.0},
         {"output",
          {{"ramp", {{0.0, {0.0, 0.0, 0.0}}, {0.5, {1.0, 0.5, 0.0}}, {1.0, {1.0, 1.0, 1.0}}}}}}},
        {{"type", "isotropic"}, {"F0", 0.08}, {"output", {{"range", {0.2, 0.6}}}}},
    };
    const json ref0 = {{"extensions", {{kExt, {{"noise", 0}}}}}};
    json base = ref0;
    base["index"] = 0;
    b.doc["materials"] = {
        {{"name", "Ground"},
         {"pbrMetallicRoughness",
          {{"baseColorTexture", base},
           {"metallicRoughnessTexture",
            {{"index", 0}, {"extensions", {{kExt, {{"noise", 2}}}}}}}}}},
        {{"name", "Plain"},
         {"pbrMetallicRoughness", {{"metallicFactor", 0.0}}},
         {"extensions", {{kExt, {{"baseColorTexture", {{"noise", 1}}}}}}}},
    };
    return b;
}

TEST(NoiseExtension, DefinitionsAndReferencesLandInTheScene) {
    const auto file = noiseQuad().writeGltf(test::freshTestDir(), "good");
    const Scene s = loadGltf(file);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    ASSERT_EQ(s.noises.size(), 3u);

    const NoiseDefinition& d0 = s.noises[0].definition();
    EXPECT_EQ(d0.name, "stripes");
    EXPECT_EQ(d0.params.type, gabor::NoiseType::Anisotropic);
    EXPECT_DOUBLE_EQ(d0.params.K, 2.0);
    EXPECT_DOUBLE_EQ(d0.params.a, 0.04);
    EXPECT_DOUBLE_EQ(d0.params.F0, 0.1);
    EXPECT_DOUBLE_EQ(d0.params.w0, 0.3);
    EXPECT_EQ(d0.params.impulsesPerKernel, 24);
    EXPECT_EQ(d0.params.seed, 4000000000u);
    EXPECT_EQ(d0.params.seeding, gabor::Seeding::Paper);
    EXPECT_EQ(d0.params.window, gabor::Window::Smooth);
    EXPECT_EQ(d0.space, NoiseSpace::Uv);
    EXPECT_EQ(d0.texCoord, 0);
    // uv (0.1, 0.3) -> rotate (-0.3, 0.1) -> offset (0.2, 0.35) -> scale (3.2, 2.8).
    const glm::vec2 x = s.noises[0].noisePoint({0.1f, 0.3f});
    EXPECT_NEAR(x.x, 3.2f, 1e-5f);
    EXPECT_NEAR(x.y, 2.8f, 1e-5f);
    EXPECT_EQ(d0.output.kind, NoiseOutput::Kind::Colors);
    EXPECT_FLOAT_EQ(d0.output.colors[1].g, 0.8f);

    const NoiseDefinition& d1 = s.noises[1].definition();
    EXPECT_EQ(d1.params.type, gabor::NoiseType::BandLimited);
    EXPECT_DOUBLE_EQ(d1.params.F0Min, 0.05);
    EXPECT_DOUBLE_EQ(d1.params.F0Max, 0.1);
    EXPECT_DOUBLE_EQ(d1.params.w0Max, 1.0);
    EXPECT_EQ(d1.params.impulsesPerKernel, 64);  // defaults
    EXPECT_EQ(d1.params.seed, 1u);
    EXPECT_EQ(d1.params.seeding, gabor::Seeding::Mixed);
    EXPECT_EQ(d1.params.window, gabor::Window::Truncated);
    EXPECT_NEAR(s.noises[1].noisePoint({0.5f, 0.25f}).y, 8.0f, 1e-5f);
    ASSERT_EQ(d1.output.kind, NoiseOutput::Kind::Ramp);
    ASSERT_EQ(d1.output.ramp.size(), 3u);
    EXPECT_FLOAT_EQ(d1.output.ramp[1].position, 0.5f);
    EXPECT_FLOAT_EQ(d1.output.ramp[1].color.g, 0.5f);
    EXPECT_EQ(s.noises[2].definition().output.kind, NoiseOutput::Kind::Range);
    EXPECT_FLOAT_EQ(s.noises[2].definition().output.range[1], 0.6f);

    ASSERT_EQ(s.materials.size(), 2u);
    // The noise replaces the fallback texture, which stays loaded for nothing but other viewers.
    EXPECT_EQ(s.materials[0].baseColorTexture.noise, 0);
    EXPECT_EQ(s.materials[0].baseColorTexture.texture, -1);
    EXPECT_EQ(s.materials[0].metallicRoughnessTexture.noise, 2);
    EXPECT_EQ(s.materials[1].baseColorTexture.noise, 1);
    EXPECT_EQ(s.materials[1].metallicRoughnessTexture.noise, -1);
    EXPECT_EQ(s.textures.size(), 1u);
}

// The three 3D spaces: their fields land in the definitions, with the defaults (object
// coordinates, scale 1) where a field is absent; TANGENT is required where "tangent" orients.
TEST(NoiseExtension, SurfaceSlicedAndSolidDefinitionsLandInTheScene) {
    GltfBuilder b = noiseQuad();
    json& noises = b.doc["extensions"][kExt]["noises"];
    for (json& n : noises)
        for (const char* key : {"texCoord", "uvScale", "uvTransform"})
            n.erase(key);
    noises[0]["space"] = "surface";
    noises[0]["coordinates"] = "world";
    noises[0]["scale"] = 8.0;
    noises[0]["direction"] = "tangent";
    noises[1]["space"] = "sliced";
    noises[1]["w0Range"] = {0.0, 6.283185307179586};  // sliced kernels cover the sphere
    noises[2]["space"] = "solid";
    noises[2]["scale"] = 0.5;
    noises.push_back({{"type", "anisotropic"},
                      {"space", "sliced"},
                      {"direction", {0.0, 2.0, 0.0}},
                      {"output", {{"range", {0, 1}}}}});
    const int tangent = b.addFloats({1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}, "VEC4", 4);
    b.doc["meshes"][0]["primitives"][0]["attributes"]["TANGENT"] = tangent;
    const Scene s = loadGltf(b.writeGltf(test::freshTestDir(), "spaces"));
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    ASSERT_EQ(s.noises.size(), 4u);
    const NoiseDefinition& d0 = s.noises[0].definition();
    EXPECT_EQ(d0.space, NoiseSpace::Surface);
    EXPECT_EQ(d0.coordinates, NoiseCoordinates::World);
    EXPECT_FLOAT_EQ(d0.scale, 8.0f);
    EXPECT_EQ(d0.directionSource, NoiseDirection::Tangent);
    EXPECT_DOUBLE_EQ(d0.params.w0, 0.3);  // the angle from the field
    EXPECT_DOUBLE_EQ(s.noises[0].sigma(), std::sqrt(gabor::analyticSurfaceVariance(d0.params)));
    const NoiseDefinition& d1 = s.noises[1].definition();
    EXPECT_EQ(d1.space, NoiseSpace::Sliced);
    EXPECT_EQ(d1.coordinates, NoiseCoordinates::Object);
    EXPECT_FLOAT_EQ(d1.scale, 1.0f);
    EXPECT_EQ(d1.directionSource, NoiseDirection::None);
    const NoiseDefinition& d2 = s.noises[2].definition();
    EXPECT_EQ(d2.space, NoiseSpace::Solid);
    EXPECT_FLOAT_EQ(d2.scale, 0.5f);
    gabor::SolidParams solid;
    solid.noise = d2.params;
    EXPECT_DOUBLE_EQ(s.noises[2].sigma(), std::sqrt(gabor::analyticSolidVariance(solid)));
    const NoiseDefinition& d3 = s.noises[3].definition();
    EXPECT_EQ(d3.directionSource, NoiseDirection::Constant);
    EXPECT_EQ(d3.direction, glm::vec3(0.0f, 2.0f, 0.0f));
    EXPECT_TRUE(needsDirection(d3));
    EXPECT_FALSE(needsDirection(d1));

    // Without TANGENT on the mesh, "tangent" has nothing to read.
    b.doc["meshes"][0]["primitives"][0]["attributes"].erase("TANGENT");
    b.doc["meshes"][0]["name"] = "floor";
    expectLoadError(b.writeGltf(test::freshTestDir(), "notangent"),
                    {"noises[0]: noise 'stripes' on material 'Ground' "
                     "(materials[0].baseColorTexture) is oriented by \"tangent\", which mesh "
                     "'floor' does not have"});
}

TEST(NoiseExtension, ASecondUvSetIsReadWhereTheDefinitionSaysSo) {
    GltfBuilder b = noiseQuad();
    const int uv1 = b.addFloats({0, 0, 2, 0, 2, 2, 0, 2}, "VEC2", 2);
    b.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = uv1;
    b.doc["extensions"][kExt]["noises"][0]["texCoord"] = 1;
    const Scene s = loadGltf(b.writeGltf(test::freshTestDir(), "uv1"));
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    EXPECT_EQ(s.materials[0].baseColorTexture.texCoord, 1);
    EXPECT_EQ(s.materials[0].metallicRoughnessTexture.texCoord, 0);
}

// UV noise on a mesh without that uv set would be constant there: the load fails, naming the
// noise, the material and the mesh (docs/gltf-extension.md, "Meshes without uv").
TEST(NoiseExtension, MissingUvSetIsAnErrorNamingNoiseMaterialAndMesh) {
    GltfBuilder b = noiseQuad();
    b.doc["extensions"][kExt]["noises"][1]["texCoord"] = 1;  // material 1's mesh has no set 1
    b.doc["extensions"][kExt]["noises"][1]["name"] = "speckle";
    b.doc["meshes"][1]["name"] = "right quad";
    expectLoadError(b.writeGltf(test::freshTestDir(), "nouv"),
                    {"extensions.GABORTRACE_gabor_noise.noises[1]: noise 'speckle' on material "
                     "'Plain' (materials[1].baseColorTexture) reads TEXCOORD_1, which mesh "
                     "'right quad' does not have",
                     "\"space\": \"surface\""});
}

TEST(NoiseExtension, AMeshWithoutAnyUvTakesSurfaceNoise) {
    GltfBuilder b;
    test::addTwoQuads(b, /*withUv=*/false);
    b.doc["extensionsUsed"] = {kExt};
    b.doc["extensions"][kExt]["noises"] = {
        {{"type", "isotropic"}, {"space", "surface"}, {"output", {{"range", {0, 1}}}}}};
    b.doc["materials"] = {
        {{"name", "A"}, {"extensions", {{kExt, {{"baseColorTexture", {{"noise", 0}}}}}}}},
        {{"name", "B"}}};
    const Scene s = loadGltf(b.writeGltf(test::freshTestDir(), "uvless"));
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    ASSERT_EQ(s.noises.size(), 1u);
    EXPECT_EQ(s.noises[0].space(), NoiseSpace::Surface);
    EXPECT_EQ(s.materials[0].baseColorTexture.noise, 0);
    // The same file with uv-space noise is refused.
    b.doc["extensions"][kExt]["noises"][0].erase("space");
    expectLoadError(b.writeGltf(test::freshTestDir(), "uvless-uv"),
                    {"reads TEXCOORD_0, which mesh 'meshes[0]' does not have"});
}

TEST(NoiseExtension, NotListedInExtensionsUsedWarns) {
    GltfBuilder b = noiseQuad();
    b.doc.erase("extensionsUsed");
    const Scene s = loadGltf(b.writeGltf(test::freshTestDir(), "unlisted"));
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("extensionsUsed"), std::string::npos) << s.warnings[0];
    EXPECT_EQ(s.noises.size(), 3u);
}

struct BadCase {
    const char* name;
    std::function<void(json& doc)> edit;
    std::vector<std::string> fragments;
};

TEST(NoiseExtension, MalformedDefinitionsNameTheField) {
    const std::string n0 = "extensions.GABORTRACE_gabor_noise.noises[0]";
    const std::string n1 = "extensions.GABORTRACE_gabor_noise.noises[1]";
    const auto def = [](json& doc, int i) -> json& { return doc["extensions"][kExt]["noises"][i]; };
    // The definition moved to a 3D space, without its uv fields.
    const auto to3d = [](json& n, const char* space) -> json& {
        for (const char* key : {"texCoord", "uvScale", "uvTransform"})
            n.erase(key);
        n["space"] = space;
        return n;
    };
    const std::vector<BadCase> cases = {
        {"type wrong type",
         [&](json& d) { def(d, 0)["type"] = 3; },
         {n0 + ".type: expected a string"}},
        {"type unknown",
         [&](json& d) { def(d, 0)["type"] = "perlin"; },
         {n0 + ".type: 'perlin' is not anisotropic, isotropic or bandlimited"}},
        {"type missing", [&](json& d) { def(d, 0).erase("type"); }, {n0 + ".type: missing"}},
        {"output missing",
         [&](json& d) { def(d, 2).erase("output"); },
         {"noises[2].output: missing"}},
        {"a zero", [&](json& d) { def(d, 0)["a"] = 0.0; }, {n0 + ".a: must be finite and > 0"}},
        {"a negative",
         [&](json& d) { def(d, 1)["a"] = -0.5; },
         {n1 + ".a: must be finite and > 0"}},
        {"a string", [&](json& d) { def(d, 0)["a"] = "0.05"; }, {n0 + ".a: expected a number"}},
        {"a too small", [&](json& d) { def(d, 0)["a"] = 1e-9; }, {n0 + ".a: must lie in"}},
        {"K zero", [&](json& d) { def(d, 0)["K"] = 0; }, {n0 + ".K: must be finite and > 0"}},
        {"F0 negative",
         [&](json& d) { def(d, 0)["F0"] = -0.1; },
         {n0 + ".F0: must be finite and >= 0"}},
        {"impulses zero",
         [&](json& d) { def(d, 0)["impulses"] = 0; },
         {n0 + ".impulses: must be an integer in [1, 1024]"}},
        {"impulses too many",
         [&](json& d) { def(d, 0)["impulses"] = 1025; },
         {n0 + ".impulses: must be an integer in [1, 1024]"}},
        {"impulses fractional",
         [&](json& d) { def(d, 0)["impulses"] = 3.5; },
         {n0 + ".impulses: must be an integer"}},
        {"impulses huge",
         [&](json& d) { def(d, 0)["impulses"] = 1ull << 40; },
         {n0 + ".impulses: must be an integer in [1, 1024]"}},
        {"seed negative",
         [&](json& d) { def(d, 0)["seed"] = -1; },
         {n0 + ".seed: must be an integer in [0, 4294967295]"}},
        {"seed too big",
         [&](json& d) { def(d, 0)["seed"] = 1ull << 32; },
         {n0 + ".seed: must be an integer in [0, 4294967295]"}},
        {"seeding unknown",
         [&](json& d) { def(d, 0)["seeding"] = "random"; },
         {n0 + ".seeding: 'random' is not mixed or paper"}},
        {"window unknown",
         [&](json& d) { def(d, 0)["window"] = "gaussian"; },
         {n0 + ".window: 'gaussian' is not truncated or smooth"}},
        {"window not a string",
         [&](json& d) { def(d, 0)["window"] = 1; },
         {n0 + ".window: expected a string, got 1"}},
        {"F0Range reversed",
         [&](json& d) {
             def(d, 1)["F0Range"] = {0.2, 0.1};
         },
         {n1 + ".F0Range: min 0.2 exceeds max 0.1"}},
        {"F0Range negative",
         [&](json& d) {
             def(d, 1)["F0Range"] = {-0.2, 0.1};
         },
         {n1 + ".F0Range[0]: must be finite and >= 0"}},
        {"F0Range length",
         [&](json& d) { def(d, 1)["F0Range"] = {0.1}; },
         {n1 + ".F0Range: expected an array [min, max]"}},
        {"w0Range element",
         [&](json& d) {
             def(d, 1)["w0Range"] = {0.0, "pi"};
         },
         {n1 + ".w0Range[1]: expected a number"}},
        {"w0Range reversed",
         [&](json& d) {
             def(d, 1)["w0Range"] = {1.0, 0.0};
         },
         {n1 + ".w0Range: min 1 exceeds max 0"}},
        {"w0 on isotropic",
         [&](json& d) { def(d, 2)["w0"] = 1.0; },
         {"noises[2].w0: applies only to anisotropic noise (type is isotropic)"}},
        {"F0Range on anisotropic",
         [&](json& d) {
             def(d, 0)["F0Range"] = {0.1, 0.2};
         },
         {n0 + ".F0Range: applies only to bandlimited noise"}},
        {"unknown field",
         [&](json& d) { def(d, 0)["frequency"] = 0.1; },
         {n0 + ".frequency: unknown field"}},
        {"space unknown",
         [&](json& d) { def(d, 2)["space"] = "volume"; },
         {"noises[2].space: 'volume' is not uv, surface, sliced or solid"}},
        {"space not string",
         [&](json& d) { def(d, 2)["space"] = 3; },
         {"noises[2].space: expected a string"}},
        {"uv field in surface space",
         [&](json& d) { def(d, 0)["space"] = "surface"; },
         {n0 + ".texCoord: applies only to uv space (space is surface)"}},
        {"uvScale in solid space",
         [&](json& d) { to3d(def(d, 1), "solid")["uvScale"] = 2; },
         {n1 + ".uvScale: applies only to uv space (space is solid)"}},
        {"coordinates in uv space",
         [&](json& d) { def(d, 2)["coordinates"] = "world"; },
         {"noises[2].coordinates: applies only to the surface, sliced and solid spaces"}},
        {"scale in uv space",
         [&](json& d) { def(d, 2)["scale"] = 2; },
         {"noises[2].scale: applies only to the surface, sliced and solid spaces"}},
        {"direction in uv space",
         [&](json& d) {
             def(d, 0)["direction"] = {1, 0, 0};
         },
         {n0 + ".direction: applies only to the surface, sliced and solid spaces"}},
        {"coordinates unknown",
         [&](json& d) { to3d(def(d, 2), "surface")["coordinates"] = "camera"; },
         {"noises[2].coordinates: 'camera' is not object or world"}},
        {"coordinates not string",
         [&](json& d) { to3d(def(d, 2), "sliced")["coordinates"] = 0; },
         {"noises[2].coordinates: expected a string"}},
        {"scale zero",
         [&](json& d) { to3d(def(d, 2), "surface")["scale"] = 0; },
         {"noises[2].scale: must be finite and > 0"}},
        {"scale negative",
         [&](json& d) { to3d(def(d, 2), "solid")["scale"] = -4; },
         {"noises[2].scale: must be finite and > 0"}},
        {"scale string",
         [&](json& d) { to3d(def(d, 2), "surface")["scale"] = "8"; },
         {"noises[2].scale: expected a number"}},
        {"direction missing",
         [&](json& d) { to3d(def(d, 0), "surface"); },
         {n0 + ".direction: missing (required by anisotropic noise in surface space: a vector "
               "[x, y, z] or \"tangent\")"}},
        {"direction missing sliced",
         [&](json& d) { to3d(def(d, 0), "sliced").erase("w0"); },
         {n0 + ".direction: missing (required by anisotropic noise in sliced space"}},
        {"direction missing partial w0Range",
         [&](json& d) { to3d(def(d, 1), "surface"); },
         {n1 + ".direction: missing (required by bandlimited noise in surface space"}},
        {"direction on isotropic",
         [&](json& d) {
             to3d(def(d, 2), "surface")["direction"] = {1, 0, 0};
         },
         {"noises[2].direction: not read by isotropic noise in surface space"}},
        {"direction zero",
         [&](json& d) {
             to3d(def(d, 0), "surface")["direction"] = {0, 0, 0};
         },
         {n0 + ".direction: must not be zero"}},
        {"direction two numbers",
         [&](json& d) {
             to3d(def(d, 0), "surface")["direction"] = {1, 0};
         },
         {n0 + ".direction: expected a vector [x, y, z] or \"tangent\""}},
        {"direction element",
         [&](json& d) {
             to3d(def(d, 0), "surface")["direction"] = {1, "y", 0};
         },
         {n0 + ".direction[1]: expected a number"}},
        {"direction unknown name",
         [&](json& d) { to3d(def(d, 0), "surface")["direction"] = "normal"; },
         {n0 + ".direction: 'normal' is not \"tangent\""}},
        {"tangent on sliced",
         [&](json& d) {
             json& n = to3d(def(d, 0), "sliced");
             n.erase("w0");
             n["direction"] = "tangent";
         },
         {n0 + ".direction: \"tangent\" applies only to surface space"}},
        {"w0 on sliced",
         [&](json& d) {
             to3d(def(d, 0), "sliced")["direction"] = {0, 1, 0};
         },
         {n0 + ".w0: not read in sliced space"}},
        {"partial w0Range on solid",
         [&](json& d) { to3d(def(d, 1), "solid"); },
         {n1 + ".w0Range: solid noise draws its kernel directions over the whole sphere"}},
        {"texCoord 2",
         [&](json& d) { def(d, 0)["texCoord"] = 2; },
         {n0 + ".texCoord: must be an integer in [0, 1]"}},
        {"uvScale zero",
         [&](json& d) { def(d, 1)["uvScale"] = 0.0; },
         {n1 + ".uvScale: must be finite and > 0"}},
        {"uvScale element",
         [&](json& d) {
             def(d, 0)["uvScale"] = {1.0, -2.0};
         },
         {n0 + ".uvScale[1]: must be finite and > 0"}},
        {"uvScale shape",
         [&](json& d) {
             def(d, 0)["uvScale"] = {{"u", 1}};
         },
         {n0 + ".uvScale: expected a number or an array [su, sv]"}},
        {"uvTransform singular",
         [&](json& d) {
             def(d, 0)["uvTransform"] = {1, 2, 2, 4};
         },
         {n0 + ".uvTransform: is singular"}},
        {"uvTransform length",
         [&](json& d) {
             def(d, 0)["uvTransform"] = {1, 0, 0, 1, 0};
         },
         {n0 + ".uvTransform: expected 4 or 6 numbers"}},
        {"output not object",
         [&](json& d) { def(d, 0)["output"] = "colors"; },
         {n0 + ".output: expected an object"}},
        {"output unknown kind",
         [&](json& d) {
             def(d, 0)["output"] = {{"gradient", {0, 1}}};
         },
         {n0 + ".output.gradient: unknown output kind"}},
        {"output empty",
         [&](json& d) { def(d, 0)["output"] = json::object(); },
         {n0 + ".output: needs one of colors, ramp, range or height"}},
        {"output two kinds",
         [&](json& d) {
             def(d, 2)["output"]["colors"] = {{0, 0, 0}, {1, 1, 1}};
         },
         {"noises[2].output: has both"}},
        {"colors channel",
         [&](json& d) { def(d, 0)["output"]["colors"][1][0] = 1.5; },
         {n0 + ".output.colors[1][0]: must be finite and in [0, 1]"}},
        {"colors count",
         [&](json& d) {
             def(d, 0)["output"]["colors"] = {{0, 0, 0}};
         },
         {n0 + ".output.colors: expected two RGB colours"}},
        {"colors rgba",
         [&](json& d) {
             def(d, 0)["output"]["colors"][0] = {0, 0, 0, 1};
         },
         {n0 + ".output.colors[0]: expected an RGB colour"}},
        {"ramp one stop",
         [&](json& d) {
             def(d, 1)["output"]["ramp"] = {{0.0, {0, 0, 0}}};
         },
         {n1 + ".output.ramp: expected at least two stops"}},
        {"ramp decreasing",
         [&](json& d) { def(d, 1)["output"]["ramp"][2][0] = 0.25; },
         {n1 + ".output.ramp[2][0]: position 0.25 is below the previous stop's 0.5"}},
        {"ramp stop shape",
         [&](json& d) {
             def(d, 1)["output"]["ramp"][1] = {0.5, 1, 0, 0};
         },
         {n1 + ".output.ramp[1]: expected a stop [t, [r, g, b]]"}},
        {"ramp colour",
         [&](json& d) { def(d, 1)["output"]["ramp"][1][1][2] = -0.1; },
         {n1 + ".output.ramp[1][1][2]: must be finite and in [0, 1]"}},
        {"range out of unit",
         [&](json& d) {
             def(d, 2)["output"]["range"] = {0.0, 2.0};
         },
         {"noises[2].output.range[1]: must be finite and in [0, 1]"}},
        {"range length",
         [&](json& d) { def(d, 2)["output"]["range"] = {0.5}; },
         {"noises[2].output.range: expected an array [lo, hi]"}},
        {"noises not array",
         [&](json& d) {
             d["extensions"][kExt]["noises"] = {{"a", 1}};
         },
         {"extensions.GABORTRACE_gabor_noise.noises: expected an array"}},
        {"definition not object", [&](json& d) { def(d, 1) = 5; }, {n1 + ": expected an object"}},
        {"extension unknown key",
         [&](json& d) { d["extensions"][kExt]["procedurals"] = {}; },
         {"extensions.GABORTRACE_gabor_noise.procedurals: unknown field"}},
    };
    for (const BadCase& c : cases) {
        SCOPED_TRACE(c.name);
        GltfBuilder b = noiseQuad();
        c.edit(b.doc);
        expectLoadError(b.writeGltf(test::freshTestDir(), "bad"), c.fragments);
    }
}

TEST(NoiseExtension, NonFiniteNumbersInTheFileAreRefused) {
    // JSON has no NaN or infinity; an overflowing literal is the nearest a file gets, and the
    // JSON reader refuses it before any definition is read (NaN in a definition built in code
    // is refused by validateNoiseDefinition, tested above).
    GltfBuilder b = noiseQuad();
    b.doc["extensions"][kExt]["noises"][0]["a"] = 0.0123456;
    const auto dir = test::freshTestDir();
    const auto file = b.writeGltf(dir, "inf");
    std::ifstream in(file);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    const auto at = text.find("0.0123456");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 9, "1e999");
    test::writeText(file, text);
    expectLoadError(file, {"1e999"});
}

TEST(NoiseExtension, BadReferencesNameTheField) {
    const std::string bc =
        "materials[0].pbrMetallicRoughness.baseColorTexture.extensions."
        "GABORTRACE_gabor_noise";
    const std::vector<BadCase> cases = {
        {"index out of range",
         [&](json& d) {
             d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"][kExt]
              ["noise"] = 3;
         },
         {bc + ".noise: index 3 out of range (extensions.GABORTRACE_gabor_noise.noises has 3 "
               "entries)"}},
        {"no noises at all",
         [&](json& d) { d["extensions"][kExt].erase("noises"); },
         {bc + ".noise: index 0 out of range", "has 0 entries"}},
        {"index negative",
         [&](json& d) {
             d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"][kExt]
              ["noise"] = -1;
         },
         {bc + ".noise: expected a non-negative integer"}},
        {"noise missing",
         [&](json& d) {
             d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"][kExt] =
                 json::object();
         },
         {bc + ".noise: missing"}},
        {"reference unknown key",
         [&](json& d) {
             d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"][kExt]
              ["scale"] = 2;
         },
         {bc + ".scale: unknown field"}},
        {"on normalTexture",
         [&](json& d) {
             d["materials"][1]["normalTexture"] = {{"index", 0},
                                                   {"extensions", {{kExt, {{"noise", 0}}}}}};
         },
         {"extensions.GABORTRACE_gabor_noise.noises[0].output",
          "normalTexture takes relief only (output {\"height\": h}), not colors"}},
        {"material-level unknown slot",
         [&](json& d) {
             d["materials"][1]["extensions"][kExt]["emissiveTexture"] = {{"noise", 0}};
         },
         {"materials[1].extensions.GABORTRACE_gabor_noise.emissiveTexture: unknown field"}},
        {"material-level out of range",
         [&](json& d) { d["materials"][1]["extensions"][kExt]["baseColorTexture"]["noise"] = 7; },
         {"materials[1].extensions.GABORTRACE_gabor_noise.baseColorTexture.noise: index 7 out of "
          "range"}},
        {"both places",
         [&](json& d) {
             d["materials"][0]["extensions"][kExt]["baseColorTexture"] = {{"noise", 1}};
         },
         {"materials[0].extensions.GABORTRACE_gabor_noise.baseColorTexture: baseColorTexture "
          "already takes its noise from its textureInfo's extension"}},
    };
    for (const BadCase& c : cases) {
        SCOPED_TRACE(c.name);
        GltfBuilder b = noiseQuad();
        c.edit(b.doc);
        expectLoadError(b.writeGltf(test::freshTestDir(), "bad"), c.fragments);
    }
}

// ---- the material system reads the noise ----

TEST(NoiseExtension, MaterialsReadTheNoiseTexel) {
    const Scene s = loadGltf(noiseQuad().writeGltf(test::freshTestDir(), "materials"));
    const TextureStore store(s);
    MaterialOptions none;
    none.textureFilter = TextureFilter::None;
    const MaterialSystem analytic(s, store), unfiltered(s, store, none);
    const glm::mat2 zero(0.0f);
    for (float u : {0.1f, 0.45f, 0.8f}) {
        SurfacePoint sp;
        sp.material = 0;
        sp.uv[0] = {u, 1.0f - 0.7f * u};
        const ShadingInputs a = analytic.evaluate(sp);
        const glm::vec3 texel = s.noises[0].evaluate(sp.uv[0], zero, TextureFilter::None, 0.5f);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(a.baseColor[c], texel[c], 1e-6f);
        // metallicRoughnessTexture: the range noise's grey texel scales both factors (1, 1).
        const float grey = s.noises[2].evaluate(sp.uv[0], zero, TextureFilter::None, 0.5f).g;
        EXPECT_NEAR(a.roughness, grey, 1e-6f);
        EXPECT_NEAR(a.metallic, grey, 1e-6f);
        EXPECT_GE(grey, 0.2f);
        EXPECT_LE(grey, 0.6f);
        // Without ray differentials the footprint is zero, so both modes agree for now.
        const ShadingInputs n = unfiltered.evaluate(sp);
        EXPECT_EQ(n.baseColor, a.baseColor);
        // The noise is opaque: the fallback image plays no part.
        EXPECT_EQ(a.opacity, 1.0f);

        sp.material = 1;
        const ShadingInputs p = analytic.evaluate(sp);
        const glm::vec3 ramp = s.noises[1].evaluate(sp.uv[0], zero, TextureFilter::None, 0.5f);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(p.baseColor[c], ramp[c], 1e-6f);
        EXPECT_EQ(p.metallic, 0.0f);
    }
}

TEST(NoiseExtension, DrivesTransmissionSheenColourAndCoatRoughness) {
    // On the textureInfos of KHR_materials_transmission, _sheen and _clearcoat (their fallback
    // texture beside), and on the material for a slot without one: each reads its channel of the
    // noise texel (R of transmission, RGB of the sheen colour, G of the coat's roughness), times
    // its factor.
    GltfBuilder b = noiseQuad();
    const json onInfo = {{"index", 0}, {"extensions", {{kExt, {{"noise", 2}}}}}};
    b.doc["materials"][0]["extensions"] = {
        {"KHR_materials_transmission",
         {{"transmissionFactor", 1.0}, {"transmissionTexture", onInfo}}},
        {"KHR_materials_clearcoat",
         {{"clearcoatFactor", 1.0},
          {"clearcoatRoughnessFactor", 0.5},
          {"clearcoatRoughnessTexture", onInfo}}},
        {"KHR_materials_sheen", {{"sheenColorFactor", {1.0, 1.0, 1.0}}}},
        {kExt, {{"sheenColorTexture", {{"noise", 1}}}}}};
    b.doc["extensionsUsed"] = {kExt, "KHR_materials_transmission", "KHR_materials_clearcoat",
                               "KHR_materials_sheen"};
    const Scene s = loadGltf(b.writeGltf(test::freshTestDir(), "layers"));
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    EXPECT_EQ(s.materials[0].transmissionTexture.noise, 2);
    EXPECT_EQ(s.materials[0].clearcoatRoughnessTexture.noise, 2);
    EXPECT_EQ(s.materials[0].sheenColorTexture.noise, 1);
    const TextureStore store(s);
    const MaterialSystem materials(s, store);
    const glm::mat2 zero(0.0f);
    for (float u : {0.15f, 0.5f, 0.85f}) {
        SurfacePoint sp;
        sp.material = 0;
        sp.uv[0] = {u, 0.3f + 0.4f * u};
        const ShadingInputs in = materials.evaluate(sp);
        const glm::vec3 grey = s.noises[2].evaluate(sp.uv[0], zero, TextureFilter::None, 0.5f);
        const glm::vec3 ramp = s.noises[1].evaluate(sp.uv[0], zero, TextureFilter::None, 0.5f);
        EXPECT_NEAR(in.transmission, grey.r, 1e-6f);
        EXPECT_NEAR(in.clearcoatRoughness, 0.5f * grey.g, 1e-6f);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(in.sheenColor[c], std::min(ramp[c], 1.0f), 1e-6f);
    }
    // Still refused on an extension's textureInfo that noise does not drive.
    GltfBuilder bad = noiseQuad();
    bad.doc["materials"][0]["extensions"] = {
        {"KHR_materials_clearcoat", {{"clearcoatFactor", 1.0}, {"clearcoatTexture", onInfo}}}};
    test::expectLoadError(bad.writeGltf(test::freshTestDir(), "coat"),
                          {"materials[0].extensions.KHR_materials_clearcoat.clearcoatTexture."
                           "extensions.GABORTRACE_gabor_noise",
                           "can stand in only for"});
}

// ---- the example scene ----

TEST(NoiseExtension, ExampleSceneLoads) {
    const std::filesystem::path file = GABORTRACE_SOURCE_DIR "/scenes/noise-example.gltf";
    const Scene s = loadGltf(file);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    ASSERT_EQ(s.noises.size(), 4u);
    int bound = 0;
    for (const Material& m : s.materials)
        bound += (m.baseColorTexture.noise >= 0) + (m.metallicRoughnessTexture.noise >= 0);
    EXPECT_EQ(bound, 4);
    EXPECT_EQ(s.noises[1].definition().output.kind, NoiseOutput::Kind::Ramp);
    EXPECT_EQ(s.noises[2].definition().output.kind, NoiseOutput::Kind::Range);
    EXPECT_EQ(s.noises[0].definition().params.type, gabor::NoiseType::Anisotropic);
}

// DESIGN.md section 7: the project's scenes pass the Khronos glTF-Validator. Runs when node
// and the gltf-validator package (on NODE_PATH) are there, skips otherwise.
TEST(NoiseExtension, ExampleScenePassesTheKhronosValidator) {
    if (std::system("command -v node > /dev/null 2>&1") != 0) GTEST_SKIP() << "no node";
    const std::string command =
        "node " GABORTRACE_SOURCE_DIR "/tests/image/validate_gltf.js " GABORTRACE_SOURCE_DIR
        "/scenes/noise-example.gltf 2>&1";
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
