// SPDX-License-Identifier: MIT
// I2C register map (I2C1/I2C2 share one layout): RM0091 §26.7.
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace i2c {

constexpr uintptr_t kI2c1Base = 0x40005400;  // RM0091 §2.2.2, Table 1 (APB)
constexpr uintptr_t kI2c2Base = 0x40005800;

// RM0091 §26.7.1 I2C_CR1, reset 0.
struct Cr1 {
    static constexpr reg::Bits<Cr1> PE = reg::bit<Cr1>(0);
    static constexpr reg::Bits<Cr1> TXIE = reg::bit<Cr1>(1);
    static constexpr reg::Bits<Cr1> RXIE = reg::bit<Cr1>(2);
    static constexpr reg::Bits<Cr1> ADDRIE = reg::bit<Cr1>(3);
    static constexpr reg::Bits<Cr1> NACKIE = reg::bit<Cr1>(4);
    static constexpr reg::Bits<Cr1> STOPIE = reg::bit<Cr1>(5);
    static constexpr reg::Bits<Cr1> TCIE = reg::bit<Cr1>(6);
    static constexpr reg::Bits<Cr1> ERRIE = reg::bit<Cr1>(7);
    using DNF = reg::Field<Cr1, 8, 4>;
    static constexpr reg::Bits<Cr1> ANFOFF = reg::bit<Cr1>(12);
    static constexpr reg::Bits<Cr1> TXDMAEN = reg::bit<Cr1>(14);
    static constexpr reg::Bits<Cr1> RXDMAEN = reg::bit<Cr1>(15);
    static constexpr reg::Bits<Cr1> SBC = reg::bit<Cr1>(16);
    static constexpr reg::Bits<Cr1> NOSTRETCH = reg::bit<Cr1>(17);
    static constexpr reg::Bits<Cr1> WUPEN = reg::bit<Cr1>(18);
    static constexpr reg::Bits<Cr1> GCEN = reg::bit<Cr1>(19);
    static constexpr reg::Bits<Cr1> SMBHEN = reg::bit<Cr1>(20);
    static constexpr reg::Bits<Cr1> SMBDEN = reg::bit<Cr1>(21);
    static constexpr reg::Bits<Cr1> ALERTEN = reg::bit<Cr1>(22);
    static constexpr reg::Bits<Cr1> PECEN = reg::bit<Cr1>(23);
};
// RM0091 §26.7.2 I2C_CR2, reset 0.
struct Cr2 {
    using SADD7 = reg::Field<Cr2, 1, 7>;  // 7-bit addressing: SADD[7:1] is the slave address
    static constexpr reg::Bits<Cr2> RD_WRN = reg::bit<Cr2>(10);
    static constexpr reg::Bits<Cr2> ADD10 = reg::bit<Cr2>(11);
    static constexpr reg::Bits<Cr2> HEAD10R = reg::bit<Cr2>(12);
    static constexpr reg::Bits<Cr2> START = reg::bit<Cr2>(13);
    static constexpr reg::Bits<Cr2> STOP = reg::bit<Cr2>(14);
    static constexpr reg::Bits<Cr2> NACK = reg::bit<Cr2>(15);
    using NBYTES = reg::Field<Cr2, 16, 8>;
    static constexpr reg::Bits<Cr2> RELOAD = reg::bit<Cr2>(24);
    static constexpr reg::Bits<Cr2> AUTOEND = reg::bit<Cr2>(25);
    static constexpr reg::Bits<Cr2> PECBYTE = reg::bit<Cr2>(26);
};
// RM0091 §26.7.5 I2C_TIMINGR, reset 0. Write only while PE = 0.
struct Timingr {
    using SCLL = reg::Field<Timingr, 0, 8>;
    using SCLH = reg::Field<Timingr, 8, 8>;
    using SDADEL = reg::Field<Timingr, 16, 4>;
    using SCLDEL = reg::Field<Timingr, 20, 4>;
    using PRESC = reg::Field<Timingr, 28, 4>;
};
// RM0091 §26.7.7 I2C_ISR, reset 0x0000_0001.
struct Isr {
    static constexpr reg::Bits<Isr> TXE = reg::bit<Isr>(0);
    static constexpr reg::Bits<Isr> TXIS = reg::bit<Isr>(1);
    static constexpr reg::Bits<Isr> RXNE = reg::bit<Isr>(2);
    static constexpr reg::Bits<Isr> ADDR = reg::bit<Isr>(3);
    static constexpr reg::Bits<Isr> NACKF = reg::bit<Isr>(4);
    static constexpr reg::Bits<Isr> STOPF = reg::bit<Isr>(5);
    static constexpr reg::Bits<Isr> TC = reg::bit<Isr>(6);
    static constexpr reg::Bits<Isr> TCR = reg::bit<Isr>(7);
    static constexpr reg::Bits<Isr> BERR = reg::bit<Isr>(8);
    static constexpr reg::Bits<Isr> ARLO = reg::bit<Isr>(9);
    static constexpr reg::Bits<Isr> OVR = reg::bit<Isr>(10);
    static constexpr reg::Bits<Isr> PECERR = reg::bit<Isr>(11);
    static constexpr reg::Bits<Isr> TIMEOUT = reg::bit<Isr>(12);
    static constexpr reg::Bits<Isr> ALERT = reg::bit<Isr>(13);
    static constexpr reg::Bits<Isr> BUSY = reg::bit<Isr>(15);
    static constexpr reg::Bits<Isr> DIR = reg::bit<Isr>(16);
    using ADDCODE = reg::Field<Isr, 17, 7>;
};
// RM0091 §26.7.8 I2C_ICR (write-only, write 1 to clear the matching ISR flag).
struct Icr {
    static constexpr reg::Bits<Icr> ADDRCF = reg::bit<Icr>(3);
    static constexpr reg::Bits<Icr> NACKCF = reg::bit<Icr>(4);
    static constexpr reg::Bits<Icr> STOPCF = reg::bit<Icr>(5);
    static constexpr reg::Bits<Icr> BERRCF = reg::bit<Icr>(8);
    static constexpr reg::Bits<Icr> ARLOCF = reg::bit<Icr>(9);
    static constexpr reg::Bits<Icr> OVRCF = reg::bit<Icr>(10);
    static constexpr reg::Bits<Icr> PECCF = reg::bit<Icr>(11);
    static constexpr reg::Bits<Icr> TIMOUTCF = reg::bit<Icr>(12);
    static constexpr reg::Bits<Icr> ALERTCF = reg::bit<Icr>(13);
};
// RM0091 §26.7.10 I2C_RXDR and §26.7.11 I2C_TXDR, reset 0.
struct Rxdr {
    using RXDATA = reg::Field<Rxdr, 0, 8>;
};
struct Txdr {
    using TXDATA = reg::Field<Txdr, 0, 8>;
};

struct Registers {
    reg::Reg<Cr1> cr1;          // 0x00
    reg::Reg<Cr2> cr2;          // 0x04
    reg::Unused oar1;           // 0x08
    reg::Unused oar2;           // 0x0C
    reg::Reg<Timingr> timingr;  // 0x10
    reg::Unused timeoutr;       // 0x14
    reg::Reg<Isr> isr;          // 0x18
    reg::Reg<Icr> icr;          // 0x1C
    reg::Unused pecr;           // 0x20
    reg::Reg<Rxdr> rxdr;        // 0x24
    reg::Reg<Txdr> txdr;        // 0x28
};
static_assert(offsetof(Registers, timingr) == 0x10, "RM0091 §26.7.12 register map");
static_assert(offsetof(Registers, isr) == 0x18, "RM0091 §26.7.12 register map");
static_assert(offsetof(Registers, txdr) == 0x28, "RM0091 §26.7.12 register map");

// I2Cn, n = 1 or 2.
inline Registers &regs(unsigned n) { return *reinterpret_cast<Registers *>(n == 1 ? kI2c1Base : kI2c2Base); }

}  // namespace i2c
