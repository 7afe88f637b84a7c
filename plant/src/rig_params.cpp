// SPDX-License-Identifier: MIT
// Schema of the rig parameters: unit, range and meaning of each, as data.
#include "hil/hinge_rig.hpp"

namespace hil {

const std::vector<RigParamSpec> &rig_param_specs() {
    static const std::vector<RigParamSpec> specs = {
        {"inertia_kg_m2", "kg m^2", &RigParams::inertia_kg_m2, 1e-4, 1.0, "moment of inertia of the moving frame about the hinge"},
        {"mass_kg", "kg", &RigParams::mass_kg, 0.05, 20.0, "moving mass"},
        {"hinge_viscous_N_m_s", "N m s/rad", &RigParams::hinge_viscous_N_m_s, 0.0, 1.0, "viscous hinge friction"},
        {"hinge_coulomb_N_m", "N m", &RigParams::hinge_coulomb_N_m, 0.0, 1.0, "dry (Coulomb) hinge friction"},
        {"angle_limit_rad", "rad", &RigParams::angle_limit_rad, 0.1, 3.1, "mechanical stops at +-limit"},
        {"arm_length_m", "m", &RigParams::arm_length_m, 0.05, 1.0, "hinge axis to rotor centre"},
        {"thrust_full_N", "N", &RigParams::thrust_full_N, 0.1, 100.0, "rotor thrust at full ESC command"},
        {"motor_time_constant_s", "s", &RigParams::motor_time_constant_s, 0.001, 2.0, "first-order rotor lag time constant"},
        {"esc_min_pulse_s", "s", &RigParams::esc_min_pulse_s, 500e-6, 1500e-6, "ESC pulse for zero thrust"},
        {"esc_max_pulse_s", "s", &RigParams::esc_max_pulse_s, 1500e-6, 2500e-6, "ESC pulse for full thrust"},
        {"esc_min_rate_hz", "Hz", &RigParams::esc_min_rate_hz, 1.0, 500.0, "slower pulse trains count as signal loss"},
        {"imu_offset_x_m", "m", &RigParams::imu_offset_x_m, -0.5, 0.5, "IMU position from the hinge axis, body X"},
        {"imu_offset_y_m", "m", &RigParams::imu_offset_y_m, -0.5, 0.5, "IMU position from the hinge axis, body Y"},
        {"imu_offset_z_m", "m", &RigParams::imu_offset_z_m, -0.5, 0.5, "IMU position from the hinge axis, body Z"},
        {"com_offset_z_m", "m", &RigParams::com_offset_z_m, -0.3, 0.3, "centre of mass above (+) the hinge axis"},
        {"battery_open_circuit_V", "V", &RigParams::battery_open_circuit_V, 0.0, 60.0, "flight battery voltage with no load"},
        {"battery_internal_ohm", "ohm", &RigParams::battery_internal_ohm, 0.0, 2.0, "flight battery's internal and wiring resistance"},
        {"motor_current_full_A", "A", &RigParams::motor_current_full_A, 0.0, 100.0, "one motor's battery current at full thrust"},
        {"step_s", "s", &RigParams::step_s, 1e-5, 0.005, "fixed integration step of the plant"},
    };
    return specs;
}

}  // namespace hil
