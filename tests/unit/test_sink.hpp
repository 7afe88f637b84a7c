// SPDX-License-Identifier: MIT
// An EventSink for unit tests: keeps every event and guest error.
#pragma once
#include <string>
#include <vector>

#include "hil/periph.hpp"

struct TestSink : hil::EventSink {
    std::vector<std::string> events, errors;
    void event(hil::Time, const char *kind, const std::string &text) override { events.push_back(std::string(kind) + ": " + text); }
    void guest_error(hil::Time, uint32_t, const std::string &what) override { errors.push_back(what); }
};

// Runs every scheduled callback up to t, as the bridge's timer would.
inline void run_until(hil::Scheduler &s, hil::Time t) { s.run_due(t); }
