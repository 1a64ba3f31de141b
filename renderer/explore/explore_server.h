// The HTTP server of `gabortrace explore` (cpp-httplib): the page and its assets from the
// binary, the JSON API under /api/, nothing else. Only this file pair sees the HTTP library.
#pragma once

#include <memory>
#include <string>

#include "explore/explore_api.h"

namespace gabortrace::explore {

struct ServerOptions {
    std::string host = "127.0.0.1";
    int port = 0;     // 0: a free port chosen by the system
    int threads = 8;  // connections served at once (the API's gate bounds the work)
    ApiConfig api;
};

// Whether `host` only accepts connections from this machine (127.0.0.0/8, ::1, localhost).
bool isLoopbackHost(const std::string& host);

class ExploreServer {
public:
    ExploreServer(ServerOptions options, LookDev* lookdev);
    ~ExploreServer();
    ExploreServer(const ExploreServer&) = delete;
    ExploreServer& operator=(const ExploreServer&) = delete;

    // Binds the socket; returns the port. Throws std::runtime_error naming --host / --port.
    int bind();
    // Serves until stop(); call after bind(), typically on its own thread.
    void serve();
    // Thread-safe; makes serve() return once the requests in progress finish.
    void stop();

    ExploreApi& api();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace gabortrace::explore
