// SPDX-License-Identifier: MIT
// ST LSM303DLHC: accelerometer (I2C 0x19) and magnetometer (I2C 0x1E),
// datasheet DocID018771, sections 5-7.
#pragma once
#include "hil/st_mems_core.hpp"

namespace hil {

namespace lsm303 {
// Accelerometer registers (table 17)
enum AccelReg : uint8_t {
    CTRL_REG1_A = 0x20, CTRL_REG2_A = 0x21, CTRL_REG3_A = 0x22, CTRL_REG4_A = 0x23, CTRL_REG5_A = 0x24,
    CTRL_REG6_A = 0x25, REFERENCE_A = 0x26, STATUS_REG_A = 0x27, OUT_X_L_A = 0x28, OUT_Z_H_A = 0x2D,
    FIFO_CTRL_REG_A = 0x2E, FIFO_SRC_REG_A = 0x2F, INT1_CFG_A = 0x30, TIME_LATENCY_A = 0x3C, TIME_WINDOW_A = 0x3D,
};
// Magnetometer registers (table 17)
enum MagReg : uint8_t {
    CRA_REG_M = 0x00, CRB_REG_M = 0x01, MR_REG_M = 0x02, OUT_X_H_M = 0x03, OUT_Y_L_M = 0x08, SR_REG_M = 0x09,
    IRA_REG_M = 0x0A, IRB_REG_M = 0x0B, IRC_REG_M = 0x0C, TEMP_OUT_H_M = 0x31, TEMP_OUT_L_M = 0x32,
};
// CTRL_REG1_A (7.1.1): ODR[7:4] LPen[3] Zen Yen Xen; CTRL_REG4_A (7.1.4): BDU[7] BLE[6] FS[5:4] HR[3]
constexpr Field ODR{4, 4}, LPEN{3}, ZEN{2}, YEN{1}, XEN{0}, BDU{7}, BLE{6}, FS{4, 2}, HR{3};
// CRA_REG_M (7.2.1): TEMP_EN[7] DO[4:2]; CRB_REG_M (7.2.2): GN[7:5]; MR_REG_M (7.2.3): MD[1:0]
constexpr Field TEMP_EN{7}, DO{2, 3}, GN{5, 3}, MD{0, 2};
// CTRL_REG3_A (7.1.3): I1_CLICK[7] I1_AOI1[6] I1_AOI2[5] I1_DRDY1[4] I1_DRDY2[3] I1_WTM[2] I1_OVERRUN[1]
constexpr Field I1_CLICK{7}, I1_AOI1{6}, I1_AOI2{5}, I1_DRDY1{4}, I1_DRDY2{3}, I1_WTM{2}, I1_OVERRUN{1};
// CTRL_REG5_A (7.1.5): BOOT[7] FIFO_EN[6] LIR_INT1[3] D4D_INT1[2] LIR_INT2[1] D4D_INT2[0]
constexpr Field BOOT{7}, FIFO_EN{6}, LIR_INT1{3}, D4D_INT1{2}, LIR_INT2{1}, D4D_INT2{0};
// CTRL_REG6_A (7.1.6): H_LACTIVE[1] inverts the interrupt pins
constexpr Field H_LACTIVE{1};
// FIFO_CTRL_REG_A (7.1): FM[7:6] TR[5] FTH[4:0]
constexpr Field FM{6, 2}, TR{5}, FTH{0, 5};
enum FifoMode : uint8_t { kFmBypass = 0, kFmFifo = 1, kFmStream = 2, kFmTrigger = 3 };
constexpr uint8_t kAutoIncrement = 0x80;
constexpr uint8_t kIdA = 0x48, kIdB = 0x34, kIdC = 0x33;  // 'H', '4', '3'
}  // namespace lsm303

struct Lsm303Params {
    AxisErrorModel accel[3] = {{0, 0, 220e-6}, {0, 0, 220e-6}, {0, 0, 220e-6}};  // g, -, g/sqrt(Hz)
    AxisErrorModel mag[3] = {};  // gauss, -, gauss/sqrt(Hz)
    uint64_t seed = 2;
};

class Lsm303Accel : public StMemsCore {
public:
    Lsm303Accel(EventSink &sink, TruthFn truth, const Lsm303Params &params);
    void power_on_reset(Time t);
    // The INT1 pin (7.1.3): active (high, or low with H_LACTIVE) while a sample is unread
    // (I1_DRDY1) or, with the FIFO on, above the watermark (I1_WTM) or full (I1_OVERRUN);
    // attached, the chip converts at its ODR ticks on the scheduler.
    void attach_int1(Scheduler &sched, std::function<void(Time, bool level)> pin) { attach_pin(sched, std::move(pin)); }
    double odr_hz() const override;  // 0 in power-down
    unsigned resolution_bits() const;  // 8 low-power, 10 normal, 12 high-resolution
    double g_per_digit() const;  // for a count at that resolution

private:
    bool powered() const override { return odr_hz() > 0; }
    bool writable(uint8_t reg) const override;
    bool convert(int64_t index, bool filtered, Conversion &c) override;  // outputs left-justified
    bool watermark() const override;
    void stored(uint8_t, uint8_t, bool, Time) override {}
    void update_pin(Time t) override;
    void report_unmodelled(uint8_t reg, uint8_t v, Time t) override;

    const Lsm303Params &params_;
};

class Lsm303Mag : public I2cTarget {
public:
    Lsm303Mag(EventSink &sink, TruthFn truth, const Lsm303Params &params);
    bool start(Time t, bool read) override;
    bool write(Time t, uint8_t byte) override;
    uint8_t read(Time t) override;
    void stop(Time) override { expect_sub_ = false; }
    void power_on_reset(Time t);

private:
    void sample(Time t);
    uint8_t read_reg(uint8_t reg, Time t);

    EventSink &sink_;
    TruthFn truth_;
    const Lsm303Params &params_;
    uint8_t regs_[0x40] = {};
    int16_t out_[3] = {0, 0, 0};  // X, Y, Z counts
    bool drdy_ = false;
    Time on_since_ = kNever;
    int64_t last_index_ = -1;
    uint8_t sub_ = 0;
    bool expect_sub_ = false;
};

}  // namespace hil
