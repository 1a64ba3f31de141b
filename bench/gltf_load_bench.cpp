// Load time and peak memory of a large glTF scene: writes a grid of about N triangles
// (positions, normals, uvs, 32-bit indices in one external .bin), then times, each in
// a fresh peak-memory window (Linux's /proc/self/clear_refs), reading its buffer as plain
// bytes, loadGltf, and building the Embree BVH of the loaded scene. The issue #16 target is
// that the loader takes at most twice as long as reading the buffers plus building the BVH;
// docs/performance.md holds the figures. Usage:
//   build/bench/gltf_load_bench [--triangles N] [--dir FOLDER] [--repeat R]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/embree_scene.h"
#include "scene/gltf_loader.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Peak resident memory (VmHWM) in MiB since the last resetPeak().
double peakMiB() {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
    return -1.0;
}

double residentMiB() {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
    return -1.0;
}

void resetPeak() {
    std::ofstream("/proc/self/clear_refs") << "5";
}

template <typename T>
void put(std::vector<unsigned char>& out, const T* values, std::size_t n) {
    const auto* p = reinterpret_cast<const unsigned char*>(values);
    out.insert(out.end(), p, p + n * sizeof(T));
}

// A side x side vertex grid with a gentle wave: 2 (side - 1)^2 triangles.
fs::path writeGrid(const fs::path& dir, std::size_t triangles) {
    const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(triangles / 2.0))) + 1;
    const std::size_t n = side * side;
    std::vector<float> pos, nrm, uv;
    pos.reserve(3 * n);
    nrm.reserve(3 * n);
    uv.reserve(2 * n);
    for (std::size_t j = 0; j < side; ++j)
        for (std::size_t i = 0; i < side; ++i) {
            const float x = static_cast<float>(i) / (side - 1),
                        y = static_cast<float>(j) / (side - 1);
            pos.insert(pos.end(), {x, 0.02f * std::sin(40.0f * x) * std::cos(40.0f * y), y});
            nrm.insert(nrm.end(), {0.0f, 1.0f, 0.0f});
            uv.insert(uv.end(), {x, y});
        }
    std::vector<std::uint32_t> idx;
    idx.reserve(6 * (side - 1) * (side - 1));
    for (std::size_t j = 0; j + 1 < side; ++j)
        for (std::size_t i = 0; i + 1 < side; ++i) {
            const auto v = static_cast<std::uint32_t>(j * side + i);
            const auto w = static_cast<std::uint32_t>(v + side);
            idx.insert(idx.end(), {v, w, v + 1, v + 1, w, w + 1});
        }
    std::vector<unsigned char> bin;
    put(bin, pos.data(), pos.size());
    put(bin, nrm.data(), nrm.size());
    put(bin, uv.data(), uv.size());
    put(bin, idx.data(), idx.size());
    fs::create_directories(dir);
    std::ofstream(dir / "grid.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.data()), static_cast<std::streamsize>(bin.size()));
    const std::size_t p = 0, q = 12 * n, r = 24 * n, s = 32 * n;
    char json[4096];
    std::snprintf(
        json, sizeof json,
        R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2},)"
        R"("indices":3}]}],"buffers":[{"uri":"grid.bin","byteLength":%zu}],)"
        R"("bufferViews":[{"buffer":0,"byteOffset":%zu,"byteLength":%zu},)"
        R"({"buffer":0,"byteOffset":%zu,"byteLength":%zu},{"buffer":0,"byteOffset":%zu,)"
        R"("byteLength":%zu},{"buffer":0,"byteOffset":%zu,"byteLength":%zu}],)"
        R"("accessors":[{"bufferView":0,"componentType":5126,"count":%zu,"type":"VEC3",)"
        R"("min":[0,-0.02,0],"max":[1,0.02,1]},{"bufferView":1,"componentType":5126,)"
        R"("count":%zu,"type":"VEC3"},{"bufferView":2,"componentType":5126,"count":%zu,)"
        R"("type":"VEC2"},{"bufferView":3,"componentType":5125,"count":%zu,"type":"SCALAR"}]})",
        bin.size(), p, 12 * n, q, 12 * n, r, 8 * n, s, 4 * idx.size(), n, n, n, idx.size());
    std::ofstream(dir / "grid.gltf") << json;
    return dir / "grid.gltf";
}

double seconds(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
    std::size_t triangles = 1000000;
    fs::path dir = fs::temp_directory_path() / "gabortrace_gltf_load_bench";
    int repeat = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string flag = argv[i];
        if (flag == "--triangles")
            triangles = std::strtoull(argv[i + 1], nullptr, 10);
        else if (flag == "--dir")
            dir = argv[i + 1];
        else if (flag == "--repeat")
            repeat = std::atoi(argv[i + 1]);
        else {
            std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
            return 2;
        }
    }
    const fs::path file = writeGrid(dir, triangles);
    const double bufferMiB = static_cast<double>(fs::file_size(dir / "grid.bin")) / (1 << 20);
    std::printf("scene: %s, buffer %.1f MiB\n", file.c_str(), bufferMiB);
    std::printf("%-6s %10s %10s %10s %10s %10s %10s\n", "run", "read s", "load s", "bvh s",
                "read MiB", "load MiB", "bvh MiB");
    for (int run = 0; run < repeat; ++run) {
        const double base = residentMiB();
        resetPeak();
        auto t0 = Clock::now();
        {
            std::ifstream in(dir / "grid.bin", std::ios::binary);
            std::vector<char> bytes(fs::file_size(dir / "grid.bin"));
            in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        }
        auto t1 = Clock::now();
        const double readPeak = peakMiB() - base;
        resetPeak();
        auto t2 = Clock::now();
        const gabortrace::Scene scene = gabortrace::loadGltf(file);
        auto t3 = Clock::now();
        const double loadPeak = peakMiB() - base;
        resetPeak();
        auto t4 = Clock::now();
        double bvhPeak = 0.0;
        {
            const gabortrace::EmbreeScene bvh(scene);
            bvhPeak = peakMiB() - base;
        }
        auto t5 = Clock::now();
        std::size_t tris = 0;
        for (const auto& m : scene.meshes)
            tris += m.triangleCount();
        std::printf("%-6d %10.3f %10.3f %10.3f %10.1f %10.1f %10.1f   (%zu triangles)\n", run,
                    seconds(t0, t1), seconds(t2, t3), seconds(t4, t5), readPeak, loadPeak, bvhPeak,
                    tris);
    }
    return 0;
}
