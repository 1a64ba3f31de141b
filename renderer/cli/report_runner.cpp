#include "report_runner.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <vector>

#include <fmt/core.h>

namespace gabortrace::cli {

namespace fs = std::filesystem;

namespace {

// experiments/report.py exits with this status when a Python package is missing.
constexpr int kPackagesMissing = 3;

fs::path sourceRoot() {
    return fs::path(GABORTRACE_SOURCE_DIR);
}

std::string setupHint() {
    return fmt::format(
        "run {} to install them (SSIM, FLIP, heat maps, plots and report.html "
        "come from there); the C++ RMSE, relative MSE and PSNR are in "
        "results.json and manifest.json",
        (sourceRoot() / "scripts" / "setup-python").string());
}

}  // namespace

fs::path reportPython() {
    if (const char* env = std::getenv("GABORTRACE_PYTHON"); env && *env) return env;
    return sourceRoot() / ".venv" / "bin" / "python";
}

fs::path reportScript() {
    return sourceRoot() / "experiments" / "report.py";
}

ReportOutcome runReport(const fs::path& dir, bool quiet) {
    const fs::path python = reportPython();
    const fs::path script = reportScript();
    if (::access(python.c_str(), X_OK) != 0) {
        return {ReportStatus::PythonMissing,
                fmt::format("no Python for the report at {} (or $GABORTRACE_PYTHON); {}",
                            python.string(), setupHint())};
    }
    if (!fs::is_regular_file(script)) {
        return {ReportStatus::PythonMissing,
                fmt::format("{}: no such file, so no report", script.string())};
    }
    std::fflush(stdout);
    std::fflush(stderr);
    // Quiet: the report's stderr goes to an unlinked temporary file, read back on failure.
    int held = -1;
    if (quiet) {
        char name[] = "/tmp/gabortrace-report-XXXXXX";
        held = ::mkstemp(name);
        if (held >= 0) ::unlink(name);
    }
    const pid_t pid = ::fork();
    if (pid < 0) {
        if (held >= 0) ::close(held);
        return {ReportStatus::Failed, "cannot start the report (fork failed)"};
    }
    if (pid == 0) {
        if (held >= 0) ::dup2(held, STDERR_FILENO);
        const std::string d = dir.string();
        std::vector<char*> argv = {const_cast<char*>(python.c_str()),
                                   const_cast<char*>(script.c_str()), const_cast<char*>(d.c_str()),
                                   nullptr};
        ::execv(python.c_str(), argv.data());
        ::_exit(127);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) return {ReportStatus::Failed, "lost the report process"};
    }
    std::string lastLine;
    if (held >= 0) {
        std::string text;
        char buffer[4096];
        ::lseek(held, 0, SEEK_SET);
        for (ssize_t n; (n = ::read(held, buffer, sizeof buffer)) > 0;)
            text.append(buffer, n);
        ::close(held);
        while (!text.empty() && text.back() == '\n')
            text.pop_back();
        lastLine = text.substr(
            text.find_last_of('\n') == std::string::npos ? 0 : text.find_last_of('\n') + 1);
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {ReportStatus::Written, {}};
    if (WIFEXITED(status) && WEXITSTATUS(status) == kPackagesMissing) {
        return {ReportStatus::PythonMissing,
                fmt::format("{} lacks the report's packages; {}", python.string(), setupHint())};
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
        return {ReportStatus::PythonMissing,
                fmt::format("cannot run {}; {}", python.string(), setupHint())};
    }
    return {ReportStatus::Failed,
            fmt::format("{} {} {} failed ({}{}); the renders and C++ metrics are in {}",
                        python.string(), script.string(), dir.string(),
                        WIFEXITED(status) ? fmt::format("exit {}", WEXITSTATUS(status))
                                          : fmt::format("signal {}", WTERMSIG(status)),
                        lastLine.empty() ? "" : ": " + lastLine, dir.string())};
}

}  // namespace gabortrace::cli
