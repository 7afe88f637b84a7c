// SPDX-License-Identifier: MIT
// The resolved run: everything the in-emulator side of the bench needs, as
// the harness writes it into the bundle (run.json) and the session reads it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "hil/board.hpp"
#include "hil/hinge_rig.hpp"
#include "hil/linear_model_plant.hpp"
#include "hil/l3gd20.hpp"
#include "hil/lsm303dlhc.hpp"

namespace hil {

struct TimedBytes {
    int64_t t_ns;                 // when the first byte's start bit begins
    std::vector<uint8_t> bytes;
    std::string what;             // for the event log ("set_reference 1.0")
};

struct TimedValue {
    double t_s;
    double value;
};

// A fault the bench inserts between the board and the rig, active in [start_s, end_s).
struct FaultSpec {
    std::string type;    // the fault types and their targets: README "Writing a case"
    std::string target;  // gyro | accel | mag, 1..4 (motors), rx (link), pin | power, params, a peripheral
    double start_s = 0;
    double end_s = 0;
    double value = 0;    // the fault's magnitude, in the unit its type names (0 if it has none)
    bool active(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

struct RunConfig {
    std::string bundle_dir;
    double duration_s = 10.0;
    uint64_t seed = 1;
    RigParams rig;
    std::string plant = "rig";    // "rig": the Bullet hinge rig; "linear": the rate model below
    LinearModelParams linear;
    double initial_angle_rad = 0.0;
    L3gd20Params gyro;
    Lsm303Params imu;             // LSM303DLHC accelerometer and magnetometer
    Board board;                  // the wiring: what the session connects where
    double link_baud = 230400;    // the bench's side of the link USART (the board's link baud)
    std::vector<TimedBytes> link_tx;
    std::vector<TimedValue> reference_rad;   // for the trace: what the harness commanded
    std::vector<TimedValue> disturbance_N_m; // torque about the hinge, piecewise constant
    std::vector<FaultSpec> faults;
    bool record = true;           // write trace.csv, events.tsv, uart1_tx.tsv
    bool null_plant = false;      // benchmark baseline: no rig dynamics, sensors at rest
    // Caps on the recorded files: each one, and all together (bytes).
    uint64_t max_file_bytes = 256ull << 20;
    uint64_t max_bundle_bytes = 1024ull << 20;
    // The emulator ends itself after this much wall time (0: never, a gdb session), and
    // when the process that started it (parent_pid) is gone.
    double wall_timeout_s = 0;
    int64_t parent_pid = 0;
};

std::string to_json(const RunConfig &c);
// Throws std::runtime_error naming the field at fault.
RunConfig run_config_from_json(const std::string &text);

}  // namespace hil
