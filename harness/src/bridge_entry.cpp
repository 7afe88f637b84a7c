// SPDX-License-Identifier: MIT
// The C entry point QEMU's hil-bridge dlopen()s: hil_bridge_entry().
#include <cstdio>
#include <exception>

#include "hil/bridge_abi.h"
#include "session.hpp"

namespace {

void *create(const hil_host *host, const char *config, char *err, unsigned errlen) {
    try {
        return new hil::Session(*host, config);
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

void on_timer(void *inst, int64_t now) { static_cast<hil::Session *>(inst)->on_timer(now); }
void on_reset(void *inst, int64_t now) { static_cast<hil::Session *>(inst)->on_reset(now); }
void destroy(void *inst) { delete static_cast<hil::Session *>(inst); }

const hil_library kLibrary = {HIL_BRIDGE_ABI_VERSION, create, read, write, on_timer, on_reset, destroy};

}  // namespace

extern "C" __attribute__((visibility("default"))) const hil_library *hil_bridge_entry(void) { return &kLibrary; }
