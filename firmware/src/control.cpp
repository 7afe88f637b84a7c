// SPDX-License-Identifier: MIT
// Rig controller implementation (paper eqs. 2, 9-11, 14 with errata E5/E6 from
// shared/spec/controller.md). Pure C++: float only, no registers, no heap.
#include "control.hpp"

#include <math.h>

namespace control {
namespace {

constexpr float kReferenceLimit_rad = kPi;

float *param_slot(Params &p, hlink::ParamId id) {
    switch (id) {
    case hlink::ParamId::Kp: return &p.kp;
    case hlink::ParamId::KdPD: return &p.kd;
    case hlink::ParamId::KduCNF: return &p.kdu;
    case hlink::ParamId::KddCNF: return &p.kdd;
    case hlink::ParamId::BetaCNF: return &p.beta;
    case hlink::ParamId::GammaCNF: return &p.gamma;
    case hlink::ParamId::FilterP: return &p.p;
    case hlink::ParamId::Hover: return &p.hover;
    case hlink::ParamId::ObserverHz: return &p.observer_hz;
    case hlink::ParamId::ModelB0: return &p.model.b0;
    case hlink::ParamId::ModelA1: return &p.model.a1;
    case hlink::ParamId::ModelA0: return &p.model.a0;
    case hlink::ParamId::IdentAmplitude: return &p.ident_amplitude;
    case hlink::ParamId::IdentUnit: return &p.ident_unit_s;
    case hlink::ParamId::IdentSequence: return &p.ident_sequence;
    case hlink::ParamId::LinkTimeout: return &p.link_timeout_s;
    case hlink::ParamId::MixerScale: return &p.mixer_scale_us;
    case hlink::ParamId::EscMin: return &p.esc_min_us;
    case hlink::ParamId::EscMax: return &p.esc_max_us;
    case hlink::ParamId::EscArming: return &p.esc_arming_s;
    case hlink::ParamId::Count: break;
    }
    return nullptr;
}

}  // namespace

const float *param_slot(const Params &p, hlink::ParamId id) { return param_slot(const_cast<Params &>(p), id); }

float accel_angle_theta(float ax, float ay, float az) { return atan2f(ay, sqrtf(ax * ax + az * az)); }

float cnf_gamma(float e_rad, float beta, float gamma) {
    // expf overflows to +inf for large arguments, which gives Gamma = 1 exactly.
    return 1.0f - 1.0f / (1.0f + expf(beta * (gamma - fabsf(e_rad))));
}

float excitation(unsigned sequence, float t_s, float unit_s) {
    if (t_s < 0.0f || unit_s <= 0.0f) return 0.0f;
    const unsigned unit = static_cast<unsigned>(t_s / unit_s);
    switch (sequence) {
    case 0: {  // 3-2-1-1: +3 units, -2, +1, -1
        static const int8_t pattern[7] = {1, 1, 1, -1, -1, 1, -1};
        return unit < 7 ? pattern[unit] : 0.0f;
    }
    case 1:  // doublet: +1 unit, -1 unit
        return unit == 0 ? 1.0f : unit == 1 ? -1.0f : 0.0f;
    case 2: {  // PRBS: x^7 + x^6 + 1, seed 0x7F
        if (unit >= 127) return 0.0f;
        uint8_t lfsr = 0x7F;
        for (unsigned i = 0; i < unit; ++i) lfsr = static_cast<uint8_t>(((lfsr << 1) | (((lfsr >> 6) ^ (lfsr >> 5)) & 1u)) & 0x7F);
        return (lfsr & 1u) ? 1.0f : -1.0f;
    }
    default: return 0.0f;
    }
}

float control_law(hlink::Mode mode, const Params &params, float e_rad, float yd_rad_s) {
    switch (mode) {
    case hlink::Mode::PD: return params.kp * e_rad - params.kd * yd_rad_s;
    case hlink::Mode::CNF:
        return params.kp * e_rad - yd_rad_s * (params.kdu + params.kdd * cnf_gamma(e_rad, params.beta, params.gamma));
    case hlink::Mode::Identify:   // open loop: the excitation is added in Controller::step
    case hlink::Mode::MotorsOff: break;
    }
    return 0.0f;
}

uint16_t pulse_from_command(const Params &params, float v) {
    float pulse = params.esc_min_us + params.mixer_scale_us * (v > 0.0f ? v : 0.0f);  // NaN: esc_min
    if (!(pulse < params.esc_max_us)) pulse = params.esc_max_us;
    if (!(pulse > params.esc_min_us)) pulse = params.esc_min_us;
    return static_cast<uint16_t>(pulse + 0.5f);
}

void mix(const Params &params, float u, uint16_t pulse_us[kMotors]) {
    const float vz = params.hover, vtheta = u, vphi = 0.0f, vpsi = 0.0f;
    pulse_us[0] = pulse_from_command(params, vz + vtheta + vpsi);  // v1
    pulse_us[1] = pulse_from_command(params, vz - vphi - vpsi);    // v2
    pulse_us[2] = pulse_from_command(params, vz - vtheta + vpsi);  // v3
    pulse_us[3] = pulse_from_command(params, vz + vphi - vpsi);    // v4
}

CommandError Controller::set_reference(float r_rad) {
    if (!isfinite(r_rad)) return CommandError::NotFinite;
    if (r_rad < -kReferenceLimit_rad || r_rad > kReferenceLimit_rad) return CommandError::OutOfRange;
    reference_rad_ = r_rad;
    return CommandError::None;
}

CommandError Controller::set_mode(uint8_t mode, uint8_t observer_on) {
    if (observer_on > 1) return CommandError::OutOfRange;
    switch (static_cast<hlink::Mode>(mode)) {
    case hlink::Mode::MotorsOff:
    case hlink::Mode::PD:
    case hlink::Mode::CNF:
    case hlink::Mode::Identify:
        if (static_cast<hlink::Mode>(mode) == hlink::Mode::Identify) ident_periods_ = 0;  // restart the sequence
        mode_ = static_cast<hlink::Mode>(mode);
        if (observer_on && !observer_on_) {
            observer_.configure(params_.model, design_q(params_.observer_hz, kPeriod_s));
        }
        observer_on_ = observer_on == 1;
        return CommandError::None;
    }
    return CommandError::OutOfRange;
}

CommandError Controller::set_arm(uint8_t arm) {
    if (arm > 1) return CommandError::OutOfRange;
    if (arm == 1 && !ready_to_arm()) return CommandError::NotReady;
    armed_ = arm == 1;
    return CommandError::None;
}

CommandError Controller::set_param(uint8_t id, float value) {
    const hlink::ParamSpec *spec = hlink::param_spec(id);
    if (spec == nullptr) return CommandError::UnknownId;
    if (!isfinite(value)) return CommandError::NotFinite;
    if (!hlink::param_in_range(*spec, value)) return CommandError::OutOfRange;
    float *slot = param_slot(params_, spec->id);
    if (slot == nullptr) return CommandError::UnknownId;
    *slot = value;
    // The observer takes new model or bandwidth values when it is next switched on.
    return CommandError::None;
}

bool Controller::get_param(uint8_t id, float &value) const {
    const hlink::ParamSpec *spec = hlink::param_spec(id);
    const float *slot = spec ? param_slot(params_, spec->id) : nullptr;
    if (slot == nullptr) return false;
    value = *slot;
    return true;
}

void Controller::get_all(float values[hlink::kParamCount]) const {
    for (unsigned i = 0; i < hlink::kParamCount; ++i) get_param(static_cast<uint8_t>(i), values[i]);
}

bool Controller::set_all(const float values[hlink::kParamCount]) {
    for (unsigned i = 0; i < hlink::kParamCount; ++i)
        if (!isfinite(values[i]) || !hlink::param_in_range(hlink::kParamSpecs[i], values[i])) return false;
    for (unsigned i = 0; i < hlink::kParamCount; ++i) set_param(static_cast<uint8_t>(i), values[i]);
    return true;
}

Output Controller::step(const Sample &sample, bool hardware_ok) {
    Output out{};
    const uint16_t safe_us = pulse_from_command(params_, 0.0f);
    for (uint16_t &pulse : out.pulse_us) pulse = safe_us;
    if (periods_since_frame_ < UINT32_MAX) ++periods_since_frame_;
    if (periods_ < UINT32_MAX) ++periods_;
    out.link_silent = params_.link_timeout_s > 0.0f &&
                      static_cast<float>(periods_since_frame_) * kPeriod_s > params_.link_timeout_s;
    out.angle_rad = angle_rad_;
    if (!sample.valid) return out;  // estimate held, motors safe for this period

    const float ya = accel_angle_theta(sample.accel_x, sample.accel_y, sample.accel_z);
    // Plausibility of the gyro: a frozen or saturated reading must not steer the motors.
    same_gyro_periods_ = sample.gyro_x_rad_s == last_gyro_rad_s_
                             ? static_cast<uint16_t>(same_gyro_periods_ < kStuckPeriods ? same_gyro_periods_ + 1 : kStuckPeriods)
                             : 0;
    last_gyro_rad_s_ = sample.gyro_x_rad_s;
    out.sensor_fault = same_gyro_periods_ >= kStuckPeriods || fabsf(sample.gyro_x_rad_s) > kGyroTrustLimit_rad_s;
    // Nor must it steer the estimate: a rate beyond the trust limit integrated for a few
    // periods moves the angle by radians, which the accelerometer then takes seconds to
    // pull back. The estimate (and the bias sum) hold while the reading is implausible.
    if (out.sensor_fault) return out;

    if (!bias_done()) {
        // Start-up: average the resting gyro rate; the angle is the running mean of
        // the accelerometer angle, so the filter starts from it.
        ++bias_samples_;
        gyro_sum_rad_s_ += sample.gyro_x_rad_s;
        accel_angle_sum_rad_ += ya;
        const float n = static_cast<float>(bias_samples_);
        angle_rad_ = accel_angle_sum_rad_ / n;
        if (bias_done()) gyro_bias_rad_s_ = gyro_sum_rad_s_ / n;
        out.angle_rad = angle_rad_;
        out.rate_rad_s = sample.gyro_x_rad_s;
        return out;
    }

    const float yd = sample.gyro_x_rad_s - gyro_bias_rad_s_;
    const float p = params_.p;
    angle_rad_ = p * angle_rad_ + (1.0f - p) * ya + p * kPeriod_s * yd;  // (14)
    const float e = reference_rad_ - angle_rad_;                          // E5: e = r - y
    float u = control_law(mode_, params_, e, yd);
    out.motors_driven = armed_ && mode_ != hlink::Mode::MotorsOff && hardware_ok && isfinite(u) && !out.sensor_fault &&
                        !out.link_silent;
    if (mode_ == hlink::Mode::Identify && out.motors_driven) {
        // The sequence starts with the first period in which the motors are driven.
        u = params_.ident_amplitude * excitation(static_cast<unsigned>(params_.ident_sequence + 0.5f),
                                                 static_cast<float>(ident_periods_) * kPeriod_s, params_.ident_unit_s);
        ++ident_periods_;
    }
    if (observer_on_ && out.motors_driven) {
        // Largest differential command the mixer can apply around the hover point.
        const float limit = params_.hover < 1.0f - params_.hover ? params_.hover : 1.0f - params_.hover;
        u = observer_.step(yd, u, limit);
        out.disturbance = observer_.estimate();
    } else {
        observer_.reset();  // no estimate carried over periods in which nothing was applied
    }

    out.angle_rad = angle_rad_;
    out.rate_rad_s = yd;
    out.command = u;
    if (out.motors_driven) mix(params_, u, out.pulse_us);
    return out;
}

}  // namespace control
