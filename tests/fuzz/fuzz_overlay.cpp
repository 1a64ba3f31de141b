// libFuzzer target: `--overlay` JSON bytes, loaded and validated (NoiseOverlay::load), applied
// to the default scene (whose materials are named "ground", "gold", "red plastic" and "blue
// metal", words the dictionary holds) and rendered at 4 x 4 pixels, 1 spp, so every noise the
// overlay defines is evaluated where a material reads it. A refusal must be one line naming
// the file, and must leave the scene as it was.
#include <cstddef>
#include <cstdint>
#include <exception>

#include "fuzz_support.h"
#include "geometry/camera.h"
#include "scene/gltf_loader.h"
#include "scene/overlay.h"
#include "scene/resources.h"

namespace {

using namespace gabortrace;

const Scene& baseScene() {
    static const Scene scene = loadGltf(scenesDirectory() / "default.gltf");
    return scene;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file = fuzz::writeInput("overlay.json", data, size);
    Scene scene = baseScene();
    try {
        applyNoiseOverlay(scene, file);
    } catch (const std::exception& e) {
        fuzz::checkRefusal(e);
        if (std::string_view(e.what()).find(file.string()) == std::string_view::npos)
            fuzz::finding(std::string("an overlay error without the file's name: ") + e.what());
        if (scene.noises.size() != baseScene().noises.size())
            fuzz::finding("a refused overlay changed the scene");
        return 0;
    }
    fuzz::renderTiny(scene, std::nullopt, defaultCamera(scene.worldBounds, 1.0f));
    return 0;
}
