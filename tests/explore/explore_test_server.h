// A real explorer server for the API tests: bound by the test to a free loopback port, serving
// on its own thread, with the look-dev of the default scene (loaded once per test program), and
// an HTTP client for it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>
#include <stb_image.h>

#include "explore/explore_server.h"
#include "explore/lookdev.h"
#include "scene_setup.h"

namespace gabortrace::test {

inline explore::LookDev& defaultSceneLookDev() {
    static explore::LookDev* lookdev = [] {
        cli::SceneSetupOptions o{cli::resolveScenePath(""), "", "", {320, 180}, false};
        cli::SceneSetup setup = cli::setUpScene(o, std::nullopt, "none");
        explore::LookDevScene base{std::move(setup.scene), std::move(setup.environment),
                                   setup.camera, ""};
        return new explore::LookDev(std::move(base), setup.width, setup.height, 8);
    }();
    return *lookdev;
}

class TestServer {
public:
    explicit TestServer(explore::ApiConfig api = {}, bool lookdev = true) {
        explore::ServerOptions o;
        o.port = 0;
        o.api = std::move(api);
        server_ =
            std::make_unique<explore::ExploreServer>(o, lookdev ? &defaultSceneLookDev() : nullptr);
        port_ = server_->bind();
        thread_ = std::thread([this] { server_->serve(); });
    }
    ~TestServer() {
        server_->stop();
        thread_.join();
    }
    int port() const { return port_; }
    explore::ExploreServer& server() { return *server_; }
    httplib::Client client() const {
        httplib::Client c("127.0.0.1", port_);
        c.set_read_timeout(60, 0);
        return c;
    }

private:
    std::unique_ptr<explore::ExploreServer> server_;
    int port_ = 0;
    std::thread thread_;
};

struct DecodedPng {
    int width = 0, height = 0, channels = 0;
    std::vector<unsigned char> pixels;
};

inline DecodedPng decodePng(const std::string& bytes) {
    DecodedPng d;
    unsigned char* p =
        stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                              static_cast<int>(bytes.size()), &d.width, &d.height, &d.channels, 0);
    if (p == nullptr) return d;
    d.pixels.assign(p, p + static_cast<std::size_t>(d.width) * d.height * d.channels);
    stbi_image_free(p);
    return d;
}

}  // namespace gabortrace::test
