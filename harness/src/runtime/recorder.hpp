// SPDX-License-Identifier: MIT
// What a run records into its bundle: trace.csv (the plant and the firmware's telemetry at
// every step), events.tsv (the event log), uartN_tx.tsv (every byte the firmware sent on
// USARTn, for the link's, the console's and each serial port the case names) and console.txt (the console USART's bytes as text), each capped.
#pragma once
#include <string>
#include <vector>

#include "../../../firmware/link/link_protocol.hpp"
#include "../capped_file.hpp"
#include "hil/plant.hpp"
#include "hil/run_config.hpp"

namespace hil {

class Recorder {
public:
    // Opens the files in cfg.bundle_dir and writes their headers; records nothing if
    // !cfg.record. Throws std::runtime_error if a file cannot be written.
    explicit Recorder(const RunConfig &cfg);
    bool recording() const { return static_cast<bool>(events_); }  // the event log is kept
    bool tracing() const { return static_cast<bool>(trace_); }

    void event(Time t, const char *kind, const std::string &text);
    // One row at t: what the harness commanded, the plant's state, the firmware's last telemetry.
    // pins: the level of each of cfg.trace_pins (-1: undriven).
    void trace_row(Time t, double reference_rad, const RigState &s, const hlink::Telemetry &fw, const std::vector<int> &pins = {});
    void link_byte(Time t, uint8_t byte) { usart_byte(link_usart_, t, byte); }  // a byte the firmware sent on the link
    void usart_byte(unsigned usart, Time t, uint8_t byte);                        // one it sent on USARTn's TX pin
    void console_byte(uint8_t byte);       // a byte on the console, as console_text() renders it

    // The files that reached their cap, by name.
    std::vector<std::string> capped() const;
    void close();

private:
    RecordBudget budget_{0};
    static constexpr unsigned kUsarts = 4;  // USART1..USART4 (RM0091 27)
    CappedFile trace_, events_, console_;
    CappedFile ports_[kUsarts + 1];         // by USART number
    unsigned link_usart_ = 1;
};

}  // namespace hil
