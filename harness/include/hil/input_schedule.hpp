// SPDX-License-Identifier: MIT
// The edges of a pin input (a case's `inputs:`), in virtual time: edge k's time is computed
// from k alone (no time accumulated edge after edge), to the nearest nanosecond, so a long
// signal does not drift and the same case gives the same edges on every run.
#pragma once
#include <cstdint>

#include "hil/run_config.hpp"

namespace hil {

struct PinEdge {
    int64_t t_ns;
    int level;  // after the edge: 1, 0, or -1 (released)
};

// How many level changes the input makes: a level 1, a press 2, a signal two per cycle or
// pulse (a cycle cut short by stop_ns ends low at stop_ns).
uint64_t edge_count(const PinInput &in);
// Edge k, 0 <= k < edge_count(in); times never decrease with k.
PinEdge pin_edge(const PinInput &in, uint64_t k);
// A square or PWM cycle's rising edge n, from start_ns (n * 1e9 / freq_hz ns, rounded).
int64_t cycle_start_ns(const PinInput &in, uint64_t n);
// A sweep's edge j: when its phase f0 t + (f1 - f0) t^2 / (2 T) reaches j / 2 cycles, from start_ns.
int64_t sweep_edge_ns(const PinInput &in, uint64_t j);

}  // namespace hil
