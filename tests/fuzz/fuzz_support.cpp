#include "fuzz_support.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <stdexcept>

#include "render/film.h"
#include "render/prepared_scene.h"
#include "render/render.h"

namespace gabortrace::fuzz {

namespace fs = std::filesystem;

namespace {

fs::path makeFolder() {
    std::string pattern = (fs::temp_directory_path() / "gabortrace-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) finding("cannot create a temporary folder");
    return pattern;
}

void removeFolder() {
    std::error_code ec;
    fs::remove_all(privateFolder(), ec);
}

}  // namespace

const fs::path& privateFolder() {
    static const fs::path folder = [] {
        fs::path f = makeFolder();
        std::atexit(removeFolder);
        return f;
    }();
    return folder;
}

fs::path writeInput(std::string_view name, const std::uint8_t* data, std::size_t size) {
    const fs::path path = privateFolder() / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) finding("cannot write the input to " + path.string());
    return path;
}

void finding(std::string_view what) {
    std::fprintf(stderr, "gabortrace fuzz finding: %.*s\n", static_cast<int>(what.size()),
                 what.data());
    std::abort();
}

void checkRefusal(const std::exception& e) {
    // An allocation the input asked for and the loader did not bound is a bug, not a refusal.
    if (dynamic_cast<const std::bad_alloc*>(&e) != nullptr) finding("std::bad_alloc");
    if (dynamic_cast<const std::length_error*>(&e) != nullptr)
        finding(std::string("std::length_error: ") + e.what());
    const std::string_view message = e.what();
    if (message.empty()) finding("an error with an empty message");
    if (message.find('\n') != std::string_view::npos)
        finding("an error message of more than one line: " + std::string(message));
}

void renderTiny(const Scene& scene, const std::optional<Environment>& environment,
                const Camera& camera) {
    constexpr int kSide = 4;
    PreparedScene prepared(scene, environment, camera, kSide, kSide);
    for (IntegratorKind integrator : {IntegratorKind::Path, IntegratorKind::Albedo}) {
        RenderSettings settings;
        settings.width = kSide;
        settings.height = kSide;
        settings.spp = 1;
        settings.threads = 1;
        settings.maxDepth = 3;
        settings.integrator = integrator;
        const Film film = renderImage(prepared.context(), settings);
        for (float v : film.resolve()) {
            if (!std::isfinite(v)) finding("a non-finite value in a rendered layer");
        }
    }
}

}  // namespace gabortrace::fuzz
