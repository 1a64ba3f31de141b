// Relief through the whole renderer: a plane whose normalTexture is a uv-space height noise,
// rendered to its first-hit normal layer. The mesh has no TANGENT, so the renderer must build
// the uv frame from dp/du (a mesh with relief but no normal map once got none, and rendered flat),
// and under --texture-filter analytic the far bumps are filtered flatter than the near ones.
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

}  // namespace
}  // namespace gabortrace
