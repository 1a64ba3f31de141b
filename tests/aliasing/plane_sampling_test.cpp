// Samples of the Gaussian pixel filter of `gabortrace plane`: the point sets' moments, evenness
// and determinism (the normal quantile they map through: tests/sampling/normal_quantile_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/glm.hpp>

#include "aliasing/plane_sampling.h"

namespace gabortrace {
namespace {

// Over many seeds, the sample mean, variance and x-y correlation of n offsets scatter far
// less than for n independent draws (for which each normalised figure below is 1): the set is
// stratified, and it has the filter's moments.
TEST(PlaneSampling, OffsetsHaveTheFilterMomentsAndLowDiscrepancy) {
    std::vector<glm::dvec2> s;
    const double sigma = 0.5;
    for (int n : {256, 4096}) {
        double meanErr = 0.0, varErr = 0.0, crossErr = 0.0;
        const int pixels = 100;
        for (int p = 0; p < pixels; ++p) {
            s = pixelFilterOffsets(n, static_cast<std::uint32_t>(p), sigma);
            ASSERT_EQ(s.size(), static_cast<std::size_t>(n));
            double m = 0.0, v = 0.0, c = 0.0;
            for (const auto& o : s) {
                m += (o.x + o.y) / sigma;
                v += (o.x * o.x + o.y * o.y) / (sigma * sigma);
                c += o.x * o.y / (sigma * sigma);
            }
            m /= 2 * n;
            v /= 2 * n;
            c /= n;
            meanErr += m * m;
            varErr += (v - 1.0) * (v - 1.0);
            crossErr += c * c;
        }
        // Normalised so that independent draws give 1 (2n, n, n times the mean square errors).
        EXPECT_LT(2.0 * n * meanErr / pixels, 0.05) << n;
        EXPECT_LT(n * varErr / pixels, 0.05) << n;
        EXPECT_LT(n * crossErr / pixels, 0.4) << n;
    }
}

TEST(PlaneSampling, OneSampleIsARandomGaussianDraw) {
    std::vector<glm::dvec2> s;
    double sum = 0.0, sum2 = 0.0;
    const int pixels = 20000;  // seeds
    for (int p = 0; p < pixels; ++p) {
        s = pixelFilterOffsets(1, static_cast<std::uint32_t>(p), 1.0);
        sum += s[0].x + s[0].y;
        sum2 += s[0].x * s[0].x + s[0].y * s[0].y;
    }
    const double n = 2.0 * pixels;
    EXPECT_NEAR(sum / n, 0.0, 4.0 / std::sqrt(n));
    EXPECT_NEAR(sum2 / n, 1.0, 4.0 * std::sqrt(2.0 / n));
}

TEST(PlaneSampling, OffsetsDependOnlyOnCountAndSeed) {
    const auto a = pixelFilterOffsets(16, 5, 0.5), b = pixelFilterOffsets(16, 5, 0.5);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, pixelFilterOffsets(16, 6, 0.5));
    // Different counts get different shifts, so a 4-sample set is not the 16-sample one's start.
    const auto c = pixelFilterOffsets(4, 5, 0.5);
    EXPECT_NE(c[0], a[0]);
    EXPECT_TRUE(pixelFilterOffsets(0, 5, 0.5).empty());
}

}  // namespace
}  // namespace gabortrace
