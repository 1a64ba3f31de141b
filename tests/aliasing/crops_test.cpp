// The montage's zooms: the densest window of a mask lands where the mask is, keeps its quarter
// size (8 px at least), and is left out when too few pixels back it; the plane's crop starts
// on the mask's first row.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "aliasing/crops.h"

namespace gabortrace {
namespace {

std::vector<std::uint8_t> blockMask(int w, int h, int x0, int y0, int bw, int bh) {
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h, 0);
    for (int y = y0; y < y0 + bh; ++y) {
        for (int x = x0; x < x0 + bw; ++x)
            mask[static_cast<std::size_t>(y) * w + x] = 1;
    }
    return mask;
}

TEST(Crops, DensestCropCoversTheMaskedBlock) {
    const int w = 64, h = 48;
    const auto crop = densestCrop(blockMask(w, h, 40, 30, 16, 12), w, h);
    ASSERT_TRUE(crop);
    EXPECT_EQ(crop->name, "far field");
    EXPECT_EQ(crop->width, 16);
    EXPECT_EQ(crop->height, 12);
    EXPECT_EQ(crop->x, 40);
    EXPECT_EQ(crop->y, 30);
    EXPECT_EQ(cropJson(*crop),
              (nlohmann::json{{"name", "far field"}, {"x", 40}, {"y", 30}, {"w", 16}, {"h", 12}}));
}

TEST(Crops, DensestCropIsAtLeastEightPixelsAndTheFirstBestPlace) {
    const int w = 20, h = 20;
    // A 4 x 4 block: every 8 x 8 window over it holds all 16 pixels; the topmost, leftmost wins.
    const auto crop = densestCrop(blockMask(w, h, 10, 10, 4, 4), w, h);
    ASSERT_TRUE(crop);
    EXPECT_EQ(crop->width, 8);
    EXPECT_EQ(crop->height, 8);
    EXPECT_EQ(crop->x, 6);
    EXPECT_EQ(crop->y, 6);
}

TEST(Crops, DensestCropNeedsSixteenPixels) {
    EXPECT_FALSE(densestCrop(blockMask(32, 32, 3, 3, 5, 3), 32, 32));  // 15 pixels
    EXPECT_TRUE(densestCrop(blockMask(32, 32, 3, 3, 4, 4), 32, 32));   // 16
    EXPECT_FALSE(densestCrop(std::vector<std::uint8_t>(32 * 32, 0), 32, 32));
}

TEST(Crops, BelowFirstRowCropStartsWhereTheMaskDoes) {
    const int w = 64, h = 48;
    const auto crop = belowFirstRowCrop(blockMask(w, h, 0, 20, w, h - 20), w, h);
    ASSERT_TRUE(crop);
    EXPECT_EQ(crop->y, 20);
    EXPECT_EQ(crop->x, 16);
    EXPECT_EQ(crop->width, 32);
    EXPECT_EQ(crop->height, 7);  // a quarter of the 28 rows below
    EXPECT_EQ(belowFirstRowCrop(blockMask(w, h, 0, 0, w, h), w, h)->height, 8);  // a sixth of h
    EXPECT_FALSE(belowFirstRowCrop(std::vector<std::uint8_t>(w * h, 0), w, h));
}

}  // namespace
}  // namespace gabortrace
