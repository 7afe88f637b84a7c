// SPDX-License-Identifier: MIT
// The run's reports of the bench's gaps and the firmware's mistakes (finding_report.hpp).
#include "finding_report.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

namespace hil {

void FindingReport::report(Finding kind, Time t, const Stm32f072::BlockAt &at, uint32_t addr, const std::string &what,
                           GapScope scope, const BusAccess &access) {
    const bool whole_block = scope == GapScope::block;
    // The PC is asked for only when it is part of the key.
    uint32_t pc = whole_block ? 0 : guest_pc_();
    const uint64_t n = counter_.count(key(kind, at, addr, scope, pc), t);
    if (n > (whole_block ? 1 : FindingCounter::kLoggedPerKey)) return;
    if (whole_block) pc = guest_pc_();
    char b[160];
    int len = std::snprintf(b, sizeof b, "addr 0x%08X pc 0x%08X: ", addr, pc);
    std::string line(b, static_cast<size_t>(len));
    line += what;
    if (access.active && access.addr == addr) {
        len = access.write ? std::snprintf(b, sizeof b, " (write 0x%08X, size %u)", access.value, access.size)
                           : std::snprintf(b, sizeof b, " (read, size %u)", access.size);
        line.append(b, static_cast<size_t>(len));
    }
    if (whole_block) line += " (reported once for the block; every access to it is counted)";
    else if (n == FindingCounter::kLoggedPerKey)
        line += " (logged " + std::to_string(n) + " times: further reports of this block, register and PC are only counted)";
    log_.event(t, finding_name(kind), line);
    if (++logged_ <= kLoggedToStderr)
        std::fprintf(stderr, "hil: %s at %.6f s: %s\n", kind == Finding::unmodelled ? "unmodelled" : "guest error", to_seconds(t),
                     line.c_str());
}

nlohmann::ordered_json FindingReport::json() const {
    nlohmann::ordered_json top = nlohmann::ordered_json::array();
    for (const FindingCounter::Row &r : counter_.top(kRowsInStatus)) {
        char reg[16] = "*", pc[16] = "*";  // a whole block's row: every register, every PC
        if (!r.key.whole_block) {
            std::snprintf(reg, sizeof reg, "0x%03X", r.key.reg);
            std::snprintf(pc, sizeof pc, "0x%08X", r.key.pc);
        }
        top.push_back({{"kind", finding_name(r.key.kind)}, {"block", r.key.block}, {"register", reg}, {"pc", pc},
                       {"count", r.count}, {"first_s", seconds_to_the_ns(r.first)}});
    }
    return {{"keys", counter_.keys()}, {"logged_per_key", FindingCounter::kLoggedPerKey}, {"top", std::move(top)}};
}

}  // namespace hil
