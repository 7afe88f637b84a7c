// SPDX-License-Identifier: MIT
// STM32F0 window watchdog, RM0091 section 24 (24.4 functional description, 24.6 registers).
#include "hil/stm32f0_wwdg.hpp"

#include <string>

namespace hil {
using namespace wwdg;

namespace {
constexpr uint32_t kT6 = 0x40;  // the reset happens when the counter falls below this
}

Stm32f0Wwdg::Stm32f0Wwdg(EventSink &sink, Scheduler &sched, IrqFn irq, std::function<uint64_t()> pclk_hz,
                         std::function<void(Time, const char *)> expire)
    : TimedBlock("WWDG", sink, sched, std::move(irq), std::move(pclk_hz)), expire_(std::move(expire)) {
    reset(0);
}

void Stm32f0Wwdg::reset(Time now) {
    // RM0091 24.6: CR 0x7F (WDGA 0), CFR 0x7F, SR 0.
    loaded_ = T.get(kCr.reset());
    cfr_ = kCfr.reset();
    sr_ = kSr.reset();
    loaded_at_ = now;
    hz_ = kernel_hz_();
    enabled_ = false;
    sched_.cancel(event_);
    drive_irq(false);
}

Time Stm32f0Wwdg::tick() const { return cycles_to_ns(4096ull << WDGTB.get(cfr_), hz_); }

uint64_t Stm32f0Wwdg::steps_at(Time now) const {
    const Time dt = tick();
    return dt > 0 && now > loaded_at_ ? static_cast<uint64_t>((now - loaded_at_) / dt) : 0;
}

uint32_t Stm32f0Wwdg::counter(Time now) const {
    // The counter runs whether enabled or not (RM0091 24.4: "free-running").
    return static_cast<uint32_t>((loaded_ - steps_at(now)) & 0x7Fu);
}

void Stm32f0Wwdg::load(uint32_t t7, Time now) {
    loaded_ = t7 & 0x7Fu;
    loaded_at_ = now;
    hz_ = kernel_hz_();
    schedule(now);
}

// RM0091 25.3: the counter is clocked by PCLK divided by 4096 x 2^WDGTB. The divider counts
// PCLK periods, so those it counted in the current step at the old PCLK stay counted and
// only the rest of the step runs at the new one: the step's start moves to where it would
// have been had the periods counted so far been at the new PCLK.
void Stm32f0Wwdg::clock_changed(Time now) {
    const uint64_t steps = steps_at(now);
    const Time last_decrement = loaded_at_ + static_cast<Time>(steps) * tick();
    const uint64_t old_hz = hz_;
    loaded_ = static_cast<uint32_t>((loaded_ - steps) & 0x7Fu);
    hz_ = kernel_hz_();
    const Time into_step = now > last_decrement ? now - last_decrement : 0;
    const Time into_step_at_new_rate =
        hz_ ? static_cast<Time>(static_cast<unsigned __int128>(into_step) * old_hz / hz_) : 0;
    loaded_at_ = now - into_step_at_new_rate;
    schedule(now);
}

// Events: EWIF when the counter reaches 0x40, the reset when it passes to 0x3F.
void Stm32f0Wwdg::schedule(Time now) {
    if (!enabled_ || loaded_ < kT6) {
        sched_.cancel(event_);
        return;
    }
    const Time dt = tick();
    if (dt == kNever) {  // no PCLK (Stop mode, RM0091 5.3.5): the counter stands still
        sched_.cancel(event_);
        return;
    }
    const Time at40 = loaded_at_ + static_cast<Time>(loaded_ - kT6) * dt;
    sched_.at(event_, at40 > now ? at40 : loaded_at_ + static_cast<Time>(loaded_ - kT6 + 1) * dt);
}

void Stm32f0Wwdg::on_event(Time t) {
    const uint32_t c = counter(t);
    if (c == kT6) {
        if (EWI.on(cfr_)) {
            sr_ |= EWIF.bit();
            drive_irq(true);
        }
        sched_.at(event_, t + tick());
        return;
    }
    if (enabled_ && c < kT6) {
        sink_.event(t, "watchdog", "WWDG counter passed 0x40: reset");
        expire_(t, "WWDG counter reached 0x3F");
    }
}

uint32_t Stm32f0Wwdg::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case CR: return counter(now) | (enabled_ ? WDGA.bit() : 0);
    case CFR: return kCfr.read(cfr_);
    case SR: return kSr.read(sr_);
    }
    sink_.guest_error(now, offset, "WWDG read of reserved offset");
    return 0;
}

void Stm32f0Wwdg::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    switch (offset) {
    case CR: {
        // RM0091 24.4: refreshing while the counter is above the window resets the MCU.
        if (enabled_ && counter(now) > W.get(cfr_)) {
            sink_.event(now, "watchdog", "WWDG refreshed outside the window: reset");
            expire_(now, "WWDG refreshed above the window");
            return;
        }
        if (WDGA.on(v) && !enabled_) sink_.event(now, "watchdog", "WWDG started");
        enabled_ = enabled_ || WDGA.on(v);  // set-only: cleared by reset alone
        load(T.get(v), now);
        return;
    }
    case CFR: {
        const uint32_t c = counter(now);
        cfr_ = kCfr.write(cfr_, v);  // EWI is set-only (rs)
        load(c, now);  // the counter keeps its value; only its rate may change
        return;
    }
    case SR:
        sr_ = kSr.write(sr_, v);  // EWIF rc_w0
        drive_irq(EWIF.on(sr_) && EWI.on(cfr_));
        return;
    }
    sink_.guest_error(now, offset, "WWDG write of reserved offset");
}

}  // namespace hil
