// SPDX-License-Identifier: MIT
// I2C1 master, polling with bounded waits, 7-bit addressing: RM0091 §26.4.8 (master mode).
#pragma once
#include <stdint.h>

enum class I2cError : uint8_t {
    None = 0,
    Nack,             // address or data byte not acknowledged (NACKF)
    BusError,         // misplaced START/STOP (BERR)
    ArbitrationLost,  // ARLO
    Timeout,          // an expected flag did not come within the wait bound
    BusBusy,          // BUSY still set before a new transfer
    BadLength,        // 0 or more than 255 bytes requested
};

class I2cMaster {
public:
    // PE = 0, TIMINGR = 400 kHz from the 8 MHz HSI kernel clock, PE = 1.
    void init();
    // START, address+W, reg, value, AUTOEND STOP.
    I2cError write_reg(uint8_t address7, uint8_t reg, uint8_t value);
    // START, address+W, sub_address, (TC) repeated START, address+R, n bytes, AUTOEND STOP.
    // The caller owns device conventions such as the auto-increment bit.
    I2cError read(uint8_t address7, uint8_t sub_address, uint8_t *out, unsigned n);

    uint32_t error_count() const { return errors_; }

private:
    I2cError fail(I2cError error);
    uint32_t errors_ = 0;
};
