// SPDX-License-Identifier: MIT
// The Bullet rig: differential thrust turns it as J theta'' = L dT; the IMU at
// rest reads +1 g along body Z; the hinge stops hold; runs are deterministic.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/battery.hpp"
#include "hil/hinge_rig.hpp"
#include "hil/linear_model_plant.hpp"

using namespace hil;

TEST(HingeRig, AtRestAccelerometerReadsOneG) {
    RigParams p;
    HingeRig rig(p);
    for (int i = 0; i < 100; ++i) rig.step();
    EXPECT_NEAR(rig.state().angle_rad, 0.0, 1e-9);
    EXPECT_NEAR(rig.state().imu.specific_force_m_s2[2], 9.80665, 1e-6);
    EXPECT_NEAR(rig.state().imu.specific_force_m_s2[1], 0.0, 1e-6);
}

TEST(HingeRig, TiltedRigSeesGravityOnY) {
    RigParams p;
    HingeRig rig(p, 0.3);
    rig.step();
    EXPECT_NEAR(rig.state().angle_rad, 0.3, 1e-6);
    EXPECT_NEAR(rig.state().imu.specific_force_m_s2[1], 9.80665 * std::sin(0.3), 1e-3);
}

TEST(HingeRig, DifferentialThrustGivesExpectedAcceleration) {
    RigParams p;
    p.motor_time_constant_s = 0.001;  // thrust follows the command within a step
    p.hinge_viscous_N_m_s = 0;
    HingeRig rig(p);
    const double period = 2500e-6;
    rig.set_esc_input(0, 1600e-6, period);  // motor 1 (+Y arm): 0.6 of full thrust
    rig.set_esc_input(2, 1400e-6, period);  // motor 3 (-Y arm): 0.4
    for (int i = 0; i < 200; ++i) rig.step();  // 0.2 s
    const double alpha = 0.2 * p.thrust_full_N * p.arm_length_m / p.inertia_kg_m2;
    EXPECT_NEAR(rig.state().rate_rad_s, alpha * 0.2, alpha * 0.2 * 0.03);
    EXPECT_GT(rig.state().angle_rad, 0.0) << "v1 > v3 must turn the frame positive about X";
}

TEST(HingeRig, NoSignalMeansNoThrust) {
    RigParams p;
    HingeRig rig(p);
    rig.set_esc_input(0, 1900e-6, 0.0);   // pin low: no pulses
    rig.set_esc_input(2, 1900e-6, 0.1);   // 10 Hz: too slow for an ESC
    for (int i = 0; i < 100; ++i) rig.step();
    EXPECT_EQ(rig.state().thrust_N[0], 0.0);
    EXPECT_EQ(rig.state().thrust_N[2], 0.0);
}

TEST(HingeRig, StopsHoldTheFrame) {
    RigParams p;
    p.motor_time_constant_s = 0.01;
    HingeRig rig(p);
    rig.set_esc_input(0, 2000e-6, 2500e-6);
    for (int i = 0; i < 3000; ++i) rig.step();
    EXPECT_LT(rig.state().angle_rad, p.angle_limit_rad + 0.05);
}

TEST(HingeRig, Deterministic) {
    RigParams p;
    HingeRig a(p), b(p);
    for (auto *r : {&a, &b}) {
        r->set_esc_input(0, 1550e-6, 2500e-6);
        r->set_disturbance(0.01);
        for (int i = 0; i < 1000; ++i) r->step();
    }
    EXPECT_EQ(a.state().angle_rad, b.state().angle_rad);
    EXPECT_EQ(a.state().imu.specific_force_m_s2[1], b.state().imu.specific_force_m_s2[1]);
}

TEST(LinearModelPlant, DcRateGainIsThatOfModel7) {
    RigParams p;
    p.angle_limit_rad = 3.1;
    LinearModelParams m;  // paper (7): DC gain b0 / (1 + a1 + a0) = 115.5 rad/s per unit u
    LinearModelPlant plant(p, m);
    plant.set_esc_input(0, 1501e-6, 2500e-6);  // v1 - v3 = 0.002, u = 0.001
    plant.set_esc_input(2, 1499e-6, 2500e-6);
    for (int i = 0; i < 4000; ++i) plant.step();  // 4 s: poles at -2.24 +- 1.7j have settled
    const double dc = m.b0 / (1.0 + m.a1 + m.a0);
    EXPECT_NEAR(plant.state().rate_rad_s, 0.001 * dc, 0.001 * dc * 0.01);
    EXPECT_NEAR(plant.state().imu.specific_force_m_s2[1], 9.80665 * std::sin(plant.state().angle_rad), 1e-9);
}

TEST(LinearModelPlant, TorqueActsLikeTheEquivalentCommand) {
    RigParams p;
    p.angle_limit_rad = 3.1;
    LinearModelPlant a(p, {}), b(p, {});
    const double u = 0.001;
    a.set_esc_input(0, 1501e-6, 2500e-6);
    a.set_esc_input(2, 1499e-6, 2500e-6);
    b.set_disturbance(u * 2.0 * p.arm_length_m * p.thrust_full_N);
    for (int i = 0; i < 1000; ++i) { a.step(); b.step(); }
    EXPECT_NEAR(a.state().angle_rad, b.state().angle_rad, 1e-9);
}

// The battery (hil/battery.hpp): open-circuit with the rotors stopped; momentum theory's
// power ~ thrust^1.5, so doubling a rotor's thrust draws 2^1.5 times the current; the sag is
// Ohm's law over the internal resistance; an absurd load leaves 0 V, not a negative pack.
TEST(Battery, SagsWithMotorCurrent) {
    RigParams p;
    RigState s;
    EXPECT_DOUBLE_EQ(battery_voltage_V(p, s), p.battery_open_circuit_V);
    EXPECT_NEAR(motor_current_A(p, 2.0) / motor_current_A(p, 1.0), std::pow(2.0, 1.5), 1e-12);
    EXPECT_DOUBLE_EQ(motor_current_A(p, p.thrust_full_N), p.motor_current_full_A);
    s.thrust_N = {p.thrust_full_N, p.thrust_full_N, 0.0, 0.0};
    EXPECT_NEAR(battery_voltage_V(p, s), 11.4 - 0.05 * 18.0, 1e-9);
    p.battery_internal_ohm = 2.0;
    s.thrust_N.fill(p.thrust_full_N);
    EXPECT_EQ(battery_voltage_V(p, s), 0.0);
}
