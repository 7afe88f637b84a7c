// SPDX-License-Identifier: MIT
// Evaluation: a pure function of the bundle (trace.csv, events.tsv, status.json, the link's
// bytes) and the case's criteria -> metrics and verdict. It writes nothing: the files made
// from them (metrics.json, verdict.json, junit.xml, the plots, report.html) are
// bundle_report.hpp's.
#pragma once
#include <cmath>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "case_file.hpp"
#include "control_period.hpp"

namespace hil {

constexpr double kLoopPeriodS = control_period::kPeriodSeconds;  // the controller's period T (controller.md)

// Every byte the firmware sent on the link USART (uartN_tx.tsv), with the end of its stop bit.
struct UartByte {
    int64_t end_ns;
    uint8_t value;
};
// A measured number as verdicts and pages print it: 6 significant digits.
std::string number_text(double v);
// A metric by its dotted name (deadline.missed_periods, firmware.param.kp), or nullptr.
const nlohmann::json *lookup_metric(const nlohmann::json &metrics, const std::string &dotted);
// Response and timing metrics of a finished run.
nlohmann::json compute_metrics(const std::string &bundle_dir, const Case &c);
struct Verdict {
    bool pass = false;
    nlohmann::json json;
};
// Why a bundle cannot be judged: its run did not complete (no status.json: the emulator
// died or was killed at the wall-time limit; or it ended before the case's duration), or
// a recording is not a regular file within the case's cap. Empty if it can be.
std::string unjudgeable_bundle(const std::string &bundle_dir, const Case &c);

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
// Open loop (mode identify): how well the observer's rate model, driven by the
// excitation alone (u applied + dhat, i.e. before the observer's correction), predicts
// the measured rate, per control period: 100 (1 - |y - ysim| / |y - mean y|).
struct ModelFit {
    std::vector<double> t, y, ysim, u;  // per period: time, measured rate, predicted rate, excitation
    double fit_pct = NAN;
};
ModelFit model_fit_series(const Trace &tr, const Case &c);

// Everything the bundle's judgement rests on, and what the plots draw.
struct Evaluation {
    nlohmann::json metrics;
    Verdict verdict;
    Trace trace;
    std::vector<double> latencies_us;  // sample to actuation, per period
    ModelFit fit;
    std::vector<UartByte> console;     // the link's bytes, when a criterion or console.txt needs them
    bool has_console_text = false;     // the bundle has console.txt (the run writes it)
};
Evaluation evaluate(const std::string &bundle_dir, const Case &c);

// Each criterion against the metrics, the console USART's text (console), the event log
// (events) and, for a console criterion naming a USART, that USART's bytes (ports, by number).
Verdict judge(const nlohmann::json &metrics, const std::vector<UartByte> &console, const std::vector<Event> &events,
              const Case &c, const std::map<unsigned, std::vector<UartByte>> &ports = {});
// The case's coverage criteria against the bundle's coverage.json, appended to the verdict.
void judge_recorded_coverage(const std::string &bundle_dir, const Case &c, Verdict &v);
// Sorted by time; empty if missing. With `kinds`, only events of those kinds (the timing
// metrics need three of dozens, and the log has tens of thousands of lines a run), and then
// without their details unless asked.
std::vector<Event> read_events(const std::string &path, const std::vector<std::string> &kinds = {}, bool details = false);
// The kinds the pin timing (period_latencies_us, the deadline metrics) reads.
const std::vector<std::string> &timing_event_kinds();
std::vector<UartByte> read_uart(const std::string &path);  // empty if missing
// Those bytes as text (non-printable as '.'), only the ones that ended in [from_s, to_s].
std::string console_text(const std::vector<UartByte> &bytes, double from_s = 0, double to_s = 1e300);
// Sample-to-actuation latency of every period, from what the pins saw.
std::vector<double> period_latencies_us(const std::vector<Event> &events);

}  // namespace hil
