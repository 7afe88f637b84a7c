// SPDX-License-Identifier: MIT
// The firmware's run-time parameters: one table (id, name, unit, default, range,
// meaning) shared by the flight firmware, its parameter store and the harness.
// Freestanding C++17, like link_protocol.hpp.
#pragma once
#include <stdint.h>
#include <string.h>

namespace hlink {

// Where SaveParams stores them: the last 2 KiB page of the STM32F072RB's 128 KiB flash
// (the linker script keeps it out of the image), and where the stored values start in it
// (firmware/src/param_store.hpp's layout: magic, count, save sequence, then the values).
constexpr uint32_t kParamPageAddress = 0x0801F800u;
constexpr uint32_t kParamValuesOffset = 12;

// Settable over the link (SetParam / GetParam), stored by SaveParams. SI units.
enum class ParamId : uint8_t {
    Kp = 0,               // [1/rad] proportional gain on e = r - y
    KdPD = 1,             // [s/rad] PD derivative gain on the gyro rate
    KduCNF = 2,           // [s/rad] CNF undamped derivative gain
    KddCNF = 3,           // [s/rad] CNF added (damped) derivative gain
    BetaCNF = 4,          // [1/rad] CNF switching sharpness
    GammaCNF = 5,         // [rad] CNF switching error
    FilterP = 6,          // [-] complementary filter coefficient p in (0, 1)
    Hover = 7,            // [-] collective command vz in [0, 1]
    ObserverHz = 8,       // [Hz] bandwidth omega_Q of the observer's Q filter
    ModelB0 = 9,          // [rad/s] rate model (7) numerator b0
    ModelA1 = 10,         // [-] rate model (7) a1
    ModelA0 = 11,         // [-] rate model (7) a0
    IdentAmplitude = 12,  // [-] excitation amplitude in u units
    IdentUnit = 13,       // [s] duration of one unit of the excitation sequence
    IdentSequence = 14,   // [-] 0: 3-2-1-1, 1: doublet, 2: PRBS (7-bit)
    LinkTimeout = 15,     // [s] no valid frame for this long holds the motors safe; 0: off
    MixerScale = 16,      // [us] ESC pulse span for a command of 1.0
    EscMin = 17,          // [us] ESC pulse for motors stopped (the safe pulse)
    EscMax = 18,          // [us] largest ESC pulse ever sent
    EscArming = 19,       // [s] the ESCs see EscMin this long after start-up before Arm is accepted
    Count
};

struct ParamSpec {
    ParamId id;
    const char *name;
    const char *unit;
    float default_value;
    float min;
    float max;
    bool exclusive;  // range is (min, max) instead of [min, max]
    const char *description;
};

constexpr float kPiF = 3.14159265358979f;

inline constexpr ParamSpec kParamSpecs[] = {
    {ParamId::Kp, "kp", "1/rad", 0.1f, 0.0f, 10.0f, false, "proportional gain on e = r - y"},
    {ParamId::KdPD, "kd", "s/rad", 0.02f, 0.0f, 10.0f, false, "PD derivative gain on the gyro rate"},
    {ParamId::KduCNF, "kdu", "s/rad", 0.01f, 0.0f, 10.0f, false, "CNF undamped derivative gain"},
    {ParamId::KddCNF, "kdd", "s/rad", 0.1f, 0.0f, 10.0f, false, "CNF added (damped) derivative gain"},
    {ParamId::BetaCNF, "beta", "1/rad", 35.0f, 0.0f, 1000.0f, false, "CNF switching sharpness"},
    {ParamId::GammaCNF, "gamma", "rad", kPiF / 4, 0.0f, 2 * kPiF, false, "CNF switching error"},
    {ParamId::FilterP, "p", "-", 0.99f, 0.0f, 1.0f, true, "complementary filter coefficient"},
    {ParamId::Hover, "hover", "-", 0.5f, 0.0f, 1.0f, false, "collective command vz"},
    {ParamId::ObserverHz, "observer_hz", "Hz", 20.0f, 0.0f, 100.0f, true, "observer Q bandwidth omega_Q (< Nyquist)"},
    {ParamId::ModelB0, "model_b0", "rad/s", 0.0231f, 0.0f, 10.0f, true, "rate model (7) numerator b0"},
    {ParamId::ModelA1, "model_a1", "-", -1.9776f, -2.0f, 0.0f, false, "rate model (7) a1"},
    {ParamId::ModelA0, "model_a0", "-", 0.9778f, 0.0f, 1.0f, false, "rate model (7) a0"},
    {ParamId::IdentAmplitude, "ident_amplitude", "-", 0.005f, 0.0f, 0.5f, false, "excitation amplitude (u units)"},
    {ParamId::IdentUnit, "ident_unit_s", "s", 0.2f, 0.005f, 10.0f, false, "one unit of the excitation sequence"},
    {ParamId::IdentSequence, "ident_sequence", "-", 0.0f, 0.0f, 2.0f, false, "0: 3-2-1-1, 1: doublet, 2: PRBS"},
    {ParamId::LinkTimeout, "link_timeout_s", "s", 0.5f, 0.0f, 60.0f, false, "link silence that holds the motors safe; 0: off"},
    {ParamId::MixerScale, "mixer_scale_us", "us", 1000.0f, 100.0f, 1000.0f, false, "ESC pulse span for a command of 1.0"},
    {ParamId::EscMin, "esc_min_us", "us", 1000.0f, 900.0f, 1200.0f, false, "ESC pulse with the motors stopped (safe)"},
    {ParamId::EscMax, "esc_max_us", "us", 2000.0f, 1500.0f, 2100.0f, false, "largest ESC pulse ever sent"},
    {ParamId::EscArming, "esc_arming_s", "s", 1.0f, 0.0f, 10.0f, false, "ESCs see esc_min this long before Arm is accepted"},
};
constexpr unsigned kParamCount = static_cast<unsigned>(ParamId::Count);
static_assert(sizeof kParamSpecs / sizeof kParamSpecs[0] == kParamCount, "one table entry per ParamId");

// The entry for an id (nullptr for an unknown one); ids are the table's indices.
inline const ParamSpec *param_spec(uint8_t id) { return id < kParamCount ? &kParamSpecs[id] : nullptr; }
inline const ParamSpec *param_spec(const char *name) {
    for (const ParamSpec &s : kParamSpecs)
        if (strcmp(s.name, name) == 0) return &s;
    return nullptr;
}
inline bool param_in_range(const ParamSpec &s, float v) {
    return s.exclusive ? (v > s.min && v < s.max) : (v >= s.min && v <= s.max);
}

}  // namespace hlink
