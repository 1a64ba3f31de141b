#include "output/image_output.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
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

long long Metadata::Entry::integer() const {
    switch (kind) {
        case Kind::Int:
            return i;
        case Kind::Float:
            // Beyond +-2^62 the value is no count this program wrote; clamp rather than overflow.
            return std::isfinite(f) ? std::llround(std::clamp(f, -4.6e18, 4.6e18)) : 0;
        case Kind::String:
            return 0;
    }
    return 0;
}

void Metadata::set(std::string name, double value) {
    entries.push_back({std::move(name), Entry::Kind::Float, {}, 0, value});
}

namespace {

// A temporary name beside the target, unique per process and call, keeping the extension so
// OIIO picks the right writer: ".<stem>.tmp<pid>_<n><ext>" (removeStaleTemporaries reads it).
std::string temporaryPrefix(const fs::path& target) {
    return "." + target.stem().string() + ".tmp";
}

fs::path temporaryPathFor(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    fs::path tmp = target;
    tmp.replace_filename(temporaryPrefix(target) + std::to_string(::getpid()) + "_" +
                         std::to_string(counter++) + target.extension().string());
    return tmp;
}

[[noreturn]] void throwErrno(const fs::path& path, const std::string& what, int error) {
    throw std::runtime_error(path.string() + ": " + what + ": " + std::strerror(error));
}

// Writes `bytes` to a new file `tmp` and flushes it to disk, checking every call: on a full
// disk write(2) or, for data the kernel had buffered, fsync(2) or close(2) fails. On failure
// the temporary is removed and the message names `target`.
void writeFileDurably(const fs::path& target, const fs::path& tmp,
                      std::span<const unsigned char> bytes) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) throwErrno(target, "cannot create a temporary file", errno);
    const auto failed = [&](const char* what, int error) {
        ::close(fd);
        ::unlink(tmp.c_str());
        throwErrno(target, what, error);
    };
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) failed("cannot write", n < 0 ? errno : ENOSPC);
        done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) failed("cannot write (flushing to disk)", errno);
    if (::close(fd) != 0) {
        const int error = errno;
        ::unlink(tmp.c_str());
        throwErrno(target, "cannot write (closing)", error);
    }
}

// After a rename, the folder's entry must reach the disk too, or a crash may lose it.
void syncFolder(const fs::path& file) {
    fs::path dir = file.parent_path();
    if (dir.empty()) dir = ".";
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;  // nothing to flush through; the rename itself succeeded
    ::fsync(fd);
    ::close(fd);
}

OIIO::TypeDesc toOiio(PixelType t) {
    switch (t) {
        case PixelType::Float:
            return OIIO::TypeDesc::FLOAT;
        case PixelType::Half:
            return OIIO::TypeDesc::HALF;
        case PixelType::UInt8:
            return OIIO::TypeDesc::UINT8;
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

StagedFile::~StagedFile() {
    if (temporary_.empty()) return;
    std::error_code ec;
    fs::remove(temporary_, ec);
}

void StagedFile::commit() {
    if (temporary_.empty()) throw std::logic_error(target_.string() + ": committed twice");
    std::error_code ec;
    fs::rename(temporary_, target_, ec);
    if (ec) {
        fs::remove(temporary_, ec);
        temporary_.clear();
        throw std::runtime_error(target_.string() + ": cannot move temporary file into place (" +
                                 ec.message() + ")");
    }
    temporary_.clear();
    syncFolder(target_);
}

int removeStaleTemporaries(const fs::path& target) {
    fs::path dir = target.parent_path();
    if (dir.empty()) dir = ".";
    const std::string prefix = temporaryPrefix(target), ext = target.extension().string();
    int removed = 0;
    std::error_code ec;
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator();
         it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (!name.starts_with(prefix) || !name.ends_with(ext)) continue;
        // ".<stem>.tmp<pid>_<n><ext>": the pid, then '_' and the counter.
        const std::string rest =
            name.substr(prefix.size(), name.size() - prefix.size() - ext.size());
        const auto underscore = rest.find('_');
        if (underscore == 0 || underscore == std::string::npos ||
            rest.find_first_not_of("0123456789_") != std::string::npos)
            continue;
        const long pid = std::stol(rest.substr(0, underscore));
        // kill(pid, 0) fails with ESRCH only when no such process exists; a live writer
        // (or one we may not signal, EPERM) keeps its temporary.
        if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)
            continue;
        std::error_code rm;
        if (fs::remove(it->path(), rm)) ++removed;
    }
    return removed;
}

StagedFile stageImage(const fs::path& path, const ImageSpecOut& spec,
                      std::span<const float> pixels) {
    const std::size_t nc = spec.channels.size();
    if (spec.width <= 0 || spec.height <= 0 || nc == 0 ||
        pixels.size() != static_cast<std::size_t>(spec.width) * spec.height * nc) {
        throw std::runtime_error(path.string() + ": internal error, pixel buffer size mismatch");
    }
    checkOutputWritable(path);
    removeStaleTemporaries(path);
    const fs::path tmp = temporaryPathFor(path);
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) throw std::runtime_error(path.string() + ": " + OIIO::geterror());

    OIIO::ImageSpec s(spec.width, spec.height, static_cast<int>(nc), toOiio(spec.type));
    s.channelnames = spec.channels;
    if (!spec.channelTypes.empty()) {
        if (spec.channelTypes.size() != nc) {
            throw std::runtime_error(path.string() +
                                     ": internal error, channel type count mismatch");
        }
        for (PixelType t : spec.channelTypes)
            s.channelformats.push_back(toOiio(t));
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
            case Metadata::Entry::Kind::String:
                s.attribute(e.name, e.s);
                break;
            case Metadata::Entry::Kind::Int:
                if (e.i >= std::numeric_limits<int>::min() &&
                    e.i <= std::numeric_limits<int>::max()) {
                    s.attribute(e.name, static_cast<int>(e.i));
                } else {
                    const auto value = static_cast<double>(e.i);
                    s.attribute(e.name, OIIO::TypeDesc::DOUBLE, &value);
                }
                break;
            case Metadata::Entry::Kind::Float:
                s.attribute(e.name, static_cast<float>(e.f));
                break;
        }
    }
    if (spec.type == PixelType::Float || spec.type == PixelType::Half) {
        s.attribute("compression", "zip");
    }

    // Encoded in memory: OIIO's writers do not all report a failed fwrite (a full disk left a
    // truncated PNG and exit 0), while our own write(2) loop checks every call.
    // A writer without that (none of EXR, PNG, HDR, TIFF) writes the temporary itself, which
    // is then flushed and checked as far as the file system lets us.
    OIIO::Filesystem::IOVecOutput encoded;
    const bool inMemory = out->supports("ioproxy") && out->set_ioproxy(&encoded);
    const auto fail = [&](const std::string& what) {
        std::error_code ec;
        if (!inMemory) fs::remove(tmp, ec);
        throw std::runtime_error(path.string() + ": " + what);
    };
    // OIIO chooses the writer from the target's extension; open with the real format.
    if (!out->open(inMemory ? path.string() : tmp.string(), s)) fail(out->geterror());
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
    if (inMemory) {
        writeFileDurably(path, tmp, encoded.buffer());
    } else {
        const int fd = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
        const bool synced = fd >= 0 && ::fsync(fd) == 0;
        const int error = errno;
        if (fd >= 0) ::close(fd);
        if (!synced) fail(std::string("cannot write (flushing to disk): ") + std::strerror(error));
    }
    return StagedFile(path, tmp);
}

void writeImageAtomic(const fs::path& path, const ImageSpecOut& spec,
                      std::span<const float> pixels) {
    stageImage(path, spec, pixels).commit();
}

float linearToSrgb(float v) {
    if (!(v > 0.0f)) return 0.0f;
    if (v >= 1.0f) return 1.0f;
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

}  // namespace gabortrace
