// SPDX-License-Identifier: MIT
// The flight battery as the board's analog inputs see it: an open-circuit voltage behind an
// internal resistance, loaded by the motors. A rotor's power grows as thrust^1.5 (momentum
// theory: induced power T^1.5 / sqrt(2 rho A)), and at a near-constant pack voltage so does
// its current: I = I_full (T / T_full)^1.5.
#pragma once
#include <cmath>

#include "hil/plant.hpp"

namespace hil {

inline double motor_current_A(const RigParams &p, double thrust_N) {
    if (!(thrust_N > 0) || !(p.thrust_full_N > 0)) return 0.0;
    return p.motor_current_full_A * std::pow(thrust_N / p.thrust_full_N, 1.5);
}

// The pack's terminal voltage with every motor's current drawn from it (never below 0 V).
inline double battery_voltage_V(const RigParams &p, const RigState &s) {
    double amps = 0;
    for (double t : s.thrust_N) amps += motor_current_A(p, t);
    const double v = p.battery_open_circuit_V - p.battery_internal_ohm * amps;
    return v > 0 ? v : 0.0;
}

}  // namespace hil
