// `gabortrace render` under faults (issue #15): a full disk or an I/O error while the outputs
// are written, temporaries a killed run left behind, a second signal, and the EXR/PNG pair
// carrying one render id. A failed write names the file on one line, exits non-zero, and
// leaves the previous good outputs as they were with no temporary beside them.
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

using Args = std::vector<std::string>;

Args tinyRender(const std::string& output, const std::string& seed = "0") {
    return {"render", "--res", "16", "9", "--spp", "1", "--quiet", "--seed", seed, "-o", output};
}

// A tmpfs of `bytes` mounted on a new folder, unmounted when done; needs root (CAP_SYS_ADMIN).
class SmallDisk {
public:
    SmallDisk(const fs::path& at, std::size_t bytes) : at_(at) {
        fs::create_directories(at);
        const std::string options = "size=" + std::to_string(bytes);
        mounted_ = ::mount("tmpfs", at.c_str(), "tmpfs", 0, options.c_str()) == 0;
    }
    ~SmallDisk() {
        if (mounted_) ::umount(at_.c_str());
    }
    bool mounted() const { return mounted_; }

    // Fills what is left with one file, so that the next write finds the disk full.
    void fill() const {
        std::ofstream f(at_ / "filler", std::ios::binary);
        const std::vector<char> block(4096, 'x');
        while (f.write(block.data(), static_cast<std::streamsize>(block.size()))) {
        }
    }

private:
    fs::path at_;
    bool mounted_ = false;
};

TEST(RenderFaults, DiskFullKeepsThePreviousOutputsAndLeavesNoTemporary) {
    ScratchFolder dir("disk_full");
    SmallDisk disk(dir / "disk", 1 << 20);
    if (!disk.mounted()) GTEST_SKIP() << "mounting a tmpfs needs root (CAP_SYS_ADMIN)";
    const RunResult first = runGabortrace(tinyRender("disk/o.exr"), dir.path());
    ASSERT_EQ(first.exitCode, 0) << first.err;
    const std::string exr = readWhole(dir / "disk/o.exr"), png = readWhole(dir / "disk/o.png");
    disk.fill();
    const RunResult r = runGabortrace(tinyRender("disk/o.exr", "7"), dir.path());
    EXPECT_NE(r.exitCode, 0);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("disk/o."), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
    EXPECT_EQ(readWhole(dir / "disk/o.exr"), exr);
    EXPECT_EQ(readWhole(dir / "disk/o.png"), png);
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir / "disk"))
        names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"filler", "o.exr", "o.png"}));
}

TEST(RenderFaults, NoPreviousOutputAndDiskFullLeavesNothing) {
    ScratchFolder dir("disk_full_new");
    SmallDisk disk(dir / "disk", 64 << 10);
    if (!disk.mounted()) GTEST_SKIP() << "mounting a tmpfs needs root (CAP_SYS_ADMIN)";
    disk.fill();
    const RunResult r = runGabortrace(tinyRender("disk/o.exr"), dir.path());
    EXPECT_NE(r.exitCode, 0);
    EXPECT_NE(r.err.find("disk/o."), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "disk/o.exr"));
    EXPECT_FALSE(fs::exists(dir / "disk/o.png"));
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir / "disk"))
        names.push_back(e.path().filename());
    EXPECT_EQ(names, (std::vector<std::string>{"filler"}));
}

// A pid that no process has: a child that has exited and been reaped.
pid_t deadPid() {
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(0);
    ::waitpid(pid, nullptr, 0);
    return pid;
}

TEST(RenderFaults, StaleTemporariesOfADeadProcessAreRemoved) {
    ScratchFolder dir("stale");
    const std::string dead = std::to_string(deadPid()), alive = std::to_string(::getpid());
    for (const std::string& name : {".o.tmp" + dead + "_0.exr", ".o.tmp" + dead + "_3.png",
                                    ".o.tmp" + alive + "_0.exr", ".other.tmp" + dead + "_0.exr"})
        std::ofstream(dir / name) << "half-written";
    const RunResult r = runGabortrace(tinyRender("o.exr"), dir.path());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // The dead writer's temporaries of o.exr and o.png are gone; a live process's and another
    // output's stay.
    EXPECT_EQ(dir.entries(),
              (std::vector<std::string>{".o.tmp" + alive + "_0.exr", ".other.tmp" + dead + "_0.exr",
                                        "o.exr", "o.png"}));
}

TEST(RenderFaults, TheExrAndPngCarryOneRenderId) {
    ScratchFolder dir("render_id");
    const auto idOf = [&](const std::string& file) {
        return readImage(dir / file).spec.get_string_attribute("gabortrace:renderId");
    };
    ASSERT_EQ(runGabortrace(tinyRender("o.exr"), dir.path()).exitCode, 0);
    const std::string first = idOf("o.exr");
    EXPECT_EQ(first.size(), 32u);
    EXPECT_EQ(idOf("o.png"), first);
    ASSERT_EQ(runGabortrace(tinyRender("o.exr"), dir.path()).exitCode, 0);
    const std::string second = idOf("o.exr");
    EXPECT_NE(second, first);
    EXPECT_EQ(idOf("o.png"), second);
}

// Whether process `pid` catches signal `sig` (its SigCgt mask in /proc), i.e. has a handler
// installed rather than the default action.
bool catches(pid_t pid, int sig) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("SigCgt:", 0) == 0)
            return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1u;
    return false;
}

TEST(RenderFaults, ASecondSignalEndsTheProcessAtOnce) {
    ScratchFolder dir("second_signal");
    ScratchFolder io("second_signal_io");
    const fs::path errPath = io / "stderr";
    const pid_t pid = startRender(
        {"render", "--res", "64", "36", "--spp", "1000000", "-o", "p.exr"}, dir.path(), errPath);
    // The first (SIGTERM) is handled; once the handler has run (it puts back the default
    // action, so the process no longer catches SIGINT), the second ends the process by its
    // own signal, before the partial render is written.
    ASSERT_TRUE(catches(pid, SIGINT));
    ::kill(pid, SIGTERM);
    const auto handled = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (catches(pid, SIGINT) && std::chrono::steady_clock::now() < handled)
        std::this_thread::sleep_for(std::chrono::microseconds(100));
    ::kill(pid, SIGINT);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "exited with " << WEXITSTATUS(status);
    EXPECT_EQ(WTERMSIG(status), SIGINT);
}

}  // namespace
}  // namespace gabortrace::test
