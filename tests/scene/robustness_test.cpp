// The loader against input built to crash it (issue #15): JSON nested deep enough to exhaust a
// recursive parser, numbers that overflow float, scenes beyond the range rays can be traced
// in, image headers claiming gigabytes, arrays of a million entries, files that are not
// regular files. Each is refused with one line naming the file and the field.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "expect_scene_error.h"
#include "gltf_test_builder.h"
#include "noise_test_scenes.h"
#include "scene/gltf_loader.h"
#include "scene/json_text.h"
#include "scene/noise_json.h"
#include "scene/overlay.h"

namespace gabortrace {
namespace {

using nlohmann::json;
using test::GltfBuilder;

std::string nested(std::size_t depth, const std::string& open = "[",
                   const std::string& close = "]") {
    std::string s;
    for (std::size_t i = 0; i < depth; ++i)
        s += open;
    for (std::size_t i = 0; i < depth; ++i)
        s += close;
    return s;
}

TEST(JsonText, DepthIsCountedOutsideStringsOnly) {
    EXPECT_FALSE(jsontext::depthExceededAt(nested(512)));
    EXPECT_EQ(jsontext::depthExceededAt(nested(513)), 512u);
    // Brackets inside strings (with escaped quotes) do not nest.
    const std::string inString = "[\"" + std::string(600, '[') + "\\\"" + "\"]";
    EXPECT_FALSE(jsontext::depthExceededAt(inString));
    std::string problem;
    EXPECT_FALSE(jsontext::parse(nested(20000, "{\"a\":", "}"), problem));
    EXPECT_NE(problem.find("nested deeper than 512 levels"), std::string::npos) << problem;
    EXPECT_FALSE(jsontext::parse("[1e999]", problem));
    EXPECT_EQ(problem.find("[json.exception"), std::string::npos) << problem;
    EXPECT_NE(problem.find("1e999"), std::string::npos) << problem;
}

TEST(GltfRobustness, DeeplyNestedJsonIsRefusedBeforeParsing) {
    // 15,000 levels in extras: tinygltf's recursive value parser overflows the stack on it.
    GltfBuilder b = GltfBuilder::triangle();
    std::string text = b.doc.dump();
    text.insert(text.size() - 1, ",\"extras\":" + nested(15000));
    const auto dir = test::freshTestDir();
    test::writeText(dir / "deep.gltf", text);
    test::expectLoadError(dir / "deep.gltf", {"nested deeper than 512 levels"});
}

TEST(GltfRobustness, NotARegularFile) {
    test::expectLoadError("/dev/zero", {"not a regular file"});
}

TEST(GltfRobustness, TransformsThatOverflowFloat) {
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["nodes"][0]["translation"] = {1e300, 0, 0};
    test::expectLoadError(b.writeGltf(dir, "t"), {"nodes[0].translation", "overflows a float"});
    b = GltfBuilder::triangle();
    b.doc["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1e39, 1};
    test::expectLoadError(b.writeGltf(dir, "m"), {"nodes[0].matrix", "overflows a float"});
    b = GltfBuilder::triangle();
    b.doc["nodes"][0]["scale"] = {1e39, 1, 1};
    test::expectLoadError(b.writeGltf(dir, "s"), {"nodes[0].scale", "overflows a float"});
}

TEST(GltfRobustness, ScenesBeyondTheTraceableRange) {
    const auto dir = test::freshTestDir();
    // Finite and in float range, but the vertices land at 1e19: beyond what Embree traces.
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["nodes"][0]["scale"] = {1e19, 1e19, 1e19};
    test::expectLoadError(b.writeGltf(dir, "scaled"),
                          {"nodes[0]", "vertex 1 of its mesh lands at", "beyond the +-1e+16"});
    // Two finite transforms whose product overflows.
    b = GltfBuilder::triangle();
    b.doc["nodes"][0] = {{"scale", {1e30, 1e30, 1e30}}, {"children", {1}}};
    b.addNode({{"mesh", 0}, {"scale", {1e30, 1e30, 1e30}}});
    test::expectLoadError(b.writeGltf(dir, "product"), {"nodes[1]"});
    // A camera far away.
    b = GltfBuilder::triangle();
    b.doc["cameras"] = {
        {{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 0.1}}}}};
    b.addNode({{"camera", 0}, {"translation", {1e30, 0, 0}}});
    b.doc["scenes"][0]["nodes"] = {0, 1};
    test::expectLoadError(b.writeGltf(dir, "camera"), {"nodes[1]", "the camera lies at (1e+30"});
    b = GltfBuilder::triangle();
    b.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    b.doc["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}}};
    b.addNode({{"translation", {0, -3e20, 0}},
               {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    b.doc["scenes"][0]["nodes"] = {0, 1};
    test::expectLoadError(b.writeGltf(dir, "light"), {"nodes[1]", "the light lies at"});
    // Large but within range loads.
    b = GltfBuilder::triangle();
    b.doc["nodes"][0]["scale"] = {1e15, 1e15, 1e15};
    EXPECT_NO_THROW(loadGltf(b.writeGltf(dir, "large")));
}

TEST(GltfRobustness, TooManyEntries) {
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["nodes"] = json::array();
    for (std::size_t i = 0; i <= (std::size_t{1} << 20); ++i)
        b.doc["nodes"].push_back(json::object());
    b.doc["scenes"][0]["nodes"] = json::array();
    test::expectLoadError(b.writeGltf(test::freshTestDir(), "many"),
                          {"nodes: has 1048577 entries, more than the 1048576"});
}

// The bytes of a PNG that stops after its IHDR chunk, claiming width x height pixels of 8-bit
// grey (colour type 0) or RGBA (6). stb_image refuses headers beyond 1 GiB in its own channel
// count, so the bomb is grey: 400 MB to stb, four times that once expanded to RGBA.
std::vector<unsigned char> pngHeader(std::uint32_t width, std::uint32_t height,
                                     unsigned char colorType = 6) {
    std::vector<unsigned char> p = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A,
                                    0,    0,   0,   13,  'I',  'H',  'D',  'R'};
    for (std::uint32_t v : {width, height})
        for (int shift = 24; shift >= 0; shift -= 8)
            p.push_back(static_cast<unsigned char>(v >> shift));
    p.insert(p.end(), {8, colorType, 0, 0, 0, 0, 0, 0, 0});  // then a (wrong) CRC
    return p;
}

TEST(GltfRobustness, ImageBombsAreRefusedFromTheirHeader) {
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["images"] = {
        {{"uri", "data:image/png;base64," + test::base64(pngHeader(20000, 20000, 0))}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    const auto bomb = b.writeGltf(dir, "bomb");
    test::expectLoadError(
        bomb, {"images[0]", "20000x20000 pixels would decode to 1526 MiB", "--max-image-side"});
    // Under the side limit but over the byte limit.
    GltfLoadOptions small;
    small.maxImageBytes = 1 << 20;
    b.doc["images"] = {{{"uri", "data:image/png;base64," + test::base64(pngHeader(1024, 1024))}}};
    const auto mib4 = b.writeGltf(dir, "mib4");
    test::expectSceneError([&] { loadGltf(mib4, small); }, mib4, {"images[0]", "4 MiB"});
    // With the limits raised the header passes and the (absent) pixels fail to decode: the
    // limit, not the decoder, refused it above.
    GltfLoadOptions large;
    large.maxImageSide = 1 << 16;
    large.maxImageBytes = std::uint64_t{4} << 30;
    test::expectSceneError([&] { loadGltf(bomb, large); }, bomb, {"images[0]", "cannot decode"});
    // A real 1x1 PNG under a limit of 0 bytes.
    b.doc["images"] = {{{"uri", test::kGreyPng}}};
    GltfLoadOptions none;
    none.maxImageBytes = 0;
    const auto grey = b.writeGltf(dir, "grey");
    test::expectSceneError([&] { loadGltf(grey, none); }, grey, {"images[0]", "1x1 pixels"});
    EXPECT_NO_THROW(loadGltf(grey));
}

TEST(NoiseJsonDescribe, DeepValuesAreShortAndCheap) {
    json deep = json::array();
    json* inner = &deep;
    for (int i = 0; i < 100000; ++i) {
        inner->push_back(json::array());
        inner = &inner->back();
    }
    const std::string d = noisejson::describe(deep);
    EXPECT_LE(d.size(), 40u);
    EXPECT_EQ(d.rfind("[[[[", 0), 0u) << d;
    EXPECT_EQ(noisejson::describe(json::parse(R"([[1,0,0],[0,1,0]])")), "[[1,0,0],[0,1,0]]");
    EXPECT_EQ(noisejson::describe(json::parse(R"({"a":{"b":{"c":{"d":1}}}})")),
              R"({"a":{"b":{"c":{...}}}})");
}

std::filesystem::path triangleScene(const std::filesystem::path& dir) {
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["materials"] = {{{"name", "Ground"}}};
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    return b.writeGltf(dir, "scene");
}

void expectOverlayLoadError(const std::string& text, const std::vector<std::string>& fragments) {
    const auto dir = test::freshTestDir();
    const auto file = dir / "overlay.json";
    test::writeText(file, text);
    Scene scene = loadGltf(triangleScene(dir));
    test::expectSceneError([&] { applyNoiseOverlay(scene, file); }, file, fragments);
}

TEST(OverlayRobustness, DeepNumbersAndOverflowsNameTheFile) {
    expectOverlayLoadError("{\"materials\": " + nested(100000) + "}", {"nested deeper than 512"});
    expectOverlayLoadError(
        R"({"noises": [], "materials": [{"material": 0, "metallicFactor": 1e999}]})",
        {"invalid JSON", "1e999"});
    test::expectSceneError([] { NoiseOverlay::load("/dev/zero"); }, "/dev/zero",
                           {"not a regular file"});
}

}  // namespace
}  // namespace gabortrace

namespace gabortrace {
namespace {

TEST(NoiseJsonDirection, TinyAndHugeDirectionsAreDirections) {
    for (const auto& [given, unit] :
         {std::pair{json::array({1e-30, 0, 0}), glm::vec3(1, 0, 0)},
          std::pair{json::array({0, 1e300, 0}), glm::vec3(0, 1, 0)},
          std::pair{json::array({0, -3e-40, 3e-40}), glm::vec3(0, -0.70710678f, 0.70710678f)}}) {
        SCOPED_TRACE(given.dump());
        const json definition = {{"type", "anisotropic"},
                                 {"space", "surface"},
                                 {"w0", 1.2},
                                 {"direction", given},
                                 {"output", {{"colors", {{0, 0, 0}, {1, 1, 1}}}}}};
        const NoiseTexture noise = noisejson::Reader("test.json").definition(definition, "noise");
        const glm::vec3 d = noise.definition().direction;
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(d[k], unit[k], 1e-6f);
    }
}

}  // namespace
}  // namespace gabortrace
