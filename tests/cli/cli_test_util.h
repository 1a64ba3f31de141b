// Helpers for tests that run the built `gabortrace` as a user would: a fresh scratch folder
// per test, running the binary in it (exit status, stdout, stderr), and reading images back.
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

namespace gabortrace::test {

namespace fs = std::filesystem;

struct RunResult {
    int exitCode = -1;  // the exit status, or 128 + signal number when the process crashed
    std::string out, err;
};

// A new empty folder under the system temporary folder, removed with everything in it when
// the object goes away.
class ScratchFolder {
public:
    explicit ScratchFolder(const std::string& tag) {
        std::string pattern =
            (fs::temp_directory_path() / ("gabortrace_" + tag + "_XXXXXX")).string();
        if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
        path_ = pattern;
    }
    ~ScratchFolder() {
        std::error_code ec;
        // Restore permissions a test may have taken away, so removal works.
        fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
        for (auto it = fs::recursive_directory_iterator(path_, ec);
             it != fs::recursive_directory_iterator(); it.increment(ec)) {
            if (it->is_directory(ec)) {
                fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ec);
            }
        }
        fs::remove_all(path_, ec);
    }
    ScratchFolder(const ScratchFolder&) = delete;
    ScratchFolder& operator=(const ScratchFolder&) = delete;

    const fs::path& path() const { return path_; }
    fs::path operator/(const std::string& name) const { return path_ / name; }

    // Names of everything in the folder (not recursive), sorted.
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(path_)) {
            names.push_back(e.path().filename().string());
        }
        std::sort(names.begin(), names.end());
        return names;
    }

private:
    fs::path path_;
};

inline std::string readWhole(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// Runs `exe args...` with `cwd` as its working folder. Its output goes to files outside
// `cwd`, so the folder holds only what the command itself wrote.
inline RunResult runProgram(const std::string& exe, const std::vector<std::string>& args,
                            const fs::path& cwd) {
    ScratchFolder io("io");
    const fs::path outPath = io / "stdout", errPath = io / "stderr";
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        const int outFd = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        const int errFd = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (outFd < 0 || errFd < 0 || ::chdir(cwd.c_str()) != 0) ::_exit(127);
        ::dup2(outFd, STDOUT_FILENO);
        ::dup2(errFd, STDERR_FILENO);
        std::vector<char*> argv;
        argv.push_back(const_cast<char*>(exe.c_str()));
        for (const std::string& a : args)
            argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(exe.c_str(), argv.data());
        ::_exit(127);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) throw std::runtime_error("waitpid failed");
    }
    RunResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = readWhole(outPath);
    r.err = readWhole(errPath);
    return r;
}

inline RunResult runGabortrace(const std::vector<std::string>& args, const fs::path& cwd) {
    return runProgram(GABORTRACE_EXE, args, cwd);
}

// Starts `gabortrace args...` in `cwd` without waiting, its stderr to `errPath` (stdout to
// /dev/null), and returns once its progress bar shows (the render has started) or after a
// minute. For tests that signal a running render.
inline pid_t startRender(const std::vector<std::string>& args, const fs::path& cwd,
                         const fs::path& errPath) {
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        const int errFd = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        const int nullFd = ::open("/dev/null", O_WRONLY);
        if (errFd < 0 || nullFd < 0 || ::chdir(cwd.c_str()) != 0) ::_exit(127);
        ::dup2(nullFd, STDOUT_FILENO);
        ::dup2(errFd, STDERR_FILENO);
        std::vector<char*> argv{const_cast<char*>(GABORTRACE_EXE)};
        for (const std::string& a : args)
            argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(GABORTRACE_EXE, argv.data());
        ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (readWhole(errPath).find('%') == std::string::npos &&
           std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return pid;
}

// An image read back through OIIO: float samples (8-bit files scaled to [0, 1]) and its spec.
struct ReadImage {
    OIIO::ImageSpec spec;
    std::vector<float> pixels;

    float at(int i, int j, int c = 0) const {
        return pixels[(static_cast<std::size_t>(j) * spec.width + i) * spec.nchannels + c];
    }
};

inline ReadImage readImage(const fs::path& p) {
    auto in = OIIO::ImageInput::open(p.string());
    if (!in) throw std::runtime_error("cannot open " + p.string() + ": " + OIIO::geterror());
    ReadImage img;
    img.spec = in->spec();
    img.pixels.resize(static_cast<std::size_t>(img.spec.width) * img.spec.height *
                      img.spec.nchannels);
    if (!in->read_image(0, 0, 0, img.spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data())) {
        throw std::runtime_error("cannot read " + p.string() + ": " + in->geterror());
    }
    in->close();
    return img;
}

// Each case appends its flags to `base` (the subcommand and small settings) and must be
// refused: non-zero exit, exactly one line on stderr that names `name` (the flag or file at
// fault), and nothing left in the run's scratch folder.
using RefusedCase = std::pair<std::vector<std::string>, std::string>;
inline void expectEachRefused(const std::vector<std::string>& base,
                              const std::vector<RefusedCase>& cases) {
    for (const auto& [flags, name] : cases) {
        ScratchFolder dir("refused");
        std::vector<std::string> args = base;
        args.insert(args.end(), flags.begin(), flags.end());
        const RunResult r = runGabortrace(args, dir.path());
        std::string shown;
        for (const auto& f : flags)
            shown += f + " ";
        EXPECT_NE(r.exitCode, 0) << shown;
        EXPECT_NE(r.err.find(name), std::string::npos) << shown << "-> " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << shown << "-> " << r.err;
        EXPECT_TRUE(dir.entries().empty()) << shown;
    }
}

}  // namespace gabortrace::test
