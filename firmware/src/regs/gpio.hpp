// SPDX-License-Identifier: MIT
// GPIO port register map (ports A..F share one layout): RM0091 §8.4.
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace gpio {

constexpr uintptr_t kGpioABase = 0x48000000;  // RM0091 §2.2.2, Table 1 (AHB2): GPIOA
constexpr uintptr_t kPortStride = 0x400;      // GPIOB at 0x48000400 ... GPIOF at 0x48001400
constexpr unsigned kPinsPerPort = 16;

// RM0091 §8.4.1 GPIOx_MODER; reset 0x2800_0000 on port A (PA13/PA14 are SWD), 0 elsewhere.
struct Moder {
    using MODE = reg::IndexedField<Moder, 2, kPinsPerPort>;
    static constexpr uint32_t kInput = 0b00;
    static constexpr uint32_t kOutput = 0b01;
    static constexpr uint32_t kAlternate = 0b10;
    static constexpr uint32_t kAnalog = 0b11;
};
// RM0091 §8.4.2 GPIOx_OTYPER, reset 0.
struct Otyper {
    using OT = reg::IndexedField<Otyper, 1, kPinsPerPort>;
    static constexpr uint32_t kPushPull = 0;
    static constexpr uint32_t kOpenDrain = 1;
};
// RM0091 §8.4.3 GPIOx_OSPEEDR; reset 0x0C00_0000 on port A, 0 elsewhere.
struct Ospeedr {
    using OSPEED = reg::IndexedField<Ospeedr, 2, kPinsPerPort>;
    static constexpr uint32_t kLow = 0b00;
    static constexpr uint32_t kMedium = 0b01;
    static constexpr uint32_t kHigh = 0b11;
};
// RM0091 §8.4.4 GPIOx_PUPDR; reset 0x2400_0000 on port A, 0 elsewhere.
struct Pupdr {
    using PUPD = reg::IndexedField<Pupdr, 2, kPinsPerPort>;
    static constexpr uint32_t kNone = 0b00;
    static constexpr uint32_t kPullUp = 0b01;
    static constexpr uint32_t kPullDown = 0b10;
};
// RM0091 §8.4.7 GPIOx_BSRR (write-only): BS sets the pin's ODR bit, BR clears it; BS wins.
struct Bsrr {
    static constexpr reg::Bits<Bsrr> bs(unsigned pin) { return reg::Bits<Bsrr>(1u << pin); }
    static constexpr reg::Bits<Bsrr> br(unsigned pin) { return reg::Bits<Bsrr>(1u << (kPinsPerPort + pin)); }
};
// RM0091 §8.4.9 / §8.4.10 GPIOx_AFRL (pins 0..7) and GPIOx_AFRH (pins 8..15), reset 0:
// AFSEL = n selects AFn (datasheet tables 14-19 list each pin's functions).
struct Afr {
    using AFSEL = reg::IndexedField<Afr, 4, 8>;
    static constexpr uint32_t kAfMax = 7;
};

struct Registers {
    reg::Reg<Moder> moder;      // 0x00
    reg::Reg<Otyper> otyper;    // 0x04
    reg::Reg<Ospeedr> ospeedr;  // 0x08
    reg::Reg<Pupdr> pupdr;      // 0x0C
    reg::Unused idr;            // 0x10
    reg::Unused odr;            // 0x14
    reg::Reg<Bsrr> bsrr;        // 0x18
    reg::Unused lckr;           // 0x1C
    reg::Reg<Afr> afr[2];       // 0x20 AFRL, 0x24 AFRH
    reg::Unused brr;            // 0x28
};
static_assert(offsetof(Registers, afr) == 0x20, "RM0091 §8.4.12 register map");
static_assert(offsetof(Registers, brr) == 0x28, "RM0091 §8.4.12 register map");

// Port n at kGpioABase + n * kPortStride; the STM32F072 has ports A to F (RM0091 §2.2.2).
constexpr unsigned kPorts = 6;

inline Registers &regs(unsigned port) { return *reinterpret_cast<Registers *>(kGpioABase + port * kPortStride); }

}  // namespace gpio
