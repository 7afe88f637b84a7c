// SPDX-License-Identifier: MIT
// STM32F0 USART (USART1/USART2) in asynchronous mode, RM0091 section 27.
#pragma once
#include <deque>

#include "hil/periph.hpp"

namespace hil {

namespace usart {
enum Offset : uint32_t {
    CR1 = 0x00, CR2 = 0x04, CR3 = 0x08, BRR = 0x0C, GTPR = 0x10, RTOR = 0x14, RQR = 0x18,
    ISR = 0x1C, ICR = 0x20, RDR = 0x24, TDR = 0x28,
};
// USART_CR1 (27.8.1)
constexpr Field UE{0}, UESM{1}, RE{2}, TE{3}, IDLEIE{4}, RXNEIE{5}, TCIE{6}, TXEIE{7}, PEIE{8}, PS{9},
    PCE{10}, WAKE{11}, M0{12}, MME{13}, CMIE{14}, OVER8{15}, M1{28};
// USART_CR2 (27.8.2)
constexpr Field STOPBITS{12, 2};
// USART_CR3 (27.8.3)
constexpr Field EIE{0}, DMAR{6}, DMAT{7}, OVRDIS{12};
// USART_ISR (27.8.8) and USART_ICR (27.8.9)
constexpr Field PE{0}, FE{1}, NF{2}, ORE{3}, IDLE{4}, RXNE{5}, TC{6}, TXE{7}, BUSY{16}, TEACK{21}, REACK{22};
constexpr Field RXFRQ{3}, TXFRQ{4};
}  // namespace usart

class Stm32f0Usart : public TimedBlock {
public:
    Stm32f0Usart(const char *name, EventSink &sink, Scheduler &sched, IrqFn irq, std::function<uint64_t()> kernel_hz);
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    uint32_t peek(uint32_t offset, Time now) override;  // a debugger reads RDR (RXNE stays set)
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    // Baud rate from BRR and the kernel clock (RM0091 27.5.4); 0 when BRR is unset.
    double baud() const;
    // Time one frame (start, data, parity, stop bits) takes on the wire.
    Time frame_time() const;
    // The bench's transmitter finished a frame at `t` sent at `sender_baud` (RX pin).
    void receive(Time t, uint8_t byte, double sender_baud);
    // DMA requests (RM0091 27.5.15): TX while TXE with DMAT, RX while RXNE with DMAR.
    bool dma_tx_request() const { return usart::DMAT.on(cr3_) && !tdr_full_ && usart::UE.on(cr1_) && usart::TE.on(cr1_); }
    bool dma_rx_request() const { return usart::DMAR.on(cr3_) && rxne_; }
    // Called when a frame has left the TX pin (end of its stop bit).
    std::function<void(Time, uint8_t)> on_transmit;

private:
    void advance(Time now);
    void on_event(Time t) override;
    void update_irq();
    void schedule();

    uint32_t cr1_ = 0, cr2_ = 0, cr3_ = 0, brr_ = 0, gtpr_ = 0, rtor_ = 0;
    uint32_t flags_ = 0;  // PE/FE/NF/ORE/IDLE latched flags
    bool tdr_full_ = false, shifting_ = false, tc_ = true, rxne_ = false;
    uint8_t tdr_ = 0, shift_ = 0, rdr_ = 0;
    Time shift_end_ = kNever;
};

}  // namespace hil
