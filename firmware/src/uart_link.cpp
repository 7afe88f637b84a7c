// SPDX-License-Identifier: MIT
// Link transport: RM0091 §27.5 (USART functional description), §27.8 (registers).
#include "uart_link.hpp"

#include "board.hpp"
#include "cortex_m.hpp"
#include "regs/dma.hpp"
#include "regs/usart.hpp"
#include "spsc_ring.hpp"

namespace uart_link {
namespace {

using usart::Cr1;
using usart::Icr;
using usart::Isr;

usart::Registers &link_usart() { return usart::regs(board::kLinkUsart); }

SpscRing<kTxRingBytes> g_tx;  // main loop produces, the DMA-complete ISR consumes
SpscRing<kRxRingBytes> g_rx;  // ISR produces, main loop consumes
volatile uint32_t g_tx_dropped = 0;
volatile uint32_t g_rx_errors = 0;

// TX by DMA1, the USART's TX request (USART1_TX: channel 2, USART2_TX: channel 4, without
// remap; board.hpp): the CPU copies a chunk of the ring into this buffer and sleeps until it is sent.
constexpr unsigned kTxDmaChannel = board::dma_channel::kLinkTx;
constexpr unsigned kTxChunkBytes = 64;
uint8_t g_tx_chunk[kTxChunkBytes];
volatile bool g_tx_busy = false;

// Starts the next chunk if the channel is idle. Called with interrupts masked.
void start_tx_dma() {
    if (g_tx_busy) return;
    unsigned n = 0;
    uint8_t byte;
    while (n < kTxChunkBytes && g_tx.pop(byte)) g_tx_chunk[n++] = byte;
    if (n == 0) return;
    auto &ch = dma::dma1().ch[kTxDmaChannel - 1];
    ch.ccr.write(reg::Bits<dma::Ccr>());  // EN = 0 before reprogramming (RM0091 §10.6.3)
    ch.cpar.write(reg::Bits<dma::Cpar>(static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&link_usart().tdr))));
    ch.cmar.write(reg::Bits<dma::Cmar>(static_cast<uint32_t>(reinterpret_cast<uintptr_t>(g_tx_chunk))));
    ch.cndtr.write(dma::Cndtr::NDT::of(n));
    g_tx_busy = true;
    ch.ccr.write(dma::Ccr::DIR | dma::Ccr::MINC | dma::Ccr::TCIE | dma::Ccr::TEIE | dma::Ccr::EN);
}

constexpr reg::Bits<Isr> kRxErrorFlags = Isr::PE | Isr::FE | Isr::NF | Isr::ORE;
constexpr reg::Bits<Icr> kRxErrorClears = Icr::PECF | Icr::FECF | Icr::NCF | Icr::ORECF;

}  // namespace

void init(uint32_t pclk_hz, uint32_t baud) {
    auto &u = link_usart();
    // BRR and the frame format are written while UE = 0 (RM0091 §27.5.2); 8N1 and
    // oversampling 16 are the CR1/CR2 reset values.
    u.cr1.write(reg::Bits<Cr1>());
    u.brr.write(usart::Brr::BRR::of(brr_for(pclk_hz, baud)));
    u.cr1.write(Cr1::TE | Cr1::RE | Cr1::RXNEIE);
    u.cr3.write(usart::Cr3::DMAT);  // TXE requests the TX DMA channel
    u.cr1.write(Cr1::TE | Cr1::RE | Cr1::RXNEIE | Cr1::UE);
}

bool send_frame(const uint8_t *bytes, unsigned n) {
    if (g_tx.free_space() < n) {
        g_tx_dropped = g_tx_dropped + 1u;
        return false;
    }
    for (unsigned i = 0; i < n; ++i) g_tx.push(bytes[i]);
    cortex::CriticalSection lock;  // the DMA-complete ISR also starts chunks
    start_tx_dma();
    return true;
}

bool receive(uint8_t &byte) { return g_rx.pop(byte); }
bool rx_pending() { return !g_rx.empty(); }
uint32_t tx_frames_dropped() { return g_tx_dropped; }
uint32_t rx_errors() { return g_rx_errors; }

}  // namespace uart_link

extern "C" void Link_IRQHandler() {
    using namespace uart_link;
    auto &u = link_usart();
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
}

// Channels 2-3 share IRQ 10, channels 4-7 IRQ 11 (RM0091 table 37); of each group only the
// link TX channel interrupts (the sensor RX channel's transfer ends on the I2C STOPF).
extern "C" void LinkTxDma_IRQHandler() {
    using namespace uart_link;
    auto &d = dma::dma1();
    if (d.isr.read().any(dma::tcif(kTxDmaChannel) | dma::teif(kTxDmaChannel))) {
        d.ifcr.write(dma::cgif(kTxDmaChannel));
        d.ch[kTxDmaChannel - 1].ccr.write(reg::Bits<dma::Ccr>());
        g_tx_busy = false;
        start_tx_dma();
    }
}
