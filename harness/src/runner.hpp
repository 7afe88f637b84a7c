// SPDX-License-Identifier: MIT
// One run: case + image -> bundle, by spawning QEMU with the rig library,
// bounded in wall time; the bundle written so far is kept on every outcome.
#pragma once
#include <string>

#include "case_file.hpp"
#include "image.hpp"

namespace hil {

// Where the built parts are (next to the hil binary unless overridden).
struct Installation {
    std::string qemu;         // qemu-system-arm with the stm32f072-rig machine
    std::string rig_library;  // libhilrig.so
    std::string firmware;     // the project's flight firmware ELF
    std::string rigs_dir;     // rig presets
    std::string coverage_plugin;  // libhil_coverage.so, the TCG plugin of --coverage
    static Installation locate();
};

// The CPU timing model: QEMU -icount shift. 2^5 ns = 32 ns per instruction,
// i.e. a 48 MHz Cortex-M0 averaging 1.5 cycles per instruction (one flash wait state).
constexpr int kIcountShift = 5;  // the nominal 32 ns per instruction
// icount shift for a case's instruction cost (32 ns -> 5 ... 256 ns -> 8).
int icount_shift(unsigned instruction_ns);
// A value for a QEMU option string (-M name,key=VALUE,...): each comma doubled, as QEMU reads it.
std::string qemu_opt_value(const std::string &value);

RunConfig make_run_config(const Case &c, const std::string &bundle_dir);

struct RunOutcome {
    bool ok = false;          // QEMU ran to the end of the case
    std::string error;        // why not
    double wall_s = 0;
};
RunOutcome run_emulator(const Installation &inst, const Case &c, const FlashImage &image, const std::string &bundle_dir);

}  // namespace hil
