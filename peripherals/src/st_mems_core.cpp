// SPDX-License-Identifier: MIT
// The register file, sampling and bus protocol ST's MEMS sensors share: L3GD20 datasheet
// DocID022116 4.2 (FIFO), 5.1 (I2C sub-address and auto-increment), 7 (registers);
// LSM303DLHC DocID018771 5.1.1 and 7.1 (accelerometer).
#include "hil/st_mems_core.hpp"

#include <algorithm>
#include <cstdio>

namespace hil {
using namespace st_mems;

StMemsCore::StMemsCore(EventSink &sink, TruthFn truth, const char *chip, Field fm, bool burst_wraps)
    : sink_(sink), truth_(std::move(truth)), chip_(chip), fm_(fm), burst_wraps_(burst_wraps) {}

void StMemsCore::reset_core() {
    for (auto &r : regs_) r = 0;
    regs_[CTRL_REG1] = kCtrlReg1Reset;
    out_.clear();
    fifo_.clear();
    for (auto &d : data_) d = 0;
    shaped_from_ = 0;
    on_since_ = kNever;
    last_index_ = -1;
    expect_sub_ = false;
}

void StMemsCore::attach_pin(Scheduler &sched, std::function<void(Time, bool)> pin) {
    pin_.attach(sched, std::move(pin), [this](Time t) {
        sample(t);
        update_pin(t);
    });
}

void StMemsCore::report_register(uint8_t reg, uint8_t v, Time t, const char *what, bool firmware_fault) {
    if (!what) return;
    char msg[192];
    std::snprintf(msg, sizeof msg, "%s register 0x%02X = 0x%02X: %s", chip_, reg, v, what);
    if (firmware_fault) sink_.guest_error(t, reg, msg);
    else sink_.unmodelled(t, reg, msg);
}

StFifo::Mode StMemsCore::fifo_mode() const {
    if (!FIFO_EN.on(regs_[CTRL_REG5])) return StFifo::Mode::bypass;
    switch (fm_.get(regs_[FIFO_CTRL_REG])) {
    case kFmFifo: return StFifo::Mode::fifo;
    case kFmStream: return StFifo::Mode::stream;
    default: return StFifo::Mode::bypass;  // bypass, and the trigger modes the chips refuse
    }
}

int64_t StMemsCore::next_index(Time t) const {
    const double odr = odr_hz();
    if (on_since_ == kNever || odr <= 0 || t < on_since_) return 0;
    return static_cast<int64_t>(to_seconds(t - on_since_) * odr) + 1;
}

void StMemsCore::sample(Time t) {
    const double odr = odr_hz();
    if (on_since_ == kNever || odr <= 0 || t < on_since_) return;
    const int64_t index = static_cast<int64_t>(to_seconds(t - on_since_) * odr);
    if (index <= last_index_) return;
    const bool fifo = fifo_.active();
    // BDU: outputs hold until both bytes of every started axis have been read. With the FIFO on,
    // the outputs change only as sets are read out (L3GD20 4.2.6), so there is nothing to hold.
    if (!fifo && BDU.on(regs_[CTRL_REG4]) && out_.held()) return;
    const bool unread = out_.unread();
    const bool filtered = filtering();
    // The samples before the newest count only through the filter's state and the FIFO, each in
    // sample order; without either, the outputs show just the newest.
    if (filtered || fifo) {
        const int64_t from = std::max(last_index_ + 1, shaped_from_);
        const int64_t first = filtered ? from : fifo_.first_useful(from, index);
        for (int64_t i = first; i < index && (filtered || fifo_.accepting()); ++i) {
            Conversion c;
            if (convert(i, filtered, c) && fifo) fifo_.push(StFifo::Sample{{data_[0], data_[1], data_[2]}}, out_);
        }
    }
    const bool shaped = index >= shaped_from_;  // false only for a sample from before they were turned on
    Conversion c;
    if (!convert(index, filtered && shaped, c)) {
        last_index_ = index;
        return;
    }
    if (fifo && shaped) {
        fifo_.push(StFifo::Sample{{data_[0], data_[1], data_[2]}}, out_);
    } else {
        for (int a = 0; a < 3; ++a)
            if (c.written & (1u << a)) out_.set(a, data_[a]);
    }
    out_.publish(c.fresh, unread || index > last_index_ + 1);
    last_index_ = index;
    converted(c);
}

uint8_t StMemsCore::read_reg(uint8_t reg, Time t) {
    sample(t);
    if (reg >= OUT_X_L && reg <= OUT_Z_H) {
        const uint8_t v = out_.read(reg - OUT_X_L, BLE.on(regs_[CTRL_REG4]));
        // With the FIFO on, reading the last output byte retires the oldest set (L3GD20 4.2.6).
        if (reg == OUT_Z_H && fifo_.active()) fifo_.pop(out_);
        return v;
    }
    if (reg == STATUS_REG) return out_.status();
    if (reg == FIFO_SRC_REG) return fifo_.src(watermark());  // EMPTY alone in bypass
    return read_other(reg, t);
}

void StMemsCore::write_reg(uint8_t reg, uint8_t v, Time t) {
    if (!writable(reg)) {
        char msg[112];
        std::snprintf(msg, sizeof msg, "%s write 0x%02X to read-only or reserved register 0x%02X", chip_, v, reg);
        sink_.guest_error(t, reg, msg);
        return;
    }
    // Samples converted under the old settings go through the old filter and FIFO first.
    const bool was_filtered = filtering();
    const bool was_shaped = was_filtered || fifo_.active();
    if (was_shaped) sample(t);
    const bool was_on = powered();
    regs_[reg] = v;
    if (reg == CTRL_REG1) {
        if (!was_on && powered()) { on_since_ = t; last_index_ = 0; shaped_from_ = 0; }
        if (!powered()) on_since_ = kNever;
    }
    stored(reg, v, was_filtered, t);
    fifo_.set_mode(fifo_mode());
    // Turned on, the filter and FIFO take only samples converted after this write.
    if (!was_shaped && (filtering() || fifo_.active())) shaped_from_ = next_index(t);
    update_pin(t);
    report_unmodelled(reg, v, t);
}

bool StMemsCore::start(Time, bool read) {
    if (!read) expect_sub_ = true;
    return true;
}

// Auto-increment over the sub-address's low 7 bits, rolled back at OUT_Z_H where the chip does.
uint8_t StMemsCore::next_sub() const {
    if (burst_wraps_ && fifo_.active() && (sub_ & 0x7F) == OUT_Z_H) return static_cast<uint8_t>(kAutoIncrement | OUT_X_L);
    return static_cast<uint8_t>(kAutoIncrement | ((sub_ + 1) & 0x7F));
}

bool StMemsCore::write(Time t, uint8_t byte) {
    if (expect_sub_) {
        sub_ = byte;
        expect_sub_ = false;
        return true;
    }
    write_reg(sub_ & 0x7F, byte, t);
    if (sub_ & kAutoIncrement) sub_ = static_cast<uint8_t>(kAutoIncrement | ((sub_ + 1) & 0x7F));
    return true;
}

uint8_t StMemsCore::read(Time t) {
    const uint8_t v = read_reg(sub_ & 0x7F, t);
    if (sub_ & kAutoIncrement) sub_ = next_sub();
    update_pin(t);  // reading the outputs clears data-ready
    return v;
}

}  // namespace hil
