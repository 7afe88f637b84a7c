// SPDX-License-Identifier: MIT
// Cortex-M0 NVIC and SCB registers used by the firmware: ARMv6-M ARM §B3.2/§B3.4
// (the core's system control space; RM0091 §11.1 lists the STM32F0 IRQ numbers).
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace nvic {

constexpr uintptr_t kNvicBase = 0xE000E100;  // NVIC_ISER
constexpr uintptr_t kScbAircr = 0xE000ED0C;  // SCB_AIRCR
constexpr unsigned kIrqLines = 32;           // external interrupts on ARMv6-M

// NVIC_ISER: write 1 to enable an IRQ, writing 0 has no effect.
struct Iser {
    using SETENA = reg::IndexedField<Iser, 1, kIrqLines>;
};
// NVIC_ICER: write 1 to disable an IRQ.
struct Icer {
    using CLRENA = reg::IndexedField<Icer, 1, kIrqLines>;
};

struct Registers {
    reg::Reg<Iser> iser;         // 0xE000E100
    reg::Unused reserved0[31];
    reg::Reg<Icer> icer;         // 0xE000E180
};
static_assert(offsetof(Registers, icer) == 0x80, "ARMv6-M NVIC layout");

inline Registers &regs() { return *reinterpret_cast<Registers *>(kNvicBase); }

inline void enable_irq(unsigned irq) { regs().iser.write(Iser::SETENA::of(irq, 1)); }

// SCB_AIRCR, ARMv6-M ARM §B3.2.6: writes need VECTKEY = 0x05FA.
struct Aircr {
    static constexpr reg::Bits<Aircr> VECTCLRACTIVE = reg::bit<Aircr>(1);
    static constexpr reg::Bits<Aircr> SYSRESETREQ = reg::bit<Aircr>(2);
    static constexpr reg::Bits<Aircr> ENDIANNESS = reg::bit<Aircr>(15);
    using VECTKEY = reg::Field<Aircr, 16, 16>;
    static constexpr uint32_t kVectKey = 0x05FA;
};

inline reg::Reg<Aircr> &aircr() { return *reinterpret_cast<reg::Reg<Aircr> *>(kScbAircr); }

}  // namespace nvic
