// Ctrl-C during a render: while an InterruptScope lives, SIGINT sets a flag the render loop
// polls between tiles (so the command can write or discard what is done) instead of ending
// the process; a second Ctrl-C ends it at once.
#pragma once

#include <atomic>

namespace gabortrace::cli {

class InterruptScope {
public:
    InterruptScope();   // clears the flag and installs the handler
    ~InterruptScope();  // restores the previous handler
    InterruptScope(const InterruptScope&) = delete;
    InterruptScope& operator=(const InterruptScope&) = delete;

    // Set once SIGINT arrived; what renderImage's `cancel` argument wants.
    static const std::atomic<bool>* flag();

private:
    void (*previous_)(int);
};

}  // namespace gabortrace::cli
