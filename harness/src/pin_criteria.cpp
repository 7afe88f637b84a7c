// SPDX-License-Identifier: MIT
// Criteria on pins (pin_criteria.hpp).
#include "pin_criteria.hpp"

#include <algorithm>
#include <sstream>

#include "pin_timeline.hpp"

namespace hil {

using nlohmann::json;

namespace {
constexpr size_t kMaxLatencyEdges = 1000000;  // per pin and criterion: a 100 kHz signal over 10 s
constexpr double kNsPerUs = 1e3;  // (kNsPerS is periph.hpp's)

// One measurement of a pin over a window, limited by {min, max}.
struct PinLimit {
    const char *key, *unit, *meaning;
    bool spread;  // every interval (min and max of them), else one number over the window
};
constexpr PinLimit kPinLimits[] = {
    {"edges", "count", "edges in the window, rising and falling", false},
    {"rising_edges", "count", "rising edges in the window", false},
    {"falling_edges", "count", "falling edges in the window", false},
    {"period_ms", "ms", "every interval from a rising edge to the next", true},
    {"high_ms", "ms", "every pulse width: a rising edge to the falling edge after it", true},
    {"low_ms", "ms", "every time low: a falling edge to the rising edge after it", true},
    {"toggle_interval_ms", "ms", "every interval between two edges (an LED blinking: its toggle period)", true},
    {"duty_pct", "%", "the share of the window the pin is high (of the time it is driven)", false},
};
const char *edge_name(EdgeDir e) { return e == EdgeDir::rising ? "rising" : e == EdgeDir::falling ? "falling" : "any"; }

EdgeDir read_edge(const Reader &r, const YAML::Node &n, const char *key) {
    if (!n[key]) return EdgeDir::rising;
    const std::string v = r.text(n[key], key, 16);
    if (v == "rising") return EdgeDir::rising;
    if (v == "falling") return EdgeDir::falling;
    if (v == "any") return EdgeDir::any;
    r.fail(n[key], std::string("'") + key + "' is rising, falling or any, not " + r.quoted(v));
}

BoardPin read_pin(const Reader &r, const YAML::Node &at, const std::string &name, const Case &c) {
    BoardPin p;
    if (find_pin(c.board, name, p)) return p;
    std::string names;
    for (const auto &[n, pin] : board_pin_names(c.board)) names += (names.empty() ? "" : ", ") + n;
    r.fail(at, "'" + name + "' is neither a pin (PA0-PF15) nor a pin the board " + c.board.name + " names (" + names + ")");
}

// A {min, max} limit on metric `metric` as the Criterion rows judge it.
void add_limit(const Reader &r, const YAML::Node &n, const std::string &metric, bool spread, Case &c) {
    r.only(n, metric, {"min", "max"});
    if (!n["min"] && !n["max"]) r.fail(n, metric + " needs 'min' or 'max'");
    const int line = n.Mark().line + 1;
    std::optional<double> lo, hi;
    if (n["min"]) lo = r.number(n["min"], metric + ".min", -1e12, 1e12);
    if (n["max"]) hi = r.number(n["max"], metric + ".max", -1e12, 1e12);
    if (lo && hi && *lo > *hi) r.fail(n, metric + ": min is above max");
    if (!spread) {
        c.criteria.push_back({metric, lo, hi, std::nullopt, std::nullopt, 0, 1e300, line});
        return;
    }
    // Every interval within [min, max]: the least at or above min, the most at or below max.
    if (lo) c.criteria.push_back({metric + ".min", lo, std::nullopt, std::nullopt, std::nullopt, 0, 1e300, line});
    if (hi) c.criteria.push_back({metric + ".max", std::nullopt, hi, std::nullopt, std::nullopt, 0, 1e300, line});
}

std::string metric_key(const std::string &name) {  // a metric name part: no dots
    std::string k = name;
    std::replace(k.begin(), k.end(), '.', '_');
    return k;
}
}  // namespace

void load_pin_criteria(const Reader &r, const YAML::Node &pins, Case &c) {
    if (!pins.IsMap()) r.fail(pins, "'pins' must be a mapping of pin: {measurement: {min, max}, ...}");
    std::vector<std::string> allowed = {"from_s", "to_s", "level_at"};
    for (const PinLimit &l : kPinLimits) allowed.emplace_back(l.key);
    for (const auto &kv : pins) {
        const std::string name = kv.first.Scalar();
        PinCriterion pc;
        pc.key = metric_key(name);
        pc.pin = read_pin(r, kv.first, name, c);
        const YAML::Node &n = kv.second;
        r.only(n, "pins." + name, allowed);
        pc.from_s = r.number(n, "from_s", 0.0, c.duration_s, 0.0);
        pc.to_s = r.number(n, "to_s", pc.from_s, c.duration_s, c.duration_s);
        if (const YAML::Node l = n["level_at"]) {
            if (!l.IsSequence() || l.size() == 0 || l.size() > 64) r.fail(l, "'level_at' is a list of 1 to 64 {t_s, is}");
            for (const auto &e : l) {
                r.only(e, "level_at", {"t_s", "is"});
                if (!e["t_s"] || !e["is"]) r.fail(e, "level_at needs 't_s' and 'is'");
                const double t = r.number(e["t_s"], "t_s", 0.0, c.duration_s);
                const int is = static_cast<int>(r.number(e["is"], "is", 0, 1));
                const std::string metric = "pins." + pc.key + ".level_at." + std::to_string(pc.levels.size());
                c.criteria.push_back({metric, is, is, std::nullopt, std::nullopt, 0, 1e300, e.Mark().line + 1});
                pc.levels.emplace_back(t, is);
            }
        }
        for (const PinLimit &l : kPinLimits)
            if (n[l.key]) add_limit(r, n[l.key], "pins." + pc.key + "." + l.key, l.spread, c);
        if (std::any_of(c.pin_criteria.begin(), c.pin_criteria.end(), [&](const PinCriterion &o) { return o.key == pc.key; }))
            r.fail(kv.first, "pin '" + name + "' is named twice");
        c.pin_criteria.push_back(pc);
    }
}

void load_trace_pins(const Reader &r, const YAML::Node &list, Case &c) {
    constexpr size_t kMaxTracePins = 16;
    if (!list.IsSequence() || list.size() > kMaxTracePins) r.fail(list, "'trace_pins' is a list of at most 16 pin names");
    for (const auto &n : list) {
        const std::string name = r.text(n, "trace_pins", 64);
        NamedPin p{metric_key(name), read_pin(r, n, name, c), true};
        for (const NamedPin &o : c.trace_pins)
            if (o.name == p.name) r.fail(n, "trace_pins names '" + name + "' twice");
        c.trace_pins.push_back(p);
    }
}

void load_latency_criteria(const Reader &r, const YAML::Node &latency, Case &c) {
    if (!latency.IsMap()) r.fail(latency, "'latency' must be a mapping of name: {from, to, latency_us: {min, max}}");
    for (const auto &kv : latency) {
        const std::string name = kv.first.Scalar();
        const YAML::Node &n = kv.second;
        r.only(n, "latency." + name, {"from", "from_edge", "to", "to_edge", "from_s", "to_s", "latency_us"});
        if (!n["from"] || !n["to"] || !n["latency_us"]) r.fail(kv.first, "latency." + name + " needs 'from', 'to' and 'latency_us'");
        LatencyCriterion lc;
        lc.name = metric_key(name);
        const std::string from = r.text(n["from"], "from", 64);
        if (from.rfind("event:", 0) == 0) {
            lc.from_event = from.substr(6);
            if (lc.from_event.empty() || lc.from_event.find_first_of(" \t") != std::string::npos)
                r.fail(n["from"], "'from: event:KIND' names one event kind of events.tsv (gyro_read, pwm_load, ...)");
            if (n["from_edge"]) r.fail(n["from_edge"], "'from_edge' is for a pin, not an event");
        } else {
            lc.from = read_pin(r, n["from"], from, c);
        }
        lc.to = read_pin(r, n["to"], r.text(n["to"], "to", 64), c);
        lc.from_edge = read_edge(r, n, "from_edge");
        lc.to_edge = read_edge(r, n, "to_edge");
        lc.from_s = r.number(n, "from_s", 0.0, c.duration_s, 0.0);
        lc.to_s = r.number(n, "to_s", lc.from_s, c.duration_s, c.duration_s);
        add_limit(r, n["latency_us"], "latency." + lc.name + ".latency_us", true, c);
        c.latency_criteria.push_back(lc);
    }
}

std::vector<std::string> pin_metric_event_kinds(const Case &c) {
    std::vector<std::string> k = {"pin"};
    for (const auto &l : c.latency_criteria)
        if (!l.from_event.empty()) k.push_back(l.from_event);
    return k;
}

json pin_metrics(const std::vector<Event> &events, const Case &c) {
    const std::map<std::string, PinHistory> h = pin_histories(events);
    const PinHistory none;
    const auto history = [&](const BoardPin &p) -> const PinHistory & {
        const auto it = h.find(p.name());
        return it == h.end() ? none : it->second;
    };
    const int64_t end = static_cast<int64_t>(c.duration_s * kNsPerS);
    json pins = json::object();
    for (const auto &[pin, hist] : h)  // every pin the chip drove, over the whole run
        pins[metric_key(pin_label(c.board, pin))] = pin_stats_json(pin_stats(hist, 0, end), hist, 0, c.duration_s);
    for (const PinCriterion &pc : c.pin_criteria) {
        const PinHistory &hist = history(pc.pin);
        json j = pin_stats_json(pin_stats(hist, static_cast<int64_t>(pc.from_s * kNsPerS), static_cast<int64_t>(pc.to_s * kNsPerS)),
                                hist, pc.from_s, pc.to_s);
        j["pin"] = pc.pin.name();
        json levels = json::object();
        for (size_t i = 0; i < pc.levels.size(); ++i) {
            const int l = level_at(hist, static_cast<int64_t>(pc.levels[i].first * kNsPerS));
            levels[std::to_string(i)] = l < 0 ? json(nullptr) : json(l);
        }
        j["level_at"] = levels;
        pins[pc.key] = j;
    }
    json latency = json::object();
    for (const LatencyCriterion &lc : c.latency_criteria) {
        const int64_t from = static_cast<int64_t>(lc.from_s * kNsPerS), to = static_cast<int64_t>(lc.to_s * kNsPerS);
        std::vector<int64_t> starts;
        if (lc.from_event.empty()) {
            starts = pin_edges(history(lc.from), from, to, lc.from_edge, kMaxLatencyEdges);
        } else {
            for (const Event &e : events)
                if (e.kind == lc.from_event && e.t_ns >= from && e.t_ns <= to) starts.push_back(e.t_ns);
        }
        // The `to` pin's edges up to the end of the run: the answer to the window's last start may come after it.
        const std::vector<int64_t> ends = pin_edges(history(lc.to), from, end, lc.to_edge, kMaxLatencyEdges);
        Spread s;
        uint64_t unanswered = 0;
        for (int64_t t : starts) {
            const auto it = std::lower_bound(ends.begin(), ends.end(), t);
            if (it == ends.end()) ++unanswered;
            else s.add(static_cast<double>(*it - t));
        }
        json j = s.json(kNsPerUs);
        latency[lc.name] = {{"latency_us", j}, {"starts", starts.size()}, {"unanswered", unanswered},
                            {"from", lc.from_event.empty() ? lc.from.name() + " " + edge_name(lc.from_edge) : "event " + lc.from_event},
                            {"to", lc.to.name() + " " + edge_name(lc.to_edge)}};
    }
    return {{"pins", pins}, {"latency", latency}};
}

std::string pin_criteria_schema_markdown() {
    std::ostringstream o;
    o << "\n## Pin criteria (criteria: pins, latency)\n\n"
         "`pins: {PIN: {from_s, to_s, level_at: [{t_s, is}], MEASUREMENT: {min, max}}}` judges a pin over a window "
         "(default the whole run). PIN is a name the board gives (its LEDs, buttons, debug pins and analog inputs, "
         "`escN`, `link_tx`, `console_tx`, `gyro_drdy`, `i2c1_scl`, ...) or a pin (`PC6`). metrics.json `pins` has every "
         "pin the chip drove over the whole run, by its board name, and each criterion's pin over its window. "
         "Measurements:\n\n| key | unit | limits |\n| --- | --- | --- |\n";
    for (const PinLimit &l : kPinLimits) o << "| " << l.key << " | " << l.unit << " | " << l.meaning << " |\n";
    o << "| level_at | 0 or 1 | `[{t_s: S, is: 0 or 1}]`: the level at each moment (an undriven pin fails) |\n\n"
         "`latency: {NAME: {from: PIN or event:KIND, from_edge, to: PIN, to_edge, from_s, to_s, latency_us: {min, max}}}`: "
         "from each edge of `from` (rising, falling or any; default rising) or each event of that kind in the window, the "
         "time to the next edge of `to`; every one within the limits. metrics.json `latency.NAME` also counts the starts "
         "and those no edge answered.\n";
    return o.str();
}

}  // namespace hil
