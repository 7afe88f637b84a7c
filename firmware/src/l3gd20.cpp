// SPDX-License-Identifier: MIT
// L3GD20 gyroscope driver: identity check, configuration, rate read-out, on I2C or SPI
// (L3GD20 datasheet "Register description", "I2C serial interface", "SPI bus interface").
#include "l3gd20.hpp"

#include "sensor_bytes.hpp"

namespace l3gd20 {
namespace {

constexpr float kRadPerDegree = 3.14159265358979f / 180.0f;
constexpr float kRadPerSecondPerDigit = kMilliDpsPerDigit * 1.0e-3f * kRadPerDegree;

}  // namespace

inline bool Gyro::read_register(Reg reg, uint8_t &value) {
    if constexpr (board::kGyroOnSpi)
        return spi_master::read(kSpiRead | static_cast<uint8_t>(reg), &value, 1) == SpiError::None;
    else return bus_.read(kAddress7, static_cast<uint8_t>(reg), &value, 1) == I2cError::None;
}

inline bool Gyro::write_register(Reg reg, uint8_t value) {
    if constexpr (board::kGyroOnSpi)
        return spi_master::write(static_cast<uint8_t>(reg), value) == SpiError::None;
    else return bus_.write_reg(kAddress7, static_cast<uint8_t>(reg), value) == I2cError::None;
}

InitStatus Gyro::init() {
    uint8_t who_am_i = 0;
    if (!read_register(Reg::WhoAmI, who_am_i)) return InitStatus::BusError;
    if (who_am_i != kWhoAmIValue) return InitStatus::WrongIdentity;

    if (!write_register(Reg::CtrlReg4, static_cast<uint8_t>(kCtrlReg4.raw())) ||
        !write_register(Reg::CtrlReg1, static_cast<uint8_t>(kCtrlReg1.raw())))
        return InitStatus::BusError;

    uint8_t ctrl1 = 0, ctrl4 = 0;
    if (!read_register(Reg::CtrlReg1, ctrl1) || !read_register(Reg::CtrlReg4, ctrl4)) return InitStatus::BusError;
    if (ctrl1 != kCtrlReg1.raw() || ctrl4 != kCtrlReg4.raw()) return InitStatus::ConfigMismatch;
    return InitStatus::Ok;
}

Rates Gyro::decode_rates() const {
    return {static_cast<float>(sensor_bytes::le_int16(raw_ + 0)) * kRadPerSecondPerDigit,
            static_cast<float>(sensor_bytes::le_int16(raw_ + 2)) * kRadPerSecondPerDigit,
            static_cast<float>(sensor_bytes::le_int16(raw_ + 4)) * kRadPerSecondPerDigit};
}

}  // namespace l3gd20
