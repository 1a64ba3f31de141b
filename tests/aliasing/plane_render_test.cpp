// Images of the plane test bed: each pixel is what its definition says (the filtered noise at
// the centre with the camera's J, or the mean over the pixel-filter samples), the sky and the
// metric mask follow the horizon, and bad settings are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <glm/glm.hpp>

#include "gabor/filter.h"
#include "aliasing/plane_render.h"
#include "aliasing/plane_sampling.h"

namespace gabortrace {
namespace {

PlaneView smallView() {
    PlaneView v;
    v.width = 48;
    v.heightPixels = 32;
    return v;
}

gabor::GaborParams planeNoise() {
    gabor::GaborParams p;
    p.type = gabor::NoiseType::Anisotropic;
    p.a = 0.025;
    p.w0 = 1.2;
    return p;
}

TEST(PlaneRender, PixelsAreWhatTheyAreDefinedToBe) {
    const PlaneCamera camera(smallView());
    const gabor::GaborNoise noise(planeNoise());
    PlaneRenderSettings filtered;
    const PlaneImage f = renderPlane(camera, noise, filtered);
    PlaneRenderSettings unfiltered;
    unfiltered.filter = PlaneFilter::None;
    unfiltered.samplesPerPixel = 4;
    unfiltered.sampleSeed = 7;
    const PlaneImage u = renderPlane(camera, noise, unfiltered);
    const auto offsets = pixelFilterOffsets(4, 7, 0.5);
    int plane = 0;
    for (int j = 0; j < 32; ++j) {
        for (int i = 0; i < 48; ++i) {
            const std::size_t p = static_cast<std::size_t>(j) * 48 + i;
            const glm::dvec2 c(i + 0.5, j + 0.5);
            const auto hit = camera.noisePoint(c);
            ASSERT_EQ(f.sky[p], hit ? 0 : 1);
            if (!hit) {
                EXPECT_EQ(f.values[p], 0.0f);
                continue;
            }
            ++plane;
            EXPECT_EQ(f.values[p], gabor::evaluateFiltered(noise, glm::vec2(*hit),
                                                           glm::mat2(camera.jacobian(c))));
            double sum = 0.0;
            for (const auto& o : offsets) {
                if (const auto x = camera.noisePoint(c + o)) sum += noise.evaluate(glm::vec2(*x));
            }
            EXPECT_NEAR(u.values[p], sum / 4.0, 1e-6);
        }
    }
    EXPECT_GT(plane, 48 * 10);
}

TEST(PlaneRender, MetricMaskKeepsAMarginBelowTheHorizon) {
    const PlaneCamera camera(smallView());
    const auto mask = planeMetricMask(camera, 0.5);
    const auto distance = planeDistances(camera, mask);
    for (int j = 0; j < 32; ++j) {
        const double below = camera.pixelsBelowHorizon(glm::dvec2(0.5, j + 0.5));
        const std::size_t p = static_cast<std::size_t>(j) * 48;
        EXPECT_EQ(mask[p], below >= 2.0 ? 1 : 0) << j;
        EXPECT_EQ(std::isnan(distance[p]), mask[p] == 0) << j;
    }
}

TEST(PlaneRender, BadSettingsAreRefused) {
    const PlaneCamera camera(smallView());
    const gabor::GaborNoise noise(planeNoise());
    PlaneRenderSettings s;
    s.samplesPerPixel = 4;  // analytic filtering takes one
    EXPECT_THROW(renderPlane(camera, noise, s), std::invalid_argument);
    s.filter = PlaneFilter::None;
    s.samplesPerPixel = 0;
    EXPECT_THROW(renderPlane(camera, noise, s), std::invalid_argument);
    s.samplesPerPixel = 1;
    s.sigmaPixels = -1.0;
    EXPECT_THROW(renderPlane(camera, noise, s), std::invalid_argument);
}

}  // namespace
}  // namespace gabortrace
