// Test helper: builds small glTF files (a JSON document plus one binary buffer) and writes
// them as .gltf with an external .bin, .gltf with a data URI, or .glb, so that loader tests
// can start from a valid file and break exactly one field.
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace gabortrace::test {

// A fresh, empty folder for the running test.
inline std::filesystem::path freshTestDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "gabortrace_gltf" /
                                (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline void writeBytes(const std::filesystem::path& path, const void* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

inline void writeText(const std::filesystem::path& path, const std::string& text) {
    writeBytes(path, text.data(), text.size());
}

inline std::string base64(const std::vector<unsigned char>& data) {
    static const char* kAlphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    std::size_t i = 0;
    for (; i + 2 < data.size(); i += 3) {
        const std::uint32_t v = data[i] << 16 | data[i + 1] << 8 | data[i + 2];
        for (int k = 18; k >= 0; k -= 6)
            out += kAlphabet[(v >> k) & 63];
    }
    if (i + 1 == data.size()) {
        const std::uint32_t v = data[i] << 16;
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += "==";
    } else if (i + 2 == data.size()) {
        const std::uint32_t v = data[i] << 16 | data[i + 1] << 8;
        out += kAlphabet[(v >> 18) & 63];
        out += kAlphabet[(v >> 12) & 63];
        out += kAlphabet[(v >> 6) & 63];
        out += '=';
    }
    return out;
}

// A .glb file: the header, the JSON chunk (space-padded) and the BIN chunk (zero-padded).
inline std::vector<unsigned char> glbContainer(const nlohmann::json& doc,
                                               std::vector<unsigned char> chunk) {
    std::string json = doc.dump();
    while (json.size() % 4)
        json += ' ';
    while (chunk.size() % 4)
        chunk.push_back(0);
    std::vector<unsigned char> out;
    const auto u32 = [&](std::uint32_t v) {
        for (int k = 0; k < 4; ++k)
            out.push_back(static_cast<unsigned char>(v >> (8 * k)));
    };
    u32(0x46546C67);  // "glTF"
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + chunk.size()));
    u32(static_cast<std::uint32_t>(json.size()));
    u32(0x4E4F534A);  // "JSON"
    out.insert(out.end(), json.begin(), json.end());
    u32(static_cast<std::uint32_t>(chunk.size()));
    u32(0x004E4942);  // "BIN"
    out.insert(out.end(), chunk.begin(), chunk.end());
    return out;
}

class GltfBuilder {
public:
    nlohmann::json doc;
    std::vector<unsigned char> bin;

    GltfBuilder() {
        doc = {{"asset", {{"version", "2.0"}}},
               {"buffers", nlohmann::json::array()},
               {"bufferViews", nlohmann::json::array()},
               {"accessors", nlohmann::json::array()}};
    }

    // Appends bytes to the buffer (4-byte aligned) as a new bufferView; returns its index.
    int addView(const void* data, std::size_t size, int stride = 0) {
        while (bin.size() % 4)
            bin.push_back(0);
        const std::size_t offset = bin.size();
        bin.resize(offset + size);
        std::memcpy(bin.data() + offset, data, size);
        nlohmann::json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}};
        if (stride) view["byteStride"] = stride;
        doc["bufferViews"].push_back(view);
        return static_cast<int>(doc["bufferViews"].size() - 1);
    }

    template <typename T>
    int addView(const std::vector<T>& values, int stride = 0) {
        return addView(values.data(), values.size() * sizeof(T), stride);
    }

    int addAccessor(int view, int componentType, std::size_t count, const char* type,
                    std::size_t byteOffset = 0, bool normalized = false) {
        nlohmann::json a = {{"componentType", componentType}, {"count", count}, {"type", type}};
        if (view >= 0) a["bufferView"] = view;
        if (byteOffset) a["byteOffset"] = byteOffset;
        if (normalized) a["normalized"] = true;
        doc["accessors"].push_back(a);
        return static_cast<int>(doc["accessors"].size() - 1);
    }

    int addFloats(const std::vector<float>& v, const char* type, int components) {
        return addAccessor(addView(v), 5126, v.size() / static_cast<std::size_t>(components), type);
    }

    int addIndices(const std::vector<std::uint16_t>& v) {
        return addAccessor(addView(v), 5123, v.size(), "SCALAR");
    }

    int addMesh(const nlohmann::json& primitive) {
        doc["meshes"].push_back({{"primitives", nlohmann::json::array({primitive})}});
        return static_cast<int>(doc["meshes"].size() - 1);
    }

    int addNode(const nlohmann::json& node) {
        doc["nodes"].push_back(node);
        return static_cast<int>(doc["nodes"].size() - 1);
    }

    // A unit right triangle in the XY plane (indexed, with normals) and one node showing it.
    static GltfBuilder triangle() {
        GltfBuilder b;
        const int pos = b.addFloats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
        const int nrm = b.addFloats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3", 3);
        const int idx = b.addIndices({0, 1, 2});
        b.addMesh({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"indices", idx}});
        b.addNode({{"mesh", 0}});
        b.doc["scenes"] = {{{"nodes", {0}}}};
        b.doc["scene"] = 0;
        return b;
    }

    // .gltf with the buffer in `<name>.bin` beside it.
    std::filesystem::path writeGltf(const std::filesystem::path& dir,
                                    const std::string& name) const {
        const std::string binName = name + ".bin";
        writeBytes(dir / binName, bin.data(), bin.size());
        nlohmann::json d = doc;
        d["buffers"] = {{{"uri", binName}, {"byteLength", bin.size()}}};
        writeText(dir / (name + ".gltf"), d.dump(2));
        return dir / (name + ".gltf");
    }

    // .gltf with the buffer inlined as a base64 data URI.
    std::filesystem::path writeEmbedded(const std::filesystem::path& dir,
                                        const std::string& name) const {
        nlohmann::json d = doc;
        d["buffers"] = {{{"uri", "data:application/octet-stream;base64," + base64(bin)},
                         {"byteLength", bin.size()}}};
        writeText(dir / (name + ".gltf"), d.dump(2));
        return dir / (name + ".gltf");
    }

    std::vector<unsigned char> glbBytes() const {
        nlohmann::json d = doc;
        d["buffers"] = {{{"byteLength", bin.size()}}};
        return glbContainer(d, bin);
    }

    std::filesystem::path writeGlb(const std::filesystem::path& dir,
                                   const std::string& name) const {
        const std::vector<unsigned char> bytes = glbBytes();
        writeBytes(dir / (name + ".glb"), bytes.data(), bytes.size());
        return dir / (name + ".glb");
    }
};

}  // namespace gabortrace::test
