// libFuzzer target: glTF or .glb bytes through what `gabortrace render` does with a file: the
// scene set-up (load with the image limits, environment hint, camera), PreparedScene (textures,
// materials, BVH, lights) and a 4 x 4 render at 1 spp. A refusal must be one line (SceneError
// or the set-up's std::runtime_error); anything else aborts.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string_view>

#include "cli/scene_setup.h"
#include "fuzz_support.h"

namespace {

using namespace gabortrace;

// Image limits far below the command's (16384 a side, 1 GiB) so that one input cannot spend
// the fuzzer's time decoding: the header check that enforces them is what is under test.
constexpr int kMaxImageSide = 512;
constexpr std::uint64_t kMaxImageBytes = 4u << 20;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool binary =
        size >= 4 && std::string_view(reinterpret_cast<const char*>(data), 4) == "glTF";
    cli::SceneSetupOptions options;
    options.scenePath = fuzz::writeInput(binary ? "input.glb" : "input.gltf", data, size);
    options.res = {4, 4};
    options.warnings = false;
    options.load.maxImageSide = kMaxImageSide;
    options.load.maxImageBytes = kMaxImageBytes;
    cli::SceneSetup setup;
    try {
        setup = cli::setUpScene(options, std::nullopt, "none");
    } catch (const std::exception& e) {
        fuzz::checkRefusal(e);
        return 0;
    }
    // What loads must render: past the loader nothing may throw.
    fuzz::renderTiny(setup.scene, setup.environment, setup.camera);
    return 0;
}
