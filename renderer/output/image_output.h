// Writing images to disk: float EXR with named channels and header metadata, and 8-bit
// PNG. Every write goes to a temporary file beside the target and is renamed into place,
// so a failed or interrupted write never leaves a half-written output.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace gabortrace {

// One header attribute: a name and a string, int or float value. EXR headers hold 32-bit ints
// only: an Int beyond them (the ray count of a large render) is written as a double, exact to
// 2^53, and read back through integer().
struct Metadata {
    struct Entry {
        std::string name;
        enum class Kind { String, Int, Float } kind;
        std::string s;
        long long i = 0;
        double f = 0.0;
        // The value as an integer: Int as is, Float rounded (0 for strings).
        long long integer() const;
    };
    std::vector<Entry> entries;

    void set(std::string name, std::string value);
    void set(std::string name, const char* value) { set(std::move(name), std::string(value)); }
    void set(std::string name, long long value);
    void set(std::string name, int value) { set(std::move(name), static_cast<long long>(value)); }
    void set(std::string name, double value);
};

enum class PixelType { Float, Half, UInt8 };

struct ImageSpecOut {
    int width = 0, height = 0;
    std::vector<std::string> channels;  // e.g. {"Y"} or {"R","G","B","A"}
    PixelType type = PixelType::Float;
    Metadata metadata;
    // Optional, for multi-layer EXRs; the defaults keep the plain behaviour above.
    std::vector<PixelType> channelTypes;  // one per channel (Float/Half); empty = `type`
    int x = 0, y = 0;                     // data window origin in the display window
    int fullWidth = 0, fullHeight = 0;    // display window; 0 = width, height
};

// A file written in full to a temporary beside its target and flushed to disk (fsync), not
// yet in place: commit() renames it over the target, so files staged together can be put in
// place together once all of them are safely written. Destroyed uncommitted (a failure
// elsewhere), it removes the temporary.
class StagedFile {
public:
    StagedFile(std::filesystem::path target, std::filesystem::path temporary)
        : target_(std::move(target)), temporary_(std::move(temporary)) {}
    StagedFile(StagedFile&& other) noexcept
        : target_(std::move(other.target_)), temporary_(std::exchange(other.temporary_, {})) {}
    StagedFile& operator=(StagedFile&&) = delete;
    StagedFile(const StagedFile&) = delete;
    ~StagedFile();

    const std::filesystem::path& target() const { return target_; }
    // Renames the temporary over the target and flushes the folder. Throws naming the target.
    void commit();

private:
    std::filesystem::path target_, temporary_;  // temporary_ empty once committed
};

// Writes `pixels` (row-major, channel-interleaved, row 0 at the top, linear floats; for
// UInt8 output values in [0, 1] are quantised as they are, with no transfer function) to a
// staged temporary. The image is encoded in memory and written with checked write(2),
// fsync(2) and close(2), so a full disk or an I/O error throws std::runtime_error
// "<path>: cannot write ...: No space left on device" and leaves no temporary behind.
// Temporaries that a killed process left beside `path` are removed first.
StagedFile stageImage(const std::filesystem::path& path, const ImageSpecOut& spec,
                      std::span<const float> pixels);

// stageImage, then commit: a failed write leaves the previous file at `path` as it was.
void writeImageAtomic(const std::filesystem::path& path, const ImageSpecOut& spec,
                      std::span<const float> pixels);

// Removes the temporaries of writes to `target` whose process no longer runs (it was killed
// mid-write): ".<stem>.tmp<pid>_<n><ext>" beside it. Returns how many were removed.
int removeStaleTemporaries(const std::filesystem::path& target);

// Checks, before any work is done, that an output can be written at `path` (its folder
// exists or can be created, and is writable). Throws std::runtime_error naming the path.
void checkOutputWritable(const std::filesystem::path& path);

// sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
float linearToSrgb(float v);

}  // namespace gabortrace
