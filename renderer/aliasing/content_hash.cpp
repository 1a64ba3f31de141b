#include "aliasing/content_hash.h"

#include <fstream>
#include <iterator>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

namespace gabortrace {

namespace fs = std::filesystem;
using nlohmann::json;

std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash) {
    for (unsigned char c : bytes) {
        hash ^= c;
        hash *= 1099511628211ull;
    }
    return hash;
}

std::string readFileBytes(const fs::path& file) {
    std::ifstream f(file, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::string fileContentHash(const fs::path& file) {
    return fmt::format("{:016x}", fnv1a(readFileBytes(file)));
}

std::string sceneContentHash(const fs::path& scene) {
    const std::string text = readFileBytes(scene);
    std::uint64_t h = fnv1a(text);
    const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (!j.is_discarded() && j.is_object()) {
        for (const char* key : {"buffers", "images"}) {
            const auto list = j.find(key);
            if (list == j.end() || !list->is_array()) continue;
            for (const json& item : *list) {
                if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string())
                    continue;
                const std::string uri = item["uri"].get<std::string>();
                if (uri.rfind("data:", 0) == 0) continue;
                // The uri too, so that pointing at another file with the same bytes counts.
                h = fnv1a(uri, h);
                h = fnv1a(readFileBytes(scene.parent_path() / uri), h);
            }
        }
    }
    return fmt::format("{:016x}", h);
}

}  // namespace gabortrace
