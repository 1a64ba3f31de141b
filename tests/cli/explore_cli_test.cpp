// `gabortrace explore` as a user runs it: the URL on stdout, a server that answers there, the
// warning for a non-loopback --host, one-line errors for bad flags, and a clean stop on Ctrl-C.
#include <csignal>
#include <fstream>

#include <httplib.h>

#include "cli_test_util.h"

namespace gabortrace::test {
namespace {

// A running `gabortrace explore`, its stdout and stderr in files.
class ExploreProcess {
public:
    // `path`, when given, replaces the child's PATH (to put a stand-in xdg-open first).
    ExploreProcess(const std::vector<std::string>& args, const ScratchFolder& dir,
                   const std::string& path = "")
        : out_(dir / "explore.out"), err_(dir / "explore.err") {
        pid_ = ::fork();
        if (pid_ < 0) throw std::runtime_error("fork failed");
        if (pid_ == 0) {
            const int outFd = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
            const int errFd = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
            if (outFd < 0 || errFd < 0 || ::chdir(dir.path().c_str()) != 0) ::_exit(127);
            ::dup2(outFd, STDOUT_FILENO);
            ::dup2(errFd, STDERR_FILENO);
            if (!path.empty()) ::setenv("PATH", path.c_str(), 1);
            std::vector<char*> argv{const_cast<char*>(GABORTRACE_EXE),
                                    const_cast<char*>("explore")};
            for (const std::string& a : args)
                argv.push_back(const_cast<char*>(a.c_str()));
            argv.push_back(nullptr);
            ::execv(GABORTRACE_EXE, argv.data());
            ::_exit(127);
        }
    }
    ~ExploreProcess() {
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
    }
    // The port of the printed URL, or 0 when none came within a minute.
    int waitForPort() {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (std::chrono::steady_clock::now() < deadline) {
            const std::string out = readWhole(out_);
            const auto at = out.find("http://127.0.0.1:");
            if (at != std::string::npos && out.find('\n', at) != std::string::npos) {
                return std::stoi(out.substr(at + 17));
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return 0;
    }
    // Sends `signal` and waits for the exit status (128 + signal when killed by it).
    int stop(int signal) {
        ::kill(pid_, signal);
        int status = 0;
        ::waitpid(pid_, &status, 0);
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    std::string out() const { return readWhole(out_); }
    std::string err() const { return readWhole(err_); }

private:
    fs::path out_, err_;
    pid_t pid_ = -1;
};

TEST(ExploreCli, PrintsTheUrlServesThereAndStopsCleanlyOnCtrlC) {
    ScratchFolder dir("explore_cli");
    ExploreProcess p({"--port", "0", "--no-preview"}, dir);
    const int port = p.waitForPort();
    ASSERT_GT(port, 0) << p.out() << p.err();
    httplib::Client client("127.0.0.1", port);
    auto page = client.Get("/");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    auto sigma = client.Get("/api/sigma?a=0.1");
    ASSERT_TRUE(sigma);
    EXPECT_EQ(sigma->status, 200);
    EXPECT_NE(sigma->body.find("\"radius\""), std::string::npos);
    EXPECT_EQ(p.stop(SIGINT), 0) << p.err();
    EXPECT_NE(p.err().find("gabortrace explore: stopped"), std::string::npos) << p.err();
    EXPECT_EQ(p.err().find("warning"), std::string::npos) << "loopback needs no warning";
    // Nothing listens any more.
    EXPECT_FALSE(client.Get("/"));
}

TEST(ExploreCli, CtrlCDoesNotWaitForABigRenderInProgress) {
    ScratchFolder dir("explore_stop");
    ExploreProcess p({"--port", "0", "--no-preview"}, dir);
    const int port = p.waitForPort();
    ASSERT_GT(port, 0) << p.err();
    // Tens of seconds of work on 2 cores: 2048^2 values at 1024 impulses per kernel.
    std::thread slow([port] {
        httplib::Client client("127.0.0.1", port);
        client.set_read_timeout(120, 0);
        client.Get("/api/noise?res=2048&impulses=1024&format=f32");
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(p.stop(SIGINT), 0) << p.err();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    slow.join();
    EXPECT_LT(seconds, 5.0) << "the stop waited for the render";
}

TEST(ExploreCli, OpenHandsThePrintedUrlToXdgOpen) {
    ScratchFolder dir("explore_open");
    const fs::path bin = dir / "bin";
    fs::create_directories(bin);
    const fs::path opened = dir / "opened.txt";
    std::ofstream(bin / "xdg-open")
        << "#!/bin/sh\necho \"$@\" > '" << opened.string() << ".part' && mv '" << opened.string()
        << ".part' '" << opened.string() << "'\n";
    fs::permissions(bin / "xdg-open", fs::perms::owner_all);
    ExploreProcess p({"--port", "0", "--no-preview", "--open"}, dir,
                     bin.string() + ":/usr/bin:/bin");
    const int port = p.waitForPort();
    ASSERT_GT(port, 0) << p.err();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!fs::exists(opened) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_EQ(readWhole(opened), "http://127.0.0.1:" + std::to_string(port) + "/\n");
    EXPECT_EQ(p.stop(SIGINT), 0) << p.err();
    EXPECT_EQ(p.err().find("could not start a browser"), std::string::npos) << p.err();
}

TEST(ExploreCli, OpenWithoutXdgOpenSaysSoAndServesAnyway) {
    ScratchFolder dir("explore_open_missing");
    const fs::path empty = dir / "empty";
    fs::create_directories(empty);
    ExploreProcess p({"--port", "0", "--no-preview", "--open"}, dir, empty.string());
    const int port = p.waitForPort();
    ASSERT_GT(port, 0) << p.err();
    httplib::Client client("127.0.0.1", port);
    auto page = client.Get("/");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_EQ(p.stop(SIGINT), 0) << p.err();
    EXPECT_NE(p.err().find("could not start a browser (xdg-open); open http://127.0.0.1:"),
              std::string::npos)
        << p.err();
}

TEST(ExploreCli, WarnsThatANonLoopbackHostHasNoAuthentication) {
    ScratchFolder dir("explore_host");
    ExploreProcess p({"--host", "0.0.0.0", "--port", "0", "--no-preview"}, dir);
    ASSERT_GT(p.waitForPort(), 0) << p.err();
    EXPECT_EQ(p.stop(SIGTERM), 0);
    EXPECT_NE(p.err().find("warning: --host 0.0.0.0: the explorer has no authentication"),
              std::string::npos)
        << p.err();
}

TEST(ExploreCli, BadFlagsAndABusyPortAreOneLineErrors) {
    ScratchFolder dir("explore_flags");
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const Case cases[] = {
        {{"explore", "--port", "70000"}, "--port = 70000: must lie in [0, 65535]"},
        {{"explore", "--max-res", "9000"}, "--max-res = 9000: must lie in [16, 4096]"},
        {{"explore", "--save-dir", "no-such-folder"},
         "--save-dir no-such-folder: not an existing folder"},
        {{"explore", "missing.gltf"}, "missing.gltf"},
    };
    for (const Case& c : cases) {
        const RunResult r = runGabortrace(c.args, dir.path());
        EXPECT_EQ(r.exitCode, 1) << r.err;
        EXPECT_NE(r.err.find("gabortrace: error: " + c.message), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
    ExploreProcess first({"--port", "0", "--no-preview"}, dir);
    const int port = first.waitForPort();
    ASSERT_GT(port, 0);
    const RunResult busy =
        runGabortrace({"explore", "--port", std::to_string(port), "--no-preview"}, dir.path());
    EXPECT_EQ(busy.exitCode, 1);
    EXPECT_NE(busy.err.find("--port " + std::to_string(port) + ": cannot listen on 127.0.0.1"),
              std::string::npos)
        << busy.err;
    EXPECT_EQ(first.stop(SIGINT), 0);
}

}  // namespace
}  // namespace gabortrace::test
