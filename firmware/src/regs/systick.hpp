// SPDX-License-Identifier: MIT
// SysTick timer registers: ARMv6-M ARM §B3.3 (SYST_CSR, SYST_RVR, SYST_CVR).
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace systick {

constexpr uintptr_t kBase = 0xE000E010;

struct Csr {
    static constexpr reg::Bits<Csr> ENABLE = reg::bit<Csr>(0);
    static constexpr reg::Bits<Csr> TICKINT = reg::bit<Csr>(1);
    static constexpr reg::Bits<Csr> CLKSOURCE = reg::bit<Csr>(2);  // 1: the processor clock
    static constexpr reg::Bits<Csr> COUNTFLAG = reg::bit<Csr>(16);  // counted to 0 since last read (read clears)
};
struct Rvr {
    using RELOAD = reg::Field<Rvr, 0, 24>;
};
struct Cvr {};

struct Registers {
    reg::Reg<Csr> csr;  // 0xE000E010
    reg::Reg<Rvr> rvr;  // 0xE000E014
    reg::Reg<Cvr> cvr;  // 0xE000E018 (any write clears it)
};
static_assert(offsetof(Registers, cvr) == 0x08, "ARMv6-M SysTick layout");

inline Registers &regs() { return *reinterpret_cast<Registers *>(kBase); }

}  // namespace systick
