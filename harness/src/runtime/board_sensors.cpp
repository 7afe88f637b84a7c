// SPDX-License-Identifier: MIT
// The sensor chips on the board (board_sensors.hpp).
#include "board_sensors.hpp"

namespace hil {

namespace {
constexpr double kRadPerDegree = 3.14159265358979323846 / 180.0;
constexpr double kStandardGravity_m_s2 = 9.80665;
constexpr std::array<int, 3> kBoardAxes = {1, 2, 3};

void mount(double (&v)[3], const std::array<int, 3> &axes) {
    const double in[3] = {v[0], v[1], v[2]};
    for (int i = 0; i < 3; ++i) v[i] = axes[i] > 0 ? in[axes[i] - 1] : -in[-axes[i] - 1];
}
}  // namespace

SensorTruth mounted(SensorTruth s, const std::array<int, 3> &axes) {
    if (axes == kBoardAxes) return s;
    mount(s.rate_rad_s, axes);
    mount(s.specific_force_m_s2, axes);
    mount(s.field_gauss, axes);
    return s;
}

BoardSensors::BoardSensors(const RunConfig &cfg, std::function<SensorTruth(Time)> motion, const FaultInjector &faults,
                           EventSink &log, ChipReport report)
    : cfg_(cfg), motion_(std::move(motion)), faults_(faults), report_(std::move(report)), gyro_sink_(log, report_, "L3GD20"),
      accel_sink_(log, report_, "LSM303DLHC-A"), mag_sink_(log, report_, "LSM303DLHC-M"), gyro_axes_(axes_of("gyro")),
      accel_axes_(axes_of("accel")), mag_axes_(axes_of("mag")) {
    gyro_ = std::make_unique<L3gd20>(gyro_sink_, [this](Time t) { return input("gyro", t); }, cfg_.gyro);
    accel_ = std::make_unique<Lsm303Accel>(accel_sink_, [this](Time t) { return input("accel", t); }, cfg_.imu);
    mag_ = std::make_unique<Lsm303Mag>(mag_sink_, [this](Time t) { return mounted(motion_(t), mag_axes_); }, cfg_.imu);
    // A stuck sensor keeps publishing samples (data-ready set) with its last output; a
    // dropped-out one publishes none (data-ready never set).
    const auto samples = [this](const char *role, Time t) {
        SampleStream s;
        faults_.apply(role, t, s);
        return s;
    };
    gyro_->output_frozen = [samples](Time t) { return samples("gyro", t).frozen; };
    accel_->output_frozen = [samples](Time t) { return samples("accel", t).frozen; };
    gyro_->output_stalled = [samples](Time t) { return samples("gyro", t).stalled; };
    accel_->output_stalled = [samples](Time t) { return samples("accel", t).stalled; };
}

std::array<int, 3> BoardSensors::axes_of(const std::string &role) const {
    const SensorWiring *wiring = cfg_.board.sensor(role);
    return wiring ? wiring->axes : kBoardAxes;
}

I2cTarget &BoardSensors::chip(const std::string &role) {
    if (role == "gyro") return *gyro_;
    if (role == "accel") return *accel_;
    return *mag_;
}

SensorTruth BoardSensors::input(std::string_view role, Time t) const {
    const bool gyro = role == "gyro";
    SensorTruth s = mounted(motion_(t), gyro ? gyro_axes_ : accel_axes_);
    SensedInput in{t, s, gyro ? s.rate_rad_s : s.specific_force_m_s2, gyro ? kRadPerDegree : kStandardGravity_m_s2, gyro, cfg_.seed};
    faults_.apply(role, t, in);
    return s;
}

}  // namespace hil
