// SPDX-License-Identifier: MIT
// LSM303DLHC accelerometer and magnetometer: ODR, power modes (low-power,
// normal, high-resolution), full scale, left-justified outputs, BDU, BLE,
// STATUS data-ready/overrun, auto-increment, the 32-level FIFO (bypass, FIFO,
// stream) with its INT1 events; magnetometer gain, mode, X/Z/Y output order
// and identification registers. Samples the plant's specific force and field
// at the chip's own ODR. Datasheet DocID018771 Rev 2, 7.1-7.2.
#include "hil/lsm303dlhc.hpp"

#include <algorithm>
#include <cstdio>

namespace hil {
using namespace lsm303;

namespace {
constexpr double kStandardGravity = 9.80665;
}  // namespace

Lsm303Accel::Lsm303Accel(EventSink &sink, TruthFn truth, const Lsm303Params &params)
    : StMemsCore(sink, std::move(truth), "LSM303DLHC-A", FM, false), params_(params) {
    power_on_reset(0);
}

void Lsm303Accel::power_on_reset(Time t) {
    reset_core();  // CTRL_REG1_A 0x07 (table 18), the rest 0
    update_pin(t);
}

bool Lsm303Accel::writable(uint8_t reg) const {
    return (reg >= CTRL_REG1_A && reg <= REFERENCE_A) || reg == FIFO_CTRL_REG_A ||
           (reg >= INT1_CFG_A && reg <= TIME_WINDOW_A && reg != 0x31 && reg != 0x35 && reg != 0x39);
}

void Lsm303Accel::update_pin(Time t) {
    const uint8_t r3 = regs_[CTRL_REG3_A];
    // The FIFO's events reach the pin only while the FIFO runs; in bypass it has none to give.
    const bool fifo = fifo_.active();
    const bool fifo_routed = fifo && (I1_WTM.on(r3) || I1_OVERRUN.on(r3));
    const bool enabled = (I1_DRDY1.on(r3) || fifo_routed) && on_since_ != kNever;
    const bool active = enabled && ((I1_DRDY1.on(r3) && out_.unread()) ||
                                    (fifo && ((I1_WTM.on(r3) && watermark()) || (I1_OVERRUN.on(r3) && fifo_.full()))));
    pin_.update(t, active != H_LACTIVE.on(regs_[CTRL_REG6_A]), enabled ? on_since_ : kNever, odr_hz());
}

// FIFO_SRC_REG_A WTM: "set high when FIFO content exceeds watermark level" (FTH).
bool Lsm303Accel::watermark() const { return fifo_.active() && fifo_.count() > FTH.get(regs_[FIFO_CTRL_REG_A]); }

double Lsm303Accel::odr_hz() const {
    // Table 20: ODR[3:0]; 1001 is 1.344 kHz normal / 5.376 kHz low-power.
    const uint8_t r = regs_[CTRL_REG1_A];
    static const double odr[10] = {0, 1, 10, 25, 50, 100, 200, 400, 1620, 1344};
    const unsigned code = ODR.get(r);
    if (code >= 10) return 0;
    if (code == 9 && LPEN.on(r)) return 5376;
    return odr[code];
}

unsigned Lsm303Accel::resolution_bits() const {
    if (LPEN.on(regs_[CTRL_REG1_A])) return 8;
    return HR.on(regs_[CTRL_REG4_A]) ? 12 : 10;
}

double Lsm303Accel::g_per_digit() const {
    // Table 3 gives 1/2/4/12 mg/LSB for 12-bit counts at +-2/4/8/16 g; coarser modes scale by 2^(12-bits).
    static const double mg12[4] = {1.0, 2.0, 4.0, 12.0};
    return mg12[FS.get(regs_[CTRL_REG4_A])] * 1e-3 * static_cast<double>(1u << (12 - resolution_bits()));
}

// One conversion at sample `index` into data_ (no filter: `filtered` is never set); false if
// the sensor is stalled (no conversion).
bool Lsm303Accel::convert(int64_t index, bool, Conversion &c) {
    const double odr = odr_hz();
    const Time t_sample = on_since_ + static_cast<Time>(static_cast<double>(index) / odr * 1e9);
    c.truth = truth_(t_sample);
    const SensorTruth &truth = c.truth;
    const unsigned bits = resolution_bits();
    const double full = static_cast<double>((1 << (bits - 1)) - 1);
    const uint8_t en[3] = {XEN.bit(), YEN.bit(), ZEN.bit()};
    if (output_stalled && output_stalled(t_sample)) return false;  // data-ready stays as it is
    const bool frozen = output_frozen && output_frozen(t_sample);
    for (int a = 0; a < 3; ++a) {
        if (!(regs_[CTRL_REG1_A] & en[a])) continue;
        c.fresh |= static_cast<uint8_t>(1u << a);
        if (frozen) continue;
        const double g = apply_errors(cross_coupled(truth.specific_force_m_s2, a, params_.accel[a]) / kStandardGravity, params_.accel[a], odr / 2.0,
                                      params_.seed, static_cast<uint64_t>(a), static_cast<uint64_t>(index));
        double counts = std::nearbyint(g / g_per_digit());
        counts = counts > full ? full : (counts < -full - 1 ? -full - 1 : counts);  // saturation at full scale
        data_[a] = static_cast<int16_t>(static_cast<int32_t>(counts) * (1 << (16 - bits)));  // left-justified
        c.written |= static_cast<uint8_t>(1u << a);
    }
    return true;
}

void Lsm303Accel::report_unmodelled(uint8_t reg, uint8_t v, Time t) {
    const char *what = nullptr;
    switch (reg) {
    case CTRL_REG2_A:
        if (v) what = "CTRL_REG2_A: high-pass filter not modelled";
        break;
    case CTRL_REG3_A:
        if (static_cast<uint8_t>(v & ~(I1_DRDY1.bit() | I1_WTM.bit() | I1_OVERRUN.bit())))
            what = "CTRL_REG3_A: click, AOI and DRDY2 on INT1 not modelled";
        break;
    case CTRL_REG5_A:
        if (static_cast<uint8_t>(v & ~(BOOT.bit() | FIFO_EN.bit())))
            what = "CTRL_REG5_A: latched and 4D interrupts not modelled";
        break;
    case CTRL_REG6_A:
        if (static_cast<uint8_t>(v & ~H_LACTIVE.bit())) what = "CTRL_REG6_A: INT2 routing and activity not modelled";
        break;
    case FIFO_CTRL_REG_A:
        if (FM.get(v) == kFmTrigger)
            what = "FIFO_CTRL_REG_A: trigger mode (interrupt generator) not modelled; FIFO stays in bypass";
        break;
    case INT1_CFG_A:
        if (v) what = "INT1_CFG_A: interrupt generator not modelled";
        break;
    default: break;
    }
    report_register(reg, v, t, what, false);
}

Lsm303Mag::Lsm303Mag(EventSink &sink, TruthFn truth, const Lsm303Params &params)
    : sink_(sink), truth_(std::move(truth)), params_(params) {
    power_on_reset(0);
}

void Lsm303Mag::power_on_reset(Time) {
    for (auto &r : regs_) r = 0;
    regs_[CRA_REG_M] = 0x10;  // 15 Hz
    regs_[CRB_REG_M] = 0x20;  // +-1.3 gauss
    regs_[MR_REG_M] = 0x03;   // sleep
    regs_[IRA_REG_M] = kIdA;
    regs_[IRB_REG_M] = kIdB;
    regs_[IRC_REG_M] = kIdC;
    for (auto &o : out_) o = 0;
    drdy_ = false;
    on_since_ = kNever;
    last_index_ = -1;
    expect_sub_ = false;
}

void Lsm303Mag::sample(Time t) {
    if (on_since_ == kNever || t < on_since_) return;
    static const double odr_table[8] = {0.75, 1.5, 3.0, 7.5, 15.0, 30.0, 75.0, 220.0};  // table 72
    const double odr = odr_table[DO.get(regs_[CRA_REG_M])];
    int64_t index = static_cast<int64_t>(to_seconds(t - on_since_) * odr);
    const bool single = MD.get(regs_[MR_REG_M]) == 1;
    if (single && index > 1) index = 1;
    if (index <= last_index_) return;
    const Time t_sample = on_since_ + static_cast<Time>(static_cast<double>(index) / odr * 1e9);
    const SensorTruth truth = truth_(t_sample);
    // Table 75: gain in LSB/gauss for X/Y and for Z, by GN.
    static const double gain_xy[8] = {1100, 1100, 855, 670, 450, 400, 330, 230};
    static const double gain_z[8] = {980, 980, 760, 600, 400, 355, 295, 205};
    const unsigned gn = GN.get(regs_[CRB_REG_M]);
    for (int a = 0; a < 3; ++a) {
        const double gauss = apply_errors(cross_coupled(truth.field_gauss, a, params_.mag[a]), params_.mag[a], odr / 2.0, params_.seed + 7,
                                          static_cast<uint64_t>(a), static_cast<uint64_t>(index));
        const double counts = std::nearbyint(gauss * (a == 2 ? gain_z[gn] : gain_xy[gn]));
        // Datasheet 7.2.4: out-of-range reads -4096.
        out_[a] = (counts > 2047 || counts < -2048) ? static_cast<int16_t>(-4096) : static_cast<int16_t>(counts);
    }
    drdy_ = true;
    last_index_ = index;
    if (single) { regs_[MR_REG_M] = 0x03; on_since_ = kNever; }  // single conversion, then sleep
}

uint8_t Lsm303Mag::read_reg(uint8_t reg, Time t) {
    sample(t);
    if (reg >= OUT_X_H_M && reg <= OUT_Y_L_M) {
        // Output order is X, Z, Y, each high byte first (table 17).
        static const int axis_of[3] = {0, 2, 1};
        const int axis = axis_of[(reg - OUT_X_H_M) / 2];
        const uint16_t v = static_cast<uint16_t>(out_[axis]);
        const bool high = ((reg - OUT_X_H_M) & 1) == 0;
        if (reg == OUT_Y_L_M) drdy_ = false;
        return static_cast<uint8_t>(high ? v >> 8 : v & 0xFF);
    }
    if (reg == SR_REG_M) return drdy_ ? 0x01 : 0x00;
    return reg < 0x40 ? regs_[reg] : 0;
}

bool Lsm303Mag::start(Time, bool read) {
    if (!read) expect_sub_ = true;
    return true;
}

bool Lsm303Mag::write(Time t, uint8_t byte) {
    if (expect_sub_) { sub_ = byte & 0x7F; expect_sub_ = false; return true; }
    char msg[112];
    if (sub_ <= MR_REG_M) {
        regs_[sub_] = byte;
        if (sub_ == MR_REG_M) {
            const unsigned md = MD.get(byte);
            if (md <= 1) { on_since_ = t; last_index_ = 0; }
            else on_since_ = kNever;
        }
        if (sub_ == CRA_REG_M && TEMP_EN.on(byte)) {
            std::snprintf(msg, sizeof msg, "LSM303DLHC-M temperature sensor not modelled");
            sink_.unmodelled(t, sub_, msg);
        }
    } else {
        std::snprintf(msg, sizeof msg, "LSM303DLHC-M write 0x%02X to read-only or reserved register 0x%02X", byte, sub_);
        sink_.guest_error(t, sub_, msg);
    }
    sub_ = static_cast<uint8_t>((sub_ + 1) & 0x3F);  // the magnetometer always auto-increments
    return true;
}

uint8_t Lsm303Mag::read(Time t) {
    const uint8_t v = read_reg(sub_, t);
    sub_ = static_cast<uint8_t>((sub_ + 1) & 0x3F);
    return v;
}

}  // namespace hil
