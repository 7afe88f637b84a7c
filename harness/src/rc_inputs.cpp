// SPDX-License-Identifier: MIT
// A case's RC receiver inputs (rc_inputs.hpp).
#include "rc_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hil/rc_frames.hpp"

namespace hil {

namespace {
constexpr double kNsPerUs = 1000;
constexpr double kStickLow_us = 1000, kStickHigh_us = 2000;  // a reference range's ends

const std::vector<RcProtocolSpec> &protocols() {
    // Minimum intervals: SBUS 25 bytes x 12 bits at 100 kbaud (3 ms) and a gap; CRSF 26 x 10 bits at
    // 420 kbaud (0.62 ms) and a gap; PPM 8 channels at their longest and the sync gap; PWM the longest pulse.
    static const std::vector<RcProtocolSpec> p = {
        {"sbus", true, 7, 4, rc::kChannels},
        {"crsf", true, 4, 1, rc::kChannels},
        {"ppm", false, 22.5, (kPpmChannels * rc::kMaxUs + kPpmMark_us + kPpmMinSync_us) / 1000, kPpmChannels},
        {"pwm", false, 20, 5, 0},
    };
    return p;
}

double reference_at(const Case &c, double t_s) {
    double r = 0;  // the firmware's reference before the first set-point
    for (const auto &s : c.reference)
        if (s.at_s <= t_s) r = s.value_rad;
    return r;
}

std::string number_text(double v) {
    std::ostringstream o;
    o.precision(9);
    o << v;
    return o.str();
}
}  // namespace

const RcProtocolSpec *find_rc_protocol(const std::string &name) {
    for (const auto &p : protocols())
        if (name == p.name) return &p;
    return nullptr;
}

std::vector<RcChannel> load_rc_channels(const Reader &r, const YAML::Node &n, unsigned count, const Case &c) {
    std::vector<RcChannel> out(count);
    if (!n) return out;
    if (!n.IsMap()) r.fail(n, "'channels' is a mapping channel: value (1: 1500, 2: {points: [[0, 1000], [2, 2000]]}, 3: {reference: {range_rad: [-1, 1]}})");
    const auto us = [&](const YAML::Node &x, const char *what) { return r.number(x, what, rc::kMinUs, rc::kMaxUs); };
    for (const auto &kv : n) {
        const double k = r.number(kv.first, "channels", 1, count);
        if (k != std::floor(k)) r.fail(kv.first, "a channel is a whole number 1-" + std::to_string(count));
        RcChannel &ch = out[static_cast<size_t>(k) - 1];
        const YAML::Node v = kv.second;
        if (v.IsScalar()) {
            ch.us = us(v, "channel value (us)");
            continue;
        }
        r.only(v, "channel " + std::to_string(static_cast<int>(k)), {"points", "reference"});
        if (!!v["points"] == !!v["reference"]) r.fail(v, "a channel is a number (us), {points: [[t_s, us], ...]} or {reference: {range_rad: [lo, hi]}}");
        if (const YAML::Node p = v["points"]) {
            if (!p.IsSequence() || p.size() == 0 || p.size() > 1000) r.fail(p, "'points' is a list of 1 to 1000 [t_s, us] pairs");
            ch.kind = RcChannel::Kind::points;
            for (const auto &pt : p) {
                if (!pt.IsSequence() || pt.size() != 2) r.fail(pt, "a point is [t_s, us]");
                const double t = r.number(pt[0], "point time (s)", 0, c.duration_s);
                if (!ch.points.empty() && t < ch.points.back().first) r.fail(pt[0], "the points' times go forward (a repeated time is a step)");
                ch.points.push_back({t, us(pt[1], "point value (us)")});
            }
            continue;
        }
        const YAML::Node ref = v["reference"];
        r.only(ref, "reference", {"range_rad"});
        const YAML::Node range = ref["range_rad"];
        if (!range || !range.IsSequence() || range.size() != 2) r.fail(ref, "'reference' needs range_rad: [lo, hi] (the angles at 1000 and 2000 us)");
        ch.kind = RcChannel::Kind::reference;
        ch.lo_rad = r.number(range[0], "range_rad", -10, 10);
        ch.hi_rad = r.number(range[1], "range_rad", -10, 10);
        if (!(ch.hi_rad > ch.lo_rad)) r.fail(range, "range_rad is [lo, hi] with lo < hi");
        // Every set-point of the case's reference (and 0 before the first) on the stick.
        for (double value : [&] {
                 std::vector<double> v_all = {0.0};
                 for (const auto &s : c.reference) v_all.push_back(s.value_rad);
                 return v_all;
             }()) {
            if (value < ch.lo_rad || value > ch.hi_rad)
                r.fail(range, "the case's reference reaches " + number_text(value) + " rad, outside range_rad [" + number_text(ch.lo_rad) +
                                  ", " + number_text(ch.hi_rad) + "]");
        }
    }
    return out;
}

double rc_channel_us(const RcChannel &ch, double t_s, const Case &c) {
    switch (ch.kind) {
    case RcChannel::Kind::constant: return ch.us;
    case RcChannel::Kind::reference:
        return kStickLow_us + (reference_at(c, t_s) - ch.lo_rad) / (ch.hi_rad - ch.lo_rad) * (kStickHigh_us - kStickLow_us);
    case RcChannel::Kind::points: {
        const auto &p = ch.points;
        if (t_s < p.front().first) return p.front().second;
        for (size_t i = p.size(); i-- > 0;) {
            if (p[i].first > t_s) continue;
            if (i + 1 == p.size()) return p[i].second;
            const double span = p[i + 1].first - p[i].first;  // > 0: a repeated time is passed at its later point
            return p[i].second + (t_s - p[i].first) / span * (p[i + 1].second - p[i].second);
        }
        return p.front().second;
    }
    }
    return ch.us;
}

std::vector<int64_t> rc_frame_times(int64_t start_ns, int64_t stop_ns, int64_t interval_ns) {
    std::vector<int64_t> t;
    for (int64_t k = 0; start_ns + k * interval_ns < stop_ns; ++k) t.push_back(start_ns + k * interval_ns);
    return t;
}

std::vector<uint8_t> rc_serial_frame(const std::string &protocol, const std::vector<RcChannel> &channels, double t_s, const Case &c,
                                     uint8_t sbus_flags) {
    rc::Channels values{};
    for (size_t i = 0; i < rc::kChannels && i < channels.size(); ++i) values[i] = rc::value_from_us(rc_channel_us(channels[i], t_s, c));
    if (protocol == "sbus") {
        const auto f = rc::sbus_frame(values, sbus_flags);
        return {f.begin(), f.end()};
    }
    const auto f = rc::crsf_rc_frame(values);
    return {f.begin(), f.end()};
}

std::vector<int64_t> rc_ppm_edges(const std::vector<RcChannel> &channels, const std::vector<int64_t> &frames, const Case &c) {
    std::vector<int64_t> e;
    const int64_t mark = std::llround(kPpmMark_us * kNsPerUs);
    for (int64_t start : frames) {
        const double t_s = static_cast<double>(start) / 1e9;
        int64_t rise = start;
        for (size_t k = 0; k <= channels.size(); ++k) {
            e.push_back(rise);
            e.push_back(rise + mark);
            if (k < channels.size()) rise += std::llround(rc_channel_us(channels[k], t_s, c) * kNsPerUs);
        }
    }
    return e;
}

std::vector<int64_t> rc_pwm_edges(const RcChannel &channel, const std::vector<int64_t> &frames, const Case &c) {
    std::vector<int64_t> e;
    for (int64_t start : frames) {
        e.push_back(start);
        e.push_back(start + std::llround(rc_channel_us(channel, static_cast<double>(start) / 1e9, c) * kNsPerUs));
    }
    return e;
}

std::string rc_schema_markdown() {
    std::ostringstream o;
    o << "\n### RC receivers (`rc`)\n\n"
      << "An `rc` action is an RC receiver's output from `at_s` to `until_s` (default duration_s), one frame every "
         "`frame_interval_ms`, each frame carrying the channels' values at its start:\n\n"
      << "| rc | where | wire | channels | frame_interval_ms (default, least) |\n| --- | --- | --- | --- | --- |\n"
      << "| sbus | `usart` (its RX: the board's rc_input or serial_ports) | 25 bytes 0x0F, 16 x 11 bits LSB first, flags 0x00, 0x00; "
         "100000 baud 8E2, inverted line | 1-16 | 7, 4 |\n"
      << "| crsf | `usart` | 0xC8, 24, 0x16, 22 bytes of 16 x 11 bits, CRC-8 (poly 0xD5) over type and payload; 420000 baud 8N1 | 1-16 | 4, 1 |\n"
      << "| ppm | `pin` | 9 marks of " << kPpmMark_us << " us high, channel k from mark k's rising edge to mark k+1's, then low until the next frame | 1-8 | 22.5, "
      << number_text((kPpmChannels * rc::kMaxUs + kPpmMark_us + kPpmMinSync_us) / 1000) << " |\n"
      << "| pwm | `pins: [PIN, ...]` | on pin k, one pulse of channel k's width at each frame's start | 1-(pins) | 20, 5 |\n\n"
      << "`channels` maps a channel number to its value: microseconds (" << rc::kMinUs << "-" << rc::kMaxUs
      << "), `{points: [[t_s, us], ...]}` (a stick moved linearly between points, held before the first and after the last; "
         "a repeated time is a step), or `{reference: {range_rad: [lo, hi]}}`: the case's reference (the set-points the link "
         "would send) with lo at 1000 us and hi at 2000 us (every set-point within). A channel not given is 1500 us. SBUS and "
         "CRSF carry 11-bit values, us = 880 + 0.625 v (172 = 988 us, 992 = 1500 us, 1811 = 2012 us). SBUS `failsafe_s: [from, to]`: the frames "
         "starting in [from, to) carry the frame-lost and failsafe flags (a receiver that lost its transmitter). The action is one `input` "
         "event; the serial protocols take the USART's RX for themselves (no other bytes, no baud in serial_ports).\n";
    return o.str();
}

}  // namespace hil
