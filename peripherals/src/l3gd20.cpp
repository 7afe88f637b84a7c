// SPDX-License-Identifier: MIT
// L3GD20 gyroscope: identity, control registers, ODR and full scale, block
// data update, endianness, STATUS data-ready/overrun, auto-increment, the
// high-pass filter in normal and reference mode, the 32-level FIFO (bypass,
// FIFO, stream) and the DRDY/INT2 pin with the FIFO's events; samples the
// plant's angular rate at the chip's own output data rate.
// Datasheet DocID022116 Rev 2: 4.2 (FIFO), 5.1 (I2C), 5.2 (SPI), 7 (registers), table 4
// (sensitivity), tables 26-27 (high-pass filter mode and cut-off).
#include "hil/l3gd20.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hil {
using namespace l3gd20;

namespace {
constexpr double kRadToDeg = 57.29577951308232;
// Table 27: high-pass cut-off in Hz by HPCF (rows 0000-1001) and ODR 95/190/380/760 Hz (columns).
constexpr unsigned kHpcfCodes = 10;
constexpr double kHpCutoffHz[kHpcfCodes][4] = {
    {7.2, 13.5, 27, 51.4},      {3.5, 7.2, 13.5, 27},     {1.8, 3.5, 7.2, 13.5},  {0.9, 1.8, 3.5, 7.2},
    {0.45, 0.9, 1.8, 3.5},      {0.18, 0.45, 0.9, 1.8},   {0.09, 0.18, 0.45, 0.9}, {0.045, 0.09, 0.18, 0.45},
    {0.018, 0.045, 0.09, 0.18}, {0.009, 0.018, 0.045, 0.09},
};
// The datasheet gives REFERENCE (7.7) no weight. Taken as a two's complement value in steps of
// the output's high byte, so its 8 bits span the full scale as the 16-bit output does.
constexpr int kReferenceLsb = 256;
}  // namespace

L3gd20::L3gd20(EventSink &sink, TruthFn truth, L3gd20Params params)
    : StMemsCore(sink, std::move(truth), "L3GD20", FM, true), params_(params) {
    power_on_reset(0);
}

void L3gd20::power_on_reset(Time t) {
    reset_core();  // CTRL_REG1 0x07 (table 17), the rest 0
    regs_[WHO_AM_I] = kWhoAmI;
    for (double &s : hp_slow_) s = 0.0;
    hp_reset_ = false;
    update_pin(t);
}

bool L3gd20::writable(uint8_t r) const {
    return (r >= CTRL_REG1 && r <= REFERENCE) || r == FIFO_CTRL_REG || r == INT1_CFG ||
           (r >= INT1_THS_XH && r <= INT1_DURATION);
}

bool L3gd20::powered() const { return PD.on(regs_[CTRL_REG1]); }

void L3gd20::update_pin(Time t) {
    const uint8_t r3 = regs_[CTRL_REG3];
    // The FIFO's events reach the pin only while the FIFO runs; in bypass it has none to give.
    const bool fifo = fifo_.active();
    const bool fifo_routed = fifo && (I2_WTM.on(r3) || I2_ORUN.on(r3) || I2_EMPTY.on(r3));
    const bool enabled = (I2_DRDY.on(r3) || fifo_routed) && on_since_ != kNever;
    const bool level = (I2_DRDY.on(r3) && out_.unread()) ||
                       (fifo && ((I2_WTM.on(r3) && watermark()) || (I2_ORUN.on(r3) && fifo_.full()) ||
                                 (I2_EMPTY.on(r3) && fifo_.empty())));
    pin_.update(t, enabled && level, enabled ? on_since_ : kNever, odr_hz());
}

double L3gd20::odr_hz() const {
    static const double odr[4] = {95.0, 190.0, 380.0, 760.0};
    return odr[DR.get(regs_[CTRL_REG1])];
}

double L3gd20::dps_per_digit() const {
    static const double sens[4] = {8.75e-3, 17.5e-3, 70e-3, 70e-3};
    return sens[FS.get(regs_[CTRL_REG4])];
}

double L3gd20::hpf_cutoff_hz() const {
    const unsigned code = HPCF.get(regs_[CTRL_REG2]);
    return code < kHpcfCodes ? kHpCutoffHz[code][DR.get(regs_[CTRL_REG1])] : 0.0;
}

// The output path takes the high-pass filter when HPen is set and Out_Sel is not 00, which
// selects the data straight from LPF1 (7.6).
bool L3gd20::filtering() const {
    const uint8_t r5 = regs_[CTRL_REG5];
    return HPEN.on(r5) && OUT_SEL.get(r5) != 0;
}

// FIFO_SRC_REG WTM (7.17): "FIFO filling is equal or higher than WTM level".
bool L3gd20::watermark() const { return fifo_.active() && fifo_.count() >= WTM.get(regs_[FIFO_CTRL_REG]); }

int16_t L3gd20::high_pass(int axis, int16_t counts) {
    if (HPM.get(regs_[CTRL_REG2]) == kHpReference)  // table 26: the output is the input less REFERENCE
        return saturate16(counts - static_cast<double>(static_cast<int8_t>(regs_[REFERENCE]) * kReferenceLsb));
    // Normal mode, first order: the slow part follows the input with time constant 1/(2 pi fc), so
    // a constant input leaves the output decaying as exp(-2 pi fc n / ODR) over samples n.
    double &slow = hp_slow_[axis];
    if (hp_reset_) slow = counts;
    slow += (1.0 - std::exp(-2.0 * M_PI * hpf_cutoff_hz() / odr_hz())) * (counts - slow);
    return saturate16(counts - slow);
}

// One conversion at sample `index` into data_, through the high-pass filter if `filtered`;
// false if the sensor is stalled (no conversion).
bool L3gd20::convert(int64_t index, bool filtered, Conversion &c) {
    const double odr = odr_hz();
    const Time t_sample = on_since_ + static_cast<Time>(static_cast<double>(index) / odr * 1e9);
    c.truth = truth_(t_sample);
    const double bandwidth = odr / 2.0;
    const uint8_t en[3] = {XEN.bit(), YEN.bit(), ZEN.bit()};
    if (output_stalled && output_stalled(t_sample)) return false;  // data-ready stays as it is
    const bool frozen = output_frozen && output_frozen(t_sample);
    for (int a = 0; a < 3; ++a) {
        if (!(regs_[CTRL_REG1] & en[a])) continue;
        c.fresh |= static_cast<uint8_t>(1u << a);
        if (frozen) continue;
        const double dps = apply_errors(cross_coupled(c.truth.rate_rad_s, a, params_.axis[a]) * kRadToDeg, params_.axis[a], bandwidth, params_.seed,
                                        static_cast<uint64_t>(a), static_cast<uint64_t>(index));
        const int16_t counts = saturate16(dps / dps_per_digit());
        data_[a] = filtered ? high_pass(a, counts) : counts;  // the filter works on the ADC's counts
        c.written |= static_cast<uint8_t>(1u << a);
    }
    if (filtered && c.written) hp_reset_ = false;
    return true;
}

void L3gd20::converted(const Conversion &c) {
    regs_[OUT_TEMP] = static_cast<uint8_t>(static_cast<int8_t>(25.0 - c.truth.temperature_c));  // -1 LSB/degC (table 5)
}

uint8_t L3gd20::read_other(uint8_t reg, Time) {
    // Table 26, HPM 00: reading REFERENCE resets the filter to the present input.
    if (reg == REFERENCE && filtering() && HPM.get(regs_[CTRL_REG2]) == kHpNormalResetOnRead) hp_reset_ = true;
    if (reg < 0x40) return regs_[reg];
    return 0;
}

void L3gd20::stored(uint8_t reg, uint8_t v, bool was_filtered, Time) {
    if (reg == CTRL_REG5 && BOOT.on(v)) {
        const uint8_t keep1 = regs_[CTRL_REG1];
        const uint8_t keep4 = regs_[CTRL_REG4];
        regs_[CTRL_REG5] = static_cast<uint8_t>(v & ~BOOT.bit());  // reboot reloads trimming; user registers kept
        regs_[CTRL_REG1] = keep1;
        regs_[CTRL_REG4] = keep4;
    }
    if (!was_filtered && filtering()) {  // the filter starts from rest: a constant input decays from its full value
        for (double &s : hp_slow_) s = 0.0;
        hp_reset_ = false;
    }
}

void L3gd20::report_unmodelled(uint8_t reg, uint8_t v, Time t) {
    const char *what = nullptr;
    bool firmware_fault = false;  // a value the datasheet does not allow, not a feature the model lacks
    switch (reg) {
    case CTRL_REG2:
        if (CTRL_REG2_ZERO.on(v)) { what = "CTRL_REG2: bits 7:6 must be 0 (7.3)"; firmware_fault = true; }
        else if (HPM.get(v) == kHpAutoreset) what = "CTRL_REG2: high-pass autoreset on interrupt (HPM 11) not modelled";
        else if (HPCF.get(v) >= kHpcfCodes) {
            what = "CTRL_REG2: HPCF above 1001 has no cut-off in table 27; filter passes the input";
            firmware_fault = true;
        }
        break;
    case CTRL_REG3:
        if (I1_INT1.on(v) || I1_BOOT.on(v) || H_LACTIVE.on(v) || PP_OD.on(v))
            what = "CTRL_REG3: INT1 routing, H_Lactive and PP_OD not modelled";
        break;
    case CTRL_REG5:
        if (OUT_SEL.get(v) >= 2) what = "CTRL_REG5: Out_Sel 1x selects LPF2, not modelled; output skips it";
        break;
    case FIFO_CTRL_REG:
        if (FM.get(v) > kFmStream)
            what = "FIFO_CTRL_REG: stream-to-FIFO, bypass-to-stream (INT1 trigger) and reserved modes not modelled; "
                   "FIFO stays in bypass";
        break;
    case INT1_CFG:
        if (v) what = "INT1_CFG: interrupt generator not modelled";
        break;
    default: break;
    }
    report_register(reg, v, t, what, firmware_fault);
}

void L3gd20::select(Time) {
    spi_bit_ = 0;
    spi_command_done_ = spi_read_ = false;
    expect_sub_ = false;
}

void L3gd20::deselect(Time) {
    spi_bit_ = 0;  // a byte cut short by CS rising is dropped
    spi_command_done_ = spi_read_ = false;
}

// The chip as an 8-bit shift register under the SPI clock: bytes are whole whatever the
// controller's frame size. Register reads happen when their byte starts to shift out, so a
// read ends where the controller stops clocking (no register is read ahead).
uint32_t L3gd20::exchange(Time t, uint32_t mosi, unsigned bits, unsigned mode) {
    const bool sampling_mode = mode == 0 || mode == 3;
    if (!sampling_mode && !spi_mode_reported_) {
        spi_mode_reported_ = true;
        char msg[160];
        std::snprintf(msg, sizeof msg, "L3GD20 SPI clocked in mode %u: the chip samples SDI on SPC rising edges and "
                                       "drives SDO on falling ones (datasheet 5.2: mode 0 or 3); bits are skewed", mode);
        sink_.guest_error(t, 0, msg);
    }
    if ((regs_[CTRL_REG4] & 1u) && !spi_3wire_reported_) {  // CTRL_REG4 SIM (7.5)
        spi_3wire_reported_ = true;
        sink_.unmodelled(t, CTRL_REG4, "L3GD20 3-wire SPI (SIM = 1) not modelled; the bus stays 4-wire");
    }
    uint32_t out = 0;
    for (unsigned i = bits; i-- > 0;) {
        if (spi_bit_ == 0) spi_out_ = spi_command_done_ && spi_read_ ? read(t) : 0xFF;  // SDO driven in data bytes only
        const bool wire_bit = ((mosi >> i) & 1u) != 0;
        const bool in_bit = sampling_mode ? wire_bit : spi_last_bit_;
        spi_last_bit_ = wire_bit;
        out = (out << 1) | ((spi_out_ >> 7) & 1u);
        spi_out_ = static_cast<uint8_t>(spi_out_ << 1);
        spi_in_ = static_cast<uint8_t>((spi_in_ << 1) | (in_bit ? 1u : 0u));
        if (++spi_bit_ < 8) continue;
        spi_bit_ = 0;
        if (!spi_command_done_) {
            spi_command_done_ = true;
            spi_read_ = (spi_in_ & 0x80u) != 0;
            sub_ = static_cast<uint8_t>(((spi_in_ & 0x40u) ? kAutoIncrement : 0u) | (spi_in_ & 0x3Fu));
        } else if (!spi_read_) {
            write(t, spi_in_);  // the I2C path's register write and auto-increment
        }
    }
    return out;
}

}  // namespace hil
