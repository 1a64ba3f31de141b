// Ray differentials against finite differences of rays actually traced through the pixel
// offset by +1 (kept only where both rays hit the same triangle, so the surface is exactly
// planar between them and the only error is the first-order one of the differential).
#include "geometry/ray_differentials.h"

#include <cmath>
#include <functional>
#include <optional>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "geometry/camera.h"
#include "geometry/embree_scene.h"
#include "aliasing/plane_camera.h"
#include "geometry/surface.h"
#include "render_test_scenes.h"

namespace gabortrace {
namespace {

using testing::addInstance;
using testing::lookAt;
using testing::makePlane;
using testing::makeSphere;

float relErr(const glm::vec3& a, const glm::vec3& b) {
    return glm::length(a - b) / std::max(glm::length(b), 1e-20f);
}
float relErr(const glm::vec2& a, const glm::vec2& b) {
    return glm::length(a - b) / std::max(glm::length(b), 1e-20f);
}

// An axis-aligned box of half size `h` with its own four vertices per face; set 0 maps each
// face to a rotated, non-uniformly scaled square, set 1 to a shear of it.
Mesh makeBox(float h) {
    Mesh m;
    m.name = "box";
    const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int a = 0; a < 3; ++a) {
        for (float s : {-1.0f, 1.0f}) {
            const glm::vec3 n = s * axes[a];
            const glm::vec3 t = axes[(a + 1) % 3], b = s * axes[(a + 2) % 3];
            const std::uint32_t base = static_cast<std::uint32_t>(m.positions.size());
            const glm::vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
            for (const glm::vec2& c : corners) {
                m.positions.push_back(h * (n + c.x * t + c.y * b));
                m.normals.push_back(n);
                m.texcoords[0].push_back(
                    {0.5f + 0.8f * c.x + 0.3f * c.y, 0.5f - 0.2f * c.x + 1.5f * c.y});
                m.texcoords[1].push_back({2.0f * c.x + 0.7f * c.y, 0.4f * c.y});
            }
            m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        }
    }
    return m;
}

struct Traced {
    RayHit hit;
    SurfacePoint sp;
};

class Tracer {
public:
    explicit Tracer(const Scene& scene) : scene_(scene), embree_(scene), geometry_(scene) {}
    std::optional<Traced> trace(const glm::vec3& o, const glm::vec3& d, float tMin = 0.0f) const {
        Traced t;
        if (!embree_.intersect(o, d, tMin, 1e30f, 1, t.hit)) return std::nullopt;
        t.sp = geometry_.at(t.hit, d);
        return t;
    }
    std::optional<Traced> traceRay(const RayDifferential& r) const {
        const glm::vec3 o = r.origin;
        return trace(o, r.direction, 0.0f);
    }

private:
    const Scene& scene_;
    EmbreeScene embree_;
    SurfaceGeometry geometry_;
};

bool sameTriangle(const Traced& a, const Traced& b) {
    return a.hit.instance == b.hit.instance && a.hit.primitive == b.hit.primitive;
}

// Checks dp/dx, dp/dy and the uv Jacobian of every UV set at a grid of pixels; returns the
// number of pixels checked in both directions.
int checkCameraDifferentials(const Scene& scene, const Camera& camera, int width, int height,
                             float tolerance) {
    Tracer tracer(scene);
    int checked = 0;
    for (int j = 4; j < height; j += 9) {
        for (int i = 4; i < width; i += 9) {
            const glm::vec2 film(i + 0.5f, j + 0.5f);
            const RayDifferential ray = cameraRayDifferential(camera, width, height, film);
            const auto base = tracer.traceRay(ray);
            if (!base) continue;
            const TextureContext ctx = textureContext(scene, base->sp, ray);
            if (!ctx.hasDifferentials) continue;
            const glm::vec2 offsets[2] = {{1, 0}, {0, 1}};
            bool both = true;
            for (int k = 0; k < 2; ++k) {
                const RayDifferential r2 =
                    cameraRayDifferential(camera, width, height, film + offsets[k]);
                const auto near = tracer.traceRay(r2);
                if (!near || !sameTriangle(*base, *near)) {
                    both = false;
                    continue;
                }
                const glm::vec3 dp = near->sp.position - base->sp.position;
                const glm::vec3 dpd = k == 0 ? ctx.dpdx : ctx.dpdy;
                EXPECT_LT(relErr(dpd, dp), tolerance) << "pixel " << i << "," << j << " k " << k;
                const Mesh& mesh = scene.meshes[scene.instances[base->hit.instance].mesh];
                for (int set = 0; set < 2; ++set) {
                    if (mesh.texcoords[set].empty()) continue;
                    EXPECT_TRUE(ctx.jacobianValid[set]);
                    const glm::vec2 duv = near->sp.uv[set] - base->sp.uv[set];
                    EXPECT_LT(relErr(ctx.J[set][k], duv), tolerance)
                        << "pixel " << i << "," << j << " k " << k << " set " << set;
                }
            }
            if (both) ++checked;
        }
    }
    return checked;
}

TEST(RayDifferentials, CameraRaysMatchRenderCameraAndTheirDerivatives) {
    for (Camera::Type type : {Camera::Type::Perspective, Camera::Type::Orthographic}) {
        Camera cam = lookAt({1.0f, 2.0f, 5.0f}, {0.0f, 0.0f, 0.0f}, 0.7f);
        cam.type = type;
        cam.ymag = 1.5f;
        const int w = 160, h = 90;
        const RenderCamera rc(cam, w, h);
        for (glm::vec2 film :
             {glm::vec2(0.5f, 0.5f), glm::vec2(80.0f, 45.0f), glm::vec2(150.2f, 7.7f)}) {
            const RayDifferential rd = cameraRayDifferential(cam, w, h, film);
            const CameraRay r = rc.generateRay(film);
            EXPECT_LT(glm::length(rd.origin - r.origin), 1e-5f);
            EXPECT_LT(glm::length(rd.direction - r.direction), 1e-6f);
            // Central differences of RenderCamera's rays: second-order accurate.
            const float e = 0.01f;
            for (int k = 0; k < 2; ++k) {
                const glm::vec2 off = k == 0 ? glm::vec2(e, 0) : glm::vec2(0, e);
                const CameraRay a = rc.generateRay(film + off), b = rc.generateRay(film - off);
                const glm::vec3 dO = (a.origin - b.origin) / (2 * e);
                const glm::vec3 dD = (a.direction - b.direction) / (2 * e);
                EXPECT_LT(glm::length((k ? rd.dOdy : rd.dOdx) - dO),
                          1e-3f * std::max(1e-2f, glm::length(dO)) + 1e-5f);
                EXPECT_LT(glm::length((k ? rd.dDdy : rd.dDdx) - dD),
                          2e-3f * glm::length(dD) + 1e-6f);
            }
        }
    }
}

TEST(RayDifferentials, TiltedPlaneAgainstTracedNeighbours) {
    Scene scene;
    Mesh plane = makePlane(4.0f);
    plane.texcoords[1] = {{0, 0}, {0, 3}, {5, 3}, {5, 0}};
    addInstance(scene, plane,
                glm::rotate(glm::mat4(1.0f), 0.6f, glm::normalize(glm::vec3(1, 0, 0.3f))));
    testing::computeBounds(scene);
    const Camera cam = lookAt({0.5f, 2.0f, 4.0f}, {0.0f, 0.0f, 0.0f}, 0.6f);
    EXPECT_GT(checkCameraDifferentials(scene, cam, 256, 192, 0.02f), 100);
    Camera ortho = cam;
    ortho.type = Camera::Type::Orthographic;
    ortho.ymag = 2.0f;
    EXPECT_GT(checkCameraDifferentials(scene, ortho, 256, 192, 0.02f), 100);
}

TEST(RayDifferentials, SphereAgainstTracedNeighbours) {
    Scene scene;
    addInstance(scene, makeSphere(1.0f, 48, 24),
                glm::scale(glm::translate(glm::mat4(1.0f), {0.2f, 0.0f, 0.0f}),
                           {1.0f, 1.3f, 1.0f}));
    testing::computeBounds(scene);
    const Camera cam = lookAt({0.0f, 1.0f, 4.0f}, {0.0f, 0.0f, 0.0f}, 0.7f);
    EXPECT_GT(checkCameraDifferentials(scene, cam, 384, 384, 0.02f), 200);
}

TEST(RayDifferentials, TexturedBoxAgainstTracedNeighbours) {
    Scene scene;
    addInstance(scene, makeBox(1.0f),
                glm::rotate(glm::mat4(1.0f), 0.5f, glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f))));
    testing::computeBounds(scene);
    const Camera cam = lookAt({2.5f, 2.0f, 3.5f}, {0.0f, 0.0f, 0.0f}, 0.7f);
    EXPECT_GT(checkCameraDifferentials(scene, cam, 256, 256, 0.02f), 200);
}

// A camera ray reflected by a mirror (flat, or a smooth-normal sphere so the normal
// derivative matters) onto a wall: dp/dx on the wall against the traced neighbour.
void checkMirror(const Scene& scene, const Camera& cam, int width, int height, int minChecked,
                 std::uint32_t mirrorInstance, float eta) {
    Tracer tracer(scene);
    int checked = 0;
    for (int j = 2; j < height; j += 5) {
        for (int i = 2; i < width; i += 5) {
            const glm::vec2 film(i + 0.5f, j + 0.5f);
            auto follow = [&](const RayDifferential& r, Traced& first, Traced& second,
                              RayDifferential* transferred) -> bool {
                const auto a = tracer.traceRay(r);
                if (!a || a->hit.instance != mirrorInstance) return false;
                glm::vec3 d2;
                if (transferred) {
                    const TextureContext ctx = textureContext(scene, a->sp, r);
                    if (!ctx.hasDifferentials) return false;
                    if (eta == 0.0f) {
                        *transferred = reflectDifferential(r, ctx);
                    } else if (!refractDifferential(r, ctx, eta, *transferred)) {
                        return false;
                    }
                    d2 = transferred->direction;
                } else {
                    const glm::vec3 n = a->sp.shadingNormal;
                    d2 = eta == 0.0f ? glm::reflect(r.direction, n)
                                     : glm::refract(r.direction, n, eta);
                    if (glm::dot(d2, d2) == 0.0f) return false;
                    d2 = glm::normalize(d2);
                }
                const glm::vec3 o = offsetRayOrigin(a->sp.position, a->sp.geometricNormal, d2);
                const auto b = tracer.trace(o, d2);
                if (!b || b->hit.instance == mirrorInstance) return false;
                // Near the mirror's silhouette, or at grazing incidence on the wall, one pixel is
                // far outside the first-order regime (the footprint changes by more than itself
                // from one pixel to the next): keep to where a finite difference is a fair test.
                if (-glm::dot(r.direction, a->sp.shadingNormal) < 0.5f ||
                    -glm::dot(d2, b->sp.geometricNormal) < 0.3f) {
                    return false;
                }
                first = *a;
                second = *b;
                return true;
            };
            const RayDifferential ray = cameraRayDifferential(cam, width, height, film);
            Traced a0, b0;
            RayDifferential bounced;
            if (!follow(ray, a0, b0, &bounced)) continue;
            const TextureContext ctx2 = textureContext(scene, b0.sp, bounced);
            bool both = true;
            for (int k = 0; k < 2; ++k) {
                const RayDifferential r2 = cameraRayDifferential(
                    cam, width, height, film + (k == 0 ? glm::vec2(1, 0) : glm::vec2(0, 1)));
                Traced a1, b1;
                if (!follow(r2, a1, b1, nullptr) || !sameTriangle(a0, a1) ||
                    !sameTriangle(b0, b1)) {
                    both = false;
                    continue;
                }
                const glm::vec3 dp = b1.sp.position - b0.sp.position;
                EXPECT_LT(relErr(k == 0 ? ctx2.dpdx : ctx2.dpdy, dp), 0.05f)
                    << "pixel " << i << "," << j << " k " << k;
                EXPECT_LT(relErr(ctx2.J[0][k], b1.sp.uv[0] - b0.sp.uv[0]), 0.05f);
            }
            if (both) ++checked;
        }
    }
    EXPECT_GT(checked, minChecked);
}

Scene mirrorScene(Mesh mirror) {
    Scene scene;
    addInstance(scene, std::move(mirror));
    // A wall behind the camera's view, facing +Z, and one in front facing -Z.
    addInstance(scene, makePlane(20.0f),
                glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, 12.0f}) *
                    glm::rotate(glm::mat4(1.0f), -1.5707963f, glm::vec3(1, 0, 0)));
    addInstance(scene, makePlane(20.0f),
                glm::translate(glm::mat4(1.0f), {0.0f, 0.0f, -6.0f}) *
                    glm::rotate(glm::mat4(1.0f), 1.5707963f, glm::vec3(1, 0, 0)));
    addInstance(scene, makePlane(20.0f), glm::translate(glm::mat4(1.0f), {0.0f, -3.0f, 0.0f}));
    testing::computeBounds(scene);
    return scene;
}

TEST(RayDifferentials, FlatMirrorBounceAgainstTracedNeighbours) {
    const Scene scene = mirrorScene(makePlane(3.0f));
    const Camera cam = lookAt({0.0f, 2.0f, 5.0f}, {0.0f, 0.0f, 0.0f}, 0.6f);
    checkMirror(scene, cam, 128, 96, 100, 0, 0.0f);
}

TEST(RayDifferentials, CurvedMirrorBounceUsesTheNormalDerivative) {
    const Scene scene = mirrorScene(makeSphere(1.0f, 32, 16));
    const Camera cam = lookAt({0.0f, 0.5f, 4.0f}, {0.0f, 0.0f, 0.0f}, 0.6f);
    checkMirror(scene, cam, 512, 512, 100, 0, 0.0f);
}

TEST(RayDifferentials, FlatRefractionAgainstTracedNeighbours) {
    // A single refracting interface (air to glass) onto the floor below it.
    Scene scene = mirrorScene(makePlane(3.0f));
    const Camera cam = lookAt({0.0f, 2.0f, 5.0f}, {0.0f, 0.0f, 0.0f}, 0.6f);
    checkMirror(scene, cam, 128, 96, 100, 0, 1.0f / 1.5f);
}

TEST(RayDifferentials, TextureTransformMultipliesTheJacobian) {
    Scene a, b;
    Mesh plane = makePlane(2.0f);
    const float c = std::cos(0.7f), s = std::sin(0.7f);
    // KHR_texture_transform: T * R * S (offset, rotation, scale) as a glm column-major mat3.
    const glm::mat3 T(glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0.3f, -0.2f, 1));
    const glm::mat3 R(glm::vec3(c, -s, 0), glm::vec3(s, c, 0), glm::vec3(0, 0, 1));
    const glm::mat3 S(glm::vec3(2.5f, 0, 0), glm::vec3(0, 0.4f, 0), glm::vec3(0, 0, 1));
    const glm::mat3 M = T * R * S;
    Mesh transformed = plane;
    for (glm::vec2& uv : transformed.texcoords[0]) uv = glm::vec2(M * glm::vec3(uv, 1.0f));
    addInstance(a, plane);
    addInstance(b, transformed);
    const Camera cam = lookAt({0.3f, 1.5f, 2.5f}, {0.0f, 0.0f, 0.0f}, 0.7f);
    Tracer ta(a), tb(b);
    int checked = 0;
    for (glm::vec2 film : {glm::vec2(32, 32), glm::vec2(10, 50), glm::vec2(55, 20)}) {
        const RayDifferential r = cameraRayDifferential(cam, 64, 64, film);
        const auto ha = ta.traceRay(r), hb = tb.traceRay(r);
        ASSERT_TRUE(ha && hb);
        const TextureContext ca = textureContext(a, ha->sp, r), cb = textureContext(b, hb->sp, r);
        const glm::mat2 expected = transformJacobian(M, ca.J[0]);
        for (int k = 0; k < 2; ++k) {
            EXPECT_LT(relErr(cb.J[0][k], expected[k]), 1e-4f);
            // and the linear part is not the identity: the check can fail
            EXPECT_GT(relErr(ca.J[0][k], expected[k]), 0.1f);
        }
        ++checked;
    }
    EXPECT_EQ(checked, 3);
}

TEST(RayDifferentials, SamplesPerPixelScaling) {
    EXPECT_FLOAT_EQ(differentialScaleForSamples(1), 1.0f);
    EXPECT_FLOAT_EQ(differentialScaleForSamples(4), 0.5f);
    EXPECT_FLOAT_EQ(differentialScaleForSamples(16), 0.25f);
    EXPECT_FLOAT_EQ(differentialScaleForSamples(64), 0.125f);
    EXPECT_FLOAT_EQ(differentialScaleForSamples(4096), 0.125f);
    // The footprint scales linearly with the ray's differentials.
    Scene scene;
    addInstance(scene, makePlane(2.0f));
    const Camera cam = lookAt({0.3f, 1.5f, 2.5f}, {0.0f, 0.0f, 0.0f}, 0.7f);
    Tracer tracer(scene);
    RayDifferential r = cameraRayDifferential(cam, 64, 64, {30, 40});
    const auto h = tracer.traceRay(r);
    ASSERT_TRUE(h);
    const TextureContext full = textureContext(scene, h->sp, r);
    scaleDifferentials(r, differentialScaleForSamples(16));
    const TextureContext quarter = textureContext(scene, h->sp, r);
    EXPECT_LT(relErr(quarter.dpdx, 0.25f * full.dpdx), 1e-5f);
    EXPECT_LT(relErr(quarter.J[0][1], 0.25f * full.J[0][1]), 1e-5f);
    EXPECT_NEAR(footprintMajorAxis(quarter.J[0], 2.0f), 0.5f * footprintMajorAxis(full.J[0], 1.0f),
                1e-5f * footprintMajorAxis(full.J[0], 1.0f));
}

TEST(RayDifferentials, DegenerateUvGivesZeroJacobianAndNoNaN) {
    Scene scene;
    Mesh plane = makePlane(2.0f);
    plane.texcoords[0].assign(4, glm::vec2(0.25f, 0.75f));                  // a point
    plane.texcoords[1] = {{0, 0}, {1, 1}, {2, 2}, {3, 3}};                  // a line
    addInstance(scene, plane);
    const Camera cam = lookAt({0.3f, 1.5f, 2.5f}, {0.0f, 0.0f, 0.0f}, 0.7f);
    Tracer tracer(scene);
    for (glm::vec2 film : {glm::vec2(32, 32), glm::vec2(10, 50)}) {
        const RayDifferential r = cameraRayDifferential(cam, 64, 64, film);
        const auto h = tracer.traceRay(r);
        ASSERT_TRUE(h);
        const TextureContext ctx = textureContext(scene, h->sp, r);
        EXPECT_TRUE(ctx.hasDifferentials);
        for (int set = 0; set < 2; ++set) {
            EXPECT_FALSE(ctx.jacobianValid[set]);
            for (int k = 0; k < 2; ++k) {
                EXPECT_EQ(ctx.J[set][k], glm::vec2(0.0f));
            }
        }
        EXPECT_TRUE(std::isfinite(ctx.tangent.x) && std::isfinite(ctx.bitangent.z));
        EXPECT_TRUE(std::isfinite(footprintMajorAxis(ctx.J[0], 1.0f)));
    }
}

TEST(RayDifferentials, RoughBounceSpreadsByRoughness) {
    TextureContext ctx;
    ctx.dpdx = {0.01f, 0, 0};
    ctx.dpdy = {0, 0, 0.01f};
    const glm::vec3 d(0, 1, 0);
    const RayDifferential smooth = roughBounceDifferential(ctx, {0, 0, 0}, d, 0.002f, 0.0f);
    const RayDifferential rough = roughBounceDifferential(ctx, {0, 0, 0}, d, 0.002f, 0.5f);
    EXPECT_NEAR(glm::length(smooth.dDdx), 0.002f, 1e-7f);
    EXPECT_NEAR(glm::length(rough.dDdy), 0.252f, 1e-6f);
    EXPECT_NEAR(glm::dot(rough.dDdx, d), 0.0f, 1e-7f);
    EXPECT_EQ(rough.dOdx, ctx.dpdx);
}

}  // namespace
}  // namespace gabortrace

namespace gabortrace {
namespace {

// The renderer's J on the scene of `gabortrace plane` (a camera above y = 0, uv = noise
// coordinates) against PlaneCamera's closed form.
TEST(RayDifferentials, PlaneSceneMatchesTheClosedFormJacobian) {
    PlaneView view;  // defaults: height 1, pitch 8 degrees, fov 60, 256 x 144, scale 50
    const PlaneCamera closed(view);
    Scene scene;
    Mesh plane = makePlane(300.0f);
    for (std::size_t k = 0; k < plane.positions.size(); ++k) {
        plane.texcoords[0][k] =
            static_cast<float>(view.scale) * glm::vec2(plane.positions[k].x, plane.positions[k].z);
    }
    addInstance(scene, plane);
    testing::computeBounds(scene);
    const double p = view.pitchDegrees * 3.14159265358979 / 180.0;
    const float sp = static_cast<float>(std::sin(p)), cp = static_cast<float>(std::cos(p));
    Camera cam;
    // Image x is world +x and the view looks along +z pitched down (a mirrored frame, which
    // RenderCamera takes as given).
    cam.cameraToWorld = glm::mat4(glm::vec4(1, 0, 0, 0), glm::vec4(0, cp, sp, 0),
                                  glm::vec4(0, sp, -cp, 0),
                                  glm::vec4(0, static_cast<float>(view.height), 0, 1));
    const double aspect = static_cast<double>(view.width) / view.heightPixels;
    cam.yfov = static_cast<float>(
        2.0 * std::atan(std::tan(0.5 * view.fovDegrees * 3.14159265358979 / 180.0) / aspect));
    Tracer tracer(scene);
    int checked = 0;
    for (int j = static_cast<int>(closed.horizonRow()) + 8; j < view.heightPixels; j += 7) {
        for (int i = 3; i < view.width; i += 23) {
            const glm::vec2 film(i + 0.5f, j + 0.5f);
            const RayDifferential r =
                cameraRayDifferential(cam, view.width, view.heightPixels, film);
            const auto h = tracer.traceRay(r);
            ASSERT_TRUE(h) << i << "," << j;
            const TextureContext ctx = textureContext(scene, h->sp, r);
            const glm::dmat2 Jc = closed.jacobian(glm::dvec2(film));
            for (int k = 0; k < 2; ++k) {
                const glm::vec2 expected(Jc[k]);
                EXPECT_LT(relErr(ctx.J[0][k], expected), 1e-3f)
                    << "pixel " << i << "," << j << " column " << k;
            }
            ++checked;
        }
    }
    EXPECT_GT(checked, 50);
}

}  // namespace
}  // namespace gabortrace
