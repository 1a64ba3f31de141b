// The glTF container: reading the file, the .glb header and chunk table, the JSON text.
// tinygltf checks the .glb layout too, but not the version, and its BIN chunk bound omits
// the chunk header; so the layout is validated here before tinygltf sees the bytes.
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <system_error>

#include <fmt/format.h>

#include "gltf_internal.h"
#include "scene/json_text.h"

namespace gabortrace::gltf {
namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;
constexpr std::size_t kGlbHeaderSize = 12, kChunkHeaderSize = 8;

std::uint32_t readU32(const std::vector<unsigned char>& bytes, std::size_t offset) {
    return std::uint32_t{bytes[offset]} | std::uint32_t{bytes[offset + 1]} << 8 |
           std::uint32_t{bytes[offset + 2]} << 16 | std::uint32_t{bytes[offset + 3]} << 24;
}

bool hasGlbExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".glb";
}

void parseGlb(const Context& ctx, FileContents& out) {
    const auto& b = out.bytes;
    const std::size_t size = b.size();
    if (size < kGlbHeaderSize)
        ctx.fail("", fmt::format(".glb header truncated ({} bytes, need {})", size,
                                 kGlbHeaderSize));
    const std::uint32_t version = readU32(b, 4), length = readU32(b, 8);
    if (version != 2)
        ctx.fail("", fmt::format(".glb version {} is not supported (expected 2)", version));
    if (length > size)
        ctx.fail("", fmt::format(".glb truncated: header length {} but the file has {} bytes",
                                 length, size));
    if (length < size)
        ctx.fail("", fmt::format(".glb header length {} differs from the file size {}", length,
                                 size));
    if (size < kGlbHeaderSize + kChunkHeaderSize)
        ctx.fail("", ".glb has no JSON chunk");
    const std::uint32_t jsonLength = readU32(b, 12), jsonType = readU32(b, 16);
    if (jsonType != kChunkJson)
        ctx.fail("", fmt::format(".glb chunk 0 has type 0x{:08X}, expected JSON (0x{:08X})",
                                 jsonType, kChunkJson));
    const std::size_t jsonStart = kGlbHeaderSize + kChunkHeaderSize;
    if (jsonLength == 0 || jsonLength > size - jsonStart)
        ctx.fail("", fmt::format(".glb JSON chunk length {} does not fit in the file ({} bytes)",
                                 jsonLength, size));
    if (jsonLength % 4 != 0)
        ctx.fail("", fmt::format(".glb JSON chunk length {} is not a multiple of 4", jsonLength));
    out.jsonOffset = jsonStart;
    out.jsonLength = jsonLength;

    const std::size_t binHeader = jsonStart + jsonLength;
    if (binHeader == size) return;  // no BIN chunk
    if (size - binHeader < kChunkHeaderSize)
        ctx.fail("", fmt::format(".glb has {} stray bytes after the JSON chunk", size - binHeader));
    const std::uint32_t binLength = readU32(b, binHeader), binType = readU32(b, binHeader + 4);
    if (binType != kChunkBin)
        ctx.fail("", fmt::format(".glb chunk 1 has type 0x{:08X}, expected BIN (0x{:08X})",
                                 binType, kChunkBin));
    const std::size_t binStart = binHeader + kChunkHeaderSize;
    if (binLength > size - binStart)
        ctx.fail("", fmt::format(".glb BIN chunk length {} exceeds the {} bytes left in the file",
                                 binLength, size - binStart));
    if (binLength % 4 != 0)
        ctx.fail("", fmt::format(".glb BIN chunk length {} is not a multiple of 4", binLength));
    out.hasBin = true;
    out.binOffset = binStart;
    out.binLength = binLength;
    // Chunks after BIN are allowed by the spec and ignored (tinygltf ignores them too).
}

}  // namespace

FileContents readGltfFile(const Context& ctx, const std::filesystem::path& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) ctx.fail("", "no such file");
    if (std::filesystem::is_directory(status)) ctx.fail("", "is a directory, not a glTF file");
    // A device or pipe (/dev/zero) has no size and may never end.
    if (!std::filesystem::is_regular_file(status)) ctx.fail("", "not a regular file");

    FileContents out;
    std::ifstream in(path, std::ios::binary);
    if (!in) ctx.fail("", fmt::format("cannot open: {}", std::strerror(errno)));
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    in.seekg(0, std::ios::beg);
    if (size < 0) ctx.fail("", "cannot determine the file size");
    // tinygltf takes lengths as unsigned int; a .glb cannot exceed 4 GiB either.
    if (static_cast<unsigned long long>(size) > std::numeric_limits<std::uint32_t>::max())
        ctx.fail("", fmt::format("file of {} bytes exceeds the 4 GiB glTF limit", size));
    if (size == 0) ctx.fail("", "file is empty");
    out.bytes.resize(static_cast<std::size_t>(size));
    if (!in.read(reinterpret_cast<char*>(out.bytes.data()), size))
        ctx.fail("", "read error");

    const bool glbMagic = out.bytes.size() >= 4 && readU32(out.bytes, 0) == kGlbMagic;
    if (glbMagic) {
        out.binary = true;
        parseGlb(ctx, out);
    } else if (hasGlbExtension(path)) {
        ctx.fail("", fmt::format("not a binary glTF: bad .glb magic (expected 'glTF', got {} bytes "
                                 "starting 0x{:02X})",
                                 out.bytes.size(), out.bytes[0]));
    } else {
        out.jsonOffset = 0;
        out.jsonLength = out.bytes.size();
    }
    return out;
}

nlohmann::json parseGltfJson(const Context& ctx, const FileContents& contents) {
    const auto* begin = reinterpret_cast<const char*>(contents.bytes.data()) + contents.jsonOffset;
    std::string problem;
    auto doc = jsontext::parse(std::string_view(begin, contents.jsonLength), problem);
    if (!doc) ctx.fail("", problem);
    return std::move(*doc);
}

FileContents withJson(const FileContents& contents, const std::string& json) {
    FileContents out;
    out.binary = contents.binary;
    if (!contents.binary) {
        out.bytes.assign(json.begin(), json.end());
        out.jsonLength = out.bytes.size();
        return out;
    }
    const auto put32 = [&out](std::uint32_t v) {
        for (int k = 0; k < 4; ++k) out.bytes.push_back(static_cast<unsigned char>(v >> (8 * k)));
    };
    std::string padded = json;
    while (padded.size() % 4) padded += ' ';  // the JSON chunk is padded with spaces
    const std::size_t binChunk = contents.hasBin ? kChunkHeaderSize + contents.binLength : 0;
    const std::size_t total = kGlbHeaderSize + kChunkHeaderSize + padded.size() + binChunk;
    put32(kGlbMagic);
    put32(2);
    put32(static_cast<std::uint32_t>(total));
    put32(static_cast<std::uint32_t>(padded.size()));
    put32(kChunkJson);
    out.jsonOffset = out.bytes.size();
    out.jsonLength = padded.size();
    out.bytes.insert(out.bytes.end(), padded.begin(), padded.end());
    if (contents.hasBin) {
        put32(static_cast<std::uint32_t>(contents.binLength));
        put32(kChunkBin);
        out.hasBin = true;
        out.binOffset = out.bytes.size();
        out.binLength = contents.binLength;
        const auto* bin = contents.bytes.data() + contents.binOffset;
        out.bytes.insert(out.bytes.end(), bin, bin + contents.binLength);
    }
    return out;
}

}  // namespace gabortrace::gltf
