// SPDX-License-Identifier: MIT
// What the bench needs of a plant: ESC pulses and a disturbance torque in,
// one fixed step at a time, the rig's state (and what the IMU feels) out.
// The rig parameters and their schema are shared by every plant.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "hil/sensor_signals.hpp"

namespace hil {

// Every parameter with its unit; defaults are the `paper-450` calibration
// (cases/rigs/paper-450.yaml says where each value comes from).
struct RigParams {
    double inertia_kg_m2 = 0.0118;         // frame + motors about the hinge axis
    double mass_kg = 1.2;                  // moving mass
    double hinge_viscous_N_m_s = 0.00566;  // viscous hinge friction (b = 0.48 1/s times inertia)
    double hinge_coulomb_N_m = 0.0;        // dry hinge friction
    double angle_limit_rad = 1.4;          // mechanical stops at +-limit
    double arm_length_m = 0.225;           // hinge axis to rotor centre (450 mm frame)
    double thrust_full_N = 6.06;           // thrust per rotor at full ESC command
    double motor_time_constant_s = 0.25;   // first-order rotor lag (b_v = 4 1/s)
    double esc_min_pulse_s = 1000e-6;      // pulse for zero thrust
    double esc_max_pulse_s = 2000e-6;      // pulse for full thrust
    double esc_min_rate_hz = 40;           // slower pulse trains are treated as signal loss
    double imu_offset_x_m = 0.0;           // IMU position from the hinge axis, body frame
    double imu_offset_y_m = 0.02;
    double imu_offset_z_m = 0.03;
    double com_offset_z_m = 0.0;           // centre of mass above (+) the hinge axis
    std::array<double, 3> field_gauss = {0.2, 0.0, -0.4};    // Earth field in the world frame
    // The flight battery (plant/include/hil/battery.hpp): a 3S LiPo at storage charge.
    double battery_open_circuit_V = 11.4;  // pack voltage with no load (3 cells x 3.8 V)
    double battery_internal_ohm = 0.05;    // pack and wiring resistance
    double motor_current_full_A = 9.0;     // one motor's current at full thrust
    double step_s = 0.001;                 // fixed integration step
};

// The schema of RigParams: one row per parameter, so case files and presets are validated against it.
struct RigParamSpec {
    const char *name;
    const char *unit;
    double RigParams::*field;
    double min, max;
    const char *description;
};
const std::vector<RigParamSpec> &rig_param_specs();

// The rig's ESC-driven rotors (motor m + 1 is index m): the trace's esc columns, the
// motor fault targets and the board's ESC inputs all count from this.
constexpr unsigned kRigMotors = 4;
// The trace column of motor index m's ESC pulse: esc1_us ... esc4_us.
inline std::string esc_column(unsigned m) { return "esc" + std::to_string(m + 1) + "_us"; }

struct RigState {
    double t_s = 0;
    double angle_rad = 0;        // rotation about the hinge (body X), right-handed
    double rate_rad_s = 0;
    double disturbance_N_m = 0;
    std::array<double, kRigMotors> pulse_s{};   // ESC input pulse width seen at each motor (0: no signal)
    std::array<double, kRigMotors> thrust_N{};
    SensorTruth imu;             // at the IMU, in body axes
};

// ESC command 0..1 from a pulse train, as an ESC reads it (0 with no valid signal).
double esc_command(const RigParams &p, double high_s, double period_s);

class Plant {
public:
    virtual ~Plant() = default;
    // ESC input of motor i (0..3): pulse width and period of its PWM; period 0 is no signal.
    virtual void set_esc_input(unsigned motor, double high_s, double period_s) = 0;
    virtual void set_disturbance(double torque_N_m) = 0;
    virtual void step() = 0;  // advance by the plant's fixed step
    virtual const RigState &state() const = 0;
};

}  // namespace hil
