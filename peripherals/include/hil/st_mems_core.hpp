// SPDX-License-Identifier: MIT
// What ST's MEMS sensors with an X/Y/Z output block share (L3GD20 DocID022116 5.1.1, 7;
// LSM303DLHC accelerometer DocID018771 5.1.1, 7.1): one register file behind a sub-address
// that auto-increments while its MSB is set, the same layout of the registers the data path
// uses (below), sampling at the chip's own output data rate into the outputs or the FIFO,
// and the data-ready pin. Each chip adds its conversion, its other registers and its pin's
// sources; the LSM303DLHC's magnetometer has another layout and is not one of them.
#pragma once
#include <functional>

#include "hil/data_ready_pin.hpp"
#include "hil/i2c_bus.hpp"
#include "hil/sensor_truth.hpp"
#include "hil/st_axis_outputs.hpp"
#include "hil/st_fifo.hpp"

namespace hil {

namespace st_mems {
// The registers both chips place alike (L3GD20 table 16, LSM303DLHC table 17).
enum Reg : uint8_t {
    CTRL_REG1 = 0x20, CTRL_REG4 = 0x23, CTRL_REG5 = 0x24, STATUS_REG = 0x27, OUT_X_L = 0x28, OUT_Z_H = 0x2D,
    FIFO_CTRL_REG = 0x2E, FIFO_SRC_REG = 0x2F,
};
constexpr uint8_t kAutoIncrement = 0x80;  // sub-address MSB (L3GD20 5.1.1, LSM303DLHC 5.1.1)
constexpr uint8_t kCtrlReg1Reset = 0x07;  // power-down, X/Y/Z enabled (L3GD20 table 17, LSM303DLHC table 18)
// CTRL_REG1: Zen[2] Yen[1] Xen[0]; CTRL_REG4: BDU[7] BLE[6] FS[5:4]; CTRL_REG5: BOOT[7] FIFO_EN[6]
constexpr Field ZEN{2}, YEN{1}, XEN{0}, BDU{7}, BLE{6}, FS{4, 2}, BOOT{7}, FIFO_EN{6};
enum FifoMode : uint8_t { kFmBypass = 0, kFmFifo = 1, kFmStream = 2 };  // FM codes both chips share
}  // namespace st_mems

class StMemsCore : public I2cTarget {
public:
    bool start(Time t, bool read) override;
    bool write(Time t, uint8_t byte) override;
    uint8_t read(Time t) override;
    void stop(Time) override { expect_sub_ = false; }
    // Fault insertion: while it holds, new samples repeat the last output (a stuck value).
    std::function<bool(Time)> output_frozen;
    // Fault insertion: while it holds, no sample is converted at all (data-ready never set).
    std::function<bool(Time)> output_stalled;
    // The output data rate as configured; 0 where the chip does not convert.
    virtual double odr_hz() const = 0;

protected:
    // chip: the name its guest errors carry; fm: FM in FIFO_CTRL_REG; burst_wraps: with the FIFO
    // on, a burst read of OUT_Z_H rolls back to OUT_X_L (L3GD20 4.2.6; the LSM303DLHC names none).
    StMemsCore(EventSink &sink, TruthFn truth, const char *chip, Field fm, bool burst_wraps);
    struct Conversion {
        SensorTruth truth;
        uint8_t fresh = 0;    // axes converted (enabled), a bit each
        uint8_t written = 0;  // of those, the axes with a new value (not frozen)
    };
    // Registers and data path to power-on state (CTRL_REG1 kCtrlReg1Reset, the rest 0); the
    // chip then sets its own reset values and its pin.
    void reset_core();
    // Converts what the chip has sampled up to t into the outputs or the FIFO.
    void sample(Time t);
    // The index of the first sample converted after t.
    int64_t next_index(Time t) const;
    StFifo::Mode fifo_mode() const;
    void attach_pin(Scheduler &sched, std::function<void(Time, bool)> pin);
    // A register value the chip's model does not serve (what: why; nullptr: nothing to say), as
    // the firmware's fault (a value the datasheet does not allow) or the model's gap.
    void report_register(uint8_t reg, uint8_t v, Time t, const char *what, bool firmware_fault);

    // What each chip adds.
    virtual bool powered() const = 0;   // converting (CTRL_REG1 as written)
    virtual bool filtering() const { return false; }  // samples pass a filter with state
    virtual bool writable(uint8_t reg) const = 0;
    // One conversion at sample `index` into data_; false if the sensor is stalled (no conversion).
    virtual bool convert(int64_t index, bool filtered, Conversion &c) = 0;
    virtual void converted(const Conversion &) {}  // after the newest sample landed
    virtual bool watermark() const = 0;
    virtual uint8_t read_other(uint8_t reg, Time) { return reg < 0x40 ? regs_[reg] : 0; }
    // After a write landed in regs_ (and CTRL_REG1 switched the chip on or off).
    virtual void stored(uint8_t reg, uint8_t v, bool was_filtered, Time t) = 0;
    virtual void update_pin(Time t) = 0;
    virtual void report_unmodelled(uint8_t reg, uint8_t v, Time t) = 0;

    EventSink &sink_;
    TruthFn truth_;
    uint8_t regs_[0x40] = {};
    StAxisOutputs out_;
    StFifo fifo_;
    int16_t data_[3] = {0, 0, 0};  // the data path's newest value per axis, as the outputs hold it
    int64_t shaped_from_ = 0;      // the first sample index the filter and FIFO take
    Time on_since_ = kNever;
    int64_t last_index_ = -1;
    uint8_t sub_ = 0;
    bool expect_sub_ = false;
    DataReadyPin pin_;

private:
    uint8_t read_reg(uint8_t reg, Time t);
    void write_reg(uint8_t reg, uint8_t v, Time t);
    uint8_t next_sub() const;

    const char *chip_;
    Field fm_;
    bool burst_wraps_;
};

}  // namespace hil
