// SPDX-License-Identifier: MIT
// The paper's linear model as a plant (model-in-the-loop): the discrete rate
// model Ghat(z) = b0 / (z^2 + a1 z + a0) of (7), or an identified one.
#pragma once
#include <Eigen/Dense>

#include "hil/plant.hpp"

namespace hil {

struct LinearModelParams {
    double b0 = 0.0231;   // [rad/s] paper (7)
    double a1 = -1.9776;  // [-]
    double a0 = 0.9778;   // [-]
    double period_s = 0.005;  // T the model was identified at
};

class LinearModelPlant : public Plant {
public:
    // rig: ESC range, arm length and thrust (to express a torque as a command), stops, step.
    LinearModelPlant(const RigParams &rig, const LinearModelParams &model, double initial_angle_rad = 0.0);
    void set_esc_input(unsigned motor, double high_s, double period_s) override;
    void set_disturbance(double torque_N_m) override { disturbance_ = torque_N_m; }
    void step() override;
    const RigState &state() const override { return state_; }

private:
    void observe();

    RigParams rig_;
    Eigen::Matrix3d ad_;    // exact discretisation at the plant step
    Eigen::Vector3d bd_;
    Eigen::Vector3d x_;     // angle [rad], rate [rad/s], rate derivative [rad/s^2]
    double command_[kRigMotors] = {};
    double disturbance_ = 0;
    RigState state_;
};

}  // namespace hil
