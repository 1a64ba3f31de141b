// The experiments' masks on synthetic films: the noise interior leaves out borders, partial
// hits, pixels without noise and creases within the pixel filter's reach; footprint classes
// split at their thresholds; band masks; and the mask EXR as the report reads it.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "aliasing/experiment_masks.h"
#include "gltf_test_builder.h"

namespace gabortrace {
namespace {

constexpr int kW = 12, kH = 10;
constexpr int kR = kNoiseInteriorReach;

std::size_t at(int x, int y) {
    return static_cast<std::size_t>(y) * kW + x;
}

// Fully hit, noise everywhere, every normal +z (not normalised, to check it is normalised).
CompareImage flatGroundTruth() {
    CompareImage gt{"gt", "ground_truth", 16, 1.0};
    gt.rgb.assign(3 * kW * kH, 0.5f);
    gt.alpha.assign(kW * kH, 1.0f);
    gt.radii.assign(kW * kH, 0.1f);
    for (int p = 0; p < kW * kH; ++p)
        gt.normal.insert(gt.normal.end(), {0.0f, 0.0f, 2.0f});
    return gt;
}

TEST(ExperimentMasks, NoiseInteriorIsTheInsideOfFullyHitNoiseSurfaces) {
    ASSERT_EQ(kR, 2);
    CompareImage gt = flatGroundTruth();
    PixelMask mask = noiseInteriorMask(gt, kW, kH);
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            const bool border = x < kR || y < kR || x >= kW - kR || y >= kH - kR;
            EXPECT_EQ(mask[at(x, y)], border ? 0 : 1) << x << "," << y;
        }
    }
    EXPECT_EQ(countPixels(mask), static_cast<std::size_t>((kW - 2 * kR) * (kH - 2 * kR)));

    gt.alpha[at(5, 5)] = 0.99f;  // a partial hit: it and every pixel within 2 of it go
    mask = noiseInteriorMask(gt, kW, kH);
    for (int y = 3; y <= 7; ++y) {
        for (int x = 3; x <= 7; ++x)
            EXPECT_EQ(mask[at(x, y)], 0) << x << "," << y;
    }
    EXPECT_EQ(mask[at(8, 5)], 1);
    EXPECT_EQ(mask[at(5, 2)], 1);
    EXPECT_EQ(hitMask(gt)[at(5, 5)], 1);  // most samples hit it all the same

    gt = flatGroundTruth();
    gt.radii[at(7, 4)] = 0.0f;  // no noise read there
    EXPECT_EQ(noiseInteriorMask(gt, kW, kH)[at(5, 4)], 0);
    EXPECT_EQ(noiseInteriorMask(gt, kW, kH)[at(4, 4)], 1);
    gt.radii.clear();  // no footprint layer: every hit counts as noise
    EXPECT_EQ(noiseInteriorMask(gt, kW, kH)[at(5, 4)], 1);

    gt = flatGroundTruth();
    // A crease: the right half tilted by 30 degrees (cos 30 = 0.87 < 0.9), 20 degrees is kept.
    for (int pass = 0; pass < 2; ++pass) {
        const float degrees = pass == 0 ? 30.0f : 20.0f;
        const float s = std::sin(degrees * 3.14159265f / 180.0f);
        const float c = std::cos(degrees * 3.14159265f / 180.0f);
        for (int y = 0; y < kH; ++y) {
            for (int x = 6; x < kW; ++x) {
                gt.normal[3 * at(x, y)] = s;
                gt.normal[3 * at(x, y) + 2] = c;
            }
        }
        mask = noiseInteriorMask(gt, kW, kH);
        EXPECT_EQ(mask[at(4, 4)], pass == 0 ? 0 : 1);
        EXPECT_EQ(mask[at(5, 4)], pass == 0 ? 0 : 1);
        EXPECT_EQ(mask[at(6, 4)], pass == 0 ? 0 : 1);
        EXPECT_EQ(mask[at(7, 4)], pass == 0 ? 0 : 1);
        EXPECT_EQ(mask[at(3, 4)], 1);
        EXPECT_EQ(mask[at(8, 4)], 1);
    }
}

TEST(ExperimentMasks, NoiseInteriorRefusesLayersOfAnotherSize) {
    CompareImage gt = flatGroundTruth();
    gt.normal.pop_back();
    EXPECT_THROW(noiseInteriorMask(gt, kW, kH), std::invalid_argument);
}

TEST(ExperimentMasks, FootprintClassesSplitAtTheirThresholdsWithinTheValidMask) {
    const std::vector<float> radii = {0.0f, 0.02f, 0.048f, 0.052f, 0.198f, 0.2f, 1.0f, 1.0f};
    PixelMask valid(radii.size(), 1);
    valid[7] = 0;
    const std::vector<NamedMask> masks = footprintMasks(radii, valid);
    ASSERT_EQ(masks.size(), 3u);
    EXPECT_EQ(masks[0].name, "small");
    EXPECT_EQ(masks[1].name, "medium");
    EXPECT_EQ(masks[2].name, "large");
    EXPECT_EQ(masks[0].pixels, (PixelMask{0, 1, 1, 0, 0, 0, 0, 0}));
    EXPECT_EQ(masks[1].pixels, (PixelMask{0, 0, 0, 1, 1, 0, 0, 0}));
    EXPECT_EQ(masks[2].pixels, (PixelMask{0, 0, 0, 0, 0, 1, 1, 0}));
    EXPECT_EQ(masks[1].meaning, "noise footprint 0.05 to 0.2 kernel radii");
    EXPECT_THROW(footprintMasks(radii, PixelMask(3, 1)), std::invalid_argument);
}

TEST(ExperimentMasks, FootprintsComeFromTheImageWithFewestSamples) {
    std::vector<CompareImage> images(3);
    images[0].spp = 16;
    images[0].radii = {1.0f};
    images[1].spp = 1;  // fewest, but no footprint layer
    images[2].spp = 4;
    images[2].radii = {1.0f};
    EXPECT_EQ(footprintSource(images), &images[2]);
    images[0].radii.clear();
    images[2].radii.clear();
    EXPECT_EQ(footprintSource(images), nullptr);
}

TEST(ExperimentMasks, BandMaskKeepsOneLabel) {
    const std::vector<int> labels = {-1, 0, 1, 2, 1};
    EXPECT_EQ(bandMask(labels, 1), (PixelMask{0, 0, 1, 0, 1}));
    EXPECT_EQ(bandMask(labels, 3), (PixelMask(5, 0)));
}

TEST(ExperimentMasks, MaskExrHoldsOnesAndZerosAndItsMeaning) {
    const auto dir = test::freshTestDir();
    const PixelMask mask = {1, 0, 0, 1, 1, 0};
    writeMaskExr(dir / "m.exr", mask, 3, 2, "what it keeps");
    writeMaskExr(dir / "plain.exr", mask, 3, 2);
    for (const char* name : {"m.exr", "plain.exr"}) {
        auto in = OIIO::ImageInput::open((dir / name).string());
        ASSERT_TRUE(in) << name;
        const OIIO::ImageSpec& spec = in->spec();
        EXPECT_EQ(spec.width, 3);
        EXPECT_EQ(spec.height, 2);
        ASSERT_EQ(spec.nchannels, 1);
        EXPECT_EQ(spec.channelnames[0], "Y");
        std::vector<float> values(6);
        ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, values.data()));
        EXPECT_EQ(values, (std::vector<float>{1, 0, 0, 1, 1, 0}));
        EXPECT_EQ(spec.get_string_attribute("gabortrace:mask"),
                  std::string(name) == "m.exr" ? "what it keeps" : "");
    }
}

}  // namespace
}  // namespace gabortrace
