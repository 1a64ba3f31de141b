// The subcommands of `gabortrace`. Each registers its options on the app and returns the
// function that runs it after parsing; errors are thrown as std::runtime_error (one line).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace gabortrace::cli {

using Runner = std::function<int()>;

Runner registerNoiseCommand(CLI::App& app);
Runner registerRenderCommand(CLI::App& app);
Runner registerPlaneCommand(CLI::App& app);
Runner registerCompareCommand(CLI::App& app);
Runner registerInfoCommand(CLI::App& app);
Runner registerMergeCommand(CLI::App& app);
Runner registerExploreCommand(CLI::App& app);

}  // namespace gabortrace::cli
