// SPDX-License-Identifier: MIT
// Seconds as a run configuration gives them, to the virtual clock's nanoseconds.
#pragma once
#include <cmath>

#include "hil/periph.hpp"

namespace hil {

// The nearest nanosecond of t_s (the case's times, periods and windows).
inline Time ns_from_seconds(double t_s) { return static_cast<Time>(std::llround(t_s * 1e9)); }

}  // namespace hil
