// SPDX-License-Identifier: MIT
// ST LSM303DLHC accelerometer (+ magnetometer identity) over I2C: register map and
// driver (LSM303DLHC datasheet, sections "I2C operation", "Register mapping", "Register description").
#pragma once
#include <stdint.h>
#include "board.hpp"
#include "i2c_master.hpp"
#include "regs/reg.hpp"

namespace lsm303dlhc {

constexpr uint8_t kAccelAddress7 = board::kAccelAddress7;  // linear acceleration, SAD 0011001
constexpr uint8_t kMagAddress7 = board::kMagAddress7;      // magnetic field, SAD 0011110
constexpr uint8_t kAutoIncrement = 0x80;  // accelerometer: MSb of SUB auto-increments

enum class AccelReg : uint8_t {
    CtrlReg1A = 0x20,
    CtrlReg4A = 0x23,
    OutXLA = 0x28,  // OUT_X_L_A .. OUT_Z_H_A = 0x28 .. 0x2D, little-endian (BLE = 0)
};
// The accelerometer has no WHO_AM_I; the magnetometer's identification registers
// stand for the package. They are read one at a time: the magnetometer does not use
// the MSb auto-increment convention.
enum class MagReg : uint8_t { IraRegM = 0x0A, IrbRegM = 0x0B, IrcRegM = 0x0C };
constexpr uint8_t kMagIdentity[3] = {0x48, 0x34, 0x33};  // 'H', '4', '3'

// CTRL_REG1_A (0x20).
struct CtrlReg1A {
    static constexpr reg::Bits<CtrlReg1A> Xen = reg::bit<CtrlReg1A>(0);
    static constexpr reg::Bits<CtrlReg1A> Yen = reg::bit<CtrlReg1A>(1);
    static constexpr reg::Bits<CtrlReg1A> Zen = reg::bit<CtrlReg1A>(2);
    static constexpr reg::Bits<CtrlReg1A> LPen = reg::bit<CtrlReg1A>(3);
    using ODR = reg::Field<CtrlReg1A, 4, 4>;  // 0111 = 400 Hz
};
// CTRL_REG4_A (0x23).
struct CtrlReg4A {
    static constexpr reg::Bits<CtrlReg4A> SIM = reg::bit<CtrlReg4A>(0);
    static constexpr reg::Bits<CtrlReg4A> HR = reg::bit<CtrlReg4A>(3);  // high resolution (12 bit)
    using FS = reg::Field<CtrlReg4A, 4, 2>;                              // 00 = +-2 g
    static constexpr reg::Bits<CtrlReg4A> BLE = reg::bit<CtrlReg4A>(6);
    static constexpr reg::Bits<CtrlReg4A> BDU = reg::bit<CtrlReg4A>(7);
};

constexpr reg::Bits<CtrlReg1A> kCtrlReg1A =
    CtrlReg1A::ODR::of(0b0111) | CtrlReg1A::Zen | CtrlReg1A::Yen | CtrlReg1A::Xen;
constexpr reg::Bits<CtrlReg4A> kCtrlReg4A = CtrlReg4A::BDU | CtrlReg4A::HR | CtrlReg4A::FS::of(0b00);
static_assert(kCtrlReg1A.raw() == 0x77, "400 Hz, normal power, XYZ");
static_assert(kCtrlReg4A.raw() == 0x88, "BDU, high resolution, +-2 g");

// 12-bit left-justified output: value = raw >> 4; datasheet "Sensor characteristics",
// LA_So = 1 mg/digit at +-2 g.
constexpr unsigned kJustifyShift = 4;
constexpr float kGPerDigit = 1.0e-3f;

struct Acceleration {
    float x_g, y_g, z_g;
};

enum class InitStatus : uint8_t { Ok, BusError, WrongIdentity, ConfigMismatch };

class Accelerometer {
public:
    constexpr explicit Accelerometer(I2cMaster &bus) : bus_(bus) {}
    // Checks the magnetometer identity, writes CTRL_REG1_A and CTRL_REG4_A, reads both back.
    InitStatus init();
    // One burst read of OUT_X_L_A..OUT_Z_H_A by interrupt and DMA: start it, then, once
    // the bus says it is done, decode the bytes.
    bool start_read_acceleration() { return bus_.start_read(kAccelAddress7, kOutputBlock, raw_, sizeof raw_); }
    Acceleration decode_acceleration() const;
    // In flight: CTRL_REG1_A read the same way (the accelerometer has no WHO_AM_I), then
    // whether it still reads what init wrote. Bytes altered on their way show here.
    bool start_read_config() {
        return bus_.start_read(kAccelAddress7, static_cast<uint8_t>(AccelReg::CtrlReg1A), &check_, 1);
    }
    bool config_read_back() const { return check_ == kCtrlReg1A.raw(); }

private:
    static constexpr uint8_t kOutputBlock = static_cast<uint8_t>(AccelReg::OutXLA) | kAutoIncrement;
    I2cMaster &bus_;
    uint8_t raw_[6] = {};
    uint8_t check_ = 0;
};

}  // namespace lsm303dlhc
