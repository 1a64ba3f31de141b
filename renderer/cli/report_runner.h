// Runs the Python experiments report (experiments/report.py DIR) after `gabortrace compare` or
// `gabortrace plane --compare` has written DIR/manifest.json. A missing venv or package is a
// warning, not a failure: the C++ metrics are already in DIR.
#pragma once

#include <filesystem>
#include <string>

namespace gabortrace::cli {

enum class ReportStatus { Written, PythonMissing, Failed };

struct ReportOutcome {
    ReportStatus status = ReportStatus::Failed;
    std::string message;  // one line for stderr, empty when the report was written
};

// The interpreter: $GABORTRACE_PYTHON when set, else <source dir>/.venv/bin/python.
std::filesystem::path reportPython();
// experiments/report.py of the source tree the binary was built from.
std::filesystem::path reportScript();

// Runs `<python> <report.py> dir`, its progress lines passing through to stderr; with `quiet`
// they are held back, and only a failure's last line is kept (in the message).
ReportOutcome runReport(const std::filesystem::path& dir, bool quiet = false);

}  // namespace gabortrace::cli
