// SPDX-License-Identifier: MIT
// STM32F0 GPIO port: mode, type, speed, pulls, data, atomic set/reset, lock
// sequence and alternate-function selection. RM0091 section 8.
#include "hil/stm32f0_gpio.hpp"

#include <cstdio>

namespace hil {
using namespace gpio;

Stm32f0Gpio::Stm32f0Gpio(EventSink &sink, char port) : sink_(sink), port_(port) {
    std::snprintf(name_, sizeof name_, "GPIO%c", port);
    reset(0);
}

void Stm32f0Gpio::reset(Time now) {
    // RM0091 8.4.1/8.4.3/8.4.4: port A keeps PA13/PA14 as SWDIO/SWCLK after reset.
    const bool a = port_ == 'A';
    moder_ = (a ? kModerA : kModer).reset();
    ospeedr_ = (a ? kOspeedrA : kOspeedr).reset();
    pupdr_ = (a ? kPupdrA : kPupdr).reset();
    otyper_ = kOtyper.reset();
    odr_ = kOdr.reset();
    afrl_ = kAfrl.reset();
    afrh_ = kAfrh.reset();
    lckr_ = kLckr.reset();
    lock_seq_ = 0;
    locked_ = false;
    for (int &e : external_) e = -1;
    for (unsigned &st : states_) st = kPinUndriven;
    notify(now);
}

void Stm32f0Gpio::drive(unsigned pin, int level, Time now) {
    external_[pin] = level;
    notify(now);
}

void Stm32f0Gpio::notify(Time now) {
    const uint32_t levels = input_levels();
    if (levels != levels_) {
        levels_ = levels;
        if (on_input_change) on_input_change(now, levels);
    }
    if (!on_pin_change) return;
    uint32_t changed = 0;
    for (unsigned pin = 0; pin < kPins; ++pin) {
        const unsigned st = pin_state(pin);
        if (st != states_[pin]) changed |= 1u << pin;
        states_[pin] = st;
    }
    if (changed) on_pin_change(now, changed);
}

uint32_t Stm32f0Gpio::input_levels() const {
    uint32_t v = 0;
    for (unsigned pin = 0; pin < kPins; ++pin) {
        int level;
        if (mode(pin) == kAnalog) level = 0;
        else if (output_drive(pin) >= 0) level = output_drive(pin);
        else if (external_[pin] >= 0) level = external_[pin];
        else level = kPupdrFields[pin].get(pupdr_) == kPullUp;
        v |= static_cast<uint32_t>(level) << pin;
    }
    return v;
}

int Stm32f0Gpio::output_drive(unsigned pin) const {
    if (mode(pin) != kOutput) return -1;
    const bool high = kOdrFields[pin].on(odr_), open_drain = kOtyperFields[pin].on(otyper_);
    return high ? (open_drain ? -1 : 1) : 0;
}

unsigned Stm32f0Gpio::pin_state(unsigned pin) const {
    if (mode(pin) == kAlternate) return kPinAlternate + alternate(pin);
    const int drive = output_drive(pin);
    return drive < 0 ? kPinUndriven : static_cast<unsigned>(drive);
}

int Stm32f0Gpio::pin_level(unsigned pin) const {
    if (output_drive(pin) >= 0) return output_drive(pin);
    if (external_[pin] >= 0) return external_[pin];
    if (mode(pin) == kAnalog) return -1;  // 8.3.12: the pulls are disconnected in analog mode
    const uint32_t pull = kPupdrFields[pin].get(pupdr_);
    return pull == kPullUp ? 1 : pull == kPullDown ? 0 : -1;
}

// Every register holds its value between writes and the pin changes the bench schedules.
bool Stm32f0Gpio::read_is_stable(uint32_t offset, Time, Time &) { return offset <= BRR && offset % 4 == 0; }

uint32_t Stm32f0Gpio::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case MODER: return kModer.read(moder_);
    case OTYPER: return kOtyper.read(otyper_);
    case OSPEEDR: return kOspeedr.read(ospeedr_);
    case PUPDR: return kPupdr.read(pupdr_);
    case IDR: return kIdr.read(input_levels());
    case ODR: return kOdr.read(odr_);
    case BSRR: return kBsrr.read(0);  // write-only: reads its reset value
    case LCKR: return kLckr.read(LCKK.put(lckr_, locked_));
    case AFRL: return kAfrl.read(afrl_);
    case AFRH: return kAfrh.read(afrh_);
    case BRR: return kBrr.read(0);
    }
    sink_.guest_error(now, offset, std::string(name_) + " read of reserved offset");
    return 0;
}

void Stm32f0Gpio::write(uint32_t offset, unsigned size, uint32_t v, Time now) {
    write_reg(offset, size, v, now);
    notify(now);  // a mode, pull or output change can move an input level
}

void Stm32f0Gpio::write_reg(uint32_t offset, unsigned, uint32_t v, Time now) {
    // RM0091 8.4.8: a locked pin's configuration fields cannot change until reset.
    const auto keep_locked = [&](const Reg &r, const auto &pin_fields, unsigned first_pin, uint32_t old) {
        uint32_t frozen = 0;
        for (unsigned y = 0; y < sizeof pin_fields.at / sizeof pin_fields.at[0]; ++y)
            if (locked_ && ((LCK.get(lckr_) >> (first_pin + y)) & 1u)) frozen |= pin_fields[y].mask();
        return (old & frozen) | (r.write(old, v) & ~frozen);
    };
    switch (offset) {
    case MODER: moder_ = keep_locked(kModer, kModerFields, 0, moder_); return;
    case OTYPER: otyper_ = keep_locked(kOtyper, kOtyperFields, 0, otyper_); return;
    case OSPEEDR: ospeedr_ = keep_locked(kOspeedr, kOspeedrFields, 0, ospeedr_); return;
    case PUPDR: pupdr_ = keep_locked(kPupdr, kPupdrFields, 0, pupdr_); return;
    case IDR: sink_.guest_error(now, offset, std::string(name_) + "_IDR is read-only"); return;
    case ODR: odr_ = kOdr.write(odr_, v); return;
    case BSRR: odr_ = kOdr.write(odr_, (odr_ & ~BR.get(v)) | BS.get(v)); return;  // RM0091 8.4.7: BSy wins over BRy
    case BRR: odr_ &= ~BRR_BR.get(v); return;
    case AFRL: afrl_ = keep_locked(kAfrl, kAfrFields, 0, afrl_); return;
    case AFRH: afrh_ = keep_locked(kAfrh, kAfrFields, kPins / 2, afrh_); return;
    case LCKR: {
        // Lock key sequence: write LCKK=1, LCKK=0, LCKK=1 with the same pin mask, then read.
        const bool k = LCKK.on(v);
        const uint32_t pins = LCK.get(v);
        if (locked_) return;
        if (lock_seq_ == 0 && k) { lckr_ = pins; lock_seq_ = 1; }
        else if (lock_seq_ == 1 && !k && pins == lckr_) lock_seq_ = 2;
        else if (lock_seq_ == 2 && k && pins == lckr_) { locked_ = true; lock_seq_ = 0; }
        else { lock_seq_ = 0; sink_.guest_error(now, offset, std::string(name_) + "_LCKR: lock key sequence broken"); }
        return;
    }
    }
    sink_.guest_error(now, offset, std::string(name_) + " write of reserved offset");
}

}  // namespace hil
