// SPDX-License-Identifier: MIT
// What the firmware sends on the link, decoded (firmware_reports.hpp).
#include "firmware_reports.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <nlohmann/json.hpp>

namespace hil {

void FirmwareReports::feed(Time t, uint8_t byte) {
    if (t - last_byte_ns_ > kFrameGap_ns) parser_.resync();
    last_byte_ns_ = t;
    hlink::Frame f;
    if (parser_.feed(byte, f)) on_frame(t, f);
}

void FirmwareReports::on_frame(Time t, const hlink::Frame &f) {
    char b[160];
    if (f.type == hlink::MsgType::Telemetry && f.len == sizeof(hlink::Telemetry)) {
        before_telemetry_(t);
        std::memcpy(&telemetry_, f.payload, sizeof telemetry_);
        ++telemetry_frames_;
        max_work_us_ = std::max<uint32_t>(max_work_us_, telemetry_.work_us);
        min_stack_free_ = std::min<uint32_t>(min_stack_free_, telemetry_.stack_free);
    } else if (f.type == hlink::MsgType::Boot && f.len == sizeof(hlink::Boot)) {
        ++boot_frames_;
        std::memcpy(&boot_, f.payload, sizeof boot_);
        std::snprintf(b, sizeof b, "protocol %u firmware %u faults 0x%04X reset_flags 0x%02X param_source %u", boot_.protocol,
                      boot_.firmware_version, boot_.faults, boot_.reset_flags, boot_.param_source);
        log_.event(t, "fw_boot", b);
    } else if (f.type == hlink::MsgType::Boot) {
        ++boot_frames_;
        log_.event(t, "fw_boot", "payload of " + std::to_string(f.len) + " bytes: not protocol 3");
    } else if (f.type == hlink::MsgType::ParamValue && f.len == sizeof(hlink::ParamValue)) {
        hlink::ParamValue v;
        std::memcpy(&v, f.payload, sizeof v);
        const hlink::ParamSpec *spec = hlink::param_spec(v.id);
        if (spec && v.known) params_[spec->name] = v.value;
        std::snprintf(b, sizeof b, "%s %.9g%s", spec ? spec->name : "?", static_cast<double>(v.value), v.known ? "" : " (unknown id)");
        log_.event(t, "fw_param", b);
    } else if (f.type == hlink::MsgType::ParamsSaved && f.len == sizeof(hlink::ParamsSaved)) {
        hlink::ParamsSaved saved;
        std::memcpy(&saved, f.payload, sizeof saved);
        save_results_.push_back(saved.result);
        std::snprintf(b, sizeof b, "result %u sequence %" PRIu32, saved.result, saved.sequence);
        log_.event(t, "fw_params_saved", b);
    } else if (f.type == hlink::MsgType::FaultReport && f.len == sizeof(hlink::FaultReport)) {
        hlink::FaultReport r;
        std::memcpy(&r, f.payload, sizeof r);
        ++fault_reports_;
        std::snprintf(b, sizeof b, "exception %" PRIu32 " pc 0x%08" PRIX32 " lr 0x%08" PRIX32 " xpsr 0x%08" PRIX32 " count %" PRIu32,
                      r.exception, r.pc, r.lr, r.xpsr, r.count);
        log_.event(t, "fw_fault_report", b);
    }
}

nlohmann::ordered_json FirmwareReports::json() const {
    nlohmann::ordered_json j = {{"boots", boot_frames_}, {"fault_reports", fault_reports_}};
    if (boot_frames_) {
        j["boot_faults"] = boot_.faults;
        j["boot_reset_flags"] = boot_.reset_flags;
        j["boot_param_source"] = boot_.param_source;
    }
    if (telemetry_frames_) {
        j["max_work_us"] = max_work_us_;
        j["min_stack_free_bytes"] = min_stack_free_;
        j["last_faults"] = telemetry_.faults;
    }
    if (!save_results_.empty()) {
        j["saves"] = save_results_.size();
        j["last_save_result"] = save_results_.back();
    }
    nlohmann::ordered_json params = nlohmann::ordered_json::object();
    for (const auto &[name, value] : params_) params[name] = float_json(value);
    j["param"] = std::move(params);
    return j;
}

nlohmann::ordered_json float_json(float v) {
    if (!std::isfinite(v)) return nullptr;
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
    return nlohmann::ordered_json::parse(b);
}

}  // namespace hil
