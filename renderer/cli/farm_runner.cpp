#include "farm_runner.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include <fmt/core.h>

#include "report_runner.h"
#include "scene_setup.h"

namespace gabortrace::cli {

namespace fs = std::filesystem;

void checkFarmFlag(const std::string& where) {
    if (where.starts_with("tcp://") || where.starts_with("tls://")) return;
    if (where.starts_with("local:")) {
        const std::string k = where.substr(6);
        if (!k.empty() && k.size() < 4 && k.find_first_not_of("0123456789") == std::string::npos &&
            std::stoi(k) >= 1)
            return;
    }
    fail("--farm " + where + ": expected tcp://HOST:PORT (a Dask scheduler) or local:K (K >= 1)");
}

namespace {

// A folder of its own under the system temporary folder, removed with what it holds.
class TemporaryFolder {
public:
    TemporaryFolder() {
        std::string pattern = (fs::temp_directory_path() / "gabortrace-compare-farm-XXXXXX");
        if (::mkdtemp(pattern.data()) == nullptr) fail("--farm: cannot create a temporary folder");
        path_ = pattern;
    }
    ~TemporaryFolder() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

}  // namespace

MergedRender renderOnFarm(const std::string& where, const std::string& scene,
                          const std::vector<std::string>& renderArgs, int tiles, int chunks,
                          bool quiet) {
    const fs::path python = reportPython();
    if (::access(python.c_str(), X_OK) != 0)
        fail("--farm " + where + ": no Python at " + python.string() +
             " (set $GABORTRACE_PYTHON, or run scripts/setup-python)");
    TemporaryFolder tmp;
    const fs::path parts = tmp.path() / "parts", err = tmp.path() / "stderr";
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    std::vector<std::string> args = {python.string(), "-m", "gabortrace_experiments.farm", "render",
                                     scene};
    args.insert(args.end(), renderArgs.begin(), renderArgs.end());
    args.insert(args.end(), {"--tiles", std::to_string(tiles), "--sample-chunks",
                             std::to_string(chunks), "--parts-dir", parts.string()});
    if (where.starts_with("local:")) {
        args.insert(args.end(), {"--local-workers", where.substr(6)});
    } else {
        args.insert(args.end(), {"--scheduler", where});
    }
    if (!ec) args.insert(args.end(), {"--exe", self.string()});
    if (quiet) args.push_back("-q");

    const pid_t pid = ::fork();
    if (pid < 0) fail("--farm: cannot start the driver (fork failed)");
    if (pid == 0) {
        // The driver's package, from the source tree the binary was built from; its progress
        // bar passes through, its errors are kept for the one line below.
        const std::string experiments = (fs::path(GABORTRACE_SOURCE_DIR) / "experiments").string();
        const char* old = std::getenv("PYTHONPATH");
        const std::string path = old && *old ? experiments + ":" + old : experiments;
        ::setenv("PYTHONPATH", path.c_str(), 1);
        const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (fd >= 0 && quiet) ::dup2(fd, STDERR_FILENO);
        std::vector<char*> argv;
        for (std::string& a : args)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execv(python.c_str(), argv.data());
        ::_exit(127);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) fail("--farm: lost the driver process");
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::string text;
        if (FILE* f = std::fopen(err.c_str(), "r")) {
            char buffer[4096];
            for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;)
                text.append(buffer, n);
            std::fclose(f);
        }
        while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
            text.pop_back();
        const auto nl = text.find_last_of('\n');
        const std::string last = nl == std::string::npos ? text : text.substr(nl + 1);
        if (WIFEXITED(status) && WEXITSTATUS(status) == 130) fail("interrupted; nothing written");
        fail(fmt::format("--farm {}: the farm driver failed ({}){}", where,
                         WIFEXITED(status) ? fmt::format("exit {}", WEXITSTATUS(status))
                                           : fmt::format("signal {}", WTERMSIG(status)),
                         quiet ? (last.empty() ? "" : ": " + last) : "; its message is above"));
    }
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(parts))
        files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return mergeParts(files);
}

}  // namespace gabortrace::cli
