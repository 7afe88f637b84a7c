// SPDX-License-Identifier: MIT
// SPI register map (SPI1/SPI2 share one layout; the I2S registers are not used): RM0091 §28.9.
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace spi {

constexpr uintptr_t kSpi1Base = 0x40013000;  // RM0091 §2.2.2, Table 1 (APB)
constexpr uintptr_t kSpi2Base = 0x40003800;

// RM0091 §28.9.1 SPIx_CR1, reset 0. Written while SPE = 0, except SPE itself.
struct Cr1 {
    static constexpr reg::Bits<Cr1> CPHA = reg::bit<Cr1>(0);  // 1: data captured on the second clock edge
    static constexpr reg::Bits<Cr1> CPOL = reg::bit<Cr1>(1);  // 1: SCK idles high
    static constexpr reg::Bits<Cr1> MSTR = reg::bit<Cr1>(2);
    using BR = reg::Field<Cr1, 3, 3>;  // f_SCK = f_PCLK / 2^(BR + 1)
    static constexpr reg::Bits<Cr1> SPE = reg::bit<Cr1>(6);
    static constexpr reg::Bits<Cr1> LSBFIRST = reg::bit<Cr1>(7);  // 0: MSB first
    static constexpr reg::Bits<Cr1> SSI = reg::bit<Cr1>(8);       // the internal NSS level while SSM = 1
    static constexpr reg::Bits<Cr1> SSM = reg::bit<Cr1>(9);       // software slave management
    static constexpr reg::Bits<Cr1> RXONLY = reg::bit<Cr1>(10);
    static constexpr reg::Bits<Cr1> CRCL = reg::bit<Cr1>(11);
    static constexpr reg::Bits<Cr1> CRCNEXT = reg::bit<Cr1>(12);
    static constexpr reg::Bits<Cr1> CRCEN = reg::bit<Cr1>(13);
    static constexpr reg::Bits<Cr1> BIDIOE = reg::bit<Cr1>(14);
    static constexpr reg::Bits<Cr1> BIDIMODE = reg::bit<Cr1>(15);
    static constexpr uint32_t kBrMax = 7;  // /256
};
// RM0091 §28.9.2 SPIx_CR2, reset 0x0700 (DS = 8 bits).
struct Cr2 {
    static constexpr reg::Bits<Cr2> RXDMAEN = reg::bit<Cr2>(0);
    static constexpr reg::Bits<Cr2> TXDMAEN = reg::bit<Cr2>(1);
    static constexpr reg::Bits<Cr2> SSOE = reg::bit<Cr2>(2);
    static constexpr reg::Bits<Cr2> NSSP = reg::bit<Cr2>(3);
    static constexpr reg::Bits<Cr2> FRF = reg::bit<Cr2>(4);
    static constexpr reg::Bits<Cr2> ERRIE = reg::bit<Cr2>(5);
    static constexpr reg::Bits<Cr2> RXNEIE = reg::bit<Cr2>(6);
    static constexpr reg::Bits<Cr2> TXEIE = reg::bit<Cr2>(7);
    using DS = reg::Field<Cr2, 8, 4>;  // data size: DS + 1 bits, 0011 (4) ... 1111 (16)
    static constexpr reg::Bits<Cr2> FRXTH = reg::bit<Cr2>(12);  // 1: RXNE at 8 bits in the RXFIFO
    static constexpr reg::Bits<Cr2> LDMA_RX = reg::bit<Cr2>(13);
    static constexpr reg::Bits<Cr2> LDMA_TX = reg::bit<Cr2>(14);
    static constexpr uint32_t kDs8Bit = 0b0111;
};
// RM0091 §28.9.3 SPIx_SR, reset 0x0002 (TXE).
struct Sr {
    static constexpr reg::Bits<Sr> RXNE = reg::bit<Sr>(0);
    static constexpr reg::Bits<Sr> TXE = reg::bit<Sr>(1);
    static constexpr reg::Bits<Sr> CRCERR = reg::bit<Sr>(4);
    static constexpr reg::Bits<Sr> MODF = reg::bit<Sr>(5);
    static constexpr reg::Bits<Sr> OVR = reg::bit<Sr>(6);
    static constexpr reg::Bits<Sr> BSY = reg::bit<Sr>(7);
    static constexpr reg::Bits<Sr> FRE = reg::bit<Sr>(8);
    using FRLVL = reg::Field<Sr, 9, 2>;
    using FTLVL = reg::Field<Sr, 11, 2>;
};
// RM0091 §28.9.4 SPIx_DR: 8-bit frames are read and written a byte at a time.
struct Dr {};

struct Registers {
    reg::Reg<Cr1> cr1;    // 0x00
    reg::Reg<Cr2> cr2;    // 0x04
    reg::Reg<Sr> sr;      // 0x08
    reg::ByteReg<Dr> dr;  // 0x0C
    reg::Unused crcpr;    // 0x10
    reg::Unused rxcrcr;   // 0x14
    reg::Unused txcrcr;   // 0x18
    reg::Unused i2scfgr;  // 0x1C
    reg::Unused i2spr;    // 0x20
};
static_assert(offsetof(Registers, dr) == 0x0C, "RM0091 §28.9.10 register map");
static_assert(offsetof(Registers, i2spr) == 0x20, "RM0091 §28.9.10 register map");

// SPIn, n = 1 or 2.
inline Registers &regs(unsigned n) { return *reinterpret_cast<Registers *>(n == 1 ? kSpi1Base : kSpi2Base); }

}  // namespace spi
