// The Khronos sample models of ../shared/assets that exercise the glTF geometry features
// (quantized, Draco and meshopt meshes, skins, morph targets, animations, material variants) and
// material extensions (layers, glass), rendered by the `gabortrace` command at 64 x 64 and 4
// samples per pixel: each must exit 0, leave every layer finite, and print no warning about a
// feature the loader implements.
#include <gtest/gtest.h>

#include <cmath>

#include "cli_test_util.h"

namespace gabortrace {
namespace {

namespace fs = std::filesystem;

fs::path extended() {
    return GABORTRACE_SHARED_DIR "/assets/gltf-extended";
}

struct AssetRender {
    const char* model;  // relative to gltf-extended
    std::vector<std::string> flags;
};

// Words of a warning about something this loader now reads.
const char* const kImplemented[] = {"KHR_mesh_quantization",
                                    "KHR_draco_mesh_compression",
                                    "EXT_meshopt_compression",
                                    "KHR_materials_variants",
                                    "skin",
                                    "morph",
                                    "animation",
                                    "KHR_texture_basisu",
                                    "KHR_materials_ior",
                                    "KHR_materials_specular",
                                    "KHR_materials_clearcoat",
                                    "KHR_materials_unlit",
                                    "KHR_materials_transmission",
                                    "KHR_materials_volume",
                                    "KHR_materials_sheen",
                                    "KHR_materials_anisotropy",
                                    "KHR_materials_iridescence"};

void renderAndCheck(const AssetRender& r) {
    const fs::path model = extended() / r.model;
    if (!fs::exists(model)) GTEST_SKIP() << model << " not found (../shared/assets is absent)";
    SCOPED_TRACE(r.model);
    test::ScratchFolder dir("assets");
    std::vector<std::string> args = {"render", model.string(), "--res", "64",      "64", "--spp",
                                     "4",      "--threads",    "2",     "--quiet", "-o", "out.exr"};
    args.insert(args.end(), r.flags.begin(), r.flags.end());
    const test::RunResult run = test::runGabortrace(args, dir.path());
    ASSERT_EQ(run.exitCode, 0) << run.err;
    for (const char* word : kImplemented)
        EXPECT_EQ(run.err.find(word), std::string::npos) << "stderr mentions " << word << ":\n"
                                                         << run.err;
    const test::ReadImage img = test::readImage(dir / "out.exr");
    ASSERT_EQ(img.spec.width, 64);
    std::size_t bad = 0;
    for (float v : img.pixels)
        bad += std::isfinite(v) ? 0 : 1;
    EXPECT_EQ(bad, 0u) << "non-finite samples in " << img.spec.nchannels << " channels";
    // Something of the model is in view: the beauty is not one flat colour.
    float lo = 1e30f, hi = -1e30f;
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) {
            lo = std::min(lo, img.at(i, j, 0));
            hi = std::max(hi, img.at(i, j, 0));
        }
    EXPECT_GT(hi - lo, 1e-3f);
}

TEST(GltfAssets, AvocadoQuantized) {
    renderAndCheck({"Avocado/glTF-Quantized/Avocado.gltf", {}});
}
TEST(GltfAssets, AvocadoDraco) {
    renderAndCheck({"Avocado/glTF-Draco/Avocado.gltf", {}});
}
TEST(GltfAssets, CesiumManStaticPose) {
    renderAndCheck({"CesiumMan/glTF-Binary/CesiumMan.glb", {}});
}
TEST(GltfAssets, CesiumManDracoAnimated) {
    renderAndCheck({"CesiumMan/glTF-Draco/CesiumMan.gltf", {"--animation", "0", "--time", "0.5"}});
}
TEST(GltfAssets, FoxStaticPose) {
    renderAndCheck({"Fox/glTF-Binary/Fox.glb", {}});
}
TEST(GltfAssets, FoxRunning) {
    renderAndCheck({"Fox/glTF-Binary/Fox.glb", {"--animation", "Run", "--time", "0.3"}});
}
TEST(GltfAssets, MorphPrimitivesTest) {
    renderAndCheck({"MorphPrimitivesTest/glTF-Binary/MorphPrimitivesTest.glb", {}});
}
TEST(GltfAssets, MorphPrimitivesTestDraco) {
    renderAndCheck({"MorphPrimitivesTest/glTF-Draco/MorphPrimitivesTest.gltf", {}});
}
TEST(GltfAssets, ClearCoatTest) {
    renderAndCheck(
        {"ClearCoatTest/glTF-Binary/ClearCoatTest.glb", {"--env-constant", "1", "1", "1"}});
}
TEST(GltfAssets, SpecularTest) {
    renderAndCheck(
        {"SpecularTest/glTF-Binary/SpecularTest.glb", {"--env-constant", "1", "1", "1"}});
}
// Glass: KHR_materials_transmission (thin, rough, textured, under alpha), with KHR_materials_volume
// (refraction and absorption in closed meshes).
TEST(GltfAssets, TransmissionTest) {
    renderAndCheck(
        {"TransmissionTest/glTF-Binary/TransmissionTest.glb", {"--env-constant", "1", "1", "1"}});
}
TEST(GltfAssets, AttenuationTest) {
    renderAndCheck(
        {"AttenuationTest/glTF-Binary/AttenuationTest.glb", {"--env-constant", "1", "1", "1"}});
}
TEST(GltfAssets, GlassVaseFlowers) {
    renderAndCheck(
        {"GlassVaseFlowers/glTF-Binary/GlassVaseFlowers.glb", {"--env-constant", "1", "1", "1"}});
}
TEST(GltfAssets, SheenChair) {
    renderAndCheck({"SheenChair/glTF/SheenChair.gltf", {"--env-constant", "1", "1", "1"}});
}
TEST(GltfAssets, IridescenceSuzanne) {
    renderAndCheck({"IridescenceSuzanne/glTF-Binary/IridescenceSuzanne.glb",
                    {"--env-constant", "1", "1", "1"}});
}
TEST(GltfAssets, MaterialsVariantsShoeEachVariant) {
    for (const char* variant : {"", "midnight", "beach", "street"}) {
        std::vector<std::string> flags;
        if (*variant) flags = {"--variant", variant};
        renderAndCheck({"MaterialsVariantsShoe/glTF/MaterialsVariantsShoe.gltf", flags});
    }
}

}  // namespace
}  // namespace gabortrace
