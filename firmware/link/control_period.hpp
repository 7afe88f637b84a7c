// SPDX-License-Identifier: MIT
// The flight firmware's control period T (controller.md; the paper's 5 ms loop): one
// source for the firmware (its period clock, every kUpdatesPerPeriod-th ESC timer update;
// the control law's T) and the bench (the deadline it judges, the identification's sample time).
#pragma once
#include <stdint.h>

namespace control_period {

constexpr uint32_t kPeriodUs = 5000;
constexpr double kPeriodSeconds = static_cast<double>(kPeriodUs) * 1e-6;  // on the bench
constexpr float kPeriodS = static_cast<float>(kPeriodSeconds);          // in the firmware's float arithmetic

}  // namespace control_period
