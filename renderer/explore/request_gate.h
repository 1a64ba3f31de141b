// Keeps a slider storm from queueing minutes of work: requests are grouped in channels (one per
// view of the page), a new request on a channel supersedes every older one there (a render in
// progress notices between rows and stops), and at most `slots` renders run at once; a request
// that becomes stale while waiting for a slot leaves without rendering.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace gabortrace::explore {

class RequestGate {
public:
    // At most this many channels (names are chosen by clients); more is a RequestError.
    static constexpr std::size_t kMaxChannels = 256;

    explicit RequestGate(int slots);

    // Throws RequestError unless `channel` is 1..64 letters, digits, '-' or '_'.
    static void checkChannelName(const std::string& channel);

    class Ticket {
    public:
        Ticket(Ticket&& other) noexcept;
        Ticket& operator=(Ticket&&) = delete;
        ~Ticket();
        // True once a newer request entered the same channel.
        bool stale() const;

    private:
        friend class RequestGate;
        Ticket(RequestGate* gate, std::shared_ptr<std::atomic<std::uint64_t>> latest,
               std::uint64_t generation);
        RequestGate* gate_;
        std::shared_ptr<std::atomic<std::uint64_t>> latest_;
        std::uint64_t generation_;
    };

    // Makes this the newest request of `channel` (a name of 1..64 letters, digits, '-' or '_';
    // RequestError otherwise), then waits for a slot. Empty when superseded while waiting.
    std::optional<Ticket> enter(const std::string& channel);

    // Makes every request stale (the server is stopping): renders stop at their next row.
    void supersedeAll();

    // Makes the requests of `channel` stale without entering a new one (the page's views of
    // settings it has left); false when the channel has never been used.
    bool supersede(const std::string& channel);

    // Requests superseded so far (waiting or running), for tests and the status endpoint.
    std::uint64_t superseded() const { return superseded_.load(); }
    void countSuperseded() { ++superseded_; }
    int running() const;

private:
    void release();

    const int slots_;
    mutable std::mutex mutex_;
    std::condition_variable freed_;
    int running_ = 0;
    std::map<std::string, std::shared_ptr<std::atomic<std::uint64_t>>> channels_;
    std::atomic<std::uint64_t> superseded_{0};
};

}  // namespace gabortrace::explore
