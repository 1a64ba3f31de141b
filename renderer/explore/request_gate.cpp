#include "explore/request_gate.h"

#include <algorithm>

#include "explore/query_fields.h"

namespace gabortrace::explore {

RequestGate::RequestGate(int slots) : slots_(std::max(slots, 1)) {}

RequestGate::Ticket::Ticket(RequestGate* gate, std::shared_ptr<std::atomic<std::uint64_t>> latest,
                            std::uint64_t generation)
    : gate_(gate), latest_(std::move(latest)), generation_(generation) {}

RequestGate::Ticket::Ticket(Ticket&& other) noexcept
    : gate_(other.gate_), latest_(std::move(other.latest_)), generation_(other.generation_) {
    other.gate_ = nullptr;
}

RequestGate::Ticket::~Ticket() {
    if (gate_ != nullptr) gate_->release();
}

bool RequestGate::Ticket::stale() const {
    return latest_->load(std::memory_order_relaxed) != generation_;
}

void RequestGate::checkChannelName(const std::string& channel) {
    const bool nameOk = !channel.empty() && channel.size() <= 64 &&
                        std::all_of(channel.begin(), channel.end(), [](char c) {
                            return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                                   (c >= '0' && c <= '9') || c == '-' || c == '_';
                        });
    if (!nameOk) {
        throw RequestError("channel = '" + channel +
                           "': must be 1 to 64 letters, digits, '-' or '_'");
    }
}

std::optional<RequestGate::Ticket> RequestGate::enter(const std::string& channel) {
    checkChannelName(channel);
    std::unique_lock lock(mutex_);
    auto it = channels_.find(channel);
    if (it == channels_.end()) {
        if (channels_.size() >= kMaxChannels) {
            throw RequestError("channel = '" + channel + "': too many channels (at most " +
                               std::to_string(kMaxChannels) + ")");
        }
        it = channels_.emplace(channel, std::make_shared<std::atomic<std::uint64_t>>(0)).first;
    }
    const std::shared_ptr<std::atomic<std::uint64_t>> latest = it->second;
    const std::uint64_t generation = latest->fetch_add(1) + 1;
    freed_.notify_all();  // waiters of this channel are now stale: let them leave
    freed_.wait(lock, [&] { return running_ < slots_ || latest->load() != generation; });
    if (latest->load() != generation) {
        ++superseded_;
        return std::nullopt;
    }
    ++running_;
    return Ticket(this, latest, generation);
}

void RequestGate::supersedeAll() {
    {
        std::lock_guard lock(mutex_);
        for (auto& [name, latest] : channels_)
            latest->fetch_add(1);
    }
    freed_.notify_all();
}

bool RequestGate::supersede(const std::string& channel) {
    checkChannelName(channel);
    {
        std::lock_guard lock(mutex_);
        const auto it = channels_.find(channel);
        if (it == channels_.end()) return false;
        it->second->fetch_add(1);
    }
    freed_.notify_all();
    return true;
}

void RequestGate::release() {
    {
        std::lock_guard lock(mutex_);
        --running_;
    }
    freed_.notify_all();
}

int RequestGate::running() const {
    std::lock_guard lock(mutex_);
    return running_;
}

}  // namespace gabortrace::explore
