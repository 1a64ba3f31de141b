// Seam test renders: close views of a sphere's pole (surface noise) and of a cube's edge
// (sliced noise, the variant that is continuous across creases) on meshes without uv. Across
// the pole or the edge the image must vary no more than elsewhere: no discontinuity line and
// no pinch. The same measure on UV-mapped noise at the pole of a UV sphere does find its
// pinch, so the measure can fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "noise_test_scenes.h"
#include "render_test_scenes.h"
#include "texture/noise_texture.h"

namespace gabortrace {
namespace {

using testing::addInstance;

constexpr float kPi = 3.14159265f;

NoiseDefinition isotropicNoise(NoiseSpace space, float scale) {
    NoiseDefinition d;
    d.params.type = gabor::NoiseType::Isotropic;
    d.params.impulsesPerKernel = 16;
    d.params.F0 = 0.1;
    d.space = space;
    d.scale = scale;
    d.output.kind = NoiseOutput::Kind::Range;
    return d;
}

// A cube of half-size 1 with flat faces (4 vertices each) and no uv.
Mesh flatCube() {
    Mesh m;
    m.name = "cube";
    m.material = 0;
    const glm::vec3 normals[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                  {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    for (const glm::vec3& n : normals) {
        const glm::vec3 t = std::abs(n.y) > 0.5f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
        const glm::vec3 b = glm::cross(n, t);
        const auto base = static_cast<std::uint32_t>(m.positions.size());
        const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (const auto& c : corners) {
            m.positions.push_back(n + c[0] * t + c[1] * b);
            m.normals.push_back(n);
        }
        // Counter-clockwise seen from outside: (t, b, n) is right-handed.
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    return m;
}

struct AlbedoImage {
    std::vector<float> value;   // albedo red, the noise texel
    std::vector<bool> covered;  // fully on the object
    int width = 0, height = 0;
};

AlbedoImage renderAlbedo(const Scene& scene, const Camera& camera, TextureFilter filter,
                         int spp = 4) {
    const testing::TestRender r = test::renderAlbedo(scene, camera, 48, 48, spp, filter);
    AlbedoImage out;
    out.width = r.width;
    out.height = r.height;
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
            out.value.push_back(r.at(x, y, 0));
            out.covered.push_back(r.at(x, y, 3) > 0.999f);
        }
    return out;
}

// Mean pixel-to-pixel change |I(x+1, y) - I(x, y)| + |I(x, y+1) - I(x, y)| over the pixels of
// [x0, x1) x [y0, y1) whose neighbours are all on the object; -1 when there are too few.
double variation(const AlbedoImage& im, int x0, int x1, int y0, int y1) {
    double sum = 0.0;
    int n = 0;
    for (int y = std::max(y0, 0); y < std::min(y1, im.height - 1); ++y)
        for (int x = std::max(x0, 0); x < std::min(x1, im.width - 1); ++x) {
            const int i = y * im.width + x;
            if (!im.covered[i] || !im.covered[i + 1] || !im.covered[i + im.width]) continue;
            sum += std::abs(im.value[i + 1] - im.value[i]) +
                   std::abs(im.value[i + im.width] - im.value[i]);
            ++n;
        }
    return n >= (x1 - x0) * (y1 - y0) / 2 ? sum / n : -1.0;
}

// The variation of the window [x0, x1) x [y0, y1) and the largest variation of the other
// windows of the same size that tile the image without overlapping it.
struct Comparison {
    double window = 0.0, largestElsewhere = 0.0, medianElsewhere = 0.0;
};

Comparison compare(const AlbedoImage& im, int x0, int x1, int y0, int y1) {
    Comparison c;
    c.window = variation(im, x0, x1, y0, y1);
    const int w = x1 - x0, h = y1 - y0;
    std::vector<double> others;
    for (int ty = y0 % h; ty + h <= im.height; ty += h)
        for (int tx = x0 % w; tx + w <= im.width; tx += w) {
            if (tx == x0 && ty == y0) continue;
            const double v = variation(im, tx, tx + w, ty, ty + h);
            if (v >= 0.0) others.push_back(v);
        }
    if (others.empty()) return c;
    std::sort(others.begin(), others.end());
    c.largestElsewhere = others.back();
    c.medianElsewhere = others[others.size() / 2];
    return c;
}

// Mean |I(x + 1, y) - I(x, y)| over rows [y0, y1) where both pixels are on the object; -1 when
// fewer than half are.
double columnStep(const AlbedoImage& im, int x, int y0, int y1) {
    double sum = 0.0;
    int n = 0;
    for (int y = y0; y < y1; ++y) {
        const int i = y * im.width + x;
        if (!im.covered[i] || !im.covered[i + 1]) continue;
        sum += std::abs(im.value[i + 1] - im.value[i]);
        ++n;
    }
    return 2 * n >= y1 - y0 ? sum / n : -1.0;
}

// Mean |I(x, y + 1) - I(x, y)| over columns [x0, x1), as columnStep.
double rowStep(const AlbedoImage& im, int y, int x0, int x1) {
    double sum = 0.0;
    int n = 0;
    for (int x = x0; x < x1; ++x) {
        const int i = y * im.width + x;
        if (!im.covered[i] || !im.covered[i + im.width]) continue;
        sum += std::abs(im.value[i + im.width] - im.value[i]);
        ++n;
    }
    return 2 * n >= x1 - x0 ? sum / n : -1.0;
}

// The largest step between neighbouring rows (or columns) other than those of `skip` - 1 to
// `skip` + 1.
double largestRowStep(const AlbedoImage& im, int skip, int x0, int x1) {
    double m = 0.0;
    for (int y = 0; y + 1 < im.height; ++y)
        if (y < skip - 1 || y > skip + 1) m = std::max(m, rowStep(im, y, x0, x1));
    return m;
}

double largestColumnStep(const AlbedoImage& im, int skip, int y0, int y1) {
    double m = 0.0;
    for (int x = 0; x + 1 < im.width; ++x)
        if (x < skip - 1 || x > skip + 1) m = std::max(m, columnStep(im, x, y0, y1));
    return m;
}

// A unit sphere with its north pole turned toward the camera on +Z, seen from 1.3 away.
AlbedoImage spherePole(NoiseDefinition noise, bool keepUv, TextureFilter filter, int spp = 4) {
    Scene scene;
    scene.noises.emplace_back(noise);
    Material m;
    m.baseColorTexture.noise = 0;
    m.baseColorTexture.texCoord = 0;
    scene.materials.push_back(m);
    Mesh sphere = testing::makeSphere(1.0f, 96, 48, 0);
    if (!keepUv) sphere.texcoords[0].clear();
    addInstance(scene, std::move(sphere),
                glm::rotate(glm::mat4(1.0f), 0.5f * kPi, glm::vec3(1, 0, 0)));
    testing::computeBounds(scene);
    // From 5 units away with a narrow view, so the view's 0.7 units of surface are seen nearly
    // head-on everywhere (at most 21 degrees of slant): the image varies alike all over.
    return renderAlbedo(scene, testing::lookAt({0, 0, 6.0f}, {0, 0, 0}, 0.14f), filter, spp);
}

TEST(SurfaceNoiseSeams, NoPinchAtASpherePole) {
    // About 8 pixels per cycle at the pole: 0.1 cycles per noise unit, 0.7 units of surface
    // across the 48-pixel view.
    for (TextureFilter filter : {TextureFilter::None, TextureFilter::Analytic}) {
        SCOPED_TRACE(std::string(toString(filter)));
        const AlbedoImage im =
            spherePole(isotropicNoise(NoiseSpace::Surface, 115.0f), false, filter);
        // The pole projects to the image centre, the corner of pixels 23 and 24.
        const Comparison c = compare(im, 21, 27, 21, 27);
        ASSERT_GT(c.window, 0.0);
        EXPECT_LE(c.window, c.largestElsewhere)
            << "the pole varies more than any other part of the image";
        EXPECT_GT(c.window, 0.3 * c.medianElsewhere) << "the noise vanished at the pole";
    }
}

// Lines through the pole: where a frame built from a fixed axis turns around, and where a uv
// sphere has its u = 0 seam (toward +X, the image's right half, between rows 23 and 24). The
// noise is coarse (28 pixels per cycle) so a jump stands out from the pattern's own steps.
TEST(SurfaceNoiseSeams, NoLineThroughASpherePole) {
    const float scale = 30.0f;
    for (TextureFilter filter : {TextureFilter::None, TextureFilter::Analytic}) {
        SCOPED_TRACE(std::string(toString(filter)));
        const AlbedoImage im =
            spherePole(isotropicNoise(NoiseSpace::Surface, scale), false, filter);
        const double across = rowStep(im, 23, 26, 46);
        ASSERT_GT(across, 0.0);
        EXPECT_LE(across, largestRowStep(im, 23, 26, 46)) << "a line from the pole toward +X";
        const double down = columnStep(im, 23, 2, 46);
        EXPECT_LE(down, largestColumnStep(im, 23, 2, 46)) << "a line through the pole";
    }
    // The same measure finds the seam of uv-mapped noise on a uv sphere, so it can fail. The
    // seam's step is the difference of two unrelated noise values, whatever the noise's scale,
    // while the pattern's own steps shrink with a coarser noise: at half the surface noise's
    // frequency (56 pixels per cycle) the seam stands clear of them, and 16 samples keep the
    // rows' sampling noise (unfiltered uv noise aliases where u crowds at the pole) below it.
    const float uvScale = 0.5f * scale;
    NoiseDefinition uv = isotropicNoise(NoiseSpace::Uv, 1.0f);
    uv.uvToNoise[0][0] = uvScale * 2.0f * kPi;  // u spans the equator's 2 pi
    uv.uvToNoise[1][1] = uvScale * kPi;         // v the meridian's pi
    const AlbedoImage mapped = spherePole(uv, true, TextureFilter::None, 16);
    EXPECT_GT(rowStep(mapped, 23, 26, 46), largestRowStep(mapped, 23, 26, 46))
        << "the uv seam went unnoticed";
}

// A cube turned 45 degrees about Y: the edge between its +X and +Z faces points at the camera
// and projects between columns 23 and 24. The step across the edge, and the largest step
// between two other neighbouring columns on the faces (rows 10 to 38, the cube's middle).
struct EdgeSteps {
    double acrossEdge = 0.0, largestElsewhere = 0.0;
};

EdgeSteps cubeEdge(NoiseSpace space, TextureFilter filter) {
    Scene scene;
    scene.noises.emplace_back(isotropicNoise(space, 15.0f));
    Material m;
    m.baseColorTexture.noise = 0;
    scene.materials.push_back(m);
    addInstance(scene, flatCube(), glm::rotate(glm::mat4(1.0f), 0.25f * kPi, glm::vec3(0, 1, 0)));
    testing::computeBounds(scene);
    const AlbedoImage im =
        renderAlbedo(scene, testing::lookAt({0, 0, 3.4f}, {0, 0, 0}, 0.55f), filter);
    EdgeSteps out;
    out.acrossEdge = columnStep(im, 23, 10, 38);
    out.largestElsewhere = largestColumnStep(im, 23, 10, 38);

    return out;
}

TEST(SurfaceNoiseSeams, NoLineAlongACubeEdgeWithSlicedNoise) {
    for (TextureFilter filter : {TextureFilter::None, TextureFilter::Analytic}) {
        SCOPED_TRACE(std::string(toString(filter)));
        const EdgeSteps sliced = cubeEdge(NoiseSpace::Sliced, filter);
        ASSERT_GT(sliced.acrossEdge, 0.0);
        EXPECT_LE(sliced.acrossEdge, sliced.largestElsewhere) << "a line along the cube's edge";
        // Surface noise shows each face's own tangent-plane pattern (docs/surface-noise.md,
        // Creases): the same measure sees its jump at the edge, so it can fail.
        const EdgeSteps surface = cubeEdge(NoiseSpace::Surface, filter);
        EXPECT_GT(surface.acrossEdge, surface.largestElsewhere)
            << "the crease of surface noise went unnoticed";
    }
}

}  // namespace
}  // namespace gabortrace
