// SPDX-License-Identifier: MIT
// ESC protocol decoders (esc_protocol.hpp).
#include "esc_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hil {

namespace {
constexpr double kUs = 1e-6;
constexpr double kNsPerSecond = 1e9;

std::string percent(double fraction) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f %%", fraction * 100.0);
    return b;
}
std::string micros(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f us", s / kUs);
    return b;
}
bool line_low(const PwmWave &w) { return w.period_s <= 0 || w.high_s <= 0; }
}  // namespace

const std::vector<EscProtocolSpec> &esc_protocols() {
    static const std::vector<EscProtocolSpec> list = {
        {EscProtocol::pwm, "pwm", "servo PWM, 1000-2000 us", 1000 * kUs, 2000 * kUs, 0},
        {EscProtocol::oneshot125, "oneshot125", "OneShot125, 125-250 us", 125 * kUs, 250 * kUs, 0},
        {EscProtocol::oneshot42, "oneshot42", "OneShot42, 42-84 us", 42 * kUs, 84 * kUs, 0},
        {EscProtocol::multishot, "multishot", "Multishot, 5-25 us", 5 * kUs, 25 * kUs, 0},
        {EscProtocol::dshot150, "dshot150", "DShot150, 16-bit frames of 6.67 us bits", 0, 0, 150e3},
        {EscProtocol::dshot300, "dshot300", "DShot300, 16-bit frames of 3.33 us bits", 0, 0, 300e3},
        {EscProtocol::dshot600, "dshot600", "DShot600, 16-bit frames of 1.67 us bits", 0, 0, 600e3},
    };
    return list;
}

const EscProtocolSpec *find_esc_protocol(const std::string &name) {
    for (const auto &p : esc_protocols())
        if (name == p.name) return &p;
    return nullptr;
}

const EscProtocolSpec &esc_protocol_spec(EscProtocol p) {
    for (const auto &s : esc_protocols())
        if (s.protocol == p) return s;
    return esc_protocols().front();
}

std::string esc_protocol_names() {
    std::string s;
    for (const auto &p : esc_protocols()) s += (s.empty() ? "" : ", ") + std::string(p.name);
    return s;
}

// ---- analogue ----

AnalogEscDecoder::AnalogEscDecoder(EscProtocol p, double signal_loss_s) : spec_(esc_protocol_spec(p)), signal_loss_s_(signal_loss_s) {}

double AnalogEscDecoder::throttle_of(double high_s) const {
    return (high_s - spec_.min_pulse_s) / (spec_.max_pulse_s - spec_.min_pulse_s);
}

EscCommand AnalogEscDecoder::on_wave(const PwmWave &w) {
    // A pulse needs a rising and a falling edge in each period; a train slower than the
    // ESC's signal-loss time is no signal.
    const bool pulse = w.period_s > 0 && w.period_s <= signal_loss_s_ && w.high_s > 0 && w.high_s < w.period_s;
    const double c = pulse ? throttle_of(w.high_s) : 0.0;
    command_ = {pulse, c < 0 ? 0.0 : (c > 1 ? 1.0 : c)};
    return command_;
}

// ---- DShot ----

DshotDecoder::DshotDecoder(EscProtocol p, double hold_s)
    : spec_(esc_protocol_spec(p)), hold_ns_(static_cast<Time>(std::llround(hold_s * kNsPerSecond))) {}

void DshotDecoder::expire(Time t) {
    if (good_ && t - last_good_ > hold_ns_) good_ = false;
}

// The bits the wave held since since_ put on the line until `until`: one per period.
void DshotDecoder::bits_of(Time until) {
    if (!have_wave_ || line_low(wave_)) return;
    const double periods = static_cast<double>(until - since_) / kNsPerSecond / wave_.period_s;
    const double whole = std::round(periods);
    const auto fail = [this](const std::string &why) {
        if (error_.empty()) error_ = why;
    };
    if (whole < 1 || std::fabs(periods - whole) > kDshotWholePeriodTolerance)
        fail("bit " + std::to_string(count_ + 1) + " lasted " + micros(static_cast<double>(until - since_) / kNsPerSecond) +
             ", not a whole number of " + micros(wave_.period_s) + " bits");
    if (std::fabs(wave_.period_s - spec_.bit_s()) > kDshotBitTimeTolerance * spec_.bit_s())
        fail("bit time " + micros(wave_.period_s) + ", not " + spec_.name + "'s " + micros(spec_.bit_s()) + " +-" +
             percent(kDshotBitTimeTolerance));
    const double duty = wave_.high_s / wave_.period_s;
    const bool one = std::fabs(duty - kDshotOneDuty) <= kDshotDutyTolerance;
    const bool zero = std::fabs(duty - kDshotZeroDuty) <= kDshotDutyTolerance;
    if (!one && !zero)
        fail("bit " + std::to_string(count_ + 1) + " high " + percent(duty) + " of its time, neither a 0 (" +
             percent(kDshotZeroDuty) + ") nor a 1 (" + percent(kDshotOneDuty) + ")");
    // Bounded: a line left toggling without a gap counts on, its bits no longer kept.
    uint64_t n = whole < 1 ? 1 : static_cast<uint64_t>(std::min(whole, 1e9));
    for (; n > 0 && count_ <= kDshotFrameBits; --n, ++count_) bits_ = (bits_ << 1) | (one ? 1u : 0u);
    count_ = static_cast<unsigned>(std::min<uint64_t>(count_ + n, 1u << 30));
}

DshotFrame DshotDecoder::finish(Time t) {
    DshotFrame f;
    f.t = t;
    f.bits = static_cast<uint16_t>(bits_ & 0xFFFFu);
    if (error_.empty() && count_ != kDshotFrameBits)
        error_ = std::to_string(count_) + (count_ > kDshotFrameBits ? " or more" : "") + " bits before the gap, not 16";
    if (error_.empty()) {
        const unsigned received = f.bits & 0xFu, expected = dshot_crc(f.bits >> 4);
        if (received != expected) {
            char b[96];
            std::snprintf(b, sizeof b, "CRC 0x%X, expected 0x%X (frame 0x%04X)", received, expected, f.bits);
            error_ = b;
        }
    }
    f.ok = error_.empty();
    f.error = error_;
    f.value = f.bits >> 5;
    f.telemetry = ((f.bits >> 4) & 1u) != 0;
    if (f.ok) {
        ++frames_;
        good_ = true;
        last_good_ = t;
        throttle_ = f.throttle();
    } else {
        ++errors_;
    }
    count_ = 0;
    bits_ = 0;
    error_.clear();
    return f;
}

std::optional<DshotFrame> DshotDecoder::on_wave(Time t, const PwmWave &w) {
    expire(t);
    bits_of(t);
    std::optional<DshotFrame> out;
    if (line_low(w) && (count_ > 0 || !error_.empty())) out = finish(t);
    wave_ = w;
    since_ = t;
    have_wave_ = true;
    return out;
}

// ---- an ESC input ----

EscInput::EscInput(const std::string &protocol, const RigParams &rig)
    : spec_(find_esc_protocol(protocol) ? *find_esc_protocol(protocol) : esc_protocols().front()), rig_(rig),
      hold_s_(1.0 / rig.esc_min_rate_hz) {
    if (spec_.dshot()) dshot_.emplace(spec_.protocol, hold_s_);
    else analog_.emplace(spec_.protocol, hold_s_);
}

std::optional<DshotFrame> EscInput::on_wave(Time t, const PwmWave &pin) {
    if (dshot_) return dshot_->on_wave(t, pin);
    analog_->on_wave(pin);
    return std::nullopt;
}

void EscInput::expire(Time t) {
    if (dshot_) dshot_->expire(t);
}

EscCommand EscInput::command() const { return dshot_ ? dshot_->command() : analog_->command(); }

PwmWave EscInput::plant_wave(const PwmWave &pin) const {
    if (spec_.protocol == EscProtocol::pwm) return pin;
    const EscCommand c = command();
    if (!c.signal) return PwmWave{};
    PwmWave w;
    // The period: the longest the rig's ESC takes as a signal (the decoder has judged it).
    w.period_s = hold_s_;
    w.high_s = rig_.esc_min_pulse_s + c.throttle * (rig_.esc_max_pulse_s - rig_.esc_min_pulse_s);
    return w;
}

std::string dshot_frame_text(unsigned motor, const EscProtocolSpec &p, const DshotFrame &f) {
    const std::string head = "motor " + std::to_string(motor) + " " + p.name + " ";
    const std::string tail = " telemetry " + std::string(f.telemetry ? "1" : "0");
    if (f.value == 0) return head + "disarmed" + tail;
    if (f.command()) return head + "command " + std::to_string(f.value) + tail;
    return head + "throttle " + std::to_string(f.value) + tail;
}

std::string analog_command_text(unsigned motor, const EscProtocolSpec &p, const PwmWave &w, const EscCommand &c) {
    char b[128];
    if (!c.signal) std::snprintf(b, sizeof b, "motor %u %s no signal", motor, p.name);
    else std::snprintf(b, sizeof b, "motor %u %s pulse %.3f us throttle %.3f", motor, p.name, w.high_s / kUs, c.throttle);
    return b;
}

}  // namespace hil
