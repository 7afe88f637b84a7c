// SPDX-License-Identifier: MIT
// The test rig: a quadrotor frame on a hinge about its body X axis, four
// ESC-driven rotors, an IMU mounted off the axis. Bullet rigid-body dynamics.
#pragma once
#include <array>
#include <memory>

#include "hil/plant.hpp"

class btDiscreteDynamicsWorld;
class btRigidBody;

namespace hil {

class HingeRig : public Plant {
public:
    explicit HingeRig(const RigParams &p, double initial_angle_rad = 0.0);
    ~HingeRig();
    HingeRig(const HingeRig &) = delete;
    HingeRig &operator=(const HingeRig &) = delete;

    // ESC input of motor i (0..3): pulse width and period of its PWM; period 0 is no signal.
    void set_esc_input(unsigned motor, double high_s, double period_s) override;
    void set_disturbance(double torque_N_m) override { disturbance_ = torque_N_m; }
    void step() override;  // advance by params.step_s
    const RigState &state() const override { return state_; }
    const RigParams &params() const { return p_; }

private:
    void observe(double dt);

    RigParams p_;
    struct World;
    std::unique_ptr<World> w_;
    btRigidBody *body_ = nullptr;
    std::array<double, kRigMotors> command_{};  // ESC command 0..1
    double disturbance_ = 0;
    RigState state_;
    double prev_omega_[3] = {0, 0, 0};
    double prev_vel_[3] = {0, 0, 0};
};

}  // namespace hil
