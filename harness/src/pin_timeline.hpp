// SPDX-License-Identifier: MIT
// The pins as a logic analyser recorded them (the `pin` events of events.tsv, written by
// runtime/pin_observer.hpp), read back: each pin's history of levels and timer waveforms,
// its level at a moment, its edges, and the measurements the pin criteria judge (edge
// counts, periods, pulse widths, duty, intervals between edges, latency between two pins
// or between an event and a pin). A pure function of the events.
#pragma once
#include <cmath>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evaluate.hpp"
#include "hil/board.hpp"

namespace hil {

// From t_ns on (to the next segment) the pin is: low or high (a GPIO output); undriven (an
// input, an open-drain 1, a timer channel that is off); driven by an alternate function
// whose edges the pin log does not carry (a USART's TX: see its own record); or a timer
// channel's waveform, rising rise_ns after t_ns and then every period_ns, high for high_ns.
struct PinSegment {
    enum class Kind { low, high, undriven, peripheral, wave };
    int64_t t_ns = 0;
    Kind kind = Kind::undriven;
    double high_ns = 0, period_ns = 0, rise_ns = 0;
    std::string source;  // "gpio", "TIM1_CH1N", "af1"
};
using PinHistory = std::vector<PinSegment>;

// Each pin's history by its name (PA5), from the events of kind "pin" (others are skipped;
// a malformed line is an InputError naming it).
std::map<std::string, PinHistory> pin_histories(const std::vector<Event> &events);
// 0, 1, or -1 (undriven, or not a level the log knows) at t.
int level_at(const PinHistory &h, int64_t t_ns);

// Each change of the pin's level in [from, to]: 0, 1 or -1 (undriven from then on), at most max.
struct PinChange {
    int64_t t_ns;
    int level;
};
std::vector<PinChange> pin_changes(const PinHistory &h, int64_t from_ns, int64_t to_ns, size_t max);
// (EdgeDir, the direction of an edge, is case_file.hpp's.)
// The edge times of the given direction in [from, to], at most `max` of them.
std::vector<int64_t> pin_edges(const PinHistory &h, int64_t from_ns, int64_t to_ns, EdgeDir dir, size_t max);

// Some intervals: how many, the least, the most and their mean (in ns).
struct Spread {
    uint64_t n = 0;
    double min = INFINITY, max = -INFINITY, sum = 0;
    void add(double v, uint64_t count = 1);
    nlohmann::json json(double unit_ns) const;  // {min, max, mean, count} in that unit; nulls if empty
};
struct PinStats {
    uint64_t rising = 0, falling = 0;
    Spread period, high, low, toggle;  // rising to rising, rising to falling, falling to rising, edge to edge
    double high_ns = 0, known_ns = 0;  // time at 1, time at a known level
    int level_at_start = -1, level_at_end = -1;
};
// The window [from, to]; an undriven stretch breaks the intervals (none spans it). A long
// steady wave is counted in O(1) (its periods are all alike).
PinStats pin_stats(const PinHistory &h, int64_t from_ns, int64_t to_ns);
nlohmann::json pin_stats_json(const PinStats &s, const PinHistory &h, double from_s, double to_s);

// Board names of pins: each LED, button, debug pin and analog input by its name, each ESC
// input as escN, the link and console pins (link_tx ...), the sensors' pins (gyro_drdy ...).
std::vector<std::pair<std::string, BoardPin>> board_pin_names(const Board &b);
// A pin named as the board does or as PA5; false if neither.
bool find_pin(const Board &b, const std::string &name, BoardPin &out);
// What the board calls the pin PA5 ("ld3_red"), or "PA5".
std::string pin_label(const Board &b, const std::string &pin_name);

}  // namespace hil
