// SPDX-License-Identifier: MIT
// A test case as the user writes it (YAML), validated against its schema:
// every key known, every value typed and in range; errors name file and line.
#pragma once
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "coverage.hpp"
#include "hil/run_config.hpp"
#include "signals.hpp"
#include "yaml_reader.hpp"

namespace hil {

struct ReferenceStep {
    double at_s;
    double value_rad;
};

struct TorqueStep {
    double at_s;
    double torque_N_m;
};

struct Criterion {
    std::string metric;               // a key of metrics.json (dots for nested: deadline.missed_periods)
    std::optional<double> min, max;   // the limit(s)
    // console / events: a regex that must / must not appear on the console USART, or in the event log
    // (a line "kind detail" an event)
    std::optional<std::string> match, never;
    double from_s = 0, to_s = 1e300;          // console / events: only what happened in this window
    int line = 0;
    unsigned usart = 0;                       // console: USARTn's TX (uartN_tx.tsv); 0: the console's
};

// A pin criterion (`criteria: pins: NAME: {...}`, pin_criteria.hpp): the measurements of one
// pin over a window, judged by the Criterion rows it adds (pins.NAME.period_ms.max, ...).
struct PinCriterion {
    std::string key;  // as the case names it: a board name (ld3_red) or a pin (PC6)
    BoardPin pin;
    double from_s = 0, to_s = 0;
    std::vector<std::pair<double, int>> levels;  // level_at: (t_s, 0 or 1)
};
enum class EdgeDir { rising, falling, any };
// A latency criterion (`criteria: latency: NAME: {...}`): from each edge of a pin, or each
// event of a kind, to the next edge of another pin.
struct LatencyCriterion {
    std::string name;
    BoardPin from, to;
    std::string from_event;  // the event kind, when `from` is `event:KIND`
    EdgeDir from_edge = EdgeDir::rising, to_edge = EdgeDir::rising;
    double from_s = 0, to_s = 0;
};

// A case as loaded. The members a scalar top-level key sets (duration_s, mode, ...) take their
// value and their default from that key's row of case_key_specs(); Case() holds every default.
struct Case {
    Case();
    std::string path;                 // the case file
    std::string name;
    std::string description;
    std::vector<std::string> labels;
    std::string image;                // resolved path; empty = the project's flight firmware
    std::string rig_preset;           // as the case names it: a preset name or a path
    std::string rig_file;             // the preset file it resolved to
    std::string board_ref;            // likewise the board (board.file: the file it resolved to)
    Board board;
    RigParams rig;
    std::string plant;                // rig (Bullet) | linear (the rate model `linear`)
    LinearModelParams linear;         // paper (7) unless the case gives another
    L3gd20Params gyro;
    Lsm303Params imu;
    double initial_angle_rad;
    double duration_s;
    uint64_t seed;
    double wall_timeout_s;
    unsigned instruction_ns;          // CPU cost of one instruction (icount): 32 (48 MHz, CPI 1.5), 64, 128, 256
    unsigned gdb_port = 0;            // hil run --gdb: QEMU waits for gdb on 127.0.0.1:PORT (0: no gdb)
    bool link;                        // the bench talks to the firmware over the board's link USART
    double link_heartbeat_s;          // the bench re-sends the reference this often (0: never)
    std::string mode;                 // off | pd | cnf | identify
    bool observer;                    // the disturbance observer of Fig. 2 on top of the mode
    std::map<std::string, double> params;  // firmware parameters (link ParamId names)
    double setup_at_s;                // when mode and parameters are sent
    std::optional<double> arm_at_s;
    std::optional<double> save_params_at_s;   // SaveParams (the firmware stores its parameters in flash)
    std::optional<double> read_params_at_s;   // GetParam for every parameter (firmware.param.NAME)
    std::vector<Segment> reference_shape;     // as written: steps, ramps, doublets, sweeps ...
    std::vector<Segment> disturbance_shape;
    double reference_update_s;                // continuous references are sent this often
    // Expanded: every set-point change the bench sends / every torque change.
    std::vector<ReferenceStep> reference;
    std::vector<TorqueStep> disturbance;
    bool first_reference_is_step = false;     // step-response metrics apply to reference[0]
    std::vector<FaultSpec> faults;
    RunInputs inputs;                         // levels, presses, signals, serial bytes (case_inputs.hpp)
    std::vector<Criterion> criteria;
    std::vector<PinCriterion> pin_criteria;         // what the pins.* criteria measure
    std::vector<LatencyCriterion> latency_criteria; // what the latency.* criteria measure
    std::vector<NamedPin> trace_pins;               // trace_pins: extra trace.csv columns pin_NAME
    std::vector<CoverageLimit> coverage_limits;  // criteria: coverage: (coverage_criteria.hpp)
    // Caps on what the run records: each bundle file, and the bundle as a whole (bytes).
    uint64_t max_file_bytes;
    uint64_t max_bundle_bytes;
    // Benchmark baselines, set from the command line only.
    bool record = true;
    bool null_plant = false;
    // Record firmware coverage (hil run --coverage; a case with coverage criteria asks for it too).
    bool coverage = false;
    // Polling loops run forward to the next event (hil run --fast-forward; QEMU's
    // hil-bridge.fast-forward, emulator/overlay/hw/misc/hil_fastfwd.c): the same bundle, faster.
    bool fast_forward = true;
    // With coverage: the function whose worst activation is profiled apart (hil run
    // --profile-function NAME, or FROM..TO: from FROM's entry to TO's) and the entries in the
    // image (found from the ELF before the run; profile_until 0: to NAME's return).
    std::string profile_function;
    uint64_t profile_entry = 0, profile_until = 0;
    std::vector<uint64_t> switch_helpers;  // with coverage: the image's __gnu_thumb1_case_* (call paths)
};

// How far a case's file references (image, params_file) may reach. By default a file a
// case names must lie inside the case's own tree: the Git work tree that holds the case
// file, or the case's folder if it is in none. A case from a pull request cannot read
// the runner's files; `hil run --allow-outside-paths` lifts this for a trusted case.
struct CaseOptions {
    bool allow_outside_paths = false;
    bool open_files = true;  // false: image and params_file are read as text, not opened (hil evaluate)
    std::string boards_dir;  // where `board: NAME` finds NAME.yaml (and boards_dir/mcu the MCU tables)
    std::string bundle_dir;  // a bundle's case: a rig or board given by path is the bundle's copy
    std::string board_override;  // hil run --board NAME|FILE: this board, whatever the case names
};

// A case's name, as it names bundle folders and reports: 1-100 of A-Z a-z 0-9 . _ -,
// not starting with '.' or '-'. False (and why) otherwise.
bool valid_case_name(const std::string &name, std::string &why);

// presets_dir: where `rig: NAME` finds NAME.yaml.
Case load_case(const std::string &path, const std::string &presets_dir, const CaseOptions &options = {});
// The case copy inside a bundle (BUNDLE/case.yaml): checked as any case, but its image and
// params_file (relative to where the case was) are not opened: judging needs neither.
Case load_bundle_case(const std::string &bundle_dir, const std::string &presets_dir);
// The same from the file's text; `path` names it in errors (and anchors relative paths).
Case parse_case(const std::string &text, const std::string &path, const std::string &presets_dir,
                const CaseOptions &options = {});

// A bound or the default of a number key: a constant, or plus + times x the value of another
// number key (setup_at_s <= duration_s; wall_timeout_s defaults to 60 + 10 duration_s). That
// key comes earlier in case_key_specs(), which is the order the loader reads them in.
struct KeyValue {
    double plus = 0, times = 0;
    const char *key = nullptr;
    KeyValue(double constant) : plus(constant) {}
    static KeyValue of(const char *key, double times = 1, double plus = 0) {
        KeyValue v(plus);
        v.times = times;
        v.key = key;
        return v;
    }
};

// The Case member a scalar key sets; its type is how the key is read: a number (double, or
// optional: no value unless given), an integer (uint64_t), one of a few numbers (unsigned),
// a boolean, a text or one of a few words (std::string). None: the key has its own code.
using CaseField = std::variant<std::monostate, double Case::*, std::optional<double> Case::*, uint64_t Case::*,
                               unsigned Case::*, bool Case::*, std::string Case::*>;

// The top-level keys of a case: the loader accepts these and no other. A scalar key is read
// through its row, and docs/CASES.md shows the same row: its range and default are these.
struct CaseKeySpec {
    CaseKeySpec(const char *key_, CaseField field_, const char *meaning_) : key(key_), field(field_), meaning(meaning_) {}
    const char *key;
    CaseField field;
    const char *unit = "";                   // of the value as written (an integer: before scale)
    KeyValue min = 0.0, max = 0.0;           // a number's range; one of a few: the first and last choice
    std::optional<KeyValue> default_number;  // a number's; none: the member has no value unless given
    uint64_t scale = 1;                      // an integer's member holds the value x scale (MiB -> bytes)
    const char *zero_means = nullptr;        // 0 is allowed too, below min, and means this ("never")
    const char *zero_why = "";               // why nothing between 0 and min is
    const char *null_means = nullptr;        // null is allowed and means this (the member has no value)
    std::vector<std::string> choices;        // one of a few: the values, as written
    size_t max_len = 0;                      // a text's or a word's longest
    std::string default_text;                // a text's, a choice's or a boolean's default, as written
    const char *meaning;
    // A key with its own code: its type, unit and range, and default as docs/CASES.md shows them.
    struct Documented {
        const char *type = "", *unit_range = "", *default_value = "";
    } documented;

    CaseKeySpec or_zero(const char *means, const char *why) const;
    CaseKeySpec or_null(const char *means) const;
    CaseKeySpec scaled(uint64_t by) const;
};
const std::vector<CaseKeySpec> &case_key_specs();
// A bound's or default's value in this case (its key's value as loaded so far).
double key_value(const KeyValue &v, const Case &c);

// The keys of `sensors`: each sets one field of the error model of all three axes of one sensor.
struct SensorErrorSpec {
    const char *key, *unit;
    bool per_axis;  // a list [x, y, z]; else one value for the three axes
    AxisErrorModel &(*axis)(Case &c, int a);
    double AxisErrorModel::*field;
    double min, max;
    const char *meaning;
};
const std::vector<SensorErrorSpec> &sensor_error_specs();

// The keys of `linear_model`: each a field of LinearModelParams (its default there).
struct LinearModelKeySpec {
    const char *key, *unit;
    double LinearModelParams::*field;
    double min, max;
    const char *meaning;
};
const std::vector<LinearModelKeySpec> &linear_model_key_specs();

const std::vector<std::string> &criterion_metrics();
// The whole schema (keys, shapes, faults, parameters, criteria) as Markdown.
std::string case_schema_markdown();

}  // namespace hil
