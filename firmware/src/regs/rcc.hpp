// SPDX-License-Identifier: MIT
// RCC register map, STM32F072: RM0091 §6.4 (reset and clock control registers).
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace rcc {

constexpr uintptr_t kBase = 0x40021000;  // RM0091 §2.2.2, Table 1 (AHB1)

// RM0091 §6.4.1 RCC_CR, reset 0x0000_XX83.
struct Cr {
    static constexpr reg::Bits<Cr> HSION = reg::bit<Cr>(0);
    static constexpr reg::Bits<Cr> HSIRDY = reg::bit<Cr>(1);
    using HSITRIM = reg::Field<Cr, 3, 5>;
    using HSICAL = reg::Field<Cr, 8, 8>;
    static constexpr reg::Bits<Cr> HSEON = reg::bit<Cr>(16);
    static constexpr reg::Bits<Cr> HSERDY = reg::bit<Cr>(17);
    static constexpr reg::Bits<Cr> HSEBYP = reg::bit<Cr>(18);
    static constexpr reg::Bits<Cr> CSSON = reg::bit<Cr>(19);
    static constexpr reg::Bits<Cr> PLLON = reg::bit<Cr>(24);
    static constexpr reg::Bits<Cr> PLLRDY = reg::bit<Cr>(25);
};

// RM0091 §6.4.3 RCC_CIR, reset 0x0000_0000: CSSF is set when the clock security system
// finds the crystal stopped; CSSC (write 1) clears it, and with it the NMI's cause.
struct Cir {
    static constexpr reg::Bits<Cir> CSSF = reg::bit<Cir>(7);
    static constexpr reg::Bits<Cir> CSSC = reg::bit<Cir>(23);
};

// RM0091 §6.4.2 RCC_CFGR, reset 0x0000_0000.
struct Cfgr {
    using SW = reg::Field<Cfgr, 0, 2>;       // system clock switch
    using SWS = reg::Field<Cfgr, 2, 2>;      // system clock switch status (read-only)
    using HPRE = reg::Field<Cfgr, 4, 4>;     // AHB prescaler, 0xxx = /1
    using PPRE = reg::Field<Cfgr, 8, 3>;     // APB prescaler, 0xx = /1
    static constexpr reg::Bits<Cfgr> ADCPRE = reg::bit<Cfgr>(14);
    using PLLSRC = reg::Field<Cfgr, 15, 2>;  // 00 = HSI/2 (fixed /2, PREDIV unused)
    static constexpr reg::Bits<Cfgr> PLLXTPRE = reg::bit<Cfgr>(17);
    using PLLMUL = reg::Field<Cfgr, 18, 4>;  // 0000 = x2 ... 1010 = x12
    using MCO = reg::Field<Cfgr, 24, 4>;
    using MCOPRE = reg::Field<Cfgr, 28, 3>;
    static constexpr reg::Bits<Cfgr> PLLNODIV = reg::bit<Cfgr>(31);

    // SW / SWS encodings.
    static constexpr uint32_t kClockHsi = 0b00;
    static constexpr uint32_t kClockHse = 0b01;
    static constexpr uint32_t kClockPll = 0b10;
    static constexpr uint32_t kClockHsi48 = 0b11;
    static constexpr uint32_t kHpreDiv1 = 0b0000;
    static constexpr uint32_t kPpreDiv1 = 0b000;
    static constexpr uint32_t kPllSrcHsiDiv2 = 0b00;
    static constexpr uint32_t kPllSrcHsePrediv = 0b10;
    static constexpr uint32_t pllmul(uint32_t factor) { return factor - 2u; }  // x2 -> 0000
};

// RM0091 §6.4.6 RCC_AHBENR, reset 0x0000_0014.
struct Ahbenr {
    static constexpr reg::Bits<Ahbenr> DMAEN = reg::bit<Ahbenr>(0);
    static constexpr reg::Bits<Ahbenr> DMA2EN = reg::bit<Ahbenr>(1);
    static constexpr reg::Bits<Ahbenr> SRAMEN = reg::bit<Ahbenr>(2);
    static constexpr reg::Bits<Ahbenr> FLITFEN = reg::bit<Ahbenr>(4);
    static constexpr reg::Bits<Ahbenr> CRCEN = reg::bit<Ahbenr>(6);
    static constexpr reg::Bits<Ahbenr> IOPAEN = reg::bit<Ahbenr>(17);
    static constexpr reg::Bits<Ahbenr> IOPBEN = reg::bit<Ahbenr>(18);
    static constexpr reg::Bits<Ahbenr> IOPCEN = reg::bit<Ahbenr>(19);
    static constexpr reg::Bits<Ahbenr> IOPDEN = reg::bit<Ahbenr>(20);
    static constexpr reg::Bits<Ahbenr> IOPEEN = reg::bit<Ahbenr>(21);
    static constexpr reg::Bits<Ahbenr> IOPFEN = reg::bit<Ahbenr>(22);
    static constexpr reg::Bits<Ahbenr> TSCEN = reg::bit<Ahbenr>(24);
    // IOPAEN .. IOPFEN, one bit per port from bit 17: those of `ports` (bit n: port n, A = 0).
    static constexpr unsigned kIopenFirstBit = 17;
    static constexpr reg::Bits<Ahbenr> iopen_ports(uint32_t ports) {
        return reg::Bits<Ahbenr>((ports & 0x3Fu) << kIopenFirstBit);
    }
};

// RM0091 §6.4.7 RCC_APB2ENR, reset 0x0000_0000.
struct Apb2enr {
    static constexpr reg::Bits<Apb2enr> SYSCFGCOMPEN = reg::bit<Apb2enr>(0);
    static constexpr reg::Bits<Apb2enr> USART6EN = reg::bit<Apb2enr>(5);
    static constexpr reg::Bits<Apb2enr> ADCEN = reg::bit<Apb2enr>(9);
    static constexpr reg::Bits<Apb2enr> TIM1EN = reg::bit<Apb2enr>(11);
    static constexpr reg::Bits<Apb2enr> SPI1EN = reg::bit<Apb2enr>(12);
    static constexpr reg::Bits<Apb2enr> USART1EN = reg::bit<Apb2enr>(14);
    static constexpr reg::Bits<Apb2enr> TIM15EN = reg::bit<Apb2enr>(16);
    static constexpr reg::Bits<Apb2enr> TIM16EN = reg::bit<Apb2enr>(17);
    static constexpr reg::Bits<Apb2enr> TIM17EN = reg::bit<Apb2enr>(18);
    static constexpr reg::Bits<Apb2enr> DBGMCUEN = reg::bit<Apb2enr>(22);
};

// RM0091 §6.4.8 RCC_APB1ENR, reset 0x0000_0000.
struct Apb1enr {
    static constexpr reg::Bits<Apb1enr> TIM2EN = reg::bit<Apb1enr>(0);
    static constexpr reg::Bits<Apb1enr> TIM3EN = reg::bit<Apb1enr>(1);
    static constexpr reg::Bits<Apb1enr> TIM6EN = reg::bit<Apb1enr>(4);
    static constexpr reg::Bits<Apb1enr> TIM7EN = reg::bit<Apb1enr>(5);
    static constexpr reg::Bits<Apb1enr> TIM14EN = reg::bit<Apb1enr>(8);
    static constexpr reg::Bits<Apb1enr> WWDGEN = reg::bit<Apb1enr>(11);
    static constexpr reg::Bits<Apb1enr> SPI2EN = reg::bit<Apb1enr>(14);
    static constexpr reg::Bits<Apb1enr> USART2EN = reg::bit<Apb1enr>(17);
    static constexpr reg::Bits<Apb1enr> USART3EN = reg::bit<Apb1enr>(18);
    static constexpr reg::Bits<Apb1enr> USART4EN = reg::bit<Apb1enr>(19);
    static constexpr reg::Bits<Apb1enr> I2C1EN = reg::bit<Apb1enr>(21);
    static constexpr reg::Bits<Apb1enr> I2C2EN = reg::bit<Apb1enr>(22);
    static constexpr reg::Bits<Apb1enr> USBEN = reg::bit<Apb1enr>(23);
    static constexpr reg::Bits<Apb1enr> CANEN = reg::bit<Apb1enr>(25);
    static constexpr reg::Bits<Apb1enr> CRSEN = reg::bit<Apb1enr>(27);
    static constexpr reg::Bits<Apb1enr> PWREN = reg::bit<Apb1enr>(28);
    static constexpr reg::Bits<Apb1enr> DACEN = reg::bit<Apb1enr>(29);
    static constexpr reg::Bits<Apb1enr> CECEN = reg::bit<Apb1enr>(30);
};

// RM0091 §6.4.13 RCC_CFGR3, reset 0x0000_0000. Only named here: the firmware keeps
// the reset defaults (USART1SW = 00 PCLK, USART2SW = 00 PCLK, I2C1SW = 0 HSI). I2C2 has no
// switch: its kernel clock is PCLK (RM0091 §6.2, the clock tree).
struct Cfgr3 {
    using USART1SW = reg::Field<Cfgr3, 0, 2>;
    static constexpr reg::Bits<Cfgr3> I2C1SW = reg::bit<Cfgr3>(4);
    using USART2SW = reg::Field<Cfgr3, 16, 2>;
};

// RM0091 §6.4.10 RCC_CSR, reset 0x0C00_0000 (power-on: PORRSTF | PINRSTF).
struct Csr {
    static constexpr reg::Bits<Csr> RMVF = reg::bit<Csr>(24);  // write 1: clear the reset flags
    using RESET_FLAGS = reg::Field<Csr, 24, 8>;  // OBL PIN POR SFT IWDG WWDG LPWR (bits 25..31)
};

// RM0091 §6.4.12 RCC_CFGR2: PREDIV divides the PLL input (HSE, HSI or HSI48; not HSI/2).
struct Cfgr2 {
    using PREDIV = reg::Field<Cfgr2, 0, 4>;  // 0000 = /1, 0001 = /2, ... 1111 = /16
};

struct Registers {
    reg::Reg<Cr> cr;            // 0x00
    reg::Reg<Cfgr> cfgr;        // 0x04
    reg::Reg<Cir> cir;          // 0x08
    reg::Unused apb2rstr;       // 0x0C
    reg::Unused apb1rstr;       // 0x10
    reg::Reg<Ahbenr> ahbenr;    // 0x14
    reg::Reg<Apb2enr> apb2enr;  // 0x18
    reg::Reg<Apb1enr> apb1enr;  // 0x1C
    reg::Unused bdcr;           // 0x20
    reg::Reg<Csr> csr;          // 0x24
    reg::Unused ahbrstr;        // 0x28
    reg::Reg<Cfgr2> cfgr2;      // 0x2C
    reg::Reg<Cfgr3> cfgr3;      // 0x30
    reg::Unused cr2;            // 0x34
};
static_assert(offsetof(Registers, ahbenr) == 0x14, "RM0091 §6.4.15 register map");
static_assert(offsetof(Registers, apb1enr) == 0x1C, "RM0091 §6.4.15 register map");
static_assert(offsetof(Registers, cfgr3) == 0x30, "RM0091 §6.4.15 register map");
static_assert(offsetof(Registers, cr2) == 0x34, "RM0091 §6.4.15 register map");

inline Registers &regs() { return *reinterpret_cast<Registers *>(kBase); }

}  // namespace rcc
