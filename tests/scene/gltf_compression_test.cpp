// KHR_draco_mesh_compression and EXT_meshopt_compression: a grid mesh is compressed here with
// the Draco and meshoptimizer encoders, and the loaded meshes must equal the same file's plain
// counterpart; corrupt and truncated compressed data must give one line naming the file and
// the extension's JSON path, never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>

#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>

#include "expect_scene_error.h"
#include "gltf_test_builder.h"
#include "scene/gltf_loader.h"

namespace gabortrace {
namespace {

using test::GltfBuilder;

// An n x n vertex grid, slightly bumped, with normals and uvs: three floats, three floats,
// two floats per vertex, and 2 (n-1)^2 triangles.
struct Grid {
    std::vector<float> positions, normals, uvs;
    std::vector<std::uint16_t> indices;
    std::size_t vertices = 0;
};

Grid makeGrid(int n) {
    Grid g;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const float x = static_cast<float>(i) / (n - 1), y = static_cast<float>(j) / (n - 1);
            g.positions.insert(g.positions.end(), {x, y, 0.1f * x * y});
            g.normals.insert(g.normals.end(), {0.0f, 0.0f, 1.0f});
            g.uvs.insert(g.uvs.end(), {x, 1.0f - y});
        }
    for (int j = 0; j + 1 < n; ++j)
        for (int i = 0; i + 1 < n; ++i) {
            const auto v = static_cast<std::uint16_t>(j * n + i);
            const auto w = static_cast<std::uint16_t>(v + n);
            g.indices.insert(g.indices.end(), {v, static_cast<std::uint16_t>(v + 1),
                                               static_cast<std::uint16_t>(w + 1), v,
                                               static_cast<std::uint16_t>(w + 1), w});
        }
    g.vertices = static_cast<std::size_t>(n * n);
    return g;
}

// Adds the grid as a plain mesh; returns the accessors (POSITION, NORMAL, TEXCOORD_0, indices).
std::array<int, 4> addPlain(GltfBuilder& b, const Grid& g) {
    const int pos = b.addFloats(g.positions, "VEC3", 3);
    b.doc["accessors"][static_cast<std::size_t>(pos)]["min"] = {0, 0, 0};
    b.doc["accessors"][static_cast<std::size_t>(pos)]["max"] = {1, 1, 0.1};
    return {pos, b.addFloats(g.normals, "VEC3", 3), b.addFloats(g.uvs, "VEC2", 2),
            b.addIndices(g.indices)};
}

// A triangle as its three corners (position, normal, uv), started at its smallest corner so
// that the same triangle compares equal however a codec ordered its vertices.
using Corner = std::array<float, 8>;
using Triangle = std::array<Corner, 3>;

std::vector<Triangle> triangles(const Mesh& m) {
    std::vector<Triangle> out;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        Triangle tri;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = m.indices[3 * t + static_cast<std::size_t>(k)];
            const glm::vec3 p = m.positions[v], n = m.normals[v];
            const glm::vec2 uv = m.texcoords[0][v];
            tri[static_cast<std::size_t>(k)] = {p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y};
        }
        std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
        out.push_back(tri);
    }
    std::sort(out.begin(), out.end());
    return out;
}

// ---- Draco ----

std::vector<unsigned char> dracoEncode(const Grid& g, int method, std::array<int, 3>& ids) {
    draco::Mesh mesh;
    mesh.set_num_points(static_cast<std::uint32_t>(g.vertices));
    const auto add = [&](draco::GeometryAttribute::Type type, int components,
                         const std::vector<float>& values) {
        draco::GeometryAttribute att;
        att.Init(type, nullptr, static_cast<std::uint8_t>(components), draco::DT_FLOAT32, false,
                 static_cast<std::int64_t>(sizeof(float)) * components, 0);
        const int id = mesh.AddAttribute(att, true, static_cast<std::uint32_t>(g.vertices));
        for (std::size_t v = 0; v < g.vertices; ++v)
            mesh.attribute(id)->SetAttributeValue(
                draco::AttributeValueIndex(static_cast<std::uint32_t>(v)),
                &values[v * static_cast<std::size_t>(components)]);
        return static_cast<int>(mesh.attribute(id)->unique_id());
    };
    ids = {add(draco::GeometryAttribute::POSITION, 3, g.positions),
           add(draco::GeometryAttribute::NORMAL, 3, g.normals),
           add(draco::GeometryAttribute::TEX_COORD, 2, g.uvs)};
    for (std::size_t t = 0; t < g.indices.size(); t += 3)
        mesh.AddFace({draco::PointIndex(g.indices[t]), draco::PointIndex(g.indices[t + 1]),
                      draco::PointIndex(g.indices[t + 2])});
    draco::Encoder encoder;
    encoder.SetEncodingMethod(method);
    draco::EncoderBuffer buffer;
    const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
    EXPECT_TRUE(status.ok()) << status.error_msg_string();
    return {buffer.data(), buffer.data() + buffer.size()};
}

// A file with the grid twice: mesh 0 plain, mesh 1 Draco-compressed (accessors without
// bufferViews, as the extension has them).
GltfBuilder dracoFile(const Grid& g, const std::vector<unsigned char>& draco,
                      const std::array<int, 3>& ids) {
    GltfBuilder b;
    b.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    b.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    const auto plain = addPlain(b, g);
    b.addMesh(
        {{"attributes", {{"POSITION", plain[0]}, {"NORMAL", plain[1]}, {"TEXCOORD_0", plain[2]}}},
         {"indices", plain[3]}});
    const int view = b.addView(draco.data(), draco.size());
    const int pos = b.addAccessor(-1, 5126, g.vertices, "VEC3");
    b.doc["accessors"][static_cast<std::size_t>(pos)]["min"] = {0, 0, 0};
    b.doc["accessors"][static_cast<std::size_t>(pos)]["max"] = {1, 1, 0.1};
    const int nrm = b.addAccessor(-1, 5126, g.vertices, "VEC3");
    const int uv = b.addAccessor(-1, 5126, g.vertices, "VEC2");
    const int idx = b.addAccessor(-1, 5123, g.indices.size(), "SCALAR");
    b.addMesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}},
               {"indices", idx},
               {"extensions",
                {{"KHR_draco_mesh_compression",
                  {{"bufferView", view},
                   {"attributes",
                    {{"POSITION", ids[0]}, {"NORMAL", ids[1]}, {"TEXCOORD_0", ids[2]}}}}}}}});
    b.addNode({{"mesh", 0}});
    b.addNode({{"mesh", 1}});
    return b;
}

TEST(GltfDraco, DecodedMeshEqualsThePlainOneForBothEncodings) {
    const Grid g = makeGrid(9);
    for (const int method : {draco::MESH_SEQUENTIAL_ENCODING, draco::MESH_EDGEBREAKER_ENCODING}) {
        SCOPED_TRACE(method);
        std::array<int, 3> ids{};
        const auto bytes = dracoEncode(g, method, ids);
        const auto dir = test::freshTestDir();
        for (const bool glb : {false, true}) {
            const GltfBuilder b = dracoFile(g, bytes, ids);
            const auto file = glb ? b.writeGlb(dir, "draco") : b.writeGltf(dir, "draco");
            const Scene s = loadGltf(file);
            EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
            ASSERT_EQ(s.meshes.size(), 2u);
            EXPECT_EQ(s.meshes[1].triangleCount(), s.meshes[0].triangleCount());
            EXPECT_EQ(s.meshes[1].positions.size(), g.vertices);
            EXPECT_EQ(triangles(s.meshes[1]), triangles(s.meshes[0]));
            if (method == draco::MESH_SEQUENTIAL_ENCODING) {
                EXPECT_EQ(s.meshes[1].positions, s.meshes[0].positions);
                EXPECT_EQ(s.meshes[1].indices, s.meshes[0].indices);
            }
        }
    }
}

TEST(GltfDraco, CountsThatDisagreeWithTheDecodedMeshAreRefused) {
    const Grid g = makeGrid(4);
    std::array<int, 3> ids{};
    const auto bytes = dracoEncode(g, draco::MESH_EDGEBREAKER_ENCODING, ids);
    GltfBuilder b = dracoFile(g, bytes, ids);
    b.doc["accessors"][5]["count"] = g.vertices + 1;  // mesh 1's NORMAL
    const auto dir = test::freshTestDir();
    test::expectLoadError(b.writeGltf(dir, "count"),
                          {"meshes[1].primitives[0].extensions.KHR_draco_mesh_compression"
                           ".attributes.NORMAL",
                           "accessors[5].count 17 differs from the 16 points"});
}

TEST(GltfDraco, CorruptAndTruncatedDataGiveOneLineNamingTheExtension) {
    const Grid g = makeGrid(6);
    std::array<int, 3> ids{};
    const auto bytes = dracoEncode(g, draco::MESH_EDGEBREAKER_ENCODING, ids);
    const auto dir = test::freshTestDir();
    const std::string field = "meshes[1].primitives[0].extensions.KHR_draco_mesh_compression";
    {
        std::vector<unsigned char> garbage(bytes.size(), 0x5A);
        test::expectLoadError(dracoFile(g, garbage, ids).writeGltf(dir, "garbage"),
                              {field, "corrupt Draco data in bufferViews[4]"});
    }
    // Every truncation and a few hundred byte flips: each loads or fails with one line; none
    // may crash (ASan runs this too).
    std::mt19937 rng(7);
    int refused = 0, loaded = 0;
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<unsigned char> bad = bytes;
        if (trial < 100) {
            bad.resize(bytes.size() * static_cast<std::size_t>(trial) / 100 + 1);
        } else {
            for (int k = 0; k < 1 + trial % 4; ++k)
                bad[rng() % bad.size()] ^= static_cast<unsigned char>(1u << (rng() % 8));
        }
        const auto file = dracoFile(g, bad, ids).writeGltf(dir, "bad");
        try {
            loadGltf(file);
            ++loaded;
        } catch (const SceneError& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
            EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
            ++refused;
        }
    }
    EXPECT_EQ(refused + loaded, 300);
    EXPECT_GE(refused, 100);  // at least every truncation
}

// ---- meshoptimizer ----

struct MeshoptFile {
    GltfBuilder builder;
    nlohmann::json fallback;  // buffers[1]: decoded data only
};

// mesh 0 plain; mesh 1 reads views of the fallback buffer 1 that EXT_meshopt_compression
// fills from compressed bytes in buffer 0.
MeshoptFile meshoptFile(const Grid& g, bool corrupt = false) {
    MeshoptFile f;
    GltfBuilder& b = f.builder;
    b.doc["extensionsUsed"] = {"EXT_meshopt_compression"};
    b.doc["extensionsRequired"] = {"EXT_meshopt_compression"};
    const auto plain = addPlain(b, g);
    b.addMesh(
        {{"attributes", {{"POSITION", plain[0]}, {"NORMAL", plain[1]}, {"TEXCOORD_0", plain[2]}}},
         {"indices", plain[3]}});

    // Interleaved position + normal + uv (32 bytes) and the indices as UNSIGNED_SHORT.
    std::vector<float> vertices;
    for (std::size_t v = 0; v < g.vertices; ++v) {
        vertices.insert(vertices.end(), &g.positions[3 * v], &g.positions[3 * v] + 3);
        vertices.insert(vertices.end(), &g.normals[3 * v], &g.normals[3 * v] + 3);
        vertices.insert(vertices.end(), &g.uvs[2 * v], &g.uvs[2 * v] + 2);
    }
    std::vector<unsigned char> vb(meshopt_encodeVertexBufferBound(g.vertices, 32));
    vb.resize(meshopt_encodeVertexBuffer(vb.data(), vb.size(), vertices.data(), g.vertices, 32));
    std::vector<unsigned char> ib(meshopt_encodeIndexBufferBound(g.indices.size(), g.vertices));
    ib.resize(meshopt_encodeIndexBuffer(ib.data(), ib.size(), g.indices.data(), g.indices.size()));
    if (corrupt) std::fill(vb.begin() + 1, vb.end(), 0xFF);

    while (b.bin.size() % 4)
        b.bin.push_back(0);
    const std::size_t vbOffset = b.bin.size();
    b.bin.insert(b.bin.end(), vb.begin(), vb.end());
    while (b.bin.size() % 4)
        b.bin.push_back(0);
    const std::size_t ibOffset = b.bin.size();
    b.bin.insert(b.bin.end(), ib.begin(), ib.end());

    const std::size_t vertexBytes = g.vertices * 32, indexBytes = g.indices.size() * 2;
    const std::size_t indexOffset = (vertexBytes + 3) / 4 * 4;
    f.fallback = {{"byteLength", indexOffset + indexBytes},
                  {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}};
    b.doc["bufferViews"].push_back({{"buffer", 1},
                                    {"byteOffset", 0},
                                    {"byteLength", vertexBytes},
                                    {"byteStride", 32},
                                    {"target", 34962},
                                    {"extensions",
                                     {{"EXT_meshopt_compression",
                                       {{"buffer", 0},
                                        {"byteOffset", vbOffset},
                                        {"byteLength", vb.size()},
                                        {"byteStride", 32},
                                        {"count", g.vertices},
                                        {"mode", "ATTRIBUTES"}}}}}});
    const int vview = static_cast<int>(b.doc["bufferViews"].size() - 1);
    b.doc["bufferViews"].push_back({{"buffer", 1},
                                    {"byteOffset", indexOffset},
                                    {"byteLength", indexBytes},
                                    {"target", 34963},
                                    {"extensions",
                                     {{"EXT_meshopt_compression",
                                       {{"buffer", 0},
                                        {"byteOffset", ibOffset},
                                        {"byteLength", ib.size()},
                                        {"byteStride", 2},
                                        {"count", g.indices.size()},
                                        {"mode", "TRIANGLES"}}}}}});
    const int iview = static_cast<int>(b.doc["bufferViews"].size() - 1);
    const int pos = b.addAccessor(vview, 5126, g.vertices, "VEC3");
    b.doc["accessors"][static_cast<std::size_t>(pos)]["min"] = {0, 0, 0};
    b.doc["accessors"][static_cast<std::size_t>(pos)]["max"] = {1, 1, 0.1};
    const int nrm = b.addAccessor(vview, 5126, g.vertices, "VEC3", 12);
    const int uv = b.addAccessor(vview, 5126, g.vertices, "VEC2", 24);
    const int idx = b.addAccessor(iview, 5123, g.indices.size(), "SCALAR");
    b.addMesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}},
               {"indices", idx}});
    b.addNode({{"mesh", 0}});
    b.addNode({{"mesh", 1}});
    return f;
}

// Writes the builder's file with the fallback as buffers[1] (.gltf: buffer 0 in a .bin).
std::filesystem::path writeMeshopt(const MeshoptFile& f, const std::filesystem::path& dir,
                                   const std::string& name, bool glb) {
    GltfBuilder b = f.builder;
    if (!glb) {
        const std::string bin = name + ".bin";
        test::writeBytes(dir / bin, b.bin.data(), b.bin.size());
        nlohmann::json d = b.doc;
        d["buffers"] = {{{"uri", bin}, {"byteLength", b.bin.size()}}, f.fallback};
        test::writeText(dir / (name + ".gltf"), d.dump(1));
        return dir / (name + ".gltf");
    }
    // buffers[0] is the BIN chunk; the fallback follows it.
    nlohmann::json d = b.doc;
    d["buffers"] = {{{"byteLength", b.bin.size()}}, f.fallback};
    const std::vector<unsigned char> out = test::glbContainer(d, b.bin);
    test::writeBytes(dir / (name + ".glb"), out.data(), out.size());
    return dir / (name + ".glb");
}

TEST(GltfMeshopt, DecodedMeshEqualsThePlainOne) {
    const Grid g = makeGrid(9);
    const auto dir = test::freshTestDir();
    for (const bool glb : {false, true}) {
        SCOPED_TRACE(glb ? "glb" : "gltf");
        const Scene s = loadGltf(writeMeshopt(meshoptFile(g), dir, "meshopt", glb));
        EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
        ASSERT_EQ(s.meshes.size(), 2u);
        EXPECT_EQ(s.meshes[1].positions, s.meshes[0].positions);
        EXPECT_EQ(s.meshes[1].normals, s.meshes[0].normals);
        EXPECT_EQ(s.meshes[1].texcoords[0], s.meshes[0].texcoords[0]);
        // The index codec may start a triangle at another corner (keeping its winding).
        EXPECT_EQ(triangles(s.meshes[1]), triangles(s.meshes[0]));
    }
}

TEST(GltfMeshopt, CorruptDataAndBadParametersAreRefused) {
    const Grid g = makeGrid(5);
    const auto dir = test::freshTestDir();
    test::expectLoadError(writeMeshopt(meshoptFile(g, true), dir, "corrupt", false),
                          {"bufferViews[4].extensions.EXT_meshopt_compression",
                           "corrupt ATTRIBUTES data in buffers[0]"});
    MeshoptFile f = meshoptFile(g);
    f.builder.doc["bufferViews"][4]["extensions"]["EXT_meshopt_compression"]["byteStride"] = 6;
    test::expectLoadError(writeMeshopt(f, dir, "stride", false),
                          {"bufferViews[4].extensions.EXT_meshopt_compression.byteStride",
                           "6 is not a multiple of 4"});
    f = meshoptFile(g);
    f.builder.doc["bufferViews"][4]["extensions"]["EXT_meshopt_compression"]["count"] = 1000;
    test::expectLoadError(writeMeshopt(f, dir, "count", false),
                          {"bufferViews[4].extensions.EXT_meshopt_compression",
                           "count 1000 * byteStride 32 exceeds bufferViews[4].byteLength 800"});
    f = meshoptFile(g);
    f.fallback["byteLength"] = std::uint64_t{1} << 40;
    test::expectLoadError(writeMeshopt(f, dir, "huge", false),
                          {"buffers[1].byteLength", "exceed the loader's limit"});
}

TEST(GltfMeshopt, TruncatedAndBitFlippedDataNeverCrash) {
    const Grid g = makeGrid(7);
    const auto dir = test::freshTestDir();
    std::mt19937 rng(11);
    int refused = 0;
    for (int trial = 0; trial < 120; ++trial) {
        MeshoptFile f = meshoptFile(g);
        auto& ext =
            f.builder
                .doc["bufferViews"][trial % 2 ? 5 : 4]["extensions"]["EXT_meshopt_compression"];
        const std::size_t offset = ext["byteOffset"].get<std::size_t>();
        const std::size_t length = ext["byteLength"].get<std::size_t>();
        if (trial < 40) {
            ext["byteLength"] = length * static_cast<std::size_t>(trial / 2) / 20;
        } else {
            for (int k = 0; k < 1 + trial % 3; ++k)
                f.builder.bin[offset + rng() % length] ^=
                    static_cast<unsigned char>(1u << (rng() % 8));
        }
        const auto file = writeMeshopt(f, dir, "bad", trial % 4 == 3);
        try {
            loadGltf(file);
        } catch (const SceneError& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
            EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
            ++refused;
        }
    }
    EXPECT_GE(refused, 30);  // nearly every truncation
}

}  // namespace
}  // namespace gabortrace
