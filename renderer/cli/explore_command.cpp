// `gabortrace explore`: the interactive noise explorer, served to a browser by this binary.
// Loads the look-dev scene first (so a bad scene is refused before anything listens), binds
// the port, prints the URL, and serves until Ctrl-C or SIGTERM, which stop it cleanly.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <thread>

#include <fmt/core.h>

#include "commands.h"
#include "explore/explore_server.h"
#include "explore/lookdev.h"
#include "interrupt_scope.h"
#include "scene_setup.h"

namespace gabortrace::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kPreviewWidth = 320, kPreviewHeight = 180;
constexpr int kMaxImageSide = 4096;

struct ExploreOptions {
    std::string scene;
    std::string host = "127.0.0.1";
    int port = 8000;
    bool open = false;
    bool noPreview = false;
    std::string saveDir;
    int maxRes = 2048;
    int previewSpp = 64;
};

void openBrowser(const std::string& url) {
    // xdg-open picks the user's browser and may block until it exits, so it runs in the
    // background; the shell's test first, so that a missing xdg-open is reported rather than
    // lost in the background job. The URL is the server's own (no quotes in it).
    const std::string command =
        "command -v xdg-open >/dev/null 2>&1 && { xdg-open '" + url + "' >/dev/null 2>&1 & }";
    if (std::system(command.c_str()) != 0) {
        fmt::print(stderr, "gabortrace explore: could not start a browser (xdg-open); open {}\n",
                   url);
    }
}

int runExplore(const ExploreOptions& o) {
    if (o.port < 0 || o.port > 65535) {
        fail(fmt::format("--port = {}: must lie in [0, 65535] (0 = any free port)", o.port));
    }
    if (o.maxRes < 16 || o.maxRes > kMaxImageSide) {
        fail(fmt::format("--max-res = {}: must lie in [16, {}]", o.maxRes, kMaxImageSide));
    }
    if (o.previewSpp < 1 || o.previewSpp > 4096) {
        fail(fmt::format("--preview-spp = {}: must lie in [1, 4096]", o.previewSpp));
    }
    explore::ServerOptions server;
    server.host = o.host;
    server.port = o.port;
    server.api.maxResolution = o.maxRes;
    if (!o.saveDir.empty()) {
        std::error_code ec;
        if (!fs::is_directory(o.saveDir, ec)) {
            fail("--save-dir " + o.saveDir + ": not an existing folder");
        }
        server.api.saveFolder = fs::canonical(o.saveDir, ec);
        if (ec) fail("--save-dir " + o.saveDir + ": " + ec.message());
    }

    std::unique_ptr<explore::LookDev> lookdev;
    if (!o.noPreview) {
        SceneSetupOptions setupOptions{
            resolveScenePath(o.scene), "", "", {kPreviewWidth, kPreviewHeight}, true};
        SceneSetup setup = setUpScene(setupOptions, std::nullopt, "none");
        explore::LookDevScene base{std::move(setup.scene), std::move(setup.environment),
                                   setup.camera, o.scene};
        lookdev = std::make_unique<explore::LookDev>(std::move(base), setup.width, setup.height,
                                                     o.previewSpp);
    }

    if (!explore::isLoopbackHost(o.host)) {
        fmt::print(stderr,
                   "gabortrace explore: warning: --host {}: the explorer has no authentication; "
                   "anyone who can reach this address can use it (and its CPU)\n",
                   o.host);
    }
    explore::ExploreServer httpServer(server, lookdev.get());
    const int port = httpServer.bind();
    const std::string shownHost = o.host == "0.0.0.0" || o.host == "::" ? "127.0.0.1" : o.host;
    const std::string url = fmt::format(
        "http://{}:{}/",
        shownHost.find(':') != std::string::npos ? "[" + shownHost + "]" : shownHost, port);
    fmt::print("gabortrace explore: serving {} (Ctrl-C stops)\n", url);
    std::fflush(stdout);
    if (o.open) openBrowser(url);

    InterruptScope interrupts;
    std::thread serving([&] { httpServer.serve(); });
    while (!InterruptScope::flag()->load()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    httpServer.stop();
    serving.join();
    fmt::print(stderr, "gabortrace explore: stopped\n");
    return 0;
}

}  // namespace

Runner registerExploreCommand(CLI::App& app) {
    auto o = std::make_shared<ExploreOptions>();
    CLI::App* sub = app.add_subcommand(
        "explore",
        "Serve the interactive noise explorer to a browser: every noise parameter, the noise, its "
        "spectra, a height view, filtered and unfiltered at any zoom, and a look-dev render of "
        "SCENE with the noise on a material (docs/explore.md).");
    sub->add_option("scene", o->scene,
                    "the look-dev scene, .gltf or .glb (default: scenes/default.gltf)");
    sub->add_option("--port", o->port, "TCP port, 0 = any free one")->capture_default_str();
    sub->add_option("--host", o->host,
                    "address to listen on (anything but loopback is reachable by others, with "
                    "no authentication)")
        ->capture_default_str();
    sub->add_flag("--open", o->open, "open the page in the default browser (xdg-open)");
    sub->add_option("--save-dir", o->saveDir,
                    "folder the page may save overlay files into (default: saving is off)");
    sub->add_option("--max-res", o->maxRes, "largest image side the API renders")
        ->capture_default_str();
    sub->add_option("--preview-spp", o->previewSpp, "samples per pixel the look-dev refines to")
        ->capture_default_str();
    sub->add_flag("--no-preview", o->noPreview, "no look-dev scene (no preview render)");
    return [o] { return runExplore(*o); };
}

}  // namespace gabortrace::cli
