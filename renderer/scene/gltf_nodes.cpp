// The glTF node hierarchy: checked to be a forest, walked from the chosen scene's roots
// (iteratively, so deep chains cannot exhaust the stack), giving mesh instances, cameras
// (KHR camera nodes) and KHR_lights_punctual lights their world transforms.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>

#include "gltf_internal.h"

namespace gabortrace::gltf {
namespace {

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

// Within the range rays can be traced in (kMaxWorldCoordinate).
bool inWorldRange(const glm::vec3& p) {
    for (int k = 0; k < 3; ++k)
        if (!(std::abs(p[k]) <= kMaxWorldCoordinate)) return false;
    return true;
}

void checkWorldPosition(const Context& ctx, const glm::vec3& p, const std::string& field,
                        std::string_view what) {
    if (!inWorldRange(p))
        ctx.fail(field, fmt::format("{} lies at ({:g}, {:g}, {:g}), beyond the +-{:g} a scene may "
                                    "span",
                                    what, p.x, p.y, p.z, kMaxWorldCoordinate));
}

// Finite vertices under a finite transform can still land out of range (1e30 x 1e30).
void extendWorldBounds(const Context& ctx, const std::vector<glm::vec3>& positions,
                       const glm::mat4& world, const std::string& field, Bounds& bounds) {
    for (std::size_t v = 0; v < positions.size(); ++v) {
        const glm::vec3 p(world * glm::vec4(positions[v], 1.0f));
        if (!inWorldRange(p))
            ctx.fail(field, fmt::format("vertex {} of its mesh lands at ({:g}, {:g}, {:g}) in the "
                                        "world, beyond the +-{:g} a scene may span",
                                        v, p.x, p.y, p.z, kMaxWorldCoordinate));
        bounds.extend(p);
    }
}

double finiteValue(const Context& ctx, double v, const std::string& field) {
    if (!std::isfinite(v)) ctx.fail(field, "is not a finite number");
    return v;
}

// A number stored as float: a double beyond float's range would convert to infinity (and is
// undefined behaviour to convert at all).
float floatValue(const Context& ctx, double v, const std::string& field) {
    if (!(std::abs(finiteValue(ctx, v, field)) <= std::numeric_limits<float>::max()))
        ctx.fail(field, fmt::format("{:g} overflows a float", v));
    return static_cast<float>(v);
}

NodePose restPose(const Context& ctx, const tinygltf::Node& node, const std::string& p) {
    NodePose pose;
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16) ctx.fail(p + ".matrix", "expected 16 numbers");
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                pose.matrix[c][r] = floatValue(
                    ctx, node.matrix[static_cast<std::size_t>(4 * c + r)], p + ".matrix");
        pose.hasMatrix = true;
    }
    if (!node.translation.empty()) {
        if (node.translation.size() != 3) ctx.fail(p + ".translation", "expected 3 numbers");
        for (int k = 0; k < 3; ++k)
            pose.translation[k] =
                floatValue(ctx, node.translation[static_cast<size_t>(k)], p + ".translation");
    }
    if (!node.scale.empty()) {
        if (node.scale.size() != 3) ctx.fail(p + ".scale", "expected 3 numbers");
        for (int k = 0; k < 3; ++k)
            pose.scale[k] = floatValue(ctx, node.scale[static_cast<size_t>(k)], p + ".scale");
    }
    if (!node.rotation.empty()) {
        if (node.rotation.size() != 4) ctx.fail(p + ".rotation", "expected 4 numbers");
        double r[4];
        for (int k = 0; k < 4; ++k)
            r[k] = finiteValue(ctx, node.rotation[static_cast<size_t>(k)], p + ".rotation");
        const double len = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
        if (!(len > 1e-6))
            ctx.fail(p + ".rotation", "is not a unit quaternion (its length is 0)");
        // glTF stores (x, y, z, w); glm's constructor takes w first. Exporters write
        // quaternions rounded to float, so renormalise.
        pose.rotation = glm::quat(static_cast<float>(r[3] / len), static_cast<float>(r[0] / len),
                                  static_cast<float>(r[1] / len), static_cast<float>(r[2] / len));
    }
    for (double w : node.weights) pose.weights.push_back(floatValue(ctx, w, p + ".weights"));
    return pose;
}

std::string nodeName(const tinygltf::Model& model, int i) {
    const std::string& name = model.nodes[static_cast<std::size_t>(i)].name;
    return name.empty() ? fmt::format("nodes[{}]", i) : name;
}

// Parent of every node (-1 for roots), after checking that no node has two parents.
std::vector<int> parents(const Context& ctx, const tinygltf::Model& model) {
    std::vector<int> parent(model.nodes.size(), -1);
    for (std::size_t i = 0; i < model.nodes.size(); ++i) {
        for (int c : model.nodes[i].children) {
            if (c < 0 || static_cast<std::size_t>(c) >= model.nodes.size())
                ctx.fail(fmt::format("nodes[{}].children", i),
                         fmt::format("index {} out of range ({} nodes)", c, model.nodes.size()));
            if (static_cast<std::size_t>(c) == i)
                ctx.fail(fmt::format("nodes[{}].children", i),
                         fmt::format("nodes[{}] is its own child (a cycle)", c));
            int& p = parent[static_cast<std::size_t>(c)];
            if (p != -1)
                ctx.fail(fmt::format("nodes[{}].children", i),
                         fmt::format("nodes[{}] is already a child of nodes[{}]: the node "
                                     "hierarchy must be a forest",
                                     c, p));
            p = static_cast<int>(i);
        }
    }
    return parent;
}

// With at most one parent each, a node unreachable from the roots lies on or under a
// cycle; walking up its parents finds the cycle, which is reported parent to child.
void checkAcyclic(const Context& ctx, const tinygltf::Model& model,
                  const std::vector<int>& parent) {
    const std::size_t n = model.nodes.size();
    std::vector<std::uint8_t> reached(n, 0);
    std::vector<int> stack;
    for (std::size_t i = 0; i < n; ++i)
        if (parent[i] == -1) stack.push_back(static_cast<int>(i));
    while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        reached[static_cast<std::size_t>(i)] = 1;
        for (int c : model.nodes[static_cast<std::size_t>(i)].children) stack.push_back(c);
    }
    for (std::size_t start = 0; start < n; ++start) {
        if (reached[start]) continue;
        std::vector<int> walk;
        std::vector<std::uint8_t> onWalk(n, 0);
        int u = static_cast<int>(start);
        while (!onWalk[static_cast<std::size_t>(u)]) {
            onWalk[static_cast<std::size_t>(u)] = 1;
            walk.push_back(u);
            u = parent[static_cast<std::size_t>(u)];
        }
        // u is the first node seen twice: the cycle is walk from u onward, child to parent.
        std::vector<int> cycle(std::find(walk.begin(), walk.end(), u), walk.end());
        std::reverse(cycle.begin(), cycle.end());
        std::string path;
        for (int c : cycle) path += fmt::format("nodes[{}] -> ", c);
        path += fmt::format("nodes[{}]", cycle.front());
        ctx.fail(fmt::format("nodes[{}].children", cycle.back()),
                 fmt::format("the node hierarchy has a cycle: {}", path));
    }
}

// The roots to instantiate: the default scene's, else scene 0's, else every root node.
std::vector<int> sceneRoots(const Context& ctx, const tinygltf::Model& model,
                            const std::vector<int>& parent) {
    int chosen = model.defaultScene;
    if (chosen >= 0 && static_cast<std::size_t>(chosen) >= model.scenes.size())
        ctx.fail("scene", fmt::format("index {} out of range ({} scenes)", chosen,
                                      model.scenes.size()));
    if (chosen < 0 && !model.scenes.empty()) chosen = 0;
    std::vector<int> roots;
    if (chosen < 0) {
        for (std::size_t i = 0; i < parent.size(); ++i)
            if (parent[i] == -1) roots.push_back(static_cast<int>(i));
        return roots;
    }
    const std::string field = fmt::format("scenes[{}].nodes", chosen);
    std::vector<std::uint8_t> listed(model.nodes.size(), 0);
    for (int r : model.scenes[static_cast<std::size_t>(chosen)].nodes) {
        if (r < 0 || static_cast<std::size_t>(r) >= model.nodes.size())
            ctx.fail(field, fmt::format("index {} out of range ({} nodes)", r, model.nodes.size()));
        if (parent[static_cast<std::size_t>(r)] != -1)
            ctx.fail(field, fmt::format("nodes[{}] is not a root node (it is a child of nodes[{}])",
                                        r, parent[static_cast<std::size_t>(r)]));
        if (listed[static_cast<std::size_t>(r)])
            ctx.fail(field, fmt::format("nodes[{}] is listed twice", r));
        listed[static_cast<std::size_t>(r)] = 1;
        roots.push_back(r);
    }
    return roots;
}

// zfar is not used (rays go to infinity), but one at or before znear says the file meant
// something else, and a render that shows nothing nearer than znear may come out blank.
void warnIfZfarBeforeZnear(Context& ctx, const std::string& field, double zfar, double znear) {
    if (zfar <= znear)
        ctx.warnOnce("zfar:" + field,
                     fmt::format("{}: zfar {} is not beyond znear {}; gabortrace ignores zfar and "
                                 "shows everything beyond znear",
                                 field, zfar, znear));
}

Camera makeCamera(Context& ctx, const tinygltf::Model& model, int index, int node,
                  const glm::mat4& world) {
    const tinygltf::Camera& c = model.cameras[static_cast<std::size_t>(index)];
    const std::string field = fmt::format("cameras[{}]", index);
    Camera out;
    out.name = !c.name.empty() ? c.name : nodeName(model, node);
    if (c.type == "perspective") {
        const auto& p = c.perspective;
        const std::string pf = field + ".perspective";
        out.type = Camera::Type::Perspective;
        const double yfov = finiteValue(ctx, p.yfov, pf + ".yfov");
        if (!(yfov > 0.0 && yfov < std::numbers::pi))
            ctx.fail(pf + ".yfov", fmt::format("{} is outside (0, pi)", yfov));
        const double aspect = floatValue(ctx, p.aspectRatio, pf + ".aspectRatio");
        if (aspect < 0.0) ctx.fail(pf + ".aspectRatio", "is negative");
        const double znear = floatValue(ctx, p.znear, pf + ".znear");
        if (!(znear > 0.0)) ctx.fail(pf + ".znear", fmt::format("{} is not positive", znear));
        if (p.zfar > 0.0) warnIfZfarBeforeZnear(ctx, pf, p.zfar, znear);  // 0: infinite
        out.yfov = static_cast<float>(yfov);
        out.aspectRatio = static_cast<float>(aspect);
        out.znear = static_cast<float>(znear);
    } else {
        const auto& o = c.orthographic;
        const std::string of = field + ".orthographic";
        out.type = Camera::Type::Orthographic;
        const double xmag = floatValue(ctx, o.xmag, of + ".xmag");
        const double ymag = floatValue(ctx, o.ymag, of + ".ymag");
        if (xmag == 0.0) ctx.fail(of + ".xmag", "is zero");
        if (ymag == 0.0) ctx.fail(of + ".ymag", "is zero");
        const double znear = floatValue(ctx, o.znear, of + ".znear");
        if (znear < 0.0) ctx.fail(of + ".znear", "is negative");
        warnIfZfarBeforeZnear(ctx, of, o.zfar, znear);
        out.xmag = static_cast<float>(std::abs(xmag));
        out.ymag = static_cast<float>(std::abs(ymag));
        out.znear = static_cast<float>(znear);
    }
    // Cameras ignore scale: orthonormalise the node's axes (keeping -Z as the view axis).
    const glm::vec3 back = glm::vec3(world[2]), up = glm::vec3(world[1]);
    const glm::vec3 z = glm::normalize(back);
    const glm::vec3 x = glm::normalize(glm::cross(up, z));
    if (!(glm::length(back) > 0.0f) || !std::isfinite(x.x) || !std::isfinite(z.x))
        ctx.fail(fmt::format("nodes[{}]", node), "camera node has a degenerate transform");
    out.cameraToWorld = glm::mat4(glm::vec4(x, 0.0f), glm::vec4(glm::cross(z, x), 0.0f),
                                  glm::vec4(z, 0.0f), world[3]);
    return out;
}

Light makeLight(const Context& ctx, const tinygltf::Model& model, int index, int node,
                const glm::mat4& world) {
    const tinygltf::Light& l = model.lights[static_cast<std::size_t>(index)];
    const std::string field = fmt::format("extensions.KHR_lights_punctual.lights[{}]", index);
    Light out;
    out.name = !l.name.empty() ? l.name : fmt::format("lights[{}]", index);
    if (l.type == "point")
        out.type = Light::Type::Point;
    else if (l.type == "spot")
        out.type = Light::Type::Spot;
    else if (l.type == "directional")
        out.type = Light::Type::Directional;
    else
        ctx.fail(field + ".type", fmt::format("'{}' is not point, spot or directional", l.type));
    if (!l.color.empty()) {
        if (l.color.size() != 3) ctx.fail(field + ".color", "expected 3 numbers");
        for (int k = 0; k < 3; ++k) {
            const double v = floatValue(ctx, l.color[static_cast<size_t>(k)], field + ".color");
            if (v < 0.0) ctx.fail(field + ".color", "has a negative component");
            out.color[k] = static_cast<float>(v);
        }
    }
    const double intensity = floatValue(ctx, l.intensity, field + ".intensity");
    if (intensity < 0.0) ctx.fail(field + ".intensity", "is negative");
    out.intensity = static_cast<float>(intensity);
    const double range = floatValue(ctx, l.range, field + ".range");
    if (range < 0.0) ctx.fail(field + ".range", "is negative");
    out.range = static_cast<float>(range);
    if (out.type == Light::Type::Spot) {
        const double inner =
            finiteValue(ctx, l.spot.innerConeAngle, field + ".spot.innerConeAngle");
        const double outer =
            finiteValue(ctx, l.spot.outerConeAngle, field + ".spot.outerConeAngle");
        if (!(inner >= 0.0 && inner < outer && outer <= std::numbers::pi / 2 + 1e-6))
            ctx.fail(field + ".spot",
                     fmt::format("cone angles inner {} and outer {} are not 0 <= inner < outer "
                                 "<= pi/2",
                                 inner, outer));
        out.innerConeAngle = static_cast<float>(inner);
        out.outerConeAngle = static_cast<float>(outer);
    }
    out.position = glm::vec3(world[3]);
    const glm::vec3 dir = glm::mat3(world) * glm::vec3(0.0f, 0.0f, -1.0f);
    const float len = glm::length(dir);
    if (out.type != Light::Type::Point && !(len > 0.0f && std::isfinite(len)))
        ctx.fail(fmt::format("nodes[{}]", node), "light node has a degenerate transform");
    if (len > 0.0f && std::isfinite(len)) out.direction = dir / len;
    return out;
}

}  // namespace

std::vector<NodePose> restPoses(const Context& ctx, const tinygltf::Model& model) {
    std::vector<NodePose> poses;
    poses.reserve(model.nodes.size());
    for (std::size_t i = 0; i < model.nodes.size(); ++i)
        poses.push_back(restPose(ctx, model.nodes[i], fmt::format("nodes[{}]", i)));
    return poses;
}

void placeNodes(Context& ctx, const tinygltf::Model& model, LoadedMeshes& meshes,
                const std::vector<NodePose>& poses, Scene& scene) {
    const std::vector<int> parent = parents(ctx, model);
    checkAcyclic(ctx, model, parent);
    const std::vector<int> roots = sceneRoots(ctx, model, parent);
    const auto& meshPrimitives = meshes.primitives;

    // World transforms of every node, parents first: skin joints may lie outside the
    // chosen scene. Non-finite ones fail only where they are used.
    std::vector<glm::mat4> world(model.nodes.size(), glm::mat4(1.0f));
    {
        std::vector<int> stack;
        for (std::size_t i = 0; i < parent.size(); ++i)
            if (parent[i] == -1) stack.push_back(static_cast<int>(i));
        while (!stack.empty()) {
            const int i = stack.back();
            stack.pop_back();
            const int p = parent[static_cast<std::size_t>(i)];
            const glm::mat4 parentWorld = p < 0 ? glm::mat4(1.0f) : world[static_cast<size_t>(p)];
            world[static_cast<std::size_t>(i)] = parentWorld * poses[static_cast<size_t>(i)].local();
            for (int c : model.nodes[static_cast<std::size_t>(i)].children) stack.push_back(c);
        }
    }

    // The chosen scene's nodes, depth-first in file order: children pushed in reverse so
    // they pop in order.
    std::vector<int> order;
    {
        std::vector<int> stack(roots.rbegin(), roots.rend());
        while (!stack.empty()) {
            const int i = stack.back();
            stack.pop_back();
            order.push_back(i);
            const auto& children = model.nodes[static_cast<std::size_t>(i)].children;
            for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back(*c);
        }
    }
    // A deformed mesh that only one node shows is posed in place; otherwise each node gets
    // its own posed copy and the file's mesh stays as it is.
    std::vector<int> uses(model.meshes.size(), 0);
    for (int i : order)
        if (const int m = model.nodes[static_cast<std::size_t>(i)].mesh;
            m >= 0 && static_cast<std::size_t>(m) < uses.size())
            ++uses[static_cast<std::size_t>(m)];
    std::vector<std::vector<glm::mat4>> skinJoints(model.skins.size());
    std::vector<std::uint8_t> skinDone(model.skins.size(), 0);

    struct PlacedCamera {
        int camera;
        Camera value;
    };
    std::vector<PlacedCamera> cameras;

    for (const int i : order) {
        const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(i)];
        const std::string field = fmt::format("nodes[{}]", i);
        const glm::mat4& nodeWorld = world[static_cast<std::size_t>(i)];
        if (!finite(nodeWorld)) ctx.fail(field, "world transform overflows to non-finite values");

        if (node.mesh >= 0) {
            if (static_cast<std::size_t>(node.mesh) >= meshPrimitives.size())
                ctx.fail(field + ".mesh", fmt::format("index {} out of range ({} meshes)",
                                                      node.mesh, meshPrimitives.size()));
            const auto mesh = static_cast<std::size_t>(node.mesh);
            const NodePose& pose = poses[static_cast<std::size_t>(i)];
            const std::vector<float>& defaults = meshes.defaultWeights[mesh];
            if (!pose.weights.empty() && pose.weights.size() != defaults.size())
                ctx.fail(field + ".weights",
                         fmt::format("has {} weights for the {} morph targets of meshes[{}]",
                                     pose.weights.size(), defaults.size(), node.mesh));
            const std::vector<float>& weights = pose.weights.empty() ? defaults : pose.weights;
            const bool morphed = std::any_of(weights.begin(), weights.end(),
                                             [](float w) { return w != 0.0f; });
            const bool skinned = node.skin >= 0;
            if (skinned && !skinDone[static_cast<std::size_t>(node.skin)]) {
                if (static_cast<std::size_t>(node.skin) >= model.skins.size())
                    ctx.fail(field + ".skin", fmt::format("index {} out of range ({} skins)",
                                                          node.skin, model.skins.size()));
                skinJoints[static_cast<std::size_t>(node.skin)] =
                    jointMatrices(ctx, model, node.skin, world);
                skinDone[static_cast<std::size_t>(node.skin)] = 1;
            }
            static const std::vector<glm::mat4> kNoJoints;
            const auto& joints = skinned ? skinJoints[static_cast<std::size_t>(node.skin)]
                                         : kNoJoints;
            for (int m : meshPrimitives[mesh]) {
                const auto& deformable = meshes.deformable[mesh];
                const auto d = std::find_if(deformable.begin(), deformable.end(),
                                            [&](const DeformablePrimitive& p) {
                                                return p.sceneMesh == m;
                                            });
                const bool skinThis = skinned && d != deformable.end() && d->influenceSets > 0;
                int shown = m;
                if (d != deformable.end() && (morphed || skinThis)) {
                    Mesh posed = poseMesh(ctx, *d, weights, skinThis ? joints : kNoJoints, field);
                    if (uses[mesh] == 1) {
                        scene.meshes[static_cast<std::size_t>(m)] = std::move(posed);
                    } else {
                        scene.meshes.push_back(std::move(posed));
                        shown = static_cast<int>(scene.meshes.size() - 1);
                    }
                }
                // A skinned mesh's vertices are placed by its joints alone: the glTF
                // specification has the node's own transform ignored.
                const glm::mat4 objectToWorld = skinThis ? glm::mat4(1.0f) : nodeWorld;
                // A zero scale is glTF's way of hiding a subtree: such instances have no area.
                if (glm::determinant(glm::mat3(objectToWorld)) == 0.0f) continue;
                scene.instances.push_back(Instance{shown, objectToWorld, nodeName(model, i)});
                extendWorldBounds(ctx, scene.meshes[static_cast<std::size_t>(shown)].positions,
                                  objectToWorld, field, scene.worldBounds);
            }
        }
        if (node.camera >= 0) {
            if (static_cast<std::size_t>(node.camera) >= model.cameras.size())
                ctx.fail(field + ".camera", fmt::format("index {} out of range ({} cameras)",
                                                        node.camera, model.cameras.size()));
            checkWorldPosition(ctx, glm::vec3(nodeWorld[3]), field, "the camera");
            cameras.push_back({node.camera, makeCamera(ctx, model, node.camera, i, nodeWorld)});
        }
        if (const auto ext = node.extensions.find("KHR_lights_punctual");
            ext != node.extensions.end()) {
            const tinygltf::Value& v = ext->second;
            const std::string lf = field + ".extensions.KHR_lights_punctual.light";
            if (!v.IsObject() || !v.Get("light").IsInt()) ctx.fail(lf, "expected an integer");
            const int light = v.Get("light").GetNumberAsInt();
            if (light < 0 || static_cast<std::size_t>(light) >= model.lights.size())
                ctx.fail(lf, fmt::format("index {} out of range ({} lights)", light,
                                         model.lights.size()));
            checkWorldPosition(ctx, glm::vec3(nodeWorld[3]), field, "the light");
            scene.lights.push_back(makeLight(ctx, model, light, i, nodeWorld));
        }
    }

    const auto byIndex = [](const PlacedCamera& x, const PlacedCamera& y) {
        return x.camera < y.camera;
    };
    std::stable_sort(cameras.begin(), cameras.end(), byIndex);
    for (auto& c : cameras)
        scene.cameras.push_back(std::move(c.value));
}

}  // namespace gabortrace::gltf
