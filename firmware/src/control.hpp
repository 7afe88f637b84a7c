// SPDX-License-Identifier: MIT
// Rig controller, pure C++ (no registers, compiles for the host): accelerometer angle (11),
// complementary filter (14), PD and CNF laws (9)-(10), mixer (2); shared/spec/controller.md.
#pragma once
#include <stdint.h>

#include "control_period.hpp"
#include "link_protocol.hpp"
#include "observer.hpp"

namespace control {

constexpr float kPi = 3.14159265358979f;
constexpr float kPeriod_s = control_period::kPeriodS;  // T, one control period
constexpr uint16_t kBiasPeriods = 200;    // 1 s of gyro samples for the rate bias
constexpr unsigned kMotors = 4;
// A live gyro never repeats its reading exactly for long: its noise (about 20 LSB rms
// at 500 dps) changes every sample. 20 identical periods (100 ms) means it is stuck.
constexpr uint16_t kStuckPeriods = 20;
// Beyond 95 % of the 500 dps full scale the reading may be saturated: not trusted.
constexpr float kGyroTrustLimit_rad_s = 0.95f * 500.0f * kPi / 180.0f;

// Run-time parameters, defaults and ranges from hlink::kParamSpecs (params.hpp).
// Units as in hlink::ParamId: y in rad, yd in rad/s, u normalised.
struct Params {
    float kp = 0.1f;        // [1/rad]
    float kd = 0.02f;       // [s/rad]  PD
    float kdu = 0.01f;      // [s/rad]  CNF undamped
    float kdd = 0.1f;       // [s/rad]  CNF added damping
    float beta = 35.0f;     // [1/rad]  CNF switching sharpness
    float gamma = kPi / 4;  // [rad]    CNF switching error
    float p = 0.99f;        // [-]      complementary filter coefficient
    float hover = 0.5f;     // [-]      collective command vz
    float observer_hz = 20.0f;  // [Hz] Q bandwidth omega_Q (controller.md E4)
    RateModel model;        // Ghat of the observer, paper (7) by default
    float ident_amplitude = 0.005f;  // [-]  excitation amplitude (u units)
    float ident_unit_s = 0.2f;       // [s]  one unit of the sequence
    float ident_sequence = 0.0f;     // [-]  0: 3-2-1-1, 1: doublet, 2: PRBS
    float link_timeout_s = 0.5f;     // [s]  link silence that holds the motors safe; 0: off
    float mixer_scale_us = 1000.0f;  // [us] ESC pulse span for a command of 1.0
    float esc_min_us = 1000.0f;      // [us] motors stopped: the safe pulse
    float esc_max_us = 2000.0f;      // [us] largest pulse sent
    float esc_arming_s = 1.0f;       // [s]  ESCs see esc_min this long before Arm is accepted
};

// The excitation of Fig. 1 at time t [s] since it started, in units of the amplitude:
// +1, -1 or 0 (before and after the sequence). PRBS: 7-bit maximal LFSR, 127 units.
float excitation(unsigned sequence, float t_s, float unit_s);

// NotReady: Arm before the ESC arming hold and the gyro bias estimate are done.
enum class CommandError : uint8_t { None = 0, UnknownId, NotFinite, OutOfRange, NotReady };

// (11) for the theta axis: atan2(ay, sqrt(ax^2 + az^2)) [rad]; any consistent accel unit.
float accel_angle_theta(float ax, float ay, float az);
// Gamma(e) = 1 - 1 / (1 + exp(beta * (gamma - |e|))), in [0, 1].
float cnf_gamma(float e_rad, float beta, float gamma);
// u for the mode: PD u = kp e - kd yd; CNF u = kp e - yd (kdu + kdd Gamma(e)); MotorsOff 0.
float control_law(hlink::Mode mode, const Params &params, float e_rad, float yd_rad_s);
// esc_min + mixer_scale * max(v, 0), at most esc_max, rounded to the nearest
// microsecond; NaN maps to esc_min.
uint16_t pulse_from_command(const Params &params, float v);
// (2) with vz = hover, vtheta = u, vphi = vpsi = 0.
void mix(const Params &params, float u, uint16_t pulse_us[kMotors]);

// One period's sensor sample, bias not yet removed.
struct Sample {
    bool valid;            // false if any sensor read failed this period
    float gyro_x_rad_s;    // body X rate
    float accel_x, accel_y, accel_z;
};

struct Output {
    uint16_t pulse_us[kMotors];
    float angle_rad;       // filter estimate y
    float rate_rad_s;      // yd with the bias removed (raw rate while the bias is estimated)
    float command;         // u as applied (after the observer), 0 while not computed
    float disturbance;     // observer estimate dhat, 0 when the observer is off
    bool motors_driven;
    bool sensor_fault;     // the gyro value is stuck or out of range: motors held safe
    bool link_silent;      // no valid frame for link_timeout_s: motors held safe
};

class Controller {
public:
    CommandError set_reference(float r_rad);
    CommandError set_mode(uint8_t mode, uint8_t observer_on = 0);  // hlink::Mode
    CommandError set_arm(uint8_t arm);    // 0 or 1; arming needs ready_to_arm()
    CommandError set_param(uint8_t id, float value);
    // false for an unknown id.
    bool get_param(uint8_t id, float &value) const;
    // Every parameter in ParamId order (for the store); set_all refuses a set with any
    // value out of range and leaves the parameters unchanged.
    void get_all(float values[hlink::kParamCount]) const;
    bool set_all(const float values[hlink::kParamCount]);
    // The ESCs have seen the safe pulse for esc_arming_s and the gyro bias is known.
    bool ready_to_arm() const { return bias_done() && esc_ready(); }
    bool esc_ready() const { return static_cast<float>(periods_) * kPeriod_s >= params_.esc_arming_s; }
    // A valid frame arrived (any command, accepted or not): the link is alive.
    void link_alive() { periods_since_frame_ = 0; }

    // One control period. hardware_ok is false when a sensor failed its identity or
    // configuration check at boot: the motors are then never driven.
    Output step(const Sample &sample, bool hardware_ok);

    hlink::Mode mode() const { return mode_; }
    bool observer_on() const { return observer_on_; }
    bool armed() const { return armed_; }
    float reference_rad() const { return reference_rad_; }
    bool bias_done() const { return bias_samples_ >= kBiasPeriods; }
    float gyro_bias_rad_s() const { return gyro_bias_rad_s_; }
    const Params &params() const { return params_; }

private:
    Params params_;
    hlink::Mode mode_ = hlink::Mode::MotorsOff;
    bool armed_ = false;
    bool observer_on_ = false;
    DisturbanceObserver observer_;
    float reference_rad_ = 0.0f;
    float angle_rad_ = 0.0f;
    uint16_t bias_samples_ = 0;
    float gyro_sum_rad_s_ = 0.0f;
    float accel_angle_sum_rad_ = 0.0f;
    float gyro_bias_rad_s_ = 0.0f;
    float last_gyro_rad_s_ = 0.0f;
    uint16_t same_gyro_periods_ = 0;
    uint32_t ident_periods_ = 0;  // periods since the excitation started
    uint32_t periods_since_frame_ = 0;
    uint32_t periods_ = 0;        // periods run since start-up (the ESCs' safe-pulse time)
};

}  // namespace control
