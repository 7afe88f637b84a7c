// SPDX-License-Identifier: MIT
// Linear model plant: the rate model of (7) mapped back to continuous time
// through the Euler-forward relation it was derived with (E2: z = 1 + sT),
//   yd'' + (2 + a1)/T yd' + (1 + a1 + a0)/T^2 yd = b0/T^2 u,
// integrated to the angle and discretised exactly at the plant step with the
// matrix exponential. Complex poles, as (7) has (E3), are fine here.
#include "hil/linear_model_plant.hpp"

#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>

namespace hil {

namespace {
constexpr double kGravity = 9.80665;
}

LinearModelPlant::LinearModelPlant(const RigParams &rig, const LinearModelParams &m, double initial_angle_rad)
    : rig_(rig) {
    const double T = m.period_s;
    const double c1 = (2.0 + m.a1) / T, c0 = (1.0 + m.a1 + m.a0) / (T * T), k = m.b0 / (T * T);
    // x = [angle, rate, d rate/dt], input u; augmented exponential gives Ad and Bd together.
    Eigen::Matrix4d aug = Eigen::Matrix4d::Zero();
    aug(0, 1) = 1.0;
    aug(1, 2) = 1.0;
    aug(2, 1) = -c0;
    aug(2, 2) = -c1;
    aug(2, 3) = k;
    const Eigen::Matrix4d e = (aug * rig.step_s).exp();
    ad_ = e.topLeftCorner<3, 3>();
    bd_ = e.topRightCorner<3, 1>();
    x_ << initial_angle_rad, 0.0, 0.0;
    observe();
}

void LinearModelPlant::set_esc_input(unsigned motor, double high_s, double period_s) {
    const double c = esc_command(rig_, high_s, period_s);
    command_[motor] = c;
    state_.pulse_s[motor] = c > 0 || (period_s > 0 && high_s > 0) ? high_s : 0.0;
    state_.thrust_N[motor] = rig_.thrust_full_N * c;  // no rotor lag here: the model holds it
}

void LinearModelPlant::step() {
    // The mixer's differential command, (v1 - v3) / 2, plus the torque expressed as the
    // differential command that would make it on the rig: d / (2 L thrust_full).
    const double u = 0.5 * (command_[0] - command_[2]) +
                     disturbance_ / (2.0 * rig_.arm_length_m * rig_.thrust_full_N);
    x_ = ad_ * x_ + bd_ * u;
    if (std::fabs(x_(0)) > rig_.angle_limit_rad) {  // the hinge stops
        x_(0) = std::copysign(rig_.angle_limit_rad, x_(0));
        x_(1) = x_(2) = 0.0;
    }
    state_.t_s += rig_.step_s;
    state_.disturbance_N_m = disturbance_;
    observe();
}

void LinearModelPlant::observe() {
    const double th = x_(0);
    state_.angle_rad = th;
    state_.rate_rad_s = x_(1);
    // The IMU on the axis: rate about X, gravity rotated by the angle, the field likewise.
    state_.imu.rate_rad_s[0] = x_(1);
    state_.imu.rate_rad_s[1] = state_.imu.rate_rad_s[2] = 0.0;
    state_.imu.specific_force_m_s2[0] = 0.0;
    state_.imu.specific_force_m_s2[1] = kGravity * std::sin(th);
    state_.imu.specific_force_m_s2[2] = kGravity * std::cos(th);
    const double bx = rig_.field_gauss[0], by = rig_.field_gauss[1], bz = rig_.field_gauss[2];
    state_.imu.field_gauss[0] = bx;
    state_.imu.field_gauss[1] = std::cos(th) * by + std::sin(th) * bz;
    state_.imu.field_gauss[2] = -std::sin(th) * by + std::cos(th) * bz;
}

}  // namespace hil
