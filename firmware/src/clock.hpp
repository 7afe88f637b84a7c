// SPDX-License-Identifier: MIT
// System clock (PLL = 48 MHz from the HSE crystal, or HSI/2 without it) and peripheral
// clock enables: RM0091 §6.2, §6.4.
#pragma once
#include <stdint.h>

namespace clock {

enum class ClockError : uint8_t {
    None = 0,
    HsiNotReady,      // HSIRDY never set
    SwitchToHsi,      // could not return SYSCLK to HSI before touching the PLL
    PllNotStopped,    // PLLRDY stayed set after PLLON was cleared
    FlashLatency,     // FLASH_ACR.LATENCY did not read back as 1 wait state
    PllNotLocked,     // PLLRDY never set
    SwitchToPll,      // SWS never reported the PLL
};

struct ClockResult {
    ClockError error;
    uint32_t sysclk_hz;   // the clock actually in effect (HSI 8 MHz after a failure)
    bool hse_failed = false;  // the crystal did not start: the PLL runs from HSI/2
};

// Sets SYSCLK = HCLK = PCLK = 48 MHz from the board's crystal (HSE / PREDIV x 12, PREDIV
// for a 4 MHz PLL input), or from HSI / 2 x 12 on a board without one (board file: HSE
// 0 Hz) or if the crystal does not start within its bounded wait (then hse_failed). On any
// other failure SYSCLK is left on (or returned to) HSI at 8 MHz and the error says which step.
ClockResult configure_sysclk_48mhz();

// DMA1, the GPIO ports with pins in use, the ESC timer, the sensor I2C bus, the gyro's SPI
// bus (if it is on SPI), the link USART, SYSCFG/COMP.
void enable_peripheral_clocks();

// The clock security system's NMI (RM0091 §6.2.7; CSSON is set once SYSCLK runs from the
// crystal): the hardware has put SYSCLK on HSI (8 MHz) and stopped the PLL. This clears
// CSSF, restarts the PLL from HSI / 2 at the same 48 MHz, so the loop, the timers and the
// baud rates keep their timing, and returns true. false: the NMI had another cause.
bool handle_css_nmi();
// The crystal stopped while running (the loop reports FaultHse from then on).
bool crystal_lost();

}  // namespace clock
