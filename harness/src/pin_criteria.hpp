// SPDX-License-Identifier: MIT
// Criteria on pins, so that a firmware's LED or debug pin can gate a release:
//   criteria:
//     pins:
//       ld3_red: {from_s: 1, toggle_interval_ms: {min: 99, max: 101}, level_at: [{t_s: 0.5, is: 1}]}
//     latency:
//       loop: {from: event:gyro_read, to: debug1, to_edge: rising, latency_us: {max: 200}}
// A pin is named as the board names it (its LEDs, buttons, debug pins, escN, link_tx ...) or
// by itself (PC6). Each limit becomes an ordinary criterion on metrics.json (an interval's
// min and max: every interval in the window within the limits).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "case_file.hpp"
#include "evaluate.hpp"

namespace hil {

// criteria.pins and criteria.latency into c.pin_criteria, c.latency_criteria and c.criteria
// (after the board and duration_s); errors name the file, line and key.
void load_pin_criteria(const Reader &r, const YAML::Node &pins, Case &c);
void load_latency_criteria(const Reader &r, const YAML::Node &latency, Case &c);
// trace_pins: [NAME, ...] into c.trace_pins (after the board).
void load_trace_pins(const Reader &r, const YAML::Node &list, Case &c);
// metrics.json's "pins" (every pin the run drove, over the whole run, by its board name;
// each pin criterion's key over its window) and "latency" (each latency criterion).
nlohmann::json pin_metrics(const std::vector<Event> &events, const Case &c);
// The event kinds pin_metrics reads.
std::vector<std::string> pin_metric_event_kinds(const Case &c);
// docs/CASES.md's section.
std::string pin_criteria_schema_markdown();

}  // namespace hil
