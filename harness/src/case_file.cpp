// SPDX-License-Identifier: MIT
// Case files: YAML -> Case, against the schema in docs/CASES.md (hil schema). Unknown keys,
// wrong types and out-of-range values are errors naming file, line and key.
#include "case_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "pin_criteria.hpp"
#include "link_protocol.hpp"
#include "board_file.hpp"
#include "case_inputs.hpp"
#include "case_matrix.hpp"
#include "coverage_criteria.hpp"
#include "hil/stm32f072.hpp"
#include "pattern.hpp"
#include "runtime/fault_types.hpp"
#include "yaml_reader.hpp"

namespace hil {
namespace fs = std::filesystem;

namespace {

void apply_rig(const Reader &r, const YAML::Node &map, const std::string &where, RigParams &rig) {
    if (!map.IsMap()) r.fail(map, where + " must be a mapping");
    for (const auto &kv : map) {
        const std::string k = kv.first.Scalar();
        const RigParamSpec *spec = nullptr;
        for (const auto &s : rig_param_specs())
            if (k == s.name) spec = &s;
        if (!spec) r.fail(kv.first, "unknown rig parameter '" + k + "' in " + where + " (see docs/CASES.md)");
        rig.*(spec->field) = r.number(kv.second, k, spec->min, spec->max);
    }
}

// A rig or board a case names: NAME, a file in the bench's folder dir, or a path to a .yaml
// file relative to the case (its copy beside case.yaml when the case is a bundle's).
std::string preset_file(const Reader &r, const YAML::Node &n, const std::string &key, const std::string &value,
                        const std::string &dir, const std::string &case_path, const CaseOptions &options) {
    if (is_preset_name(value)) {
        const std::string file = dir + "/" + value + ".yaml";
        if (!fs::is_regular_file(file)) {
            std::string known;
            std::error_code ec;
            std::vector<std::string> names;
            for (const auto &e : fs::directory_iterator(dir, ec))
                if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
            std::sort(names.begin(), names.end());
            for (const auto &x : names) known += (known.empty() ? "" : ", ") + x;
            r.fail(n ? n : YAML::Node(), "unknown " + key + " '" + value + "' (" + (known.empty() ? "none in " + dir : "known: " + known) +
                                             "; or a path to a .yaml file beside the case)");
        }
        return file;
    }
    if (value.size() < 6 || value.compare(value.size() - 5, 5, ".yaml") != 0)
        r.fail(n, "'" + key + "' is a name (letters, digits, '-', '_') or a path to a .yaml file, not '" + value + "'");
    if (!options.bundle_dir.empty()) {  // the bundle keeps the file it ran with
        const std::string copy = options.bundle_dir + "/" + key + ".yaml";
        if (!fs::is_regular_file(copy)) r.fail(n, "'" + key + "': the bundle has no copy " + copy);
        return copy;
    }
    return file_ref(r, n, key, case_path, 1u << 20, options.allow_outside_paths);
}

void load_sensors(const Reader &r, const YAML::Node &n, Case &c) {
    r.only_keys(n, "sensors", sensor_error_specs());
    for (const auto &s : sensor_error_specs()) {
        const YAML::Node v = n[s.key];
        if (!v) continue;
        if (s.per_axis && (!v.IsSequence() || v.size() != 3))
            r.fail(v, std::string("'") + s.key + "' must be a list of 3 numbers [x, y, z]");
        for (int a = 0; a < 3; ++a) s.axis(c, a).*(s.field) = r.number(s.per_axis ? v[a] : v, s.key, s.min, s.max);
    }
}

}  // namespace

namespace {

constexpr double kSpikeLength_s = 0.006;  // 2-3 L3GD20 samples at 380 Hz: the 5 ms loop reads one
constexpr double kMinHeartbeat_s = 0.01;   // a shorter one floods the link (and the run's memory)

// One key of a shape: where it goes in a Segment, its range, and whether it is needed.
struct ShapeKey {
    const char *key;
    double Segment::*field;
    double min, max;
    bool required;
};
struct ShapeSpec {
    const char *type;
    std::vector<ShapeKey> keys;
};

const std::vector<ShapeSpec> &reference_shapes() {
    static const std::vector<ShapeSpec> shapes = {
        {"step", {{"value_rad", &Segment::value, -1.5, 1.5, true}}},
        {"ramp", {{"value_rad", &Segment::value, -1.5, 1.5, true}, {"duration_s", &Segment::duration_s, 0.01, 3600, true}}},
        {"doublet", {{"amplitude_rad", &Segment::amplitude, -1.5, 1.5, true}, {"width_s", &Segment::unit_s, 0.01, 60, true}}},
        {"3-2-1-1", {{"amplitude_rad", &Segment::amplitude, -1.5, 1.5, true}, {"unit_s", &Segment::unit_s, 0.01, 60, true}}},
        {"prbs", {{"amplitude_rad", &Segment::amplitude, -1.5, 1.5, true}, {"unit_s", &Segment::unit_s, 0.01, 60, true}}},
        {"sine_sweep", {{"amplitude_rad", &Segment::amplitude, -1.5, 1.5, true}, {"f0_hz", &Segment::f0_hz, 0.001, 50, true},
                        {"f1_hz", &Segment::f1_hz, 0.001, 50, true}, {"duration_s", &Segment::duration_s, 0.1, 3600, true}}},
    };
    return shapes;
}

const std::vector<ShapeSpec> &disturbance_shapes() {
    static const std::vector<ShapeSpec> shapes = {
        {"torque_step", {{"torque_N_m", &Segment::value, -10, 10, true}}},
        {"torque_pulse", {{"torque_N_m", &Segment::amplitude, -10, 10, true}, {"width_s", &Segment::unit_s, 0.001, 60, true}}},
        {"torque_sine", {{"amplitude_N_m", &Segment::amplitude, -10, 10, true}, {"freq_hz", &Segment::f0_hz, 0.001, 100, true},
                         {"duration_s", &Segment::duration_s, 0.001, 3600, true}}},
        {"gust", {{"intensity_N_m", &Segment::amplitude, 0, 10, true}, {"bandwidth_hz", &Segment::f0_hz, 0.01, 100, true},
                  {"duration_s", &Segment::duration_s, 0.001, 3600, true}}},
    };
    return shapes;
}

// A list of shapes, in time order, each starting after the previous one ended.
std::vector<Segment> load_shapes(const Reader &r, const YAML::Node &list, const char *what, const std::vector<ShapeSpec> &specs,
                                 double duration_s) {
    std::vector<Segment> out;
    if (!list) return out;
    if (!list.IsSequence()) r.fail(list, std::string("'") + what + "' must be a list of shapes");
    std::string types;
    for (const auto &sp : specs) types += (types.empty() ? "" : ", ") + std::string(sp.type);
    for (const auto &n : list) {
        if (!n.IsMap() || !n["type"]) r.fail(n, std::string("a ") + what + " shape needs a 'type' (" + types + ")");
        const std::string type = r.text(n["type"], "type", 32);
        const ShapeSpec *spec = nullptr;
        for (const auto &sp : specs)
            if (type == sp.type) spec = &sp;
        if (!spec) r.fail(n["type"], "unknown " + std::string(what) + " type '" + type + "' (" + types + ")");
        Segment s;
        s.type = type;
        s.line = n.Mark().line + 1;
        for (const auto &kv : n) {
            const std::string k = kv.first.Scalar();
            if (k == "type") continue;
            if (k == "at_s") { s.at_s = r.number(kv.second, k, 0.0, duration_s); continue; }
            if (k == "length" && type == "prbs") { s.length = static_cast<unsigned>(r.number(kv.second, k, 1, 127)); continue; }
            const ShapeKey *key = nullptr;
            for (const auto &sk : spec->keys)
                if (k == sk.key) key = &sk;
            if (!key) {
                std::string allowed = "at_s";
                for (const auto &sk : spec->keys) allowed += std::string(", ") + sk.key;
                if (type == "prbs") allowed += ", length";
                r.fail(kv.first, "unknown key '" + k + "' in a " + type + " (allowed: " + allowed + ")");
            }
            s.*(key->field) = r.number(kv.second, k, key->min, key->max);
        }
        if (!n["at_s"]) r.fail(n, "a " + type + " needs 'at_s'");
        for (const auto &sk : spec->keys)
            if (sk.required && !n[sk.key]) r.fail(n, "a " + type + " needs '" + sk.key + "'");
        if (!out.empty() && s.at_s < segment_end(out.back()) - 1e-12)
            r.fail(n, "this " + type + " starts at " + std::to_string(s.at_s) + " s, before the previous shape ends (" +
                          std::to_string(segment_end(out.back())) + " s)");
        out.push_back(s);
    }
    return out;
}

// A fault target named by its role on the board, as the block or bus it is there: esc_timer
// (the first ESC's timer), link_usart, gyro_bus / accel_bus / mag_bus (the sensor's bus);
// "" if the board has none; any other target as it is.
std::string board_target(const std::string &t, const Board &b) {
    if (t == "esc_timer") return b.escs.empty() ? "" : "tim" + std::to_string(b.escs.front().timer);
    if (t == "link_usart") return b.link.usart ? "usart" + std::to_string(b.link.usart) : "";
    for (const char *role : {"gyro", "accel", "mag"})
        if (t == std::string(role) + "_bus") return b.sensor(role) ? b.sensor(role)->bus : "";
    return t;
}

// Why a fault cannot act on this board ("" if it can): its target must be something the
// board has, and a fault of the I2C lines needs its sensor on I2C.
std::string fault_off_board(const FaultSpec &f, const Board &b) {
    const std::string on = " on board " + b.name + " (" + b.file + ")";
    if (f.target == "gyro" || f.target == "accel" || f.target == "mag") {
        const SensorWiring *s = b.sensor(f.target);
        if (!s) return "there is no " + f.target + on;
        const bool i2c_only = f.type == "clock_stretch" || f.type == "i2c_data_nack" || f.type == "i2c_corrupt";
        if (i2c_only && s->bus.rfind("i2c", 0) != 0) return "'" + f.type + "' acts on I2C, and the " + f.target + " is on " + s->bus + on;
    } else if (f.target == "i2c1" || f.target == "i2c2") {
        if (f.type != "irq_stuck" && f.type != "bus_error" && !b.bus(f.target)) return "the board wires no " + f.target + on;
    } else if (f.target.size() == 1 && f.target[0] >= '1' && f.target[0] < char('1' + kRigMotors)) {
        const bool wired = std::any_of(b.escs.begin(), b.escs.end(), [&](const EscWiring &e) { return e.motor == unsigned(f.target[0] - '0'); });
        if (!wired) return "motor " + f.target + " has no ESC" + on;
    } else if (f.target == "rx") {
        if (!b.link.usart) return "there is no link USART" + on;
    } else if (f.target == "hse") {
        if (!b.crystal_hz) return "there is no crystal" + on;
    }
    return "";
}

}  // namespace

namespace {

constexpr size_t kWordMaxLen = 16;  // the longest word a choice key reads (mode, plant)

template <class... F>
struct Overload : F... {
    using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;

// A key with structure: its own code reads it, its row documents it.
CaseKeySpec own_code(const char *key, const char *type, const char *unit_range, const char *shown_default, const char *meaning) {
    CaseKeySpec k(key, std::monostate{}, meaning);
    k.documented = {type, unit_range, shown_default};
    return k;
}

// A number (double, optional or integer member) in [min, max], dflt when not given (none: no value).
template <class Field>
CaseKeySpec number(const char *key, Field field, const char *unit, KeyValue min, KeyValue max, std::optional<KeyValue> dflt,
                   const char *meaning) {
    CaseKeySpec k(key, field, meaning);
    k.unit = unit;
    k.min = min;
    k.max = max;
    k.default_number = dflt;
    return k;
}

// One of a few words (a string member) or numbers (an unsigned one, in [first, last]).
template <class Field>
CaseKeySpec choice(const char *key, Field field, const char *unit, std::vector<std::string> values, const char *dflt,
                   const char *meaning) {
    CaseKeySpec k(key, field, meaning);
    k.unit = unit;
    if constexpr (std::is_same_v<Field, unsigned Case::*>) {
        k.min = std::stod(values.front());
        k.max = std::stod(values.back());
    }
    k.choices = std::move(values);
    k.max_len = kWordMaxLen;
    k.default_text = dflt;
    return k;
}

CaseKeySpec boolean(const char *key, bool Case::*field, bool dflt, const char *meaning) {
    CaseKeySpec k(key, field, meaning);
    k.default_text = dflt ? "true" : "false";
    return k;
}

CaseKeySpec text(const char *key, std::string Case::*field, size_t max_len, const char *meaning) {
    CaseKeySpec k(key, field, meaning);
    k.max_len = max_len;
    return k;
}

enum class KeyKind { Own, Number, Choice, Boolean, Text };

KeyKind kind_of(const CaseKeySpec &k) {
    if (!k.choices.empty()) return KeyKind::Choice;
    if (std::holds_alternative<std::monostate>(k.field)) return KeyKind::Own;
    if (std::holds_alternative<bool Case::*>(k.field)) return KeyKind::Boolean;
    if (std::holds_alternative<std::string Case::*>(k.field)) return KeyKind::Text;
    return KeyKind::Number;
}

std::string joined(const std::vector<std::string> &words, const char *between) {
    std::string out;
    for (const auto &w : words) out += (out.empty() ? "" : between) + w;
    return out;
}

// A number as the schema shows it: the tables' doubles to 10 digits, a float parameter to its 6.
std::string shown(double v) {
    std::ostringstream o;
    o << std::setprecision(10) << v;
    return o.str();
}
std::string shown(float v) {
    std::ostringstream o;
    o << v;
    return o.str();
}
std::string shown(const KeyValue &v) {
    if (!v.key) return shown(v.plus);
    return (v.plus != 0 ? shown(v.plus) + " + " : "") + (v.times != 1 ? shown(v.times) + " " : "") + v.key;
}

template <class T>
std::string interval(const T &min, const T &max) {
    return "[" + shown(min) + ", " + shown(max) + "]";
}

void set_default(const CaseKeySpec &k, Case &c) {
    std::visit(Overload{
                   [](std::monostate) {},
                   [&](double Case::*f) { c.*f = key_value(*k.default_number, c); },
                   [&](std::optional<double> Case::*f) {
                       c.*f = k.default_number ? std::optional<double>(key_value(*k.default_number, c)) : std::nullopt;
                   },
                   [&](uint64_t Case::*f) { c.*f = static_cast<uint64_t>(key_value(*k.default_number, c)) * k.scale; },
                   [&](unsigned Case::*f) { c.*f = static_cast<unsigned>(std::stoul(k.default_text)); },
                   [&](bool Case::*f) { c.*f = k.default_text == "true"; },
                   [&](std::string Case::*f) { c.*f = k.default_text; },
               },
               k.field);
}

// A number key's value: in [min, max] as this case bounds it, or 0 where 0 means something.
double read_number(const Reader &r, const YAML::Node &n, const CaseKeySpec &k, const Case &c) {
    const double min = key_value(k.min, c);
    const double v = r.number(n, k.key, k.zero_means ? 0.0 : min, key_value(k.max, c));
    if (k.zero_means && v != 0 && v < min) {
        std::ostringstream os;
        os << "'" << k.key << "' is 0 (" << k.zero_means << ") or at least " << min << " " << k.unit << " (" << k.zero_why << ")";
        r.fail(n, os.str());
    }
    return v;
}

// A scalar key as the file gives it (n), or its default if it does not: into the member its row names.
void read_key(const Reader &r, const YAML::Node &n, const CaseKeySpec &k, Case &c) {
    if (!n) return set_default(k, c);
    const auto not_a_choice = [&] {
        r.fail(n, "'" + std::string(k.key) + "' must be one of " + joined(k.choices, ", ") + (*k.unit ? std::string(" ") + k.unit : ""));
    };
    std::visit(Overload{
                   [](std::monostate) {},
                   [&](double Case::*f) { c.*f = read_number(r, n, k, c); },
                   [&](std::optional<double> Case::*f) {
                       if (n.IsNull() && k.null_means) (c.*f).reset();
                       else c.*f = read_number(r, n, k, c);
                   },
                   [&](uint64_t Case::*f) { c.*f = static_cast<uint64_t>(read_number(r, n, k, c)) * k.scale; },
                   [&](unsigned Case::*f) {
                       const double v = read_number(r, n, k, c);
                       if (std::none_of(k.choices.begin(), k.choices.end(), [&](const std::string &w) { return std::stod(w) == v; }))
                           not_a_choice();
                       c.*f = static_cast<unsigned>(v);
                   },
                   [&](bool Case::*f) { c.*f = r.boolean(n, k.key); },
                   [&](std::string Case::*f) {
                       c.*f = r.text(n, k.key, k.max_len);
                       if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), c.*f) == k.choices.end()) not_a_choice();
                   },
               },
               k.field);
}

// The cells of a key's row in docs/CASES.md: type, unit and range, default, meaning.
std::vector<std::string> shown_row(const CaseKeySpec &k) {
    const std::string unit = k.unit;
    const auto with_unit = [&](const std::string &range) { return unit.empty() ? range : range.empty() ? unit : unit + ", " + range; };
    std::string meaning = k.meaning;
    if (k.zero_means) meaning += std::string(" (0: ") + k.zero_means + ")";
    if (k.null_means) meaning += std::string(" (null: ") + k.null_means + ")";
    switch (kind_of(k)) {
    case KeyKind::Own: return {k.key, k.documented.type, k.documented.unit_range, k.documented.default_value, meaning};
    case KeyKind::Choice: return {k.key, joined(k.choices, " | "), with_unit(""), k.default_text, meaning};
    case KeyKind::Boolean: return {k.key, "boolean", "", k.default_text, meaning};
    case KeyKind::Text: return {k.key, "text", "at most " + std::to_string(k.max_len) + " characters", k.default_text, meaning};
    case KeyKind::Number: break;
    }
    const bool integer = std::holds_alternative<uint64_t Case::*>(k.field);
    const std::string range = (k.zero_means ? "0 or " : "") + interval(k.min, k.max);
    return {k.key, integer ? "integer" : k.null_means ? "number or null" : "number", with_unit(range),
            k.default_number ? shown(*k.default_number) : "", meaning};
}

}  // namespace

CaseKeySpec CaseKeySpec::or_zero(const char *means, const char *why) const {
    CaseKeySpec k = *this;
    k.zero_means = means;
    k.zero_why = why;
    return k;
}

CaseKeySpec CaseKeySpec::or_null(const char *means) const {
    CaseKeySpec k = *this;
    k.null_means = means;
    return k;
}

CaseKeySpec CaseKeySpec::scaled(uint64_t by) const {
    CaseKeySpec k = *this;
    k.scale = by;
    return k;
}

const std::vector<CaseKeySpec> &case_key_specs() {
    const KeyValue duration = KeyValue::of("duration_s");
    static const std::vector<CaseKeySpec> keys = {
        own_code("name", "text", "1-100 of A-Z a-z 0-9 . _ -, not starting with . or -", "the file name",
            "the case's name in reports and bundle folders"),
        text("description", &Case::description, 4096, "one line for reports"),
        own_code("labels", "list of words", "", "[]", "ctest labels (ctest -L NAME)"),
        own_code("image", "path", "", "build/firmware/flight.elf", "ELF, Intel HEX or bin to run, relative to the case file"),
        own_code("rig", "preset name or path", "cases/rigs/NAME.yaml, or a .yaml path relative to the case", "paper-450", "the rig's physical parameters"),
        own_code("rig_overrides", "mapping", "rig parameters below", "{}", "changes to the preset"),
        choice("plant", &Case::plant, "", {"rig", "linear"}, "rig", "the Bullet hinge rig, or the linear rate model"),
        own_code("linear_model", "{b0, a1, a0, period_s}", "linear model keys below", "paper (7)", "the model plant: linear runs"),
        own_code("board", "board name or path", "boards/NAME.yaml, or a .yaml path relative to the case", "paper-rig",
            "the board's wiring: which pins, timers, buses and USARTs connect the chip to the ESCs, sensors and link (docs/BOARDS.md)"),
        own_code("sensors", "mapping", "sensor error keys below", "datasheet values", "sensor error parameters"),
        number("initial_angle_rad", &Case::initial_angle_rad, "rad", -1.5, 1.5, 0.0, "hinge angle at power-on"),
        number("duration_s", &Case::duration_s, "s", 0.01, 3600.0, 10.0, "virtual time of the run"),
        number("seed", &Case::seed, "", 0.0, 4294967295.0, 1.0, "sensor noise and gusts"),
        number("wall_timeout_s", &Case::wall_timeout_s, "s", 1.0, 36000.0, KeyValue::of("duration_s", 10, 60),
               "the emulator is killed after this much wall time"),
        choice("instruction_ns", &Case::instruction_ns, "ns", {"32", "64", "128", "256"}, "32", "cost of one guest instruction (icount)"),
        boolean("link", &Case::link, true, "the bench talks to the firmware over the board's link USART"),
        number("link_heartbeat_s", &Case::link_heartbeat_s, "s", kMinHeartbeat_s, 60.0, 0.1, "the reference is re-sent this often")
            .or_zero("never", "a frame takes 0.4 ms on the 230400 baud link"),
        choice("mode", &Case::mode, "", {"off", "pd", "cnf", "identify"}, "cnf", "the controller mode sent at setup_at_s"),
        boolean("observer", &Case::observer, false, "the disturbance observer on top of the mode"),
        own_code("params", "mapping", "firmware parameters below", "{}", "sent at setup_at_s (SetParam)"),
        own_code("params_file", "path", "", "", "a YAML mapping of more firmware parameters (hil identify writes one)"),
        number("setup_at_s", &Case::setup_at_s, "s", 0.0, duration, 0.05, "when mode and parameters are sent"),
        number("arm_at_s", &Case::arm_at_s, "s", 0.0, duration, 1.5, "when Arm is sent").or_null("never"),
        number("save_params_at_s", &Case::save_params_at_s, "s", 0.0, duration, std::nullopt,
               "SaveParams (the firmware stores its parameters in flash)"),
        number("read_params_at_s", &Case::read_params_at_s, "s", 0.0, duration, std::nullopt,
               "GetParam for every parameter (criteria firmware.param.NAME)"),
        own_code("reference", "list of shapes", "reference shapes below", "[]", "set-points, in time order"),
        number("reference_update_s", &Case::reference_update_s, "s", 0.005, 1.0, 0.01, "continuous references are sent this often"),
        own_code("disturbance", "list of shapes", "disturbance shapes below", "[]", "torque about the hinge, in time order"),
        own_code("faults", "list of {type, target, start_s, end_s, value}", "fault types below", "[]", "faults inserted between the board and the rig"),
        own_code("inputs", "list of actions", "inputs below", "[]",
            "what the bench applies to the board, in virtual time: pin levels, button presses, signals, bytes into a USART"),
        own_code("serial_ports", "mapping usartN: {rx, tx, baud}", "inputs below", "the board's link",
            "a USART's pins and baud for the inputs, where the board does not give them"),
        own_code("trace_pins", "list of pin names", "a board's pin name or PA0-PF15; at most 16", "[]",
            "each pin's level at every trace.csv row, as a column pin_NAME (1, 0, or empty where undriven)"),
        number("max_file_mb", &Case::max_file_bytes, "MiB", 1.0, 65536.0, 256.0,
               "cap on each recorded bundle file; past it the file ends with a line saying what was dropped, and what needs the whole file fails")
            .scaled(1u << 20),
        number("max_bundle_mb", &Case::max_bundle_bytes, "MiB", 1.0, 262144.0, 1024.0, "cap on all the recorded files together, likewise")
            .scaled(1u << 20),
        own_code("criteria", "mapping metric: {min, max}", "criteria below", "{}",
            "what the run must show; console / events: {match, never, from_s, to_s}; pins, latency: see Pin criteria"),
        own_code("matrix", "{draws, seed, vary, metrics, criteria}", "case matrices below", "none",
            "expands the case into instances NAME@K over values or random draws of its keys, judged together by campaign criteria"),
    };
    return keys;
}

double key_value(const KeyValue &v, const Case &c) {
    if (!v.key) return v.plus;
    for (const auto &k : case_key_specs())
        if (v.key == std::string(k.key)) return v.plus + v.times * c.*std::get<double Case::*>(k.field);
    throw std::logic_error(std::string("case_key_specs() has no number key '") + v.key + "'");
}

Case::Case() {
    for (const auto &k : case_key_specs()) set_default(k, *this);
    // A realistic zero-rate offset that the firmware must estimate.
    gyro.axis[0].bias = 0.5;
    gyro.axis[1].bias = -0.3;
    gyro.axis[2].bias = 0.2;
}

const std::vector<SensorErrorSpec> &sensor_error_specs() {
    using E = AxisErrorModel;
    const auto gyro = [](Case &c, int a) -> E & { return c.gyro.axis[a]; };
    const auto accel = [](Case &c, int a) -> E & { return c.imu.accel[a]; };
    static const std::vector<SensorErrorSpec> specs = {
        {"gyro_bias_dps", "dps", true, gyro, &E::bias, -100, 100, "zero-rate offset of each axis"},
        {"gyro_noise_density_dps_rtHz", "dps/sqrt(Hz)", false, gyro, &E::noise_density, 0, 10, "rate noise density, every axis"},
        {"gyro_scale_error", "fraction", false, gyro, &E::scale_error, -0.5, 0.5, "scale error, every axis: output x (1 + value)"},
        {"gyro_cross_axis", "fraction", false, gyro, &E::cross_axis, -0.2, 0.2, "each axis also reads this much of each other axis's input"},
        {"accel_bias_g", "g", true, accel, &E::bias, -100, 100, "zero-g offset of each axis"},
        {"accel_noise_density_g_rtHz", "g/sqrt(Hz)", false, accel, &E::noise_density, 0, 1, "acceleration noise density, every axis"},
        {"accel_cross_axis", "fraction", false, accel, &E::cross_axis, -0.2, 0.2, "each axis also reads this much of each other axis's input"},
    };
    return specs;
}

const std::vector<LinearModelKeySpec> &linear_model_key_specs() {
    using L = LinearModelParams;
    static const std::vector<LinearModelKeySpec> specs = {
        {"b0", "rad/s", &L::b0, 1e-9, 100, "the numerator: the command's gain"},
        {"a1", "-", &L::a1, -2, 2, "the denominator's coefficient of z"},
        {"a0", "-", &L::a0, -1, 1, "the denominator's constant"},
        {"period_s", "s", &L::period_s, 1e-4, 0.1, "the sample period T the model was identified at"},
    };
    return specs;
}

const std::vector<std::string> &criterion_metrics() {
    static const std::vector<std::string> m = {
        "rise_time_s", "overshoot_pct", "settling_time_s", "settling_time_5pct_s", "steady_state_error_rad", "iae_rad_s",
        "peak_command", "tracking_iae_rad_s", "max_tracking_error_rad", "deadline.missed_periods", "deadline.worst_latency_us",
        "deadline.unsampled_periods", "deadline.p99_latency_us", "deadline.latency_jitter_us", "deadline.margin_us",
        "deadline.periods", "guest_errors", "unmodelled_accesses", "resets", "watchdog_resets", "max_esc_us", "min_esc_us", "model_fit_pct", "console", "events",
        "coverage", "failsafe_latency_ms", "recovery_ms",
        // The frames the ESCs decoded and those they rejected (esc_frame, esc_frame_error events).
        "esc.frames", "esc.frame_errors",
        // What the firmware reports over the link (status.json "firmware"); firmware.param.NAME
        // is a value read back by read_params_at_s.
        "firmware.boots", "firmware.fault_reports", "firmware.boot_faults", "firmware.boot_reset_flags",
        "firmware.boot_param_source", "firmware.max_work_us", "firmware.min_stack_free_bytes", "firmware.saves",
        "firmware.last_save_result", "firmware.last_faults"};
    return m;
}

std::string case_schema_markdown() {
    std::ostringstream o;
    const auto row = [&](const std::vector<std::string> &cells) {
        o << "|";
        for (const auto &c : cells) {
            std::string cell;
            for (char ch : c) cell += ch == '|' ? std::string("\\|") : std::string(1, ch);  // a table cell keeps its pipes
            o << " " << cell << " |";
        }
        o << "\n";
    };
    const auto head = [&](const std::vector<std::string> &cells) {
        row(cells);
        row(std::vector<std::string>(cells.size(), "---"));
    };
    o << "<!-- Generated by `hil schema` from the case loader's own tables; ctest checks it. -->\n"
      << "# Case file schema\n\nA case is one YAML mapping. An unknown key, a wrong type or a value out of range is an "
         "error naming the file, the line and the key.\n\n## Top-level keys\n\n";
    head({"key", "type", "unit, range", "default", "meaning"});
    for (const auto &k : case_key_specs()) row(shown_row(k));
    o << "\n## Sensor errors (sensors)\n\nA bias is a list [x, y, z]; the others apply to every axis.\n\n";
    head({"key", "unit", "range", "default", "meaning"});
    Case defaults;
    for (const auto &s : sensor_error_specs()) {
        std::vector<std::string> axes;
        for (int a = 0; a < (s.per_axis ? 3 : 1); ++a) axes.push_back(shown(s.axis(defaults, a).*(s.field)));
        row({s.key, s.unit, interval(s.min, s.max), s.per_axis ? "[" + joined(axes, ", ") + "]" : axes[0], s.meaning});
    }
    o << "\n## Linear model (linear_model)\n\nThe rate model Ghat(z) = b0 / (z^2 + a1 z + a0) of the paper's (7), or an identified one.\n\n";
    head({"key", "unit", "range", "default", "meaning"});
    for (const auto &k : linear_model_key_specs())
        row({k.key, k.unit, interval(k.min, k.max), shown(LinearModelParams{}.*(k.field)), k.meaning});
    for (const auto &[title, shapes] : {std::pair{"Reference shapes", &reference_shapes()}, std::pair{"Disturbance shapes", &disturbance_shapes()}}) {
        o << "\n## " << title << "\n\nEach `{type, at_s, ...}`; each starts after the previous one ended.\n\n";
        head({"type", "keys (range)"});
        for (const auto &sh : *shapes) {
            std::string keys = "at_s";
            for (const auto &k : sh.keys) keys += std::string(", ") + k.key + " " + interval(k.min, k.max);
            if (std::string(sh.type) == "prbs") keys += ", length [1, 127] (default 127)";
            row({sh.type, keys});
        }
    }
    o << inputs_schema_markdown();
    o << matrix_schema_markdown();
    o << "\n## Fault types\n\n";
    head({"type", "target", "value", "what it does"});
    for (const FaultType &f : fault_types())
        row({f.name, f.targets, f.value_unit ? std::string(f.value_unit) + " " + interval(f.value_min, f.value_max) : "-", f.meaning});
    o << "\n## Firmware parameters (params)\n\n";
    head({"name", "unit", "default", "range", "meaning"});
    for (const auto &p : hlink::kParamSpecs)
        row({p.name, p.unit, shown(p.default_value), (p.exclusive ? "(" : "[") + shown(p.min) + ", " + shown(p.max) + (p.exclusive ? ")" : "]"),
             p.description});
    o << "\n## Rig parameters (rig_overrides, cases/rigs/*.yaml)\n\n";
    head({"name", "unit", "range", "meaning"});
    for (const auto &p : rig_param_specs()) row({p.name, p.unit, interval(p.min, p.max), p.description});
    o << "\n## Criteria\n\n`metric: {min: X, max: Y}` on any of these (metrics.json), `firmware.param.NAME` for a "
         "parameter read back, `console: {match: RE, never: RE, from_s: S, to_s: S}` on the console USART (the link's unless the board names one; "
         "`usart: usartN` for another USART's TX: the link's, the console's or a serial port the case names, each recorded as uartN_tx.tsv; a list of such criteria for several), and `events: {...}` "
         "the same on the event log, one line `kind detail` an event (events.tsv without its times):\n\n";
    for (const auto &m : criterion_metrics()) o << "- `" << m << "`\n";
    o << pin_criteria_schema_markdown();
    o << "\n" << coverage_criteria_doc() << ".\n";
    return o.str();
}


bool valid_case_name(const std::string &name, std::string &why) {
    if (name.empty() || name.size() > 100) why = "must be 1 to 100 characters";
    else if (name.substr(0, name.find('@')).find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-") != std::string::npos)
        why = "may hold only letters, digits, '.', '_' and '-' (and end in @N, a matrix instance)";
    else if (name.find('@') != std::string::npos &&
             (name.find('@') + 1 == name.size() || name.find_first_not_of("0123456789", name.find('@') + 1) != std::string::npos))
        why = "may end in @N (a matrix instance's number) and hold no other '@'";
    else if (name[0] == '.' || name[0] == '-') why = "must not start with '.' or '-'";
    else return true;
    return false;
}

Case load_case(const std::string &path, const std::string &presets_dir, const CaseOptions &options) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path + ": no such case file (or not a regular file)");
    if (fs::file_size(path, ec) > (1u << 20)) throw InputError(path + ": larger than 1 MiB; not a case file");
    return parse_case(read_small_file(path), path, presets_dir, options);
}

Case load_bundle_case(const std::string &bundle_dir, const std::string &presets_dir) {
    CaseOptions options;
    options.open_files = false;
    options.bundle_dir = bundle_dir;
    return load_case(bundle_dir + "/case.yaml", presets_dir, options);
}

namespace {

// The rig preset (the case's rig_overrides apply on top of it), and the board as the case, the
// bundle or the command line names it.
void load_rig_and_board(const Reader &r, const YAML::Node &root, const std::string &path, const std::string &presets_dir,
                        const CaseOptions &options, Case &c) {
    c.rig_preset = root["rig"] ? r.text(root["rig"], "rig", 1000) : "paper-450";
    c.rig_file = preset_file(r, root["rig"], "rig", c.rig_preset, presets_dir, path, options);
    const Reader pr(c.rig_file);
    const YAML::Node preset = load_yaml(pr, read_small_file(c.rig_file));
    pr.only(preset, "the rig preset", {"name", "description", "params"});
    if (preset["params"]) apply_rig(pr, preset["params"], "params", c.rig);
    c.board_ref = root["board"] ? r.text(root["board"], "board", 1000) : kDefaultBoard;
    if (!options.bundle_dir.empty() && fs::is_regular_file(options.bundle_dir + "/board.yaml")) {
        c.board = load_board(options.bundle_dir + "/board.yaml", options.boards_dir);  // the board the bundle ran on
    } else if (!options.board_override.empty()) {  // hil run --board: the user's word, from the command line
        c.board_ref = options.board_override;
        c.board = load_named_board(c.board_ref, options.boards_dir);
    } else {
        c.board = load_board(preset_file(r, root["board"], "board", c.board_ref, options.boards_dir, path, options), options.boards_dir);
    }
}

// Firmware parameters: a params_file's, then the case's own.
void load_params(const Reader &r, const YAML::Node &root, const std::string &path, const CaseOptions &options, Case &c) {
    if (const YAML::Node pf = root["params_file"]; pf && !options.open_files) {
        r.text(pf, "params_file");
    } else if (pf) {  // e.g. hil identify's identified_params.yaml
        const std::string file = file_ref(r, pf, "params_file", path, 1u << 20, options.allow_outside_paths);
        const Reader fr(file, false);  // not a case: its errors quote none of its text
        const YAML::Node params = load_yaml(fr, read_small_file(file));
        if (!params.IsMap()) fr.fail(params, "a params file is a mapping of firmware parameters");
        for (const auto &kv : params) {
            const std::string k = kv.first.Scalar();
            const hlink::ParamSpec *spec = hlink::param_spec(k.c_str());
            if (!spec) fr.fail(kv.first, "a key that is not a firmware parameter (the names: firmware/LINK.md)");
            c.params[k] = fr.number(kv.second, k, spec->min, spec->max);
        }
    }
    if (const YAML::Node p = root["params"]) {
        if (!p.IsMap()) r.fail(p, "'params' must be a mapping of firmware parameters");
        for (const auto &kv : p) {
            const std::string k = kv.first.Scalar();
            const hlink::ParamSpec *spec = hlink::param_spec(k.c_str());
            if (!spec) r.fail(kv.first, "unknown firmware parameter '" + k + "' (see firmware/LINK.md)");
            const double v = r.number(kv.second, k, spec->min, spec->max);
            if (!hlink::param_in_range(*spec, static_cast<float>(v)))
                r.fail(kv.second, "'" + k + "' = " + kv.second.Scalar() + " is outside (" + std::to_string(spec->min) + ", " +
                                      std::to_string(spec->max) + "), both ends excluded");
            c.params[k] = v;
        }
    }
}

void load_faults(const Reader &r, const YAML::Node &fl, Case &c) {
    if (!fl.IsSequence()) r.fail(fl, "'faults' must be a list");
    for (const auto &f : fl) {
        r.only(f, "a fault", {"type", "target", "start_s", "end_s", "value"});
        if (!f["type"] || !f["target"] || !f["start_s"]) r.fail(f, "a fault needs 'type', 'target' and 'start_s'");
        FaultSpec spec{r.text(f["type"], "type", 32), r.text(f["target"], "target", 16),
                       r.number(f["start_s"], "start_s", 0.0, c.duration_s), c.duration_s};
        if (f["end_s"]) spec.end_s = r.number(f["end_s"], "end_s", spec.start_s, c.duration_s);
        const FaultType *ft = fault_type(spec.type);
        if (!ft) {
            std::string list;
            for (const FaultType &t : fault_types()) list += (list.empty() ? "" : ", ") + std::string(t.name);
            r.fail(f["type"], "unknown fault type '" + spec.type + "' (" + list + ")");
        }
        const std::string alias = spec.target;
        spec.target = board_target(spec.target, c.board);
        const std::string as = alias == spec.target ? "" : " (" + alias + " on board " + c.board.name + ")";
        if (spec.target.empty()) r.fail(f["target"], "board " + c.board.name + " has no " + alias);
        if (!ft->target_ok(spec.target))
            r.fail(f["target"], "'" + spec.type + "' targets " + ft->targets + ", not '" + spec.target + "'" + as);
        if (const std::string why = fault_off_board(spec, c.board); !why.empty()) r.fail(f["target"], why);
        if (ft->value_unit && !f["value"])
            r.fail(f, "'" + spec.type + "' needs 'value' [" + ft->value_unit + "]");
        if (!ft->value_unit && f["value"]) r.fail(f["value"], "'" + spec.type + "' takes no 'value'");
        if (ft->value_unit) spec.value = r.number(f["value"], "value", ft->value_min, ft->value_max);
        if (spec.type == "sensor_spike") spec.end_s = std::min(c.duration_s, spec.start_s + kSpikeLength_s);
        c.faults.push_back(spec);
    }
}

// console.usart: usartN, whose TX the run records (uartN_tx.tsv): the link's, the console's or
// a serial port the case names.
unsigned recorded_usart(const Reader &r, const YAML::Node &n, const Case &c) {
    const std::string v = r.text(n, "usart", 16);
    if (v.size() != 6 || v.rfind("usart", 0) != 0 || v[5] < '1' || v[5] > '4') r.fail(n, "'usart' is usart1 .. usart4, not " + r.quoted(v));
    const unsigned u = static_cast<unsigned>(v[5] - '0');
    const bool recorded = u == (c.board.link.usart ? c.board.link.usart : 1) || u == c.board.console.usart ||
                          std::any_of(c.inputs.ports.begin(), c.inputs.ports.end(), [u](const SerialPort &p) { return p.usart == u; });
    if (!recorded) r.fail(n, "the run does not record " + v + "'s TX: it is neither the board's link nor its console; name its pins in serial_ports");
    return u;
}

// console / events: {match, never, from_s, to_s} (console: and usart).
Criterion pattern_criterion(const Reader &r, const std::string &k, const YAML::Node &n, const Case &c) {
    if (k == "console") r.only(n, "criterion console", {"match", "never", "from_s", "to_s", "usart"});
    else r.only(n, "criterion " + k, {"match", "never", "from_s", "to_s"});
    Criterion c1{k, std::nullopt, std::nullopt, std::nullopt, std::nullopt, 0, 1e300, n.Mark().line + 1};
    if (const YAML::Node u = n["usart"]) c1.usart = recorded_usart(r, u, c);
    c1.from_s = r.number(n, "from_s", 0.0, c.duration_s, 0.0);
    c1.to_s = r.number(n, "to_s", c1.from_s, c.duration_s, c.duration_s);
    for (const char *which : {"match", "never"}) {
        if (!n[which]) continue;
        const std::string re = r.text(n[which], k + "." + which, 1000);
        if (std::string why; !valid_pattern(re, why)) r.fail(n[which], k + "." + which + ": bad regular expression (RE2 syntax): " + why);
        (std::string(which) == "match" ? c1.match : c1.never) = re;
    }
    if (!c1.match && !c1.never) r.fail(n, "criterion " + k + " needs 'match' or 'never'");
    return c1;
}

void load_criteria(const Reader &r, const YAML::Node &cr, Case &c) {
    if (!cr.IsMap()) r.fail(cr, "'criteria' must be a mapping of metric: {min: X, max: Y}");
    const std::set<std::string> known(criterion_metrics().begin(), criterion_metrics().end());
    for (const auto &kv : cr) {
        const std::string k = kv.first.Scalar();
        if (k == "pins") {
            load_pin_criteria(r, kv.second, c);
            continue;
        }
        if (k == "latency") {
            load_latency_criteria(r, kv.second, c);
            continue;
        }
        if (k == "coverage") {
            c.coverage_limits = load_coverage_limits(r, kv.second);
            c.coverage = true;
            continue;
        }
        if (k == "console" || k == "events") {
            // One pattern criterion, or (console) a list of them: one per USART, say.
            if (k == "console" && kv.second.IsSequence()) {
                if (kv.second.size() == 0 || kv.second.size() > 16) r.fail(kv.second, "'console' as a list holds 1 to 16 criteria");
                for (const auto &one : kv.second) c.criteria.push_back(pattern_criterion(r, k, one, c));
            } else {
                c.criteria.push_back(pattern_criterion(r, k, kv.second, c));
            }
            continue;
        }
        const bool firmware_fact = k.rfind("firmware.param.", 0) == 0 && hlink::param_spec(k.substr(15).c_str());
        if (!known.count(k) && !firmware_fact) {
            std::string list;
            for (const auto &a : known) list += (list.empty() ? "" : ", ") + a;
            r.fail(kv.first, "unknown criterion '" + k + "' (known: " + list + ", firmware.param.NAME)");
        }
        r.only(kv.second, "criterion " + k, {"min", "max"});
        Criterion c1{k, std::nullopt, std::nullopt, std::nullopt, std::nullopt, 0, 1e300, kv.first.Mark().line + 1};
        if (kv.second["min"]) c1.min = r.number(kv.second["min"], k + ".min", -1e12, 1e12);
        if (kv.second["max"]) c1.max = r.number(kv.second["max"], k + ".max", -1e12, 1e12);
        if (!c1.min && !c1.max) r.fail(kv.second, "criterion " + k + " needs 'min' or 'max'");
        c.criteria.push_back(c1);
    }
}

}  // namespace

Case parse_case(const std::string &text, const std::string &path, const std::string &presets_dir, const CaseOptions &given) {
    CaseOptions options = given;
    if (options.boards_dir.empty()) options.boards_dir = default_boards_dir();
    const Reader r(path);
    const YAML::Node root = load_yaml(r, text);
    if (!root.IsMap()) r.fail(root, "a case is a mapping of keys (name, duration_s, reference, criteria, ...)");
    r.only_keys(root, "the case", case_key_specs());
    if (const CaseMatrix m = read_matrix(r, root); m.present)
        r.fail(root["matrix"], "the case is a matrix of " + std::to_string(m.instances) +
                                   " instances: hil run --instance K runs one, hil suite or hil gate all of them");
    Case c;
    c.path = path;
    c.name = root["name"] ? r.text(root["name"], "name", 200) : fs::path(path).stem().string();
    if (std::string why; !valid_case_name(c.name, why))
        r.fail(root["name"] ? root["name"] : root,
               std::string("the case's name") + (root["name"] ? "" : " (its file name)") + " " + why +
                   ": it names the bundle folder and the reports" + (root["name"] ? "" : "; rename the file or set 'name:'"));
    // The scalar keys, each through its row, in the table's order (a bound's key before the bounded).
    for (const auto &k : case_key_specs()) read_key(r, root[k.key], k, c);
    c.gyro.seed = c.seed * 2 + 1;
    c.imu.seed = c.seed * 2 + 2;
    if (const YAML::Node l = root["labels"]) {
        if (!l.IsSequence()) r.fail(l, "'labels' must be a list of words");
        for (const auto &x : l) {
            c.labels.push_back(r.text(x, "labels", 64));
            if (c.labels.back().empty() || c.labels.back().find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos)
                r.fail(x, "a label is a word of letters, digits, '_' and '-'");
        }
    }
    if (const YAML::Node img = root["image"])
        c.image = options.open_files ? file_ref(r, img, "image", path, 64u << 20, options.allow_outside_paths) : r.text(img, "image");
    load_rig_and_board(r, root, path, presets_dir, options, c);
    if (root["rig_overrides"]) apply_rig(r, root["rig_overrides"], "rig_overrides", c.rig);
    if (const YAML::Node lm = root["linear_model"]) {
        r.only_keys(lm, "linear_model", linear_model_key_specs());
        for (const auto &k : linear_model_key_specs()) c.linear.*(k.field) = r.number(lm, k.key, k.min, k.max, c.linear.*(k.field));
    }
    if (root["sensors"]) load_sensors(r, root["sensors"], c);
    load_params(r, root, path, options, c);
    c.reference_shape = load_shapes(r, root["reference"], "reference", reference_shapes(), c.duration_s);
    c.disturbance_shape = load_shapes(r, root["disturbance"], "disturbance", disturbance_shapes(), c.duration_s);
    for (const auto &p : expand_segments(c.reference_shape, c.reference_update_s, c.seed)) {
        if (std::fabs(p.value) > 1.5) r.fail(root["reference"], "the reference reaches " + std::to_string(p.value) +
                                                                     " rad at " + std::to_string(p.t_s) + " s (limit 1.5 rad)");
        c.reference.push_back({p.t_s, p.value});
    }
    for (const auto &p : expand_segments(c.disturbance_shape, 1e-3, c.seed)) c.disturbance.push_back({p.t_s, p.value});
    c.first_reference_is_step = !c.reference_shape.empty() && c.reference_shape.front().type == "step";
    if (const YAML::Node fl = root["faults"]) load_faults(r, fl, c);
    load_inputs(r, root, options.boards_dir, c);
    if (const YAML::Node tp = root["trace_pins"]) load_trace_pins(r, tp, c);
    if (const YAML::Node cr = root["criteria"]) load_criteria(r, cr, c);
    return c;
}

}  // namespace hil
