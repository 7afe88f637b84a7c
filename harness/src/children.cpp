// SPDX-License-Identifier: MIT
#include "children.hpp"

#include <signal.h>

#include <atomic>
#include <initializer_list>

namespace hil {
namespace {
constexpr int kMaxChildren = 256;  // more than any --jobs this machine can use
std::atomic<pid_t> g_children[kMaxChildren];
std::atomic<int> g_stop_signal{SIGTERM};

void on_stop(int sig) {  // async-signal-safe: kill, signal and raise only
    for (auto &c : g_children)
        if (const pid_t p = c.load(); p > 0) kill(p, g_stop_signal.load());
    signal(sig, SIG_DFL);
    raise(sig);
}
}  // namespace

void stop_children_on_signals(int stop_signal) {
    g_stop_signal = stop_signal;
    struct sigaction sa = {};
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
}

void track_child(pid_t pid) {
    for (auto &c : g_children) {
        pid_t empty = 0;
        if (c.compare_exchange_strong(empty, pid)) return;
    }
}

void untrack_child(pid_t pid) {
    for (auto &c : g_children) {
        pid_t p = pid;
        if (c.compare_exchange_strong(p, 0)) return;
    }
}

}  // namespace hil
