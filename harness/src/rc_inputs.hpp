// SPDX-License-Identifier: MIT
// A case's RC receiver inputs (`inputs: - {at_s, rc: sbus|crsf|ppm|pwm, ...}`): the channel
// values from the case (a constant, a stick shape, or the case's reference mapped onto a
// channel), sampled at each frame's start, and what the receiver puts on its wire: SBUS or
// CRSF frames for a USART's RX (hil/rc_frames.hpp), a PPM pulse train on a pin, one PWM
// pulse a frame per channel pin. case_inputs.cpp reads the entry's pins and port.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "case_file.hpp"
#include "yaml_reader.hpp"

namespace hil {

constexpr unsigned kMaxRcFrames = 100000;  // one RC input's frames a run
constexpr double kPpmMark_us = 400;        // PPM: each channel's mark (the pin high), then low until the next
constexpr double kPpmMinSync_us = 3000;    // PPM: the low time after the last mark that marks a frame's end
constexpr unsigned kPpmChannels = 8;

struct RcProtocolSpec {
    const char *name;
    bool serial;             // on a USART's RX (sbus, crsf) or on pins (ppm, pwm)
    double default_interval_ms, min_interval_ms;
    unsigned channels;       // how many it carries (pwm: one a pin)
};
const RcProtocolSpec *find_rc_protocol(const std::string &name);

// Where one channel's value comes from.
struct RcChannel {
    enum class Kind { constant, points, reference } kind = Kind::constant;
    double us = 1500;                                // constant
    std::vector<std::pair<double, double>> points;   // (t_s, us): linear between, held outside
    double lo_rad = 0, hi_rad = 0;                   // reference: lo_rad at 1000 us, hi_rad at 2000 us
};

// Reads `channels` of an rc entry: a mapping channel number (1..count) -> us, {points: [[t_s,
// us], ...]} or {reference: {range_rad: [lo, hi]}}; a channel not given is 1500 us.
std::vector<RcChannel> load_rc_channels(const Reader &r, const YAML::Node &n, unsigned count, const Case &c);
// The channel's value at t_s, in microseconds.
double rc_channel_us(const RcChannel &ch, double t_s, const Case &c);

// The frames' start times from start_ns, one every interval_ns, before stop_ns.
std::vector<int64_t> rc_frame_times(int64_t start_ns, int64_t stop_ns, int64_t interval_ns);
// The bytes of one SBUS or CRSF frame with the channels' values at t_s.
// SBUS's flags byte: `sbus_flags` (rc::kSbusFailsafe ...); CRSF has none.
std::vector<uint8_t> rc_serial_frame(const std::string &protocol, const std::vector<RcChannel> &channels, double t_s, const Case &c,
                                     uint8_t sbus_flags = 0);
// The PPM train's edges (rising, falling, ...): each frame 9 marks, channel k the time from mark k's rising edge to mark k+1's.
std::vector<int64_t> rc_ppm_edges(const std::vector<RcChannel> &channels, const std::vector<int64_t> &frames, const Case &c);
// One PWM channel pin's edges: a pulse of the channel's width at each frame's start.
std::vector<int64_t> rc_pwm_edges(const RcChannel &channel, const std::vector<int64_t> &frames, const Case &c);

// The rc keys, for docs/CASES.md.
std::string rc_schema_markdown();

}  // namespace hil
