// The explorer's page (HTML, script, style, and three.js when it was installed), built into the
// binary by cmake/EmbedFiles.cmake so the server needs no file beside it and nothing online.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

namespace gabortrace::explore {

struct WebAsset {
    const char* path;  // the URL path, "/index.html", "/three/three.module.min.js"
    const unsigned char* data;
    std::size_t size;
};

std::span<const WebAsset> webAssets();

// The asset at `path` ("/" is /index.html), or null.
const WebAsset* findWebAsset(std::string_view path);

// The Content-Type of a path, from its extension.
std::string_view contentTypeFor(std::string_view path);

}  // namespace gabortrace::explore
