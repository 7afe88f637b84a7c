// SPDX-License-Identifier: MIT
// DShot ESC output (board file esc_protocol dshot150/300/600) on the board's ESC timer
// (TIM1, TIM2 or TIM3) and its update DMA request: RM0091 §18.3.9 (PWM mode, one DShot bit a
// timer period), §18.3.17 / §17.3.19 (DMA burst: each update writes CCR1..CCR4 through
// DMAR), §10 (DMA), table 30 (TIMx_UP channels). A frame is 16 bits (11-bit value, the
// telemetry-request bit, a 4-bit CRC over the other 12); a 1 is high 75 % of the bit, a 0
// 37.5 %. Frames go out at the update of the 5 ms period clock (TIM7) after they are
// written, as a PWM compare value takes effect at its timer's update; before the first
// write, a disarmed frame (value 0) at each update.
#pragma once
#include <stdint.h>

#include "board.hpp"

namespace esc_dshot {

constexpr unsigned kChannels = 4;
constexpr unsigned kFrameBits = 16;
constexpr unsigned kGapSlots = 2;  // bits of 0 % duty after the frame: the line low
constexpr unsigned kSlots = kFrameBits + kGapSlots;
constexpr uint16_t kDisarmed = 0;
constexpr uint16_t kThrottleMin = 48;  // 1-47 are commands
constexpr uint16_t kThrottleMax = 2047;

// The timer's counts: one bit a period of the timer clock (48 MHz: 320, 160, 80 ticks).
constexpr uint32_t kBitTicks = board::kEscDshot ? board::kTimerClockHz / board::kEscDshotBitHz : 1u;
constexpr uint16_t kOneTicks = static_cast<uint16_t>(kBitTicks * 3u / 4u);   // 75 %
constexpr uint16_t kZeroTicks = static_cast<uint16_t>(kBitTicks * 3u / 8u);  // 37.5 %
static_assert(!board::kEscDshot || kBitTicks * board::kEscDshotBitHz == board::kTimerClockHz,
              "a DShot bit is a whole number of timer ticks");

// The 16-bit frame of an 11-bit value and the telemetry request.
constexpr uint16_t frame(uint16_t value, bool telemetry) {
    const uint32_t v = (static_cast<uint32_t>(value & kThrottleMax) << 1) | (telemetry ? 1u : 0u);
    return static_cast<uint16_t>((v << 4) | ((v ^ (v >> 4) ^ (v >> 8)) & 0xFu));
}
// The DShot value of an ESC pulse of the PWM range [min_us, max_us]: disarmed is 0, armed
// the throttle 48 (min_us) .. 2047 (max_us).
uint16_t value_from_pulse(uint16_t pulse_us, bool armed, float min_us, float max_us);

// Configures the ESC timer (PSC 0, ARR one bit, PWM mode 1 with preload on CH1..CH4, DMA
// burst into CCR1..CCR4 on update) and its DMA channel. Called by esc_pwm::init.
void init();
// The next frame's values (ESC1 first; each on the channel the board file gives it): sent at
// the next period-clock update.
void write(const uint16_t value[kChannels]);
// From the period clock's update interrupt: starts the DMA of the frame due, if one is.
void on_update();

}  // namespace esc_dshot
