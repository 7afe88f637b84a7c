// SPDX-License-Identifier: MIT
// A logic analyser on every pin of the chip: each change of what the chip drives onto a pin
// goes into the event log as a `pin` event, whatever the board wires to it. A GPIO output's
// level; a timer channel's waveform (CHx and CHxN, polarity and dead time included) while
// the pin is in that channel's alternate function; another alternate function by number
// (its block's own record says what it sent: uartN_tx.tsv, the I2C segments); or undriven.
//   pin PA5 1 | pin PA5 0 | pin PA5 z | pin PA9 af1
//   pin PA8 TIM1_CH1 high 1000.000000 us period 2500.000000 us rise 0.000000 us
// (the wave rises `rise` after the event's time, then every period). The chip itself logs
// its clock output, MCO on PA8, as `pin PA8 clock 8000000 Hz`. Read back by
// harness/src/pin_timeline.hpp.
#pragma once
#include "hil/stm32f072.hpp"

namespace hil {

class PinObserver {
public:
    PinObserver(Stm32f072 &chip, EventSink &log) : chip_(chip), log_(log) {}
    PinObserver(const PinObserver &) = delete;  // the chip's hooks point back here
    PinObserver &operator=(const PinObserver &) = delete;
    // Hooks every port and every timer; a timer's existing wave observers (the ESCs') still run first.
    void wire();
    // The level on the pin at t (not before the last change): 0, 1, or -1 where the chip does
    // not drive it or drives it from another alternate function.
    int level(unsigned port, unsigned pin, Time t) const;

private:
    void pin_changed(Time t, unsigned port, unsigned pin);
    void wave_changed(Time t, unsigned tim, unsigned ch, bool complementary, const PwmWave &w);
    void log_wave(Time t, unsigned port, unsigned pin, const Stm32f072::TimerPin &p, const PwmWave &w);

    // What each pin does since when: a level, or a wave from t (rising rise_s after it).
    struct PinNow {
        Time since = 0;
        int level = -1;
        PwmWave wave;
    };
    PinNow now_[6][16];
    Stm32f072 &chip_;
    EventSink &log_;
};

}  // namespace hil
