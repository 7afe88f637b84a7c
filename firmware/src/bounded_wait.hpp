// SPDX-License-Identifier: MIT
// The one polling primitive: a wait with an iteration bound (style.md: every wait bounded).
#pragma once
#include <stdint.h>

// Polls `done()` at most `max_iterations` times; true as soon as it holds, false on timeout.
template <typename Predicate>
inline bool wait_until(Predicate done, uint32_t max_iterations) {
    for (uint32_t i = 0; i < max_iterations; ++i) {
        if (done()) return true;
    }
    return false;
}
