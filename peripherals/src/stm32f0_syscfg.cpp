// SPDX-License-Identifier: MIT
// STM32F0 SYSCFG, RM0091 section 9.1 (registers), STM32F07x bit set.
#include "hil/stm32f0_syscfg.hpp"

#include <cstdio>

namespace hil {
using namespace syscfg;

Stm32f0Syscfg::Stm32f0Syscfg(EventSink &sink) : sink_(sink) { reset(0); }

void Stm32f0Syscfg::reset(Time) {
    // 9.1.1: MEM_MODE takes the boot mode; this board boots from main flash (BOOT0 low).
    cfgr1_ = kCfgr1.reset();
    cfgr2_ = kCfgr2.reset();
    for (auto &r : exticr_) r = kExticr.reset();
}

uint32_t Stm32f0Syscfg::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case CFGR1: return kCfgr1.read(cfgr1_);
    case EXTICR1: case EXTICR2: case EXTICR3: case EXTICR4: return kExticr.read(exticr_[(offset - EXTICR1) / 4]);
    case CFGR2: return kCfgr2.read(cfgr2_);
    case comp::kCsrOffset:
        if (comp) return comp->read_csr(now);
        break;
    }
    sink_.guest_error(now, offset, "SYSCFG read of reserved offset");
    return 0;
}

void Stm32f0Syscfg::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    char msg[128];
    switch (offset) {
    case CFGR1:
        if (kCfgr1.reserved_ones(v)) {
            std::snprintf(msg, sizeof msg, "SYSCFG_CFGR1 bits 0x%08X are reserved on the STM32F07x; ignored", kCfgr1.reserved_ones(v));
            sink_.guest_error(now, offset, msg);
        }
        if (MEM_MODE.get(v) & 1u) {
            std::snprintf(msg, sizeof msg, "SYSCFG_CFGR1 MEM_MODE=%u (system memory or SRAM at 0) not modelled: flash stays at 0",
                          MEM_MODE.get(v));
            sink_.unmodelled(now, offset, msg);
        }
        cfgr1_ = kCfgr1.write(cfgr1_, v);
        return;
    case EXTICR1: case EXTICR2: case EXTICR3: case EXTICR4: {
        const unsigned reg = (offset - EXTICR1) / 4;
        uint32_t keep = kExticr.write(exticr_[reg], v);
        for (unsigned i = 0; i < kLinesPerReg; ++i) {
            const unsigned port = (keep >> (kPortBits * i)) & 0xFu;
            if (port >= kPorts) {  // "other configurations: reserved"
                std::snprintf(msg, sizeof msg, "SYSCFG_EXTICR%u: EXTI%u source %u is reserved (ports A..F are 0..5); line keeps port %c",
                              reg + 1, reg * kLinesPerReg + i, port, 'A' + static_cast<int>(exti_port(reg * kLinesPerReg + i)));
                sink_.guest_error(now, offset, msg);
                keep = (keep & ~(0xFu << (kPortBits * i))) | (exticr_[reg] & (0xFu << (kPortBits * i)));
            }
        }
        const bool changed = keep != exticr_[reg];
        exticr_[reg] = keep;
        if (changed && on_exti_mux) on_exti_mux(now);
        return;
    }
    case CFGR2: {
        // Locks are set-only until a system reset; SRAM_PEF (never set here: no parity errors) is rc_w1.
        cfgr2_ = kCfgr2.write(cfgr2_, v);
        if (kCfgr2.reserved_ones(v)) sink_.guest_error(now, offset, "SYSCFG_CFGR2 reserved bits written");
        return;
    }
    case comp::kCsrOffset:
        if (!comp) break;
        comp->write_csr(v, now);
        return;
    }
    sink_.guest_error(now, offset, "SYSCFG write of reserved offset");
}

}  // namespace hil
