#include "explore/explore_server.h"

#include <stdexcept>

#include <httplib.h>

#include "explore/web_assets.h"

namespace gabortrace::explore {
namespace {

// The host part of a Host header ("127.0.0.1:8080", "[::1]:80", "localhost").
std::string hostName(const std::string& header) {
    if (!header.empty() && header.front() == '[') {
        const auto close = header.find(']');
        return close == std::string::npos ? header : header.substr(1, close - 1);
    }
    return header.substr(0, header.find(':'));
}

}  // namespace

bool isLoopbackHost(const std::string& host) {
    return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

struct ExploreServer::Impl {
    Impl(ServerOptions o, LookDev* lookdev) : options(std::move(o)), api(options.api, lookdev) {}

    ServerOptions options;
    ExploreApi api;
    httplib::Server server;
};

ExploreServer::ExploreServer(ServerOptions options, LookDev* lookdev)
    : impl_(std::make_unique<Impl>(std::move(options), lookdev)) {
    httplib::Server& s = impl_->server;
    const int threads = std::max(impl_->options.threads, 2);
    s.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
    // httplib's default sets SO_REUSEPORT, with which a second explorer on a port in use
    // binds too and the kernel splits the connections between them: SO_REUSEADDR only (a
    // restart need not wait for TIME_WAIT), so a busy port is an error.
    s.set_socket_options([](socket_t sock) {
        int yes = 1;
        ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    });
    s.set_payload_max_length(64 * 1024);  // every endpoint is a GET: bodies are never needed
    s.set_keep_alive_max_count(100);
    const bool loopback = isLoopbackHost(impl_->options.host);
    s.Get(".*", [this, loopback](const httplib::Request& req, httplib::Response& res) {
        // A page on another site can make the browser send requests here (DNS rebinding):
        // on a loopback address, answer only requests addressed to a loopback name.
        if (loopback && !isLoopbackHost(hostName(req.get_header_value("Host")))) {
            res.status = 403;
            res.set_content("{\"error\": \"Host header is not a loopback name\"}",
                            "application/json");
            return;
        }
        if (req.path.rfind("/api/", 0) == 0) {
            ApiResponse r = impl_->api.handle(req.path, req.params);
            res.status = r.status;
            for (const auto& [k, v] : r.headers)
                res.set_header(k, v);
            res.set_header("Cache-Control", "no-store");
            res.set_content(std::move(r.body), r.contentType.c_str());
            return;
        }
        const WebAsset* asset = findWebAsset(req.path);
        if (asset == nullptr) {
            res.status = 404;
            res.set_content("not found\n", "text/plain");
            return;
        }
        res.set_content(reinterpret_cast<const char*>(asset->data), asset->size,
                        std::string(contentTypeFor(asset->path)).c_str());
    });
    // Everything but GET is refused (httplib answers 404 for unrouted methods; say why).
    auto refuse = [](const httplib::Request&, httplib::Response& res) {
        res.status = 405;
        res.set_content("{\"error\": \"only GET is served\"}", "application/json");
    };
    s.Post(".*", refuse);
    s.Put(".*", refuse);
    s.Delete(".*", refuse);
}

ExploreServer::~ExploreServer() {
    stop();
}

int ExploreServer::bind() {
    httplib::Server& s = impl_->server;
    const std::string& host = impl_->options.host;
    const int port = impl_->options.port;
    const int bound = port == 0 ? s.bind_to_any_port(host.c_str())
                                : (s.bind_to_port(host.c_str(), port) ? port : -1);
    if (bound < 0) {
        throw std::runtime_error("--port " + std::to_string(port) + ": cannot listen on " + host +
                                 ":" + std::to_string(port) +
                                 " (in use, not an address of this machine, or not allowed)");
    }
    return bound;
}

void ExploreServer::serve() {
    impl_->server.listen_after_bind();
}

void ExploreServer::stop() {
    impl_->api.cancelAll();
    impl_->server.stop();
}

ExploreApi& ExploreServer::api() {
    return impl_->api;
}

}  // namespace gabortrace::explore
