// KHR_draco_mesh_compression: each compressed primitive's bufferView is decoded with the Draco
// library (Debian's tinygltf is built without its Draco option) into a new buffer, one view
// per accessor in the accessor's own component type, and the primitive's accessors are
// pointed at those views. Every count is checked against what Draco decoded, so the accessor
// reader's bounds checks hold for the decoded data as for any other.
#include <cstring>
#include <limits>
#include <map>

#include <draco/compression/decode.h>
#include <fmt/format.h>

#include "gltf_internal.h"

namespace gabortrace::gltf {
namespace {

constexpr const char* kExtension = "KHR_draco_mesh_compression";

int componentCountOf(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        default:
            return 0;
    }
}

int intMember(const Context& ctx, const tinygltf::Value& obj, const char* key,
              const std::string& field) {
    const tinygltf::Value& v = obj.Get(key);
    const double d = v.IsNumber() || v.IsInt() ? v.GetNumberAsDouble() : -1.0;
    if (!(d >= 0.0 && d <= std::numeric_limits<int>::max()) ||
        d != static_cast<double>(static_cast<int>(d)))
        ctx.fail(field + "." + key, "expected a non-negative integer");
    return static_cast<int>(d);
}

// Appends bytes as a bufferView of buffer `buffer`; returns the view's index.
int appendView(tinygltf::Model& model, int buffer, const std::vector<unsigned char>& bytes) {
    auto& data = model.buffers[static_cast<std::size_t>(buffer)].data;
    while (data.size() % 4)
        data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = buffer;
    view.byteOffset = data.size();
    view.byteLength = bytes.size();
    data.insert(data.end(), bytes.begin(), bytes.end());
    model.bufferViews.push_back(view);
    return static_cast<int>(model.bufferViews.size() - 1);
}

template <typename T>
void append(std::vector<unsigned char>& out, T value) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    out.insert(out.end(), b, b + sizeof(T));
}

// One attribute's values in the accessor's component type; false when Draco cannot convert a
// value to it (out of range, or a type it does not hold).
template <typename T>
bool convertAttribute(const draco::Mesh& mesh, const draco::PointAttribute& att, int components,
                      std::vector<unsigned char>& out) {
    T value[4];
    for (draco::PointIndex i(0); i < mesh.num_points(); ++i) {
        if (!att.ConvertValue<T>(att.mapped_index(i), static_cast<int8_t>(components), value))
            return false;
        for (int c = 0; c < components; ++c)
            append(out, value[c]);
    }
    return true;
}

bool convert(const draco::Mesh& mesh, const draco::PointAttribute& att, int componentType,
             int components, std::vector<unsigned char>& out) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return convertAttribute<float>(mesh, att, components, out);
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return convertAttribute<std::int8_t>(mesh, att, components, out);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return convertAttribute<std::uint8_t>(mesh, att, components, out);
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return convertAttribute<std::int16_t>(mesh, att, components, out);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return convertAttribute<std::uint16_t>(mesh, att, components, out);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return convertAttribute<std::uint32_t>(mesh, att, components, out);
        default:
            return false;
    }
}

class DracoDecoder {
public:
    DracoDecoder(const Context& ctx, tinygltf::Model& model) : ctx_(ctx), model_(model) {}

    void decode(std::size_t m, std::size_t p) {
        tinygltf::Primitive& prim = model_.meshes[m].primitives[p];
        const auto ext = prim.extensions.find(kExtension);
        if (ext == prim.extensions.end()) return;
        const std::string field =
            fmt::format("meshes[{}].primitives[{}].extensions.{}", m, p, kExtension);
        const tinygltf::Value& v = ext->second;
        if (!v.IsObject()) ctx_.fail(field, "expected an object");
        const int viewIndex = intMember(ctx_, v, "bufferView", field);
        const auto [data, length] = viewBytes(viewIndex, field + ".bufferView");

        draco::DecoderBuffer buffer;
        buffer.Init(reinterpret_cast<const char*>(data), length);
        const auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
        if (!type.ok())
            ctx_.fail(field, fmt::format("corrupt Draco data in bufferViews[{}]: {}", viewIndex,
                                         type.status().error_msg_string()));
        if (type.value() != draco::TRIANGULAR_MESH)
            ctx_.fail(field, fmt::format("bufferViews[{}] holds a Draco point cloud, not a "
                                         "triangle mesh",
                                         viewIndex));
        draco::Decoder decoder;
        auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
        if (!decoded.ok())
            ctx_.fail(field, fmt::format("corrupt Draco data in bufferViews[{}]: {}", viewIndex,
                                         decoded.status().error_msg_string()));
        const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
        if (!mesh || mesh->num_faces() == 0)
            ctx_.fail(field,
                      fmt::format("the Draco mesh in bufferViews[{}] has no triangles", viewIndex));

        model_.buffers.emplace_back();
        const int target = static_cast<int>(model_.buffers.size() - 1);
        model_.buffers.back().name = field;

        const tinygltf::Value& attributes = v.Get("attributes");
        if (!attributes.IsObject()) ctx_.fail(field + ".attributes", "expected an object");
        for (const std::string& name : attributes.Keys()) {
            const std::string af = field + ".attributes." + name;
            const int id = intMember(ctx_, attributes, name.c_str(), field + ".attributes");
            const auto it = prim.attributes.find(name);
            if (it == prim.attributes.end())
                ctx_.fail(af, fmt::format("the primitive has no {} accessor to decode into", name));
            const draco::PointAttribute* att =
                mesh->GetAttributeByUniqueId(static_cast<std::uint32_t>(id));
            if (!att) ctx_.fail(af, fmt::format("the Draco data has no attribute with id {}", id));
            tinygltf::Accessor& acc = accessor(it->second, af);
            const int components = componentCountOf(acc.type);
            if (components == 0 || components > att->num_components())
                ctx_.fail(af, fmt::format("accessors[{}] has {} components but the Draco "
                                          "attribute {}",
                                          it->second, components, att->num_components()));
            if (acc.count != mesh->num_points())
                ctx_.fail(af, fmt::format("accessors[{}].count {} differs from the {} points "
                                          "Draco decoded",
                                          it->second, acc.count, mesh->num_points()));
            // Draco reads values through this mapping without a bounds check of its own.
            for (draco::PointIndex i(0); i < mesh->num_points(); ++i)
                if (att->mapped_index(i).value() >= att->size())
                    ctx_.fail(af, fmt::format("corrupt Draco data in bufferViews[{}]: point {} "
                                              "maps to value {} of {}",
                                              viewIndex, i.value(), att->mapped_index(i).value(),
                                              att->size()));
            std::vector<unsigned char> bytes;
            if (!convert(*mesh, *att, acc.componentType, components, bytes))
                ctx_.fail(af, fmt::format("Draco values do not fit accessors[{}]'s component "
                                          "type {}",
                                          it->second, acc.componentType));
            point(it->second, appendView(model_, target, bytes), viewIndex, af);
        }

        if (prim.indices < 0)
            ctx_.fail(field, "the primitive has no indices accessor for the Draco triangles");
        const std::string inf = field + " (indices)";
        tinygltf::Accessor& acc = accessor(prim.indices, inf);
        const std::uint64_t indexCount = std::uint64_t{mesh->num_faces()} * 3;
        if (acc.count != indexCount)
            ctx_.fail(inf, fmt::format("accessors[{}].count {} differs from the {} indices of the "
                                       "{} triangles Draco decoded",
                                       prim.indices, acc.count, indexCount, mesh->num_faces()));
        std::uint64_t maximum = 0;
        switch (acc.componentType) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                maximum = 0xFF;
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
                maximum = 0xFFFF;
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
                maximum = 0xFFFFFFFF;
                break;
            default:
                ctx_.fail(inf, fmt::format("accessors[{}] is not UNSIGNED_BYTE, UNSIGNED_SHORT or "
                                           "UNSIGNED_INT",
                                           prim.indices));
        }
        std::vector<unsigned char> bytes;
        bytes.reserve(indexCount * 4);
        for (draco::FaceIndex f(0); f < mesh->num_faces(); ++f)
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t index = mesh->face(f)[k].value();
                if (index > maximum)
                    ctx_.fail(inf, fmt::format("Draco index {} does not fit accessors[{}]", index,
                                               prim.indices));
                if (maximum == 0xFF)
                    append(bytes, static_cast<std::uint8_t>(index));
                else if (maximum == 0xFFFF)
                    append(bytes, static_cast<std::uint16_t>(index));
                else
                    append(bytes, index);
            }
        point(prim.indices, appendView(model_, target, bytes), viewIndex, inf);
    }

private:
    std::pair<const unsigned char*, std::size_t> viewBytes(int view, const std::string& field) {
        if (static_cast<std::size_t>(view) >= model_.bufferViews.size())
            ctx_.fail(field, fmt::format("index {} out of range ({} bufferViews)", view,
                                         model_.bufferViews.size()));
        const tinygltf::BufferView& bv = model_.bufferViews[static_cast<std::size_t>(view)];
        if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model_.buffers.size())
            ctx_.fail(fmt::format("bufferViews[{}].buffer", view), "out of range");
        const auto& data = model_.buffers[static_cast<std::size_t>(bv.buffer)].data;
        if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
            ctx_.fail(fmt::format("bufferViews[{}]", view),
                      fmt::format("byteOffset {} + byteLength {} exceeds buffers[{}] ({} bytes)",
                                  bv.byteOffset, bv.byteLength, bv.buffer, data.size()));
        return {data.data() + bv.byteOffset, bv.byteLength};
    }

    tinygltf::Accessor& accessor(int index, const std::string& field) {
        if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size())
            ctx_.fail(field, fmt::format("accessor index {} out of range ({} accessors)", index,
                                         model_.accessors.size()));
        return model_.accessors[static_cast<std::size_t>(index)];
    }

    // Points accessor `index` at the decoded view. An accessor two compressed primitives
    // share must come from the same Draco data, or one of them would read the other's.
    void point(int index, int view, int source, const std::string& field) {
        const auto [it, inserted] = sources_.emplace(index, source);
        if (!inserted && it->second != source)
            ctx_.fail(field, fmt::format("accessors[{}] is decoded from bufferViews[{}] and "
                                         "bufferViews[{}]",
                                         index, it->second, source));
        tinygltf::Accessor& acc = model_.accessors[static_cast<std::size_t>(index)];
        acc.bufferView = view;
        acc.byteOffset = 0;
        acc.sparse.isSparse = false;
    }

    const Context& ctx_;
    tinygltf::Model& model_;
    std::map<int, int> sources_;
};

}  // namespace

std::vector<int> stubDracoIndexViews(nlohmann::json& doc) {
    std::vector<int> stubbed;
    const auto meshes = doc.find("meshes");
    const auto accessors = doc.find("accessors");
    const auto views = doc.find("bufferViews");
    if (meshes == doc.end() || accessors == doc.end() || views == doc.end() || views->empty())
        return stubbed;
    // Pass 1 has checked the shapes of these arrays and the range of every index.
    for (const auto& mesh : *meshes)
        for (const auto& prim : mesh.value("primitives", nlohmann::json::array())) {
            const auto ext = prim.find("extensions");
            if (ext == prim.end() || !ext->is_object() || !ext->contains(kExtension)) continue;
            const auto indices = prim.find("indices");
            if (indices == prim.end()) continue;
            auto& acc = (*accessors)[indices->get<std::size_t>()];
            if (acc.contains("bufferView")) continue;
            acc["bufferView"] = 0;
            stubbed.push_back(indices->get<int>());
        }
    return stubbed;
}

void restoreDracoIndexViews(const std::vector<int>& stubbed, tinygltf::Model& model) {
    for (const int a : stubbed)
        if (a >= 0 && static_cast<std::size_t>(a) < model.accessors.size())
            model.accessors[static_cast<std::size_t>(a)].bufferView = -1;
}

void decodeDracoPrimitives(const Context& ctx, tinygltf::Model& model) {
    DracoDecoder decoder(ctx, model);
    for (std::size_t m = 0; m < model.meshes.size(); ++m)
        for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p)
            decoder.decode(m, p);
}

}  // namespace gabortrace::gltf
