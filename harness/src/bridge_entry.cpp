// SPDX-License-Identifier: MIT
// The C entry point QEMU's hil-bridge dlopen()s: hil_bridge_entry().
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <thread>

#include "hil/bridge_abi.h"
#include "session.hpp"

namespace {

// QEMU ends with the hil run that started it (or if that is already gone), and on its own
// a little after the run's wall-time limit, should nothing be left to kill it then.
void bound_this_process(const hil::RunConfig &c) {
    constexpr double kGrace_s = 10;  // the harness's own limit comes first
    if (c.parent_pid > 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != static_cast<pid_t>(c.parent_pid)) {
            std::fprintf(stderr, "hil-bridge: the hil run that started this emulator (pid %lld) is gone; ending\n",
                         static_cast<long long>(c.parent_pid));
            _exit(3);
        }
    }
    if (c.wall_timeout_s > 0)
        std::thread([limit = c.wall_timeout_s + kGrace_s] {
            std::this_thread::sleep_for(std::chrono::duration<double>(limit));
            std::fprintf(stderr, "hil-bridge: the wall-time limit (%.0f s) has passed and nothing stopped QEMU: it ends itself\n", limit);
            _exit(3);
        }).detach();
}

void *create(const hil_host *host, const char *config, char *err, unsigned errlen) {
    try {
        auto *session = new hil::Session(*host, config);
        bound_this_process(session->config());
        return session;
    } catch (const std::exception &e) {
        std::snprintf(err, errlen, "%s", e.what());
        return nullptr;
    }
}

int read(void *inst, uint32_t addr, unsigned size, int64_t now, uint32_t *value) {
    return static_cast<hil::Session *>(inst)->read(addr, size, now, *value);
}

int write(void *inst, uint32_t addr, unsigned size, uint32_t value, int64_t now) {
    return static_cast<hil::Session *>(inst)->write(addr, size, value, now);
}

int peek_stable(void *inst, uint32_t addr, unsigned size, uint32_t pc, int64_t now, uint32_t *value, int64_t *until) {
    return static_cast<hil::Session *>(inst)->peek_stable(addr, size, pc, now, *value, *until);
}

void reads_skipped(void *inst, uint32_t addr, unsigned size, uint32_t pc, uint64_t count, int64_t now) {
    static_cast<hil::Session *>(inst)->reads_skipped(addr, size, pc, count, now);
}

void on_timer(void *inst, int64_t now) { static_cast<hil::Session *>(inst)->on_timer(now); }
void on_reset(void *inst, int64_t now) { static_cast<hil::Session *>(inst)->on_reset(now); }
void on_sleep(void *inst, int64_t now, unsigned how) { static_cast<hil::Session *>(inst)->on_sleep(now, how); }
void destroy(void *inst) { delete static_cast<hil::Session *>(inst); }

const hil_library kLibrary = {HIL_BRIDGE_ABI_VERSION, create,   read,          write, on_timer, on_reset, on_sleep,
                              peek_stable,            reads_skipped, destroy};

}  // namespace

extern "C" __attribute__((visibility("default"))) const hil_library *hil_bridge_entry(void) { return &kLibrary; }
