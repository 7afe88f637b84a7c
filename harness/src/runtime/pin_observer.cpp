// SPDX-License-Identifier: MIT
// A logic analyser on every pin of the chip (pin_observer.hpp).
#include "pin_observer.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace hil {

namespace {
constexpr double kMicrosecondsPerSecond = 1e6;
constexpr unsigned kPorts = 6;  // GPIOA..GPIOF
constexpr unsigned kTimers[] = {1, 2, 3, 14, 15, 16, 17};  // the timers with output channels

std::string pin_name(unsigned port, unsigned pin) { return std::string("P") + static_cast<char>('A' + port) + std::to_string(pin); }
// "CH2" -> channel 1 (0-based), complementary for "CH2N"; false for ETR and BKIN.
bool output_signal(const char *signal, unsigned &ch, bool &complementary) {
    if (signal[0] != 'C' || signal[1] != 'H') return false;
    ch = static_cast<unsigned>(signal[2] - '1');
    complementary = signal[3] == 'N';
    return true;
}
}  // namespace

void PinObserver::wire() {
    for (unsigned port = 0; port < kPorts; ++port)
        chip_.gpio[port]->on_pin_change = [this, port](Time t, uint32_t pins) {
            for (unsigned pin = 0; pin < 16; ++pin)
                if ((pins >> pin) & 1u) pin_changed(t, port, pin);
        };
    for (unsigned n : kTimers) {
        Stm32f0Tim &tim = *chip_.timer(n);
        auto main = std::move(tim.on_wave), comp = std::move(tim.on_complementary_wave);
        tim.on_wave = [this, n, main](Time t, unsigned ch, PwmWave w) {
            if (main) main(t, ch, w);
            wave_changed(t, n, ch, false, w);
        };
        tim.on_complementary_wave = [this, n, comp](Time t, unsigned ch, PwmWave w) {
            if (comp) comp(t, ch, w);
            wave_changed(t, n, ch, true, w);
        };
    }
}

void PinObserver::pin_changed(Time t, unsigned port, unsigned pin) {
    const Stm32f0Gpio &g = *chip_.gpio[port];
    const unsigned state = g.pin_state(pin);
    const std::string name = pin_name(port, pin);
    if (state < Stm32f0Gpio::kPinAlternate) {
        now_[port][pin] = {t, state == Stm32f0Gpio::kPinUndriven ? -1 : static_cast<int>(state), PwmWave{}};
        log_.event(t, "pin", name + (state == Stm32f0Gpio::kPinUndriven ? " z" : state == Stm32f0Gpio::kPinHigh ? " 1" : " 0"));
        return;
    }
    const unsigned af = state - Stm32f0Gpio::kPinAlternate;
    for (const Stm32f072::TimerPin &p : Stm32f072::timer_pins()) {
        unsigned ch = 0;
        bool complementary = false;
        if (p.port != port || p.pin != pin || p.af != af || !output_signal(p.signal, ch, complementary)) continue;
        const Stm32f0Tim &tim = *chip_.timer(p.tim);
        log_wave(t, port, pin, p, complementary ? tim.complementary_wave(ch) : tim.wave(ch));
        return;
    }
    now_[port][pin] = {t, -1, PwmWave{}};
    log_.event(t, "pin", name + " af" + std::to_string(af));
}

int PinObserver::level(unsigned port, unsigned pin, Time t) const {
    const PinNow &p = now_[port][pin];
    const PwmWave &w = p.wave;
    if (w.period_s <= 0) return p.level;
    if (w.high_s <= 0) return 0;
    if (w.high_s >= w.period_s) return 1;
    const double x = to_seconds(t - p.since) - w.rise_s;  // from the first rising edge
    const double phase = x - w.period_s * std::floor(x / w.period_s);
    return phase < w.high_s ? 1 : 0;
}

void PinObserver::wave_changed(Time t, unsigned tim, unsigned ch, bool complementary, const PwmWave &w) {
    for (const Stm32f072::TimerPin &p : Stm32f072::timer_pins()) {
        unsigned pch = 0;
        bool pcomp = false;
        if (p.tim != tim || !output_signal(p.signal, pch, pcomp) || pch != ch || pcomp != complementary) continue;
        if (chip_.gpio[p.port]->routed(p.pin, p.af)) log_wave(t, p.port, p.pin, p, w);
    }
}

void PinObserver::log_wave(Time t, unsigned port, unsigned pin, const Stm32f072::TimerPin &p, const PwmWave &w) {
    now_[port][pin] = {t, -1, w};
    char b[160];
    if (w.period_s <= 0)  // output disabled or counter stopped: the channel drives no signal
        std::snprintf(b, sizeof b, "%s TIM%u_%s off", pin_name(port, pin).c_str(), p.tim, p.signal);
    else
        std::snprintf(b, sizeof b, "%s TIM%u_%s high %.6f us period %.6f us rise %.6f us", pin_name(port, pin).c_str(), p.tim, p.signal,
                      w.high_s * kMicrosecondsPerSecond, w.period_s * kMicrosecondsPerSecond, w.rise_s * kMicrosecondsPerSecond);
    log_.event(t, "pin", b);
}

}  // namespace hil
