// SPDX-License-Identifier: MIT
// Evaluation: a pure function of the bundle (trace.csv, events.tsv,
// status.json) and the case's criteria -> metrics.json, verdict.json, junit.xml.
#pragma once
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "case_file.hpp"

namespace hil {

constexpr double kLoopPeriodS = 0.005;  // the controller's period T (controller.md)

// Every byte the firmware sent on the link USART (uartN_tx.tsv), with the end of its stop bit.
struct UartByte {
    int64_t end_ns;
    uint8_t value;
};
// A metric by its dotted name (deadline.missed_periods, firmware.param.kp), or nullptr.
const nlohmann::json *lookup_metric(const nlohmann::json &metrics, const std::string &dotted);
// Response and timing metrics of a finished run.
nlohmann::json compute_metrics(const std::string &bundle_dir, const Case &c);
struct Verdict {
    bool pass = false;
    nlohmann::json json;
};
// Writes metrics.json, verdict.json and junit.xml; returns the verdict.
Verdict evaluate_bundle(const std::string &bundle_dir, const Case &c);
// Why a bundle cannot be judged: its run did not complete (no status.json: the emulator
// died or was killed at the wall-time limit; or it ended before the case's duration), or
// a recording is not a regular file within the case's cap. Empty if it can be.
std::string unjudgeable_bundle(const std::string &bundle_dir, const Case &c);
// A harness error still leaves a verdict and a JUnit file naming the cause.
void write_error_verdict(const std::string &bundle_dir, const Case &c, const std::string &error);

// The recordings of a bundle, as the evaluation reads them.
struct Trace {
    std::map<std::string, std::vector<double>> col;  // trace.csv by column name
    size_t rows = 0;
};
Trace read_trace(const std::string &path);  // throws InputError if missing
struct Event {
    int64_t t_ns;
    std::string kind, detail;
};
// Each criterion against the metrics, the console USART's text (console) and the event log (events).
Verdict judge(const nlohmann::json &metrics, const std::vector<UartByte> &console, const std::vector<Event> &events,
              const Case &c);
// Sorted by time; empty if missing. With `kinds`, only events of those kinds (the timing
// metrics need three of dozens, and the log has tens of thousands of lines a run).
std::vector<Event> read_events(const std::string &path, const std::vector<std::string> &kinds = {});
// The kinds the pin timing (period_latencies_us, the deadline metrics) reads.
const std::vector<std::string> &timing_event_kinds();
std::vector<UartByte> read_uart(const std::string &path);  // empty if missing
// Those bytes as text (non-printable as '.'), only the ones that ended in [from_s, to_s].
std::string console_text(const std::vector<UartByte> &bytes, double from_s = 0, double to_s = 1e300);
// Sample-to-actuation latency of every period, from what the pins saw.
std::vector<double> period_latencies_us(const std::vector<Event> &events);

}  // namespace hil
