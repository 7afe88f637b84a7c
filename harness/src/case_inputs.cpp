// SPDX-License-Identifier: MIT
// A case's inputs (case_inputs.hpp): each entry of `inputs` is one action on a pin or a
// serial port, read through the key table below (the docs show the same rows).
#include "case_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "board_file.hpp"
#include "hil/input_schedule.hpp"
#include "hil/rc_frames.hpp"
#include "rc_inputs.hpp"
#include "runtime/virtual_time.hpp"

namespace hil {

namespace {

// One key an input entry may have: its unit and range (numbers), and what it means.
struct InputKey {
    const char *key, *unit;
    double min, max;  // a number's range (max 0: not a number)
    const char *meaning;
};

const std::vector<InputKey> &input_keys() {
    static const std::vector<InputKey> keys = {
        {"at_s", "s", 0, 3600, "when the action starts (at most duration_s)"},
        {"pin", "", 0, 0, "a pin of the board's MCU (PA0 ... PF1) or a button of the board by name (any case: USER is user)"},
        {"level", "", 0, 0, "high, low, or released (the pin follows its pull again)"},
        {"press_s", "s", 1e-6, 3600, "a press: the pin at its active level this long, then back to its inactive level (held from power-on)"},
        {"active", "", 0, 0, "a press on a pin that is not a button: the pressed level, high (default) or low"},
        {"signal", "", 0, 0, "square, pwm, pulses or sweep: edges computed from their index, to the ns"},
        {"until_s", "s", 0, 3600, "square, pwm, sweep: when the signal stops (the pin low from then); default duration_s"},
        {"freq_hz", "Hz", kMinSignalHz, kMaxSignalHz, "square, pwm: the frequency"},
        {"duty", "fraction", 0.001, 0.999, "pwm: the high fraction of each period"},
        {"count", "", 1, 1e6, "pulses: how many"},
        {"width_s", "s", kMinPulse_s, 3600, "pulses: each one's high time"},
        {"period_s", "s", 2 * kMinPulse_s, 3600, "pulses: rising edge to rising edge (more than width_s)"},
        {"from_hz", "Hz", kMinSignalHz, kMaxSignalHz, "sweep: the frequency at at_s"},
        {"to_hz", "Hz", kMinSignalHz, kMaxSignalHz, "sweep: the frequency at until_s, linear in time between"},
        {"usart", "", 0, 0, "usart1, usart2, or the board's link or console"},
        {"text", "", 0, 0, "bytes to send: the text as written (YAML escapes: \"\\n\"); at most 4096"},
        {"bytes", "", 0, 255, "bytes to send, a list of numbers 0-255 or 0x00-0xFF; at most 4096"},
        {"expect", "", 0, 0, "an expect/send step: this text (at most 256 bytes) seen in the USART's TX, after the previous step's"},
        {"send", "", 0, 0, "the step's reply, sent to the USART's RX"},
        {"delay_s", "s", 0, 60, "the step's reply this long after the pattern's last byte (default 0)"},
        {"i2c_master", "", 0, 0, "the bench as master of this bus (i2c1 or i2c2, named in the board's buses) towards the chip's I2C as a slave"},
        {"address", "", 0, 1023, "i2c_master: the slave address, 0x00-0x7F (or 0x000-0x3FF with address_bits 10)"},
        {"address_bits", "", 7, 10, "i2c_master: 7 (default) or 10"},
        {"write", "", 0, 255, "i2c_master: bytes written after the address with W, 0-255 or 0x00-0xFF; at most 256"},
        {"read", "", 0, 256, "i2c_master: bytes read (after a repeated START with R if something was written)"},
        {"bus_hz", "Hz", 1e3, 1e6, "i2c_master: the SCL frequency (default 100000)"},
        {"stretch_timeout_s", "s", 1e-6, 1, "i2c_master: how long the master waits while the slave stretches SCL (default 0.025)"},
        {"rc", "", 0, 0, "an RC receiver's output: sbus or crsf (on `usart`), ppm (on `pin`), pwm (one pin a channel, `pins`); see RC receivers"},
        {"pins", "", 0, 0, "rc pwm: the channels' pins, channel 1 first"},
        {"channels", "", 0, 0, "rc: channel number -> us, {points: [[t_s, us], ...]} or {reference: {range_rad: [lo, hi]}}"},
        {"frame_interval_ms", "ms", 1, 100, "rc: one frame this often (default sbus 7, crsf 4, ppm 22.5, pwm 20)"},
        {"failsafe_s", "s", 0, 3600, "rc sbus: [from, to]: the frames starting then carry the frame-lost and failsafe flags"},
    };
    return keys;
}

const InputKey &key_row(const std::string &k) {
    for (const auto &row : input_keys())
        if (k == row.key) return row;
    throw std::logic_error("input_keys() has no '" + k + "'");
}

// The keys each kind of entry takes (the first ones are required).
struct EntryKind {
    const char *name;
    std::vector<const char *> required, optional;
};
const std::vector<EntryKind> &entry_kinds() {
    static const std::vector<EntryKind> kinds = {
        {"level", {"at_s", "pin", "level"}, {}},
        {"press", {"at_s", "pin", "press_s"}, {"active"}},
        {"square", {"at_s", "pin", "signal", "freq_hz"}, {"until_s"}},
        {"pwm", {"at_s", "pin", "signal", "freq_hz", "duty"}, {"until_s"}},
        {"pulses", {"at_s", "pin", "signal", "count", "width_s", "period_s"}, {}},
        {"sweep", {"at_s", "pin", "signal", "from_hz", "to_hz"}, {"until_s"}},
        {"send", {"at_s", "usart"}, {"text", "bytes"}},
        {"expect", {"usart", "expect", "send"}, {"delay_s"}},
        {"i2c_master", {"at_s", "i2c_master", "address"}, {"write", "read", "bus_hz", "address_bits", "stretch_timeout_s"}},
        {"rc", {"at_s", "rc"}, {"usart", "pin", "pins", "channels", "frame_interval_ms", "until_s", "failsafe_s"}},
    };
    return kinds;
}

// A text as the event log shows it: printable ASCII, the rest escaped, at most 48 characters.
std::string shown_text(const std::vector<uint8_t> &bytes) {
    std::string out = "\"";
    for (uint8_t b : bytes) {
        if (out.size() > 48) {
            out += "...";
            break;
        }
        if (b == '\n') out += "\\n";
        else if (b == '\r') out += "\\r";
        else if (b == '"' || b == '\\') out += std::string("\\") + static_cast<char>(b);
        else if (b >= 0x20 && b < 0x7F) out += static_cast<char>(b);
        else {
            char h[8];
            std::snprintf(h, sizeof h, "\\x%02X", b);
            out += h;
        }
    }
    return out + "\"";
}

std::string lower(std::string s) {
    for (char &ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return s;
}

std::string seconds_text(double s) {
    std::ostringstream o;
    o.precision(9);
    o << s;
    return o.str() + " s";
}

bool same_pin(const BoardPin &a, const BoardPin &b) { return a.port == b.port && a.pin == b.pin; }

class InputsReader {
public:
    InputsReader(const Reader &r, const std::string &boards_dir, Case &c) : r_(r), boards_dir_(boards_dir), c_(c) { board_pins(); }

    void ports(const YAML::Node &map) {
        if (!map) return;
        if (!map.IsMap()) r_.fail(map, "'serial_ports' is a mapping usartN: {rx, tx, baud}");
        for (const auto &kv : map) {
            const unsigned n = usart_number(kv.first, false);
            r_.only(kv.second, "serial_ports." + kv.first.Scalar(), {"rx", "tx", "baud"});
            SerialPort &p = port(n);
            const std::string sig = "USART" + std::to_string(n) + "_";
            for (const char *which : {"rx", "tx"}) {
                const YAML::Node pn = kv.second[which];
                if (!pn) continue;
                BoardPin &pin = std::string(which) == "rx" ? p.rx : p.tx;
                if (pin.wired())
                    r_.fail(pn, "the board wires USART" + std::to_string(n) + "'s " + which + " (" + pin.name() + "): give only 'baud' here");
                pin = free_pin(pn, "serial_ports." + kv.first.Scalar() + "." + which, sig + (std::string(which) == "rx" ? "RX" : "TX"));
                port_pins_.push_back({pin, "USART" + std::to_string(n) + "'s " + which + " (serial_ports)"});
            }
            if (kv.second["baud"]) {
                p.baud = r_.number(kv.second["baud"], "baud", 1200, 3e6);
                baud_given_.insert(n);
            }
        }
    }

    void entries(const YAML::Node &list) {
        if (!list) return;
        if (!list.IsSequence()) r_.fail(list, "'inputs' is a list of actions ({at_s, pin, level}, {at_s, pin, press_s}, ...)");
        if (list.size() > kMaxInputs) r_.fail(list, "at most " + std::to_string(kMaxInputs) + " inputs");
        for (const auto &n : list) entry(n);
        check_overlaps();
        uint64_t edges = 0;
        for (size_t i = 0; i < c_.inputs.pins.size(); ++i) {
            edges += edge_count(c_.inputs.pins[i]);
            if (edges > kMaxInputEdges)
                r_.fail(pin_nodes_[i], "the inputs reach " + std::to_string(edges) + " edges with this one, past the cap of " +
                                           std::to_string(kMaxInputEdges) + " a run (a lower frequency or a shorter signal)");
        }
        size_t bytes = 0;
        for (const auto &s : c_.inputs.sends)
            if (!rc_usarts_.count(s.usart)) bytes += s.bytes.size();  // an RC receiver's frames: capped by kMaxRcFrames
        for (const auto &e : c_.inputs.expects) bytes += e.send.size();
        if (bytes > kMaxSerialBytes) r_.fail(list, "the inputs send " + std::to_string(bytes) + " bytes, past the cap of " + std::to_string(kMaxSerialBytes));
        // Every port goes to the run: the bench records what the firmware sends on each (uartN_tx.tsv).
    }

private:
    // The pins the board already drives or uses: nothing of the case may drive them.
    void board_pins() {
        const Board &b = c_.board;
        for (const auto &e : b.escs) taken_.push_back({e.pin, "motor " + std::to_string(e.motor) + "'s ESC output"});
        for (const auto &s : b.sensors) {
            if (s.data_ready.wired()) taken_.push_back({s.data_ready, "the " + s.role + "'s data-ready output"});
            for (const auto &[name, pin] : s.other_pins) taken_.push_back({pin, "the " + s.role + "'s " + name + " output"});
            if (s.cs.wired()) taken_.push_back({s.cs, "the " + s.role + "'s chip select"});
        }
        for (const auto &w : b.buses)
            for (const BoardPin *p : {&w.scl, &w.sda, &w.sck, &w.miso, &w.mosi})
                if (p->wired()) taken_.push_back({*p, w.bus + "'s line"});
        for (const UsartWiring *u : {&b.link, &b.console}) {
            if (u->tx.wired()) taken_.push_back({u->tx, "USART" + std::to_string(u->usart) + "'s TX"});
            if (u->rx.wired()) taken_.push_back({u->rx, "USART" + std::to_string(u->usart) + "'s RX"});
        }
        for (const auto &l : b.leds) taken_.push_back({l.pin, "LED " + l.name + " (an output)"});
        for (const auto &d : b.debug) taken_.push_back({d.pin, "debug pin " + d.name});
        if (b.rc_input.rx.wired()) taken_.push_back({b.rc_input.rx, "the RC receiver's line (rc_input): drive it with an rc input on usart" + std::to_string(b.rc_input.usart)});
    }
    std::string taken_by(const BoardPin &p) const {
        for (const auto &[pin, what] : taken_)
            if (same_pin(pin, p)) return what;
        if (c_.board.crystal_hz && p.port == 'F' - 'A' && p.pin <= 1) return "the crystal's (OSC_IN/OSC_OUT)";
        return "";
    }

    // A pin a case may drive or give to a USART: on the MCU, not one the board uses.
    BoardPin free_pin(const YAML::Node &n, const std::string &what, const std::string &signal) {
        const std::string name = r_.text(n, what, 16);
        BoardPin p;
        std::string why;
        if (!mcu_pin(c_.board, boards_dir_, name, signal, p, why)) r_.fail(n, what + ": " + why);
        if (const std::string use = taken_by(p); !use.empty())
            r_.fail(n, what + ": " + p.name() + " is " + use + " on board " + c_.board.name + "; the bench drives no pin the board drives");
        for (const auto &[pin, use] : port_pins_)
            if (same_pin(pin, p)) r_.fail(n, what + ": " + p.name() + " is " + use);
        return p;
    }

    // A pin input's pin: a button by name, or a pin; label for the log, active level of a button.
    BoardPin input_pin(const YAML::Node &n, std::string &label, const NamedPin *&button) {
        const std::string name = r_.text(n, "pin", 32);
        button = nullptr;
        for (const auto &b : c_.board.buttons)
            if (lower(b.name) == lower(name)) button = &b;
        const bool pin_form = name.size() >= 3 && name[0] == 'P' && name[1] >= 'A' && name[1] <= 'F' &&
                              name.find_first_not_of("0123456789", 2) == std::string::npos;
        if (button) {
            label = button->name + " (" + button->pin.name() + ")";
            return button->pin;
        }
        if (!pin_form) {
            std::string known;
            for (const auto &b : c_.board.buttons) known += (known.empty() ? "" : ", ") + b.name;
            r_.fail(n, "'pin': board " + c_.board.name + " has no button " + r_.quoted(name) + " (its buttons: " +
                           (known.empty() ? "none" : known) + "), and it is not a pin name (PA0 ...)");
        }
        const BoardPin p = free_pin(n, "pin", "");
        for (const auto &b : c_.board.buttons)
            if (same_pin(b.pin, p)) button = &b;
        label = button ? button->name + " (" + p.name() + ")" : p.name();
        return p;
    }

    double num(const YAML::Node &entry, const char *key) const {
        const InputKey &row = key_row(key);
        double max = row.max;
        if (std::string(row.unit) == "s" && (std::string(key) == "at_s" || std::string(key) == "until_s")) max = c_.duration_s;
        return r_.number(entry[key], key, row.min, max);
    }

    void entry(const YAML::Node &n) {
        if (!n.IsMap()) r_.fail(n, "an input is a mapping ({at_s: 0.1, pin: PC5, level: low}, ...)");
        const EntryKind *kind = nullptr;
        const char *kind_name = n["rc"]           ? "rc"
                                : n["level"]      ? "level"
                                : n["press_s"]    ? "press"
                                : n["expect"]     ? "expect"
                                : n["usart"]      ? "send"
                                : n["i2c_master"] ? "i2c_master"
                                                  : nullptr;
        if (n["signal"]) {
            const std::string s = r_.text(n["signal"], "signal", 16);
            if (s != "square" && s != "pwm" && s != "pulses" && s != "sweep")
                r_.fail(n["signal"], "'signal' is square, pwm, pulses or sweep, not " + r_.quoted(s));
            signal_kind_ = s;
            kind_name = signal_kind_.c_str();
        }
        if (!kind_name)
            r_.fail(n, "an input needs one of 'level', 'press_s', 'signal' (a pin), 'usart' with 'text'/'bytes' or 'expect', or 'i2c_master'");
        for (const auto &k : entry_kinds())
            if (kind_name == std::string(k.name)) kind = &k;
        std::vector<std::string> allowed(kind->required.begin(), kind->required.end());
        allowed.insert(allowed.end(), kind->optional.begin(), kind->optional.end());
        r_.only(n, std::string("a ") + kind->name + " input", allowed);
        for (const char *k : kind->required)
            if (!n[k]) r_.fail(n, std::string("a ") + kind->name + " input needs '" + k + "'");
        const std::string kn = kind->name;
        if (kn == "send" || kn == "expect") return serial_entry(n, kn);
        if (kn == "i2c_master") return i2c_master_entry(n);
        if (kn == "rc") return rc_entry(n);
        pin_entry(n, kn);
    }

    // A number as datasheets write it (0x42) or in decimal, whole, within [min, max].
    unsigned whole(const YAML::Node &x, const char *key, double min, double max) {
        const std::string t = x.IsScalar() ? x.Scalar() : "";
        if (t.size() > 2 && t.size() <= 6 && (t.rfind("0x", 0) == 0 || t.rfind("0X", 0) == 0) &&
            t.find_first_not_of("0123456789abcdefABCDEF", 2) == std::string::npos) {
            const unsigned long v = std::stoul(t.substr(2), nullptr, 16);
            if (v < min || v > max) r_.fail(x, std::string("'") + key + "' is " + t + ", out of its range [" + std::to_string(static_cast<int>(min)) + ", " + std::to_string(static_cast<int>(max)) + "]");
            return static_cast<unsigned>(v);
        }
        const double v = r_.number(x, key, min, max);
        if (v != std::floor(v)) r_.fail(x, std::string("'") + key + "' is a whole number");
        return static_cast<unsigned>(v);
    }

    // An RC receiver (rc_inputs.hpp): SBUS or CRSF frames into a USART's RX, a PPM train on a
    // pin, or one PWM pulse train a channel pin; one `input` event.
    void rc_entry(const YAML::Node &n) {
        const std::string name = r_.text(n["rc"], "rc", 16);
        const RcProtocolSpec *spec = find_rc_protocol(name);
        if (!spec) r_.fail(n["rc"], "'rc' is sbus, crsf, ppm or pwm, not " + r_.quoted(name));
        const std::string where = spec->serial ? "usart" : name == "ppm" ? "pin" : "pins";
        for (const char *k : {"usart", "pin", "pins"})
            if (k != where && n[k]) r_.fail(n[k], "rc " + name + " takes '" + where + "', not '" + k + "'");
        if (!n[where]) r_.fail(n, "rc " + name + " needs '" + where + "'");
        const double at_s = num(n, "at_s");
        const double until_s = n["until_s"] ? num(n, "until_s") : c_.duration_s;
        if (until_s <= at_s) r_.fail(n["until_s"] ? n["until_s"] : n, "'until_s' must come after 'at_s'");
        const double interval_ms = n["frame_interval_ms"] ? num(n, "frame_interval_ms") : spec->default_interval_ms;
        if (interval_ms < spec->min_interval_ms)
            r_.fail(n["frame_interval_ms"], "rc " + name + " needs at least " + seconds_text(spec->min_interval_ms / 1000) + " a frame");
        const int64_t interval_ns = ns_from_seconds(interval_ms / 1000);
        const std::vector<int64_t> frames = rc_frame_times(ns_from_seconds(at_s), ns_from_seconds(until_s), interval_ns);
        if (frames.size() > kMaxRcFrames)
            r_.fail(n, "rc " + name + " makes " + std::to_string(frames.size()) + " frames, past the cap of " + std::to_string(kMaxRcFrames) +
                           " (a longer frame_interval_ms or a shorter until_s)");
        std::ostringstream what;
        what << "rc " << name << " every " << interval_ms << " ms until " << seconds_text(until_s);
        int64_t failsafe_from = 0, failsafe_to = 0;  // SBUS: the frames starting in [from, to) flag failsafe
        if (const YAML::Node fs = n["failsafe_s"]) {
            if (name != "sbus") r_.fail(fs, "'failsafe_s' is SBUS's (its flags byte)");
            if (!fs.IsSequence() || fs.size() != 2) r_.fail(fs, "'failsafe_s' is [from, to] in seconds");
            const double from = r_.number(fs[0], "failsafe_s", 0, c_.duration_s), to = r_.number(fs[1], "failsafe_s", 0, c_.duration_s);
            if (!(to > from)) r_.fail(fs, "'failsafe_s' is [from, to] with from < to");
            failsafe_from = ns_from_seconds(from);
            failsafe_to = ns_from_seconds(to);
        }
        if (spec->serial) {
            const unsigned u = usart_number(n["usart"], true);
            const std::string un = "usart" + std::to_string(u);
            if (c_.link && c_.board.link.usart == u)
                r_.fail(n["usart"], un + " is the board's link, which the bench's link partner drives: set 'link: false' to use it here");
            if (baud_given_.count(u)) r_.fail(n["usart"], "rc " + name + " sets " + un + "'s baud and format: give no baud for it in serial_ports");
            if (rc_usarts_.count(u)) r_.fail(n["usart"], un + " already carries the rc input at line " + std::to_string(rc_usarts_[u] + 1));
            if (serial_users_.count(u)) r_.fail(n["usart"], un + " already takes the input at line " + std::to_string(serial_users_[u] + 1) + "; an RC receiver's line is its own");
            rc_usarts_[u] = n.Mark().line;
            SerialPort &p = port(u);
            if (!p.rx.wired())
                r_.fail(n["usart"], "board " + c_.board.name + " wires no RX pin to " + un + " (rc_input) : give it in serial_ports (" + un + ": {rx: PIN})");
            if (name == "sbus") {
                p.baud = rc::kSbusBaud;
                p.parity = 1;
                p.stop_bits = 2;
                p.inverted = true;
            } else {
                p.baud = rc::kCrsfBaud;
            }
            const std::vector<RcChannel> ch = load_rc_channels(r_, n["channels"], spec->channels, c_);
            what << " into " << un << " RX (" << p.rx.name() << ")";
            if (failsafe_to > failsafe_from)
                what << ", failsafe from " << seconds_text(static_cast<double>(failsafe_from) / 1e9) << " to "
                     << seconds_text(static_cast<double>(failsafe_to) / 1e9);
            for (int64_t t : frames) {
                SerialSend s;
                s.usart = u;
                s.at_ns = t;
                const bool failsafe = t >= failsafe_from && t < failsafe_to;
                s.bytes = rc_serial_frame(name, ch, static_cast<double>(t) / 1e9, c_, failsafe ? rc::kSbusFailsafe | rc::kSbusFrameLost : 0);
                if (t == frames.front()) s.what = what.str();  // one input event; the driver logs no empty what
                c_.inputs.sends.push_back(std::move(s));
            }
            return;
        }
        std::vector<std::pair<YAML::Node, BoardPin>> pins;
        if (name == "ppm") {
            pins.push_back({n["pin"], free_pin(n["pin"], "pin", "")});
        } else {
            const YAML::Node pl = n["pins"];
            if (!pl.IsSequence() || pl.size() == 0 || pl.size() > rc::kChannels) r_.fail(pl, "'pins' is a list of 1 to 16 pins, channel 1's first");
            for (const auto &x : pl) pins.push_back({x, free_pin(x, "pins", "")});
        }
        const std::vector<RcChannel> ch = load_rc_channels(r_, n["channels"], name == "ppm" ? kPpmChannels : static_cast<unsigned>(pins.size()), c_);
        for (size_t i = 0; i < pins.size(); ++i) {
            PinInput in;
            in.kind = PinInput::Kind::train;
            in.pin = pins[i].second;
            in.edges_ns = name == "ppm" ? rc_ppm_edges(ch, frames, c_) : rc_pwm_edges(ch[i], frames, c_);
            in.start_ns = in.edges_ns.front();
            in.stop_ns = in.edges_ns.back();
            in.label = in.pin.name() + " " + what.str() + (name == "pwm" ? " channel " + std::to_string(i + 1) : "");
            c_.inputs.pins.push_back(in);
            pin_nodes_.push_back(pins[i].first);
        }
    }

    // The bench as the bus's master (I2cBenchMaster): the bus as the board wires it, the address
    // in its range, the bytes; logged as one input action, the outcome an i2c_master event.
    void i2c_master_entry(const YAML::Node &n) {
        I2cMasterInput m;
        const std::string bus = lower(r_.text(n["i2c_master"], "i2c_master", 8));
        if (bus != "i2c1" && bus != "i2c2") r_.fail(n["i2c_master"], "'i2c_master' is i2c1 or i2c2 (the bus), not " + r_.quoted(bus));
        const BusWiring *w = c_.board.bus(bus);
        if (!w || !w->scl.wired() || !w->sda.wired())
            r_.fail(n["i2c_master"], "board " + c_.board.name + " does not wire " + bus + " (its buses: give " + bus + ": {scl: PIN, sda: PIN})");
        m.bus = bus == "i2c1" ? 1 : 2;
        m.scl = w->scl;
        m.sda = w->sda;
        m.at_ns = ns_from_seconds(num(n, "at_s"));
        const unsigned bits = n["address_bits"] ? whole(n["address_bits"], "address_bits", 7, 10) : 7;
        if (bits != 7 && bits != 10) r_.fail(n["address_bits"], "'address_bits' is 7 or 10");
        m.ten_bit = bits == 10;
        m.address = static_cast<uint16_t>(whole(n["address"], "address", 0, m.ten_bit ? 1023 : 127));
        if (n["write"]) {
            if (!n["write"].IsSequence()) r_.fail(n["write"], "'write' is a list of bytes 0-255 (or 0x00-0xFF)");
            if (n["write"].size() > kMaxI2cBytes) r_.fail(n["write"], "'write' holds at most " + std::to_string(kMaxI2cBytes) + " bytes");
            for (const auto &x : n["write"]) m.write.push_back(static_cast<uint8_t>(whole(x, "write", 0, 255)));
        }
        m.read = n["read"] ? whole(n["read"], "read", 0, kMaxI2cBytes) : 0;
        if (n["bus_hz"]) m.bus_hz = num(n, "bus_hz");
        if (n["stretch_timeout_s"]) m.stretch_timeout_ns = ns_from_seconds(num(n, "stretch_timeout_s"));
        std::ostringstream what;
        char addr[8];
        std::snprintf(addr, sizeof addr, "0x%0*X", m.ten_bit ? 3 : 2, m.address);
        what << "i2c_master I2C" << m.bus << " " << addr;
        if (!m.write.empty()) {
            what << " write";
            for (uint8_t b : m.write) {
                char h[4];
                std::snprintf(h, sizeof h, "%02X", b);
                what << " " << h;
            }
        }
        if (m.read) what << " read " << m.read;
        what << " at " << m.bus_hz << " Hz";
        m.what = what.str();
        c_.inputs.i2c_masters.push_back(m);
    }

    void pin_entry(const YAML::Node &n, const std::string &kind) {
        PinInput in;
        const NamedPin *button = nullptr;
        std::string label;
        in.pin = input_pin(n["pin"], label, button);
        const double at_s = num(n, "at_s");
        in.start_ns = ns_from_seconds(at_s);
        std::ostringstream what;
        what << label << " ";
        const auto until = [&] {
            const double u = n["until_s"] ? num(n, "until_s") : c_.duration_s;
            if (u <= at_s) r_.fail(n["until_s"] ? n["until_s"] : n, "'until_s' must come after 'at_s'");
            in.stop_ns = ns_from_seconds(u);
            return u;
        };
        const auto check_times = [&](double high_s, double low_s) {
            if (high_s < kMinPulse_s || low_s < kMinPulse_s)
                r_.fail(n, "the signal is high " + seconds_text(high_s) + " and low " + seconds_text(low_s) +
                               " a cycle; each must be at least " + seconds_text(kMinPulse_s));
        };
        if (kind == "level") {
            const std::string l = r_.text(n["level"], "level", 16);
            if (l != "high" && l != "low" && l != "released") r_.fail(n["level"], "'level' is high, low or released");
            in.kind = PinInput::Kind::level;
            in.level = l == "high" ? 1 : l == "low" ? 0 : -1;
            in.stop_ns = in.start_ns;
            what << "level " << l;
        } else if (kind == "press") {
            in.kind = PinInput::Kind::press;
            bool active_high = button ? button->active_high : true;
            if (n["active"]) {
                if (button) r_.fail(n["active"], "'active': " + button->name + " is a button of the board, active " +
                                                     (button->active_high ? "high" : "low") + " as the board says");
                const std::string a = r_.text(n["active"], "active", 8);
                if (a != "high" && a != "low") r_.fail(n["active"], "'active' is high or low");
                active_high = a == "high";
            }
            in.level = active_high ? 1 : 0;
            const double press = num(n, "press_s");
            if (at_s + press > c_.duration_s) r_.fail(n["press_s"], "the press ends after the run (duration_s " + seconds_text(c_.duration_s) + ")");
            in.stop_ns = ns_from_seconds(at_s + press);
            what << "press " << seconds_text(press) << " (active " << (active_high ? "high" : "low") << ")";
        } else if (kind == "square" || kind == "pwm") {
            in.kind = kind == "square" ? PinInput::Kind::square : PinInput::Kind::pwm;
            in.freq_hz = num(n, "freq_hz");
            in.duty = kind == "pwm" ? num(n, "duty") : 0.5;
            check_times(in.duty / in.freq_hz, (1 - in.duty) / in.freq_hz);
            const double u = until();
            what << kind << " " << in.freq_hz << " Hz";
            if (kind == "pwm") what << " duty " << in.duty;
            what << " until " << seconds_text(u);
        } else if (kind == "pulses") {
            in.kind = PinInput::Kind::pulses;
            const double count = num(n, "count");
            if (count != std::floor(count)) r_.fail(n["count"], "'count' is a whole number");
            in.count = static_cast<uint64_t>(count);
            const double width = num(n, "width_s"), period = num(n, "period_s");
            check_times(width, period - width);
            in.width_ns = ns_from_seconds(width);
            in.period_ns = ns_from_seconds(period);
            const double end_s = at_s + (count - 1) * period + width;
            if (end_s > c_.duration_s) r_.fail(n, "the pulses end at " + seconds_text(end_s) + ", after the run (duration_s " + seconds_text(c_.duration_s) + ")");
            in.stop_ns = in.start_ns + static_cast<int64_t>(in.count - 1) * in.period_ns + in.width_ns;
            what << "pulses " << in.count << " x " << seconds_text(width) << " every " << seconds_text(period);
        } else {  // sweep
            in.kind = PinInput::Kind::sweep;
            in.freq_hz = num(n, "from_hz");
            in.to_hz = num(n, "to_hz");
            const double top = std::max(in.freq_hz, in.to_hz);
            check_times(0.5 / top, 0.5 / top);
            const double u = until();
            what << "sweep " << in.freq_hz << " Hz to " << in.to_hz << " Hz until " << seconds_text(u);
        }
        in.label = what.str();
        c_.inputs.pins.push_back(in);
        pin_nodes_.push_back(n);
    }

    // Two actions on one pin may not overlap: a level is an instant, a press or a signal its span.
    void check_overlaps() const {
        const auto &pins = c_.inputs.pins;
        for (size_t i = 0; i < pins.size(); ++i)
            for (size_t j = 0; j < i; ++j) {
                const PinInput &a = pins[i], &b = pins[j];
                if (!same_pin(a.pin, b.pin)) continue;
                if (a.start_ns <= b.stop_ns && b.start_ns <= a.stop_ns)
                    r_.fail(pin_nodes_[i], "this input on " + a.pin.name() + " overlaps the one at line " +
                                               std::to_string(pin_nodes_[j].Mark().line + 1) + " (" + b.label + ")");
            }
    }

    // usart1 | usart2 (serial_ports keys), or link | console too (an input's usart).
    unsigned usart_number(const YAML::Node &n, bool by_role) {
        const std::string u = r_.text(n, "usart", 16);
        const Board &b = c_.board;
        if (by_role && u == "link") {
            if (!b.link.usart) r_.fail(n, "board " + b.name + " has no link USART");
            return b.link.usart;
        }
        if (by_role && u == "console") {
            if (!b.console.usart) r_.fail(n, "board " + b.name + " has no console USART");
            return b.console.usart;
        }
        if (u != "usart1" && u != "usart2")
            r_.fail(n, "'usart' is usart1 or usart2 (the USARTs the bench models)" + std::string(by_role ? ", link or console" : "") +
                           ", not " + r_.quoted(u));
        return static_cast<unsigned>(u.back() - '0');
    }

    // A USART's port as the board wires it, with the case's pins and baud on top.
    SerialPort &port(unsigned n) {
        for (auto &p : c_.inputs.ports)
            if (p.usart == n) return p;
        SerialPort p;
        p.usart = n;
        const Board &b = c_.board;
        if (b.link.usart == n) {
            p.rx = b.link.rx;
            p.tx = b.link.tx;
            p.baud = b.link.baud;
        } else if (b.console.usart == n) {
            p.tx = b.console.tx;
        }
        if (b.rc_input.usart == n && b.rc_input.rx.wired()) p.rx = b.rc_input.rx;  // the receiver's line, as the board wires it
        c_.inputs.ports.push_back(p);
        return c_.inputs.ports.back();
    }

    std::vector<uint8_t> bytes_of(const YAML::Node &n, const char *key) {
        std::vector<uint8_t> out;
        if (std::string(key) == "bytes") {
            if (!n.IsSequence()) r_.fail(n, "'bytes' is a list of numbers 0-255");
            if (n.size() > kMaxSerialText) r_.fail(n, "'bytes' holds at most " + std::to_string(kMaxSerialText));
            for (const auto &x : n) {
                // A byte as datasheets write it (0x55) or in decimal.
                const std::string t = x.IsScalar() ? x.Scalar() : "";
                if (t.size() > 2 && t.size() <= 4 && (t.rfind("0x", 0) == 0 || t.rfind("0X", 0) == 0) &&
                    t.find_first_not_of("0123456789abcdefABCDEF", 2) == std::string::npos) {
                    out.push_back(static_cast<uint8_t>(std::stoul(t.substr(2), nullptr, 16)));
                    continue;
                }
                const double v = r_.number(x, "bytes", 0, 255);
                if (v != std::floor(v)) r_.fail(x, "'bytes' are whole numbers 0-255 (or 0x00-0xFF)");
                out.push_back(static_cast<uint8_t>(v));
            }
            return out;
        }
        const std::string t = r_.text(n, key, std::string(key) == "expect" ? kMaxExpectText : kMaxSerialText);
        if (t.empty()) r_.fail(n, std::string("'") + key + "' is empty");
        return std::vector<uint8_t>(t.begin(), t.end());
    }

    void serial_entry(const YAML::Node &n, const std::string &kind) {
        const unsigned u = usart_number(n["usart"], true);
        const std::string name = "usart" + std::to_string(u);
        if (c_.link && c_.board.link.usart == u)
            r_.fail(n["usart"], name + " is the board's link, which the bench's link partner drives: set 'link: false' to use it here");
        if (rc_usarts_.count(u)) r_.fail(n["usart"], name + " carries the rc input at line " + std::to_string(rc_usarts_[u] + 1) + "; an RC receiver's line is its own");
        serial_users_.emplace(u, n.Mark().line);
        SerialPort &p = port(u);
        if (!p.rx.wired())
            r_.fail(n["usart"], "board " + c_.board.name + " wires no RX pin to " + name + ": give it in serial_ports (" + name + ": {rx: PIN})");
        if (c_.board.link.usart != u && !baud_given_.count(u))
            r_.fail(n["usart"], name + " is not the board's link, so the bench knows no baud for it: give it in serial_ports (" + name + ": {baud: 115200})");
        if (kind == "send") {
            if (!!n["text"] == !!n["bytes"]) r_.fail(n, "a send input needs 'text' or 'bytes' (one of them)");
            SerialSend s;
            s.usart = u;
            s.at_ns = ns_from_seconds(num(n, "at_s"));
            s.bytes = bytes_of(n["text"] ? n["text"] : n["bytes"], n["text"] ? "text" : "bytes");
            s.what = name + " rx " + std::to_string(s.bytes.size()) + " bytes " + shown_text(s.bytes);
            c_.inputs.sends.push_back(s);
            return;
        }
        if (!p.tx.wired())
            r_.fail(n["usart"], "board " + c_.board.name + " wires no TX pin to " + name + ": give it in serial_ports (" + name + ": {tx: PIN})");
        SerialExpect e;
        e.usart = u;
        e.expect = [&] {
            const auto b = bytes_of(n["expect"], "expect");
            return std::string(b.begin(), b.end());
        }();
        e.send = bytes_of(n["send"], "send");
        e.delay_ns = n["delay_s"] ? ns_from_seconds(num(n, "delay_s")) : 0;
        e.what = name + " expect " + shown_text(std::vector<uint8_t>(e.expect.begin(), e.expect.end())) + " seen: rx " +
                 std::to_string(e.send.size()) + " bytes " + shown_text(e.send);
        c_.inputs.expects.push_back(e);
    }

    const Reader &r_;
    const std::string &boards_dir_;
    Case &c_;
    std::vector<std::pair<BoardPin, std::string>> taken_, port_pins_;
    std::set<unsigned> baud_given_;
    std::map<unsigned, int> rc_usarts_, serial_users_;  // a USART's RC input, or other serial input, by its line
    std::vector<YAML::Node> pin_nodes_;
    std::string signal_kind_;
};

}  // namespace

void load_inputs(const Reader &r, const YAML::Node &root, const std::string &boards_dir, Case &c) {
    InputsReader in(r, boards_dir, c);
    in.ports(root["serial_ports"]);
    in.entries(root["inputs"]);
}

std::string inputs_schema_markdown() {
    std::ostringstream o;
    o << "\n## Inputs (inputs, serial_ports)\n\n`inputs` is a list of actions, each one mapping; what it holds says what it is:\n\n"
      << "| action | keys (the first ones required) |\n| --- | --- |\n";
    for (const auto &k : entry_kinds()) {
        std::string keys;
        for (const char *x : k.required) keys += (keys.empty() ? "" : ", ") + std::string(x);
        if (!k.optional.empty()) {
            keys += "; optional";
            for (const char *x : k.optional) keys += std::string(" ") + x;
        }
        o << "| " << k.name << " | " << keys << " |\n";
    }
    o << "\n| key | unit | range | meaning |\n| --- | --- | --- | --- |\n";
    for (const auto &k : input_keys()) {
        std::ostringstream range;
        if (k.max > 0) range << "[" << k.min << ", " << k.max << "]";
        o << "| " << k.key << " | " << k.unit << " | " << range.str() << " | " << k.meaning << " |\n";
    }
    o << "\nThe bench drives no pin the board drives (an ESC output, a sensor's data-ready or other output, a chip select, a bus "
         "line, a USART pin of the board, an LED, a debug pin); two actions on one pin may not overlap. Each action is an `input` "
         "event in events.tsv (a signal one line, not one per edge). At most "
      << kMaxInputs << " actions, " << kMaxInputEdges << " edges and " << kMaxSerialBytes
      << " bytes a run. An `i2c_master` action makes the bench the master of a bus the board wires, towards the chip's "
         "I2C in slave mode: START, the address with W and the `write` bytes, then (a repeated START) R and `read` bytes "
         "(ACKing all but the last), STOP, at `bus_hz`; it waits while the slave stretches SCL, at most `stretch_timeout_s`. "
         "Its outcome is one `i2c_master` event (`I2C1 0x42 wrote 01 read 11 22`, `NACK on the address`, `timeout: ...`, or "
         "`not made: ...` when SCL/SDA are not routed to the I2C); transactions on one bus run one after another. "
         "`serial_ports: {usartN: {rx: PIN, tx: PIN, baud: B}}` gives a USART's pins the board does not "
         "wire (each checked against the MCU's AF table) and the bench's baud (the link's: the board's); bytes go "
         "one 8N1 frame after another, and reach the USART only while its RX pin is routed to it (else `uart_rx_lost`). "
         "An expect/send list runs in order per USART.\n"
      << rc_schema_markdown();
    return o.str();
}

}  // namespace hil
