// Noise overlays (--overlay FILE.json): noise put on materials of a loaded glTF by name and by
// index, appended after the file's own noises, factors overridden, textures replaced; every bad
// overlay fails with one line naming the overlay file and the field, and leaves the scene as
// it was.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "expect_scene_error.h"
#include "gltf_test_builder.h"
#include "noise_test_scenes.h"
#include "scene/gltf_loader.h"
#include "scene/overlay.h"

namespace gabortrace {
namespace {

using nlohmann::json;
using test::GltfBuilder;

using test::kGreyPng;

// Two quads with TEXCOORD_0: "Ground" (with an image base colour texture) and "Metal".
std::filesystem::path twoMaterialScene(const std::filesystem::path& dir) {
    GltfBuilder b;
    test::addTwoQuads(b);
    b.doc["images"] = {{{"uri", kGreyPng}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["materials"] = {
        {{"name", "Ground"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
        {{"name", "Metal"},
         {"pbrMetallicRoughness", {{"metallicFactor", 1.0}, {"roughnessFactor", 0.5}}}},
    };
    return b.writeGltf(dir, "scene");
}

json isotropic(double a = 0.05) {
    return {{"type", "isotropic"}, {"a", a}, {"uvScale", 64}, {"output", {{"range", {0.1, 0.9}}}}};
}

json anisotropic() {
    return {{"type", "anisotropic"},
            {"w0", 1.2},
            {"uvScale", 100},
            {"output", {{"colors", {{0, 0, 0}, {1, 1, 1}}}}}};
}

std::filesystem::path writeOverlay(const std::filesystem::path& dir, const json& overlay,
                                   const std::string& name = "overlay.json") {
    test::writeText(dir / name, overlay.dump(2));
    return dir / name;
}

TEST(NoiseOverlay, ByNameAndByIndex) {
    const auto dir = test::freshTestDir();
    Scene scene = loadGltf(twoMaterialScene(dir));
    ASSERT_EQ(scene.materials[0].baseColorTexture.texture, 0);
    const json overlay = {
        {"noises", {anisotropic(), isotropic()}},
        {"materials",
         {{{"material", "Ground"}, {"baseColorTexture", {{"noise", 0}}}, {"roughnessFactor", 0.3}},
          {{"material", 1},
           {"metallicRoughnessTexture", {{"noise", 1}}},
           {"metallicFactor", 0.0},
           {"baseColorFactor", {0.9, 0.8, 0.7, 1.0}}}}}};
    applyNoiseOverlay(scene, writeOverlay(dir, overlay));
    EXPECT_TRUE(scene.warnings.empty()) << scene.warnings.front();
    ASSERT_EQ(scene.noises.size(), 2u);
    EXPECT_EQ(scene.noises[0].definition().params.type, gabor::NoiseType::Anisotropic);
    EXPECT_DOUBLE_EQ(scene.noises[0].definition().params.w0, 1.2);
    EXPECT_EQ(scene.noises[1].definition().output.kind, NoiseOutput::Kind::Range);

    const Material& ground = scene.materials[0];
    EXPECT_EQ(ground.baseColorTexture.noise, 0);
    EXPECT_EQ(ground.baseColorTexture.texture, -1);  // the image texture is replaced
    EXPECT_EQ(ground.metallicRoughnessTexture.noise, -1);
    EXPECT_FLOAT_EQ(ground.roughnessFactor, 0.3f);
    EXPECT_FLOAT_EQ(ground.metallicFactor, 1.0f);  // untouched

    const Material& metal = scene.materials[1];
    EXPECT_EQ(metal.baseColorTexture.noise, -1);
    EXPECT_EQ(metal.metallicRoughnessTexture.noise, 1);
    EXPECT_FLOAT_EQ(metal.metallicFactor, 0.0f);
    EXPECT_FLOAT_EQ(metal.roughnessFactor, 0.5f);
    EXPECT_FLOAT_EQ(metal.baseColorFactor.g, 0.8f);
}

TEST(NoiseOverlay, NoisesFollowTheFilesOwnAndANameSelectsEveryMaterialOfThatName) {
    const auto dir = test::freshTestDir();
    Scene scene = loadGltf(GABORTRACE_SOURCE_DIR "/scenes/noise-example.gltf");
    const std::size_t own = scene.noises.size();
    ASSERT_GT(own, 0u);
    scene.materials[2].name = scene.materials[0].name;
    const int boxBefore = scene.materials[1].baseColorTexture.noise;
    const json overlay = {
        {"noises", {isotropic(0.1)}},
        {"materials",
         {{{"material", scene.materials[0].name}, {"metallicRoughnessTexture", {{"noise", 0}}}}}}};
    const NoiseOverlay o = NoiseOverlay::load(writeOverlay(dir, overlay));
    EXPECT_EQ(o.noiseCount(), 1u);
    o.apply(scene);
    ASSERT_EQ(scene.noises.size(), own + 1);
    EXPECT_DOUBLE_EQ(scene.noises[own].definition().params.a, 0.1);
    EXPECT_EQ(scene.materials[0].metallicRoughnessTexture.noise, static_cast<int>(own));
    EXPECT_EQ(scene.materials[2].metallicRoughnessTexture.noise, static_cast<int>(own));
    EXPECT_EQ(scene.materials[1].baseColorTexture.noise, boxBefore);  // not selected
}

TEST(NoiseOverlay, UvNoiseOnAMeshWithoutUvIsAnErrorAndLeavesTheSceneAlone) {
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();  // no TEXCOORD_0
    b.doc["materials"] = {{{"name", "Plain"}}};
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    Scene scene = loadGltf(b.writeGltf(dir, "triangle"));
    ASSERT_TRUE(scene.warnings.empty());
    const auto file = writeOverlay(
        dir, {{"noises", {anisotropic()}},
              {"materials", {{{"material", "Plain"}, {"baseColorTexture", {{"noise", 0}}}}}}});
    test::expectSceneError([&] { applyNoiseOverlay(scene, file); }, file,
                           {"noises[0]: noise on material 'Plain' (materials[0].baseColorTexture) "
                            "reads TEXCOORD_0, which mesh"});
    EXPECT_TRUE(scene.noises.empty());
    EXPECT_EQ(scene.materials[0].baseColorTexture.noise, -1);
    // Surface noise needs no uv: the same overlay in surface space applies.
    json surface = anisotropic();
    surface.erase("uvScale");
    surface["space"] = "surface";
    surface["direction"] = {1, 0, 0};
    applyNoiseOverlay(
        scene, writeOverlay(
                   dir,
                   {{"noises", json::array({surface})},
                    {"materials", {{{"material", "Plain"}, {"baseColorTexture", {{"noise", 0}}}}}}},
                   "surface.json"));
    ASSERT_EQ(scene.noises.size(), 1u);
    EXPECT_EQ(scene.noises[0].space(), NoiseSpace::Surface);
    EXPECT_EQ(scene.materials[0].baseColorTexture.noise, 0);
}

// `text` written as the overlay and applied to the two-material scene must fail with one line
// starting with the overlay's path and holding every fragment; the scene stays as loaded.
void expectOverlayError(const std::string& text, const std::vector<std::string>& fragments) {
    const auto dir = test::freshTestDir();
    Scene scene = loadGltf(twoMaterialScene(dir));
    const Scene before = scene;
    const auto file = dir / "bad.json";
    test::writeText(file, text);
    test::expectSceneError([&] { applyNoiseOverlay(scene, file); }, file, fragments);
    EXPECT_EQ(scene.noises.size(), before.noises.size());
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        EXPECT_EQ(scene.materials[i].baseColorTexture.noise,
                  before.materials[i].baseColorTexture.noise);
        EXPECT_EQ(scene.materials[i].baseColorTexture.texture,
                  before.materials[i].baseColorTexture.texture);
        EXPECT_EQ(scene.materials[i].roughnessFactor, before.materials[i].roughnessFactor);
    }
}

json onGround(const json& extra = json::object()) {
    json entry = {{"material", "Ground"}, {"baseColorTexture", {{"noise", 0}}}};
    entry.update(extra);
    return entry;
}

// Relief (docs/relief.md): a height noise on normalTexture with its scale; a colour noise there,
// a height noise on a colour slot and a bad scale are refused naming the overlay's field.
TEST(NoiseOverlay, ReliefOnNormalTexture) {
    const auto dir = test::freshTestDir();
    json relief = isotropic();
    relief["output"] = {{"height", 0.5}};
    Scene scene = loadGltf(twoMaterialScene(dir));
    // json::array throughout: a braced one-element list would collapse to its element.
    auto overlay = [](const json& noise, const json& assignment) {
        json o = json::object();
        o["noises"] = json::array({noise});
        o["materials"] = json::array({assignment});
        return o;
    };
    json normal = json::object();
    normal["noise"] = 0;
    normal["scale"] = 2.5;
    json onMetal = json::object();
    onMetal["material"] = "Metal";
    onMetal["normalTexture"] = normal;
    applyNoiseOverlay(scene, writeOverlay(dir, overlay(relief, onMetal)));
    EXPECT_EQ(scene.materials[1].normalTexture.noise, 0);
    EXPECT_FLOAT_EQ(scene.materials[1].normalTexture.scale, 2.5f);
    EXPECT_EQ(scene.materials[0].normalTexture.noise, -1);

    struct Bad {
        json overlay;
        std::vector<std::string> fragments;
    };
    json onBase = json::object();
    onBase["material"] = 1;
    onBase["baseColorTexture"] = json::object();
    onBase["baseColorTexture"]["noise"] = 0;
    json badScale = onMetal;
    badScale["normalTexture"]["scale"] = "big";
    const std::vector<Bad> bad = {
        {overlay(isotropic(), onMetal), {"noises[0].output", "normalTexture takes relief only"}},
        {overlay(relief, onBase),
         {"noises[0].output", "output height is relief, which only normalTexture takes"}},
        {overlay(relief, badScale), {"materials[0].normalTexture.scale: expected a finite number"}},
    };
    for (const Bad& b : bad) {
        Scene fresh = loadGltf(twoMaterialScene(dir));
        const auto file = writeOverlay(dir, b.overlay, "bad.json");
        test::expectSceneError([&] { applyNoiseOverlay(fresh, file); }, file, b.fragments);
    }
}

TEST(NoiseOverlay, BadOverlaysNameTheFileAndField) {
    const json noises = json::array({isotropic()});
    // A vector, so that one entry stays a one-element array (a braced json would collapse).
    const auto with = [&](const std::vector<json>& materials) {
        return json({{"noises", noises}, {"materials", json(materials)}}).dump();
    };
    expectOverlayError("", {"file is empty"});
    // The 3D-space fields are read by the same code as in the extension.
    json surface = isotropic();
    surface["space"] = "surface";
    expectOverlayError(
        json({{"noises", json::array({surface})}, {"materials", json::array({onGround()})}}).dump(),
        {"noises[0].uvScale: applies only to uv space (space is surface)"});
    surface.erase("uvScale");
    surface["coordinates"] = "view";
    expectOverlayError(
        json({{"noises", json::array({surface})}, {"materials", json::array({onGround()})}}).dump(),
        {"noises[0].coordinates: 'view' is not object or world"});
    expectOverlayError("{\"materials\": [\n  {\"material\": 0,,}\n]}", {"invalid JSON", "line 2"});
    expectOverlayError("[]", {"expected an object"});
    expectOverlayError(json({{"materail", json::array()}}).dump(),
                       {"materail: unknown field (expected noises, materials)"});
    expectOverlayError(json({{"noises", noises}}).dump(), {"materials: missing"});
    expectOverlayError(json({{"materials", {{"a", 1}}}}).dump(), {"materials: expected an array"});
    expectOverlayError(with({5}), {"materials[0]: expected an object"});
    expectOverlayError(with({{{"baseColorTexture", {{"noise", 0}}}}}),
                       {"materials[0].material: missing"});
    expectOverlayError(with({onGround({{"material", true}})}),
                       {"materials[0].material: expected a material name or a non-negative index"});
    expectOverlayError(with({onGround({{"material", -1}})}),
                       {"materials[0].material: expected a material name"});
    expectOverlayError(with({onGround(), onGround({{"material", "Nope"}})}),
                       {"materials[1].material: no material named 'Nope'", "'Ground', 'Metal'"});
    expectOverlayError(with({onGround({{"material", 9}})}),
                       {"materials[0].material: index 9 out of range", "has 2 materials"});
    expectOverlayError(with({onGround({{"baseColorTexture", {{"noise", 1}}}})}),
                       {"materials[0].baseColorTexture.noise: index 1 out of range (noises has "
                        "1 entries)"});
    expectOverlayError(with({onGround({{"baseColorTexture", 0}})}),
                       {"materials[0].baseColorTexture: expected an object"});
    expectOverlayError(with({onGround({{"emissiveTexture", {{"noise", 0}}}})}),
                       {"materials[0].emissiveTexture: unknown field"});
    expectOverlayError(with({{{"material", "Ground"}}}), {"materials[0]: assigns nothing"});
    expectOverlayError(with({onGround({{"baseColorFactor", {1, 1, 1}}})}),
                       {"materials[0].baseColorFactor: expected 4 numbers"});
    expectOverlayError(with({onGround({{"baseColorFactor", {1, 1, 1, 2}}})}),
                       {"materials[0].baseColorFactor[3]: must be finite and in [0, 1]"});
    expectOverlayError(with({onGround({{"roughnessFactor", "rough"}})}),
                       {"materials[0].roughnessFactor: expected a number"});
    expectOverlayError(with({onGround({{"metallicFactor", -0.5}})}),
                       {"materials[0].metallicFactor: must be finite and in [0, 1]"});
    // The definitions are checked exactly as in the glTF extension.
    expectOverlayError(json({{"noises", {isotropic(-1.0)}}, {"materials", {onGround()}}}).dump(),
                       {"noises[0].a: must be finite and > 0"});
    json badOutput = isotropic();
    badOutput["output"] = {{"spline", {0, 1}}};
    expectOverlayError(
        json({{"noises", json::array({badOutput})}, {"materials", json::array({onGround()})}})
            .dump(),
        {"noises[0].output.spline: unknown output kind"});
    expectOverlayError(json({{"noises", isotropic()}, {"materials", {onGround()}}}).dump(),
                       {"noises: expected an array of noise definitions"});
}

TEST(NoiseOverlay, MissingFileAndFolder) {
    const auto dir = test::freshTestDir();
    try {
        NoiseOverlay::load(dir / "absent.json");
        ADD_FAILURE() << "loaded";
    } catch (const SceneError& e) {
        EXPECT_EQ(std::string(e.what()), (dir / "absent.json").string() + ": no such file");
    }
    EXPECT_THROW(NoiseOverlay::load(dir), SceneError);
}

}  // namespace
}  // namespace gabortrace
