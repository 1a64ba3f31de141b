// Reading JSON text from files nobody vetted (glTF, --overlay): a nesting-depth limit checked on
// the bytes before any parser sees them (tinygltf's and nlohmann's dump() recurse per level,
// so a 30 KB file nested 15,000 deep exhausts the stack), and every nlohmann exception turned
// into one line that the caller prefixes with the file's name.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace gabortrace::jsontext {

// Far more than glTF or an overlay needs (a glTF document nests about 8 deep; extras may
// hold more, but not hundreds of levels).
inline constexpr std::size_t kMaxDepth = 512;

// The byte offset of the bracket that opens level maxDepth + 1 (counting [ and { outside
// strings), or nullopt when the text never nests that deep. Linear and iterative.
std::optional<std::size_t> depthExceededAt(std::string_view text, std::size_t maxDepth = kMaxDepth);

// Parses `text` after the depth check. On failure returns nullopt and sets `problem` to one
// line ("JSON nested deeper than 512 levels at byte 1024", "invalid JSON: syntax error ...",
// "invalid JSON: number overflow parsing '1e999'"), without nlohmann's "[json.exception...]"
// tag.
std::optional<nlohmann::json> parse(std::string_view text, std::string& problem);

}  // namespace gabortrace::jsontext
