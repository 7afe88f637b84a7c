// SPDX-License-Identifier: MIT
// What the firmware sends on the link, decoded (firmware/link/link_protocol.hpp): its
// telemetry for the trace, its boot, parameter, save and crash reports as events, and what
// it said about itself for the criteria (status.json "firmware", metrics firmware.*).
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "../../../firmware/link/link_protocol.hpp"
#include "hil/periph.hpp"

namespace hil {

class FirmwareReports {
public:
    // before_telemetry: called at t before a telemetry frame replaces the last one (the trace
    // rows up to t are the previous frame's).
    FirmwareReports(EventSink &log, std::function<void(Time)> before_telemetry)
        : log_(log), before_telemetry_(std::move(before_telemetry)) {}
    void feed(Time t, uint8_t byte);  // a byte the firmware sent on the link's TX pin

    const hlink::Telemetry &telemetry() const { return telemetry_; }  // the last frame (zeros before the first)
    uint32_t telemetry_frames() const { return telemetry_frames_; }
    uint32_t boot_frames() const { return boot_frames_; }
    uint32_t frames_dropped() const { return parser_.dropped(); }
    nlohmann::ordered_json json() const;

private:
    // A frame's bytes come back to back; a gap this long means the sender stopped mid-frame.
    static constexpr Time kFrameGap_ns = 1'000'000;
    void on_frame(Time t, const hlink::Frame &f);

    EventSink &log_;
    std::function<void(Time)> before_telemetry_;
    hlink::Parser parser_;
    Time last_byte_ns_ = 0;
    hlink::Telemetry telemetry_{};
    uint32_t telemetry_frames_ = 0, boot_frames_ = 0;
    hlink::Boot boot_{};
    uint32_t fault_reports_ = 0;
    uint32_t max_work_us_ = 0;
    uint32_t min_stack_free_ = UINT32_MAX;
    std::vector<uint8_t> save_results_;
    std::map<std::string, float> params_;
};

// A float as "%.9g" names it (9 significant digits: enough for any float), read back as JSON
// reads that text: an integral value an integer (35, not 35.0), as status.json has always
// given it and metrics.json passes it on. JSON has no NaN: null.
nlohmann::ordered_json float_json(float v);

}  // namespace hil
