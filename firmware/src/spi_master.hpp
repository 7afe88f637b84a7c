// SPDX-License-Identifier: MIT
// SPI master for the gyro on boards that put it on SPI (board file: SPI1 or SPI2 and a chip
// select): mode 3, MSB first, 8-bit frames, polled with bounded waits (RM0091 §28.5).
// One transaction is a command byte and its data bytes with the chip select held low.
#pragma once
#include <stdint.h>

enum class SpiError : uint8_t {
    None = 0,
    Timeout,  // TXE, RXNE or the end of BSY did not come within the wait bound
};

namespace spi_master {

// SPE = 0, master at f_PCLK / 8 (6 MHz), mode 3, 8-bit frames with RXNE per byte, NSS by
// software, SPE = 1. The chip select pin is set up (high) with the board's pins.
void init();
// CS low, `command`, then n bytes clocked in (a 0 byte out for each), CS high.
SpiError read(uint8_t command, uint8_t *out, unsigned n);
// CS low, `command`, `value`, CS high.
SpiError write(uint8_t command, uint8_t value);

}  // namespace spi_master
