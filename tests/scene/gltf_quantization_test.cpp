// KHR_mesh_quantization: integer and normalized storages decode to the floats their plain
// counterparts hold, only in files that list the extension, and with the accessor bounds
// checks of any other accessor. Also KHR_materials_variants' material choice.
#include <gtest/gtest.h>

#include <fstream>

#include "expect_scene_error.h"
#include "gltf_test_builder.h"
#include "scene/gltf_loader.h"

namespace gabortrace {
namespace {

std::filesystem::path testScene(const char* name) {
    return std::filesystem::path(GABORTRACE_SOURCE_DIR "/tests/scenes") / name;
}

const Mesh& meshOfNode(const Scene& s, const std::string& node) {
    for (const Instance& i : s.instances)
        if (i.nodeName == node) return s.meshes[static_cast<std::size_t>(i.mesh)];
    throw std::runtime_error("no instance of node " + node);
}

// SHORT positions (0..2), normalized BYTE normals and tangents (127 = 1), UNSIGNED_SHORT
// texcoords and a normalized BYTE morph delta (127/127 = 1, mesh weight 1) against the same
// quad in FLOAT.
TEST(GltfQuantization, QuantizedQuadEqualsItsFloatTwin) {
    const Scene s = loadGltf(testScene("quantized_quad.gltf"));
    EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    const Mesh& q = meshOfNode(s, "quantized");
    const Mesh& p = meshOfNode(s, "plain");
    ASSERT_EQ(q.positions.size(), 4u);
    ASSERT_EQ(p.positions.size(), 4u);
    EXPECT_EQ(q.indices, p.indices);
    for (std::size_t v = 0; v < 4; ++v) {
        SCOPED_TRACE(v);
        EXPECT_EQ(q.positions[v], p.positions[v]);
        EXPECT_EQ(q.normals[v], p.normals[v]);
        EXPECT_EQ(q.tangents[v], p.tangents[v]);
        EXPECT_EQ(q.texcoords[0][v], p.texcoords[0][v]);
    }
    EXPECT_EQ(q.positions[3], glm::vec3(2, 2, 1));  // the morph delta applied
    EXPECT_EQ(q.texcoords[0][3], glm::vec2(1, 1));
}

TEST(GltfQuantization, IntegerStoragesNeedTheExtension) {
    const auto dir = test::freshTestDir();
    std::ifstream in(testScene("quantized_quad.gltf"));
    nlohmann::json doc = nlohmann::json::parse(in);
    doc.erase("extensionsUsed");
    doc.erase("extensionsRequired");
    test::writeText(dir / "plain.gltf", doc.dump());
    test::expectLoadError(dir / "plain.gltf", {"accessors[1]",
                                               "SHORT components cannot be used as "
                                               "meshes[0].primitives[0].attributes.POSITION",
                                               "expected FLOAT"});
}

TEST(GltfQuantization, NormalsStayNormalizedSigned) {
    // Unsigned normals cannot point both ways: the extension allows BYTE and SHORT only.
    const auto dir = test::freshTestDir();
    test::GltfBuilder b;
    b.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
    b.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
    const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const std::vector<std::uint8_t> normals = {0, 0, 255, 0, 0, 0, 255, 0, 0, 0, 255, 0};
    const int nrm = b.addAccessor(b.addView(normals, 4), 5121, 3, "VEC3", 0, true);
    b.addMesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}});
    b.addNode({{"mesh", 0}});
    test::expectLoadError(b.writeEmbedded(dir, "unorm"),
                          {"accessors[1]", "normalized UNSIGNED_BYTE components cannot be used as",
                           "NORMAL", "normalized BYTE, normalized SHORT"});
}

TEST(GltfQuantization, QuantizedAccessorsAreBoundsChecked) {
    // Three SHORT VEC3 positions padded to 8 bytes need 2 * 8 + 6 = 22 bytes; the view has 20.
    const auto dir = test::freshTestDir();
    test::GltfBuilder b;
    b.doc["extensionsUsed"] = {"KHR_mesh_quantization"};
    b.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
    const std::vector<std::int16_t> pos = {0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const int view = b.addView(pos, 8);
    const int acc = b.addAccessor(view, 5122, 3, "VEC3");
    b.addMesh({{"attributes", {{"POSITION", acc}}}});
    b.addNode({{"mesh", 0}});
    test::expectLoadError(b.writeEmbedded(dir, "short"),
                          {"accessors[0]", "(count 3 - 1) * stride 8 + element 6 bytes = 22",
                           "bufferViews[0].byteLength 20"});
}

// ---- KHR_materials_variants ----

Scene loadVariant(const std::string& variant) {
    GltfLoadOptions o;
    o.variant = variant;
    return loadGltf(testScene("variants.gltf"), o);
}

TEST(GltfVariants, VariantsChooseThePrimitivesMaterial) {
    const Scene d = loadVariant("");
    EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
    EXPECT_EQ(meshOfNode(d, "quad").material, 0);
    EXPECT_EQ(meshOfNode(loadVariant("Blue"), "quad").material, 1);
    EXPECT_EQ(meshOfNode(loadVariant("Green"), "quad").material, 2);
    EXPECT_EQ(d.catalogue.variants, (std::vector<std::string>{"Blue", "Green"}));
}

TEST(GltfVariants, UnknownVariantIsRefusedListingTheFilesOnes) {
    test::expectSceneError(
        [] { loadVariant("Purple"); }, testScene("variants.gltf"),
        {"extensions.KHR_materials_variants", "no variant 'Purple'", "'Blue', 'Green'"});
}

TEST(GltfVariants, MappingToAMissingMaterialIsRefused) {
    const auto dir = test::freshTestDir();
    std::ifstream in(testScene("variants.gltf"));
    nlohmann::json doc = nlohmann::json::parse(in);
    doc["meshes"][0]["primitives"][0]["extensions"]["KHR_materials_variants"]["mappings"][0]
       ["material"] = 7;
    test::writeText(dir / "bad.gltf", doc.dump());
    test::expectSceneError(
        [&] {
            GltfLoadOptions o;
            o.variant = "Blue";
            loadGltf(dir / "bad.gltf", o);
        },
        dir / "bad.gltf", {"meshes[0].primitives[0].material", "index 7 out of range"});
}

}  // namespace
}  // namespace gabortrace
