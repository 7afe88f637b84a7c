// SPDX-License-Identifier: MIT
// ST L3GD20 three-axis gyroscope on I2C or SPI (datasheet DocID022116, sections 4.2 and 5-7).
#pragma once
#include "hil/spi_bus.hpp"
#include "hil/st_mems_core.hpp"

namespace hil {

namespace l3gd20 {
enum Reg : uint8_t {
    WHO_AM_I = 0x0F, CTRL_REG1 = 0x20, CTRL_REG2 = 0x21, CTRL_REG3 = 0x22, CTRL_REG4 = 0x23,
    CTRL_REG5 = 0x24, REFERENCE = 0x25, OUT_TEMP = 0x26, STATUS_REG = 0x27, OUT_X_L = 0x28, OUT_X_H = 0x29,
    OUT_Z_H = 0x2D, FIFO_CTRL_REG = 0x2E, FIFO_SRC_REG = 0x2F, INT1_CFG = 0x30, INT1_SRC = 0x31,
    INT1_THS_XH = 0x32, INT1_DURATION = 0x38,
};
constexpr uint8_t kWhoAmI = 0xD4;
constexpr uint8_t kAutoIncrement = 0x80;  // sub-address MSB (datasheet 5.1.1)
// CTRL_REG1 (7.2): DR[7:6] BW[5:4] PD[3] Zen Yen Xen
constexpr Field DR{6, 2}, BW{4, 2}, PD{3}, ZEN{2}, YEN{1}, XEN{0};
// CTRL_REG2 (7.3): bits 7:6 must be 0, HPM[5:4] (table 26), HPCF[3:0] (table 27)
constexpr Field CTRL_REG2_ZERO{6, 2}, HPM{4, 2}, HPCF{0, 4};
enum HighPassMode : uint8_t { kHpNormalResetOnRead = 0, kHpReference = 1, kHpNormal = 2, kHpAutoreset = 3 };
// CTRL_REG3 (7.4): I1_Int1[7] I1_Boot[6] H_Lactive[5] PP_OD[4] I2_DRDY[3] I2_WTM[2] I2_ORun[1] I2_Empty[0]
constexpr Field I1_INT1{7}, I1_BOOT{6}, H_LACTIVE{5}, PP_OD{4}, I2_DRDY{3}, I2_WTM{2}, I2_ORUN{1}, I2_EMPTY{0};
// CTRL_REG4 (7.5): BDU[7] BLE[6] FS[5:4] SIM[0]
constexpr Field BDU{7}, BLE{6}, FS{4, 2};
// CTRL_REG5 (7.6): BOOT[7] FIFO_EN[6] HPen[4] INT1_Sel[3:2] Out_Sel[1:0]
constexpr Field BOOT{7}, FIFO_EN{6}, HPEN{4}, INT1_SEL{2, 2}, OUT_SEL{0, 2};
// FIFO_CTRL_REG (7.16): FM[7:5] WTM[4:0]
constexpr Field FM{5, 3}, WTM{0, 5};
enum FifoMode : uint8_t { kFmBypass = 0, kFmFifo = 1, kFmStream = 2, kFmStreamToFifo = 3, kFmBypassToStream = 4 };
}  // namespace l3gd20

struct L3gd20Params {
    AxisErrorModel axis[3] = {{0.0, 0.0, 0.03}, {0.0, 0.0, 0.03}, {0.0, 0.0, 0.03}};  // dps, -, dps/sqrt(Hz) (datasheet table 4: Rn 0.03)
    uint64_t seed = 1;
};

// One register file behind both interfaces (datasheet 5: CS high selects I2C, low SPI).
class L3gd20 : public StMemsCore, public SpiTarget {
public:
    L3gd20(EventSink &sink, TruthFn truth, L3gd20Params params);
    // SPI, 4-wire (5.2): the first byte is RW (bit 7, 1 = read), MS (bit 6, auto-increment)
    // and the address; data follow MSB first. SDI is sampled on SPC rising edges and SDO
    // changes on falling ones, so the controller must clock in mode 0 or 3.
    void select(Time t) override;
    void deselect(Time t) override;
    uint32_t exchange(Time t, uint32_t mosi, unsigned bits, unsigned mode) override;
    void power_on_reset(Time t);
    // The DRDY/INT2 pin (7.4): high while a sample is unread (I2_DRDY) or, with the FIFO on, at
    // the watermark (I2_WTM), when full (I2_ORun) or when empty (I2_Empty). Once it is attached
    // the chip converts at its ODR ticks on the scheduler, so the pin rises when a sample lands.
    void attach_drdy(Scheduler &sched, std::function<void(Time, bool level)> pin) { attach_pin(sched, std::move(pin)); }
    // Output data rate and sensitivity as configured (datasheet tables 4 and 21).
    double odr_hz() const override;
    double dps_per_digit() const;
    // High-pass cut-off as configured (table 27); 0 for HPCF codes the table does not list.
    double hpf_cutoff_hz() const;

private:
    bool powered() const override;
    bool filtering() const override;  // the high-pass filter is on the output path
    bool writable(uint8_t reg) const override;
    bool convert(int64_t index, bool filtered, Conversion &c) override;
    void converted(const Conversion &c) override;
    bool watermark() const override;
    uint8_t read_other(uint8_t reg, Time t) override;
    void stored(uint8_t reg, uint8_t v, bool was_filtered, Time t) override;
    void update_pin(Time t) override;
    void report_unmodelled(uint8_t reg, uint8_t v, Time t) override;
    int16_t high_pass(int axis, int16_t counts);

    L3gd20Params params_;
    double hp_slow_[3] = {0.0, 0.0, 0.0};  // what the high-pass filter removes, per axis, in counts
    bool hp_reset_ = false;              // the next sample seeds the filter (REFERENCE read, HPM 00)
    // SPI transaction state: the byte shifting in and out, its bit count, whether the command
    // byte has come and whether it asked for a read.
    uint8_t spi_in_ = 0, spi_out_ = 0xFF;
    unsigned spi_bit_ = 0;
    bool spi_command_done_ = false, spi_read_ = false, spi_mode_reported_ = false, spi_3wire_reported_ = false;
    bool spi_last_bit_ = true;  // for a clock in mode 1 or 2: the bit the chip samples is the previous one
};

}  // namespace hil
