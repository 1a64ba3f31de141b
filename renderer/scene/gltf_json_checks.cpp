// Pass 1 of the glTF loader: structural checks on the raw JSON, before tinygltf parses it.
// tinygltf silently drops fields of the wrong type, truncates indices to int, and
// dereferences some of them (primitive indices, image bufferViews) without bounds checks,
// so every reference, offset and resource is validated here, with the field's JSON path.
#include <algorithm>
#include <array>
#include <climits>
#include <optional>
#include <system_error>

#include <fmt/format.h>

#include "gltf_internal.h"
#include "noise_json.h"

namespace gabortrace::gltf {
namespace {

using Json = nlohmann::json;

using noisejson::describe;
using noisejson::element;
using noisejson::member;

// Entries of one top-level array (nodes, accessors, images, ...): far beyond real scenes, and
// a bound on what tinygltf allocates per entry for a file of millions of "{}".
constexpr std::size_t kMaxEntries = std::size_t{1} << 20;

// The data URI forms tinygltf decodes: base64 with one of these media types, exactly.
constexpr std::array<std::string_view, 7> kDataUriPrefixes = {
    "data:application/octet-stream;base64,", "data:application/gltf-buffer;base64,",
    "data:image/png;base64,",                "data:image/jpeg;base64,",
    "data:image/bmp;base64,",                "data:image/gif;base64,",
    "data:text/plain;base64,"};

bool isBase64Char(char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
           c == '+' || c == '/';
}

class Checker {
public:
    Checker(Context& ctx, const Json& doc, const FileContents& contents)
        : ctx_(ctx), doc_(doc), contents_(contents) {}

    void run() {
        if (!doc_.is_object()) ctx_.fail("", "the JSON root is not an object");
        checkAsset();
        checkExtensions();
        for (const char* name : {"accessors", "animations", "buffers", "bufferViews", "cameras",
                                 "images", "materials", "meshes", "nodes", "samplers", "scenes",
                                 "skins", "textures"})
            topArray(name);
        lightCount_ = countLights();

        reference(doc_, "scene", "", "scenes");
        forEach("buffers", [&](const Json& o, const std::string& p, std::size_t i) {
            checkBuffer(o, p, i);
        });
        forEach("bufferViews",
                [&](const Json& o, const std::string& p, std::size_t) { checkBufferView(o, p); });
        forEach("accessors",
                [&](const Json& o, const std::string& p, std::size_t) { checkAccessor(o, p); });
        forEach("images",
                [&](const Json& o, const std::string& p, std::size_t) { checkImage(o, p); });
        forEach("samplers",
                [&](const Json& o, const std::string& p, std::size_t) { checkSampler(o, p); });
        forEach("textures", [&](const Json& o, const std::string& p, std::size_t) {
            reference(o, "source", p, "images");
            reference(o, "sampler", p, "samplers");
        });
        forEach("materials",
                [&](const Json& o, const std::string& p, std::size_t) { checkMaterial(o, p); });
        forEach("meshes",
                [&](const Json& o, const std::string& p, std::size_t) { checkMesh(o, p); });
        forEach("cameras",
                [&](const Json& o, const std::string& p, std::size_t) { checkCamera(o, p); });
        forEach("nodes",
                [&](const Json& o, const std::string& p, std::size_t) { checkNode(o, p); });
        forEach("scenes", [&](const Json& o, const std::string& p, std::size_t) {
            referenceArray(o, "nodes", p, "nodes");
        });
        forEach("skins", [&](const Json& o, const std::string& p, std::size_t) {
            reference(o, "inverseBindMatrices", p, "accessors");
            reference(o, "skeleton", p, "nodes");
            if (!o.contains("joints")) ctx_.fail(member(p, "joints"), "missing (required)");
            referenceArray(o, "joints", p, "nodes");
        });
        forEach("animations",
                [&](const Json& o, const std::string& p, std::size_t) { checkAnimation(o, p); });
    }

private:
    // ---- generic helpers ----

    const Json* find(const Json& obj, std::string_view key) const {
        const auto it = obj.find(key);
        return it == obj.end() ? nullptr : &*it;
    }

    const Json* arrayField(const Json& obj, std::string_view key, const std::string& path) const {
        const Json* v = find(obj, key);
        if (v && !v->is_array())
            ctx_.fail(member(path, key), fmt::format("expected an array, got {}", describe(*v)));
        return v;
    }

    const Json* objectField(const Json& obj, std::string_view key, const std::string& path,
                            bool required = false) const {
        const Json* v = find(obj, key);
        if (!v && required) ctx_.fail(member(path, key), "missing (required)");
        if (v && !v->is_object())
            ctx_.fail(member(path, key), fmt::format("expected an object, got {}", describe(*v)));
        return v;
    }

    const Json* stringField(const Json& obj, std::string_view key, const std::string& path,
                            bool required = false) const {
        const Json* v = find(obj, key);
        if (!v && required) ctx_.fail(member(path, key), "missing (required)");
        if (v && !v->is_string())
            ctx_.fail(member(path, key), fmt::format("expected a string, got {}", describe(*v)));
        return v;
    }

    // tinygltf reads a field of the wrong type as absent (its default): "metallicFactor": "x"
    // would render as metal without a word.
    void numberField(const Json& obj, std::string_view key, const std::string& path) const {
        if (const Json* v = find(obj, key); v && !v->is_number())
            ctx_.fail(member(path, key), fmt::format("expected a number, got {}", describe(*v)));
    }
    void boolField(const Json& obj, std::string_view key, const std::string& path) const {
        if (const Json* v = find(obj, key); v && !v->is_boolean())
            ctx_.fail(member(path, key),
                      fmt::format("expected true or false, got {}", describe(*v)));
    }

    std::optional<std::uint64_t> unsignedField(const Json& obj, std::string_view key,
                                               const std::string& path, bool required = false,
                                               std::uint64_t minimum = 0,
                                               std::uint64_t maximum = UINT64_MAX) const {
        const Json* v = find(obj, key);
        if (!v) {
            if (required) ctx_.fail(member(path, key), "missing (required)");
            return std::nullopt;
        }
        if (!v->is_number_unsigned())
            ctx_.fail(member(path, key),
                      fmt::format("expected a non-negative integer, got {}", describe(*v)));
        const auto value = v->get<std::uint64_t>();
        if (value < minimum || value > maximum)
            ctx_.fail(member(path, key), fmt::format("{} is outside [{}, {}]", value, minimum,
                                                     maximum));
        return value;
    }

    void numberArrayField(const Json& obj, std::string_view key, const std::string& path,
                          std::size_t length) const {
        const Json* v = arrayField(obj, key, path);
        if (!v) return;
        if (v->size() != length)
            ctx_.fail(member(path, key),
                      fmt::format("has {} elements, expected {}", v->size(), length));
        for (const Json& x : *v)
            if (!x.is_number())
                ctx_.fail(member(path, key),
                          fmt::format("expected numbers, got {}", describe(x)));
    }

    std::size_t count(std::string_view name) const {
        if (name == "lights") return lightCount_;
        const Json* v = find(doc_, name);
        return v ? v->size() : 0;  // shapes checked by topArray()
    }

    void checkIndex(std::uint64_t value, const std::string& field, std::string_view target) const {
        const std::size_t n = count(target);
        if (value >= n)
            ctx_.fail(field, fmt::format("index {} out of range ({} has {} entries)", value,
                                         target, n));
    }

    void reference(const Json& obj, std::string_view key, const std::string& path,
                   std::string_view target, bool required = false) const {
        if (const auto v = unsignedField(obj, key, path, required))
            checkIndex(*v, member(path, key), target);
    }

    void referenceArray(const Json& obj, std::string_view key, const std::string& path,
                        std::string_view target) const {
        const Json* v = arrayField(obj, key, path);
        if (!v) return;
        const std::string field = member(path, key);
        for (std::size_t i = 0; i < v->size(); ++i) {
            const Json& x = (*v)[i];
            if (!x.is_number_unsigned())
                ctx_.fail(element(field, i),
                          fmt::format("expected a non-negative integer, got {}", describe(x)));
            checkIndex(x.get<std::uint64_t>(), element(field, i), target);
        }
    }

    void topArray(const char* name) const {
        const Json* v = arrayField(doc_, name, "");
        if (!v) return;
        if (v->size() > kMaxEntries)
            ctx_.fail(name, fmt::format("has {} entries, more than the {} this loader accepts",
                                        v->size(), kMaxEntries));
        for (std::size_t i = 0; i < v->size(); ++i)
            if (!(*v)[i].is_object())
                ctx_.fail(element(name, i),
                          fmt::format("expected an object, got {}", describe((*v)[i])));
    }

    template <typename F>
    void forEach(const char* name, F&& f) const {
        const Json* v = find(doc_, name);
        if (!v) return;
        for (std::size_t i = 0; i < v->size(); ++i) f((*v)[i], element(name, i), i);
    }

    std::uint64_t declaredBufferLength(std::size_t buffer) const {
        return doc_["buffers"][buffer]["byteLength"].get<std::uint64_t>();
    }

    // ---- sections ----

    void checkAsset() const {
        const Json* asset = objectField(doc_, "asset", "", true);
        const Json* version = stringField(*asset, "version", "asset", true);
        const std::string v = version->get<std::string>();
        if (v.rfind("2.", 0) != 0)
            ctx_.fail("asset.version", fmt::format("'{}' is not glTF 2.x", v));
        if (const Json* minVersion = stringField(*asset, "minVersion", "asset")) {
            const std::string m = minVersion->get<std::string>();
            if (m != "2.0")
                ctx_.fail("asset.minVersion",
                          fmt::format("'{}' is newer than the glTF 2.0 this loader reads", m));
        }
    }

    std::vector<std::string> stringList(const char* key) const {
        std::vector<std::string> out;
        const Json* v = arrayField(doc_, key, "");
        if (!v) return out;
        for (std::size_t i = 0; i < v->size(); ++i) {
            if (!(*v)[i].is_string())
                ctx_.fail(element(key, i),
                          fmt::format("expected a string, got {}", describe((*v)[i])));
            out.push_back((*v)[i].get<std::string>());
        }
        return out;
    }

    void checkExtensions() const {
        ctx_.setExtensionsUsed(stringList("extensionsUsed"));
        for (const std::string& name : stringList("extensionsRequired"))
            if (!isSupportedExtension(name))
                ctx_.fail("extensionsRequired",
                          isFallbackExtension(name)
                              ? fmt::format("extension {} is required but not supported (no "
                                            "decoder for its images, and a required extension "
                                            "leaves no PNG/JPEG fallback)",
                                            name)
                              : fmt::format("extension {} is required but not supported", name));
        for (const std::string& name : stringList("extensionsUsed"))
            if (!isSupportedExtension(name) && !isFallbackExtension(name))
                ctx_.warnOnce("extension:" + name,
                              fmt::format("extension {} is not supported; ignored", name));
    }

    std::size_t countLights() const {
        const Json* ext = objectField(doc_, "extensions", "");
        if (!ext) return 0;
        const Json* lp = objectField(*ext, "KHR_lights_punctual", "extensions");
        if (!lp) return 0;
        const std::string path = "extensions.KHR_lights_punctual";
        const Json* lights = arrayField(*lp, "lights", path);
        if (!lights) return 0;
        for (std::size_t i = 0; i < lights->size(); ++i) {
            const Json& l = (*lights)[i];
            const std::string p = element(member(path, "lights"), i);
            if (!l.is_object())
                ctx_.fail(p, fmt::format("expected an object, got {}", describe(l)));
            const std::string type = stringField(l, "type", p, true)->get<std::string>();
            if (type != "point" && type != "spot" && type != "directional")
                ctx_.fail(member(p, "type"),
                          fmt::format("'{}' is not point, spot or directional", type));
            if (type == "spot") objectField(l, "spot", p, true);
            numberArrayField(l, "color", p, 3);
        }
        return lights->size();
    }

    // Checks a buffer's data source and that it holds byteLength bytes.
    void checkBuffer(const Json& o, const std::string& p, std::size_t index) const {
        const std::uint64_t length = *unsignedField(o, "byteLength", p, true, 1);
        const Json* uriValue = stringField(o, "uri", p);
        // EXT_meshopt_compression's fallback buffers hold nothing: decoding fills them.
        if (!uriValue && isMeshoptFallbackBuffer(o)) return;
        if (!uriValue) {
            if (!contents_.binary || index != 0)
                ctx_.fail(p, "has no uri (only the first buffer of a .glb may use its BIN chunk)");
            if (!contents_.hasBin) ctx_.fail(p, "has no uri and the .glb has no BIN chunk");
            if (length > contents_.binLength)
                ctx_.fail(member(p, "byteLength"),
                          fmt::format("{} exceeds the .glb BIN chunk ({} bytes)", length,
                                      contents_.binLength));
            return;
        }
        const std::string uri = uriValue->get<std::string>();
        const std::string field = member(p, "uri");
        if (isDataUri(uri)) {
            const std::uint64_t decoded = dataUriLength(uri, field);
            if (decoded != length)
                ctx_.fail(member(p, "byteLength"),
                          fmt::format("{} but its data URI holds {} bytes", length, decoded));
            return;
        }
        const std::uint64_t size = externalFileSize(uri, field);
        if (size != length)
            ctx_.fail(member(p, "byteLength"),
                      fmt::format("{} but '{}' holds {} bytes", length, uri, size));
    }

    // The byte count tinygltf's decoder will produce, after checking the URI's form.
    std::uint64_t dataUriLength(const std::string& uri, const std::string& field) const {
        const auto prefix =
            std::find_if(kDataUriPrefixes.begin(), kDataUriPrefixes.end(),
                         [&](std::string_view pre) { return uri.starts_with(pre); });
        if (prefix == kDataUriPrefixes.end()) {
            const std::string head = uri.substr(0, std::min(uri.find(','), std::size_t{48}));
            ctx_.fail(field, fmt::format("data URI '{}' is not supported (expected base64 with "
                                         "application/octet-stream, application/gltf-buffer or "
                                         "an image type)",
                                         head));
        }
        if (uri.size() > static_cast<std::size_t>(INT_MAX))
            ctx_.fail(field, "data URI exceeds 2 GiB");
        const std::size_t start = prefix->size();
        std::size_t end = start;
        while (end < uri.size() && isBase64Char(uri[end])) ++end;
        for (std::size_t i = end; i < uri.size(); ++i)
            if (uri[i] != '=')
                ctx_.fail(field, fmt::format("invalid base64 character '{}' at offset {}",
                                             uri[i], i));
        const std::size_t chars = end - start;
        const std::size_t decoded = chars / 4 * 3 + (chars % 4 > 1 ? chars % 4 - 1 : 0);
        if (decoded == 0) ctx_.fail(field, "data URI holds no data");
        return decoded;
    }

    std::uint64_t externalFileSize(const std::string& uri, const std::string& field) const {
        if (uri.empty()) ctx_.fail(field, "is empty");
        if (const auto colon = uri.find(':');
            colon != std::string::npos && uri.find('/') > colon && colon > 1)
            ctx_.fail(field, fmt::format("'{}' is not a relative file reference", uri));
        const std::filesystem::path path = resolveUri(ctx_, uri);
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec))
            ctx_.fail(field, fmt::format("file '{}' not found ({})", uri, path.string()));
        const auto size = std::filesystem::file_size(path, ec);
        if (ec) ctx_.fail(field, fmt::format("cannot read '{}': {}", path.string(), ec.message()));
        if (size == 0) ctx_.fail(field, fmt::format("file '{}' is empty", path.string()));
        return size;
    }

    void checkBufferView(const Json& o, const std::string& p) const {
        reference(o, "buffer", p, "buffers", true);
        const std::uint64_t offset = unsignedField(o, "byteOffset", p).value_or(0);
        const std::uint64_t length = *unsignedField(o, "byteLength", p, true, 1);
        if (const auto stride = unsignedField(o, "byteStride", p, false, 4, 252);
            stride && *stride % 4 != 0)
            ctx_.fail(member(p, "byteStride"), fmt::format("{} is not a multiple of 4", *stride));
        const std::size_t buffer = o["buffer"].get<std::size_t>();
        const std::uint64_t bufferLength = declaredBufferLength(buffer);
        if (offset > bufferLength || length > bufferLength - offset)
            ctx_.fail(p, fmt::format("byteOffset {} + byteLength {} exceeds buffers[{}].byteLength "
                                     "{}",
                                     offset, length, buffer, bufferLength));
    }

    void componentType(const Json& o, const std::string& p,
                       std::initializer_list<std::uint64_t> allowed) const {
        const std::uint64_t type = *unsignedField(o, "componentType", p, true);
        if (std::find(allowed.begin(), allowed.end(), type) == allowed.end())
            ctx_.fail(member(p, "componentType"),
                      fmt::format("{} is not a valid component type here", type));
    }

    void checkAccessor(const Json& o, const std::string& p) const {
        reference(o, "bufferView", p, "bufferViews");
        if (o.contains("byteOffset") && !o.contains("bufferView"))
            ctx_.fail(member(p, "byteOffset"), "is defined without a bufferView");
        unsignedField(o, "byteOffset", p);
        componentType(o, p, {TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                             TINYGLTF_COMPONENT_TYPE_SHORT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_COMPONENT_TYPE_FLOAT});
        const std::uint64_t count = *unsignedField(o, "count", p, true, 1);
        const std::string type = stringField(o, "type", p, true)->get<std::string>();
        static constexpr std::array<std::string_view, 7> kTypes = {
            "SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
        if (std::find(kTypes.begin(), kTypes.end(), type) == kTypes.end())
            ctx_.fail(member(p, "type"), fmt::format("'{}' is not an accessor type", type));
        if (const Json* n = find(o, "normalized"); n && !n->is_boolean())
            ctx_.fail(member(p, "normalized"), fmt::format("expected a boolean, got {}",
                                                           describe(*n)));
        const Json* sparse = objectField(o, "sparse", p);
        if (!sparse) return;
        const std::string sp = member(p, "sparse");
        // tinygltf keeps the sparse fields in ints.
        unsignedField(*sparse, "count", sp, true, 1, std::min<std::uint64_t>(count, INT_MAX));
        const Json* indices = objectField(*sparse, "indices", sp, true);
        const std::string ip = member(sp, "indices");
        reference(*indices, "bufferView", ip, "bufferViews", true);
        unsignedField(*indices, "byteOffset", ip, false, 0, INT_MAX);
        componentType(*indices, ip,
                      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                       TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                       TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
        const Json* values = objectField(*sparse, "values", sp, true);
        const std::string vp = member(sp, "values");
        reference(*values, "bufferView", vp, "bufferViews", true);
        unsignedField(*values, "byteOffset", vp, false, 0, INT_MAX);
    }

    void checkImage(const Json& o, const std::string& p) const {
        const Json* uri = stringField(o, "uri", p);
        const bool hasView = o.contains("bufferView");
        if (uri && hasView) ctx_.fail(p, "defines both uri and bufferView");
        if (!uri && !hasView) ctx_.fail(p, "defines neither uri nor bufferView");
        stringField(o, "mimeType", p);
        if (hasView) {
            reference(o, "bufferView", p, "bufferViews", true);
            return;
        }
        const std::string u = uri->get<std::string>();
        if (isDataUri(u))
            dataUriLength(u, member(p, "uri"));
        else
            externalFileSize(u, member(p, "uri"));
    }

    void checkSampler(const Json& o, const std::string& p) const {
        const auto oneOf = [&](const char* key, std::initializer_list<std::uint64_t> allowed,
                               const char* what) {
            const auto v = unsignedField(o, key, p);
            if (v && std::find(allowed.begin(), allowed.end(), *v) == allowed.end())
                ctx_.fail(member(p, key), fmt::format("{} is not a {}", *v, what));
        };
        oneOf("wrapS", {33071, 33648, 10497}, "wrap mode");
        oneOf("wrapT", {33071, 33648, 10497}, "wrap mode");
        oneOf("magFilter", {9728, 9729}, "magnification filter");
        oneOf("minFilter", {9728, 9729, 9984, 9985, 9986, 9987}, "minification filter");
    }

    void textureInfo(const Json& o, std::string_view key, const std::string& p) const {
        const Json* info = objectField(o, key, p);
        if (!info) return;
        const std::string ip = member(p, key);
        reference(*info, "index", ip, "textures", true);
        unsignedField(*info, "texCoord", ip, false, 0, INT_MAX);
    }

    void checkMaterial(const Json& o, const std::string& p) const {
        if (const Json* pbr = objectField(o, "pbrMetallicRoughness", p)) {
            const std::string pp = member(p, "pbrMetallicRoughness");
            textureInfo(*pbr, "baseColorTexture", pp);
            textureInfo(*pbr, "metallicRoughnessTexture", pp);
            numberArrayField(*pbr, "baseColorFactor", pp, 4);
            numberField(*pbr, "metallicFactor", pp);
            numberField(*pbr, "roughnessFactor", pp);
        }
        numberField(o, "alphaCutoff", p);
        boolField(o, "doubleSided", p);
        textureInfo(o, "normalTexture", p);
        textureInfo(o, "occlusionTexture", p);
        textureInfo(o, "emissiveTexture", p);
        numberArrayField(o, "emissiveFactor", p, 3);
        // tinygltf drops an extension that is not an object: refuse it here, before it would
        // silently render as plain glTF.
        if (const Json* extensions = objectField(o, "extensions", p)) {
            const std::string ep = member(p, "extensions");
            for (const std::string_view name : supportedGltfExtensions())
                if (name.substr(0, 14) == "KHR_materials_") objectField(*extensions, name, ep);
        }
        if (const Json* mode = stringField(o, "alphaMode", p)) {
            const std::string m = mode->get<std::string>();
            if (m != "OPAQUE" && m != "MASK" && m != "BLEND")
                ctx_.fail(member(p, "alphaMode"),
                          fmt::format("'{}' is not OPAQUE, MASK or BLEND", m));
        }
    }

    void checkMesh(const Json& o, const std::string& p) const {
        const Json* prims = arrayField(o, "primitives", p);
        if (!prims) ctx_.fail(member(p, "primitives"), "missing (required)");
        if (prims->empty()) ctx_.fail(member(p, "primitives"), "is empty");
        for (std::size_t j = 0; j < prims->size(); ++j) {
            const Json& prim = (*prims)[j];
            const std::string pp = element(member(p, "primitives"), j);
            if (!prim.is_object())
                ctx_.fail(pp, fmt::format("expected an object, got {}", describe(prim)));
            const Json* attrs = objectField(prim, "attributes", pp, true);
            for (const auto& [name, value] : attrs->items()) {
                (void)value;
                reference(*attrs, name, member(pp, "attributes"), "accessors");
            }
            reference(prim, "indices", pp, "accessors");
            reference(prim, "material", pp, "materials");
            unsignedField(prim, "mode", pp, false, 0, 6);
            if (const Json* targets = arrayField(prim, "targets", pp)) {
                for (std::size_t k = 0; k < targets->size(); ++k) {
                    const std::string tp = element(member(pp, "targets"), k);
                    if (!(*targets)[k].is_object())
                        ctx_.fail(tp, "expected an object");
                    for (const auto& [name, value] : (*targets)[k].items()) {
                        (void)value;
                        reference((*targets)[k], name, tp, "accessors");
                    }
                }
            }
        }
    }

    void checkCamera(const Json& o, const std::string& p) const {
        const std::string type = stringField(o, "type", p, true)->get<std::string>();
        if (type != "perspective" && type != "orthographic")
            ctx_.fail(member(p, "type"), fmt::format("'{}' is not perspective or orthographic",
                                                     type));
        const Json* params = objectField(o, type, p, true);
        const std::string pp = member(p, type);
        const auto number = [&](const char* key) {
            const Json* v = find(*params, key);
            if (!v) ctx_.fail(member(pp, key), "missing (required)");
            if (!v->is_number())
                ctx_.fail(member(pp, key), fmt::format("expected a number, got {}", describe(*v)));
        };
        if (type == "perspective") {
            number("yfov");
            number("znear");
        } else {
            for (const char* key : {"xmag", "ymag", "zfar", "znear"}) number(key);
        }
    }

    void checkNode(const Json& o, const std::string& p) const {
        referenceArray(o, "children", p, "nodes");
        reference(o, "mesh", p, "meshes");
        reference(o, "camera", p, "cameras");
        reference(o, "skin", p, "skins");
        numberArrayField(o, "matrix", p, 16);
        numberArrayField(o, "translation", p, 3);
        numberArrayField(o, "rotation", p, 4);
        numberArrayField(o, "scale", p, 3);
        if (o.contains("matrix") &&
            (o.contains("translation") || o.contains("rotation") || o.contains("scale")))
            ctx_.fail(member(p, "matrix"), "is defined together with translation/rotation/scale");
        if (const Json* ext = objectField(o, "extensions", p))
            if (const Json* lp = objectField(*ext, "KHR_lights_punctual", member(p, "extensions")))
                reference(*lp, "light", member(p, "extensions.KHR_lights_punctual"), "lights",
                          true);
    }

    void checkAnimation(const Json& o, const std::string& p) const {
        const Json* samplers = arrayField(o, "samplers", p);
        const std::size_t samplerCount = samplers ? samplers->size() : 0;
        for (std::size_t i = 0; samplers && i < samplers->size(); ++i) {
            const std::string sp = element(member(p, "samplers"), i);
            if (!(*samplers)[i].is_object()) ctx_.fail(sp, "expected an object");
            reference((*samplers)[i], "input", sp, "accessors", true);
            reference((*samplers)[i], "output", sp, "accessors", true);
        }
        const Json* channels = arrayField(o, "channels", p);
        for (std::size_t i = 0; channels && i < channels->size(); ++i) {
            const Json& c = (*channels)[i];
            const std::string cp = element(member(p, "channels"), i);
            if (!c.is_object()) ctx_.fail(cp, "expected an object");
            const std::uint64_t s = *unsignedField(c, "sampler", cp, true);
            if (s >= samplerCount)
                ctx_.fail(member(cp, "sampler"),
                          fmt::format("index {} out of range ({} has {} samplers)", s, p,
                                      samplerCount));
            if (const Json* target = objectField(c, "target", cp, true))
                reference(*target, "node", member(cp, "target"), "nodes");
        }
    }

    Context& ctx_;
    const Json& doc_;
    const FileContents& contents_;
    std::size_t lightCount_ = 0;
};

}  // namespace

bool isDataUri(std::string_view uri) { return uri.starts_with("data:"); }

std::filesystem::path resolveUri(const Context& ctx, std::string_view uri) {
    // Decoded the way tinygltf decodes it (dlib's urldecode: %XX, and '+' as a space), so
    // that the file checked here is the file tinygltf will read.
    const auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return 0;
    };
    std::string decoded;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            decoded += ' ';
        } else if (uri[i] == '%' && uri.size() > i + 2) {
            decoded += static_cast<char>(hex(uri[i + 1]) << 4 | hex(uri[i + 2]));
            i += 2;
        } else {
            decoded += uri[i];
        }
    }
    return ctx.baseDir() / decoded;
}

void checkGltfJson(Context& ctx, const nlohmann::json& doc, const FileContents& contents) {
    Checker(ctx, doc, contents).run();
}

}  // namespace gabortrace::gltf
