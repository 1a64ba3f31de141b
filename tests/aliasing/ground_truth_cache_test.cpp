// The stored ground truth of `compare`: its key moves with every input it names, and a stored
// gt.exr is read back (layers, spp, time) only when its recorded key and size match.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "aliasing/ground_truth_cache.h"
#include "gltf_test_builder.h"
#include "output/image_output.h"

namespace gabortrace {
namespace {

using test::freshTestDir;
using test::writeText;

constexpr int kW = 4, kH = 3;

// A gt.exr of kW x kH with R, G, B, A, N.X, N.Y, N.Z (channel c of pixel p holds p + c / 10)
// recorded with `key`, and a gt.png beside it.
void storeGroundTruth(const std::filesystem::path& dir, const std::string& key,
                      std::vector<std::string> channels = {"R", "G", "B", "A", "N.X", "N.Y",
                                                           "N.Z"}) {
    ImageSpecOut spec;
    spec.width = kW;
    spec.height = kH;
    spec.channels = channels;
    spec.metadata.set(kGroundTruthKeyAttribute, key);
    spec.metadata.set("gabortrace:spp", 64);
    spec.metadata.set("gabortrace:renderTime", 2.5);
    std::vector<float> pixels;
    for (int p = 0; p < kW * kH; ++p) {
        for (std::size_t c = 0; c < channels.size(); ++c)
            pixels.push_back(static_cast<float>(p) + static_cast<float>(c) / 10.0f);
    }
    writeImageAtomic(dir / "gt.exr", spec, pixels);
    writeText(dir / "gt.png", "preview");
}

GroundTruthInputs inputs(const std::filesystem::path& dir) {
    return {dir / "scene.gltf",
            dir / "overlay.json",
            "none",
            "cam",
            64,
            48,
            256,
            7,
            "albedo",
            8,
            "sobol"};
}

TEST(GroundTruthCache, KeyFollowsEveryInput) {
    const auto dir = freshTestDir();
    writeText(dir / "scene.gltf", R"({"asset": {"version": "2.0"}})");
    writeText(dir / "overlay.json", R"({"noises": []})");
    const nlohmann::json key = groundTruthKey(inputs(dir));
    EXPECT_EQ(key["seed"], "7");
    EXPECT_EQ(key["resolution"], nlohmann::json::array({64, 48}));
    EXPECT_EQ(key["environment_hash"], "");  // "none" is no file
    EXPECT_EQ(groundTruthKey(inputs(dir)), key);

    writeText(dir / "overlay.json", R"({"noises": [1]})");
    EXPECT_NE(groundTruthKey(inputs(dir))["overlay_hash"], key["overlay_hash"]);
    writeText(dir / "overlay.json", R"({"noises": []})");
    writeText(dir / "scene.gltf", R"({"asset": {"version": "2.0"} })");
    EXPECT_NE(groundTruthKey(inputs(dir))["scene_hash"], key["scene_hash"]);
    writeText(dir / "scene.gltf", R"({"asset": {"version": "2.0"}})");
    EXPECT_EQ(groundTruthKey(inputs(dir)), key);

    GroundTruthInputs other = inputs(dir);
    other.spp = 512;
    EXPECT_NE(groundTruthKey(other), key);
    other = inputs(dir);
    other.sampler = "independent";
    EXPECT_NE(groundTruthKey(other), key);
    other = inputs(dir);
    other.overlay.clear();
    EXPECT_EQ(groundTruthKey(other)["overlay"], "");
    EXPECT_EQ(groundTruthKey(other)["overlay_hash"], "");
}

TEST(GroundTruthCache, StoredGroundTruthIsReusedOnlyWhenTheKeyMatches) {
    const auto dir = freshTestDir();
    EXPECT_EQ(readStoredGroundTruth(dir, "k", kW, kH).whyNot, "none in the folder");
    storeGroundTruth(dir, "the key");

    const StoredGroundTruth hit = readStoredGroundTruth(dir, "the key", kW, kH);
    ASSERT_TRUE(hit.image) << hit.whyNot;
    EXPECT_TRUE(hit.image->reused);
    EXPECT_EQ(hit.image->name, "gt");
    EXPECT_EQ(hit.image->mode, "ground_truth");
    EXPECT_EQ(hit.image->spp, 64);
    EXPECT_DOUBLE_EQ(hit.image->seconds, 2.5);
    ASSERT_EQ(hit.image->rgb.size(), 3u * kW * kH);
    ASSERT_EQ(hit.image->alpha.size(), 1u * kW * kH);
    ASSERT_EQ(hit.image->normal.size(), 3u * kW * kH);
    EXPECT_TRUE(hit.image->radii.empty());
    EXPECT_FLOAT_EQ(hit.image->rgb[3 * 5 + 2], 5.2f);  // pixel 5's B
    EXPECT_FLOAT_EQ(hit.image->alpha[5], 5.3f);
    EXPECT_FLOAT_EQ(hit.image->normal[3 * 5 + 1], 5.5f);  // pixel 5's N.Y

    const StoredGroundTruth miss = readStoredGroundTruth(dir, "another key", kW, kH);
    EXPECT_FALSE(miss.image);
    EXPECT_EQ(miss.whyNot, "its inputs differ");
    EXPECT_EQ(readStoredGroundTruth(dir, "the key", kW + 1, kH).whyNot, "its size differs");

    std::filesystem::remove(dir / "gt.png");
    EXPECT_EQ(readStoredGroundTruth(dir, "the key", kW, kH).whyNot, "none in the folder");
}

TEST(GroundTruthCache, StoredGroundTruthWithoutItsLayersIsNotReused) {
    const auto dir = freshTestDir();
    storeGroundTruth(dir, "k", {"R", "G", "B", "A"});
    const StoredGroundTruth s = readStoredGroundTruth(dir, "k", kW, kH);
    EXPECT_FALSE(s.image);
    EXPECT_EQ(s.whyNot, "gt.exr lacks R, G, B, A or N");
}

}  // namespace
}  // namespace gabortrace
