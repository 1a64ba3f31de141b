// The Khronos sample models of ../shared/assets that exercise the glTF geometry features
// (quantized, Draco and meshopt meshes, skins, morph targets, animations, material variants) and
// material extensions (layers, glass), rendered by the `gabortrace` command at 64 x 64 and 4
// samples per pixel: each must exit 0, leave every layer finite, and print no warning about a
// feature the loader implements. And NormalTangentMirrorTest with uv-space relief: the bumps
// tilt the normal downhill in every cell, its mirrored ones included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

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

// The correlation of two equally long samples.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
    const double n = static_cast<double>(a.size());
    double ma = 0.0, mb = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        ma += a[i] / n;
        mb += b[i] / n;
    }
    double ab = 0.0, aa = 0.0, bb = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        ab += (a[i] - ma) * (b[i] - mb);
        aa += (a[i] - ma) * (a[i] - ma);
        bb += (b[i] - mb) * (b[i] - mb);
    }
    return aa > 0.0 && bb > 0.0 ? ab / std::sqrt(aa * bb) : 0.0;
}

int channelIndex(const test::ReadImage& img, const std::string& name) {
    const auto& names = img.spec.channelnames;
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

TEST(GltfAssets, NormalTangentMirrorTestReliefTiltsDownhillInMirroredCellsToo) {
    // The model's cells face +z, some with mirrored uvs (TANGENT w = -1), turned various ways.
    // The same Gabor noise as relief on normalTexture and as a black-to-white base colour: the
    // albedo layer is then an increasing function of the height, and wherever the tangent frame
    // is right the bumped normal tilts away from uphill: along the picture's x, N.x falls where
    // the height rises (correlation < 0), and along its y (down the picture, -y in the world)
    // N.y rises. Checked in every 32 x 32 tile of a 384 x 384 render: with the bitangent's sign
    // w ignored (mirrored cells bumped as if plain), 21 of the 102 signs come out wrong.
    const fs::path model =
        extended() / "NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb";
    if (!fs::exists(model)) GTEST_SKIP() << model << " not found (../shared/assets is absent)";
    test::ScratchFolder dir("mirror_relief");
    {
        std::ofstream f(dir / "overlay.json");
        f << R"({"noises": [
  {"type": "isotropic", "a": 0.05, "F0": 0.0625, "impulses": 32, "seed": 3, "uvScale": 500,
   "output": {"height": 0.3}},
  {"type": "isotropic", "a": 0.05, "F0": 0.0625, "impulses": 32, "seed": 3, "uvScale": 500,
   "output": {"colors": [[0, 0, 0], [1, 1, 1]]}}],
 "materials": [{"material": 0, "normalTexture": {"noise": 0}, "baseColorTexture": {"noise": 1}}]})";
    }
    for (const char* integrator : {"normal", "albedo"}) {
        const test::RunResult run = test::runGabortrace(
            {"render", model.string(), "--overlay", "overlay.json", "--res", "384", "384", "--spp",
             "1", "--integrator", integrator, "--texture-filter", "none", "--threads", "2",
             "--quiet", "-o", std::string(integrator) + ".exr"},
            dir.path());
        ASSERT_EQ(run.exitCode, 0) << run.err;
    }
    const test::ReadImage normal = test::readImage(dir / "normal.exr");
    const test::ReadImage albedo = test::readImage(dir / "albedo.exr");
    const int nx = channelIndex(normal, "N.X"), ny = channelIndex(normal, "N.Y");
    const int na = channelIndex(normal, "A"), h = channelIndex(albedo, "albedo.R");
    const int ha = channelIndex(albedo, "A");
    ASSERT_TRUE(nx >= 0 && ny >= 0 && na >= 0 && h >= 0 && ha >= 0);
    const int w = normal.spec.width, ht = normal.spec.height;
    auto covered = [&](int x, int y) {
        return x >= 0 && y >= 0 && x < w && y < ht && normal.at(x, y, na) > 0.999f &&
               albedo.at(x, y, ha) > 0.999f;
    };
    int tiles = 0, wrong = 0;
    const int t = 32;
    for (int y0 = 0; y0 < ht; y0 += t) {
        for (int x0 = 0; x0 < w; x0 += t) {
            std::vector<double> dhx, nxs, dhy, nys;
            for (int y = y0; y < std::min(ht, y0 + t); ++y) {
                for (int x = x0; x < std::min(w, x0 + t); ++x) {
                    if (!(covered(x, y) && covered(x - 1, y) && covered(x + 1, y) &&
                          covered(x, y - 1) && covered(x, y + 1)))
                        continue;
                    dhx.push_back(albedo.at(x + 1, y, h) - albedo.at(x - 1, y, h));
                    nxs.push_back(normal.at(x, y, nx));
                    dhy.push_back(albedo.at(x, y + 1, h) - albedo.at(x, y - 1, h));
                    nys.push_back(normal.at(x, y, ny));
                }
            }
            if (dhx.size() < 300) continue;  // mostly background or a cell's border
            ++tiles;
            const double cx = correlation(dhx, nxs), cy = correlation(dhy, nys);
            EXPECT_LT(cx, 0.0) << "tile at " << x0 << ", " << y0;
            EXPECT_GT(cy, 0.0) << "tile at " << x0 << ", " << y0;
            wrong += (cx >= 0.0) + (cy <= 0.0);
        }
    }
    EXPECT_GT(tiles, 30);  // the cells fill the picture
    EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace gabortrace
