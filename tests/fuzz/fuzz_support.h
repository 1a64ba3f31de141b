// Shared by the libFuzzer targets of tests/fuzz: a private folder for the files the loaders
// read, the rule for what counts as a clean refusal, and a tiny render with its checks. A
// finding is anything that aborts: a sanitizer report, an unexpected exception, a message that
// is not one line, or a non-finite value in the image.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "geometry/camera.h"
#include "render/environment.h"
#include "render/integrator.h"
#include "scene/scene.h"

namespace gabortrace::fuzz {

// A folder of this process (removed at exit), so parallel fuzzers never share a file.
const std::filesystem::path& privateFolder();

// Writes the input to privateFolder()/name and returns the path.
std::filesystem::path writeInput(std::string_view name, const std::uint8_t* data, std::size_t size);

// Aborts with `what` on stderr: libFuzzer then saves the input as a crash.
[[noreturn]] void finding(std::string_view what);

// A refusal must be what the command prints: one non-empty line.
void checkRefusal(const std::exception& e);

// Renders `scene` at 4 x 4 pixels, 1 sample per pixel, on one thread, with the path tracer and
// then the albedo integrator (which reads textures without lighting), and aborts when any value
// of any layer is not finite.
void renderTiny(const Scene& scene, const std::optional<Environment>& environment,
                const Camera& camera);

}  // namespace gabortrace::fuzz
