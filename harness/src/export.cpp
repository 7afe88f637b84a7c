// SPDX-License-Identifier: MIT
// Bundle export (export.hpp). The VCD holds what a logic analyser on the board would
// capture: every pin the chip drove (the pin log: GPIO outputs, timer channels with their
// polarity, phase and dead time, named as the board names them), the link USART's TX at bit level (start, 8 data bits LSB first,
// stop), every NVIC input line the models drove, and
// each sensor I2C bus's SCL and SDA at wire level (from the bus analyser's segments). The trace-event
// JSON has a track per activity.
#include "export.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "case_file.hpp"
#include "runner.hpp"
#include "evaluate.hpp"
#include "pin_timeline.hpp"

namespace hil {
namespace {
constexpr size_t kMaxPinChanges = 2000000;  // per pin: a VCD stays one a viewer opens

// One frame's bit time: back-to-back bytes are one frame (10 bits) apart.
double uart_bit_ns(const std::vector<UartByte> &bytes) {
    int64_t best = 0;
    for (size_t i = 1; i < bytes.size(); ++i) {
        const int64_t d = bytes[i].end_ns - bytes[i - 1].end_ns;
        if (d > 0 && (best == 0 || d < best)) best = d;
    }
    return best > 0 ? best / 10.0 : 1e9 / 230400.0;
}

class Vcd {
public:
    // A signal; its identifier code is one or more printable characters (IEEE 1364 18.2.1).
    std::string add(const std::string &name, char initial) {
        std::string id;
        for (size_t n = names_.size();; n = n / 94 - 1) {
            id += static_cast<char>('!' + n % 94);
            if (n < 94) break;
        }
        names_.push_back({id, name, initial});
        return id;
    }
    void change(int64_t t, const std::string &id, int v) { changes_.push_back({t, id, v}); }  // v < 0: undriven
    size_t write(const std::string &path) {
        std::stable_sort(changes_.begin(), changes_.end(), [](const Change &a, const Change &b) { return a.t < b.t; });
        std::ofstream out(path);
        out << "$comment hilbench bundle pins (hil export) $end\n$timescale 1 ns $end\n$scope module board $end\n";
        for (const auto &s : names_) out << "$var wire 1 " << s.id << " " << s.name << " $end\n";
        out << "$upscope $end\n$enddefinitions $end\n#0\n$dumpvars\n";
        for (const auto &s : names_) out << s.initial << s.id << "\n";
        out << "$end\n";
        int64_t last = -1;
        for (const auto &c : changes_) {
            if (c.t != last) out << "#" << c.t << "\n";
            last = c.t;
            out << (c.v < 0 ? 'z' : static_cast<char>('0' + c.v)) << c.id << "\n";
        }
        if (!out) throw InputError("cannot write " + path);
        return changes_.size();
    }

private:
    struct Signal {
        std::string id, name;
        char initial;
    };
    struct Change {
        int64_t t;
        std::string id;
        int v;
    };
    std::vector<Signal> names_;
    std::vector<Change> changes_;
};

}  // namespace

ExportCounts export_bundle(const std::string &dir) {
    if (!std::ifstream(dir + "/events.tsv")) throw InputError(dir + "/events.tsv: missing (was the run recorded?)");
    const std::vector<Event> ev = read_events(dir + "/events.tsv");
    // The wiring the run had: which USART the link is, which bus each sensor address is on.
    const Board board = load_bundle_case(dir, Installation::locate().rigs_dir).board;
    const std::vector<UartByte> tx = read_uart(dir + "/" + link_tx_file(board));
    const int64_t end_ns = ev.empty() ? 0 : ev.back().t_ns;
    ExportCounts counts;

    // --- pins.vcd ---
    Vcd vcd;
    const std::string link_name = "usart" + std::to_string(board.link.usart ? board.link.usart : 1);
    const std::string utx = vcd.add(link_name + "_tx", '1');  // idle high
    std::map<int, std::string> irq_id;
    for (const auto &e : ev)
        if (e.kind == "irq") {
            const int line = std::atoi(e.detail.c_str() + 5);
            if (!irq_id.count(line)) irq_id[line] = "";
        }
    for (auto &[line, id] : irq_id) id = vcd.add("nvic_irq" + std::to_string(line), '0');
    // Each I2C bus a sensor sits on: its two lines, and the addresses on it.
    std::map<std::string, std::pair<std::string, std::string>> bus_lines;  // idle high
    std::map<unsigned, std::pair<std::string, std::string>> lines_of_address;
    for (const SensorWiring &s : board.sensors) {
        if (s.bus.rfind("i2c", 0) != 0) continue;
        if (!bus_lines.count(s.bus)) bus_lines[s.bus] = {vcd.add(s.bus + "_scl", '1'), vcd.add(s.bus + "_sda", '1')};
        lines_of_address[s.address] = bus_lines[s.bus];
    }
    // Every pin the chip drove (the pin log, runtime/pin_observer.hpp), named as the board
    // names it (ld3_red_PC6; the ESC inputs escN_pwm), undriven stretches as z.
    for (const auto &[pin, history] : pin_histories(ev)) {
        const std::string label = pin_label(board, pin);
        const bool esc = label.size() == 4 && label.rfind("esc", 0) == 0;
        const std::string id = vcd.add(esc ? label + "_pwm" : label == pin ? pin : label + "_" + pin, 'z');
        for (const PinChange &c : pin_changes(history, 0, end_ns, kMaxPinChanges)) vcd.change(c.t_ns, id, c.level);
    }
    // The link's TX: the recorded time is the end of the stop bit.
    const double bit = uart_bit_ns(tx);
    for (const auto &b : tx) {
        const double start = static_cast<double>(b.end_ns) - 10 * bit;
        int level = 0;  // start bit
        vcd.change(static_cast<int64_t>(start), utx, 0);
        for (int k = 0; k < 8; ++k) {
            const int v = (b.value >> k) & 1;
            if (v != level) vcd.change(static_cast<int64_t>(start + (k + 1) * bit), utx, v);
            level = v;
        }
        if (level != 1) vcd.change(static_cast<int64_t>(start + 9 * bit), utx, 1);  // stop bit
    }
    for (const auto &e : ev) {
        if (e.kind != "irq") continue;
        const int line = std::atoi(e.detail.c_str() + 5);
        vcd.change(e.t_ns, irq_id[line], e.detail.back() == '1' ? 1 : 0);
    }
    // Each I2C bus at wire level from the bus analyser's segments: START, address + R/W, ACK, each
    // byte MSB first with its ACK bit, clock stretching between bytes, repeated START or STOP.
    // A byte's nine clocks end at its recorded time; SDA changes while SCL is low.
    for (const auto &e : ev) {
        if (e.kind != "i2c_seg") continue;
        std::istringstream in(e.detail);
        std::string word, rw, ack, end_kind;
        unsigned addr = 0;
        int64_t p = 0, t0 = 0, stop_t = 0;
        in >> word >> addr >> rw >> ack >> word >> p >> word >> t0 >> end_kind;
        if (end_kind == "stop") in >> stop_t;
        in >> word;  // "bytes"
        if (p <= 0 || !lines_of_address.count(addr)) continue;
        const auto [scl, sda] = lines_of_address.at(addr);
        struct WireByte { unsigned value; bool nack; int64_t end; };
        std::vector<WireByte> bytes = {{(addr << 1) | (rw == "R" ? 1u : 0u), ack != "ack", t0}};
        for (std::string b; in >> b;) {
            const size_t k = b.find_first_of("+-");
            if (k == std::string::npos) continue;
            bytes.push_back({static_cast<unsigned>(std::stoul(b.substr(0, k))), b[k] == '-', t0 + std::stoll(b.substr(k + 1))});
        }
        if (rw == "R" && bytes.size() > 1 && end_kind == "stop") bytes.back().nack = true;  // the master NACKs the last byte
        const int64_t first = bytes.front().end - 9 * p;
        vcd.change(first - p, sda, 1);  // (repeated) START: SDA falls while SCL is high
        vcd.change(first - 3 * p / 4, scl, 1);
        vcd.change(first - p / 2, sda, 0);
        for (const auto &b : bytes) {
            for (int k = 0; k < 9; ++k) {
                const int64_t w = b.end - (9 - k) * p;
                const int bit = k < 8 ? static_cast<int>((b.value >> (7 - k)) & 1u) : (b.nack ? 1 : 0);
                vcd.change(w, scl, 0);
                vcd.change(w + p / 4, sda, bit);
                vcd.change(w + p / 2, scl, 1);
            }
            vcd.change(b.end, scl, 0);  // held low until the next byte (stretching included)
        }
        if (end_kind == "stop") {  // STOP: SDA rises while SCL is high
            vcd.change(stop_t - p, sda, 0);
            vcd.change(stop_t - p / 2, scl, 1);
            vcd.change(stop_t, sda, 1);
        }
    }
    counts.vcd_changes = vcd.write(dir + "/pins.vcd");

    // --- timing.perfetto.json (Chrome trace-event format; ts and dur in us) ---
    using nlohmann::json;
    json events = json::array();
    const auto us = [](int64_t ns) { return static_cast<double>(ns) * 1e-3; };
    const auto track = [&](int tid, const std::string &name) {
        events.push_back({{"ph", "M"}, {"pid", 1}, {"tid", tid}, {"name", "thread_name"}, {"args", {{"name", name}}}});
    };
    const auto slice = [&](int tid, const std::string &name, int64_t t0, int64_t t1, json args = json::object()) {
        events.push_back({{"ph", "X"}, {"pid", 1}, {"tid", tid}, {"name", name}, {"ts", us(t0)}, {"dur", us(t1 - t0)}, {"args", args}});
    };
    const auto instant = [&](int tid, const std::string &name, int64_t t, const std::string &detail) {
        events.push_back({{"ph", "i"}, {"s", "t"}, {"pid", 1}, {"tid", tid}, {"name", name}, {"ts", us(t)}, {"args", {{"detail", detail}}}});
    };
    events.push_back({{"ph", "M"}, {"pid", 1}, {"name", "process_name"}, {"args", {{"name", "hilbench: " + dir}}}});
    track(1, "control period: gyro sample -> PWM load");
    track(2, "sensor buses");
    track(3, "USART" + link_name.substr(5) + " TX frames");
    track(4, "link RX (bench -> firmware)");
    track(5, "faults");
    track(6, "chip: resets, boot, errors");
    for (const auto &[line, id] : irq_id) track(100 + line, "NVIC IRQ " + std::to_string(line) + " asserted");
    int64_t sample = -1;
    std::map<int, int64_t> irq_up;
    std::map<std::string, int64_t> fault_up;
    for (const auto &e : ev) {
        if (e.kind == "gyro_read") {
            if (sample < 0) sample = e.t_ns;
        } else if (e.kind == "pwm_load" && sample >= 0) {
            slice(1, "period", sample, e.t_ns, {{"latency_us", us(e.t_ns - sample)}});
            sample = -1;
        } else if (e.kind == "i2c" || e.kind == "gyro_read" || e.kind == "accel_read") {
            instant(2, e.kind, e.t_ns, e.detail);
        } else if (e.kind == "link_tx") {
            instant(4, "link_tx", e.t_ns, e.detail);
        } else if (e.kind == "fault_start") {
            fault_up[e.detail] = e.t_ns;
        } else if (e.kind == "fault_end" && fault_up.count(e.detail)) {
            slice(5, e.detail, fault_up[e.detail], e.t_ns);
            fault_up.erase(e.detail);
        } else if (e.kind == "irq") {
            const int line = std::atoi(e.detail.c_str() + 5);
            if (e.detail.back() == '1') irq_up[line] = e.t_ns;
            else if (irq_up.count(line)) {
                slice(100 + line, "IRQ " + std::to_string(line), irq_up[line], e.t_ns);
                irq_up.erase(line);
            }
        } else if (e.kind == "reset" || e.kind == "fw_boot" || e.kind == "fw_fault_report" || e.kind == "guest_error" || e.kind == "unmodelled" ||
                   e.kind == "watchdog" || e.kind == "flash") {
            instant(6, e.kind, e.t_ns, e.detail);
        }
    }
    // TX frames: bytes closer than two frame times belong together.
    for (size_t i = 0; i < tx.size();) {
        size_t j = i + 1;
        while (j < tx.size() && tx[j].end_ns - tx[j - 1].end_ns < static_cast<int64_t>(20 * bit)) ++j;
        slice(3, "frame " + std::to_string(j - i) + " bytes", tx[i].end_ns - static_cast<int64_t>(10 * bit), tx[j - 1].end_ns);
        i = j;
    }
    counts.trace_events = events.size();
    std::ofstream out(dir + "/timing.perfetto.json");
    out << json{{"traceEvents", events}, {"displayTimeUnit", "ns"}}.dump() << "\n";
    if (!out) throw InputError("cannot write " + dir + "/timing.perfetto.json");
    return counts;
}

}  // namespace hil
