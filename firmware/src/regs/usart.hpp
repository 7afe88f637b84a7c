// SPDX-License-Identifier: MIT
// USART register map (USART1..4 share one layout): RM0091 §27.8.
#pragma once
#include <stddef.h>
#include "reg.hpp"

namespace usart {

constexpr uintptr_t kUsart1Base = 0x40013800;  // RM0091 §2.2.2, Table 1 (APB)
constexpr uintptr_t kUsart2Base = 0x40004400;

// RM0091 §27.8.1 USART_CR1, reset 0.
struct Cr1 {
    static constexpr reg::Bits<Cr1> UE = reg::bit<Cr1>(0);
    static constexpr reg::Bits<Cr1> UESM = reg::bit<Cr1>(1);
    static constexpr reg::Bits<Cr1> RE = reg::bit<Cr1>(2);
    static constexpr reg::Bits<Cr1> TE = reg::bit<Cr1>(3);
    static constexpr reg::Bits<Cr1> IDLEIE = reg::bit<Cr1>(4);
    static constexpr reg::Bits<Cr1> RXNEIE = reg::bit<Cr1>(5);  // also fires on ORE
    static constexpr reg::Bits<Cr1> TCIE = reg::bit<Cr1>(6);
    static constexpr reg::Bits<Cr1> TXEIE = reg::bit<Cr1>(7);
    static constexpr reg::Bits<Cr1> PEIE = reg::bit<Cr1>(8);
    static constexpr reg::Bits<Cr1> PS = reg::bit<Cr1>(9);
    static constexpr reg::Bits<Cr1> PCE = reg::bit<Cr1>(10);
    static constexpr reg::Bits<Cr1> WAKE = reg::bit<Cr1>(11);
    static constexpr reg::Bits<Cr1> M0 = reg::bit<Cr1>(12);
    static constexpr reg::Bits<Cr1> MME = reg::bit<Cr1>(13);
    static constexpr reg::Bits<Cr1> CMIE = reg::bit<Cr1>(14);
    static constexpr reg::Bits<Cr1> OVER8 = reg::bit<Cr1>(15);
    using DEDT = reg::Field<Cr1, 16, 5>;
    using DEAT = reg::Field<Cr1, 21, 5>;
    static constexpr reg::Bits<Cr1> RTOIE = reg::bit<Cr1>(26);
    static constexpr reg::Bits<Cr1> EOBIE = reg::bit<Cr1>(27);
    static constexpr reg::Bits<Cr1> M1 = reg::bit<Cr1>(28);
};
// RM0091 §27.8.4 USART_BRR, reset 0. Oversampling by 16: BRR = f_CK / baud.
struct Brr {
    using BRR = reg::Field<Brr, 0, 16>;
};
// RM0091 §27.8.8 USART_ISR, reset 0x0000_00C0 (TXE, TC).
struct Isr {
    static constexpr reg::Bits<Isr> PE = reg::bit<Isr>(0);
    static constexpr reg::Bits<Isr> FE = reg::bit<Isr>(1);
    static constexpr reg::Bits<Isr> NF = reg::bit<Isr>(2);
    static constexpr reg::Bits<Isr> ORE = reg::bit<Isr>(3);
    static constexpr reg::Bits<Isr> IDLE = reg::bit<Isr>(4);
    static constexpr reg::Bits<Isr> RXNE = reg::bit<Isr>(5);
    static constexpr reg::Bits<Isr> TC = reg::bit<Isr>(6);
    static constexpr reg::Bits<Isr> TXE = reg::bit<Isr>(7);
    static constexpr reg::Bits<Isr> LBDF = reg::bit<Isr>(8);
    static constexpr reg::Bits<Isr> CTSIF = reg::bit<Isr>(9);
    static constexpr reg::Bits<Isr> CTS = reg::bit<Isr>(10);
    static constexpr reg::Bits<Isr> RTOF = reg::bit<Isr>(11);
    static constexpr reg::Bits<Isr> EOBF = reg::bit<Isr>(12);
    static constexpr reg::Bits<Isr> ABRE = reg::bit<Isr>(14);
    static constexpr reg::Bits<Isr> ABRF = reg::bit<Isr>(15);
    static constexpr reg::Bits<Isr> BUSY = reg::bit<Isr>(16);
    static constexpr reg::Bits<Isr> CMF = reg::bit<Isr>(17);
    static constexpr reg::Bits<Isr> SBKF = reg::bit<Isr>(18);
    static constexpr reg::Bits<Isr> RWU = reg::bit<Isr>(19);
    static constexpr reg::Bits<Isr> WUF = reg::bit<Isr>(20);
    static constexpr reg::Bits<Isr> TEACK = reg::bit<Isr>(21);
    static constexpr reg::Bits<Isr> REACK = reg::bit<Isr>(22);
};
// RM0091 §27.8.9 USART_ICR (write 1 to clear the matching ISR flag).
struct Icr {
    static constexpr reg::Bits<Icr> PECF = reg::bit<Icr>(0);
    static constexpr reg::Bits<Icr> FECF = reg::bit<Icr>(1);
    static constexpr reg::Bits<Icr> NCF = reg::bit<Icr>(2);
    static constexpr reg::Bits<Icr> ORECF = reg::bit<Icr>(3);
    static constexpr reg::Bits<Icr> IDLECF = reg::bit<Icr>(4);
    static constexpr reg::Bits<Icr> TCCF = reg::bit<Icr>(6);
    static constexpr reg::Bits<Icr> LBDCF = reg::bit<Icr>(8);
    static constexpr reg::Bits<Icr> CTSCF = reg::bit<Icr>(9);
    static constexpr reg::Bits<Icr> RTOCF = reg::bit<Icr>(11);
    static constexpr reg::Bits<Icr> EOBCF = reg::bit<Icr>(12);
    static constexpr reg::Bits<Icr> CMCF = reg::bit<Icr>(17);
    static constexpr reg::Bits<Icr> WUCF = reg::bit<Icr>(20);
};
// RM0091 §27.8.10 USART_RDR and §27.8.11 USART_TDR (8-bit frames: bits 7:0).
struct Rdr {
    using RDR = reg::Field<Rdr, 0, 9>;
    using DATA8 = reg::Field<Rdr, 0, 8>;
};
struct Tdr {
    using TDR = reg::Field<Tdr, 0, 9>;
    using DATA8 = reg::Field<Tdr, 0, 8>;
};

// RM0091 §27.8.2 USART_CR2, reset 0 (written only while UE = 0).
struct Cr2 {
    using STOP = reg::Field<Cr2, 12, 2>;  // 00: 1 stop bit, 10: 2 stop bits
    static constexpr uint32_t kStop2 = 2;
    static constexpr reg::Bits<Cr2> RXINV = reg::bit<Cr2>(16);  // RX pin active level inverted (idle low)
};

// RM0091 §27.8.3 USART_CR3, reset 0.
struct Cr3 {
    static constexpr reg::Bits<Cr3> DMAR = reg::bit<Cr3>(6);
    static constexpr reg::Bits<Cr3> DMAT = reg::bit<Cr3>(7);
};

struct Registers {
    reg::Reg<Cr1> cr1;  // 0x00
    reg::Reg<Cr2> cr2;  // 0x04
    reg::Reg<Cr3> cr3;  // 0x08
    reg::Reg<Brr> brr;  // 0x0C
    reg::Unused gtpr;   // 0x10
    reg::Unused rtor;   // 0x14
    reg::Unused rqr;    // 0x18
    reg::Reg<Isr> isr;  // 0x1C
    reg::Reg<Icr> icr;  // 0x20
    reg::Reg<Rdr> rdr;  // 0x24
    reg::Reg<Tdr> tdr;  // 0x28
};
static_assert(offsetof(Registers, brr) == 0x0C, "RM0091 §27.8.12 register map");
static_assert(offsetof(Registers, isr) == 0x1C, "RM0091 §27.8.12 register map");
static_assert(offsetof(Registers, tdr) == 0x28, "RM0091 §27.8.12 register map");

// USARTn, n = 1 or 2.
inline Registers &regs(unsigned n) { return *reinterpret_cast<Registers *>(n == 1 ? kUsart1Base : kUsart2Base); }

}  // namespace usart
