// Aliasing in the renderer (issue 5 section 3): the default scene's ground plane, whose base
// colour is anisotropic Gabor noise, seen through the albedo integrator (first-hit base
// colour, so no lighting noise hides the texture's). The ground truth is the unfiltered
// texture averaged over 256 samples drawn from the film's Gaussian pixel filter: the image
// the analytic filter approximates with one sample. Toward the horizon, where the stripes
// alias, filtered at 1 spp must come closer to it than unfiltered supersampling at 16 spp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "render_test_scenes.h"
#include "scene/gltf_loader.h"

namespace gabortrace {
namespace {

constexpr int kWidth = 96, kHeight = 54;

// The default scene with its ground alone (the objects' silhouettes would add edge aliasing,
// which texture filtering does not address).
Scene defaultGround() {
    Scene scene = loadGltf(GABORTRACE_SOURCE_DIR "/scenes/default.gltf");
    std::vector<Instance> ground;
    for (const Instance& inst : scene.instances) {
        if (scene.meshes[inst.mesh].name == "ground") ground.push_back(inst);
    }
    scene.instances = ground;
    testing::computeBounds(scene);
    return scene;
}

testing::TestRender renderGround(const Scene& scene, TextureFilter filter, int spp,
                                 FootprintMode footprint = FootprintMode::PixelCentre) {
    RenderSettings s;
    s.footprint = footprint;
    s.width = kWidth;
    s.height = kHeight;
    s.spp = spp;
    s.seed = 17;
    s.integrator = IntegratorKind::Albedo;
    s.threads = 2;
    MaterialOptions m;
    m.textureFilter = filter;
    const Camera camera = selectCamera(scene, "", static_cast<float>(kWidth) / kHeight);
    return testing::render(scene, std::nullopt, camera, s, m);
}

constexpr int kAlbedoR = 4, kAlpha = 3, kFootprint = 14;

// The ground truth both tests measure against, rendered once (its 256 spp are most of their
// time).
const testing::TestRender& groundTruth(const Scene& scene) {
    static const testing::TestRender truth = renderGround(scene, TextureFilter::None, 256);
    return truth;
}

// RMSE of the albedo over the pixels the ground covers entirely in the ground truth and
// where the pixel filter (footprint, from the filtered render's layer) spans at least
// `minPeriods` periods of the stripes.
double rmse(const testing::TestRender& img, const testing::TestRender& truth,
            const testing::TestRender& footprint, double F0, double minPeriods, int* count) {
    double sum = 0.0;
    int n = 0;
    for (int j = 0; j < kHeight; ++j) {
        for (int i = 0; i < kWidth; ++i) {
            if (truth.at(i, j, kAlpha) < 1.0f) continue;
            if (footprint.at(i, j, kFootprint) * F0 < minPeriods) continue;
            const double d = img.at(i, j, kAlbedoR) - truth.at(i, j, kAlbedoR);
            sum += d * d;
            ++n;
        }
    }
    *count = n;
    return std::sqrt(sum / std::max(n, 1));
}

TEST(RenderAliasing, FilteredOneSampleBeatsUnfilteredSixteenOnTheDefaultGround) {
    const Scene scene = defaultGround();
    ASSERT_EQ(scene.instances.size(), 1u);
    ASSERT_FALSE(scene.noises.empty());
    ASSERT_EQ(
        scene.materials[scene.meshes[scene.instances[0].mesh].material].baseColorTexture.noise, 0);
    const testing::TestRender& truth = groundTruth(scene);
    const testing::TestRender filtered1 = renderGround(scene, TextureFilter::Analytic, 1);
    const testing::TestRender unfiltered1 = renderGround(scene, TextureFilter::None, 1);
    const testing::TestRender unfiltered16 = renderGround(scene, TextureFilter::None, 16);
    // The one filtered sample through the pixel centre (FootprintMode::Split at 1 spp: no
    // jitter): the footprint alone then stands for the pixel filter, as DESIGN section 4 has it.
    const testing::TestRender centred1 =
        renderGround(scene, TextureFilter::Analytic, 1, FootprintMode::Split);
    const double F0 = scene.noises[0].definition().params.F0;
    // All of the ground, and the part toward the horizon where the pixel filter's sigma spans
    // at least half a stripe period (two pixel-filter sigmas, one pixel, a whole period: the
    // stripes are beyond twice the Nyquist frequency there and alias into moire). Nearer,
    // where the stripes are resolved, one filtered sample still lands at a random offset
    // from the pixel centre (the render's default: silhouettes need the jitter) and is no
    // better than one unfiltered sample, while 16 samples average their offsets out: there
    // 16 spp wins, as it should.
    int nAll = 0, nFar = 0;
    const double allFiltered1 = rmse(filtered1, truth, filtered1, F0, 0.0, &nAll);
    const double allUnfiltered1 = rmse(unfiltered1, truth, filtered1, F0, 0.0, &nAll);
    const double allUnfiltered16 = rmse(unfiltered16, truth, filtered1, F0, 0.0, &nAll);
    const double farFiltered1 = rmse(filtered1, truth, filtered1, F0, 0.5, &nFar);
    const double farUnfiltered1 = rmse(unfiltered1, truth, filtered1, F0, 0.5, &nFar);
    const double farUnfiltered16 = rmse(unfiltered16, truth, filtered1, F0, 0.5, &nFar);
    const double allCentred1 = rmse(centred1, truth, filtered1, F0, 0.0, &nAll);
    const double farCentred1 = rmse(centred1, truth, filtered1, F0, 0.5, &nFar);
    std::printf(
        "[ aliasing ] %dx%d, RMSE of the albedo against unfiltered 256 spp\n"
        "[ aliasing ] whole ground (%d px): filtered 1 spp %.5f, unfiltered 1 spp %.5f, "
        "unfiltered 16 spp %.5f\n"
        "[ aliasing ] footprint >= 0.5 periods (%d px): filtered 1 spp %.5f, unfiltered 1 spp "
        "%.5f, unfiltered 16 spp %.5f\n"
        "[ aliasing ] filtered 1 spp through the pixel centre: whole ground %.5f, footprint >= "
        "0.5 periods %.5f\n",
        kWidth, kHeight, nAll, allFiltered1, allUnfiltered1, allUnfiltered16, nFar, farFiltered1,
        farUnfiltered1, farUnfiltered16, allCentred1, farCentred1);
    EXPECT_GT(nAll, kWidth * kHeight / 3);  // the ground fills most of the view
    EXPECT_GT(nFar, nAll / 4);
    EXPECT_LT(farFiltered1, farUnfiltered16);
    EXPECT_LT(farFiltered1, 0.25 * farUnfiltered1);
    EXPECT_LT(allFiltered1, 0.5 * allUnfiltered1);
    // Through the pixel centre the filtered sample is the pixel-filtered texture itself: it
    // beats 16 unfiltered samples everywhere, down to about the ground truth's own noise
    // (256 samples leave about 1/16 of the unfiltered 1-spp error, 0.005 here).
    EXPECT_LT(allCentred1, 0.5 * allUnfiltered16);
    EXPECT_LT(farCentred1, 0.5 * farUnfiltered16);
    // The texture has contrast to alias with: unfiltered single samples are far off.
    EXPECT_GT(farUnfiltered1, 0.05);
}

TEST(RenderAliasing, FilteredSamplesReadThePixelCentreAtAnySampleCount) {
    // With FootprintMode::PixelCentre every sample reads the filtered texture where the ray
    // through the pixel centre meets its hit's tangent plane, with that ray's footprint: on the
    // planar ground that is exactly the pixel centre's lookup, so 16 jittered samples read what
    // one reads, up to float rounding (and the first-order fallback for the rare sample whose
    // centre ray misses the plane).
    const Scene scene = defaultGround();
    const testing::TestRender& truth = groundTruth(scene);
    const testing::TestRender f1 = renderGround(scene, TextureFilter::Analytic, 1);
    const testing::TestRender f4 = renderGround(scene, TextureFilter::Analytic, 4);
    const testing::TestRender f16 = renderGround(scene, TextureFilter::Analytic, 16);
    // The former split of the pixel filter, whose error grew with the sample count.
    const testing::TestRender s16 =
        renderGround(scene, TextureFilter::Analytic, 16, FootprintMode::Split);
    double worst = 0.0, sum = 0.0;
    int n = 0;
    for (int j = 0; j < kHeight; ++j) {
        for (int i = 0; i < kWidth; ++i) {
            if (truth.at(i, j, kAlpha) < 1.0f) continue;
            const double d = std::abs(f16.at(i, j, kAlbedoR) - f1.at(i, j, kAlbedoR));
            worst = std::max(worst, d);
            sum += d * d;
            ++n;
        }
    }
    const double rms = std::sqrt(sum / std::max(n, 1));
    const double F0 = scene.noises[0].definition().params.F0;
    int count = 0;
    const double e1 = rmse(f1, truth, f1, F0, 0.0, &count);
    const double e4 = rmse(f4, truth, f1, F0, 0.0, &count);
    const double e16 = rmse(f16, truth, f1, F0, 0.0, &count);
    const double split16 = rmse(s16, truth, f1, F0, 0.0, &count);
    std::printf(
        "[ aliasing ] filtered 16 spp vs 1 spp per pixel (%d px): RMS %.5f, worst %.5f\n"
        "[ aliasing ] filtered RMSE vs truth: 1 spp %.5f, 4 spp %.5f, 16 spp %.5f "
        "(split 16 spp %.5f)\n",
        n, rms, worst, e1, e4, e16, split16);
    EXPECT_GT(n, kWidth * kHeight / 3);
    // The stripes span 0.08 to 1 in albedo (measured: RMS 1.4e-4, worst 1.5e-3 on this scene;
    // the first-order move alone gave 2.0e-3 and 2.5e-2).
    EXPECT_LT(rms, 1e-3);
    EXPECT_LT(worst, 1e-2);
    // More samples never make the filtered texture worse (the ground truth's own noise, about
    // 0.003 here, is the floor all three sit on).
    EXPECT_LE(e4, e1 * 1.02);
    EXPECT_LE(e16, e1 * 1.02);
    EXPECT_LT(e16, split16);
}

}  // namespace
}  // namespace gabortrace
