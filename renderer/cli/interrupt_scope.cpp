#include "interrupt_scope.h"

#include <csignal>

namespace gabortrace::cli {
namespace {

// Lock-free, so the signal handler may touch it.
std::atomic<bool> gInterrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void onInterrupt(int) {
    gInterrupted.store(true);
    std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

}  // namespace

InterruptScope::InterruptScope() {
    gInterrupted.store(false);
    previous_ = std::signal(SIGINT, onInterrupt);
}

InterruptScope::~InterruptScope() {
    std::signal(SIGINT, previous_ == SIG_ERR ? SIG_DFL : previous_);
}

const std::atomic<bool>* InterruptScope::flag() {
    return &gInterrupted;
}

}  // namespace gabortrace::cli
