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

// What the bench drives onto one pin (a case's `inputs:` by pin or button name), in virtual
// time: a level, a button press, or a signal. Its edges: input_schedule.hpp.
struct PinInput {
    enum class Kind { level, press, square, pwm, pulses, sweep, train };
    Kind kind = Kind::level;
    BoardPin pin;
    std::string label;      // as the event log names the action ("user (PA0) press 50 ms")
    int64_t start_ns = 0;   // the level set, the press, the first edge
    int64_t stop_ns = 0;    // press: its release; square, pwm, sweep: the pin goes low; pulses: after the last
    int level = 1;          // level: 1 high, 0 low, -1 released (the pin follows its pull); press: the active level
    double freq_hz = 0;     // square, pwm; sweep: the frequency at start_ns
    double to_hz = 0;       // sweep: the frequency reached at stop_ns (linear in time)
    double duty = 0.5;      // pwm: the high fraction of each period (square: 0.5)
    uint64_t count = 0;     // pulses: how many
    int64_t width_ns = 0, period_ns = 0;  // pulses: each one's high time, and rising edge to rising edge
    std::vector<int64_t> edges_ns;        // train (an RC receiver's PPM or PWM): rising, falling, rising ... in time order
};

// A USART the bench talks to as a serial terminal: its RX pin (what the bench sends arrives
// there), its TX pin (what it watches for the expect list) and the bench's baud.
struct SerialPort {
    unsigned usart = 0;
    BoardPin rx, tx;
    double baud = 115200;
    // The bench's frame format on this port: 8N1 unless an RC protocol sets another (SBUS: 8E2, inverted line).
    unsigned data_bits = 8;
    unsigned parity = 0;  // 0 none, 1 even, 2 odd
    double stop_bits = 1;
    bool inverted = false;
    bool is_8n1() const { return data_bits == 8 && parity == 0 && stop_bits == 1 && !inverted; }
};

// Bytes into a serial port at a time (the first byte's start bit), one frame after another.
struct SerialSend {
    unsigned usart = 0;
    int64_t at_ns = 0;
    std::vector<uint8_t> bytes;
    std::string what;  // the event log's text
};

// An expect/send step: when `expect` has appeared in the USART's TX (after the previous
// step's match), `send` goes to its RX delay_ns later. Each USART's steps run in order.
struct SerialExpect {
    unsigned usart = 0;
    std::string expect;
    std::vector<uint8_t> send;
    int64_t delay_ns = 0;
    std::string what;
};

// A transaction the bench makes as the master of an I2C bus (a case's i2c_master input)
// towards the chip's I2C in slave mode, on the bus's SCL/SDA pins as the board wires them.
struct I2cMasterInput {
    unsigned bus = 1;  // I2C1 or I2C2
    BoardPin scl, sda;
    int64_t at_ns = 0;
    uint16_t address = 0;
    bool ten_bit = false;
    std::vector<uint8_t> write;
    unsigned read = 0;
    double bus_hz = 100e3;
    int64_t stretch_timeout_ns = 25'000'000;
    std::string what;  // the event log's text
};

struct RunInputs {
    std::vector<PinInput> pins;
    std::vector<SerialPort> ports;
    std::vector<SerialSend> sends;
    std::vector<SerialExpect> expects;
    std::vector<I2cMasterInput> i2c_masters;
    bool empty() const { return pins.empty() && sends.empty() && expects.empty() && i2c_masters.empty(); }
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
    RunInputs inputs;             // the case's inputs: pins and serial ports
    std::vector<NamedPin> trace_pins;  // each one's level is a trace.csv column pin_NAME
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
