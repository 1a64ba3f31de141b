// Content hashes that tell whether an experiment's inputs changed between two runs: FNV-1a
// (64 bits) of a file, and of a glTF scene together with the external buffers and images it
// names. They guard a cache against stale inputs, not against tampering.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace gabortrace {

inline constexpr std::uint64_t kFnv1aOffsetBasis = 14695981039346656037ull;

// FNV-1a over `bytes`, continuing from `hash` (so several pieces hash as one stream).
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash = kFnv1aOffsetBasis);

// The file's bytes; empty when it cannot be read (a hash then records the file as empty,
// which the loader, not the cache, reports).
std::string readFileBytes(const std::filesystem::path& file);

// The FNV-1a of the file's bytes as 16 lower-case hex digits.
std::string fileContentHash(const std::filesystem::path& file);

// The scene file and, for a .gltf, every external buffer and image it names (their uri and
// bytes, in the file's order; data: URIs are inside the file already), as 16 hex digits: a
// change to any of them changes the hash. A .glb, or text that is not a JSON object, is hashed
// as its bytes alone.
std::string sceneContentHash(const std::filesystem::path& scene);

}  // namespace gabortrace
