// SPDX-License-Identifier: MIT
// The bench's gaps and the firmware's mistakes as the run reports them: counted per (kind,
// block, register, PC), the first few of each key logged whole in the event log (and the
// first of all on stderr, into qemu.log), the most counted keys in status.json.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "hil/findings.hpp"
#include "hil/stm32f072.hpp"

namespace hil {

// The bus access being served, so a report about its address can say what it was.
struct BusAccess {
    bool active = false, write = false;
    uint32_t addr = 0, value = 0;
    unsigned size = 0;
};

class FindingReport {
public:
    // guest_pc: the PC of the instruction being executed (asked only when a report needs it:
    // unwinding it costs QEMU a TB lookup).
    FindingReport(EventSink &log, std::function<uint32_t()> guest_pc) : log_(log), guest_pc_(std::move(guest_pc)) {}
    // at: the block addr is in (for a chip outside the MCU: its name, base 0, addr its register).
    void report(Finding kind, Time t, const Stm32f072::BlockAt &at, uint32_t addr, const std::string &what, GapScope scope,
                const BusAccess &access);
    uint64_t total(Finding kind) const { return counter_.total(kind); }
    // Reads the fast-forward skips (emulator/overlay/hw/misc/hil_fastfwd.c): whether a report
    // from the load at pc would now only be counted, and counting n of them.
    bool only_counted(Finding kind, const Stm32f072::BlockAt &at, uint32_t addr, GapScope scope, uint32_t pc) const {
        return counter_.only_counted(key(kind, at, addr, scope, pc));
    }
    void count_skipped(Finding kind, const Stm32f072::BlockAt &at, uint32_t addr, GapScope scope, uint32_t pc, uint64_t n) {
        counter_.count_more(key(kind, at, addr, scope, pc), n);
    }
    // status.json's "findings": the number of keys and the most counted ones.
    nlohmann::ordered_json json() const;

private:
    static FindingCounter::Key key(Finding kind, const Stm32f072::BlockAt &at, uint32_t addr, GapScope scope, uint32_t pc) {
        const bool whole_block = scope == GapScope::block;
        return {kind, at.name, whole_block ? 0 : addr - at.base, whole_block ? 0 : pc, whole_block};
    }
    static constexpr uint64_t kLoggedToStderr = 20;  // of the reports logged whole, the first few also on stderr
    static constexpr size_t kRowsInStatus = 32;

    EventSink &log_;
    std::function<uint32_t()> guest_pc_;
    FindingCounter counter_;
    uint64_t logged_ = 0;  // reports logged whole
};

// A virtual time in seconds exactly to the nanosecond (t / 1e9, correctly rounded), as
// status.json gives times: to_seconds' product can be an ulp off, and its readers compare values.
inline double seconds_to_the_ns(Time t) { return static_cast<double>(t) / 1e9; }

}  // namespace hil
