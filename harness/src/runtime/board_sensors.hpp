// SPDX-License-Identifier: MIT
// The sensor chips on the board: the L3GD20 gyro and the LSM303DLHC's accelerometer and
// magnetometer, each sensing the plant's motion at the IMU in its own mounted axes, through
// the input faults of its role (gyro, accel), and reporting its findings under its own name.
#pragma once
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "fault_injector.hpp"
#include "hil/findings.hpp"
#include "hil/l3gd20.hpp"
#include "hil/lsm303dlhc.hpp"
#include "hil/run_config.hpp"

namespace hil {

// A chip's report of the firmware's mistake or the bench's gap, with the chip's register
// number as the address and its name as the block.
using ChipReport = std::function<void(Finding kind, Time t, uint32_t reg, const std::string &what, GapScope scope,
                                      const char *chip)>;

// The chip's axes as mounted: chip axis i reads board axis |axes[i]|, reversed if negative.
SensorTruth mounted(SensorTruth s, const std::array<int, 3> &axes);

class BoardSensors {
public:
    // motion: what the plant's IMU point feels at t, in board axes.
    BoardSensors(const RunConfig &cfg, std::function<SensorTruth(Time)> motion, const FaultInjector &faults, EventSink &log,
                 ChipReport report);
    L3gd20 &gyro() { return *gyro_; }
    Lsm303Accel &accel() { return *accel_; }
    Lsm303Mag &mag() { return *mag_; }
    I2cTarget &chip(const std::string &role);  // gyro | accel | mag
    // What the sensing element of `role` (gyro or accel) sees at t: the motion in its axes,
    // with the input faults (gain, bias, drift, noise, saturation) in physical units, so the
    // chip quantises and saturates them as it would a real input.
    SensorTruth input(std::string_view role, Time t) const;

private:
    // Where one chip's reports go: events to the log, findings under the chip's name.
    class ChipSink : public EventSink {
    public:
        ChipSink(EventSink &log, const ChipReport &report, const char *name) : log_(log), report_(report), name_(name) {}
        void event(Time t, const char *kind, const std::string &text) override { log_.event(t, kind, text); }
        void guest_error(Time t, uint32_t reg, const std::string &what) override {
            report_(Finding::guest_error, t, reg, what, GapScope::access, name_);
        }
        void unmodelled(Time t, uint32_t reg, const std::string &what, GapScope scope) override {
            report_(Finding::unmodelled, t, reg, what, scope, name_);
        }
        bool recording() const override { return log_.recording(); }

    private:
        EventSink &log_;
        const ChipReport &report_;
        const char *name_;
    };
    std::array<int, 3> axes_of(const std::string &role) const;

    const RunConfig &cfg_;
    std::function<SensorTruth(Time)> motion_;
    const FaultInjector &faults_;
    ChipReport report_;
    ChipSink gyro_sink_, accel_sink_, mag_sink_;
    std::array<int, 3> gyro_axes_, accel_axes_, mag_axes_;
    std::unique_ptr<L3gd20> gyro_;
    std::unique_ptr<Lsm303Accel> accel_;
    std::unique_ptr<Lsm303Mag> mag_;
};

}  // namespace hil
