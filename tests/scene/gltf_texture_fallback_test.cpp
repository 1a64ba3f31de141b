// KHR_texture_basisu and EXT_texture_webp: their KTX2 and WebP images are not decoded (no
// decoder here), a texture reads its PNG/JPEG `source` fallback, one without a fallback is
// ignored with a warning, and a file that requires the extension is refused.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "expect_scene_error.h"
#include "gltf_test_builder.h"
#include "scene/gltf_loader.h"

namespace gabortrace {
namespace {

using test::GltfBuilder;

std::vector<unsigned char> checkerPng() {
    std::ifstream png(GABORTRACE_SOURCE_DIR "/tests/data/gltf/quad/textures/checker.png",
                      std::ios::binary);
    return {std::istreambuf_iterator<char>(png), std::istreambuf_iterator<char>()};
}

// The 12-byte KTX2 identifier and some bytes no decoder could read; a WebP RIFF header.
std::vector<unsigned char> fakeKtx2() {
    return {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A, 1, 2, 3, 4};
}
std::vector<unsigned char> fakeWebp() {
    return {'R', 'I', 'F', 'F', 8, 0, 0, 0, 'W', 'E', 'B', 'P', 'V', 'P', '8', ' '};
}

// A triangle whose material's base colour texture 0 has `fallback` (or not) as its source and
// the extension's image as its extension source; texture 1 has only the extension's image.
GltfBuilder fileWith(const char* extension, const std::vector<unsigned char>& special,
                     const char* mime, bool required) {
    GltfBuilder b = GltfBuilder::triangle();
    const std::vector<unsigned char> png = checkerPng();
    const int pngView = b.addView(png.data(), png.size());
    const int specialView = b.addView(special.data(), special.size());
    b.doc["images"] = {{{"bufferView", pngView}, {"mimeType", "image/png"}},
                       {{"bufferView", specialView}, {"mimeType", mime}}};
    b.doc["textures"] = {{{"source", 0}, {"extensions", {{extension, {{"source", 1}}}}}},
                         {{"extensions", {{extension, {{"source", 1}}}}}}};
    b.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
                          {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 1}}}}}}};
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    b.doc["extensionsUsed"] = {extension};
    if (required) b.doc["extensionsRequired"] = {extension};
    return b;
}

TEST(GltfTextureFallback, PngSourceIsUsedAndTheUndecodableImageSkipped) {
    const auto dir = test::freshTestDir();
    for (const auto& [ext, bytes, mime] :
         {std::tuple{"KHR_texture_basisu", fakeKtx2(), "image/ktx2"},
          std::tuple{"EXT_texture_webp", fakeWebp(), "image/webp"}}) {
        SCOPED_TRACE(ext);
        const Scene s = loadGltf(fileWith(ext, bytes, mime, false).writeGlb(dir, ext));
        ASSERT_EQ(s.textures.size(), 2u);
        EXPECT_EQ(s.textures[0].image, 0);  // the PNG
        EXPECT_EQ(s.images[0].width, 2);
        EXPECT_EQ(s.textures[1].image, -1);  // only the undecodable image
        EXPECT_EQ(s.materials[0].baseColorTexture.texture, 0);
        // Texture 1 has no fallback (and material 1 then no texture); the extension itself
        // is not warned about.
        ASSERT_FALSE(s.warnings.empty());
        EXPECT_NE(s.warnings[0].find(std::string("textures[1] has only a ") +
                                     (mime == std::string("image/ktx2") ? "KTX2" : "WebP") +
                                     " image (" + ext + ")"),
                  std::string::npos)
            << s.warnings[0];
        EXPECT_NE(s.warnings[0].find("no PNG or JPEG fallback"), std::string::npos);
        for (const std::string& w : s.warnings)
            EXPECT_EQ(w.find("not supported"), std::string::npos) << w;
    }
}

TEST(GltfTextureFallback, RequiredExtensionIsRefused) {
    const auto dir = test::freshTestDir();
    test::expectLoadError(
        fileWith("KHR_texture_basisu", fakeKtx2(), "image/ktx2", true).writeGlb(dir, "req"),
        {"extensionsRequired", "KHR_texture_basisu is required but not supported",
         "no PNG/JPEG fallback"});
}

}  // namespace
}  // namespace gabortrace
