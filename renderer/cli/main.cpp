// Entry point of `gabortrace`: dispatches to the subcommand and turns every error into one
// line on stderr and a non-zero exit.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "command_line.h"
#include "commands.h"

int main(int argc, char** argv) {
    gabortrace::cli::recordCommandLine(argc, argv);
    CLI::App app{"gabortrace: a path tracer with filtered Gabor noise textures"};
    app.set_version_flag("--version", std::string("gabortrace ") + GABORTRACE_VERSION);
    app.require_subcommand(1);

    std::vector<std::pair<CLI::App*, gabortrace::cli::Runner>> commands;
    auto add = [&](gabortrace::cli::Runner run) {
        commands.emplace_back(app.get_subcommands({}).back(), std::move(run));
    };
    add(gabortrace::cli::registerNoiseCommand(app));
    add(gabortrace::cli::registerRenderCommand(app));
    add(gabortrace::cli::registerPlaneCommand(app));
    add(gabortrace::cli::registerCompareCommand(app));
    add(gabortrace::cli::registerInfoCommand(app));
    add(gabortrace::cli::registerMergeCommand(app));
    add(gabortrace::cli::registerExploreCommand(app));

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);
        fmt::print(stderr, "gabortrace: error: {}\n", e.what());
        return 2;
    }
    try {
        for (auto& [sub, run] : commands) {
            if (sub->parsed()) return run();
        }
    } catch (const std::exception& e) {
        fmt::print(stderr, "gabortrace: error: {}\n", e.what());
        return 1;
    }
    return 1;
}
