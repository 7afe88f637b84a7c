// SPDX-License-Identifier: MIT
// A case's inputs (`inputs:`, `serial_ports:`): levels, button presses and signals on pins,
// bytes into a USART's RX at times or in reply to its TX (an expect/send list), checked
// against the case's board and MCU; every error names file and line.
#pragma once
#include <string>

#include "case_file.hpp"

namespace hil {

// Caps that keep a case from flooding a run.
constexpr double kMaxSignalHz = 200e3;          // a signal's frequency (square, pwm, sweep)
constexpr double kMinSignalHz = 0.01;
constexpr uint64_t kMaxInputEdges = 1'000'000;  // every pin input's edges together, per run
constexpr double kMinPulse_s = 100e-9;          // the shortest high or low time a signal may have
constexpr size_t kMaxInputs = 256;              // entries of `inputs`
constexpr size_t kMaxSerialBytes = 65536;       // every byte the inputs send, together
constexpr size_t kMaxSerialText = 4096;         // one entry's text, bytes or reply
constexpr size_t kMaxExpectText = 256;          // one expected pattern
constexpr unsigned kMaxI2cBytes = 256;          // an i2c_master action's write or read

// Reads `inputs` and `serial_ports` of the case's root into c.inputs (after the board, the
// duration and `link` are known).
void load_inputs(const Reader &r, const YAML::Node &root, const std::string &boards_dir, Case &c);

// The inputs' keys, as docs/CASES.md shows them.
std::string inputs_schema_markdown();

}  // namespace hil
