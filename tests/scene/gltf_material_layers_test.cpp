// KHR_materials_ior, _specular, _clearcoat, _transmission, _volume, _sheen, _anisotropy,
// _iridescence and _unlit in the loader:
// defaults that are plain glTF, factors, textures with their texCoord and KHR_texture_transform,
// and invalid values refused in one line naming the file and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "expect_scene_error.h"
#include "expect_vec_near.h"
#include "gltf_test_builder.h"
#include "scene/gltf_loader.h"

namespace gabortrace {
namespace {

using test::GltfBuilder;
using Json = nlohmann::json;

// The triangle with one image texture (a copy of the quad's checker) and `material` as its
// only material, written as .gltf + .bin.
std::filesystem::path layeredMaterialFile(const std::string& name, const Json& material) {
    const std::filesystem::path dir = test::freshTestDir();
    std::filesystem::copy_file(GABORTRACE_SOURCE_DIR "/tests/data/gltf/quad/textures/checker.png",
                               dir / "checker.png");
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["images"] = {{{"uri", "checker.png"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["materials"] = Json::array({material});
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    b.doc["extensionsUsed"] = {"KHR_materials_ior",          "KHR_materials_specular",
                               "KHR_materials_clearcoat",    "KHR_materials_unlit",
                               "KHR_materials_transmission", "KHR_materials_volume",
                               "KHR_materials_sheen",        "KHR_materials_anisotropy",
                               "KHR_materials_iridescence",  "KHR_texture_transform"};
    return b.writeGltf(dir, name);
}

Json withExtension(const char* name, const Json& body) {
    return {{"extensions", {{name, body}}}};
}

TEST(GltfMaterialLayers, DefaultsArePlainGltf) {
    const Scene s = loadGltf(layeredMaterialFile("plain", Json::object()));
    ASSERT_EQ(s.materials.size(), 1u);
    const Material& m = s.materials[0];
    EXPECT_EQ(m.ior, 1.5f);
    EXPECT_EQ(m.specularFactor, 1.0f);
    EXPECT_EQ(m.specularColorFactor, glm::vec3(1.0f));
    EXPECT_EQ(m.clearcoatFactor, 0.0f);
    EXPECT_EQ(m.clearcoatRoughnessFactor, 0.0f);
    EXPECT_FALSE(m.unlit);
    for (const TextureRef* ref : {&m.specularTexture, &m.specularColorTexture, &m.clearcoatTexture,
                                  &m.clearcoatRoughnessTexture, &m.clearcoatNormalTexture})
        EXPECT_FALSE(ref->present());
    // An extension present but empty is its defaults too.
    const Scene e =
        loadGltf(layeredMaterialFile("empty", {{"extensions",
                                                {{"KHR_materials_ior", Json::object()},
                                                 {"KHR_materials_specular", Json::object()},
                                                 {"KHR_materials_clearcoat", Json::object()}}}}));
    EXPECT_EQ(e.materials[0].ior, 1.5f);
    EXPECT_EQ(e.materials[0].specularFactor, 1.0f);
    EXPECT_EQ(e.materials[0].clearcoatFactor, 0.0f);
}

TEST(GltfMaterialLayers, FactorsTexturesTexCoordsAndTransforms) {
    const Json transform = {{"KHR_texture_transform",
                             {{"offset", {0.5, 0}}, {"rotation", M_PI / 2}, {"scale", {2, 3}}}}};
    const Json material = {
        {"extensions",
         {{"KHR_materials_ior", {{"ior", 1.33}}},
          {"KHR_materials_specular",
           {{"specularFactor", 0.6},
            {"specularTexture", {{"index", 0}, {"texCoord", 1}}},
            {"specularColorFactor", {2.0, 0.5, 0.25}},
            {"specularColorTexture", {{"index", 0}, {"extensions", transform}}}}},
          {"KHR_materials_clearcoat",
           {{"clearcoatFactor", 0.8},
            {"clearcoatTexture", {{"index", 0}}},
            {"clearcoatRoughnessFactor", 0.3},
            {"clearcoatRoughnessTexture", {{"index", 0}, {"texCoord", 1}}},
            {"clearcoatNormalTexture", {{"index", 0}, {"scale", 0.5}}}}}}}};
    const Scene s = loadGltf(layeredMaterialFile("layers", material));
    const Material& m = s.materials[0];
    EXPECT_FLOAT_EQ(m.ior, 1.33f);
    EXPECT_FLOAT_EQ(m.specularFactor, 0.6f);
    EXPECT_VEC_NEAR(m.specularColorFactor, glm::vec3(2.0f, 0.5f, 0.25f), 1e-6f);
    EXPECT_FLOAT_EQ(m.clearcoatFactor, 0.8f);
    EXPECT_FLOAT_EQ(m.clearcoatRoughnessFactor, 0.3f);
    for (const TextureRef* ref : {&m.specularTexture, &m.specularColorTexture, &m.clearcoatTexture,
                                  &m.clearcoatRoughnessTexture, &m.clearcoatNormalTexture})
        EXPECT_EQ(ref->texture, 0);
    EXPECT_EQ(m.specularTexture.texCoord, 1);
    EXPECT_EQ(m.clearcoatRoughnessTexture.texCoord, 1);
    EXPECT_EQ(m.clearcoatTexture.texCoord, 0);
    EXPECT_FLOAT_EQ(m.clearcoatNormalTexture.scale, 0.5f);
    // The transform of the core slots: u' = 3 v + 0.5, v' = -2 u.
    const glm::mat3& t = m.specularColorTexture.uvTransform;
    EXPECT_VEC_NEAR(t * glm::vec3(1, 0, 1), glm::vec3(0.5f, -2, 1), 1e-5f);
    EXPECT_VEC_NEAR(t * glm::vec3(0, 1, 1), glm::vec3(3.5f, 0, 1), 1e-5f);
    EXPECT_EQ(m.clearcoatTexture.uvTransform, glm::mat3(1.0f));
}

TEST(GltfMaterialLayers, TransmissionAndVolume) {
    const Scene d = loadGltf(layeredMaterialFile("novolume", Json::object()));
    EXPECT_EQ(d.materials[0].transmissionFactor, 0.0f);
    EXPECT_EQ(d.materials[0].thicknessFactor, 0.0f);
    EXPECT_TRUE(std::isinf(d.materials[0].attenuationDistance));
    EXPECT_EQ(d.materials[0].attenuationColor, glm::vec3(1.0f));
    const Json transform = {{"KHR_texture_transform", {{"offset", {0.25, 0}}}}};
    const Json material = {
        {"extensions",
         {{"KHR_materials_transmission",
           {{"transmissionFactor", 0.9},
            {"transmissionTexture", {{"index", 0}, {"texCoord", 1}, {"extensions", transform}}}}},
          {"KHR_materials_volume",
           {{"thicknessFactor", 0.02},
            {"thicknessTexture", {{"index", 0}}},
            {"attenuationDistance", 0.5},
            {"attenuationColor", {0.9, 0.5, 0.1}}}}}}};
    const Scene s = loadGltf(layeredMaterialFile("glass", material));
    const Material& m = s.materials[0];
    EXPECT_FLOAT_EQ(m.transmissionFactor, 0.9f);
    EXPECT_EQ(m.transmissionTexture.texture, 0);
    EXPECT_EQ(m.transmissionTexture.texCoord, 1);
    EXPECT_VEC_NEAR(m.transmissionTexture.uvTransform * glm::vec3(0, 0, 1), glm::vec3(0.25f, 0, 1),
                    1e-6f);
    EXPECT_FLOAT_EQ(m.thicknessFactor, 0.02f);
    EXPECT_EQ(m.thicknessTexture.texture, 0);
    EXPECT_FLOAT_EQ(m.attenuationDistance, 0.5f);
    EXPECT_VEC_NEAR(m.attenuationColor, glm::vec3(0.9f, 0.5f, 0.1f), 1e-6f);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(GltfMaterialLayers, Sheen) {
    const Scene d = loadGltf(layeredMaterialFile("nosheen", Json::object()));
    EXPECT_EQ(d.materials[0].sheenColorFactor, glm::vec3(0.0f));
    EXPECT_EQ(d.materials[0].sheenRoughnessFactor, 0.0f);
    const Json material = withExtension("KHR_materials_sheen",
                                        {{"sheenColorFactor", {0.9, 0.5, 0.2}},
                                         {"sheenColorTexture", {{"index", 0}, {"texCoord", 1}}},
                                         {"sheenRoughnessFactor", 0.6},
                                         {"sheenRoughnessTexture", {{"index", 0}}}});
    const Scene s = loadGltf(layeredMaterialFile("sheen", material));
    const Material& m = s.materials[0];
    EXPECT_VEC_NEAR(m.sheenColorFactor, glm::vec3(0.9f, 0.5f, 0.2f), 1e-6f);
    EXPECT_FLOAT_EQ(m.sheenRoughnessFactor, 0.6f);
    EXPECT_EQ(m.sheenColorTexture.texture, 0);
    EXPECT_EQ(m.sheenColorTexture.texCoord, 1);
    EXPECT_EQ(m.sheenRoughnessTexture.texture, 0);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(GltfMaterialLayers, Anisotropy) {
    const Json material = withExtension("KHR_materials_anisotropy",
                                        {{"anisotropyStrength", 0.7},
                                         {"anisotropyRotation", 1.25},
                                         {"anisotropyTexture", {{"index", 0}, {"texCoord", 1}}}});
    const Scene s = loadGltf(layeredMaterialFile("aniso", material));
    const Material& m = s.materials[0];
    EXPECT_FLOAT_EQ(m.anisotropyStrength, 0.7f);
    EXPECT_FLOAT_EQ(m.anisotropyRotation, 1.25f);
    EXPECT_EQ(m.anisotropyTexture.texture, 0);
    EXPECT_EQ(m.anisotropyTexture.texCoord, 1);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    const std::string a = "materials[0].extensions.KHR_materials_anisotropy";
    test::expectLoadError(
        layeredMaterialFile("anisostrength", withExtension("KHR_materials_anisotropy",
                                                           {{"anisotropyStrength", 1.5}})),
        {a + ".anisotropyStrength", "1.5 is outside [0, 1]"});
    test::expectLoadError(
        layeredMaterialFile(
            "anisorot", withExtension("KHR_materials_anisotropy", {{"anisotropyRotation", "x"}})),
        {a + ".anisotropyRotation", "expected a number"});
}

TEST(GltfMaterialLayers, Iridescence) {
    // Defaults: factor 0 (no film), index 1.3, 100 to 400 nm.
    const Scene d = loadGltf(layeredMaterialFile(
        "iriddefaults", withExtension("KHR_materials_iridescence", Json::object())));
    EXPECT_EQ(d.materials[0].iridescenceFactor, 0.0f);
    EXPECT_FLOAT_EQ(d.materials[0].iridescenceIor, 1.3f);
    EXPECT_EQ(d.materials[0].iridescenceThicknessMinimum, 100.0f);
    EXPECT_EQ(d.materials[0].iridescenceThicknessMaximum, 400.0f);
    EXPECT_FALSE(d.materials[0].iridescenceTexture.present());
    const Json transform = {{"KHR_texture_transform", {{"offset", {0.25, 0}}, {"texCoord", 1}}}};
    // The minimum may exceed the maximum.
    const Json material =
        withExtension("KHR_materials_iridescence",
                      {{"iridescenceFactor", 0.8},
                       {"iridescenceTexture", {{"index", 0}, {"texCoord", 1}}},
                       {"iridescenceIor", 1.8},
                       {"iridescenceThicknessMinimum", 700},
                       {"iridescenceThicknessMaximum", 250},
                       {"iridescenceThicknessTexture", {{"index", 0}, {"extensions", transform}}}});
    const Scene s = loadGltf(layeredMaterialFile("irid", material));
    const Material& m = s.materials[0];
    EXPECT_FLOAT_EQ(m.iridescenceFactor, 0.8f);
    EXPECT_FLOAT_EQ(m.iridescenceIor, 1.8f);
    EXPECT_EQ(m.iridescenceThicknessMinimum, 700.0f);
    EXPECT_EQ(m.iridescenceThicknessMaximum, 250.0f);
    EXPECT_EQ(m.iridescenceTexture.texture, 0);
    EXPECT_EQ(m.iridescenceTexture.texCoord, 1);
    EXPECT_EQ(m.iridescenceThicknessTexture.texture, 0);
    EXPECT_EQ(m.iridescenceThicknessTexture.texCoord, 1);  // the transform's
    EXPECT_VEC_NEAR(m.iridescenceThicknessTexture.uvTransform * glm::vec3(0, 0, 1),
                    glm::vec3(0.25f, 0, 1), 1e-6f);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();

    const std::string a = "materials[0].extensions.KHR_materials_iridescence";
    const auto refused = [&](const std::string& name, const Json& body,
                             std::vector<std::string> fragments) {
        SCOPED_TRACE(name);
        test::expectLoadError(
            layeredMaterialFile(name, withExtension("KHR_materials_iridescence", body)), fragments);
    };
    refused("iridfactor", {{"iridescenceFactor", 1.5}},
            {a + ".iridescenceFactor", "1.5 is outside [0, 1]"});
    refused("iridfactortype", {{"iridescenceFactor", "1"}},
            {a + ".iridescenceFactor", "expected a number"});
    refused("iridior", {{"iridescenceIor", 0.9}}, {a + ".iridescenceIor", "0.9 is below 1"});
    refused("iridmin", {{"iridescenceThicknessMinimum", -5}},
            {a + ".iridescenceThicknessMinimum", "-5 is negative"});
    refused("iridmax", {{"iridescenceThicknessMaximum", Json::array({400})}},
            {a + ".iridescenceThicknessMaximum", "expected a number"});
    refused("iridtexture", {{"iridescenceTexture", {{"index", 3}}}},
            {a + ".iridescenceTexture.index", "out of range"});
    refused("iridthicknesstexcoord",
            {{"iridescenceThicknessTexture", {{"index", 0}, {"texCoord", -1}}}},
            {a + ".iridescenceThicknessTexture.texCoord", "expected a non-negative integer"});
    refused("iridtexturetype", {{"iridescenceTexture", 0}},
            {a + ".iridescenceTexture", "expected an object"});
}

TEST(GltfMaterialLayers, Unlit) {
    const Scene s = loadGltf(
        layeredMaterialFile("unlit", withExtension("KHR_materials_unlit", Json::object())));
    EXPECT_TRUE(s.materials[0].unlit);
    test::expectLoadError(
        layeredMaterialFile("unlitarray", withExtension("KHR_materials_unlit", Json::array())),
        {"materials[0].extensions.KHR_materials_unlit", "expected an object"});
}

TEST(GltfMaterialLayers, RequiredExtensionsLoad) {
    const std::filesystem::path dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["materials"] =
        Json::array({withExtension("KHR_materials_clearcoat", {{"clearcoatFactor", 1}})});
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    b.doc["extensionsUsed"] = {"KHR_materials_clearcoat", "KHR_materials_ior",
                               "KHR_materials_specular", "KHR_materials_unlit"};
    b.doc["extensionsRequired"] = b.doc["extensionsUsed"];
    const Scene s = loadGltf(b.writeGltf(dir, "required"));
    EXPECT_EQ(s.materials[0].clearcoatFactor, 1.0f);
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(GltfMaterialLayers, InvalidValuesAreRefusedInOneLine) {
    const auto expectRefused = [](const std::string& name, const Json& material,
                                  std::vector<std::string> fragments) {
        SCOPED_TRACE(name);
        test::expectLoadError(layeredMaterialFile(name, material), fragments);
    };
    const std::string ior = "materials[0].extensions.KHR_materials_ior";
    const std::string spec = "materials[0].extensions.KHR_materials_specular";
    const std::string coat = "materials[0].extensions.KHR_materials_clearcoat";
    const std::string trans = "materials[0].extensions.KHR_materials_transmission";
    const std::string vol = "materials[0].extensions.KHR_materials_volume";
    const std::string sheen = "materials[0].extensions.KHR_materials_sheen";
    expectRefused("sheencolour",
                  withExtension("KHR_materials_sheen", {{"sheenColorFactor", {0.5, 2, 0}}}),
                  {sheen + ".sheenColorFactor", "2 is above 1"});
    expectRefused("sheenrough",
                  withExtension("KHR_materials_sheen", {{"sheenRoughnessFactor", -0.1}}),
                  {sheen + ".sheenRoughnessFactor", "-0.1 is outside [0, 1]"});
    expectRefused("sheentex",
                  withExtension("KHR_materials_sheen", {{"sheenColorTexture", {{"index", "a"}}}}),
                  {sheen + ".sheenColorTexture.index", "expected a non-negative integer"});
    expectRefused("transmission",
                  withExtension("KHR_materials_transmission", {{"transmissionFactor", 1.2}}),
                  {trans + ".transmissionFactor", "1.2 is outside [0, 1]"});
    expectRefused("transmissionobj",
                  withExtension("KHR_materials_transmission", Json::array({0.5})),
                  {trans, "expected an object"});
    expectRefused(
        "transmissiontex",
        withExtension("KHR_materials_transmission", {{"transmissionTexture", {{"index", 2}}}}),
        {trans + ".transmissionTexture.index", "index 2 out of range (1 textures)"});
    expectRefused("thickness", withExtension("KHR_materials_volume", {{"thicknessFactor", -1}}),
                  {vol + ".thicknessFactor", "-1 is negative"});
    expectRefused("thicknesstex",
                  withExtension("KHR_materials_volume", {{"thicknessTexture", {{"texCoord", 0}}}}),
                  {vol + ".thicknessTexture.index", "missing"});
    expectRefused("distance", withExtension("KHR_materials_volume", {{"attenuationDistance", 0}}),
                  {vol + ".attenuationDistance", "0 is not above 0"});
    expectRefused("distancetype",
                  withExtension("KHR_materials_volume", {{"attenuationDistance", "far"}}),
                  {vol + ".attenuationDistance", "expected a number"});
    expectRefused("attcolour",
                  withExtension("KHR_materials_volume", {{"attenuationColor", {1, 1.5, 1}}}),
                  {vol + ".attenuationColor", "1.5 is above 1"});
    expectRefused("attcolourlen",
                  withExtension("KHR_materials_volume", {{"attenuationColor", {1, 1, 1, 1}}}),
                  {vol + ".attenuationColor", "expected an array of 3 numbers"});
    expectRefused("ior", withExtension("KHR_materials_ior", {{"ior", 0.5}}),
                  {ior + ".ior", "0.5 is below 1"});
    expectRefused("iortype", withExtension("KHR_materials_ior", {{"ior", "glass"}}),
                  {ior + ".ior", "expected a number"});
    expectRefused("iorobj", withExtension("KHR_materials_ior", Json::array({1.5})),
                  {ior, "expected an object"});
    expectRefused("specular", withExtension("KHR_materials_specular", {{"specularFactor", 1.5}}),
                  {spec + ".specularFactor", "1.5 is outside [0, 1]"});
    expectRefused("colour",
                  withExtension("KHR_materials_specular", {{"specularColorFactor", {1, -1, 1}}}),
                  {spec + ".specularColorFactor", "-1 is negative"});
    expectRefused("colourlen",
                  withExtension("KHR_materials_specular", {{"specularColorFactor", {1, 1}}}),
                  {spec + ".specularColorFactor", "expected an array of 3 numbers"});
    expectRefused("coat", withExtension("KHR_materials_clearcoat", {{"clearcoatFactor", -0.5}}),
                  {coat + ".clearcoatFactor", "-0.5 is outside [0, 1]"});
    expectRefused("coatrough",
                  withExtension("KHR_materials_clearcoat", {{"clearcoatRoughnessFactor", 2}}),
                  {coat + ".clearcoatRoughnessFactor", "2 is outside [0, 1]"});
    expectRefused("coatindex",
                  withExtension("KHR_materials_clearcoat", {{"clearcoatTexture", {{"index", 4}}}}),
                  {coat + ".clearcoatTexture.index", "index 4 out of range (1 textures)"});
    expectRefused(
        "coatnoindex",
        withExtension("KHR_materials_clearcoat", {{"clearcoatNormalTexture", {{"scale", 1}}}}),
        {coat + ".clearcoatNormalTexture.index", "missing"});
    expectRefused("texcoord",
                  withExtension("KHR_materials_specular",
                                {{"specularTexture", {{"index", 0}, {"texCoord", -1}}}}),
                  {spec + ".specularTexture.texCoord", "expected a non-negative integer"});
    expectRefused("transform",
                  withExtension("KHR_materials_clearcoat",
                                {{"clearcoatRoughnessTexture",
                                  {{"index", 0},
                                   {"extensions",
                                    {{"KHR_texture_transform", {{"scale", {1, "x"}}}}}}}}}),
                  {coat + ".clearcoatRoughnessTexture.extensions.KHR_texture_transform.scale",
                   "expected an array of 2 numbers"});
    expectRefused(
        "noise",
        withExtension(
            "KHR_materials_clearcoat",
            {{"clearcoatTexture",
              {{"index", 0}, {"extensions", {{"GABORTRACE_gabor_noise", {{"noise", 0}}}}}}}}),
        {coat + ".clearcoatTexture.extensions.GABORTRACE_gabor_noise",
         "only for baseColorTexture, metallicRoughnessTexture, normalTexture, "
         "transmissionTexture, sheenColorTexture and clearcoatRoughnessTexture"});
}

}  // namespace
}  // namespace gabortrace
