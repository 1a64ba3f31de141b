// The texture/lighting split of a path-traced image's error: each part alone where only the
// texture or only the lighting differs, the parts adding up to the error, masks and bad sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "aliasing/error_split.h"

namespace gabortrace {
namespace {

// Beauty = albedo x shading, channel by channel.
std::vector<float> times(const std::vector<float>& a, const std::vector<float>& s) {
    std::vector<float> out(a.size());
    for (std::size_t i = 0; i < a.size(); ++i)
        out[i] = a[i] * s[i];
    return out;
}

const std::vector<float> kAlbedoGt = {0.5f, 0.2f, 0.8f, 0.3f, 0.3f, 0.3f};
const std::vector<float> kShadingGt = {1.0f, 2.0f, 0.5f, 4.0f, 1.0f, 0.25f};

TEST(ErrorSplit, OnlyTheTextureDiffers) {
    const std::vector<float> albedo = {0.6f, 0.2f, 0.7f, 0.3f, 0.5f, 0.3f};
    const ErrorSplit s = textureLightingSplit(times(albedo, kShadingGt), albedo,
                                              times(kAlbedoGt, kShadingGt), kAlbedoGt, {});
    // Errors 0.1*1, 0, -0.1*0.5, 0, 0.2*1, 0 over six channels.
    EXPECT_NEAR(s.textureRmse, std::sqrt((0.01 + 0.0025 + 0.04) / 6.0), 1e-6);
    EXPECT_NEAR(s.lightingRmse, 0.0, 1e-6);
    EXPECT_EQ(s.pixels, 2u);
}

TEST(ErrorSplit, OnlyTheLightingDiffers) {
    const std::vector<float> shading = {1.5f, 2.0f, 0.5f, 3.0f, 1.0f, 0.25f};
    const ErrorSplit s = textureLightingSplit(times(kAlbedoGt, shading), kAlbedoGt,
                                              times(kAlbedoGt, kShadingGt), kAlbedoGt, {});
    EXPECT_NEAR(s.textureRmse, 0.0, 1e-7);
    // Errors 0.5*0.5 and -1*0.3.
    EXPECT_NEAR(s.lightingRmse, std::sqrt((0.0625 + 0.09) / 6.0), 1e-6);
}

TEST(ErrorSplit, ThePartsAddUpToTheError) {
    const std::vector<float> albedo = {0.4f, 0.25f, 0.8f, 0.1f, 0.3f, 0.35f};
    const std::vector<float> rgb = {0.9f, 0.1f, 0.2f, 1.3f, 0.2f, 0.05f};
    const std::vector<float> gt = times(kAlbedoGt, kShadingGt);
    // One channel at a time, so that the parts' RMSEs are their absolute values.
    for (std::size_t k = 0; k < rgb.size(); ++k) {
        std::vector<float> one = gt, oneAlbedo = kAlbedoGt;
        one[k] = rgb[k];
        oneAlbedo[k] = albedo[k];
        const ErrorSplit s = textureLightingSplit(one, oneAlbedo, gt, kAlbedoGt, {});
        const double texture = (albedo[k] - kAlbedoGt[k]) * kShadingGt[k];
        const double lighting = (rgb[k] - gt[k]) - texture;
        EXPECT_NEAR(s.textureRmse, std::abs(texture) / std::sqrt(6.0), 1e-6) << k;
        EXPECT_NEAR(s.lightingRmse, std::abs(lighting) / std::sqrt(6.0), 1e-6) << k;
    }
}

TEST(ErrorSplit, BlackAlbedoIsAllLightingAndMasksSelectPixels) {
    const std::vector<float> gtAlbedo = {0.0f, 0.0f, 0.0f, 0.5f, 0.5f, 0.5f};
    const std::vector<float> gt = {0.2f, 0.2f, 0.2f, 0.5f, 0.5f, 0.5f};
    const std::vector<float> albedo = {0.3f, 0.3f, 0.3f, 0.5f, 0.5f, 0.5f};
    const std::vector<float> rgb = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f};
    const ErrorSplit first =
        textureLightingSplit(rgb, albedo, gt, gtAlbedo, std::vector<std::uint8_t>{1, 0});
    EXPECT_EQ(first.pixels, 1u);
    EXPECT_EQ(first.textureRmse, 0.0);
    EXPECT_NEAR(first.lightingRmse, 0.3, 1e-6);
    const ErrorSplit none =
        textureLightingSplit(rgb, albedo, gt, gtAlbedo, std::vector<std::uint8_t>{0, 0});
    EXPECT_TRUE(std::isnan(none.textureRmse));
    EXPECT_TRUE(std::isnan(none.lightingRmse));
    EXPECT_THROW(textureLightingSplit(rgb, albedo, gt, std::vector<float>(3), {}),
                 std::invalid_argument);
    EXPECT_THROW(textureLightingSplit(rgb, albedo, gt, gtAlbedo, std::vector<std::uint8_t>{1}),
                 std::invalid_argument);
}

}  // namespace
}  // namespace gabortrace
