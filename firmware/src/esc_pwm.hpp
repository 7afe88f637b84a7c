// SPDX-License-Identifier: MIT
// ESC PWM (400 Hz, 1 us resolution) on the board's ESC timer (TIM1, TIM2 or TIM3, board
// file) and the 5 ms control-period clock derived from its update interrupt: RM0091
// §18.3.9 and §17.3.10 (PWM mode), §18.4 and §17.4 (registers).
#pragma once
#include <stdint.h>

#include "control_period.hpp"

namespace esc_pwm {

constexpr unsigned kChannels = 4;
constexpr uint32_t kTickHz = 1'000'000;        // 1 count = 1 us
constexpr uint32_t kPwmHz = 400;               // ESC frame 2.5 ms
constexpr unsigned kUpdatesPerPeriod = control_period::kPeriodUs * kPwmHz / kTickHz;  // 2 frames a 5 ms period
static_assert(kUpdatesPerPeriod * kTickHz == control_period::kPeriodUs * kPwmHz, "the period is whole PWM frames");
// Hard limits of any pulse written; the ESC range in use is a parameter within them.
constexpr uint16_t kPulseMin_us = 900;
constexpr uint16_t kPulseMax_us = 2100;

// Configures CH1..CH4 at the safe pulse and starts the timer with the update interrupt
// enabled. The caller enables the IRQ in the NVIC.
void init(uint16_t safe_pulse_us);

// Writes each ESC's CCR (ESC1 first, on the channel the board file gives it; preloaded:
// they take effect at the next update event). Values are clamped to [kPulseMin_us, kPulseMax_us].
void write_pulses(const uint16_t pulse_us[kChannels]);

// Control-period hand-over between the timer's update ISR and the main loop.
void start_periods();       // from now on every 2nd update signals a period
bool period_due();          // a period has been signalled and not yet taken
void begin_period();        // main loop takes the signalled period
void end_period();          // its work is done
uint16_t overrun_count();   // periods signalled while the previous one was due or running (saturating)
uint32_t period_elapsed_us();  // since the update that signalled the current period
uint32_t update_count();       // timer updates (PWM frames of 2.5 ms) since init

}  // namespace esc_pwm

// The ESC timer's update interrupt (board::irq::kEscTimer: TIM1_BRK_UP_TRG_COM, TIM2 or TIM3).
extern "C" void EscTimer_IRQHandler();
