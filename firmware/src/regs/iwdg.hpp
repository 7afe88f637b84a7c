// SPDX-License-Identifier: MIT
// IWDG register map: RM0091 §25.4.
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace iwdg {

constexpr uintptr_t kIwdgBase = 0x40003000;  // RM0091 §2.2.2, Table 1 (APB)

// RM0091 §25.4.1 IWDG_KR: write-only keys.
struct Kr {
    using KEY = reg::Field<Kr, 0, 16>;
};
constexpr uint32_t kKeyStart = 0xCCCC, kKeyReload = 0xAAAA, kKeyAccess = 0x5555;
// RM0091 §25.4.2 IWDG_PR: prescaler LSI / (4 << PR).
struct Pr {
    using PR = reg::Field<Pr, 0, 3>;
};
// RM0091 §25.4.3 IWDG_RLR: reload value, reset 0xFFF.
struct Rlr {
    using RL = reg::Field<Rlr, 0, 12>;
};
// RM0091 §25.4.4 IWDG_SR: an update of PR/RLR/WINR is in progress.
struct Sr {
    static constexpr reg::Bits<Sr> PVU = reg::bit<Sr>(0);
    static constexpr reg::Bits<Sr> RVU = reg::bit<Sr>(1);
    static constexpr reg::Bits<Sr> WVU = reg::bit<Sr>(2);
};

struct Regs {
    reg::Reg<Kr> KR;
    reg::Reg<Pr> PR;
    reg::Reg<Rlr> RLR;
    reg::Reg<Sr> SR;
    reg::Unused WINR;
};
static_assert(offsetof(Regs, WINR) == 0x10, "IWDG layout");

inline Regs &iwdg() { return *reinterpret_cast<Regs *>(kIwdgBase); }

}  // namespace iwdg
