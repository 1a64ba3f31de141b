// loadGltf: the container and JSON checks, tinygltf's parse, then the conversion stages
// (images, textures, materials, meshes, nodes) into a Scene.
#include "scene/gltf_loader.h"

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "gltf_internal.h"
#include "gltf_noise_extension.h"

namespace gabortrace {
namespace gltf {

void Context::fail(std::string_view field, std::string_view problem) const {
    if (field.empty()) throw SceneError(fmt::format("{}: {}", file_, problem));
    throw SceneError(fmt::format("{}: {}: {}", file_, field, problem));
}

void Context::warn(std::string_view message) {
    warnings_->push_back(fmt::format("{}: {}", file_, message));
}

void Context::warnOnce(std::string_view key, std::string_view message) {
    if (warnedKeys_.insert(std::string(key)).second) warn(message);
}

namespace {

// tinygltf reports problems as newline-separated text; its first line, kept short, is
// the one line a SceneError may carry.
std::string firstLine(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (line.empty()) continue;
        if (line.size() > 200) line = line.substr(0, 197) + "...";
        return line;
    }
    return "unknown error";
}

tinygltf::Model parseWithTinygltf(Context& ctx, const FileContents& contents,
                                  const GltfLoadOptions& options) {
    tinygltf::TinyGLTF parser;
    parser.SetImageLoader(imageDecoder(), const_cast<GltfLoadOptions*>(&options));
    tinygltf::Model model;
    std::string err, warn;
    const std::string baseDir = ctx.baseDir().string();
    const bool ok =
        contents.binary
            ? parser.LoadBinaryFromMemory(&model, &err, &warn, contents.bytes.data(),
                                          static_cast<unsigned int>(contents.bytes.size()),
                                          baseDir)
            : parser.LoadASCIIFromString(
                  &model, &err, &warn, reinterpret_cast<const char*>(contents.bytes.data()),
                  static_cast<unsigned int>(contents.bytes.size()), baseDir);
    if (!ok) ctx.fail("", firstLine(err));
    std::istringstream lines(warn);
    for (std::string line; std::getline(lines, line);)
        if (!line.empty()) ctx.warnOnce("tinygltf:" + line, "tinygltf: " + line);
    return model;
}

}  // namespace
}  // namespace gltf

Scene loadGltf(const std::filesystem::path& file, const GltfLoadOptions& options) {
    Scene scene;
    scene.source = file;
    std::filesystem::path baseDir = file.parent_path();
    if (baseDir.empty()) baseDir = ".";
    gltf::Context ctx(file.string(), baseDir, &scene.warnings);

    const gltf::FileContents contents = gltf::readGltfFile(ctx, file);
    gltf::NoiseExtension noise;
    std::vector<std::pair<int, std::uint64_t>> fallbacks;
    std::vector<int> dracoIndices;
    std::optional<gltf::FileContents> rewritten;
    {
        nlohmann::json doc = gltf::parseGltfJson(ctx, contents);
        gltf::checkGltfJson(ctx, doc, contents);
        noise = gltf::readNoiseExtension(ctx, doc);
        // What tinygltf would refuse in compressed files is changed in the JSON it parses
        // (the checks above saw the file as it is) and restored on its model.
        fallbacks = gltf::stubMeshoptFallbacks(doc);
        dracoIndices = gltf::stubDracoIndexViews(doc);
        if (!fallbacks.empty() || !dracoIndices.empty()) {
            rewritten = gltf::withJson(contents, doc.dump());
            if (rewritten->bytes.size() > std::numeric_limits<std::uint32_t>::max())
                ctx.fail("", "the file grows beyond the 4 GiB tinygltf reads when its compressed "
                             "data is prepared for parsing");
        }
    }
    tinygltf::Model model = gltf::parseWithTinygltf(ctx, rewritten ? *rewritten : contents, options);
    rewritten.reset();

    gltf::restoreDracoIndexViews(dracoIndices, model);
    gltf::restoreMeshoptFallbacks(ctx, fallbacks, model);
    gltf::decodeMeshoptViews(ctx, model);
    gltf::decodeDracoPrimitives(ctx, model);
    gltf::describeFile(ctx, model, scene.catalogue);
    gltf::loadImages(ctx, model, scene);
    gltf::loadTextures(ctx, model, scene);
    gltf::loadMaterials(ctx, model, scene);
    gltf::LoadedMeshes meshes =
        gltf::loadMeshes(ctx, model, scene, gltf::variantMaterials(ctx, model, options.variant));
    std::vector<gltf::NodePose> poses = gltf::restPoses(ctx, model);
    if (!options.animation.empty()) {
        if (!std::isfinite(options.time)) ctx.fail("", "the animation time is not finite");
        gltf::applyAnimation(ctx, model, gltf::findAnimation(ctx, model, options.animation),
                             options.time, meshes, poses);
    }
    gltf::placeNodes(ctx, model, meshes, poses, scene);
    gltf::applyNoiseExtension(ctx, std::move(noise), scene);
    return scene;
}

}  // namespace gabortrace
