// SPDX-License-Identifier: MIT
// Evaluation, pure (evaluate.hpp): it reads the bundle and writes nothing.
// Response metrics (rise 10-90 %, overshoot, 2 % and 5 % settling, steady-state
// error, IAE, peak command) from the trace; deadline metrics from what the
// bench saw at the pins (gyro sample read on I2C -> CCR written -> update
// event loading it onto the ESC pins), never from the firmware's own word.
#include "evaluate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <utility>

#include "link_protocol.hpp"
#include "pattern.hpp"
#include "pin_criteria.hpp"

namespace hil {
using nlohmann::json;

namespace {


// Calls each(line) for every line of the file at `path`, without its newline, the header
// first, and a last line without a newline too (the emulator may have died mid-write).
// Read in 256 KiB pieces into one buffer: on this kind of VM every fresh page of memory
// is a costly fault. False if the file cannot be opened.
template <typename Each>
bool for_each_line(const std::string &path, Each &&each) {
    std::FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    std::vector<char> buf(1 << 18);
    size_t held = 0;  // the start of a line not yet ended, moved to the front
    for (;;) {
        if (held == buf.size()) buf.resize(2 * buf.size());  // a line longer than the buffer
        const size_t n = std::fread(buf.data() + held, 1, buf.size() - held, f);
        const size_t total = held + n;
        size_t from = 0;
        while (const void *nl = std::memchr(buf.data() + from, '\n', total - from)) {
            const size_t end = static_cast<size_t>(static_cast<const char *>(nl) - buf.data());
            each(std::string_view(buf.data() + from, end - from));
            from = end + 1;
        }
        if (n == 0) {
            if (from < total) each(std::string_view(buf.data() + from, total - from));
            break;
        }
        std::memmove(buf.data(), buf.data() + from, total - from);
        held = total - from;
    }
    std::fclose(f);
    return true;
}

// Lines a recording of `path` holds at most, from its size and its shortest line: enough
// to reserve the vectors it is read into once.
size_t lines_at_most(const std::string &path, size_t shortest_line) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    return ec ? 0 : static_cast<size_t>(size / shortest_line) + 1;
}

}  // namespace

Trace read_trace(const std::string &path) {
    Trace t;
    std::vector<std::vector<double> *> cols;
    bool header = true, torn = false;
    const bool found = for_each_line(path, [&](std::string_view line) {
        if (header) {
            header = false;
            for (size_t from = 0; !line.empty() && from <= line.size();) {
                const size_t comma = std::min(line.find(',', from), line.size());
                cols.push_back(&t.col[std::string(line.substr(from, comma - from))]);
                from = comma + 1;
            }
            // A row is at least "d," a column.
            const size_t rows = lines_at_most(path, 2 * std::max<size_t>(cols.size(), 1));
            for (auto *c : cols) c->reserve(rows);
            return;
        }
        if (torn) return;
        const char *p = line.data(), *const end = line.data() + line.size();
        size_t i = 0;
        for (; i < cols.size(); ++i) {
            double v = 0;
            const auto r = std::from_chars(p, end, v);
            if (r.ec != std::errc()) break;
            cols[i]->push_back(v);
            p = r.ptr != end && *r.ptr == ',' ? r.ptr + 1 : r.ptr;
        }
        if (i != cols.size()) torn = true;  // a torn last line if the emulator died mid-write
        else ++t.rows;
    });
    if (!found) throw InputError(path + ": missing (the emulator did not record a trace)");
    for (auto &kv : t.col) kv.second.resize(t.rows);
    return t;
}

std::vector<UartByte> read_uart(const std::string &path) {
    std::vector<UartByte> bytes;
    bytes.reserve(lines_at_most(path, 7));  // "t\tHH\tc\n"
    bool header = true;
    for_each_line(path, [&](std::string_view line) {
        if (std::exchange(header, false)) return;
        const size_t a = line.find('\t');
        if (a == std::string_view::npos || a + 3 > line.size()) return;
        UartByte b{0, 0};
        std::from_chars(line.data(), line.data() + a, b.end_ns);
        std::from_chars(line.data() + a + 1, line.data() + line.size(), b.value, 16);
        bytes.push_back(b);
    });
    return bytes;
}

std::string console_text(const std::vector<UartByte> &bytes, double from_s, double to_s) {
    std::string text;
    for (const auto &b : bytes) {
        const double t = static_cast<double>(b.end_ns) * 1e-9;
        if (t < from_s || t > to_s) continue;
        text += (b.value == '\n' || (b.value >= 0x20 && b.value < 0x7F)) ? static_cast<char>(b.value) : '.';
    }
    return text;
}

const std::vector<std::string> &timing_event_kinds() {
    static const std::vector<std::string> kinds = {"gyro_read", "ccr_write", "pwm_load", "esc_frame"};
    return kinds;
}

std::vector<Event> read_events(const std::string &path, const std::vector<std::string> &kinds, bool details) {
    std::vector<Event> ev;
    ev.reserve(kinds.empty() ? 1u << 16 : 1u << 14);
    bool header = true;
    for_each_line(path, [&](std::string_view line) {
        if (std::exchange(header, false)) return;
        const size_t a = line.find('\t');
        const size_t b = a == std::string_view::npos ? a : line.find('\t', a + 1);
        if (b == std::string_view::npos) return;
        const std::string_view kind = line.substr(a + 1, b - a - 1);
        if (!kinds.empty() && std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) return;
        Event e{0, std::string(kind), kinds.empty() || details ? std::string(line.substr(b + 1)) : std::string()};
        std::from_chars(line.data(), line.data() + a, e.t_ns);
        ev.push_back(std::move(e));
    });
    const auto earlier = [](const Event &x, const Event &y) { return x.t_ns < y.t_ns; };
    if (!std::is_sorted(ev.begin(), ev.end(), earlier)) std::stable_sort(ev.begin(), ev.end(), earlier);
    return ev;
}

namespace {

// What the firmware printed on the link USART, as text (non-printable bytes as '.').
json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json response_metrics(const Trace &tr, const Case &c) {
    json m = {{"rise_time_s", nullptr}, {"overshoot_pct", nullptr}, {"settling_time_s", nullptr},
              {"settling_time_5pct_s", nullptr}, {"steady_state_error_rad", nullptr}, {"iae_rad_s", nullptr},
              {"peak_command", nullptr}};
    m["tracking_iae_rad_s"] = nullptr;
    m["max_tracking_error_rad"] = nullptr;
    if (c.reference.empty() || tr.rows < 2) return m;
    {  // Tracking, for any reference: |r(t) - y(t)| from the first set-point to the end.
        const auto &t = tr.col.at("t_s"), &r = tr.col.at("reference_rad"), &y = tr.col.at("angle_rad");
        double iae = 0, worst = 0;
        for (size_t i = 1; i < tr.rows; ++i) {
            if (t[i] <= c.reference[0].at_s) continue;
            const double e = std::fabs(r[i] - y[i]);
            iae += e * (t[i] - t[i - 1]);
            worst = std::max(worst, e);
        }
        m["tracking_iae_rad_s"] = iae;
        m["max_tracking_error_rad"] = worst;
    }
    if (!c.first_reference_is_step) return m;
    // The first reference step, judged until the next change (or the end of the run).
    const double t0 = c.reference[0].at_s;
    const double r1 = c.reference[0].value_rad;
    const double r0 = 0.0;
    const double t_end = c.reference.size() > 1 ? c.reference[1].at_s : c.duration_s;
    const double span = r1 - r0;
    const auto &t = tr.col.at("t_s");
    const auto &y = tr.col.at("angle_rad");
    const auto &u = tr.col.at("fw_command");
    double t10 = NAN, t90 = NAN, peak = -INFINITY, iae = 0, peak_u = 0;
    double last_out2 = t0, last_out5 = t0;
    double tail_sum = 0;
    int tail_n = 0;
    for (size_t i = 1; i < tr.rows; ++i) {
        if (t[i] <= t0 || t[i] > t_end + 1e-9) continue;
        const double yn = span != 0 ? (y[i] - r0) / span : 0;
        if (std::isnan(t10) && yn >= 0.1) t10 = t[i];
        if (std::isnan(t90) && yn >= 0.9) t90 = t[i];
        peak = std::max(peak, yn);
        if (std::fabs(yn - 1.0) > 0.02) last_out2 = t[i];
        if (std::fabs(yn - 1.0) > 0.05) last_out5 = t[i];
        iae += std::fabs(r1 - y[i]) * (t[i] - t[i - 1]);
        peak_u = std::max(peak_u, std::fabs(u[i]));
        if (t[i] > t_end - 0.5) { tail_sum += y[i]; ++tail_n; }
    }
    const double t_last = std::min(t_end, t[tr.rows - 1]);
    m["rise_time_s"] = number_or_null(t90 - t10);
    m["overshoot_pct"] = number_or_null(std::isfinite(peak) ? std::max(0.0, (peak - 1.0) * 100.0) : NAN);
    // Still outside the band at the end of the window: not settled.
    m["settling_time_s"] = number_or_null(last_out2 >= t_last - 1e-9 ? NAN : last_out2 - t0);
    m["settling_time_5pct_s"] = number_or_null(last_out5 >= t_last - 1e-9 ? NAN : last_out5 - t0);
    m["steady_state_error_rad"] = number_or_null(tail_n ? std::fabs(tail_sum / tail_n - r1) : NAN);
    m["iae_rad_s"] = iae;
    m["peak_command"] = peak_u;
    return m;
}

struct PinTiming {
    std::vector<double> latencies_us;
    std::vector<int64_t> actuations;
    int64_t unsampled = 0;  // actuations with no new gyro sample since the previous one
};

PinTiming pin_timing(const std::vector<Event> &ev);
}  // namespace

std::vector<double> period_latencies_us(const std::vector<Event> &events) { return pin_timing(events).latencies_us; }

namespace {
PinTiming pin_timing(const std::vector<Event> &ev) {
    // An actuation is a CCR load onto the pins; the periods start with the first one
    // that follows a sensor sample (before it the firmware is still booting).
    PinTiming pt;
    auto &latencies_us = pt.latencies_us;
    auto &actuations = pt.actuations;
    // A sample counts for the first actuation after it only: a period that reads no new
    // sample (a sensor off the bus) has no sample-to-actuation latency, not a long one.
    int64_t last_sample = -1, pending = -1, last_used = -1, last_frame = -1;
    for (const auto &e : ev) {
        if (e.kind == "gyro_read") last_sample = e.t_ns;
        else if (e.kind == "esc_frame") {
            // A DShot frame on the pins (its CCRs come from DMA): an actuation when it is the
            // first after a sample; the ESCs of one timer end their frames together, one actuation.
            if (std::exchange(last_frame, e.t_ns) == e.t_ns) continue;
            if (last_sample > last_used) {
                actuations.push_back(e.t_ns);
                latencies_us.push_back(static_cast<double>(e.t_ns - last_sample) * 1e-3);
                last_used = last_sample;
            } else if (!actuations.empty()) {
                actuations.push_back(e.t_ns);
                ++pt.unsampled;
            }
        }
        else if (e.kind == "ccr_write") {
            if (pending < 0 && last_sample > last_used) pending = last_used = last_sample;
        }
        else if (e.kind == "pwm_load") {
            if (pending >= 0) {
                actuations.push_back(e.t_ns);
                latencies_us.push_back(static_cast<double>(e.t_ns - pending) * 1e-3);
            } else if (!actuations.empty()) {
                actuations.push_back(e.t_ns);
                ++pt.unsampled;
            }
            pending = -1;
        }
    }
    return pt;
}

// For the first fault: how long until every ESC is at its safe (minimum) pulse, and
// how long after the fault ends until the motors are driven again after that failsafe
// (which may itself come after a short fault has ended).
void fault_metrics(const Trace &tr, const Case &c, json &m) {
    m["failsafe_latency_ms"] = nullptr;
    m["recovery_ms"] = nullptr;
    if (c.faults.empty() || tr.rows == 0) return;
    const FaultSpec &f = c.faults.front();
    const auto &t = tr.col.at("t_s");
    const double safe_us = c.rig.esc_min_pulse_s * 1e6 + 0.5;
    std::vector<const std::vector<double> *> esc;
    for (unsigned k = 0; k < kRigMotors; ++k) esc.push_back(&tr.col.at(esc_column(k)));
    const auto all_safe = [&](size_t i) {
        for (const auto *e : esc)
            if ((*e)[i] > safe_us) return false;
        return true;
    };
    for (size_t i = 0; i < tr.rows; ++i) {
        if (t[i] < f.start_s) continue;
        if (m["failsafe_latency_ms"].is_null()) {
            if (all_safe(i)) m["failsafe_latency_ms"] = (t[i] - f.start_s) * 1e3;
            continue;
        }
        if (t[i] >= f.end_s && !all_safe(i)) {
            m["recovery_ms"] = (t[i] - f.end_s) * 1e3;
            break;
        }
    }
}

json deadline_metrics(const PinTiming &pt, double duration_s) {
    const auto &latencies_us = pt.latencies_us;
    const auto &actuations = pt.actuations;
    json d = {{"period_us", kLoopPeriodS * 1e6}, {"periods", 0}, {"missed_periods", 0},
              {"worst_latency_us", nullptr}, {"mean_latency_us", nullptr}, {"p99_latency_us", nullptr},
              {"latency_jitter_us", nullptr}, {"margin_us", nullptr},
              {"actuations", actuations.size()}, {"unsampled_periods", pt.unsampled}};
    if (actuations.empty()) {
        d["missed_periods"] = static_cast<int64_t>(duration_s / kLoopPeriodS);
        d["periods"] = d["missed_periods"];
        return d;
    }
    // Windows of one period centred on the nominal actuation times after the first one.
    const int64_t T = static_cast<int64_t>(kLoopPeriodS * 1e9);
    const int64_t t_a0 = actuations.front();
    const int64_t end = static_cast<int64_t>(duration_s * 1e9);
    const int64_t periods = (end - t_a0) / T;
    int64_t missed = 0;
    size_t j = 0;
    for (int64_t k = 0; k < periods; ++k) {
        const int64_t lo = t_a0 + k * T - T / 2, hi = lo + T;
        while (j < actuations.size() && actuations[j] < lo) ++j;
        if (j >= actuations.size() || actuations[j] >= hi) ++missed;
    }
    d["periods"] = periods;
    d["missed_periods"] = missed;
    if (!latencies_us.empty()) {
        std::vector<double> s = latencies_us;
        std::sort(s.begin(), s.end());
        double sum = 0;
        for (double v : s) sum += v;
        d["worst_latency_us"] = s.back();
        d["latency_jitter_us"] = s.back() - s.front();             // spread of sample-to-actuation latency
        d["margin_us"] = kLoopPeriodS * 1e6 - s.back();            // worst latency against the 5 ms period
        d["mean_latency_us"] = sum / static_cast<double>(s.size());
        d["p99_latency_us"] = s[std::min(s.size() - 1, static_cast<size_t>(0.99 * static_cast<double>(s.size())))];
    }
    return d;
}




json model_fit(const Trace &tr, const Case &c) { return number_or_null(model_fit_series(tr, c).fit_pct); }

}  // namespace



ModelFit model_fit_series(const Trace &tr, const Case &c) {
    ModelFit f;
    if (c.mode != "identify" || tr.rows == 0) return f;
    const auto param = [&](const char *name) {
        const auto it = c.params.find(name);
        return it != c.params.end() ? it->second : static_cast<double>(hlink::param_spec(name)->default_value);
    };
    const double b0 = param("model_b0"), a1 = param("model_a1"), a0 = param("model_a0");
    const auto &loop = tr.col.at("fw_loop"), &u = tr.col.at("fw_command"), &d = tr.col.at("fw_disturbance"),
               &rate = tr.col.at("fw_rate_rad_s"), &status = tr.col.at("fw_status");
    const auto &time = tr.col.at("t_s");
    for (size_t i = 1; i < tr.rows; ++i) {
        if (loop[i] == loop[i - 1]) continue;  // one sample per telemetry frame (per period)
        if (!(static_cast<unsigned>(status[i]) & hlink::StatusDriven)) { f = ModelFit{}; continue; }
        f.t.push_back(time[i]);
        f.u.push_back(u[i] + d[i]);
        f.y.push_back(rate[i]);
    }
    if (f.y.size() < 20) return ModelFit{};
    double ys1 = 0, ys2 = 0, num = 0, den = 0, mean = 0;
    for (double v : f.y) mean += v / static_cast<double>(f.y.size());
    for (size_t k = 0; k < f.y.size(); ++k) {
        const double ys = -a1 * ys1 - a0 * ys2 + (k >= 2 ? b0 * f.u[k - 2] : 0.0);
        ys2 = ys1;
        ys1 = ys;
        f.ysim.push_back(ys);
        num += (f.y[k] - ys) * (f.y[k] - ys);
        den += (f.y[k] - mean) * (f.y[k] - mean);
    }
    if (den > 0) f.fit_pct = 100.0 * (1.0 - std::sqrt(num / den));
    return f;
}

std::string number_text(double v) {
    std::ostringstream os;
    os.precision(6);
    os << v;
    return os.str();
}

const json *lookup_metric(const json &m, const std::string &key) {
    const json *p = &m;
    std::stringstream ss(key);
    std::string part;
    while (std::getline(ss, part, '.')) {
        if (!p->is_object() || !p->contains(part)) return nullptr;
        p = &(*p)[part];
    }
    return p;
}

std::string unjudgeable_bundle(const std::string &dir, const Case &c) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const std::string status_path = dir + "/status.json";
    if (!fs::is_regular_file(status_path, ec))
        return "the run did not complete: no status.json (the emulator died, or was killed at its wall-time limit or by a signal)";
    if (fs::file_size(status_path, ec) > (1u << 20)) return "status.json is larger than 1 MiB: not one the bench wrote";
    std::ifstream in(status_path);
    const json status = json::parse(in, nullptr, false);
    if (!status.is_object() || !status.contains("ended") || !status["ended"].is_string())
        return "status.json is not a run status the bench wrote";
    if (status["ended"] != "duration")
        return "the run did not complete: it ended by '" + status["ended"].get<std::string>() + "', not at the case's duration";
    for (const std::string &f : {std::string("trace.csv"), std::string("events.tsv"), link_tx_file(c.board), std::string("console.txt")}) {
        const std::string path = dir + "/" + f;
        if (!fs::exists(fs::symlink_status(path, ec))) continue;
        if (!fs::is_regular_file(fs::symlink_status(path, ec))) return std::string(f) + " is not a regular file";
        if (fs::file_size(path, ec) > c.max_file_bytes + 4096)
            return std::string(f) + " is larger than the case's max_file_mb: not one the bench wrote";
    }
    return "";
}

namespace {
// The deadline is the control loop's: judged when the run shows one (an actuation after a
// sensor sample, or the firmware's link frames), or when the case asks (a deadline.*
// criterion). An image without a loop would otherwise miss every period.
bool deadline_judged(const PinTiming &pt, const json &status, const Case &c) {
    if (!pt.actuations.empty()) return true;
    if (status.is_object() && (status.value("telemetry_frames", 0) > 0 || status.value("boot_frames", 0) > 0)) return true;
    return std::any_of(c.criteria.begin(), c.criteria.end(), [](const Criterion &cr) { return cr.metric.rfind("deadline.", 0) == 0; });
}

json deadline_not_judged() {
    return {{"judged", false},
            {"why", "no control loop seen (no PWM load after a sensor sample, no frame from the firmware); a deadline.* criterion asks for it"}};
}

// The ESCs' frames as they decoded them (esc_frame, esc_frame_error events): for a board
// with an ESC protocol other than servo PWM, or a case with an esc.* criterion.
json esc_metrics(const std::string &dir, const Case &c) {
    const bool decoded = std::any_of(c.board.escs.begin(), c.board.escs.end(), [](const EscWiring &e) { return e.protocol != "pwm"; });
    const bool asked = std::any_of(c.criteria.begin(), c.criteria.end(), [](const Criterion &cr) { return cr.metric.rfind("esc.", 0) == 0; });
    if (!decoded && !asked) return nullptr;
    int64_t frames = 0, errors = 0;
    for (const Event &e : read_events(dir + "/events.tsv", {"esc_frame", "esc_frame_error"})) ++(e.kind == "esc_frame" ? frames : errors);
    return {{"frames", frames}, {"frame_errors", errors}};
}

json metrics_of(const std::string &dir, const Case &c, const Trace &tr, const PinTiming &pt) {
    json status = json::object();
    {
        std::ifstream in(dir + "/status.json");
        if (in) status = json::parse(in, nullptr, false);
    }
    json m = response_metrics(tr, c);
    fault_metrics(tr, c, m);
    m["model_fit_pct"] = model_fit(tr, c);
    // The widest pulse any ESC saw: the ESC range and "motors safe" checks.
    double max_esc_us = 0, min_esc_us = INFINITY;  // min over the pulses present (0 = no signal)
    for (unsigned k = 0; k < kRigMotors; ++k)
        for (double v : tr.col.at(esc_column(k))) {
            max_esc_us = std::max(max_esc_us, v);
            if (v > 0) min_esc_us = std::min(min_esc_us, v);
        }
    m["max_esc_us"] = max_esc_us;
    m["min_esc_us"] = number_or_null(min_esc_us);
    m["deadline"] = deadline_judged(pt, status, c) ? deadline_metrics(pt, c.duration_s) : deadline_not_judged();
    if (const json esc = esc_metrics(dir, c); !esc.is_null()) m["esc"] = esc;
    // The firmware's mistakes and the bench's gaps, apart (status.json "findings" has them per
    // block, register and PC); a debugger's accesses are neither.
    m["guest_errors"] = status.value("guest_errors", 0);
    m["unmodelled_accesses"] = status.value("unmodelled_accesses", 0);
    m["resets"] = status.value("resets", 0);
    m["watchdog_resets"] = status.value("watchdog_resets", 0);
    m["firmware"] = status.value("firmware", json::object());
    m["virtual_s"] = status.value("virtual_s", 0.0);
    m["telemetry_frames"] = status.value("telemetry_frames", 0);
    m["capped"] = status.value("capped", json::array());
    m["case"] = c.name;
    const json pm = pin_metrics(read_events(dir + "/events.tsv", pin_metric_event_kinds(c), true), c);
    m["pins"] = pm["pins"];
    m["latency"] = pm["latency"];
    return m;
}
}  // namespace

json compute_metrics(const std::string &dir, const Case &c) {
    const Trace tr = read_trace(dir + "/trace.csv");
    return metrics_of(dir, c, tr, pin_timing(read_events(dir + "/events.tsv", timing_event_kinds())));
}

Evaluation evaluate(const std::string &dir, const Case &c) {
    Evaluation e;
    e.trace = read_trace(dir + "/trace.csv");
    const PinTiming pt = pin_timing(read_events(dir + "/events.tsv", timing_event_kinds()));
    e.latencies_us = pt.latencies_us;
    e.metrics = metrics_of(dir, c, e.trace, pt);
    e.fit = model_fit_series(e.trace, c);
    // The console is read back as timed bytes only for a console criterion (it may have a
    // window), or to make console.txt for a bundle that lacks it.
    const auto wants = [&c](const char *metric) {
        return std::any_of(c.criteria.begin(), c.criteria.end(), [metric](const Criterion &cr) { return cr.metric == metric; });
    };
    e.has_console_text = std::ifstream(dir + "/console.txt").good();
    if (wants("console") || !e.has_console_text) e.console = read_uart(dir + "/" + link_tx_file(c.board));
    const std::vector<Event> events = wants("events") ? read_events(dir + "/events.tsv") : std::vector<Event>{};
    std::map<unsigned, std::vector<UartByte>> ports;
    for (const Criterion &cr : c.criteria)
        if (cr.usart && !ports.count(cr.usart)) ports[cr.usart] = read_uart(dir + "/uart" + std::to_string(cr.usart) + "_tx.tsv");
    e.verdict = judge(e.metrics, e.console, events, c, ports);
    if (!c.coverage_limits.empty()) judge_recorded_coverage(dir, c, e.verdict);
    return e;
}

void judge_recorded_coverage(const std::string &dir, const Case &c, Verdict &v) {
    json rows;
    try {
        std::ifstream in(dir + "/coverage.json");
        if (!in) throw InputError("coverage.json is missing: the run recorded no coverage");
        rows = judge_coverage(coverage_from_json(json::parse(in, nullptr, false)), c.coverage_limits);
    } catch (const InputError &e) {
        rows = json::array();
        for (const auto &l : c.coverage_limits)
            rows.push_back({{"name", "coverage." + l.share}, {"min", l.min}, {"max", nullptr}, {"measured", nullptr},
                            {"limit", ">= " + number_text(l.min) + " %"}, {"pass", false},
                            {"message", std::string("coverage could not be judged: ") + e.what()}});
    }
    for (const auto &row : rows) {
        v.pass = v.pass && row["pass"].get<bool>();
        v.json["criteria"].push_back(row);
    }
    v.json["pass"] = v.pass;
}

// The event log as the events criterion matches it: a line "kind detail" an event in the window.
std::string events_text(const std::vector<Event> &events, double from_s, double to_s) {
    std::string text;
    for (const auto &e : events) {
        const double t = static_cast<double>(e.t_ns) * 1e-9;
        if (t >= from_s && t <= to_s) text += e.kind + " " + e.detail + "\n";
    }
    return text;
}

Verdict judge(const json &m, const std::vector<UartByte> &console, const std::vector<Event> &events, const Case &c,
              const std::map<unsigned, std::vector<UartByte>> &ports) {
    Verdict v;
    v.pass = true;
    json list = json::array();
    for (const auto &cr : c.criteria) {
        const json *p = lookup_metric(m, cr.metric);
        json row = {{"name", cr.metric}, {"min", cr.min ? json(*cr.min) : json(nullptr)},
                    {"max", cr.max ? json(*cr.max) : json(nullptr)}};
        std::string limit = cr.min && cr.max ? "in [" + number_text(*cr.min) + ", " + number_text(*cr.max) + "]"
                            : cr.min         ? ">= " + number_text(*cr.min)
                            : cr.max         ? "<= " + number_text(*cr.max)
                                             : "";
        bool pass;
        if (cr.match || cr.never) {
            const bool on_events = cr.metric == "events";
            const auto port = ports.find(cr.usart);
            const std::vector<UartByte> &bytes = cr.usart && port != ports.end() ? port->second : console;
            const std::string text = on_events ? events_text(events, cr.from_s, cr.to_s) : console_text(bytes, cr.from_s, cr.to_s);
            const bool seen_match = !cr.match || Pattern(*cr.match).found_in(text);
            const bool seen_never = cr.never && Pattern(*cr.never).found_in(text);
            pass = seen_match && !seen_never;
            limit = std::string(cr.match ? "matches /" + *cr.match + "/" : "") + (cr.match && cr.never ? " and " : "") +
                    (cr.never ? "never /" + *cr.never + "/" : "") +
                    (cr.from_s > 0 || cr.to_s < 1e300 ? " between " + number_text(cr.from_s) + " s and " + number_text(std::min(cr.to_s, c.duration_s)) + " s" : "");
            row["measured"] = nullptr;
            const std::string console_usart = cr.usart ? "USART" + std::to_string(cr.usart) + " TX "
                                                       : "console (USART" + std::to_string(c.board.console.usart ? c.board.console.usart : 1) + ") ";
            row["message"] = (on_events ? std::string("event log ") : console_usart) + (pass ? "" : "does not satisfy: ") + limit;
        } else if (!p || !p->is_number()) {
            pass = false;
            row["measured"] = nullptr;
            row["message"] = cr.metric + " could not be measured (response never reached it), limit " + limit;
        } else {
            const double x = p->get<double>();
            pass = (!cr.min || x >= *cr.min) && (!cr.max || x <= *cr.max);
            row["measured"] = x;
            row["message"] = cr.metric + " = " + number_text(x) + ", limit " + limit;
        }
        row["limit"] = limit;
        row["pass"] = pass;
        v.pass = v.pass && pass;
        list.push_back(row);
    }
    // A recording that reached its cap cannot vouch for what it dropped: the run fails.
    if (const json capped = m.value("capped", json::array()); capped.is_array() && !capped.empty()) {
        std::string files;
        for (const auto &f : capped) files += (files.empty() ? "" : ", ") + (f.is_string() ? f.get<std::string>() : "?");
        list.push_back({{"name", "recording_complete"}, {"min", nullptr}, {"max", nullptr}, {"measured", nullptr},
                        {"limit", "every recording whole"}, {"pass", false},
                        {"message", files + " reached the cap (max_file_mb / max_bundle_mb): what it dropped is not judged"}});
        v.pass = false;
    }
    v.json = {{"case", c.name}, {"pass", v.pass}, {"criteria", list}, {"harness_error", nullptr}};
    return v;
}


}  // namespace hil
