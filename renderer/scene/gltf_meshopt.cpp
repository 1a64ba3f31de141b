// EXT_meshopt_compression: a bufferView's extension names compressed bytes elsewhere; the
// meshoptimizer decoder (Debian's libmeshoptimizer-dev) turns them into the bytes the view's
// own fields describe, usually in a "fallback" buffer that has no data of its own. The
// decoder asserts on bad parameters, so every parameter is checked here first; its return
// code reports corrupt data.
#include <cstring>
#include <limits>

#include <fmt/format.h>
#include <meshoptimizer.h>

#include "gltf_internal.h"

namespace gabortrace::gltf {
namespace {

constexpr const char* kExtension = "EXT_meshopt_compression";
// A fallback buffer is allocated from its declared byteLength: bound what a few bytes of JSON
// can make the loader allocate.
constexpr std::uint64_t kMaxFallbackBytes = std::uint64_t{2} << 30;
// tinygltf's data-URI placeholder for a fallback buffer: one zero byte.
constexpr const char* kPlaceholderUri = "data:application/octet-stream;base64,AA==";

bool isFallback(const nlohmann::json& buffer) {
    const auto ext = buffer.find("extensions");
    if (ext == buffer.end() || !ext->is_object()) return false;
    const auto mo = ext->find(kExtension);
    if (mo == ext->end() || !mo->is_object()) return false;
    const auto fallback = mo->find("fallback");
    return fallback != mo->end() && fallback->is_boolean() && fallback->get<bool>();
}

std::uint64_t unsignedMember(const Context& ctx, const tinygltf::Value& obj, const char* key,
                             const std::string& field, bool required, std::uint64_t fallback = 0) {
    if (!obj.Has(key)) {
        if (required) ctx.fail(field + "." + key, "missing (required)");
        return fallback;
    }
    const tinygltf::Value& v = obj.Get(key);
    const double d = v.IsNumber() || v.IsInt() ? v.GetNumberAsDouble() : -1.0;
    if (!(d >= 0.0 && d < 9007199254740992.0) ||
        d != static_cast<double>(static_cast<std::uint64_t>(d)))
        ctx.fail(field + "." + key, "expected a non-negative integer");
    return static_cast<std::uint64_t>(d);
}

std::string stringMember(const Context& ctx, const tinygltf::Value& obj, const char* key,
                         const std::string& field, const char* fallback) {
    if (!obj.Has(key)) return fallback;
    const tinygltf::Value& v = obj.Get(key);
    if (!v.IsString()) ctx.fail(field + "." + key, "expected a string");
    return v.Get<std::string>();
}

}  // namespace

std::vector<std::pair<int, std::uint64_t>> stubMeshoptFallbacks(nlohmann::json& doc) {
    std::vector<std::pair<int, std::uint64_t>> stubs;
    const auto buffers = doc.find("buffers");
    if (buffers == doc.end() || !buffers->is_array()) return stubs;
    for (std::size_t i = 0; i < buffers->size(); ++i) {
        nlohmann::json& b = (*buffers)[i];
        if (!b.is_object() || b.contains("uri") || !isFallback(b)) continue;
        const auto length = b.find("byteLength");
        if (length == b.end() || !length->is_number_unsigned()) continue;  // pass 1 refuses it
        stubs.emplace_back(static_cast<int>(i), length->get<std::uint64_t>());
        b["uri"] = kPlaceholderUri;
        b["byteLength"] = 1;
    }
    return stubs;
}

bool isMeshoptFallbackBuffer(const nlohmann::json& buffer) {
    return isFallback(buffer);
}

void restoreMeshoptFallbacks(const Context& ctx,
                             const std::vector<std::pair<int, std::uint64_t>>& fallbacks,
                             tinygltf::Model& model) {
    for (const auto& [index, length] : fallbacks) {
        if (length > kMaxFallbackBytes)
            ctx.fail(fmt::format("buffers[{}].byteLength", index),
                     fmt::format("{} bytes for an {} fallback exceed the loader's limit of {}",
                                 length, kExtension, kMaxFallbackBytes));
        model.buffers[static_cast<std::size_t>(index)].data.assign(static_cast<std::size_t>(length),
                                                                   0);
        model.buffers[static_cast<std::size_t>(index)].uri.clear();
    }
}

void decodeMeshoptViews(const Context& ctx, tinygltf::Model& model) {
    for (std::size_t i = 0; i < model.bufferViews.size(); ++i) {
        tinygltf::BufferView& view = model.bufferViews[i];
        const auto ext = view.extensions.find(kExtension);
        if (ext == view.extensions.end()) continue;
        const std::string field = fmt::format("bufferViews[{}].extensions.{}", i, kExtension);
        const tinygltf::Value& v = ext->second;
        if (!v.IsObject()) ctx.fail(field, "expected an object");
        const std::uint64_t source = unsignedMember(ctx, v, "buffer", field, true);
        const std::uint64_t offset = unsignedMember(ctx, v, "byteOffset", field, false, 0);
        const std::uint64_t length = unsignedMember(ctx, v, "byteLength", field, true);
        const std::uint64_t stride = unsignedMember(ctx, v, "byteStride", field, true);
        const std::uint64_t count = unsignedMember(ctx, v, "count", field, true);
        const std::string mode = stringMember(ctx, v, "mode", field, "");
        const std::string filter = stringMember(ctx, v, "filter", field, "NONE");

        if (source >= model.buffers.size())
            ctx.fail(field + ".buffer", fmt::format("index {} out of range ({} buffers)", source,
                                                    model.buffers.size()));
        const auto& src = model.buffers[static_cast<std::size_t>(source)].data;
        if (offset > src.size() || length > src.size() - offset)
            ctx.fail(field, fmt::format("byteOffset {} + byteLength {} exceeds buffers[{}] ({} "
                                        "bytes)",
                                        offset, length, source, src.size()));
        if (mode == "ATTRIBUTES") {
            if (stride == 0 || stride > 256 || stride % 4 != 0)
                ctx.fail(field + ".byteStride",
                         fmt::format("{} is not a multiple of 4 in [4, 256] (ATTRIBUTES)", stride));
        } else if (mode == "TRIANGLES" || mode == "INDICES") {
            if (stride != 2 && stride != 4)
                ctx.fail(field + ".byteStride", fmt::format("{} is not 2 or 4 ({})", stride, mode));
            if (mode == "TRIANGLES" && count % 3 != 0)
                ctx.fail(field + ".count",
                         fmt::format("{} is not a multiple of 3 (TRIANGLES)", count));
        } else {
            ctx.fail(field + ".mode",
                     fmt::format("'{}' is not ATTRIBUTES, TRIANGLES or INDICES", mode));
        }
        if (filter != "NONE") {
            if (mode != "ATTRIBUTES")
                ctx.fail(field + ".filter", fmt::format("'{}' applies to ATTRIBUTES only", filter));
            const bool ok = (filter == "OCTAHEDRAL" && (stride == 4 || stride == 8)) ||
                            (filter == "QUATERNION" && stride == 8) || filter == "EXPONENTIAL";
            if (!ok)
                ctx.fail(field + ".filter",
                         fmt::format("'{}' with byteStride {} is not OCTAHEDRAL (4 or 8), "
                                     "QUATERNION (8) or EXPONENTIAL",
                                     filter, stride));
        }
        // The decoded elements fill the view from its start.
        std::uint64_t decodedSize = 0;
        if (__builtin_mul_overflow(count, stride, &decodedSize) || decodedSize > view.byteLength)
            ctx.fail(field, fmt::format("count {} * byteStride {} exceeds bufferViews[{}]"
                                        ".byteLength {}",
                                        count, stride, i, view.byteLength));
        if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
            ctx.fail(fmt::format("bufferViews[{}].buffer", i), "out of range");
        auto& dst = model.buffers[static_cast<std::size_t>(view.buffer)].data;
        if (view.byteOffset > dst.size() || view.byteLength > dst.size() - view.byteOffset)
            ctx.fail(fmt::format("bufferViews[{}]", i),
                     fmt::format("byteOffset {} + byteLength {} exceeds buffers[{}] ({} bytes)",
                                 view.byteOffset, view.byteLength, view.buffer, dst.size()));
        if (count == 0) continue;

        std::vector<unsigned char> decoded(static_cast<std::size_t>(decodedSize));
        const unsigned char* in = src.data() + offset;
        const auto n = static_cast<std::size_t>(count), s = static_cast<std::size_t>(stride);
        const auto len = static_cast<std::size_t>(length);
        int rc = 0;
        if (mode == "ATTRIBUTES")
            rc = meshopt_decodeVertexBuffer(decoded.data(), n, s, in, len);
        else if (mode == "TRIANGLES")
            rc = meshopt_decodeIndexBuffer(decoded.data(), n, s, in, len);
        else
            rc = meshopt_decodeIndexSequence(decoded.data(), n, s, in, len);
        if (rc != 0)
            ctx.fail(field, fmt::format("corrupt {} data in buffers[{}] (meshoptimizer error {})",
                                        mode, source, rc));
        if (filter == "OCTAHEDRAL")
            meshopt_decodeFilterOct(decoded.data(), n, s);
        else if (filter == "QUATERNION")
            meshopt_decodeFilterQuat(decoded.data(), n, s);
        else if (filter == "EXPONENTIAL")
            meshopt_decodeFilterExp(decoded.data(), n, s);
        std::memcpy(dst.data() + view.byteOffset, decoded.data(), decoded.size());
    }
}

}  // namespace gabortrace::gltf
