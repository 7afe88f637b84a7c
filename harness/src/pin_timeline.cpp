// SPDX-License-Identifier: MIT
// The pins as a logic analyser recorded them (pin_timeline.hpp).
#include "pin_timeline.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "yaml_reader.hpp"

namespace hil {

using nlohmann::json;

namespace {
constexpr double kNsPerUs = 1e3;
// A wave with more whole periods than this in a window is counted in bulk between its
// first and last two periods.
constexpr uint64_t kExplicitPeriods = 6;

PinSegment parse_pin_event(const Event &e, std::string &pin) {
    PinSegment s;
    s.t_ns = e.t_ns;
    char name[8] = {}, what[24] = {};
    double high = 0, period = 0, rise = 0;
    if (std::sscanf(e.detail.c_str(), "%7s %23s", name, what) != 2) throw InputError("events.tsv: malformed pin event '" + e.detail + "'");
    pin = name;
    const std::string w = what;
    if (w == "0" || w == "1") {
        s.kind = w == "1" ? PinSegment::Kind::high : PinSegment::Kind::low;
        s.source = "gpio";
    } else if (w == "z") {
        s.kind = PinSegment::Kind::undriven;
    } else if (w.rfind("af", 0) == 0) {
        s.kind = PinSegment::Kind::peripheral;
        s.source = w;
    } else if (w == "clock") {  // the chip's clock output (MCO on PA8): "PA8 clock 8000000 Hz", duty 1/2
        unsigned long long hz = 0;
        if (std::sscanf(e.detail.c_str() + std::strlen(name) + 7, "%llu Hz", &hz) != 1 || hz > 1000000000ull)
            throw InputError("events.tsv: malformed pin clock '" + e.detail + "'");
        s.kind = hz ? PinSegment::Kind::wave : PinSegment::Kind::undriven;
        s.source = "MCO";
        if (hz) {
            s.period_ns = 1e9 / static_cast<double>(hz);
            s.high_ns = s.period_ns / 2;
        }
    } else if (w.rfind("TIM", 0) == 0) {
        s.source = w;
        const char *rest = e.detail.c_str() + std::strlen(name) + 1 + w.size();
        if (std::strcmp(rest, " off") == 0) {
            s.kind = PinSegment::Kind::undriven;
        } else if (std::sscanf(rest, " high %lf us period %lf us rise %lf us", &high, &period, &rise) == 3 && period > 0 &&
                   high >= 0 && high <= period && rise >= 0 && rise <= period) {
            s.high_ns = high * kNsPerUs;
            s.period_ns = period * kNsPerUs;
            s.rise_ns = rise * kNsPerUs;
            s.kind = high == 0 ? PinSegment::Kind::low : high == period ? PinSegment::Kind::high : PinSegment::Kind::wave;
        } else {
            throw InputError("events.tsv: malformed pin wave '" + e.detail + "'");
        }
    } else {
        throw InputError("events.tsv: unknown pin state in '" + e.detail + "'");
    }
    return s;
}

int segment_level(const PinSegment &s, double t) {
    switch (s.kind) {
    case PinSegment::Kind::low: return 0;
    case PinSegment::Kind::high: return 1;
    case PinSegment::Kind::wave: {
        const double x = t - (static_cast<double>(s.t_ns) + s.rise_ns);
        const double phase = x - s.period_ns * std::floor(x / s.period_ns);
        return phase < s.high_ns ? 1 : 0;
    }
    default: return -1;
    }
}

// Walks a pin's level over a window, edge by edge, into PinStats (and an edge list).
class Walker {
public:
    // changes: every change of level (-1: undriven), at most max of them.
    Walker(PinStats &s, std::vector<PinChange> *changes, size_t max) : s_(s), changes_(changes), max_(max) {}
    void start(double t, int level) {
        level_ = level;
        since_ = t;
    }
    void at(double t, int level) {
        if (level == level_) return;
        account(t);
        push(t, level);
        if (level_ >= 0 && level >= 0) edge(t, level);
        else if (level < 0) last_rise_ = last_fall_ = last_edge_ = NAN;  // undriven: no interval spans it
        level_ = level;
    }
    // m more periods exactly like the last (which ended with its falling edge).
    void bulk(uint64_t m, double period, double high) {
        const double span = static_cast<double>(m) * period;
        s_.rising += m;
        s_.falling += m;
        s_.period.add(period, m);
        s_.high.add(high, m);
        s_.low.add(period - high, m);
        s_.toggle.add(high, m);
        s_.toggle.add(period - high, m);
        s_.high_ns += static_cast<double>(m) * high;
        s_.known_ns += span;
        if (changes_)
            for (uint64_t j = 1; j <= m && changes_->size() < max_; ++j) {
                const double shift = static_cast<double>(j) * period;
                push(last_rise_ + shift, 1);
                push(last_fall_ + shift, 0);
            }
        last_rise_ += span;
        last_fall_ += span;
        last_edge_ += span;
        since_ += span;
    }
    void finish(double t) { account(t); }
    int level() const { return level_; }

private:
    void account(double t) {
        if (level_ >= 0) s_.known_ns += t - since_;
        if (level_ == 1) s_.high_ns += t - since_;
        since_ = t;
    }
    void edge(double t, int level) {
        if (level == 1) {
            ++s_.rising;
            if (!std::isnan(last_rise_)) s_.period.add(t - last_rise_);
            if (!std::isnan(last_fall_)) s_.low.add(t - last_fall_);
            last_rise_ = t;
        } else {
            ++s_.falling;
            if (!std::isnan(last_rise_)) s_.high.add(t - last_rise_);
            last_fall_ = t;
        }
        if (!std::isnan(last_edge_)) s_.toggle.add(t - last_edge_);
        last_edge_ = t;
    }
    void push(double t, int level) {
        if (changes_ && changes_->size() < max_) changes_->push_back({static_cast<int64_t>(std::llround(t)), level});
    }

    PinStats &s_;
    std::vector<PinChange> *changes_;
    size_t max_;
    int level_ = -1;
    double since_ = 0, last_rise_ = NAN, last_fall_ = NAN, last_edge_ = NAN;
};

// A wave segment's edges in [from, to): the pulse under way at `from`, then each period.
void walk_wave(Walker &w, const PinSegment &s, double from, double to) {
    const double origin = static_cast<double>(s.t_ns) + s.rise_ns, P = s.period_ns, H = s.high_ns;
    const double k0 = std::floor((from - origin) / P) + 1;  // the first rise after `from`
    const double pending_fall = origin + (k0 - 1) * P + H;
    if (w.level() == 1 && pending_fall > from && pending_fall < to) w.at(pending_fall, 0);
    const double first_rise = origin + k0 * P;
    if (first_rise >= to) return;
    const uint64_t rises = static_cast<uint64_t>(std::floor((to - first_rise) / P)) + 1;  // rises in [first_rise, to)
    const auto one = [&](double r) {
        w.at(r, 1);
        if (r + H < to) w.at(r + H, 0);
    };
    if (rises <= kExplicitPeriods) {
        for (uint64_t k = 0; k < rises; ++k) one(first_rise + static_cast<double>(k) * P);
        return;
    }
    one(first_rise);
    one(first_rise + P);
    const uint64_t middle = rises - 4;
    w.bulk(middle, P, H);
    for (uint64_t k = 2 + middle; k < rises; ++k) one(first_rise + static_cast<double>(k) * P);
}

void walk(const PinHistory &h, double from, double to, Walker &w) {
    w.start(from, level_at(h, static_cast<int64_t>(from)));
    for (size_t i = 0; i < h.size(); ++i) {
        const double s = static_cast<double>(h[i].t_ns);
        const double e = i + 1 < h.size() ? static_cast<double>(h[i + 1].t_ns) : INFINITY;
        if (e <= from || s > to) continue;
        const double ws = std::max(s, from), we = std::min(e, to);
        w.at(ws, segment_level(h[i], ws));
        if (h[i].kind == PinSegment::Kind::wave) walk_wave(w, h[i], ws, we);
    }
    w.finish(to);
}
}  // namespace

void Spread::add(double v, uint64_t count) {
    if (count == 0) return;
    n += count;
    min = std::min(min, v);
    max = std::max(max, v);
    sum += v * static_cast<double>(count);
}

json Spread::json(double unit_ns) const {
    if (n == 0) return {{"min", nullptr}, {"max", nullptr}, {"mean", nullptr}, {"count", 0}};
    return {{"min", min / unit_ns}, {"max", max / unit_ns}, {"mean", sum / static_cast<double>(n) / unit_ns}, {"count", n}};
}

std::map<std::string, PinHistory> pin_histories(const std::vector<Event> &events) {
    std::map<std::string, PinHistory> h;
    for (const Event &e : events) {
        if (e.kind != "pin") continue;
        std::string pin;
        PinSegment s = parse_pin_event(e, pin);
        PinHistory &hist = h[pin];
        // The clock output and the pin's own state may come as two events at one moment: the
        // pin's new state wins over a clock that stops with it; a pin that goes to AF0 keeps the
        // clock it carries. A clock that stops on a pin still in AF0 leaves it to the peripheral.
        const bool same_moment = !hist.empty() && hist.back().t_ns == s.t_ns;
        if (s.source == "MCO" && s.kind == PinSegment::Kind::undriven) {
            if (same_moment && hist.back().source != "MCO") continue;
            s.kind = PinSegment::Kind::peripheral;
        }
        if (same_moment && hist.back().source == "MCO" && hist.back().kind == PinSegment::Kind::wave && s.kind == PinSegment::Kind::peripheral) continue;
        hist.push_back(std::move(s));
    }
    return h;
}

int level_at(const PinHistory &h, int64_t t) {
    const auto it = std::upper_bound(h.begin(), h.end(), t, [](int64_t x, const PinSegment &s) { return x < s.t_ns; });
    return it == h.begin() ? -1 : segment_level(*std::prev(it), static_cast<double>(t));
}

std::vector<PinChange> pin_changes(const PinHistory &h, int64_t from, int64_t to, size_t max) {
    PinStats s;
    std::vector<PinChange> changes;
    Walker w(s, &changes, max);
    walk(h, static_cast<double>(from), static_cast<double>(to), w);
    return changes;
}

std::vector<int64_t> pin_edges(const PinHistory &h, int64_t from, int64_t to, EdgeDir dir, size_t max) {
    std::vector<int64_t> edges;
    int before = level_at(h, from);
    for (const PinChange &c : pin_changes(h, from, to, 2 * max + 2)) {
        const bool edge = before >= 0 && c.level >= 0;
        before = c.level;
        if (edge && edges.size() < max && (dir == EdgeDir::any || (dir == EdgeDir::rising) == (c.level == 1))) edges.push_back(c.t_ns);
    }
    return edges;
}

PinStats pin_stats(const PinHistory &h, int64_t from, int64_t to) {
    PinStats s;
    Walker w(s, nullptr, 0);
    s.level_at_start = level_at(h, from);
    walk(h, static_cast<double>(from), static_cast<double>(to), w);
    s.level_at_end = level_at(h, to);
    return s;
}

json pin_stats_json(const PinStats &s, const PinHistory &h, double from_s, double to_s) {
    constexpr double kNsPerMs = 1e6;
    const auto level = [](int l) { return l < 0 ? json(nullptr) : json(l); };
    std::string sources;
    for (const PinSegment &seg : h)
        if (!seg.source.empty() && sources.find(seg.source) == std::string::npos) sources += (sources.empty() ? "" : ", ") + seg.source;
    return {{"from_s", from_s}, {"to_s", to_s}, {"driven_by", sources},
            {"edges", s.rising + s.falling}, {"rising_edges", s.rising}, {"falling_edges", s.falling},
            {"period_ms", s.period.json(kNsPerMs)}, {"high_ms", s.high.json(kNsPerMs)}, {"low_ms", s.low.json(kNsPerMs)},
            {"toggle_interval_ms", s.toggle.json(kNsPerMs)},
            {"duty_pct", s.known_ns > 0 ? json(100.0 * s.high_ns / s.known_ns) : json(nullptr)},
            {"level_at_start", level(s.level_at_start)}, {"level_at_end", level(s.level_at_end)}};
}

std::vector<std::pair<std::string, BoardPin>> board_pin_names(const Board &b) {
    std::vector<std::pair<std::string, BoardPin>> n;
    for (const auto *list : {&b.leds, &b.buttons, &b.debug})
        for (const NamedPin &p : *list) n.emplace_back(p.name, p.pin);
    for (const AnalogInput &a : b.analog) n.emplace_back(a.name, a.pin);
    for (const EscWiring &e : b.escs) n.emplace_back("esc" + std::to_string(e.motor), e.pin);
    for (const auto &[what, u] : {std::pair{"link", &b.link}, std::pair{"console", &b.console}}) {
        n.emplace_back(std::string(what) + "_tx", u->tx);
        n.emplace_back(std::string(what) + "_rx", u->rx);
    }
    for (const SensorWiring &s : b.sensors) {
        n.emplace_back(s.role + "_drdy", s.data_ready);
        n.emplace_back(s.role + "_cs", s.cs);
        for (const auto &[name, p] : s.other_pins) n.emplace_back(s.role + "_" + name, p);
    }
    for (const BusWiring &w : b.buses)
        for (const auto &[line, p] : {std::pair{"scl", &w.scl}, std::pair{"sda", &w.sda}, std::pair{"sck", &w.sck},
                                      std::pair{"miso", &w.miso}, std::pair{"mosi", &w.mosi}})
            n.emplace_back(w.bus + "_" + line, *p);
    n.erase(std::remove_if(n.begin(), n.end(), [](const auto &e) { return !e.second.wired(); }), n.end());
    return n;
}

bool find_pin(const Board &b, const std::string &name, BoardPin &out) {
    for (const auto &[n, p] : board_pin_names(b))
        if (n == name) {
            out = p;
            return true;
        }
    if (name.size() < 3 || name.size() > 4 || name[0] != 'P' || name[1] < 'A' || name[1] > 'F') return false;
    for (size_t i = 2; i < name.size(); ++i)
        if (name[i] < '0' || name[i] > '9') return false;
    const unsigned pin = static_cast<unsigned>(std::stoul(name.substr(2)));
    if (pin > 15 || (name.size() == 4 && name[2] == '0')) return false;
    out = BoardPin{name[1] - 'A', pin, 0};
    return true;
}

std::string pin_label(const Board &b, const std::string &pin_name) {
    for (const auto &[n, p] : board_pin_names(b))
        if (p.name() == pin_name) return n;
    return pin_name;
}

}  // namespace hil
