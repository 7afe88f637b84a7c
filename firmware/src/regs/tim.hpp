// SPDX-License-Identifier: MIT
// Timer register map of the four-channel timers: the general-purpose TIM2/TIM3 block
// (RM0091 §18.4; TIM2 is 32-bit, TIM3 16-bit) and the advanced-control TIM1, which has
// the same registers at the same offsets plus RCR and BDTR (RM0091 §17.4).
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace tim {

constexpr uintptr_t kTim1Base = 0x40012C00;  // RM0091 §2.2.2, Table 1 (APB)
constexpr uintptr_t kTim2Base = 0x40000000;
constexpr uintptr_t kTim3Base = 0x40000400;
constexpr uintptr_t kTim7Base = 0x40001400;  // the basic timer TIM7 (RM0091 §21): CR1..ARR only, no channels
constexpr unsigned kChannels = 4;

// RM0091 §18.4.1 TIMx_CR1, reset 0.
struct Cr1 {
    static constexpr reg::Bits<Cr1> CEN = reg::bit<Cr1>(0);
    static constexpr reg::Bits<Cr1> UDIS = reg::bit<Cr1>(1);
    static constexpr reg::Bits<Cr1> URS = reg::bit<Cr1>(2);
    static constexpr reg::Bits<Cr1> OPM = reg::bit<Cr1>(3);
    static constexpr reg::Bits<Cr1> DIR = reg::bit<Cr1>(4);
    using CMS = reg::Field<Cr1, 5, 2>;
    static constexpr reg::Bits<Cr1> ARPE = reg::bit<Cr1>(7);
    using CKD = reg::Field<Cr1, 8, 2>;
};
// RM0091 §18.4.4 TIMx_DIER, reset 0.
struct Dier {
    static constexpr reg::Bits<Dier> UIE = reg::bit<Dier>(0);
    static constexpr reg::Bits<Dier> CC1IE = reg::bit<Dier>(1);
    static constexpr reg::Bits<Dier> CC2IE = reg::bit<Dier>(2);
    static constexpr reg::Bits<Dier> CC3IE = reg::bit<Dier>(3);
    static constexpr reg::Bits<Dier> CC4IE = reg::bit<Dier>(4);
    static constexpr reg::Bits<Dier> TIE = reg::bit<Dier>(6);
    static constexpr reg::Bits<Dier> UDE = reg::bit<Dier>(8);
};
// RM0091 §18.4.5 TIMx_SR, reset 0. Flags are rc_w0: writing 0 clears, writing 1 has no effect.
struct Sr {
    static constexpr reg::Bits<Sr> UIF = reg::bit<Sr>(0);
    static constexpr reg::Bits<Sr> CC1IF = reg::bit<Sr>(1);
    static constexpr reg::Bits<Sr> CC2IF = reg::bit<Sr>(2);
    static constexpr reg::Bits<Sr> CC3IF = reg::bit<Sr>(3);
    static constexpr reg::Bits<Sr> CC4IF = reg::bit<Sr>(4);
    static constexpr reg::Bits<Sr> COMIF = reg::bit<Sr>(5);  // TIM1 only (§17.4.5); reserved on TIM2/TIM3
    static constexpr reg::Bits<Sr> TIF = reg::bit<Sr>(6);
    static constexpr reg::Bits<Sr> BIF = reg::bit<Sr>(7);  // TIM1 only (§17.4.5); reserved on TIM2/TIM3
    static constexpr reg::Bits<Sr> CC1OF = reg::bit<Sr>(9);
    static constexpr reg::Bits<Sr> CC2OF = reg::bit<Sr>(10);
    static constexpr reg::Bits<Sr> CC3OF = reg::bit<Sr>(11);
    static constexpr reg::Bits<Sr> CC4OF = reg::bit<Sr>(12);
    // Every flag TIM2/TIM3 define: write this with one flag removed to clear only that flag.
    static constexpr reg::Bits<Sr> kAllFlags =
        UIF | CC1IF | CC2IF | CC3IF | CC4IF | TIF | CC1OF | CC2OF | CC3OF | CC4OF;
    // TIM1 defines two more; writing 1 to the reserved bits of TIM2/TIM3 is not allowed.
    static constexpr reg::Bits<Sr> kAllFlagsAdvanced = kAllFlags | COMIF | BIF;
};
// RM0091 §18.4.6 TIMx_EGR, reset 0 (write-only).
struct Egr {
    static constexpr reg::Bits<Egr> UG = reg::bit<Egr>(0);
};
// RM0091 §18.4.7 TIMx_CCMR1 / §18.4.8 TIMx_CCMR2, output compare mode, reset 0.
// Channel 2k+1 in the low byte, channel 2k+2 in the high byte.
struct Ccmr {
    using CC1S = reg::Field<Ccmr, 0, 2>;
    static constexpr reg::Bits<Ccmr> OC1FE = reg::bit<Ccmr>(2);
    static constexpr reg::Bits<Ccmr> OC1PE = reg::bit<Ccmr>(3);
    using OC1M = reg::Field<Ccmr, 4, 3>;
    static constexpr reg::Bits<Ccmr> OC1CE = reg::bit<Ccmr>(7);
    using CC2S = reg::Field<Ccmr, 8, 2>;
    static constexpr reg::Bits<Ccmr> OC2FE = reg::bit<Ccmr>(10);
    static constexpr reg::Bits<Ccmr> OC2PE = reg::bit<Ccmr>(11);
    using OC2M = reg::Field<Ccmr, 12, 3>;
    static constexpr reg::Bits<Ccmr> OC2CE = reg::bit<Ccmr>(15);
    static constexpr uint32_t kCcOutput = 0b00;
    static constexpr uint32_t kOcPwmMode1 = 0b110;  // active while CNT < CCR (upcounting)
};
// RM0091 §18.4.9 TIMx_CCER, reset 0.
struct Ccer {
    static constexpr reg::Bits<Ccer> CC1E = reg::bit<Ccer>(0);
    static constexpr reg::Bits<Ccer> CC1P = reg::bit<Ccer>(1);
    static constexpr reg::Bits<Ccer> CC1NP = reg::bit<Ccer>(3);
    static constexpr reg::Bits<Ccer> CC2E = reg::bit<Ccer>(4);
    static constexpr reg::Bits<Ccer> CC2P = reg::bit<Ccer>(5);
    static constexpr reg::Bits<Ccer> CC2NP = reg::bit<Ccer>(7);
    static constexpr reg::Bits<Ccer> CC3E = reg::bit<Ccer>(8);
    static constexpr reg::Bits<Ccer> CC3P = reg::bit<Ccer>(9);
    static constexpr reg::Bits<Ccer> CC3NP = reg::bit<Ccer>(11);
    static constexpr reg::Bits<Ccer> CC4E = reg::bit<Ccer>(12);
    static constexpr reg::Bits<Ccer> CC4P = reg::bit<Ccer>(13);
    static constexpr reg::Bits<Ccer> CC4NP = reg::bit<Ccer>(15);
};
// RM0091 §18.4.11 TIMx_PSC, §18.4.12 TIMx_ARR, §18.4.13-16 TIMx_CCRy: 16 bits on TIM1 and
// TIM3, 32 on TIM2 (ARR and CCRy); the fields name the 16 bits all three have.
struct Psc {
    using PSC = reg::Field<Psc, 0, 16>;
};
struct Arr {
    using ARR = reg::Field<Arr, 0, 16>;
};
// RM0091 §18.4.10 TIMx_CNT (TIM1, TIM3: 16 bits; TIM2: 32, the bits above 15 read 0 while
// ARR < 2^16).
struct Cnt {
    using CNT = reg::Field<Cnt, 0, 16>;
};
struct Ccr {
    using CCR = reg::Field<Ccr, 0, 16>;
};
// RM0091 §17.4.18 TIM1_BDTR, reset 0: MOE enables the outputs whose CCxE (or CCxNE) is set;
// while it is 0 they are off or idle whatever the channel is set to.
struct Bdtr {
    using DTG = reg::Field<Bdtr, 0, 8>;
    using LOCK = reg::Field<Bdtr, 8, 2>;
    static constexpr reg::Bits<Bdtr> OSSI = reg::bit<Bdtr>(10);
    static constexpr reg::Bits<Bdtr> OSSR = reg::bit<Bdtr>(11);
    static constexpr reg::Bits<Bdtr> BKE = reg::bit<Bdtr>(12);
    static constexpr reg::Bits<Bdtr> BKP = reg::bit<Bdtr>(13);
    static constexpr reg::Bits<Bdtr> AOE = reg::bit<Bdtr>(14);
    static constexpr reg::Bits<Bdtr> MOE = reg::bit<Bdtr>(15);
};

// RM0091 §18.4.19 TIMx_DCR and §18.4.20 TIMx_DMAR: a DMA burst of DBL + 1 transfers through
// DMAR reaches the registers from DBA (in words from CR1) on.
struct Dcr {
    using DBA = reg::Field<Dcr, 0, 5>;
    using DBL = reg::Field<Dcr, 8, 5>;
};
struct Dmar {};

struct Registers {
    reg::Reg<Cr1> cr1;         // 0x00
    reg::Unused cr2;           // 0x04
    reg::Unused smcr;          // 0x08
    reg::Reg<Dier> dier;       // 0x0C
    reg::Reg<Sr> sr;           // 0x10
    reg::Reg<Egr> egr;         // 0x14
    reg::Reg<Ccmr> ccmr1;      // 0x18
    reg::Reg<Ccmr> ccmr2;      // 0x1C
    reg::Reg<Ccer> ccer;       // 0x20
    reg::Reg<Cnt> cnt;         // 0x24
    reg::Reg<Psc> psc;         // 0x28
    reg::Reg<Arr> arr;         // 0x2C
    reg::Unused rcr;           // 0x30 TIM1_RCR (repetition counter); reserved on TIM2/TIM3
    reg::Reg<Ccr> ccr[kChannels];  // 0x34..0x40 CCR1..CCR4
    reg::Reg<Bdtr> bdtr;       // 0x44 TIM1_BDTR; reserved on TIM2/TIM3
    reg::Reg<Dcr> dcr;         // 0x48
    reg::Reg<Dmar> dmar;       // 0x4C
};
static_assert(offsetof(Registers, ccer) == 0x20, "RM0091 §18.4.19 register map");
static_assert(offsetof(Registers, psc) == 0x28, "RM0091 §18.4.19 register map");
static_assert(offsetof(Registers, ccr) == 0x34, "RM0091 §18.4.19 register map");
static_assert(offsetof(Registers, dmar) == 0x4C, "RM0091 §18.4.19 register map");
static_assert(offsetof(Registers, bdtr) == 0x44, "RM0091 §17.4.21 register map");

// TIMn, n = 1, 2, 3 or 7 (TIM7: only the counter's registers may be used).
inline Registers &regs(unsigned n) {
    return *reinterpret_cast<Registers *>(n == 1 ? kTim1Base : n == 2 ? kTim2Base : n == 7 ? kTim7Base : kTim3Base);
}

}  // namespace tim
