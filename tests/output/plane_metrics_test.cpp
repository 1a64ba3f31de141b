// Image metrics used by `gabortrace plane --compare`: RMSE over a mask and per band, the
// absolute difference, and distance bands of equal pixel count.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "output/image_metrics.h"

namespace gabortrace {
namespace {

TEST(ImageMetrics, RmseOverAMask) {
    const std::vector<float> a = {1, 2, 3, 4, 5, 6};
    const std::vector<float> b = {1, 0, 3, 7, 5, 2};
    const ImageView va{3, 2, 1, a}, vb{3, 2, 1, b};
    EXPECT_NEAR(rmse(va, vb), std::sqrt((4.0 + 9.0 + 16.0) / 6.0), 1e-12);
    const std::vector<std::uint8_t> mask = {0, 1, 1, 0, 0, 1};
    EXPECT_NEAR(rmse(va, vb, mask), std::sqrt((4.0 + 16.0) / 3.0), 1e-12);
    EXPECT_TRUE(std::isnan(rmse(va, vb, std::vector<std::uint8_t>(6, 0))));
    const std::vector<float> c = {1, 2, 3};
    EXPECT_THROW(rmse(va, ImageView{3, 1, 1, c}), std::invalid_argument);
    EXPECT_THROW(rmse(va, vb, std::vector<std::uint8_t>(5, 1)), std::invalid_argument);
}

TEST(ImageMetrics, RelativeMseAndPsnr) {
    const std::vector<float> test = {1, 2, 0};
    const std::vector<float> ref = {1, 1, 0.1f};
    const ImageView t{3, 1, 1, test}, r{3, 1, 1, ref};
    const double expected = (0.0 + 1.0 / 1.01 + 0.01 / (0.01 + 0.01)) / 3.0;
    EXPECT_NEAR(relativeMse(t, r), expected, 1e-7);
    EXPECT_NEAR(relativeMse(t, r, std::vector<std::uint8_t>{0, 1, 0}), 1.0 / 1.01, 1e-7);
    EXPECT_NEAR(psnr(0.01, 1.0), 20.0, 1e-12);
    EXPECT_EQ(psnr(0.0, 1.0), 100.0);
    EXPECT_EQ(maxValue(r), 1.0);
    EXPECT_NEAR(maxValue(r, std::vector<std::uint8_t>{0, 0, 1}), 0.1, 1e-7);
}

TEST(ImageMetrics, RmsePerBandAndChannels) {
    // Two channels per pixel.
    const std::vector<float> a = {0, 0, 1, 1, 2, 2, 3, 3};
    const std::vector<float> b = {0, 2, 1, 1, 2, 5, 3, 3};
    const ImageView va{4, 1, 2, a}, vb{4, 1, 2, b};
    const std::vector<int> labels = {0, 1, 0, -1};
    const BandErrors e = bandRmse(va, vb, labels, 3);
    ASSERT_EQ(e.rmse.size(), 3u);
    EXPECT_EQ(e.count[0], 2u);
    EXPECT_EQ(e.count[1], 1u);
    EXPECT_EQ(e.count[2], 0u);
    EXPECT_NEAR(e.rmse[0], std::sqrt((4.0 + 9.0) / 4.0), 1e-12);
    EXPECT_NEAR(e.rmse[1], 0.0, 1e-12);
    EXPECT_TRUE(std::isnan(e.rmse[2]));
    EXPECT_THROW(bandRmse(va, vb, std::vector<int>{0, 5, 0, 0}, 3), std::invalid_argument);
    const std::vector<float> d = absoluteDifference(va, vb);
    EXPECT_EQ(d, (std::vector<float>{0, 2, 0, 0, 0, 3, 0, 0}));
}

TEST(ImageMetrics, QuantileBandsHaveEqualCounts) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> key;
    for (int i = 0; i < 30; ++i) key.push_back((i * 7) % 30);  // 0..29 shuffled
    key.push_back(nan);
    const Banding b = quantileBands(key, 3);
    int counts[3] = {0, 0, 0};
    for (std::size_t p = 0; p < key.size(); ++p) {
        if (std::isnan(key[p])) {
            EXPECT_EQ(b.labels[p], -1);
            continue;
        }
        ASSERT_GE(b.labels[p], 0);
        ++counts[b.labels[p]];
        // Band k holds keys [10 k, 10 k + 10).
        EXPECT_EQ(b.labels[p], static_cast<int>(key[p]) / 10) << key[p];
    }
    EXPECT_EQ(counts[0], 10);
    EXPECT_EQ(counts[1], 10);
    EXPECT_EQ(counts[2], 10);
    EXPECT_EQ(b.edges, (std::vector<double>{0, 10, 20, 29}));
}

}  // namespace
}  // namespace gabortrace
