// Ctrl-C, and the SIGTERM that `timeout`, systemd and farm managers send, during a render:
// while an InterruptScope lives, either signal sets a flag the render loop polls between tiles
// (so the command can write what is done, marked partial) instead of ending the process; a
// second signal of either kind ends it at once.
#pragma once

#include <atomic>

namespace gabortrace::cli {

class InterruptScope {
public:
    InterruptScope();   // clears the flag and installs the handlers
    ~InterruptScope();  // restores the previous handlers
    InterruptScope(const InterruptScope&) = delete;
    InterruptScope& operator=(const InterruptScope&) = delete;

    // Set once SIGINT or SIGTERM arrived; what renderImage's `cancel` argument wants.
    static const std::atomic<bool>* flag();
    // The signal that set the flag (0 if none), and the exit status a shell reports for a
    // process it ended: 128 + signal (130 for SIGINT, 143 for SIGTERM), 0 if none.
    static int signalReceived();
    static int exitStatus();

private:
    void (*previousInt_)(int);
    void (*previousTerm_)(int);
};

}  // namespace gabortrace::cli
