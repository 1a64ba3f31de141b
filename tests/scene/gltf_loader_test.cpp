// The glTF loader on valid input: the Khronos sample assets in ../shared/assets/gltf with
// the counts and values their files define, a hand-written file with external resources
// and every supported material feature, and generated files for the accessor forms,
// primitive modes, node hierarchies, containers, and the generated normals and tangents.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "expect_vec_near.h"
#include "gltf_test_builder.h"
#include "scene/gltf_loader.h"
#include "scene/mesh_generation.h"

namespace gabortrace {
namespace {

using test::GltfBuilder;

constexpr float kEps = 1e-5f;

std::filesystem::path sharedAssets() {
    return GABORTRACE_SHARED_DIR "/assets/gltf";
}
std::filesystem::path testData() {
    return GABORTRACE_SOURCE_DIR "/tests/data/gltf";
}

#define REQUIRE_SHARED_ASSETS()                                          \
    if (!std::filesystem::is_directory(sharedAssets()))                  \
    GTEST_SKIP() << "shared glTF assets not found at " << sharedAssets() \
                 << " (they live in ../shared beside the project root)"

std::size_t triangles(const Scene& s) {
    std::size_t n = 0;
    for (const Mesh& m : s.meshes)
        n += m.triangleCount();
    return n;
}

glm::vec3 transformPoint(const glm::mat4& m, glm::vec3 p) {
    return glm::vec3(m * glm::vec4(p, 1));
}

// ---- the shared Khronos samples ----

TEST(GltfLoaderAssets, EveryAssetLoadsWithoutWarnings) {
    REQUIRE_SHARED_ASSETS();
    int loaded = 0;
    for (const auto& entry : std::filesystem::directory_iterator(sharedAssets())) {
        if (entry.path().extension() != ".gltf") continue;
        SCOPED_TRACE(entry.path().filename().string());
        const Scene s = loadGltf(entry.path());
        EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
        EXPECT_FALSE(s.meshes.empty());
        EXPECT_FALSE(s.instances.empty());
        EXPECT_FALSE(s.worldBounds.empty());
        for (const Mesh& m : s.meshes) {
            EXPECT_EQ(m.indices.size() % 3, 0u);
            EXPECT_EQ(m.normals.size(), m.positions.size());
            for (std::uint32_t i : m.indices)
                ASSERT_LT(i, m.positions.size());
            for (const glm::vec3& n : m.normals)
                EXPECT_NEAR(glm::length(n), 1.0f, 1e-4f);
        }
        ++loaded;
    }
    EXPECT_EQ(loaded, 9);
}

TEST(GltfLoaderAssets, Box) {
    REQUIRE_SHARED_ASSETS();
    const Scene s = loadGltf(sharedAssets() / "Box.gltf");
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(triangles(s), 12u);
    EXPECT_EQ(s.meshes[0].positions.size(), 24u);
    EXPECT_FALSE(s.meshes[0].generatedNormals);
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_VEC_NEAR(s.materials[0].baseColorFactor, glm::vec4(0.8f, 0, 0, 1), kEps);
    EXPECT_EQ(s.meshes[0].material, 0);
    EXPECT_TRUE(s.cameras.empty());
    EXPECT_TRUE(s.images.empty());
    ASSERT_EQ(s.instances.size(), 1u);
    // The root's matrix turns +Y up into -Z: y' = -z... a cube of half size 0.5 stays put.
    EXPECT_VEC_NEAR(s.worldBounds.lo, glm::vec3(-0.5f), kEps);
    EXPECT_VEC_NEAR(s.worldBounds.hi, glm::vec3(0.5f), kEps);
    const glm::mat4& m = s.instances[0].objectToWorld;
    EXPECT_VEC_NEAR(transformPoint(m, {0, 1, 0}), glm::vec3(0, 0, -1), kEps);
}

TEST(GltfLoaderAssets, BoxTexturedDecodesItsPng) {
    REQUIRE_SHARED_ASSETS();
    const Scene s = loadGltf(sharedAssets() / "BoxTextured.gltf");
    ASSERT_EQ(s.images.size(), 1u);
    EXPECT_EQ(s.images[0].width, 211);
    EXPECT_EQ(s.images[0].height, 211);
    EXPECT_EQ(s.images[0].channels, 4);
    EXPECT_EQ(s.images[0].data.size(), 211u * 211u * 4u);
    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].image, 0);
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].baseColorTexture.texture, 0);
    EXPECT_EQ(s.meshes[0].texcoords[0].size(), 24u);
    EXPECT_EQ(triangles(s), 12u);
}

TEST(GltfLoaderAssets, BoxVertexColors) {
    REQUIRE_SHARED_ASSETS();
    const Scene s = loadGltf(sharedAssets() / "BoxVertexColors.gltf");
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh& m = s.meshes[0];
    ASSERT_EQ(m.colors.size(), 24u);
    // COLOR_0 is float VEC3, interleaved at stride 12 after POSITION and NORMAL.
    EXPECT_VEC_NEAR(m.colors[0], glm::vec4(0, 0, 0, 1), kEps);
    EXPECT_VEC_NEAR(m.colors[1], glm::vec4(1, 0, 0, 1), kEps);
    EXPECT_VEC_NEAR(m.colors[2], glm::vec4(1, 1, 0, 1), kEps);
    EXPECT_EQ(m.material, -1);
    EXPECT_EQ(triangles(s), 12u);
}

TEST(GltfLoaderAssets, CamerasHasOnePerspectiveAndOneOrthographic) {
    REQUIRE_SHARED_ASSETS();
    const Scene s = loadGltf(sharedAssets() / "Cameras.gltf");
    ASSERT_EQ(s.cameras.size(), 2u);
    EXPECT_EQ(s.cameras[0].type, Camera::Type::Perspective);
    EXPECT_NEAR(s.cameras[0].yfov, 0.7f, kEps);
    EXPECT_NEAR(s.cameras[0].aspectRatio, 1.0f, kEps);
    EXPECT_NEAR(s.cameras[0].znear, 0.01f, kEps);
    EXPECT_EQ(s.cameras[1].type, Camera::Type::Orthographic);
    EXPECT_NEAR(s.cameras[1].xmag, 1.0f, kEps);
    EXPECT_NEAR(s.cameras[1].ymag, 1.0f, kEps);
    for (const Camera& c : s.cameras) {
        EXPECT_VEC_NEAR(glm::vec3(c.cameraToWorld[3]), glm::vec3(0.5f, 0.5f, 3.0f), kEps);
        EXPECT_VEC_NEAR(glm::vec3(c.cameraToWorld[2]), glm::vec3(0, 0, 1), kEps);
    }
    // One quad without normals: flat normals, vertices un-shared.
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(triangles(s), 2u);
    EXPECT_TRUE(s.meshes[0].generatedNormals);
    EXPECT_EQ(s.meshes[0].positions.size(), 6u);
    for (const glm::vec3& n : s.meshes[0].normals)
        EXPECT_VEC_NEAR(n, glm::vec3(0, 0, 1), kEps);
}

TEST(GltfLoaderAssets, SimpleMeshesInstancesOneMeshTwice) {
    REQUIRE_SHARED_ASSETS();
    const Scene s = loadGltf(sharedAssets() / "SimpleMeshes.gltf");
    ASSERT_EQ(s.meshes.size(), 1u);
    ASSERT_EQ(s.instances.size(), 2u);
    EXPECT_EQ(s.instances[0].mesh, 0);
    EXPECT_EQ(s.instances[1].mesh, 0);
    EXPECT_VEC_NEAR(glm::vec3(s.instances[0].objectToWorld[3]), glm::vec3(0.0f), kEps);
    EXPECT_VEC_NEAR(glm::vec3(s.instances[1].objectToWorld[3]), glm::vec3(1, 0, 0), kEps);
    EXPECT_VEC_NEAR(s.worldBounds.lo, glm::vec3(0, 0, 0), kEps);
    EXPECT_VEC_NEAR(s.worldBounds.hi, glm::vec3(2, 1, 0), kEps);
}

TEST(GltfLoaderAssets, SimpleSparseAccessorSubstitutesThreePositions) {
    REQUIRE_SHARED_ASSETS();
    const Scene s = loadGltf(sharedAssets() / "SimpleSparseAccessor.gltf");
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh& m = s.meshes[0];
    EXPECT_EQ(m.triangleCount(), 12u);
    // Its README: vertices 8, 10 and 12 move from y = 1 to (1, 2), (3, 3) and (5, 4).
    // Without NORMAL the mesh is un-shared, one vertex per corner; its index list begins
    // 0, 8, 7, 0, 1, 8, 1, 9, 8, 1, 2, 9, 2, 10, 9, ...
    ASSERT_EQ(m.positions.size(), 36u);
    EXPECT_VEC_NEAR(m.positions[1], glm::vec3(1, 2, 0), kEps);   // vertex 8
    EXPECT_VEC_NEAR(m.positions[2], glm::vec3(0, 1, 0), kEps);   // vertex 7, not sparse
    EXPECT_VEC_NEAR(m.positions[7], glm::vec3(2, 1, 0), kEps);   // vertex 9, not sparse
    EXPECT_VEC_NEAR(m.positions[13], glm::vec3(3, 3, 0), kEps);  // vertex 10
    const auto has = [&](glm::vec3 p) {
        return std::any_of(m.positions.begin(), m.positions.end(),
                           [&](glm::vec3 q) { return glm::length(q - p) < kEps; });
    };
    EXPECT_TRUE(has({5, 4, 0}));
    EXPECT_FALSE(has({1, 1, 0}));
    EXPECT_FALSE(has({3, 1, 0}));
    EXPECT_FALSE(has({5, 1, 0}));
    EXPECT_VEC_NEAR(s.worldBounds.hi, glm::vec3(6, 4, 0), kEps);
}

TEST(GltfLoaderAssets, TextureCoordinateTest) {
    REQUIRE_SHARED_ASSETS();
    const Scene s = loadGltf(sharedAssets() / "TextureCoordinateTest.gltf");
    ASSERT_EQ(s.images.size(), 1u);
    EXPECT_EQ(s.images[0].width, 512);
    EXPECT_EQ(s.images[0].height, 512);
    EXPECT_EQ(s.meshes.size(), 5u);
    EXPECT_EQ(s.materials.size(), 5u);
    EXPECT_EQ(s.instances.size(), 5u);
    EXPECT_EQ(triangles(s), 10u);  // UNSIGNED_BYTE indices, one quad each
    EXPECT_TRUE(s.materials[0].doubleSided);
    EXPECT_FALSE(s.materials[0].baseColorTexture.present());
    EXPECT_TRUE(s.materials[1].baseColorTexture.present());
}

TEST(GltfLoaderAssets, OrientationTest) {
    REQUIRE_SHARED_ASSETS();
    const Scene s = loadGltf(sharedAssets() / "OrientationTest.gltf");
    EXPECT_EQ(s.meshes.size(), 13u);
    EXPECT_EQ(s.materials.size(), 7u);
    EXPECT_EQ(s.instances.size(), 13u);
    // ArrowX2 uses a matrix: a rotation about X with translation (-5, 0, 0).
    const auto it = std::find_if(s.instances.begin(), s.instances.end(),
                                 [](const Instance& i) { return i.nodeName == "ArrowX2"; });
    ASSERT_NE(it, s.instances.end());
    EXPECT_VEC_NEAR(glm::vec3(it->objectToWorld[3]), glm::vec3(-5, 0, 0), kEps);
    EXPECT_NEAR(it->objectToWorld[1][2], 0.0871557f, 1e-5f);
}

TEST(GltfLoaderAssets, TriangleWithoutIndices) {
    REQUIRE_SHARED_ASSETS();
    const Scene s = loadGltf(sharedAssets() / "TriangleWithoutIndices.gltf");
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh& m = s.meshes[0];
    EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_TRUE(m.generatedNormals);
    ASSERT_EQ(m.normals.size(), 3u);
    for (const glm::vec3& n : m.normals)
        EXPECT_VEC_NEAR(n, glm::vec3(0, 0, 1), kEps);
    EXPECT_EQ(m.material, -1);
    EXPECT_TRUE(s.materials.empty());
}

// ---- a hand-written file with external buffer and image ----

TEST(GltfLoaderExternal, ImageBufferAndMaterialFeatures) {
    const std::filesystem::path file = testData() / "quad" / "quad.gltf";
    const Scene s = loadGltf(file);

    ASSERT_EQ(s.images.size(), 1u);
    const Image& im = s.images[0];
    EXPECT_EQ(im.name, "textures/checker.png");
    ASSERT_EQ(im.width, 2);
    ASSERT_EQ(im.height, 2);
    ASSERT_EQ(im.channels, 4);
    EXPECT_EQ(im.bitsPerChannel, 8);
    const std::vector<std::uint8_t> expected = {255, 0, 0,   255, 0,   255, 0,   255,
                                                0,   0, 255, 255, 255, 255, 255, 255};
    EXPECT_EQ(im.data, expected);  // red green / blue white, row 0 at the top

    ASSERT_EQ(s.textures.size(), 1u);
    EXPECT_EQ(s.textures[0].sampler.wrapS, WrapMode::ClampToEdge);
    EXPECT_EQ(s.textures[0].sampler.wrapT, WrapMode::MirroredRepeat);
    EXPECT_TRUE(s.textures[0].sampler.nearestMag);

    ASSERT_EQ(s.materials.size(), 1u);
    const Material& m = s.materials[0];
    EXPECT_EQ(m.name, "checker");
    EXPECT_VEC_NEAR(m.baseColorFactor, glm::vec4(1, 1, 1, 0.5f), kEps);
    EXPECT_NEAR(m.metallicFactor, 0.25f, kEps);
    EXPECT_NEAR(m.roughnessFactor, 0.75f, kEps);
    EXPECT_VEC_NEAR(m.emissiveFactor, glm::vec3(1, 0.5f, 0), kEps);
    EXPECT_NEAR(m.emissiveStrength, 4.0f, kEps);
    EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
    EXPECT_NEAR(m.alphaCutoff, 0.3f, kEps);
    EXPECT_TRUE(m.doubleSided);
    EXPECT_TRUE(m.normalTexture.present());
    EXPECT_NEAR(m.normalTexture.scale, 0.5f, kEps);
    // KHR_texture_transform offset (0.5, 0), rotation pi/2, scale (2, 3):
    // u' = 3 v + 0.5, v' = -2 u.
    const glm::mat3& t = m.baseColorTexture.uvTransform;
    EXPECT_VEC_NEAR(t * glm::vec3(1, 0, 1), glm::vec3(0.5f, -2, 1), 1e-5f);
    EXPECT_VEC_NEAR(t * glm::vec3(0, 1, 1), glm::vec3(3.5f, 0, 1), 1e-5f);
    EXPECT_VEC_NEAR(m.normalTexture.uvTransform * glm::vec3(0.3f, 0.7f, 1),
                    glm::vec3(0.3f, 0.7f, 1), 0.0f);

    // No NORMAL: flat normals; the normal map asks for tangents: +u is +X, and +Y (image
    // up, decreasing v) is cross(N, T), so w = +1.
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh& mesh = s.meshes[0];
    EXPECT_TRUE(mesh.generatedNormals);
    ASSERT_EQ(mesh.tangents.size(), mesh.positions.size());
    for (const glm::vec4& tg : mesh.tangents)
        EXPECT_VEC_NEAR(tg, glm::vec4(1, 0, 0, 1), 1e-5f);

    ASSERT_EQ(s.instances.size(), 1u);
    EXPECT_EQ(s.instances[0].nodeName, "quad");
    EXPECT_VEC_NEAR(s.worldBounds.lo, glm::vec3(0, 0, -2), kEps);
    EXPECT_VEC_NEAR(s.worldBounds.hi, glm::vec3(2, 2, -2), kEps);

    ASSERT_EQ(s.cameras.size(), 1u);
    EXPECT_EQ(s.cameras[0].name, "main");
    EXPECT_NEAR(s.cameras[0].yfov, 0.6f, kEps);
    EXPECT_NEAR(s.cameras[0].aspectRatio, 1.5f, kEps);
    EXPECT_VEC_NEAR(glm::vec3(s.cameras[0].cameraToWorld[3]), glm::vec3(0.5f, 0.5f, 1), kEps);

    ASSERT_EQ(s.lights.size(), 1u);
    const Light& l = s.lights[0];
    EXPECT_EQ(l.type, Light::Type::Spot);
    EXPECT_EQ(l.name, "spot");
    EXPECT_VEC_NEAR(l.position, glm::vec3(0, 4, 0), kEps);
    EXPECT_VEC_NEAR(l.direction, glm::vec3(0, -1, 0), 1e-5f);
    EXPECT_VEC_NEAR(l.color, glm::vec3(1, 0.5f, 0.25f), kEps);
    EXPECT_NEAR(l.intensity, 20.0f, kEps);
    EXPECT_NEAR(l.range, 10.0f, kEps);
    EXPECT_NEAR(l.innerConeAngle, 0.2f, kEps);
    EXPECT_NEAR(l.outerConeAngle, 0.5f, kEps);

    // The one unsupported extension it uses: one warning, naming the file and it.
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find(file.string()), std::string::npos);
    EXPECT_NE(s.warnings[0].find("KHR_materials_diffuse_transmission"), std::string::npos);
}

// ---- containers ----

TEST(GltfLoaderFormats, ExternalEmbeddedAndBinaryGiveTheSameMesh) {
    const auto dir = test::freshTestDir();
    const GltfBuilder b = GltfBuilder::triangle();
    for (const auto& file :
         {b.writeGltf(dir, "external"), b.writeEmbedded(dir, "embedded"), b.writeGlb(dir, "bin")}) {
        SCOPED_TRACE(file.string());
        const Scene s = loadGltf(file);
        ASSERT_EQ(s.meshes.size(), 1u);
        EXPECT_EQ(s.meshes[0].indices, (std::vector<std::uint32_t>{0, 1, 2}));
        ASSERT_EQ(s.meshes[0].positions.size(), 3u);
        EXPECT_VEC_NEAR(s.meshes[0].positions[1], glm::vec3(1, 0, 0), 0.0f);
        EXPECT_FALSE(s.meshes[0].generatedNormals);
        EXPECT_EQ(s.source, file);
        EXPECT_TRUE(s.warnings.empty());
    }
}

TEST(GltfLoaderFormats, GlbImageFromBufferView) {
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    std::ifstream png(testData() / "quad" / "textures" / "checker.png", std::ios::binary);
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(png)),
                                           std::istreambuf_iterator<char>());
    ASSERT_FALSE(bytes.empty());
    const int view = b.addView(bytes);
    b.doc["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}, {"name", "checker"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const Scene s = loadGltf(b.writeGlb(dir, "image"));
    ASSERT_EQ(s.images.size(), 1u);
    EXPECT_EQ(s.images[0].name, "checker");
    EXPECT_EQ(s.images[0].width, 2);
    EXPECT_EQ(s.images[0].data[4], 0);  // pixel (1, 0) is green
    EXPECT_EQ(s.images[0].data[5], 255);
    // The material samples TEXCOORD_0, which the triangle lacks: one warning.
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("TEXCOORD_0"), std::string::npos);
}

TEST(GltfLoaderFormats, PercentEncodedUriResolvesBesideTheFile) {
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    b.writeGltf(dir, "my tri");  // writes "my tri.bin"
    nlohmann::json d = b.doc;
    d["buffers"] = {{{"uri", "my%20tri.bin"}, {"byteLength", b.bin.size()}}};
    test::writeText(dir / "encoded.gltf", d.dump());
    const Scene s = loadGltf(dir / "encoded.gltf");
    EXPECT_EQ(s.meshes.size(), 1u);
}

// ---- accessor forms ----

TEST(GltfLoaderAccessors, InterleavedStrideNormalizedAndSparse) {
    const auto dir = test::freshTestDir();
    GltfBuilder b;
    // POSITION and NORMAL interleaved in one view of stride 24.
    const std::vector<float> interleaved = {0, 0, 0, 0, 0, 2, 1, 0, 0, 0, 0, 3, 0, 1, 0, 0, 0, 4};
    const int view = b.addView(interleaved, 24);
    const int pos = b.addAccessor(view, 5126, 3, "VEC3");
    const int nrm = b.addAccessor(view, 5126, 3, "VEC3", 12);
    // TEXCOORD_0 normalized UNSIGNED_BYTE (VEC2 padded to 4 bytes per element).
    const std::vector<std::uint8_t> uv = {0, 255, 0, 0, 255, 128, 0, 0, 51, 0, 0, 0};
    const int uvAcc = b.addAccessor(b.addView(uv, 4), 5121, 3, "VEC2", 0, true);
    // TEXCOORD_1: no bufferView (zeros) with a sparse value at element 2.
    const std::vector<std::uint8_t> sparseIdx = {2};
    const std::vector<float> sparseVal = {0.25f, 0.75f};
    const int uv1 = b.addAccessor(-1, 5126, 3, "VEC2");
    b.doc["accessors"][uv1]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", b.addView(sparseIdx)}, {"componentType", 5121}}},
        {"values", {{"bufferView", b.addView(sparseVal)}}}};
    // COLOR_0 normalized UNSIGNED_SHORT VEC4.
    const std::vector<std::uint16_t> col = {65535, 0, 0, 65535, 0, 65535, 0, 32768, 0, 0, 65535, 0};
    const int colAcc = b.addAccessor(b.addView(col), 5123, 3, "VEC4", 0, true);
    const std::vector<std::uint32_t> idx = {0, 1, 2};
    const int idxAcc = b.addAccessor(b.addView(idx), 5125, 3, "SCALAR");
    b.addMesh({{"attributes",
                {{"POSITION", pos},
                 {"NORMAL", nrm},
                 {"TEXCOORD_0", uvAcc},
                 {"TEXCOORD_1", uv1},
                 {"COLOR_0", colAcc}}},
               {"indices", idxAcc}});
    b.addNode({{"mesh", 0}});

    const Scene s = loadGltf(b.writeGltf(dir, "forms"));
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh& m = s.meshes[0];
    EXPECT_VEC_NEAR(m.positions[1], glm::vec3(1, 0, 0), 0.0f);
    EXPECT_VEC_NEAR(m.positions[2], glm::vec3(0, 1, 0), 0.0f);
    // NORMAL of lengths 2, 3 and 4: normalised.
    for (const glm::vec3& n : m.normals)
        EXPECT_VEC_NEAR(n, glm::vec3(0, 0, 1), kEps);
    EXPECT_VEC_NEAR(m.texcoords[0][0], glm::vec2(0, 1), kEps);
    EXPECT_VEC_NEAR(m.texcoords[0][1], glm::vec2(1, 128.0f / 255.0f), kEps);
    EXPECT_VEC_NEAR(m.texcoords[0][2], glm::vec2(0.2f, 0), kEps);
    EXPECT_VEC_NEAR(m.texcoords[1][0], glm::vec2(0, 0), 0.0f);
    EXPECT_VEC_NEAR(m.texcoords[1][2], glm::vec2(0.25f, 0.75f), 0.0f);
    EXPECT_VEC_NEAR(m.colors[0], glm::vec4(1, 0, 0, 1), kEps);
    EXPECT_VEC_NEAR(m.colors[1], glm::vec4(0, 1, 0, 32768.0f / 65535.0f), kEps);
    EXPECT_VEC_NEAR(m.colors[2], glm::vec4(0, 0, 1, 0), kEps);
    // No nodes list a scene: the root node is used.
    EXPECT_EQ(s.instances.size(), 1u);
}

TEST(GltfLoaderAccessors, SparseOverBufferView) {
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    const std::vector<std::uint16_t> idx = {0, 2};
    const std::vector<float> val = {5, 5, 5, 7, 7, 7};
    b.doc["accessors"][0]["sparse"] = {
        {"count", 2},
        {"indices", {{"bufferView", b.addView(idx)}, {"componentType", 5123}}},
        {"values", {{"bufferView", b.addView(val)}}}};
    const Scene s = loadGltf(b.writeGltf(dir, "sparse"));
    EXPECT_VEC_NEAR(s.meshes[0].positions[0], glm::vec3(5), 0.0f);
    EXPECT_VEC_NEAR(s.meshes[0].positions[1], glm::vec3(1, 0, 0), 0.0f);
    EXPECT_VEC_NEAR(s.meshes[0].positions[2], glm::vec3(7), 0.0f);
}

TEST(GltfLoaderAccessors, StripsAndFansBecomeTriangleLists) {
    const auto dir = test::freshTestDir();
    GltfBuilder b;
    const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3", 3);
    const int nrm = b.addFloats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
    const nlohmann::json attrs = {{"POSITION", pos}, {"NORMAL", nrm}};
    b.addMesh({{"attributes", attrs}, {"mode", 5}});  // strip
    b.addMesh({{"attributes", attrs}, {"mode", 6}});  // fan
    b.addMesh({{"attributes", attrs}, {"mode", 0}});  // points: skipped
    b.addMesh({{"attributes", attrs}, {"mode", 1}});  // lines: skipped
    for (int i = 0; i < 4; ++i)
        b.addNode({{"mesh", i}});
    const Scene s = loadGltf(b.writeGltf(dir, "modes"));
    ASSERT_EQ(s.meshes.size(), 2u);
    // Strip: p_i = {v_i, v_(i+1+i%2), v_(i+2-i%2)}; fan: {v_(i+1), v_(i+2), v_0}.
    EXPECT_EQ(s.meshes[0].indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2}));
    EXPECT_EQ(s.meshes[1].indices, (std::vector<std::uint32_t>{1, 2, 0, 2, 3, 0}));
    EXPECT_EQ(s.instances.size(), 2u);
    ASSERT_EQ(s.warnings.size(), 1u);  // one warning for both skipped primitives
    EXPECT_NE(s.warnings[0].find("2 point/line primitives skipped"), std::string::npos);
}

TEST(GltfLoaderAccessors, ZeroLengthNormalIsReplacedByTheAreaWeightedOne) {
    const auto dir = test::freshTestDir();
    GltfBuilder b;
    const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int nrm = b.addFloats({0, 0, 1, 0, 0, 0, 0, 0, 1}, "VEC3", 3);
    b.addMesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}});
    b.addNode({{"mesh", 0}});
    const Scene s = loadGltf(b.writeGltf(dir, "zero"));
    EXPECT_FALSE(s.meshes[0].generatedNormals);
    EXPECT_VEC_NEAR(s.meshes[0].normals[1], glm::vec3(0, 0, 1), kEps);
}

// ---- node hierarchy, scenes, cameras and lights ----

TEST(GltfLoaderNodes, TransformsComposeParentFirst) {
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["nodes"] = nlohmann::json::array();
    // Parent: translate (1, 0, 0) and rotate 90 degrees about +Z; child: scale 2.
    const float h = std::sqrt(0.5f);
    b.addNode({{"translation", {1, 0, 0}}, {"rotation", {0, 0, h, h}}, {"children", {1}}});
    b.addNode({{"mesh", 0}, {"scale", {2, 2, 2}}});
    b.doc["scenes"] = {{{"nodes", {0}}}};
    const Scene s = loadGltf(b.writeGltf(dir, "trs"));
    ASSERT_EQ(s.instances.size(), 1u);
    // (1, 0, 0) -> scale (2, 0, 0) -> rotate (0, 2, 0) -> translate (1, 2, 0).
    EXPECT_VEC_NEAR(transformPoint(s.instances[0].objectToWorld, {1, 0, 0}), glm::vec3(1, 2, 0),
                    1e-5f);
    EXPECT_VEC_NEAR(s.worldBounds.lo, glm::vec3(-1, 0, 0), 1e-5f);
    EXPECT_VEC_NEAR(s.worldBounds.hi, glm::vec3(1, 2, 0), 1e-5f);
}

TEST(GltfLoaderNodes, DefaultSceneIsChosenAndHiddenNodesAreDropped) {
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    b.addNode({{"mesh", 0}, {"translation", {5, 0, 0}}});
    b.addNode({{"mesh", 0}, {"scale", {0, 0, 0}}});
    b.doc["scenes"] = {{{"nodes", {0}}}, {{"nodes", {1, 2}}}};
    b.doc["scene"] = 1;
    const Scene s = loadGltf(b.writeGltf(dir, "scenes"));
    ASSERT_EQ(s.instances.size(), 1u);  // node 2 has zero scale
    EXPECT_VEC_NEAR(glm::vec3(s.instances[0].objectToWorld[3]), glm::vec3(5, 0, 0), 0.0f);

    b.doc.erase("scene");
    b.doc.erase("scenes");
    const Scene all = loadGltf(b.writeGltf(dir, "noscenes"));
    EXPECT_EQ(all.instances.size(), 2u);  // every root node
}

TEST(GltfLoaderNodes, CamerasFollowTheirIndexAndLightsTheirNodes) {
    const auto dir = test::freshTestDir();
    GltfBuilder b = GltfBuilder::triangle();
    b.doc["cameras"] = {{{"type", "orthographic"},
                         {"orthographic", {{"xmag", 2}, {"ymag", 1}, {"znear", 0}, {"zfar", 10}}}},
                        {{"type", "perspective"},
                         {"name", "persp"},
                         {"perspective", {{"yfov", 1}, {"znear", 0.1}}}}};
    b.addNode({{"camera", 1}, {"name", "second"}});
    b.addNode({{"camera", 0}, {"name", "first"}, {"scale", {3, 3, 3}}, {"translation", {0, 0, 4}}});
    b.doc["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "directional"}, {"intensity", 3}}, {{"type", "point"}, {"color", {1, 0, 0}}}};
    const float h = std::sqrt(0.5f);
    b.addNode({{"rotation", {0, h, 0, h}},  // -Z turns to -X
               {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    b.addNode(
        {{"translation", {1, 2, 3}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    b.doc["scenes"] = {{{"nodes", {0, 1, 2, 3, 4}}}};
    b.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    const Scene s = loadGltf(b.writeGltf(dir, "camlights"));
    ASSERT_EQ(s.cameras.size(), 2u);
    EXPECT_EQ(s.cameras[0].type, Camera::Type::Orthographic);
    EXPECT_EQ(s.cameras[0].name, "first");  // unnamed camera: its node's name
    EXPECT_NEAR(s.cameras[0].xmag, 2.0f, kEps);
    // Scale is removed from cameraToWorld; the translation stays.
    EXPECT_NEAR(glm::length(glm::vec3(s.cameras[0].cameraToWorld[0])), 1.0f, kEps);
    EXPECT_VEC_NEAR(glm::vec3(s.cameras[0].cameraToWorld[3]), glm::vec3(0, 0, 4), kEps);
    EXPECT_EQ(s.cameras[1].name, "persp");
    EXPECT_NEAR(s.cameras[1].aspectRatio, 0.0f, 0.0f);
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].type, Light::Type::Directional);
    EXPECT_NEAR(s.lights[0].intensity, 3.0f, kEps);
    EXPECT_VEC_NEAR(s.lights[0].direction, glm::vec3(-1, 0, 0), 1e-5f);
    EXPECT_EQ(s.lights[1].type, Light::Type::Point);
    EXPECT_VEC_NEAR(s.lights[1].position, glm::vec3(1, 2, 3), kEps);
    EXPECT_VEC_NEAR(s.lights[1].color, glm::vec3(1, 0, 0), kEps);
    EXPECT_TRUE(s.warnings.empty());
}

// ---- generated vertex data ----

TEST(GltfLoaderMeshGeneration, AreaWeightedNormalsWeighByArea) {
    // Two triangles share vertex 0: one in the XY plane with area 2, one in the XZ plane
    // with area 0.5 (facing -Y).
    const std::vector<glm::vec3> p = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 1}, {1, 0, 0}};
    const std::vector<std::uint32_t> idx = {0, 1, 2, 0, 3, 4};
    const auto n = areaWeightedNormals(p, idx);
    const glm::vec3 expected = glm::normalize(glm::vec3(0, 0, 4) + glm::vec3(0, 1, 0));
    EXPECT_VEC_NEAR(n[0], expected, 1e-6f);
    EXPECT_VEC_NEAR(n[1], glm::vec3(0, 0, 1), 1e-6f);
    EXPECT_VEC_NEAR(n[3], glm::vec3(0, 1, 0), 1e-6f);
}

TEST(GltfLoaderMeshGeneration, FlatNormalsUnshareVertices) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.texcoords[0] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    m.indices = {0, 1, 2, 0, 3, 1};  // second triangle in the XZ plane, facing +Y
    generateFlatNormals(m);
    ASSERT_EQ(m.positions.size(), 6u);
    EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
    EXPECT_VEC_NEAR(m.positions[4], glm::vec3(0, 0, 1), 0.0f);
    EXPECT_VEC_NEAR(m.texcoords[0][4], glm::vec2(1, 1), 0.0f);
    for (int i = 0; i < 3; ++i)
        EXPECT_VEC_NEAR(m.normals[i], glm::vec3(0, 0, 1), 1e-6f);
    for (int i = 3; i < 6; ++i)
        EXPECT_VEC_NEAR(m.normals[i], glm::vec3(0, 1, 0), 1e-6f);
    EXPECT_TRUE(m.generatedNormals);
}

TEST(GltfLoaderMeshGeneration, TangentsFollowUAndHandedness) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    m.indices = {0, 1, 2};
    // glTF uv: v grows downward in the image, so image-up is -v.
    m.texcoords[0] = {{0, 1}, {1, 1}, {0, 0}};
    ASSERT_TRUE(generateTangents(m, 0));
    for (const glm::vec4& t : m.tangents)
        EXPECT_VEC_NEAR(t, glm::vec4(1, 0, 0, 1), 1e-6f);
    // Mirror u: the tangent flips, and so does w.
    m.texcoords[1] = {{1, 1}, {0, 1}, {1, 0}};
    ASSERT_TRUE(generateTangents(m, 1));
    for (const glm::vec4& t : m.tangents)
        EXPECT_VEC_NEAR(t, glm::vec4(-1, 0, 0, -1), 1e-6f);
    // Flip v instead: the tangent stays, w flips.
    m.texcoords[1] = {{0, 0}, {1, 0}, {0, 1}};
    ASSERT_TRUE(generateTangents(m, 1));
    for (const glm::vec4& t : m.tangents)
        EXPECT_VEC_NEAR(t, glm::vec4(1, 0, 0, -1), 1e-6f);
    // Degenerate uvs: some unit tangent orthogonal to the normal.
    m.texcoords[1] = {{0.5f, 0.5f}, {0.5f, 0.5f}, {0.5f, 0.5f}};
    ASSERT_TRUE(generateTangents(m, 1));
    for (const glm::vec4& t : m.tangents) {
        EXPECT_NEAR(glm::length(glm::vec3(t)), 1.0f, 1e-6f);
        EXPECT_NEAR(glm::dot(glm::vec3(t), glm::vec3(0, 0, 1)), 0.0f, 1e-6f);
    }
    Mesh noUv = m;
    noUv.texcoords[1].clear();
    EXPECT_FALSE(generateTangents(noUv, 1));
}

TEST(GltfLoaderMeshGeneration, TangentIsOrthogonalToASlantedNormal) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const glm::vec3 n = glm::normalize(glm::vec3(1, 0, 1));
    m.normals = {n, n, n};
    m.indices = {0, 1, 2};
    m.texcoords[0] = {{0, 1}, {1, 1}, {0, 0}};
    ASSERT_TRUE(generateTangents(m, 0));
    EXPECT_VEC_NEAR(glm::vec3(m.tangents[0]), glm::normalize(glm::vec3(1, 0, -1)), 1e-6f);
    EXPECT_EQ(m.tangents[0].w, 1.0f);
}

TEST(GltfLoaderMeshGeneration, TextureTransformMatchesTheExtensionsDefinition) {
    // KHR_texture_transform: T * R * S with R = [cos sin; -sin cos], applied to (u, v, 1).
    const glm::vec2 offset(0.1f, -0.3f), scale(1.5f, 0.5f);
    const float r = 0.7f;
    const glm::mat3 m = textureTransformMatrix(offset, r, scale);
    const glm::vec2 uv(0.4f, 0.8f);
    const glm::vec2 s = uv * scale;
    const glm::vec2 rotated(std::cos(r) * s.x + std::sin(r) * s.y,
                            -std::sin(r) * s.x + std::cos(r) * s.y);
    EXPECT_VEC_NEAR(glm::vec2(m * glm::vec3(uv, 1)), rotated + offset, 1e-6f);
}

}  // namespace
}  // namespace gabortrace
