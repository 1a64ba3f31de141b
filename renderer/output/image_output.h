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

// One header attribute: a name and a string, int or float value.
struct Metadata {
    struct Entry {
        std::string name;
        enum class Kind { String, Int, Float } kind;
        std::string s;
        long long i = 0;
        double f = 0.0;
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

// Writes `pixels` (row-major, channel-interleaved, row 0 at the top, linear floats; for
// UInt8 output values in [0, 1] are quantised as they are, with no transfer function)
// atomically. Throws std::runtime_error naming the file on any failure.
void writeImageAtomic(const std::filesystem::path& path, const ImageSpecOut& spec,
                      std::span<const float> pixels);

// Checks, before any work is done, that an output can be written at `path` (its folder
// exists or can be created, and is writable). Throws std::runtime_error naming the path.
void checkOutputWritable(const std::filesystem::path& path);

// sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
float linearToSrgb(float v);

}  // namespace gabortrace
