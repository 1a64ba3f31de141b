#include "interrupt_scope.h"

#include <csignal>

namespace gabortrace::cli {
namespace {

// Lock-free, so the signal handler may touch them.
std::atomic<bool> gInterrupted{false};
std::atomic<int> gSignal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void onInterrupt(int sig) {
    gSignal.store(sig);
    gInterrupted.store(true);
    // A second signal of either kind ends the process at once.
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
}

void (*restorable(void (*handler)(int)))(int) {
    return handler == SIG_ERR ? SIG_DFL : handler;
}

}  // namespace

InterruptScope::InterruptScope() {
    gInterrupted.store(false);
    gSignal.store(0);
    previousInt_ = std::signal(SIGINT, onInterrupt);
    previousTerm_ = std::signal(SIGTERM, onInterrupt);
}

InterruptScope::~InterruptScope() {
    std::signal(SIGINT, restorable(previousInt_));
    std::signal(SIGTERM, restorable(previousTerm_));
}

const std::atomic<bool>* InterruptScope::flag() {
    return &gInterrupted;
}

int InterruptScope::signalReceived() {
    return gSignal.load();
}

int InterruptScope::exitStatus() {
    const int sig = gSignal.load();
    return sig == 0 ? 0 : 128 + sig;
}

}  // namespace gabortrace::cli
