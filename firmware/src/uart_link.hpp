// SPDX-License-Identifier: MIT
// Byte transport for the link on the board's USART (USART1 or USART2, board file): RX by
// interrupt into a ring, TX from a ring by DMA, 8N1, oversampling 16 (RM0091 §27.5).
// Framing lives in link/link_protocol.hpp.
#pragma once
#include <stdint.h>

namespace uart_link {

constexpr unsigned kTxRingBytes = 256;
constexpr unsigned kRxRingBytes = 128;

// BRR from the actual USART kernel clock (PCLK, the RCC_CFGR3.USART1SW/USART2SW reset default).
constexpr uint32_t brr_for(uint32_t pclk_hz, uint32_t baud) { return (pclk_hz + baud / 2u) / baud; }

// Programs BRR, enables TE, RE, RXNEIE, then UE. The caller enables the IRQ in the NVIC.
void init(uint32_t pclk_hz, uint32_t baud);

// Queues a whole frame, or nothing: false (and counted) if the ring lacks room.
bool send_frame(const uint8_t *bytes, unsigned n);

// Takes one received byte; false when none is waiting.
bool receive(uint8_t &byte);
bool rx_pending();

// Counters since boot.
uint32_t tx_frames_dropped();
uint32_t rx_errors();  // overrun, framing or noise errors and RX ring overflows

}  // namespace uart_link

// The link USART's interrupt (board::irq::kLink: USART1 or USART2) and its TX DMA channel's
// (board::irq::kLinkTxDma: DMA1_Channel2_3 or DMA1_Channel4_5_6_7).
extern "C" void Link_IRQHandler();
extern "C" void LinkTxDma_IRQHandler();
