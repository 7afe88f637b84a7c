// SPDX-License-Identifier: MIT
// The RC receiver the attitude reference comes from (board file rc_input: SBUS on a USART's
// RX): 100000 baud, 8 data bits, even parity, 2 stop bits, the line inverted (RM0091 §27.5:
// M0 + PCE make a 9-bit word whose MSB is the parity bit, CR2 STOP = 10, RXINV). A frame is
// 25 bytes: 0x0F, 16 channels of 11 bits packed LSB first, a flags byte (bit 2 frame lost,
// bit 3 failsafe), 0x00; the idle line between frames (IDLE) resynchronises the decoder.
// A frame with a byte in error (parity, framing, noise, overrun) or a wrong end byte is
// dropped and the last reference kept; a frame with the failsafe flag gives the channel's
// centre (1500 us), as a receiver's stick-centre failsafe would.
#pragma once
#include <stdint.h>

namespace rc_input {

constexpr uint32_t kSbusBaud = 100000;
constexpr unsigned kFrameBytes = 25;
constexpr uint8_t kHeader = 0x0F, kFooter = 0x00;
constexpr uint8_t kFlagFailsafe = 0x08;

// Programs the USART (UE = 0 first, UE last) and enables RXNEIE and IDLEIE. The caller
// configures the pin and enables the IRQ in the NVIC.
void init(uint32_t pclk_hz);

// The reference from the newest good frame since the last call; false if none came.
bool take_reference(float &rad);

// The 11-bit value of channel `channel` (1..16) in a frame's 22 channel bytes.
uint16_t channel_value(const uint8_t *channel_bytes, unsigned channel);
// The angle of an 11-bit value (us = 880 + 0.625 v) on [lo at 1000 us, hi at 2000 us].
float angle_of(uint16_t value, float lo_rad, float hi_rad);

uint32_t frames();   // good frames since boot
uint32_t dropped();  // frames dropped (a byte in error, a wrong end byte)

}  // namespace rc_input

// The receiver's USART interrupt (board::irq::kRcInput).
extern "C" void RcInput_IRQHandler();
