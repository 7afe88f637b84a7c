// SPDX-License-Identifier: MIT
// USART1 link transport: RM0091 §27.5 (USART functional description), §27.8 (registers).
#include "uart_link.hpp"

#include "cortex_m.hpp"
#include "regs/usart.hpp"
#include "spsc_ring.hpp"

namespace uart_link {
namespace {

using usart::Cr1;
using usart::Icr;
using usart::Isr;

SpscRing<kTxRingBytes> g_tx;  // main loop produces, ISR consumes
SpscRing<kRxRingBytes> g_rx;  // ISR produces, main loop consumes
volatile uint32_t g_tx_dropped = 0;
volatile uint32_t g_rx_errors = 0;

constexpr reg::Bits<Isr> kRxErrorFlags = Isr::PE | Isr::FE | Isr::NF | Isr::ORE;
constexpr reg::Bits<Icr> kRxErrorClears = Icr::PECF | Icr::FECF | Icr::NCF | Icr::ORECF;

}  // namespace

void init(uint32_t pclk_hz, uint32_t baud) {
    auto &u = usart::usart1();
    // BRR and the frame format are written while UE = 0 (RM0091 §27.5.2); 8N1 and
    // oversampling 16 are the CR1/CR2 reset values.
    u.cr1.write(reg::Bits<Cr1>());
    u.brr.write(usart::Brr::BRR::of(brr_for(pclk_hz, baud)));
    u.cr1.write(Cr1::TE | Cr1::RE | Cr1::RXNEIE);
    u.cr1.write(Cr1::TE | Cr1::RE | Cr1::RXNEIE | Cr1::UE);
}

bool send_frame(const uint8_t *bytes, unsigned n) {
    if (g_tx.free_space() < n) {
        g_tx_dropped = g_tx_dropped + 1u;
        return false;
    }
    for (unsigned i = 0; i < n; ++i) g_tx.push(bytes[i]);
    // CR1 is also changed by the ISR (TXEIE off when the ring drains).
    cortex::CriticalSection lock;
    usart::usart1().cr1.set(Cr1::TXEIE);
    return true;
}

bool receive(uint8_t &byte) { return g_rx.pop(byte); }
bool rx_pending() { return !g_rx.empty(); }
uint32_t tx_frames_dropped() { return g_tx_dropped; }
uint32_t rx_errors() { return g_rx_errors; }

}  // namespace uart_link

extern "C" void USART1_IRQHandler() {
    using namespace uart_link;
    auto &u = usart::usart1();
    const reg::Bits<Isr> isr = u.isr.read();

    // RXNEIE also interrupts on ORE, which must be cleared or the IRQ never ends
    // (RM0091 §27.8.1, RXNEIE). A byte with a framing or parity error is dropped;
    // the link CRC catches whatever else went wrong.
    if (isr.any(kRxErrorFlags)) {
        u.icr.write(kRxErrorClears);
        g_rx_errors = g_rx_errors + 1u;
    }
    if (isr.any(Isr::RXNE)) {
        const uint8_t byte = static_cast<uint8_t>(usart::Rdr::DATA8::get(u.rdr.read()));  // clears RXNE
        if (!isr.any(Isr::FE | Isr::PE) && !g_rx.push(byte)) g_rx_errors = g_rx_errors + 1u;
    }

    if (u.cr1.read().any(Cr1::TXEIE) && isr.any(Isr::TXE)) {
        uint8_t byte;
        if (g_tx.pop(byte)) u.tdr.write(usart::Tdr::DATA8::of(byte));  // clears TXE
        else u.cr1.clear(Cr1::TXEIE);
    }
}
