// SPDX-License-Identifier: MIT
// I2C master on the board's sensor bus (I2C1 or I2C2, board file), 7-bit addressing:
// RM0091 §26.4.8 (master mode). Blocking transfers poll with bounded waits (start-up); the
// per-period sensor read is interrupt and DMA driven (the bus's event/error interrupt, its
// RX DMA channel: I2C1_RX channel 3, I2C2_RX channel 5, RM0091 §10.3.7 table 30), so the
// CPU sleeps while the bytes move.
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
    // PE = 0, TIMINGR = 400 kHz from the kernel clock (I2C1: HSI 8 MHz, I2C2: PCLK), PE = 1.
    void init();
    // START, address+W, reg, value, AUTOEND STOP.
    I2cError write_reg(uint8_t address7, uint8_t reg, uint8_t value);
    // START, address+W, sub_address, (TC) repeated START, address+R, n bytes, AUTOEND STOP.
    // The caller owns device conventions such as the auto-increment bit.
    I2cError read(uint8_t address7, uint8_t sub_address, uint8_t *out, unsigned n);

    // Starts START, address+W, sub_address, repeated START, address+R, n bytes into out
    // by DMA, AUTOEND STOP; the bus's interrupt moves it on. False if one is running.
    bool start_read(uint8_t address7, uint8_t sub_address, uint8_t *out, unsigned n);
    // True once the transfer started by start_read has ended; `result` tells how.
    bool read_done(I2cError &result) const;
    // Gives up on a transfer that overran its time: DMA off, software reset.
    void abort();
    // The bus's interrupt (event and error).
    void on_irq();

    uint32_t error_count() const { return errors_; }

private:
    I2cError fail(I2cError error);
    void finish(I2cError result);
    uint32_t errors_ = 0;

    enum class Phase : uint8_t { Idle, SubAddress, Receive, Done };
    volatile Phase phase_ = Phase::Idle;
    volatile I2cError result_ = I2cError::None;
    uint8_t address7_ = 0, sub_address_ = 0;
    uint8_t *out_ = nullptr;
    unsigned n_ = 0;
};

// The sensor bus's interrupt (board::irq::kSensorI2c: I2C1 or I2C2).
extern "C" void SensorI2c_IRQHandler();
