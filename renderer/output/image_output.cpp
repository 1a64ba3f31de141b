#include "output/image_output.h"

#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace gabortrace {
namespace fs = std::filesystem;

void Metadata::set(std::string name, std::string value) {
    entries.push_back({std::move(name), Entry::Kind::String, std::move(value), 0, 0.0});
}
void Metadata::set(std::string name, long long value) {
    entries.push_back({std::move(name), Entry::Kind::Int, {}, value, 0.0});
}
void Metadata::set(std::string name, double value) {
    entries.push_back({std::move(name), Entry::Kind::Float, {}, 0, value});
}

namespace {

// A temporary name beside the target, unique per process and call, keeping the extension so
// OIIO picks the right writer.
fs::path temporaryPathFor(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    fs::path tmp = target;
    tmp.replace_filename("." + target.stem().string() + ".tmp" + std::to_string(::getpid()) +
                         "_" + std::to_string(counter++) + target.extension().string());
    return tmp;
}

OIIO::TypeDesc toOiio(PixelType t) {
    switch (t) {
        case PixelType::Float: return OIIO::TypeDesc::FLOAT;
        case PixelType::Half: return OIIO::TypeDesc::HALF;
        case PixelType::UInt8: return OIIO::TypeDesc::UINT8;
    }
    return OIIO::TypeDesc::FLOAT;
}

}  // namespace

void checkOutputWritable(const fs::path& path) {
    if (path.empty()) throw std::runtime_error("output path is empty");
    if (fs::is_directory(path)) {
        throw std::runtime_error(path.string() + ": is a directory, not an output file");
    }
    fs::path dir = path.parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
        throw std::runtime_error(path.string() + ": cannot create output folder " + dir.string() +
                                 (ec ? " (" + ec.message() + ")" : ""));
    }
    // access(W_OK) is no proof: it says yes to root for folders where nothing can be created
    // (such as /proc). Creating and removing a file there is.
    const fs::path probe = temporaryPathFor(path);
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
    if (fd < 0) {
        throw std::runtime_error(path.string() + ": output folder " + dir.string() +
                                 " is not writable (" + std::strerror(errno) + ")");
    }
    ::close(fd);
    ::unlink(probe.c_str());
    if (!OIIO::ImageOutput::create(path.string())) {
        throw std::runtime_error(path.string() + ": no image writer for extension '" +
                                 path.extension().string() + "'");
    }
}

void writeImageAtomic(const fs::path& path, const ImageSpecOut& spec,
                      std::span<const float> pixels) {
    const std::size_t nc = spec.channels.size();
    if (spec.width <= 0 || spec.height <= 0 || nc == 0 ||
        pixels.size() != static_cast<std::size_t>(spec.width) * spec.height * nc) {
        throw std::runtime_error(path.string() + ": internal error, pixel buffer size mismatch");
    }
    checkOutputWritable(path);
    const fs::path tmp = temporaryPathFor(path);
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) throw std::runtime_error(path.string() + ": " + OIIO::geterror());

    OIIO::ImageSpec s(spec.width, spec.height, static_cast<int>(nc), toOiio(spec.type));
    s.channelnames = spec.channels;
    if (!spec.channelTypes.empty()) {
        if (spec.channelTypes.size() != nc) {
            throw std::runtime_error(path.string() + ": internal error, channel type count mismatch");
        }
        for (PixelType t : spec.channelTypes) s.channelformats.push_back(toOiio(t));
    }
    s.x = spec.x;
    s.y = spec.y;
    s.full_x = 0;
    s.full_y = 0;
    s.full_width = spec.fullWidth > 0 ? spec.fullWidth : spec.width;
    s.full_height = spec.fullHeight > 0 ? spec.fullHeight : spec.height;
    if (spec.fullWidth <= 0 && spec.fullHeight <= 0) {
        s.full_x = spec.x;
        s.full_y = spec.y;
    }
    s.alpha_channel = -1;
    for (std::size_t c = 0; c < nc; ++c) {
        if (spec.channels[c] == "A" || spec.channels[c].ends_with(".A")) {
            s.alpha_channel = static_cast<int>(c);
        }
    }
    for (const auto& e : spec.metadata.entries) {
        switch (e.kind) {
            case Metadata::Entry::Kind::String: s.attribute(e.name, e.s); break;
            case Metadata::Entry::Kind::Int: s.attribute(e.name, static_cast<int>(e.i)); break;
            case Metadata::Entry::Kind::Float:
                s.attribute(e.name, static_cast<float>(e.f));
                break;
        }
    }
    if (spec.type == PixelType::Float || spec.type == PixelType::Half) {
        s.attribute("compression", "zip");
    }

    auto fail = [&](const std::string& what) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw std::runtime_error(path.string() + ": " + what);
    };
    // OIIO chooses the writer from the temporary's extension; open with the real format.
    if (!out->open(tmp.string(), s)) fail(out->geterror());
    bool ok;
    if (spec.type == PixelType::UInt8) {
        std::vector<unsigned char> q(pixels.size());
        std::transform(pixels.begin(), pixels.end(), q.begin(), [](float v) {
            const float c = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
            return static_cast<unsigned char>(std::lround(c * 255.0f));
        });
        ok = out->write_image(OIIO::TypeDesc::UINT8, q.data());
    } else {
        ok = out->write_image(OIIO::TypeDesc::FLOAT, pixels.data());
    }
    if (!ok) fail(out->geterror());
    if (!out->close()) fail(out->geterror());
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) fail("cannot move temporary file into place (" + ec.message() + ")");
}

float linearToSrgb(float v) {
    if (!(v > 0.0f)) return 0.0f;
    if (v >= 1.0f) return 1.0f;
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

}  // namespace gabortrace
