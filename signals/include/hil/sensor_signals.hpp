// SPDX-License-Identifier: MIT
// The neutral ground between the plant and the chip models: virtual time, and what a
// sensor chip physically experiences, in SI units. The plant produces these, the sensor
// models consume them; neither library depends on the other.
#pragma once
#include <cstdint>
#include <functional>

namespace hil {

using Time = int64_t;  // QEMU_CLOCK_VIRTUAL nanoseconds
constexpr Time kNsPerS = 1'000'000'000;
constexpr Time kNever = INT64_MAX;

inline double to_seconds(Time t) { return static_cast<double>(t) * 1e-9; }

// Physical quantities at the sensor, in the chip's own axes.
struct SensorTruth {
    double rate_rad_s[3] = {0, 0, 0};                 // angular rate
    double specific_force_m_s2[3] = {0, 0, 9.80665};  // acceleration minus gravity (what an accelerometer reads)
    double field_gauss[3] = {0.2, 0, -0.4};           // magnetic flux density
    double temperature_c = 25;
};
using TruthFn = std::function<SensorTruth(Time)>;

}  // namespace hil
