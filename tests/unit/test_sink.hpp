// SPDX-License-Identifier: MIT
// An EventSink for unit tests: keeps every event and guest error.
#pragma once
#include <string>
#include <vector>

#include "hil/periph.hpp"

// errors: the firmware's mistakes (guest_error); gaps: what the models lack (unmodelled).
struct TestSink : hil::EventSink {
    std::vector<std::string> events, errors, gaps;
    void event(hil::Time, const char *kind, const std::string &text) override { events.push_back(std::string(kind) + ": " + text); }
    void guest_error(hil::Time, uint32_t, const std::string &what) override { errors.push_back(what); }
    void unmodelled(hil::Time, uint32_t, const std::string &what, hil::GapScope) override { gaps.push_back(what); }
};

// A pin edge as a sensor's interrupt output drives it.
struct Edge {
    hil::Time t;
    bool level;
};

// A register write the way the bus delivers it to a target: START, sub-address, value, STOP.
template <class Target>
void write_reg(Target &dev, uint8_t reg, uint8_t v, hil::Time t) {
    dev.start(t, false);
    dev.write(t, reg);
    dev.write(t, v);
    dev.stop(t);
}

// Runs every scheduled callback up to t, as the bridge's timer would.
inline void run_until(hil::Scheduler &s, hil::Time t) { s.run_due(t); }
