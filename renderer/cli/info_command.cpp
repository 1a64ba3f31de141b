// `gabortrace info SCENE`: what a glTF file holds and which of it gabortrace renders: its
// geometry, cameras, animations (for --animation), material variants (for --variant), the
// extensions it uses and which of them the loader ignores, and the loader's warnings.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "commands.h"
#include "scene/gltf_loader.h"
#include "scene_setup.h"

namespace gabortrace::cli {
namespace {

struct InfoOptions {
    std::string scene;
};

std::string quoted(const std::string& name) {
    return "'" + name + "'";
}

int runInfo(const InfoOptions& o) {
    const auto path = resolveScenePath(o.scene);
    const Scene scene = loadGltf(path);
    const SceneCatalogue& c = scene.catalogue;
    std::size_t triangles = 0;
    for (const Instance& i : scene.instances)
        triangles += scene.meshes[static_cast<std::size_t>(i.mesh)].triangleCount();
    fmt::print("{}\n", path.string());
    fmt::print(
        "  geometry: {} meshes, {} instances, {} triangles placed, {} materials, {} "
        "textures, {} lights\n",
        scene.meshes.size(), scene.instances.size(), triangles, scene.materials.size(),
        scene.textures.size(), scene.lights.size());
    if (!scene.worldBounds.empty()) {
        const glm::vec3 lo = scene.worldBounds.lo, hi = scene.worldBounds.hi;
        fmt::print("  world bounds: ({:.4g}, {:.4g}, {:.4g}) to ({:.4g}, {:.4g}, {:.4g})\n", lo.x,
                   lo.y, lo.z, hi.x, hi.y, hi.z);
    }
    fmt::print("  cameras ({}):{}\n", scene.cameras.size(), scene.cameras.empty() ? " none" : "");
    for (std::size_t i = 0; i < scene.cameras.size(); ++i) {
        const Camera& cam = scene.cameras[i];
        fmt::print("    {} {} {}\n", i, quoted(cam.name),
                   cam.type == Camera::Type::Perspective
                       ? fmt::format("perspective, yfov {:.3g} rad", cam.yfov)
                       : fmt::format("orthographic, {:.3g} x {:.3g}", 2 * cam.xmag, 2 * cam.ymag));
    }
    fmt::print("  animations ({}):{}\n", c.animations.size(), c.animations.empty() ? " none" : "");
    for (std::size_t i = 0; i < c.animations.size(); ++i)
        fmt::print("    {} {} {:.3g} s, {} channels\n", i, quoted(c.animations[i].name),
                   c.animations[i].duration, c.animations[i].channels);
    fmt::print("  variants ({}):{}\n", c.variants.size(), c.variants.empty() ? " none" : "");
    for (std::size_t i = 0; i < c.variants.size(); ++i)
        fmt::print("    {} {}\n", i, quoted(c.variants[i]));
    std::string used, unsupported, fallback;
    const auto& supported = supportedGltfExtensions();
    const auto& fallbacks = gltfExtensionsReadThroughFallbacks();
    for (const std::string& e : c.extensionsUsed) {
        used += (used.empty() ? "" : ", ") + e;
        const bool required = std::find(c.extensionsRequired.begin(), c.extensionsRequired.end(),
                                        e) != c.extensionsRequired.end();
        if (required) used += " (required)";
        if (std::find(fallbacks.begin(), fallbacks.end(), e) != fallbacks.end())
            fallback += (fallback.empty() ? "" : ", ") + e;
        else if (std::find(supported.begin(), supported.end(), e) == supported.end())
            unsupported += (unsupported.empty() ? "" : ", ") + e;
    }
    fmt::print("  extensions used: {}\n", used.empty() ? "none" : used);
    if (!fallback.empty()) fmt::print("  read through their fallback: {}\n", fallback);
    fmt::print("  unsupported (ignored): {}\n", unsupported.empty() ? "none" : unsupported);
    fmt::print("  warnings ({}):{}\n", scene.warnings.size(),
               scene.warnings.empty() ? " none" : "");
    for (const std::string& w : scene.warnings)
        fmt::print("    {}\n", w);
    return 0;
}

}  // namespace

Runner registerInfoCommand(CLI::App& app) {
    auto o = std::make_shared<InfoOptions>();
    CLI::App* sub = app.add_subcommand(
        "info",
        "list a glTF file's cameras, animations, material variants and extensions "
        "(and which are unsupported)");
    sub->add_option("scene", o->scene, "a .gltf or .glb file (default: scenes/default.gltf)");
    return [o] { return runInfo(*o); };
}

}  // namespace gabortrace::cli
