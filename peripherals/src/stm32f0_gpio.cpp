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
    moder_ = port_ == 'A' ? 0x28000000u : 0;
    ospeedr_ = port_ == 'A' ? 0x0C000000u : 0;
    pupdr_ = port_ == 'A' ? 0x24000000u : 0;
    otyper_ = odr_ = afrl_ = afrh_ = lckr_ = lock_seq_ = 0;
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
    for (unsigned pin = 0; pin < 16; ++pin) {
        const unsigned st = pin_state(pin);
        if (st != states_[pin]) changed |= 1u << pin;
        states_[pin] = st;
    }
    if (changed) on_pin_change(now, changed);
}

uint32_t Stm32f0Gpio::input_levels() const {
    uint32_t v = 0;
    for (unsigned pin = 0; pin < 16; ++pin) {
        int level;
        if (mode(pin) == kAnalog) level = 0;
        else if (output_drive(pin) >= 0) level = output_drive(pin);
        else if (external_[pin] >= 0) level = external_[pin];
        else level = ((pupdr_ >> (2 * pin)) & 3u) == kPullUp;
        v |= static_cast<uint32_t>(level) << pin;
    }
    return v;
}

int Stm32f0Gpio::output_drive(unsigned pin) const {
    if (mode(pin) != kOutput) return -1;
    const bool high = (odr_ >> pin) & 1u, open_drain = (otyper_ >> pin) & 1u;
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
    const uint32_t pull = (pupdr_ >> (2 * pin)) & 3u;
    return pull == kPullUp ? 1 : pull == kPullDown ? 0 : -1;
}

// Every register holds its value between writes and the pin changes the bench schedules.
bool Stm32f0Gpio::read_is_stable(uint32_t offset, Time, Time &) { return offset <= BRR && offset % 4 == 0; }

uint32_t Stm32f0Gpio::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case MODER: return moder_;
    case OTYPER: return otyper_;
    case OSPEEDR: return ospeedr_;
    case PUPDR: return pupdr_;
    case IDR: return input_levels();
    case ODR: return odr_;
    case BSRR: return 0;  // write-only
    case LCKR: return lckr_ | (locked_ ? LCKK.bit() : 0);
    case AFRL: return afrl_;
    case AFRH: return afrh_;
    case BRR: return 0;  // write-only
    }
    sink_.guest_error(now, offset, std::string(name_) + " read of reserved offset");
    return 0;
}

void Stm32f0Gpio::write(uint32_t offset, unsigned size, uint32_t v, Time now) {
    write_reg(offset, size, v, now);
    notify(now);  // a mode, pull or output change can move an input level
}

void Stm32f0Gpio::write_reg(uint32_t offset, unsigned, uint32_t v, Time now) {
    // RM0091 8.4.8: a locked pin's configuration bits cannot change until reset.
    const uint32_t locked_pins = locked_ ? (lckr_ & 0xFFFFu) : 0;
    const auto keep2 = [&](uint32_t old, uint32_t val) {
        uint32_t m = 0;
        for (unsigned p = 0; p < 16; ++p) if ((locked_pins >> p) & 1u) m |= 3u << (2 * p);
        return (old & m) | (val & ~m);
    };
    const auto keep4 = [&](uint32_t old, uint32_t val, unsigned first) {
        uint32_t m = 0;
        for (unsigned p = 0; p < 8; ++p) if ((locked_pins >> (p + first)) & 1u) m |= 0xFu << (4 * p);
        return (old & m) | (val & ~m);
    };
    switch (offset) {
    case MODER: moder_ = keep2(moder_, v); return;
    case OTYPER: otyper_ = (otyper_ & locked_pins) | (v & 0xFFFFu & ~locked_pins); return;
    case OSPEEDR: ospeedr_ = keep2(ospeedr_, v); return;
    case PUPDR: pupdr_ = keep2(pupdr_, v); return;
    case IDR: sink_.guest_error(now, offset, std::string(name_) + "_IDR is read-only"); return;
    case ODR: odr_ = v & 0xFFFFu; return;
    case BSRR: odr_ = ((odr_ & ~(v >> 16)) | v) & 0xFFFFu; return;  // RM0091 8.4.7: BSx wins over BRx
    case BRR: odr_ &= ~(v & 0xFFFFu); return;
    case AFRL: afrl_ = keep4(afrl_, v, 0); return;
    case AFRH: afrh_ = keep4(afrh_, v, 8); return;
    case LCKR: {
        // Lock key sequence: write LCKK=1, LCKK=0, LCKK=1 with the same pin mask, then read.
        const bool k = LCKK.on(v);
        const uint32_t pins = v & 0xFFFFu;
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
