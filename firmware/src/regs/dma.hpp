// SPDX-License-Identifier: MIT
// DMA1 register map: RM0091 §10.6.
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace dma {

constexpr uintptr_t kDma1Base = 0x40020000;  // RM0091 §2.2.2, Table 1 (AHB)

// RM0091 §10.6.1 DMA_ISR and §10.6.2 DMA_IFCR: four flags per channel n (1-based).
struct Isr {};
struct Ifcr {};
constexpr reg::Bits<Isr> tcif(unsigned n) { return reg::bit<Isr>(4 * (n - 1) + 1); }
constexpr reg::Bits<Isr> teif(unsigned n) { return reg::bit<Isr>(4 * (n - 1) + 3); }
constexpr reg::Bits<Ifcr> cgif(unsigned n) { return reg::bit<Ifcr>(4 * (n - 1)); }  // clears all four

// RM0091 §10.6.3 DMA_CCRx.
struct Ccr {
    static constexpr reg::Bits<Ccr> EN = reg::bit<Ccr>(0);
    static constexpr reg::Bits<Ccr> TCIE = reg::bit<Ccr>(1);
    static constexpr reg::Bits<Ccr> TEIE = reg::bit<Ccr>(3);
    static constexpr reg::Bits<Ccr> DIR = reg::bit<Ccr>(4);   // 1: memory -> peripheral
    static constexpr reg::Bits<Ccr> MINC = reg::bit<Ccr>(7);
    using PSIZE = reg::Field<Ccr, 8, 2>;
    using MSIZE = reg::Field<Ccr, 10, 2>;
    using PL = reg::Field<Ccr, 12, 2>;
};
struct Cndtr {
    using NDT = reg::Field<Cndtr, 0, 16>;
};
struct Cpar {};
struct Cmar {};

struct Channel {
    reg::Reg<Ccr> ccr;
    reg::Reg<Cndtr> cndtr;
    reg::Reg<Cpar> cpar;
    reg::Reg<Cmar> cmar;
    reg::Unused reserved;
};

struct Regs {
    reg::Reg<Isr> isr;
    reg::Reg<Ifcr> ifcr;
    Channel ch[7];  // ch[0] is channel 1
};
static_assert(offsetof(Regs, ch) == 0x08 && sizeof(Channel) == 0x14, "DMA layout");

inline Regs &dma1() { return *reinterpret_cast<Regs *>(kDma1Base); }

}  // namespace dma
