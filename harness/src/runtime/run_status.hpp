// SPDX-License-Identifier: MIT
// status.json: how the run ended and what it counted, for the verdict (evaluate.cpp reads
// it into metrics.json) and for whoever looks into the bundle.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil/periph.hpp"

namespace hil {

struct RunStatus {
    std::string ended;  // "duration", "emulator exit"
    Time virtual_ns = 0;
    uint64_t bus_accesses = 0, bus_writes = 0;
    uint64_t unmodelled_accesses = 0, guest_errors = 0;
    uint64_t debugger_accesses = 0;
    nlohmann::ordered_json findings;  // FindingReport::json()
    uint64_t resets = 0, watchdog_resets = 0;
    uint64_t timer_callbacks = 0;
    uint64_t guest_instructions = 0, guest_sleeps = 0;
    uint64_t irq_raises = 0;
    uint32_t telemetry_frames = 0, boot_frames = 0, link_frames_dropped = 0;
    std::vector<std::string> capped;  // the recorded files that reached their cap
    nlohmann::ordered_json firmware;  // FirmwareReports::json()
};

nlohmann::ordered_json to_json(const RunStatus &s);
// The file's text, indented: one key a line.
std::string status_text(const RunStatus &s);
// Writes status_text to path; false if the file cannot be written.
bool write_status(const std::string &path, const RunStatus &s);

}  // namespace hil
