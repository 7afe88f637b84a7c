// SPDX-License-Identifier: MIT
// A test case as the user writes it (YAML), validated against its schema:
// every key known, every value typed and in range; errors name file and line.
#pragma once
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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
};

struct Case {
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
    std::string plant = "rig";        // rig (Bullet) | linear (the rate model `linear`)
    LinearModelParams linear;         // paper (7) unless the case gives another
    L3gd20Params gyro;
    Lsm303Params imu;
    double initial_angle_rad = 0;
    double duration_s = 10;
    uint64_t seed = 1;
    double wall_timeout_s = 120;
    unsigned instruction_ns = 32;     // CPU cost of one instruction (icount): 32 (48 MHz, CPI 1.5), 64, 128, 256
    unsigned gdb_port = 0;            // hil run --gdb: QEMU waits for gdb on 127.0.0.1:PORT (0: no gdb)
    bool link = true;                 // the bench talks to the firmware over the board's link USART
    double link_heartbeat_s = 0.1;    // the bench re-sends the reference this often (0: never)
    std::string mode = "cnf";         // off | pd | cnf | identify
    bool observer = false;            // the disturbance observer of Fig. 2 on top of the mode
    std::map<std::string, double> params;  // firmware parameters (link ParamId names)
    double setup_at_s = 0.05;         // when mode and parameters are sent
    std::optional<double> arm_at_s = 1.5;
    std::optional<double> save_params_at_s;   // SaveParams (the firmware stores its parameters in flash)
    std::optional<double> read_params_at_s;   // GetParam for every parameter (firmware.param.NAME)
    std::vector<Segment> reference_shape;     // as written: steps, ramps, doublets, sweeps ...
    std::vector<Segment> disturbance_shape;
    double reference_update_s = 0.01;         // continuous references are sent this often
    // Expanded: every set-point change the bench sends / every torque change.
    std::vector<ReferenceStep> reference;
    std::vector<TorqueStep> disturbance;
    bool first_reference_is_step = false;     // step-response metrics apply to reference[0]
    std::vector<FaultSpec> faults;
    std::vector<Criterion> criteria;
    // Caps on what the run records: each bundle file, and the bundle as a whole (bytes).
    uint64_t max_file_bytes = 256ull << 20;
    uint64_t max_bundle_bytes = 1024ull << 20;
    // Benchmark baselines, set from the command line only.
    bool record = true;
    bool null_plant = false;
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

// The fault types a case may insert: targets, the unit and range of `value` (none if
// value_unit is nullptr), and what the fault does.
struct FaultTypeSpec {
    const char *type;
    const char *targets;
    bool (*target_ok)(const std::string &target);
    const char *value_unit;
    double value_min, value_max;
    const char *meaning;
};
const std::vector<FaultTypeSpec> &fault_type_specs();

// The top-level keys of a case: the loader accepts these and no other.
struct CaseKeySpec {
    const char *key, *type, *unit_range, *default_value, *meaning;
};
const std::vector<CaseKeySpec> &case_key_specs();
const std::vector<std::string> &criterion_metrics();
// The whole schema (keys, shapes, faults, parameters, criteria) as Markdown.
std::string case_schema_markdown();

// The firmware parameters a case may set, with their link ids, units and ranges.


}  // namespace hil
