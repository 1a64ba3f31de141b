// Relief through the whole renderer: a plane whose normalTexture is a uv-space height noise,
// rendered to its first-hit normal layer. The mesh has no TANGENT, so the renderer must build
// the uv frame from dp/du (a mesh with relief but no normal map once got none, and rendered flat),
// and under --texture-filter analytic the far bumps are filtered flatter than the near ones; and
// the beauty of a glossy bumpy plane under a uniform sky, filtered with the roughness transfer,
// has the unfiltered bumps' mean brightness toward the horizon (the bumps as a microsurface).
#include <gtest/gtest.h>

#include <cmath>

#include "render/film.h"
#include "render_test_scenes.h"
#include "texture/noise_texture.h"

namespace gabortrace {
namespace {

Scene reliefPlane() {
    Scene s;
    NoiseDefinition d;
    d.params.type = gabor::NoiseType::Isotropic;
    d.params.impulsesPerKernel = 16;
    d.uvToNoise = glm::mat3(40, 0, 0, 0, 40, 0, 0, 0, 1);  // 40 noise units per metre
    d.output.kind = NoiseOutput::Kind::Height;
    d.output.height = 1.0f;
    s.noises.emplace_back(d);
    const int m = testing::addMaterial(s, glm::vec3(0.5f), 0.0f, 0.5f);
    s.materials[m].normalTexture.noise = 0;
    testing::addInstance(s, testing::makePlane(60.0f, m));
    testing::computeBounds(s);
    return s;
}

// The spread of the normal's x component over rows [y0, y1) of the normal layer.
double normalSpread(const testing::TestRender& r, int y0, int y1) {
    const int nx = 7;  // Film::channelNames(): N.X
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < r.width; ++x) {
            const double v = r.at(x, y, nx);
            sum += v;
            sum2 += v * v;
            ++n;
        }
    }
    const double mean = sum / n;
    return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

TEST(RenderRelief, UvReliefBendsTheNormalsAndFilteringFlattensTheFarOnes) {
    ASSERT_EQ(Film::channelNames()[7], "N.X");
    const Scene scene = reliefPlane();
    const Camera camera = testing::lookAt({0.0f, 1.0f, 0.0f}, {0.0f, 0.6f, -4.0f}, 0.7f);
    RenderSettings settings;
    settings.width = 64;
    settings.height = 48;
    settings.spp = 1;
    settings.integrator = IntegratorKind::Normal;
    settings.threads = 1;
    MaterialOptions none, analytic;
    none.textureFilter = TextureFilter::None;
    const testing::TestRender u = testing::render(scene, std::nullopt, camera, settings, none);
    const testing::TestRender f = testing::render(scene, std::nullopt, camera, settings, analytic);
    // Near (bottom rows): bumped in both; far (just below the horizon): flattened by the filter.
    const double nearU = normalSpread(u, 40, 48), nearF = normalSpread(f, 40, 48);
    const double farU = normalSpread(u, 22, 26), farF = normalSpread(f, 22, 26);
    EXPECT_GT(nearU, 0.05);
    EXPECT_GT(nearF, 0.5 * nearU);
    EXPECT_GT(farU, 0.05);
    EXPECT_LT(farF, 0.5 * farU);
}

// scenes/relief.gltf's ground: a glossy dielectric (roughness 0.12, dark base) with bumps 5 cm
// across (F0 0.0625 at 320 noise units per metre), slopes' RMS about 0.17.
Scene glossyReliefPlane() {
    Scene s;
    NoiseDefinition d;
    d.params.type = gabor::NoiseType::Isotropic;
    d.params.a = 0.05f;
    d.params.F0 = 0.0625f;
    d.params.impulsesPerKernel = 32;
    d.uvToNoise = glm::mat3(320, 0, 0, 0, 320, 0, 0, 0, 1);
    d.output.kind = NoiseOutput::Kind::Height;
    d.output.height = 0.4f;
    s.noises.emplace_back(d);
    const int m = testing::addMaterial(s, glm::vec3(0.05f), 0.0f, 0.12f);
    s.materials[m].normalTexture.noise = 0;
    testing::addInstance(s, testing::makePlane(200.0f, m));
    testing::computeBounds(s);
    return s;
}

// The mean red radiance over the plane's pixels in rows [y0, y1).
double meanRed(const testing::TestRender& r, int y0, int y1) {
    double sum = 0.0;
    int n = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < r.width; ++x) {
            if (!(r.at(x, y, 3) > 0.999f)) continue;  // alpha: the plane, not the sky
            sum += r.at(x, y, 0);
            ++n;
        }
    }
    return n > 0 ? sum / n : 0.0;
}

TEST(RenderRelief, FilteredBumpsKeepTheUnfilteredMeanTowardTheHorizonUnderAUniformSky) {
    // Seen 1 to 6 degrees below the horizontal, a pixel covers hundreds of bumps: the filtered
    // render replaces them by the transferred lobe. When bumps only bent the shading normal
    // (an area mean of facets, none hiding another) and the transferred lobe was GGX, the
    // filtered far rows here were 46% darker than the unfiltered ones (ratio 0.54, the whole
    // plane 0.60); as a microsurface with the Beckmann share they agree within a few per cent.
    const Scene scene = glossyReliefPlane();
    const Camera camera = testing::lookAt({0.0f, 1.1f, 0.0f}, {0.0f, 0.75f, -10.0f}, 0.35f);
    RenderSettings settings;
    settings.width = 32;
    settings.height = 24;
    settings.threads = 1;
    MaterialOptions none, analytic;
    none.textureFilter = TextureFilter::None;
    const Environment sky = Environment::uniform(glm::vec3(1.0f));
    settings.spp = 256;
    const testing::TestRender u = testing::render(scene, sky, camera, settings, none);
    settings.spp = 16;
    const testing::TestRender f = testing::render(scene, sky, camera, settings, analytic);
    int ground = 0;  // the first row that is all plane
    while (ground < settings.height && meanRed(u, ground, ground + 1) == 0.0)
        ++ground;
    ASSERT_LT(ground, settings.height / 2);
    const int far = std::min(settings.height, ground + 6);
    const double farU = meanRed(u, ground, far), farF = meanRed(f, ground, far);
    const double allU = meanRed(u, ground, settings.height);
    const double allF = meanRed(f, ground, settings.height);
    EXPECT_GT(farU, 0.05);  // the sky's reflection at grazing angles
    EXPECT_NEAR(farF / farU, 1.0, 0.08);
    EXPECT_NEAR(allF / allU, 1.0, 0.08);
}

}  // namespace
}  // namespace gabortrace
