// The glTF loader on bad input: each malformed file (checked in under tests/data/gltf, or a
// valid generated file with exactly one field broken) throws SceneError whose message is
// one line naming the file and the offending field. Run under ASan/UBSan in CI.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <string>

#include "expect_scene_error.h"
#include "gltf_test_builder.h"
#include "scene/gltf_loader.h"

namespace gabortrace {
namespace {

using test::GltfBuilder;

std::filesystem::path testData() {
    return GABORTRACE_SOURCE_DIR "/tests/data/gltf";
}

// Loads `file` expecting SceneError: one line, naming the file and every fragment.
void expectError(const std::filesystem::path& file, std::initializer_list<std::string> fragments) {
    SCOPED_TRACE(file.string());
    test::expectLoadError(file, fragments);
}

// A valid triangle with one edit applied, written as .gltf + .bin.
template <typename Edit>
std::filesystem::path broken(const std::string& name, Edit edit) {
    GltfBuilder b = GltfBuilder::triangle();
    edit(b);
    return b.writeGltf(test::freshTestDir(), name);
}

// ---- the file and its container ----

TEST(GltfLoaderBadInput, MissingAndEmptyFiles) {
    const auto dir = test::freshTestDir();
    expectError(dir / "absent.gltf", {"no such file"});
    test::writeText(dir / "empty.gltf", "");
    expectError(dir / "empty.gltf", {"file is empty"});
    expectError(dir, {"is a directory"});
}

TEST(GltfLoaderBadInput, TruncatedAndInvalidJson) {
    expectError(testData() / "truncated.gltf", {"invalid JSON", "unexpected end of input"});
    expectError(testData() / "invalid.gltf", {"invalid JSON", "line 3"});
    const auto dir = test::freshTestDir();
    test::writeText(dir / "array.gltf", "[1, 2, 3]");
    expectError(dir / "array.gltf", {"not an object"});
    test::writeText(dir / "noasset.gltf", "{\"nodes\": []}");
    expectError(dir / "noasset.gltf", {"asset: missing"});
    test::writeText(dir / "v1.gltf", "{\"asset\": {\"version\": \"1.0\"}}");
    expectError(dir / "v1.gltf", {"asset.version", "'1.0'"});
}

TEST(GltfLoaderBadInput, BadGlbContainer) {
    expectError(testData() / "bad_magic.glb", {"bad .glb magic"});
    const auto dir = test::freshTestDir();
    const std::vector<unsigned char> good = GltfBuilder::triangle().glbBytes();
    const auto write = [&](const std::string& name, std::vector<unsigned char> bytes) {
        test::writeBytes(dir / name, bytes.data(), bytes.size());
        return dir / name;
    };
    std::vector<unsigned char> v = good;
    v[4] = 1;  // version 1
    expectError(write("version.glb", v), {".glb version 1"});
    v = good;
    ASSERT_GT(v.size(), 28u);
    v.erase(v.end() - 8, v.end());  // cut into the BIN chunk
    expectError(write("truncated.glb", v), {".glb truncated", "header length"});
    v = good;
    v.push_back(0);
    expectError(write("long.glb", v), {"differs from the file size"});
    v = good;
    v.erase(v.begin() + 7, v.end());
    expectError(write("tiny.glb", v), {".glb header truncated"});
    // BIN chunk claims more bytes than the file holds.
    v = good;
    const std::size_t jsonLength =
        v[12] | v[13] << 8 | v[14] << 16 | static_cast<std::size_t>(v[15]) << 24;
    v[20 + jsonLength] += 64;
    expectError(write("binlen.glb", v), {"BIN chunk length"});
    // JSON chunk of the wrong type.
    v = good;
    v[16] = 'X';
    expectError(write("chunktype.glb", v), {"chunk 0 has type"});
}

// ---- references and ranges ----

TEST(GltfLoaderBadInput, IndexOutOfRange) {
    expectError(broken("mesh", [](GltfBuilder& b) { b.doc["nodes"][0]["mesh"] = 5; }),
                {"nodes[0].mesh", "index 5 out of range", "meshes has 1"});
    expectError(broken("indices",
                       [](GltfBuilder& b) { b.doc["meshes"][0]["primitives"][0]["indices"] = 9; }),
                {"meshes[0].primitives[0].indices", "index 9 out of range"});
    expectError(broken("attr",
                       [](GltfBuilder& b) {
                           b.doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 3;
                       }),
                {"meshes[0].primitives[0].attributes.NORMAL", "index 3 out of range"});
    expectError(broken("view", [](GltfBuilder& b) { b.doc["accessors"][1]["bufferView"] = 7; }),
                {"accessors[1].bufferView", "index 7"});
    expectError(broken("scene", [](GltfBuilder& b) { b.doc["scene"] = 2; }),
                {"scene: index 2 out of range"});
    expectError(broken("child", [](GltfBuilder& b) { b.doc["nodes"][0]["children"] = {4}; }),
                {"nodes[0].children[0]", "index 4"});
    expectError(broken("float", [](GltfBuilder& b) { b.doc["nodes"][0]["mesh"] = 0.5; }),
                {"nodes[0].mesh", "expected a non-negative integer"});
    expectError(broken("negative", [](GltfBuilder& b) { b.doc["nodes"][0]["mesh"] = -1; }),
                {"nodes[0].mesh", "expected a non-negative integer"});
    expectError(broken("light",
                       [](GltfBuilder& b) {
                           b.doc["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 0;
                       }),
                {"nodes[0].extensions.KHR_lights_punctual.light", "index 0 out of range"});
}

TEST(GltfLoaderBadInput, MaterialTextureAndImageIndicesOutOfRange) {
    expectError(broken("material",
                       [](GltfBuilder& b) {
                           b.doc["materials"] = nlohmann::json::array({nlohmann::json::object()});
                           b.doc["meshes"][0]["primitives"][0]["material"] = 3;
                       }),
                {"meshes[0].primitives[0].material", "index 3 out of range", "materials has 1"});
    expectError(broken("texture",
                       [](GltfBuilder& b) {
                           b.doc["materials"] = {
                               {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 2}}}}}}};
                       }),
                {"materials[0].pbrMetallicRoughness.baseColorTexture.index", "index 2"});
    expectError(broken("source",
                       [](GltfBuilder& b) {
                           b.doc["textures"] = {{{"source", 0}}};
                       }),
                {"textures[0].source", "index 0 out of range"});
    expectError(broken("noindex",
                       [](GltfBuilder& b) {
                           b.doc["materials"] = {{{"normalTexture", {{"scale", 1}}}}};
                       }),
                {"materials[0].normalTexture.index", "missing"});
}

// Core factors outside [0, 1] are refused naming the field (as the extensions' are), not clamped
// silently; rounding just outside is clamped.
TEST(GltfLoaderBadInput, FactorsOutsideTheUnitIntervalAreRefused) {
    expectError(
        broken("metallic",
               [](GltfBuilder& b) {
                   b.doc["materials"] = {{{"pbrMetallicRoughness", {{"metallicFactor", 5}}}}};
               }),
        {"materials[0].pbrMetallicRoughness.metallicFactor", "5 is outside [0, 1]"});
    expectError(broken("emissive",
                       [](GltfBuilder& b) {
                           b.doc["materials"] = {{{"emissiveFactor", {0.5, 2.0, 0.5}}}};
                       }),
                {"materials[0].emissiveFactor", "2 is outside [0, 1]"});
}

TEST(GltfLoaderBadInput, AccessorPastTheBufferViewsEnd) {
    // POSITION's view holds 36 bytes: 3 VEC3 floats.
    expectError(broken("count", [](GltfBuilder& b) { b.doc["accessors"][0]["count"] = 4; }),
                {"accessors[0]", "count 4", "= 48 exceeds bufferViews[0].byteLength 36"});
    expectError(broken("offset", [](GltfBuilder& b) { b.doc["accessors"][0]["byteOffset"] = 4; }),
                {"accessors[0]", "byteOffset 4", "exceeds bufferViews[0].byteLength 36"});
    // A huge count must be refused before anything is allocated for it.
    expectError(
        broken("huge", [](GltfBuilder& b) { b.doc["accessors"][0]["count"] = 2147483648u; }),
        {"accessors[0]", "count 2147483648", "exceeds bufferViews[0].byteLength"});
    expectError(broken("huge64",
                       [](GltfBuilder& b) {
                           b.doc["accessors"][0]["count"] =
                               std::numeric_limits<std::uint64_t>::max();
                       }),
                {"accessors[0]", "exceeds bufferViews[0].byteLength"});
    expectError(broken("noview",
                       [](GltfBuilder& b) {
                           b.doc["accessors"][0].erase("bufferView");
                           b.doc["accessors"][0]["count"] = 1u << 30;
                       }),
                {"accessors[0]", "without a bufferView exceeds the loader's limit"});
    expectError(broken("stride", [](GltfBuilder& b) { b.doc["bufferViews"][0]["byteStride"] = 8; }),
                {"bufferViews[0].byteStride", "8 is smaller than the 12-byte elements"});
    expectError(broken("sparse",
                       [](GltfBuilder& b) {
                           b.doc["accessors"][0]["sparse"] = {
                               {"count", 2},
                               {"indices", {{"bufferView", 2}, {"componentType", 5123}}},
                               {"values", {{"bufferView", 1}, {"byteOffset", 20}}}};
                       }),
                {"accessors[0].sparse.values", "exceeds bufferViews[1].byteLength 36"});
}

TEST(GltfLoaderBadInput, BufferViewPastTheBuffer) {
    expectError(
        broken("length", [](GltfBuilder& b) { b.doc["bufferViews"][0]["byteLength"] = 500; }),
        {"bufferViews[0]", "byteLength 500 exceeds buffers[0].byteLength"});
    expectError(
        broken("offset", [](GltfBuilder& b) { b.doc["bufferViews"][2]["byteOffset"] = 1u << 31; }),
        {"bufferViews[2]", "exceeds buffers[0].byteLength"});
    expectError(
        broken("stride4", [](GltfBuilder& b) { b.doc["bufferViews"][0]["byteStride"] = 6; }),
        {"bufferViews[0].byteStride", "6 is not a multiple of 4"});
}

TEST(GltfLoaderBadInput, BufferLengthsAndFiles) {
    auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    auto file = b.writeGltf(dir, "tri");
    // The .bin shorter than byteLength.
    test::writeBytes(dir / "tri.bin", b.bin.data(), b.bin.size() - 4);
    expectError(file, {"buffers[0].byteLength", "holds"});
    std::filesystem::remove(dir / "tri.bin");
    expectError(file, {"buffers[0].uri", "'tri.bin' not found"});

    nlohmann::json d = b.doc;
    d["buffers"] = {{{"uri", "data:application/octet-stream;base64," + test::base64(b.bin)},
                     {"byteLength", b.bin.size() + 3}}};
    test::writeText(dir / "datauri.gltf", d.dump());
    expectError(dir / "datauri.gltf", {"buffers[0].byteLength", "data URI holds"});
    d["buffers"][0]["uri"] = "data:application/octet-stream;base64,AAA*AAAA";
    test::writeText(dir / "base64.gltf", d.dump());
    expectError(dir / "base64.gltf", {"buffers[0].uri", "invalid base64"});
    d["buffers"][0]["uri"] = "https://example.com/tri.bin";
    test::writeText(dir / "remote.gltf", d.dump());
    expectError(dir / "remote.gltf", {"buffers[0].uri", "not a relative file reference"});
    d["buffers"][0].erase("uri");
    test::writeText(dir / "nouri.gltf", d.dump());
    expectError(dir / "nouri.gltf", {"buffers[0]", "has no uri"});
}

TEST(GltfLoaderBadInput, MissingOrUndecodableImage) {
    expectError(broken("missing",
                       [](GltfBuilder& b) {
                           b.doc["images"] = {{{"uri", "textures/missing.png"}}};
                       }),
                {"images[0].uri", "'textures/missing.png' not found"});
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["images"] = {{{"uri", "garbage.png"}}};
    test::writeText(dir / "garbage.png", "this is not a PNG file at all");
    expectError(b.writeGltf(dir, "garbage"), {"images[0]", "cannot decode"});
    b.doc["images"] = {{{"uri", "garbage.png"}, {"bufferView", 0}}};
    expectError(b.writeGltf(dir, "both"), {"images[0]", "both uri and bufferView"});
}

// ---- types and values ----

TEST(GltfLoaderBadInput, BadComponentTypes) {
    expectError(broken("ct", [](GltfBuilder& b) { b.doc["accessors"][0]["componentType"] = 5000; }),
                {"accessors[0].componentType", "5000"});
    expectError(
        broken("int", [](GltfBuilder& b) { b.doc["accessors"][0]["componentType"] = 5124; }),
        {"accessors[0].componentType", "5124"});
    expectError(
        broken("ushortpos", [](GltfBuilder& b) { b.doc["accessors"][0]["componentType"] = 5123; }),
        {"accessors[0]", "UNSIGNED_SHORT components cannot be used as", "attributes.POSITION"});
    expectError(broken("vec2pos", [](GltfBuilder& b) { b.doc["accessors"][0]["type"] = "VEC2"; }),
                {"accessors[0]", "type VEC2 cannot be used as", "POSITION", "expected VEC3"});
    expectError(broken("type", [](GltfBuilder& b) { b.doc["accessors"][0]["type"] = "VEC5"; }),
                {"accessors[0].type", "'VEC5'"});
    expectError(
        broken("normfloat", [](GltfBuilder& b) { b.doc["accessors"][1]["normalized"] = true; }),
        {"accessors[1]", "normalized FLOAT"});
    expectError(
        broken("floatidx", [](GltfBuilder& b) { b.doc["accessors"][2]["componentType"] = 5126; }),
        {"accessors[2]", "FLOAT components cannot be used as", "indices"});
}

TEST(GltfLoaderBadInput, IndexValuesAndCounts) {
    expectError(broken("value",
                       [](GltfBuilder& b) {
                           const std::vector<std::uint16_t> idx = {0, 1, 7};
                           b.doc["accessors"][2]["bufferView"] = b.addView(idx);
                       }),
                {"accessors[2]", "index 7 (element 2) is not below the POSITION count 3"});
    expectError(broken("count", [](GltfBuilder& b) { b.doc["accessors"][2]["count"] = 2; }),
                {"meshes[0].primitives[0]", "2 vertices is not a multiple of 3"});
    expectError(broken("normalcount", [](GltfBuilder& b) { b.doc["accessors"][1]["count"] = 2; }),
                {"accessors[1]", "count 2 differs from the POSITION count 3"});
    expectError(
        broken("mode", [](GltfBuilder& b) { b.doc["meshes"][0]["primitives"][0]["mode"] = 9; }),
        {"meshes[0].primitives[0].mode", "9 is outside [0, 6]"});
}

TEST(GltfLoaderBadInput, NonFinitePositions) {
    for (const float bad :
         {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        expectError(broken("nan",
                           [&](GltfBuilder& b) {
                               std::memcpy(b.bin.data() + 16, &bad, sizeof bad);  // vertex 1, y
                           }),
                    {"accessors[0]", "element 1", "POSITION", "not finite"});
    }
}

TEST(GltfLoaderBadInput, NonFiniteJsonNumbers) {
    // JSON has no inf; 1e999 would overflow a double to one, and is refused as it is parsed.
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["nodes"][0]["translation"] = {12345, 0, 0};
    const auto file = b.writeGltf(dir, "inf");
    std::ifstream in(file);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    text.replace(text.find("12345"), 5, "-1e999");
    test::writeText(dir / "translation.gltf", text);
    expectError(dir / "translation.gltf", {"invalid JSON", "number overflow", "1e999"});
}

TEST(GltfLoaderBadInput, SparseIndices) {
    const auto sparse = [](std::vector<std::uint16_t> idx) {
        return [idx](GltfBuilder& b) {
            const std::vector<float> val(idx.size() * 3, 0.5f);
            b.doc["accessors"][0]["sparse"] = {
                {"count", idx.size()},
                {"indices", {{"bufferView", b.addView(idx)}, {"componentType", 5123}}},
                {"values", {{"bufferView", b.addView(val)}}}};
        };
    };
    expectError(broken("range", sparse({0, 3})),
                {"accessors[0].sparse.indices", "index 3 (entry 1) is not below count 3"});
    expectError(broken("order", sparse({2, 1})),
                {"accessors[0].sparse.indices", "not strictly increasing"});
    expectError(broken("count", sparse({0, 1, 2, 2})), {"accessors[0].sparse.count", "4"});
}

TEST(GltfLoaderBadInput, RequiredUnsupportedExtension) {
    expectError(broken("draco",
                       [](GltfBuilder& b) {
                           b.doc["extensionsUsed"] = {"EXT_mesh_gpu_instancing"};
                           b.doc["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
                       }),
                {"extensionsRequired", "EXT_mesh_gpu_instancing", "not supported"});
}

TEST(GltfLoaderBadInput, NodeGraphsThatAreNotForests) {
    expectError(broken("cycle",
                       [](GltfBuilder& b) {
                           b.addNode({{"children", {2}}});
                           b.addNode({{"children", {1}}});
                       }),
                {"nodes[1].children", "cycle: nodes[2] -> nodes[1] -> nodes[2]"});
    expectError(broken("self", [](GltfBuilder& b) { b.doc["nodes"][0]["children"] = {0}; }),
                {"nodes[0].children", "its own child"});
    expectError(broken("twoparents",
                       [](GltfBuilder& b) {
                           b.addNode({{"children", {0}}});
                           b.addNode({{"children", {0}}});
                           b.doc["scenes"][0]["nodes"] = {1, 2};
                       }),
                {"nodes[2].children", "nodes[0] is already a child of nodes[1]", "forest"});
    expectError(broken("nonroot",
                       [](GltfBuilder& b) {
                           b.addNode({{"children", {0}}});
                           b.doc["scenes"][0]["nodes"] = {0, 1};
                       }),
                {"scenes[0].nodes", "nodes[0] is not a root node"});
    expectError(broken("twice",
                       [](GltfBuilder& b) {
                           b.doc["scenes"][0]["nodes"] = {0, 0};
                       }),
                {"scenes[0].nodes", "listed twice"});
}

TEST(GltfLoaderBadInput, NodeTransformsCamerasAndLights) {
    expectError(
        broken("matrix",
               [](GltfBuilder& b) { b.doc["nodes"][0]["matrix"] = std::vector<float>(15, 0.0f); }),
        {"nodes[0].matrix", "has 15 elements, expected 16"});
    expectError(broken("both",
                       [](GltfBuilder& b) {
                           b.doc["nodes"][0]["matrix"] = std::vector<float>(16, 0.0f);
                           b.doc["nodes"][0]["translation"] = {0, 0, 0};
                       }),
                {"nodes[0].matrix", "together with"});
    expectError(broken("quat",
                       [](GltfBuilder& b) {
                           b.doc["nodes"][0]["rotation"] = {0, 0, 0, 0};
                       }),
                {"nodes[0].rotation", "not a unit quaternion"});
    expectError(broken("yfov",
                       [](GltfBuilder& b) {
                           b.doc["cameras"] = {{{"type", "perspective"},
                                                {"perspective", {{"yfov", 0}, {"znear", 0.1}}}}};
                           b.addNode({{"camera", 0}});
                           b.doc["scenes"][0]["nodes"] = {0, 1};
                       }),
                {"cameras[0].perspective.yfov", "outside (0, pi)"});
    expectError(broken("camtype",
                       [](GltfBuilder& b) {
                           b.doc["cameras"] = {{{"type", "fisheye"}}};
                       }),
                {"cameras[0].type", "'fisheye'"});
    expectError(broken("cone",
                       [](GltfBuilder& b) {
                           b.doc["extensions"]["KHR_lights_punctual"]["lights"] = {
                               {{"type", "spot"},
                                {"spot", {{"innerConeAngle", 0.6}, {"outerConeAngle", 0.5}}}}};
                           b.doc["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 0;
                       }),
                {"extensions.KHR_lights_punctual.lights[0].spot", "inner 0.6 and outer 0.5"});
    expectError(broken("alpha",
                       [](GltfBuilder& b) {
                           b.doc["materials"] = {{{"alphaMode", "CLIP"}}};
                       }),
                {"materials[0].alphaMode", "'CLIP'"});
    expectError(broken("wrap",
                       [](GltfBuilder& b) {
                           b.doc["samplers"] = {{{"wrapS", 1234}}};
                       }),
                {"samplers[0].wrapS", "1234 is not a wrap mode"});
}

}  // namespace
}  // namespace gabortrace
