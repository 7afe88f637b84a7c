// SPDX-License-Identifier: MIT
// The independent watchdog: started once the control loop runs, refreshed every
// period; a period that never finishes resets the MCU (RM0091 §25).
#pragma once
#include <stdint.h>

namespace watchdog {

// LSI / 8 with reload 499: 100 ms at the nominal 40 kHz LSI, 80 ms at its 50 kHz
// maximum (STM32F072 datasheet table 40), i.e. at least 16 missed 5 ms periods.
constexpr uint32_t kPrescalerCode = 1;  // LSI / 8
constexpr uint32_t kReload = 499;

// Starts the watchdog; false if the prescaler/reload update did not complete.
bool start();
void refresh();

}  // namespace watchdog
