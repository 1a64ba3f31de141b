#include "scene/json_text.h"

#include <fmt/format.h>

namespace gabortrace::jsontext {

std::optional<std::size_t> depthExceededAt(std::string_view text, std::size_t maxDepth) {
    std::size_t depth = 0;
    bool inString = false, escaped = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                inString = false;
            continue;
        }
        if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > maxDepth) return i;
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;  // unbalanced closers are the parser's to report
        }
    }
    return std::nullopt;
}

std::optional<nlohmann::json> parse(std::string_view text, std::string& problem) {
    if (const auto at = depthExceededAt(text)) {
        problem = fmt::format("JSON nested deeper than {} levels (at byte {})", kMaxDepth, *at);
        return std::nullopt;
    }
    try {
        return nlohmann::json::parse(text.begin(), text.end());
    } catch (const nlohmann::json::exception& e) {
        // Parse errors and number overflows (out_of_range.406 for 1e999) alike: drop the
        // "[json.exception.parse_error.101] " tag, the rest says where.
        std::string what = e.what();
        if (const auto close = what.find("] ");
            what.rfind("[json.exception", 0) == 0 && close != std::string::npos)
            what.erase(0, close + 2);
        problem = "invalid JSON: " + what;
        return std::nullopt;
    }
}

}  // namespace gabortrace::jsontext
