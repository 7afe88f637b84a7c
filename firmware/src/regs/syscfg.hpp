// SPDX-License-Identifier: MIT
// SYSCFG_CFGR1's DMA remap bits: RM0091 §9.1.1 (SYSCFG configuration register 1).
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace syscfg {

constexpr uintptr_t kSyscfgBase = 0x40010000;  // RM0091 §2.2.2, Table 1 (APB)

// RM0091 §9.1.1 SYSCFG_CFGR1: I2C1_DMA_RMP moves I2C1_RX and I2C1_TX from DMA channels 3
// and 2 to 7 and 6 (table 30).
struct Cfgr1 {
    static constexpr reg::Bits<Cfgr1> I2C1_DMA_RMP = reg::bit<Cfgr1>(27);
};

struct Registers {
    reg::Reg<Cfgr1> cfgr1;  // 0x00
};

inline Registers &regs() { return *reinterpret_cast<Registers *>(kSyscfgBase); }

}  // namespace syscfg
