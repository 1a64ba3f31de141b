// Accessor decoding: type and storage checked against the attribute's rule, every element's
// bytes checked to lie inside its bufferView and the view inside its buffer, sparse
// substitutions applied, all before anything is allocated for the elements.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include <fmt/format.h>

#include "gltf_internal.h"

namespace gabortrace::gltf {
namespace {

static_assert(std::endian::native == std::endian::little,
              "glTF buffers are little-endian; this decoder reads them in place");

int componentSize(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

const char* componentName(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        default: return "unknown";
    }
}

// Components of a type; 0 for MAT2 and MAT3, whose columns are padded for small component
// types (no accessor this loader reads is one). MAT4 (inverse bind matrices) is read as
// FLOAT only, which has no padding.
int componentCount(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        case TINYGLTF_TYPE_MAT4: return 16;
        default: return 0;
    }
}

const char* typeName(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "unknown";
    }
}

unsigned encodingOf(int componentType, bool normalized) {
    if (componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) return normalized ? 0u : unsigned{kFloat};
    if (!normalized) {
        switch (componentType) {
            case TINYGLTF_COMPONENT_TYPE_BYTE: return kInt8;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return kUint8;
            case TINYGLTF_COMPONENT_TYPE_SHORT: return kInt16;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return kUint16;
            default: return 0;
        }
    }
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return kUnorm8;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return kUnorm16;
        case TINYGLTF_COMPONENT_TYPE_BYTE: return kSnorm8;
        case TINYGLTF_COMPONENT_TYPE_SHORT: return kSnorm16;
        default: return 0;
    }
}

std::string encodingList(unsigned encodings) {
    std::string out;
    const auto add = [&](unsigned bit, const char* name) {
        if (!(encodings & bit)) return;
        if (!out.empty()) out += ", ";
        out += name;
    };
    add(kFloat, "FLOAT");
    add(kUnorm8, "normalized UNSIGNED_BYTE");
    add(kUnorm16, "normalized UNSIGNED_SHORT");
    add(kSnorm8, "normalized BYTE");
    add(kSnorm16, "normalized SHORT");
    add(kInt8, "BYTE");
    add(kUint8, "UNSIGNED_BYTE");
    add(kInt16, "SHORT");
    add(kUint16, "UNSIGNED_SHORT");
    return out;
}

std::string countList(unsigned counts) {
    std::string out;
    static const char* kNames[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    for (int n = 1; n <= 16; ++n) {
        if (!(counts & (1u << n))) continue;
        if (!out.empty()) out += " or ";
        out += n == 16 ? "MAT4" : n <= 4 ? kNames[n] : "?";
    }
    return out;
}

template <typename T>
T load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

float componentToFloat(const unsigned char* p, int componentType, bool normalized) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return load<float>(p);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            const float v = p[0];
            return normalized ? v / 255.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            const float v = load<std::uint16_t>(p);
            return normalized ? v / 65535.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const float v = load<std::int8_t>(p);
            return normalized ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            const float v = load<std::int16_t>(p);
            return normalized ? std::max(v / 32767.0f, -1.0f) : v;
        }
        default: return static_cast<float>(load<std::uint32_t>(p));
    }
}

std::uint32_t componentToIndex(const unsigned char* p, int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return load<std::uint16_t>(p);
        default: return load<std::uint32_t>(p);
    }
}

// Where count elements of elementSize bytes, stride apart, start `offset` bytes into
// bufferView `view`; fails naming `field` unless all of them lie inside the view, and
// the view inside the bytes its buffer actually holds.
const unsigned char* locate(const Context& ctx, const tinygltf::Model& model, int view,
                            std::uint64_t offset, std::uint64_t count, std::uint64_t elementSize,
                            std::uint64_t stride, const std::string& field) {
    if (view < 0 || static_cast<std::size_t>(view) >= model.bufferViews.size())
        ctx.fail(field, fmt::format("bufferView {} out of range ({} bufferViews)", view,
                                    model.bufferViews.size()));
    const tinygltf::BufferView& bv = model.bufferViews[static_cast<std::size_t>(view)];
    if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model.buffers.size())
        ctx.fail(fmt::format("bufferViews[{}]", view),
                 fmt::format("buffer {} out of range ({} buffers)", bv.buffer,
                             model.buffers.size()));
    const std::size_t bufferSize = model.buffers[static_cast<std::size_t>(bv.buffer)].data.size();
    if (bv.byteOffset > bufferSize || bv.byteLength > bufferSize - bv.byteOffset)
        ctx.fail(fmt::format("bufferViews[{}]", view),
                 fmt::format("byteOffset {} + byteLength {} exceeds buffers[{}] ({} bytes)",
                             bv.byteOffset, bv.byteLength, bv.buffer, bufferSize));
    const std::uint64_t length = bv.byteLength;
    // offset + (count - 1) * stride + elementSize <= length, without overflow.
    const bool fits = count >= 1 && offset <= length && elementSize <= length - offset &&
                      (count - 1) <= (length - offset - elementSize) / stride;
    if (!fits) {
        std::uint64_t product = 0, end = 0;
        const bool exact = count >= 1 && !__builtin_mul_overflow(count - 1, stride, &product) &&
                           !__builtin_add_overflow(product, offset, &end) &&
                           !__builtin_add_overflow(end, elementSize, &end);
        ctx.fail(field, fmt::format("byteOffset {} + (count {} - 1) * stride {} + element {} bytes"
                                    "{} exceeds bufferViews[{}].byteLength {}",
                                    offset, count, stride, elementSize,
                                    exact ? fmt::format(" = {}", end) : std::string(), view,
                                    length));
    }
    return model.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset + offset;
}

const tinygltf::Accessor& accessorAt(const Context& ctx, const tinygltf::Model& model, int index,
                                     std::string_view use) {
    if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
        ctx.fail(use, fmt::format("accessor index {} out of range ({} accessors)", index,
                                  model.accessors.size()));
    return model.accessors[static_cast<std::size_t>(index)];
}

// Decodes an accessor whose type and storage were already checked: `decode(bytes, out)`
// turns one element into `components` outputs. Ranges are checked before allocating.
template <typename Out, typename Decode>
std::vector<Out> decodeElements(const Context& ctx, const tinygltf::Model& model, int index,
                                std::string_view use, int components, Decode decode) {
    const tinygltf::Accessor& acc = model.accessors[static_cast<std::size_t>(index)];
    const std::string field = fmt::format("accessors[{}]", index);
    const std::uint64_t elementSize =
        static_cast<std::uint64_t>(components) * componentSize(acc.componentType);
    const std::uint64_t count = acc.count;

    const unsigned char* base = nullptr;
    std::uint64_t stride = elementSize;
    if (acc.bufferView >= 0) {
        const auto& view = model.bufferViews.at(static_cast<std::size_t>(acc.bufferView));
        if (view.byteStride != 0) {
            if (view.byteStride < elementSize)
                ctx.fail(fmt::format("bufferViews[{}].byteStride", acc.bufferView),
                         fmt::format("{} is smaller than the {}-byte elements of {} ({})",
                                     view.byteStride, elementSize, field, use));
            stride = view.byteStride;
        }
        base = locate(ctx, model, acc.bufferView, acc.byteOffset, count, elementSize, stride,
                      field);
    } else if (count > kMaxElementsWithoutBufferView) {
        // Zeros (the spec's meaning of a missing bufferView) are not bounded by any buffer.
        ctx.fail(field, fmt::format("count {} without a bufferView exceeds the loader's limit of "
                                    "{} elements",
                                    count, kMaxElementsWithoutBufferView));
    }

    const unsigned char* sparseIndices = nullptr;
    const unsigned char* sparseValues = nullptr;
    std::uint64_t sparseCount = 0;
    int sparseIndexSize = 0;
    if (acc.sparse.isSparse) {
        const auto& sp = acc.sparse;
        if (sp.count < 1 || static_cast<std::uint64_t>(sp.count) > count)
            ctx.fail(field + ".sparse.count",
                     fmt::format("{} is outside [1, count {}]", sp.count, count));
        sparseCount = static_cast<std::uint64_t>(sp.count);
        sparseIndexSize = componentSize(sp.indices.componentType);
        if (sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            sp.indices.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            ctx.fail(field + ".sparse.indices.componentType",
                     fmt::format("{} is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
                                 sp.indices.componentType));
        if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0)
            ctx.fail(field + ".sparse", "negative byteOffset");
        sparseIndices = locate(ctx, model, sp.indices.bufferView,
                               static_cast<std::uint64_t>(sp.indices.byteOffset), sparseCount,
                               static_cast<std::uint64_t>(sparseIndexSize),
                               static_cast<std::uint64_t>(sparseIndexSize),
                               field + ".sparse.indices");
        sparseValues = locate(ctx, model, sp.values.bufferView,
                              static_cast<std::uint64_t>(sp.values.byteOffset), sparseCount,
                              elementSize, elementSize, field + ".sparse.values");
    }

    const std::size_t n = static_cast<std::size_t>(count);
    const std::size_t c = static_cast<std::size_t>(components);
    std::vector<Out> out(n * c, Out{});
    if (base)
        for (std::size_t i = 0; i < n; ++i) decode(base + i * stride, out.data() + i * c);

    std::uint64_t previous = 0;
    for (std::uint64_t k = 0; k < sparseCount; ++k) {
        const std::uint64_t target = componentToIndex(
            sparseIndices + k * static_cast<std::uint64_t>(sparseIndexSize),
            acc.sparse.indices.componentType);
        if (target >= count)
            ctx.fail(field + ".sparse.indices",
                     fmt::format("index {} (entry {}) is not below count {}", target, k, count));
        if (k > 0 && target <= previous)
            ctx.fail(field + ".sparse.indices",
                     fmt::format("indices are not strictly increasing ({} after {})", target,
                                 previous));
        previous = target;
        decode(sparseValues + k * elementSize, out.data() + target * c);
    }
    return out;
}

}  // namespace

FloatArray readFloatAccessor(const Context& ctx, const tinygltf::Model& model, int index,
                             std::string_view use, const AccessorRule& rule) {
    const tinygltf::Accessor& acc = accessorAt(ctx, model, index, use);
    const std::string field = fmt::format("accessors[{}]", index);
    const int components = componentCount(acc.type);
    if (components == 0 || !(rule.componentCounts & (1u << components)))
        ctx.fail(field, fmt::format("type {} cannot be used as {} (expected {})",
                                    typeName(acc.type), use, countList(rule.componentCounts)));
    const unsigned encoding = encodingOf(acc.componentType, acc.normalized);
    if (!(encoding & rule.encodings))
        ctx.fail(field, fmt::format("{}{} components cannot be used as {} (expected {})",
                                    acc.normalized ? "normalized " : "",
                                    componentName(acc.componentType), use,
                                    encodingList(rule.encodings)));

    const int type = acc.componentType;
    const bool normalized = acc.normalized;
    const int size = componentSize(type);
    FloatArray out;
    out.components = components;
    out.count = acc.count;
    out.values = decodeElements<float>(ctx, model, index, use, components,
                                       [&](const unsigned char* p, float* dst) {
                                           for (int k = 0; k < components; ++k)
                                               dst[k] = componentToFloat(p + k * size, type,
                                                                         normalized);
                                       });
    for (std::size_t i = 0; i < out.values.size(); ++i)
        if (!std::isfinite(out.values[i]))
            ctx.fail(field, fmt::format("element {} ({}) is not finite", i / out.components, use));
    return out;
}

std::vector<std::uint32_t> readIndexAccessor(const Context& ctx, const tinygltf::Model& model,
                                             int index, std::string_view use) {
    const tinygltf::Accessor& acc = accessorAt(ctx, model, index, use);
    const std::string field = fmt::format("accessors[{}]", index);
    if (acc.type != TINYGLTF_TYPE_SCALAR)
        ctx.fail(field, fmt::format("type {} cannot be used as {} (expected SCALAR)",
                                    typeName(acc.type), use));
    if (acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        acc.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        ctx.fail(field, fmt::format("{} components cannot be used as {} (expected UNSIGNED_BYTE, "
                                    "UNSIGNED_SHORT or UNSIGNED_INT)",
                                    componentName(acc.componentType), use));
    if (acc.normalized) ctx.fail(field, fmt::format("is normalized, which {} must not be", use));
    const int type = acc.componentType;
    return decodeElements<std::uint32_t>(
        ctx, model, index, use, 1,
        [&](const unsigned char* p, std::uint32_t* dst) { *dst = componentToIndex(p, type); });
}

}  // namespace gabortrace::gltf
