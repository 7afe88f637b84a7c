// SPDX-License-Identifier: MIT
// status.json (run_status.hpp).
#include "run_status.hpp"

#include <fstream>

#include "finding_report.hpp"

namespace hil {

nlohmann::ordered_json to_json(const RunStatus &s) {
    return {
        {"ended", s.ended},
        {"virtual_s", seconds_to_the_ns(s.virtual_ns)},
        {"bus_accesses", s.bus_accesses},
        {"unmodelled_accesses", s.unmodelled_accesses},
        {"guest_errors", s.guest_errors},
        {"debugger_accesses", s.debugger_accesses},
        {"findings", s.findings},
        {"resets", s.resets},
        {"timer_callbacks", s.timer_callbacks},
        {"telemetry_frames", s.telemetry_frames},
        {"boot_frames", s.boot_frames},
        {"link_frames_dropped", s.link_frames_dropped},
        {"watchdog_resets", s.watchdog_resets},
        {"guest_instructions", s.guest_instructions},
        {"guest_sleeps", s.guest_sleeps},
        {"irq_raises", s.irq_raises},
        {"bus_writes", s.bus_writes},
        {"capped", s.capped},
        {"firmware", s.firmware},
    };
}

std::string status_text(const RunStatus &s) {
    constexpr int kIndent = 1;
    // A string that is not UTF-8 is written with U+FFFD in place, not thrown: the status is
    // written as the emulator ends, from the session's destructor too.
    return to_json(s).dump(kIndent, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

bool write_status(const std::string &path, const RunStatus &s) {
    std::ofstream out(path);
    out << status_text(s);
    return static_cast<bool>(out);
}

}  // namespace hil
