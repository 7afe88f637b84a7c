// SPDX-License-Identifier: MIT
// ESC protocols as an ESC reads them at its signal pin, decoded from the waveform changes a
// timer channel reports (Stm32f0Tim::on_wave: period and high time, from the moment they
// change): the analogue pulse protocols (servo PWM 1000-2000 us, OneShot125 125-250 us,
// OneShot42 42-84 us, Multishot 5-25 us) by their pulse width, and DShot150/300/600 by its
// bits. Each decoder is a small object, testable alone on a sequence of timed waves.
//
// DShot, as the flight-controller projects publish it (Betaflight's dshot.c and
// drivers/dshot_dpwm; the "DShot - the missing handbook" write-up of it): a frame is 16
// bits, most significant first: an 11-bit value (0: disarmed, motor stop; 1-47: commands;
// 48-2047: throttle 0-100 %), the telemetry-request bit, and a 4-bit checksum
// CRC = (v ^ v >> 4 ^ v >> 8) & 0xF over the 12 bits v = value << 1 | telemetry. Each bit
// is one bit time, 1 / (150, 300, 600 kbit/s) = 6.67, 3.33, 1.67 us; a 1 is high for
// 75 % of it and a 0 for 37.5 %; a frame ends with the line low (the gap before the next).
// Bidirectional (inverted) DShot is not modelled: an idle-high line decodes as no frame.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hil/plant.hpp"
#include "hil/stm32f0_tim.hpp"

namespace hil {

enum class EscProtocol { pwm, oneshot125, oneshot42, multishot, dshot150, dshot300, dshot600 };

struct EscProtocolSpec {
    EscProtocol protocol;
    const char *name;        // the board file's word
    const char *meaning;     // for docs/BOARDS.md
    double min_pulse_s = 0;  // analogue: the pulse of zero throttle ...
    double max_pulse_s = 0;  // ... and of full throttle
    double bit_rate_hz = 0;  // DShot: bits per second; 0: an analogue protocol
    bool dshot() const { return bit_rate_hz > 0; }
    double bit_s() const { return 1.0 / bit_rate_hz; }
};

// Every protocol, in the board file's order.
const std::vector<EscProtocolSpec> &esc_protocols();
const EscProtocolSpec *find_esc_protocol(const std::string &name);
const EscProtocolSpec &esc_protocol_spec(EscProtocol p);
std::string esc_protocol_names();  // "pwm, oneshot125, ..." for messages

// ---- DShot frames ----
constexpr unsigned kDshotFrameBits = 16;
constexpr unsigned kDshotMaxValue = 2047;
constexpr unsigned kDshotFirstThrottle = 48;  // 1-47 are commands, 0 is disarmed
constexpr double kDshotOneDuty = 0.75;
constexpr double kDshotZeroDuty = 0.375;
// Tolerances of the decoder (ours; the ESC firmwares measure bits with their own timers and
// publish no figure): a bit's period within 10 % of the bit time, a duty within 12.5 points
// of 37.5 % or 75 % (the two never overlap: 50 % and 62.5 % bound them), and a bit lasting a
// whole number of periods within a quarter period (a wave changed mid-bit is no bit).
constexpr double kDshotBitTimeTolerance = 0.10;
constexpr double kDshotDutyTolerance = 0.125;
constexpr double kDshotWholePeriodTolerance = 0.25;

// The 4-bit checksum of the 12 bits value << 1 | telemetry.
constexpr unsigned dshot_crc(unsigned twelve_bits) { return (twelve_bits ^ (twelve_bits >> 4) ^ (twelve_bits >> 8)) & 0xFu; }
constexpr uint16_t dshot_frame(unsigned value, bool telemetry) {
    const unsigned v = ((value & kDshotMaxValue) << 1) | (telemetry ? 1u : 0u);
    return static_cast<uint16_t>((v << 4) | dshot_crc(v));
}

// What an ESC makes of its input: a normalised throttle in [0, 1] (0 also for disarmed and
// DShot commands), or no signal.
struct EscCommand {
    bool signal = false;
    double throttle = 0;
};

// A decoded DShot frame or a frame that could not be decoded.
struct DshotFrame {
    Time t = 0;            // when the frame ended (the line went low for the gap)
    bool ok = false;
    uint16_t bits = 0;     // the frame as received (ok: all 16 bits)
    unsigned value = 0;    // 11-bit value
    bool telemetry = false;
    std::string error;     // !ok: why (bit count, bit time, duty, CRC)
    bool command() const { return value > 0 && value < kDshotFirstThrottle; }
    double throttle() const {  // normalised: 0 for disarmed and commands
        return value >= kDshotFirstThrottle ? static_cast<double>(value - kDshotFirstThrottle) / (kDshotMaxValue - kDshotFirstThrottle) : 0.0;
    }
};

// The analogue protocols: the pulse width of the current wave is the command. A wave whose
// period is not a signal the ESC takes (stopped, or slower than signal_loss_s) is none.
class AnalogEscDecoder {
public:
    AnalogEscDecoder(EscProtocol p, double signal_loss_s);
    EscCommand on_wave(const PwmWave &w);
    EscCommand command() const { return command_; }
    // The throttle of a pulse, unclamped (the ESC clamps it to [0, 1]).
    double throttle_of(double high_s) const;

private:
    const EscProtocolSpec &spec_;
    double signal_loss_s_;
    EscCommand command_;
};

// DShot: bits from the periods between waveform changes (the timer reports a change only
// when the period or the high time changes, so a run of equal bits is one wave lasting that
// many periods), a frame at each fall of the line to low (high time 0, or the timer stopped).
// The ESC holds the last good frame's command, and after hold_s without a good frame it has
// no signal (the motor stops).
class DshotDecoder {
public:
    DshotDecoder(EscProtocol p, double hold_s);
    // A waveform change at t; returns the frame it ended, if it ended one.
    std::optional<DshotFrame> on_wave(Time t, const PwmWave &w);
    // The ESC's command now: the last good frame's, until expire() finds it too old.
    EscCommand command() const { return {good_, good_ ? throttle_ : 0.0}; }
    // At t: the last good frame held longer than hold_s is dropped (no signal). Every
    // on_wave() expires first; the owner calls it at hold_until() too.
    void expire(Time t);
    // When the last good command times out (kNever: no good frame held).
    Time hold_until() const { return good_ ? last_good_ + hold_ns_ : kNever; }
    uint64_t frames() const { return frames_; }
    uint64_t errors() const { return errors_; }

private:
    void bits_of(Time until);
    DshotFrame finish(Time t);

    const EscProtocolSpec &spec_;
    Time hold_ns_;
    PwmWave wave_;       // the wave since since_
    Time since_ = 0;
    bool have_wave_ = false;
    unsigned count_ = 0;      // bits of the frame so far
    uint32_t bits_ = 0;
    std::string error_;       // the first thing wrong with the frame so far
    bool good_ = false;
    Time last_good_ = 0;
    double throttle_ = 0;
    uint64_t frames_ = 0, errors_ = 0;
};

// One ESC input as the board wires it: its pin's waves through its protocol's decoder, and
// the wave the plant takes. The plant's ESC model reads servo pulses in the rig's ESC range
// (esc_min_pulse_s .. esc_max_pulse_s, signal loss below esc_min_rate_hz); that is the one
// place the other protocols' commands become such a pulse: throttle 0 the rig's minimum
// pulse, 1 its maximum. servo PWM reaches the plant as the pin has it.
class EscInput {
public:
    EscInput(const std::string &protocol, const RigParams &rig);
    const EscProtocolSpec &spec() const { return spec_; }
    bool dshot() const { return spec_.dshot(); }
    // A waveform change at the pin (PwmWave{} while the pin is not the timer's): the DShot
    // frame it ended, if any. Expires the held DShot command first.
    std::optional<DshotFrame> on_wave(Time t, const PwmWave &pin);
    void expire(Time t);
    Time hold_until() const { return dshot_ ? dshot_->hold_until() : kNever; }
    EscCommand command() const;
    // What the plant takes, given the pin's wave now.
    PwmWave plant_wave(const PwmWave &pin) const;
    // The signal-loss time of the rig's ESC (1 / esc_min_rate_hz): the longest pulse train
    // period it takes, and how long it holds a DShot command without a good frame.
    double hold_s() const { return hold_s_; }

private:
    const EscProtocolSpec &spec_;
    RigParams rig_;
    double hold_s_;
    std::optional<AnalogEscDecoder> analog_;
    std::optional<DshotDecoder> dshot_;
};

// The event log's words for a frame and an analogue command ("motor 1 dshot300 throttle
// 1046 telemetry 0", "motor 2 oneshot125 pulse 187.500 us throttle 0.500").
std::string dshot_frame_text(unsigned motor, const EscProtocolSpec &p, const DshotFrame &f);
std::string analog_command_text(unsigned motor, const EscProtocolSpec &p, const PwmWave &w, const EscCommand &c);

}  // namespace hil
