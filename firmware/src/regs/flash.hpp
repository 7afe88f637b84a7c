// SPDX-License-Identifier: MIT
// Flash interface register map (only FLASH_ACR is used): RM0091 §3.5.
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace flash {

constexpr uintptr_t kBase = 0x40022000;  // RM0091 §2.2.2, Table 1 (AHB1)

// RM0091 §3.5.1 FLASH_ACR, reset 0x0000_0030.
struct Acr {
    using LATENCY = reg::Field<Acr, 0, 3>;  // 000: SYSCLK <= 24 MHz, 001: 24 < SYSCLK <= 48 MHz
    static constexpr reg::Bits<Acr> PRFTBE = reg::bit<Acr>(4);  // prefetch buffer enable
    static constexpr reg::Bits<Acr> PRFTBS = reg::bit<Acr>(5);  // prefetch buffer status (read-only)
    static constexpr uint32_t kOneWaitState = 0b001;
};

struct Registers {
    reg::Reg<Acr> acr;  // 0x00
    reg::Unused keyr;   // 0x04
    reg::Unused optkeyr;  // 0x08
    reg::Unused sr;     // 0x0C
    reg::Unused cr;     // 0x10
    reg::Unused ar;     // 0x14
    reg::Unused reserved;  // 0x18
    reg::Unused obr;    // 0x1C
    reg::Unused wrpr;   // 0x20
};
static_assert(offsetof(Registers, wrpr) == 0x20, "RM0091 §3.5.9 register map");

inline Registers &regs() { return *reinterpret_cast<Registers *>(kBase); }

}  // namespace flash
