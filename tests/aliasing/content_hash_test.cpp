// Content hashes of the experiments' inputs: FNV-1a as published, and a glTF's hash that moves
// with the scene file and every external buffer and image it names, and with nothing else.
#include <gtest/gtest.h>

#include <string>

#include "aliasing/content_hash.h"
#include "gltf_test_builder.h"

namespace gabortrace {
namespace {

using test::freshTestDir;
using test::writeText;

TEST(ContentHash, Fnv1aMatchesThePublishedVectors) {
    EXPECT_EQ(fnv1a(""), 0xcbf29ce484222325ull);
    EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cull);
    EXPECT_EQ(fnv1a("foobar"), 0x85944171f73967e8ull);
    // Hashing in pieces is hashing the whole.
    EXPECT_EQ(fnv1a("bar", fnv1a("foo")), fnv1a("foobar"));
}

TEST(ContentHash, FileHashIsSixteenHexDigitsOfItsBytes) {
    const auto dir = freshTestDir();
    writeText(dir / "f.txt", "foobar");
    EXPECT_EQ(fileContentHash(dir / "f.txt"), "85944171f73967e8");
    EXPECT_EQ(fileContentHash(dir / "missing.txt"), "cbf29ce484222325");  // read as empty
}

TEST(ContentHash, SceneHashFollowsReferencedBuffersAndImagesOnly) {
    const auto dir = freshTestDir();
    const std::string gltf =
        R"({"asset": {"version": "2.0"},
            "buffers": [{"uri": "mesh.bin", "byteLength": 4},
                        {"uri": "data:application/octet-stream;base64,AAAA", "byteLength": 3}],
            "images": [{"uri": "tex/albedo.png"}]})";
    writeText(dir / "scene.gltf", gltf);
    writeText(dir / "mesh.bin", "abcd");
    std::filesystem::create_directories(dir / "tex");
    writeText(dir / "tex" / "albedo.png", "png bytes");
    const std::string h0 = sceneContentHash(dir / "scene.gltf");
    EXPECT_EQ(h0.size(), 16u);
    EXPECT_NE(h0, fileContentHash(dir / "scene.gltf"));  // the referenced files count too

    writeText(dir / "unrelated.bin", "not named by the scene");
    EXPECT_EQ(sceneContentHash(dir / "scene.gltf"), h0);

    writeText(dir / "mesh.bin", "abce");
    const std::string h1 = sceneContentHash(dir / "scene.gltf");
    EXPECT_NE(h1, h0);
    writeText(dir / "mesh.bin", "abcd");
    EXPECT_EQ(sceneContentHash(dir / "scene.gltf"), h0);

    writeText(dir / "tex" / "albedo.png", "other png bytes");
    EXPECT_NE(sceneContentHash(dir / "scene.gltf"), h0);
    writeText(dir / "tex" / "albedo.png", "png bytes");
    EXPECT_EQ(sceneContentHash(dir / "scene.gltf"), h0);

    // The same bytes under another name are another input.
    writeText(dir / "mesh2.bin", "abcd");
    std::string renamed = gltf;
    renamed.replace(renamed.find("mesh.bin"), 8, "mesh2.bin");
    writeText(dir / "scene.gltf", renamed);
    EXPECT_NE(sceneContentHash(dir / "scene.gltf"), h0);
}

TEST(ContentHash, NonJsonSceneIsHashedAsItsBytes) {
    const auto dir = freshTestDir();
    writeText(dir / "scene.glb", "glTF\x02binary");
    EXPECT_EQ(sceneContentHash(dir / "scene.glb"), fileContentHash(dir / "scene.glb"));
}

}  // namespace
}  // namespace gabortrace
