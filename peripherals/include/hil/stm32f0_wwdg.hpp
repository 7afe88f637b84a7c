// SPDX-License-Identifier: MIT
// STM32F0 system window watchdog (WWDG), RM0091 section 24: a 7-bit down-counter clocked
// by PCLK / 4096 / 2^WDGTB; once enabled (WDGA, set-only) it resets the MCU when T6 falls
// (the counter passes 0x40 -> 0x3F) or when CR is written while the counter is above the
// window W; the early wakeup interrupt (EWI, set-only) flags EWIF at 0x40. A PCLK change
// while it counts keeps the PCLK periods the divider has counted in the current step.
#pragma once
#include "hil/periph.hpp"

namespace hil {

namespace wwdg {
enum Offset : uint32_t { CR = 0x00, CFR = 0x04, SR = 0x08 };
// WWDG_CR (24.4.1), reset 0x7F: T[6:0] rw, WDGA[7] rs
constexpr Field T{0, 7, Access::rw, 0x7F}, WDGA{7, 1, Access::rs};
// WWDG_CFR (24.4.2), reset 0x7F: W[6:0] rw, WDGTB[8:7] rw, EWI[9] rs
constexpr Field W{0, 7, Access::rw, 0x7F}, WDGTB{7, 2}, EWI{9, 1, Access::rs};
// WWDG_SR (24.4.3), reset 0: EWIF[0] rc_w0
constexpr Field EWIF{0, 1, Access::rc_w0};
constexpr Field kCrFields[] = {T, WDGA}, kCfrFields[] = {W, WDGTB, EWI}, kSrFields[] = {EWIF};
constexpr Reg kCr = reg("WWDG_CR", CR, kCrFields), kCfr = reg("WWDG_CFR", CFR, kCfrFields), kSr = reg("WWDG_SR", SR, kSrFields);
}  // namespace wwdg

class Stm32f0Wwdg : public TimedBlock {
public:
    // pclk_hz: the APB clock the counter divides; expire: the watchdog resets the MCU.
    Stm32f0Wwdg(EventSink &sink, Scheduler &sched, IrqFn irq, std::function<uint64_t()> pclk_hz,
                std::function<void(Time, const char *)> expire);
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    uint32_t counter(Time now) const;  // T[6:0] as the core reads it
    // PCLK has just changed (the RCC's clocks_changed): count on at the new rate.
    void clock_changed(Time now);

private:
    void on_event(Time t) override;
    Time tick() const;                 // one counter decrement at the PCLK it counts with
    uint64_t steps_at(Time now) const;
    void load(uint32_t t7, Time now);  // counter = t7 at now, next events scheduled
    void schedule(Time now);

    std::function<void(Time, const char *)> expire_;
    uint32_t loaded_ = 0x7F, cfr_ = 0x7F, sr_ = 0;
    Time loaded_at_ = 0;
    uint64_t hz_ = 0;  // PCLK since loaded_at_
    bool enabled_ = false;
};

}  // namespace hil
