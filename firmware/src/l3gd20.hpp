// SPDX-License-Identifier: MIT
// ST L3GD20 3-axis gyroscope over I2C or SPI, as the board file wires it: register map and
// driver (L3GD20 datasheet, sections "I2C serial interface", "SPI bus interface", "Register
// mapping", "Register description").
#pragma once
#include <stdint.h>
#include "board.hpp"
#include "i2c_master.hpp"
#include "regs/reg.hpp"
#include "spi_master.hpp"

namespace l3gd20 {

constexpr uint8_t kAddress7 = board::kGyroAddress7;  // I2C: SAD 110101x, x = SDO/SA0
constexpr uint8_t kAutoIncrement = 0x80;     // I2C: MSb of SUB, auto-increment the sub-address
// SPI: the first byte is RW (bit 7, 1 = read), MS (bit 6, 1 = auto-increment), then AD5..AD0.
constexpr uint8_t kSpiRead = 0x80;
constexpr uint8_t kSpiAutoIncrement = 0x40;
constexpr uint8_t kWhoAmIValue = 0xD4;

enum class Reg : uint8_t {
    WhoAmI = 0x0F,
    CtrlReg1 = 0x20,
    CtrlReg4 = 0x23,
    OutXL = 0x28,  // OUT_X_L .. OUT_Z_H = 0x28 .. 0x2D, little-endian (BLE = 0)
};

// CTRL_REG1 (0x20).
struct CtrlReg1 {
    static constexpr reg::Bits<CtrlReg1> Xen = reg::bit<CtrlReg1>(0);
    static constexpr reg::Bits<CtrlReg1> Yen = reg::bit<CtrlReg1>(1);
    static constexpr reg::Bits<CtrlReg1> Zen = reg::bit<CtrlReg1>(2);
    static constexpr reg::Bits<CtrlReg1> PD = reg::bit<CtrlReg1>(3);  // 1 = normal mode
    using BW = reg::Field<CtrlReg1, 4, 2>;
    using DR = reg::Field<CtrlReg1, 6, 2>;  // DR = 10: ODR 380 Hz; with BW = 10: cut-off 50 Hz
};
// CTRL_REG4 (0x23).
struct CtrlReg4 {
    static constexpr reg::Bits<CtrlReg4> SIM = reg::bit<CtrlReg4>(0);
    using FS = reg::Field<CtrlReg4, 4, 2>;  // 00 = 250, 01 = 500, 10/11 = 2000 dps
    static constexpr reg::Bits<CtrlReg4> BLE = reg::bit<CtrlReg4>(6);
    static constexpr reg::Bits<CtrlReg4> BDU = reg::bit<CtrlReg4>(7);  // no update between MSB and LSB reads
};

constexpr reg::Bits<CtrlReg1> kCtrlReg1 = CtrlReg1::DR::of(0b10) | CtrlReg1::BW::of(0b10) | CtrlReg1::PD |
                                           CtrlReg1::Zen | CtrlReg1::Yen | CtrlReg1::Xen;
constexpr reg::Bits<CtrlReg4> kCtrlReg4 = CtrlReg4::BDU | CtrlReg4::FS::of(0b01);
static_assert(kCtrlReg1.raw() == 0xAF, "380 Hz, BW 10, normal mode, XYZ");
static_assert(kCtrlReg4.raw() == 0x90, "BDU, 500 dps");

// Datasheet "Mechanical characteristics", sensitivity So at FS = 500 dps.
constexpr float kMilliDpsPerDigit = 17.5f;

struct Rates {
    float x_rad_s, y_rad_s, z_rad_s;
};

enum class InitStatus : uint8_t { Ok, BusError, WrongIdentity, ConfigMismatch };

// On the I2C bus it shares with the accelerometer (`bus`), or on an SPI bus of its own
// (board::kGyroOnSpi: spi_master, and `bus` is not used).
class Gyro {
public:
    constexpr explicit Gyro(I2cMaster &bus) : bus_(bus) {}
    // Checks WHO_AM_I, writes CTRL_REG4 then CTRL_REG1 (power-up last), reads both back.
    InitStatus init();
    // One burst read of OUT_X_L..OUT_Z_H, then decode_rates. On I2C it runs by interrupt and
    // DMA: start it, and decode once the bus says it is done. On SPI it is polled (7 bytes at
    // 6 MHz, about 15 us): read_rates returns when the bytes are in.
    bool start_read_rates() { return bus_.start_read(kAddress7, kOutputBlock, raw_, sizeof raw_); }
    bool read_rates() { return spi_master::read(kSpiOutputBlock, raw_, sizeof raw_) == SpiError::None; }
    Rates decode_rates() const;
    // In flight: WHO_AM_I read the same way (I2C: start_read_identity, SPI: read_identity),
    // then whether it still reads kWhoAmIValue. Bytes altered on their way (a disturbed bus,
    // another device) show here.
    bool start_read_identity() { return bus_.start_read(kAddress7, static_cast<uint8_t>(Reg::WhoAmI), &check_, 1); }
    bool read_identity() { return spi_master::read(kSpiIdentity, &check_, 1) == SpiError::None; }
    bool identity_read_back() const { return check_ == kWhoAmIValue; }

private:
    static constexpr uint8_t kOutputBlock = static_cast<uint8_t>(Reg::OutXL) | kAutoIncrement;
    static constexpr uint8_t kSpiOutputBlock = kSpiRead | kSpiAutoIncrement | static_cast<uint8_t>(Reg::OutXL);
    static constexpr uint8_t kSpiIdentity = kSpiRead | static_cast<uint8_t>(Reg::WhoAmI);
    // One register, blocking, on the board's bus.
    bool read_register(Reg reg, uint8_t &value);
    bool write_register(Reg reg, uint8_t value);
    I2cMaster &bus_;
    uint8_t raw_[6] = {};
    uint8_t check_ = 0;
};

}  // namespace l3gd20
