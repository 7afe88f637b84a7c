// SPDX-License-Identifier: MIT
// Board files: YAML -> Board, checked against the MCU's pin tables (board_file.hpp).
#include "board_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "hil/plant.hpp"
#include "runtime/esc_protocol.hpp"
#include "yaml_reader.hpp"

namespace hil {
namespace fs = std::filesystem;

namespace {

// The MCU as its datasheet tables give it (boards/mcu/NAME.yaml).
struct Mcu {
    std::string name;
    std::map<std::string, unsigned> timer_channels;             // tim3 -> 4
    std::set<std::string> blocks;                               // i2c1, spi2, usart1, tim3 ...
    std::map<std::string, std::map<unsigned, std::vector<std::string>>> af;  // PA6 -> 1 -> {TIM3_CH1}
    std::map<std::string, std::vector<std::string>> analog;     // PA0 -> {ADC_IN0, ...}
    std::map<std::string, std::string> reserved;                // PA13 -> SWDIO
};

// The blocks the chip models implement, of those a board may wire (stm32f072.cpp).
const std::set<std::string> kModelledBlocks = {"i2c1", "i2c2", "spi1", "spi2", "usart1", "usart2", "tim1", "tim2",
                                               "tim3", "tim14", "tim15", "tim16", "tim17"};

// One key of the board file: what it holds, for the loader and for docs/BOARDS.md.
struct BoardKey {
    const char *key, *type, *meaning;
};
const std::vector<BoardKey> &board_keys() {
    static const std::vector<BoardKey> keys = {
        {"name", "text", "the board's name (default: the file name); a case's `board:` names it"},
        {"description", "text", "one line for `hil boards` and reports"},
        {"mcu", "MCU name", "boards/mcu/NAME.yaml: the chip's pins and alternate functions (stm32f072rb)"},
        {"crystal_hz", "number, 0 or [4e6, 32e6] Hz", "the HSE crystal on OSC_IN/OSC_OUT (PF0/PF1, then taken); 0 or absent: none fitted"},
        {"esc_protocol", "one of pwm, oneshot125, oneshot42, multishot, dshot150, dshot300, dshot600",
         "what every ESC input reads unless its own `protocol` says otherwise (default pwm): servo PWM 1000-2000 us, OneShot125 "
         "125-250 us, OneShot42 42-84 us, Multishot 5-25 us (pulse widths, zero to full throttle), or DShot at 150/300/600 kbit/s "
         "(16-bit frames: 11-bit value, 0 disarmed, 1-47 commands, 48-2047 throttle; telemetry bit; 4-bit CRC; bit times 6.67/3.33/1.67 us, "
         "a 1 high 75 % of it, a 0 37.5 %). A DShot frame the ESC cannot take is an `esc_frame_error` event (metric esc.frame_errors); "
         "the ESC holds its last good frame for 1/esc_min_rate_hz of the rig (25 ms on paper-450) and then stops the motor"},
        {"escs", "list of {motor, timer, channel, pin, af, protocol}",
         "each ESC input: the rig motor (1-4) it drives, the timer (tim1 ...) and channel (1-4) whose output it is, the pin, "
         "its alternate function (optional: found from the MCU table, checked if given), its protocol (default: esc_protocol)"},
        {"buses", "mapping bus: pins", "i2c1/i2c2: {scl, sda}; spi1/spi2: {sck, miso, mosi}; each pin's AF is found and checked"},
        {"sensors", "mapping role: {chip, bus, address, cs, pins..., axes}",
         "gyro (chip l3gd20, I2C address 0x6A/0x6B or SPI with cs; pins drdy = DRDY/INT2, int1), accel (lsm303dlhc-accel, I2C 0x19; "
         "pins int1 = data ready, int2), mag (lsm303dlhc-mag, I2C 0x1E, same bus as accel; pin drdy); axes [x, y, z] "
         "(each of x, -x, y, -y, z, -z once): the board axis each chip axis reads"},
        {"link", "{usart, tx, rx, baud}", "the USART the bench talks to the firmware on (usart1 or usart2), its pins, its baud rate"},
        {"console", "{usart, tx}", "the USART whose output is console.txt (default: the link's)"},
        {"leds", "mapping name: pin or {pin, active}", "LEDs (GPIO outputs); active high unless `active: low`"},
        {"buttons", "mapping name: pin or {pin, active}", "buttons (GPIO inputs); active high unless `active: low`"},
        {"analog", "mapping name: pin or {pin, battery_gain} or {pin, volts}",
         "analog inputs, each on a pin with an ADC input (ADC_INx): floating, the flight battery through a divider "
         "(battery_gain, (0, 1] pin volts per pack volt), or a fixed voltage (volts, [0, 3.6] V)"},
        {"rc_input", "{protocol, usart, rx, reference_channel, range_rad}",
         "an RC receiver the flight firmware takes its attitude reference from (the link's SetReference then only keeps the link alive): "
         "protocol sbus (100000 baud 8E2, inverted line), on usart (usart1/usart2, not the link's) at pin rx, channel "
         "reference_channel (1-16) mapped linearly from 1000 us to range_rad[0] and 2000 us to range_rad[1]; a case drives "
         "the line with an rc input (inputs: - {at_s, rc: sbus, usart: ...})"},
        {"debug_pins", "mapping name: pin", "spare pins for a logic analyser, and the debug port: SWD's PA13/PA14 may be used by nothing else, and are listed here"},
    };
    return keys;
}

struct PinUse {
    std::string what;
    int line;
};

class BoardReader {
public:
    BoardReader(const Reader &r, const Mcu &mcu) : r_(r), mcu_(mcu) {}

    // A pin by name ("PA6"), on the package, not yet used; af -1: a GPIO pin.
    BoardPin pin(const YAML::Node &n, const std::string &what, const std::string &signal, const YAML::Node *af = nullptr) {
        const std::string name = r_.text(n, what, 8);
        if (!mcu_.af.count(name))
            r_.fail(n, what + ": '" + name + "' is not a pin of the " + mcu_.name + " (PA0-PA15, PB0-PB15, PC0-PC15, PD2, PF0, PF1)");
        if (const auto it = used_.find(name); it != used_.end())
            r_.fail(n, what + ": " + name + " is already " + it->second.what + " (line " + std::to_string(it->second.line) + ")");
        if (const auto it = mcu_.reserved.find(name); it != mcu_.reserved.end() && reserved_taken(name))
            r_.fail(n, what + ": " + name + " is " + it->second + " (reserved: " + reserved_why(name) + ")");
        used_[name] = {what, n.Mark().line + 1};
        BoardPin p;
        p.port = name[1] - 'A';
        p.pin = static_cast<unsigned>(std::stoi(name.substr(2)));
        if (signal.empty()) {
            if (af && *af) r_.fail(*af, what + ": a GPIO pin takes no 'af'");
            return p;
        }
        const auto &afs = mcu_.af.at(name);
        int found = -1;
        // A table signal carries ours if it is ours or ours with a suffix: TIM2_CH1_ETR is TIM2_CH1 (or TIM2_ETR).
        for (const auto &[n_af, signals] : afs)
            for (const auto &sig : signals)
                if (sig == signal || sig.rfind(signal + "_", 0) == 0) found = static_cast<int>(n_af);
        if (found < 0) {
            std::string list;
            for (const auto &[n_af, signals] : afs)
                for (const auto &s : signals) list += (list.empty() ? "" : ", ") + ("AF" + std::to_string(n_af) + " " + s);
            r_.fail(n, what + ": " + name + " has no " + signal + " (DS9826 AF tables; its alternate functions: " +
                           (list.empty() ? "none" : list) + ")");
        }
        if (af && *af) {
            const unsigned given = static_cast<unsigned>(r_.number(*af, "af", 0, 7));
            if (static_cast<int>(given) != found)
                r_.fail(*af, what + ": " + signal + " is AF" + std::to_string(found) + " on " + name + ", not AF" + std::to_string(given));
        }
        p.af = static_cast<unsigned>(found);
        return p;
    }
    // Named GPIO pins: {name: PIN} or {name: {pin: PIN, active: high|low}}.
    std::vector<NamedPin> named_pins(const YAML::Node &map, const std::string &what, bool with_level) {
        std::vector<NamedPin> out;
        if (!map) return out;
        if (!map.IsMap()) r_.fail(map, "'" + what + "' must be a mapping of name: pin");
        for (const auto &kv : map) {
            NamedPin np{kv.first.Scalar(), {}, true};
            if (!valid_name(np.name))
                r_.fail(kv.first, "a name in '" + what + "' is 1-32 letters, digits, '_' or '-'");
            if (kv.second.IsMap()) {
                if (!with_level) r_.fail(kv.second, "'" + what + "." + np.name + "' is a pin name (PA0 ...)");
                r_.only(kv.second, what + "." + np.name, {"pin", "active"});
                if (!kv.second["pin"]) r_.fail(kv.second, "'" + what + "." + np.name + "' needs 'pin'");
                if (const YAML::Node a = kv.second["active"]) {
                    const std::string level = r_.text(a, "active", 8);
                    if (level != "high" && level != "low") r_.fail(a, "'active' is high or low");
                    np.active_high = level == "high";
                }
            }
            // (a yaml-cpp Node assigned to another aliases the two: this one is made once)
            const YAML::Node pin_node = kv.second.IsMap() ? kv.second["pin"] : kv.second;
            const std::string label = what + "." + np.name;
            if (what == "debug_pins" && pin_node.IsScalar() && mcu_.reserved.count(pin_node.Scalar())) swd_listed_.insert(pin_node.Scalar());
            np.pin = pin(pin_node, label, "");
            out.push_back(np);
        }
        return out;
    }
    // Analog inputs: {name: PIN} or {name: {pin: PIN, battery_gain: G}} or {name: {pin: PIN, volts: V}}.
    std::vector<AnalogInput> analog_inputs(const YAML::Node &map) {
        std::vector<AnalogInput> out;
        if (!map) return out;
        if (!map.IsMap()) r_.fail(map, "'analog' must be a mapping of name: pin");
        for (const auto &kv : map) {
            AnalogInput a;
            a.name = kv.first.Scalar();
            const std::string label = "analog." + a.name;
            if (!valid_name(a.name)) r_.fail(kv.first, "a name in 'analog' is 1-32 letters, digits, '_' or '-'");
            if (kv.second.IsMap()) {
                r_.only(kv.second, label, {"pin", "battery_gain", "volts"});
                if (!kv.second["pin"]) r_.fail(kv.second, "'" + label + "' needs 'pin'");
                const YAML::Node gain = kv.second["battery_gain"], volts = kv.second["volts"];
                if (gain && volts) r_.fail(kv.second, "'" + label + "' takes 'battery_gain' or 'volts', not both");
                if (gain && r_.number(gain, "battery_gain", 0, 1) <= 0) r_.fail(gain, "'battery_gain' must be above 0");
                if (gain) a = {a.name, {}, AnalogInput::Source::battery, r_.number(gain, "battery_gain", 0, 1), 0};
                if (volts) a = {a.name, {}, AnalogInput::Source::fixed, 0, r_.number(volts, "volts", 0, 3.6)};
            }
            // (a yaml-cpp Node assigned to another aliases the two: this one is made once)
            const YAML::Node pin_node = kv.second.IsMap() ? kv.second["pin"] : kv.second;
            a.pin = pin(pin_node, label, "");
            const auto it = mcu_.analog.find(pin_node.Scalar());
            const bool adc = it != mcu_.analog.end() &&
                             std::any_of(it->second.begin(), it->second.end(), [](const std::string &f) { return f.rfind("ADC_IN", 0) == 0; });
            if (!adc) r_.fail(pin_node, label + ": " + pin_node.Scalar() + " has no ADC input (DS9826 table 13)");
            out.push_back(a);
        }
        return out;
    }
    static bool valid_name(const std::string &n) {
        return !n.empty() && n.size() <= 32 &&
               n.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") == std::string::npos;
    }
    void set_crystal(bool fitted) { crystal_ = fitted; }

private:
    bool reserved_taken(const std::string &pin) const {
        const std::string &use = mcu_.reserved.at(pin);
        if (use.rfind("OSC", 0) == 0) return crystal_;
        return !swd_listed_.count(pin);  // SWD pins: only as debug_pins
    }
    std::string reserved_why(const std::string &pin) const {
        return mcu_.reserved.at(pin).rfind("OSC", 0) == 0 ? "the board has a crystal (crystal_hz)"
                                                          : "the debug port; list it under debug_pins to mark it as such";
    }
    const Reader &r_;
    const Mcu &mcu_;
    std::map<std::string, PinUse> used_;
    std::set<std::string> swd_listed_;
    bool crystal_ = false;
};

Mcu load_mcu(const Reader &from, const YAML::Node &at, const std::string &name, const std::string &boards_dir) {
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789") != std::string::npos)
        from.fail(at, "'mcu' is a lower-case name such as stm32f072rb (a file in boards/mcu/)");
    const std::string path = boards_dir + "/mcu/" + name + ".yaml";
    if (!fs::is_regular_file(path)) from.fail(at, "unknown MCU '" + name + "' (no " + path + ")");
    const Reader r(path);
    const YAML::Node root = load_yaml(r, read_small_file(path));
    r.only(root, "the MCU description", {"name", "package", "blocks", "pins", "analog", "reserved"});
    Mcu m;
    m.name = name;
    for (const auto &kv : root["blocks"]) {
        m.blocks.insert(kv.first.Scalar());
        if (kv.second.IsMap() && kv.second["channels"])
            m.timer_channels[kv.first.Scalar()] = static_cast<unsigned>(r.number(kv.second["channels"], "channels", 1, 4));
    }
    for (const auto &kv : root["pins"]) {
        auto &afs = m.af[kv.first.Scalar()];
        if (!kv.second.IsMap()) r.fail(kv.second, "a pin's alternate functions are a mapping AF: signal");
        for (const auto &a : kv.second) {
            const unsigned af = static_cast<unsigned>(r.number(a.first, "AF", 0, 7));
            if (a.second.IsSequence())
                for (const auto &s : a.second) afs[af].push_back(s.Scalar());
            else afs[af].push_back(a.second.Scalar());
        }
    }
    for (const auto &kv : root["analog"]) {
        auto &fns = m.analog[kv.first.Scalar()];
        if (kv.second.IsSequence())
            for (const auto &s : kv.second) fns.push_back(s.Scalar());
        else fns.push_back(kv.second.Scalar());
    }
    for (const auto &kv : root["reserved"]) m.reserved[kv.first.Scalar()] = kv.second.Scalar();
    return m;
}

std::string upper(std::string s) {
    for (char &c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

// "tim3" -> 3, for a block of the given kind the MCU has and the bench models.
unsigned block_number(const Reader &r, const YAML::Node &n, const Mcu &mcu, const std::string &what, const std::string &kind) {
    const std::string b = r.text(n, what, 8);
    if (b.rfind(kind, 0) != 0 || b.size() == kind.size() || b.find_first_not_of("0123456789", kind.size()) != std::string::npos)
        r.fail(n, "'" + what + "' is " + kind + "N (" + kind + "1 ...), not '" + b + "'");
    if (!mcu.blocks.count(b)) r.fail(n, "'" + what + "': the " + mcu.name + " has no " + upper(b));
    if (!kModelledBlocks.count(b)) r.fail(n, "'" + what + "': " + upper(b) + " is on the chip but the bench does not model it yet");
    return static_cast<unsigned>(std::stoul(b.substr(kind.size())));
}

// A 7-bit I2C address, as datasheets write it (0x6B) or in decimal; 0x08-0x77 (UM10204 3.1.12).
unsigned i2c_address(const Reader &r, const YAML::Node &n) {
    const std::string t = r.text(n, "address", 8);
    char *end = nullptr;
    const unsigned long v = std::strtoul(t.c_str(), &end, t.rfind("0x", 0) == 0 || t.rfind("0X", 0) == 0 ? 16 : 10);
    if (t.empty() || *end || v < 0x08 || v > 0x77) r.fail(n, "'address' is a 7-bit I2C address 0x08-0x77, not '" + t + "'");
    return static_cast<unsigned>(v);
}

std::array<int, 3> load_axes(const Reader &r, const YAML::Node &n) {
    if (!n.IsSequence() || n.size() != 3) r.fail(n, "'axes' is a list of three of x, -x, y, -y, z, -z");
    std::array<int, 3> axes{};
    std::set<int> seen;
    for (size_t i = 0; i < 3; ++i) {
        const std::string a = r.text(n[i], "axes", 2);
        const bool neg = !a.empty() && a[0] == '-';
        const std::string base = neg ? a.substr(1) : a;
        const int axis = base == "x" ? 1 : base == "y" ? 2 : base == "z" ? 3 : 0;
        if (!axis) r.fail(n[i], "'axes': '" + a + "' is not one of x, -x, y, -y, z, -z");
        if (!seen.insert(axis).second) r.fail(n[i], "'axes': board axis " + base + " given twice");
        axes[i] = neg ? -axis : axis;
    }
    return axes;
}

// The chips the bench models: the role they fill, the buses they can sit on, their fixed
// I2C addresses, and their pins (the first is the data-ready output the model drives).
struct ChipSpec {
    const char *chip, *role;
    bool spi;
    std::vector<unsigned> addresses;
    std::vector<const char *> pins;
};
const std::vector<ChipSpec> &chips() {
    static const std::vector<ChipSpec> c = {
        {"l3gd20", "gyro", true, {0x6A, 0x6B}, {"drdy", "int1"}},          // L3GD20 datasheet 5.1.1 (SAD 110101x), 5.2 SPI
        {"lsm303dlhc-accel", "accel", false, {0x19}, {"int1", "int2"}},    // LSM303DLHC datasheet 5.1.2 (0011001b)
        {"lsm303dlhc-mag", "mag", false, {0x1E}, {"drdy"}},                // LSM303DLHC datasheet 5.1.3 (0011110b)
    };
    return c;
}

}  // namespace

std::string default_boards_dir() {
    const char *env = std::getenv("HIL_BOARDS_DIR");
    return env && *env ? std::string(env) : std::string(HIL_SOURCE_DIR) + "/boards";
}

bool is_preset_name(const std::string &value) {
    return !value.empty() && value.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") == std::string::npos;
}

Board load_board(const std::string &path, const std::string &boards_dir) {
    const Reader r(path);
    const YAML::Node root = load_yaml(r, read_small_file(path));
    r.only_keys(root, "the board", board_keys());
    Board b;
    b.file = path;
    b.name = root["name"] ? r.text(root["name"], "name", 64) : fs::path(path).stem().string();
    if (!is_preset_name(b.name)) r.fail(root["name"] ? root["name"] : root, "a board's name is lower-case letters, digits, '-' and '_'");
    if (root["description"]) b.description = r.text(root["description"], "description", 200);
    if (!root["mcu"]) r.fail(root, "a board needs 'mcu' (stm32f072rb)");
    b.mcu = r.text(root["mcu"], "mcu", 32);
    const Mcu mcu = load_mcu(r, root["mcu"], b.mcu, boards_dir);
    BoardReader br(r, mcu);

    if (const YAML::Node x = root["crystal_hz"]) {
        const double hz = r.number(x, "crystal_hz", 0, 32e6);
        if (hz != 0 && hz < 4e6) r.fail(x, "'crystal_hz' is 0 (none) or 4-32 MHz (RM0091 6.2.1, the HSE oscillator)");
        b.crystal_hz = static_cast<uint64_t>(hz);
    }
    br.set_crystal(b.crystal_hz > 0);
    // Debug pins first: they say whether SWD's pins are the debug port's.
    b.debug = br.named_pins(root["debug_pins"], "debug_pins", false);

    if (const YAML::Node bl = root["buses"]) {
        if (!bl.IsMap()) r.fail(bl, "'buses' is a mapping of bus: pins (i2c1: {scl: PB6, sda: PB7})");
        for (const auto &kv : bl) {
            BusWiring w;
            w.bus = kv.first.Scalar();
            const bool i2c = w.bus.rfind("i2c", 0) == 0;
            block_number(r, kv.first, mcu, "bus", i2c ? "i2c" : "spi");
            const std::string sig = upper(w.bus) + "_";
            if (i2c) {
                r.only(kv.second, "bus " + w.bus, {"scl", "sda"});
                if (!kv.second["scl"] || !kv.second["sda"]) r.fail(kv.second, "bus " + w.bus + " needs 'scl' and 'sda'");
                w.scl = br.pin(kv.second["scl"], w.bus + ".scl", sig + "SCL");
                w.sda = br.pin(kv.second["sda"], w.bus + ".sda", sig + "SDA");
            } else {
                r.only(kv.second, "bus " + w.bus, {"sck", "miso", "mosi"});
                if (!kv.second["sck"] || !kv.second["miso"] || !kv.second["mosi"])
                    r.fail(kv.second, "bus " + w.bus + " needs 'sck', 'miso' and 'mosi'");
                w.sck = br.pin(kv.second["sck"], w.bus + ".sck", sig + "SCK");
                w.miso = br.pin(kv.second["miso"], w.bus + ".miso", sig + "MISO");
                w.mosi = br.pin(kv.second["mosi"], w.bus + ".mosi", sig + "MOSI");
            }
            b.buses.push_back(w);
        }
    }

    if (const YAML::Node sl = root["sensors"]) {
        if (!sl.IsMap()) r.fail(sl, "'sensors' is a mapping of role: {chip, bus, ...} (gyro, accel, mag)");
        std::map<std::pair<std::string, unsigned>, std::string> addresses;  // (bus, address) -> role
        for (const auto &kv : sl) {
            SensorWiring s;
            s.role = kv.first.Scalar();
            const YAML::Node &n = kv.second;
            if (!n.IsMap() || !n["chip"]) r.fail(n, "sensor " + s.role + " needs 'chip'");
            s.chip = r.text(n["chip"], "chip", 32);
            const ChipSpec *spec = nullptr;
            std::string known;
            for (const auto &c : chips()) {
                if (s.chip == c.chip) spec = &c;
                known += (known.empty() ? "" : ", ") + std::string(c.chip) + " (" + c.role + ")";
            }
            if (!spec) r.fail(n["chip"], "unknown chip '" + s.chip + "' (the bench models " + known + ")");
            if (s.role != spec->role) r.fail(kv.first, "a " + s.chip + " is the board's " + spec->role + ", not '" + s.role + "'");
            std::vector<std::string> allowed = {"chip", "bus", "address", "cs", "axes"};
            for (const char *p : spec->pins) allowed.push_back(p);
            r.only(n, "sensor " + s.role, allowed);
            if (!n["bus"]) r.fail(n, "sensor " + s.role + " needs 'bus'");
            s.bus = r.text(n["bus"], "bus", 8);
            const bool on_i2c = s.bus.rfind("i2c", 0) == 0;
            if (!on_i2c && !(s.bus.rfind("spi", 0) == 0)) r.fail(n["bus"], "'bus' is i2c1, i2c2, spi1 or spi2");
            if (!b.bus(s.bus)) r.fail(n["bus"], "sensor " + s.role + " is on " + s.bus + ", which the board does not wire (add it under 'buses')");
            if (on_i2c) {
                if (!n["address"]) r.fail(n, "sensor " + s.role + " on " + s.bus + " needs 'address'");
                if (n["cs"]) r.fail(n["cs"], "a sensor on I2C has no chip select");
                s.address = i2c_address(r, n["address"]);
                if (std::find(spec->addresses.begin(), spec->addresses.end(), s.address) == spec->addresses.end()) {
                    std::ostringstream os;
                    for (unsigned a : spec->addresses) os << (os.tellp() ? " or " : "") << "0x" << std::hex << std::uppercase << a;
                    r.fail(n["address"], "a " + s.chip + " answers at " + os.str() + " (its datasheet), not " + n["address"].Scalar());
                }
                const auto key = std::make_pair(s.bus, s.address);
                if (const auto it = addresses.find(key); it != addresses.end())
                    r.fail(n["address"], "address " + n["address"].Scalar() + " on " + s.bus + " is already the " + it->second + "'s");
                addresses[key] = s.role;
            } else {
                if (!spec->spi) r.fail(n["bus"], "a " + s.chip + " has no SPI interface (I2C only)");
                if (n["address"]) r.fail(n["address"], "a sensor on SPI has no address: give its chip select 'cs'");
                if (!n["cs"]) r.fail(n, "sensor " + s.role + " on " + s.bus + " needs its chip select pin 'cs'");
                s.cs = br.pin(n["cs"], s.role + ".cs", "");
            }
            for (size_t i = 0; i < spec->pins.size(); ++i) {
                const YAML::Node p = n[spec->pins[i]];
                if (!p) continue;
                const BoardPin pin = br.pin(p, s.role + "." + spec->pins[i], "");
                if (i == 0) s.data_ready = pin;
                else s.other_pins.push_back({spec->pins[i], pin});
            }
            if (n["axes"]) s.axes = load_axes(r, n["axes"]);
            b.sensors.push_back(s);
        }
        const SensorWiring *accel = b.sensor("accel"), *mag = b.sensor("mag");
        if (accel && mag && accel->bus != mag->bus)
            r.fail(sl, "the LSM303DLHC's accelerometer and magnetometer are one package on one bus, not " + accel->bus + " and " + mag->bus);
    }

    std::string esc_protocol = "pwm";
    const auto protocol = [&](const YAML::Node &n, const char *key) {
        const std::string p = r.text(n, key, 16);
        if (!find_esc_protocol(p)) r.fail(n, "'" + std::string(key) + "': unknown ESC protocol '" + p + "' (" + esc_protocol_names() + ")");
        return p;
    };
    if (root["esc_protocol"]) esc_protocol = protocol(root["esc_protocol"], "esc_protocol");
    if (const YAML::Node el = root["escs"]) {
        if (!el.IsSequence()) r.fail(el, "'escs' is a list of {motor, timer, channel, pin}");
        std::map<std::pair<unsigned, unsigned>, unsigned> channels;  // (timer, channel) -> motor
        std::set<unsigned> motors;
        for (const auto &n : el) {
            r.only(n, "an ESC", {"motor", "timer", "channel", "pin", "af", "protocol"});
            for (const char *k : {"motor", "timer", "channel", "pin"})
                if (!n[k]) r.fail(n, std::string("an ESC needs '") + k + "'");
            EscWiring e;
            e.motor = static_cast<unsigned>(r.number(n["motor"], "motor", 1, kRigMotors));
            if (!motors.insert(e.motor).second) r.fail(n["motor"], "motor " + std::to_string(e.motor) + " has two ESC inputs");
            e.timer = block_number(r, n["timer"], mcu, "timer", "tim");
            const std::string tim = "tim" + std::to_string(e.timer);
            const unsigned max_ch = mcu.timer_channels.count(tim) ? mcu.timer_channels.at(tim) : 0;
            e.channel = static_cast<unsigned>(r.number(n["channel"], "channel", 1, 4));
            if (e.channel > max_ch)
                r.fail(n["channel"], upper(tim) + " has " + std::to_string(max_ch) + " channel" + (max_ch == 1 ? "" : "s") + ", not " +
                                         std::to_string(e.channel));
            if (const auto it = channels.find({e.timer, e.channel}); it != channels.end())
                r.fail(n["channel"], upper(tim) + " CH" + std::to_string(e.channel) + " already drives motor " + std::to_string(it->second));
            channels[{e.timer, e.channel}] = e.motor;
            e.protocol = n["protocol"] ? protocol(n["protocol"], "protocol") : esc_protocol;
            const YAML::Node af = n["af"];
            e.pin = br.pin(n["pin"], "motor " + std::to_string(e.motor) + "'s ESC", upper(tim) + "_CH" + std::to_string(e.channel), &af);
            b.escs.push_back(e);
        }
    }

    const auto usart = [&](const YAML::Node &n, const std::string &what, bool need_rx, UsartWiring *same) {
        UsartWiring u;
        if (!n) return u;
        r.only(n, what, need_rx ? std::initializer_list<const char *>{"usart", "tx", "rx", "baud"}
                                : std::initializer_list<const char *>{"usart", "tx"});
        if (!n["usart"]) r.fail(n, what + " needs 'usart'");
        u.usart = block_number(r, n["usart"], mcu, "usart", "usart");
        if (same && same->usart == u.usart) {  // the console on the link's USART: its pins are the link's
            if (n["tx"]) r.fail(n["tx"], "the console shares the link's USART" + std::to_string(u.usart) + " and its pins");
            return *same;
        }
        if (!n["tx"] || (need_rx && !n["rx"])) r.fail(n, what + (need_rx ? " needs 'tx' and 'rx'" : " needs 'tx'"));
        const std::string sig = "USART" + std::to_string(u.usart) + "_";
        u.tx = br.pin(n["tx"], what + ".tx", sig + "TX");
        if (need_rx) u.rx = br.pin(n["rx"], what + ".rx", sig + "RX");
        if (n["baud"]) u.baud = r.number(n["baud"], "baud", 1200, 3e6);
        return u;
    };
    b.link = usart(root["link"], "link", true, nullptr);
    b.console = root["console"] ? usart(root["console"], "console", false, &b.link) : b.link;
    if (const YAML::Node n = root["rc_input"]) {
        r.only(n, "rc_input", {"protocol", "usart", "rx", "reference_channel", "range_rad"});
        for (const char *k : {"protocol", "usart", "rx", "reference_channel", "range_rad"})
            if (!n[k]) r.fail(n, std::string("rc_input needs '") + k + "'");
        RcInputWiring &rc = b.rc_input;
        rc.protocol = r.text(n["protocol"], "protocol", 16);
        if (rc.protocol != "sbus") r.fail(n["protocol"], "rc_input's protocol is sbus (the flight firmware's decoder), not " + r.quoted(rc.protocol));
        rc.usart = block_number(r, n["usart"], mcu, "usart", "usart");
        if (rc.usart == b.link.usart) r.fail(n["usart"], "usart" + std::to_string(rc.usart) + " is the link's; the receiver needs a USART of its own");
        if (b.console.usart == rc.usart) r.fail(n["usart"], "usart" + std::to_string(rc.usart) + " is the console's");
        rc.rx = br.pin(n["rx"], "rc_input.rx", "USART" + std::to_string(rc.usart) + "_RX");
        const double ch = r.number(n["reference_channel"], "reference_channel", 1, 16);
        if (ch != std::floor(ch)) r.fail(n["reference_channel"], "'reference_channel' is a whole number 1-16");
        rc.reference_channel = static_cast<unsigned>(ch);
        const YAML::Node range = n["range_rad"];
        if (!range.IsSequence() || range.size() != 2) r.fail(range, "'range_rad' is [angle at 1000 us, angle at 2000 us]");
        rc.range_min_rad = r.number(range[0], "range_rad", -1.5, 1.5);
        rc.range_max_rad = r.number(range[1], "range_rad", -1.5, 1.5);
        if (!(rc.range_max_rad > rc.range_min_rad)) r.fail(range, "'range_rad' is [lo, hi] with lo < hi");
    }
    b.leds = br.named_pins(root["leds"], "leds", true);
    b.buttons = br.named_pins(root["buttons"], "buttons", true);
    b.analog = br.analog_inputs(root["analog"]);
    return b;
}

bool mcu_pin(const Board &b, const std::string &boards_dir, const std::string &name, const std::string &signal, BoardPin &pin,
             std::string &why) {
    const Mcu mcu = load_mcu(Reader(b.file), YAML::Node(), b.mcu, boards_dir);
    const auto it = mcu.af.find(name);
    if (it == mcu.af.end()) {
        why = "'" + name.substr(0, 16) + "' is not a pin of the " + mcu.name + " (PA0-PA15, PB0-PB15, PC0-PC15, PD2, PF0, PF1)";
        return false;
    }
    pin = BoardPin{};
    pin.port = name[1] - 'A';
    pin.pin = static_cast<unsigned>(std::stoi(name.substr(2)));
    if (signal.empty()) return true;
    for (const auto &[n_af, signals] : it->second)
        for (const auto &sig : signals)
            if (sig == signal) {
                pin.af = n_af;
                return true;
            }
    why = name + " has no " + signal + " (DS9826 AF tables)";
    return false;
}

Board load_named_board(const std::string &name_or_file, const std::string &boards_dir) {
    const std::string file = is_preset_name(name_or_file) ? boards_dir + "/" + name_or_file + ".yaml" : name_or_file;
    if (!fs::is_regular_file(file)) throw InputError(name_or_file + ": no board file " + file);
    return load_board(file, boards_dir);
}

std::vector<Board> list_boards(const std::string &boards_dir) {
    std::vector<Board> out;
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(boards_dir, ec))
        if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(load_board(e.path().string(), boards_dir));
    std::sort(out.begin(), out.end(), [](const Board &a, const Board &b) { return a.name < b.name; });
    return out;
}

std::string board_schema_markdown() {
    std::ostringstream o;
    o << "<!-- Generated by `hil schema --boards` from the board loader's own tables; ctest checks it. -->\n"
      << "# Board file schema\n\nA board file (`boards/NAME.yaml`, or any file a case names with `board: path/to/board.yaml`) "
         "says what is soldered where. Every key is checked (an error names the file, the line and the key), and every pin "
         "against the MCU's alternate-function table (`boards/mcu/NAME.yaml`, DS9826 tables 13-15): a pin used twice, an "
         "alternate function the pin lacks, a sensor on a bus the board does not wire, an address clash are errors. "
         "`hil boards` lists the boards; `hil board-header FILE` writes the flight firmware's `board_config.hpp` from one.\n\n"
      << "| key | type | meaning |\n| --- | --- | --- |\n";
    for (const auto &k : board_keys()) o << "| " << k.key << " | " << k.type << " | " << k.meaning << " |\n";
    o << "\n## Sensor chips\n\n| chip | role | buses | I2C addresses | pins (the first is the data-ready line the model drives) |\n"
      << "| --- | --- | --- | --- | --- |\n";
    for (const auto &c : chips()) {
        std::ostringstream a, p;
        for (unsigned x : c.addresses) a << (a.tellp() ? ", " : "") << "0x" << std::hex << std::uppercase << x;
        for (const char *x : c.pins) p << (p.tellp() ? ", " : "") << x;
        o << "| " << c.chip << " | " << c.role << " | " << (c.spi ? "I2C, SPI" : "I2C") << " | " << a.str() << " | " << p.str() << " |\n";
    }
    o << "\nBlocks the bench models, of those a board may wire: ";
    bool first = true;
    for (const auto &b : kModelledBlocks) {
        o << (first ? "" : ", ") << b;
        first = false;
    }
    o << ".\n";
    return o.str();
}

}  // namespace hil
