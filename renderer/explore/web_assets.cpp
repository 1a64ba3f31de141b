#include "explore/web_assets.h"

namespace gabortrace::explore {

const WebAsset* findWebAsset(std::string_view path) {
    if (path == "/") path = "/index.html";
    for (const WebAsset& a : webAssets()) {
        if (path == a.path) return &a;
    }
    return nullptr;
}

std::string_view contentTypeFor(std::string_view path) {
    auto ends = [&](std::string_view ext) {
        return path.size() >= ext.size() && path.substr(path.size() - ext.size()) == ext;
    };
    if (path == "/" || ends(".html")) return "text/html; charset=utf-8";
    if (ends(".js")) return "text/javascript; charset=utf-8";
    if (ends(".css")) return "text/css; charset=utf-8";
    if (ends(".png")) return "image/png";
    if (ends(".json")) return "application/json";
    if (ends(".svg")) return "image/svg+xml";
    return "application/octet-stream";
}

}  // namespace gabortrace::explore
