// SPDX-License-Identifier: MIT
// STM32F0 IWDG: key register (start, reload, register access), prescaler and
// reload with their update flags, window option, and the reset on timeout.
// Once started it cannot be stopped, except by a reset. RM0091 section 25.
#include "hil/stm32f0_iwdg.hpp"

#include <cmath>

namespace hil {
using namespace iwdg;

namespace {
constexpr int kUpdateLsiCycles = 5;  // RM0091 25.3.5: an update takes up to 5 LSI cycles
}

Stm32f0Iwdg::Stm32f0Iwdg(EventSink &sink, Scheduler &sched, std::function<void(Time, const char *)> expire, double lsi_hz)
    : sink_(sink), sched_(sched), expire_(std::move(expire)), lsi_hz_(lsi_hz) {
    timeout_ = sched_.add([this](Time t) {
        running_ = false;
        sink_.event(t, "watchdog", "IWDG counter reached 0");
        expire_(t, "IWDG timeout");
    });
    reset(0);
}

void Stm32f0Iwdg::reset(Time) {
    running_ = unlocked_ = false;
    pr_ = active_pr_ = kPr.reset();
    rlr_ = kRlr.reset();
    winr_ = kWinr.reset();
    reloaded_at_ = 0;
    for (Time &b : busy_until_) b = 0;
    sched_.cancel(timeout_);
}

Time Stm32f0Iwdg::tick() const {
    const double divider = static_cast<double>(4u << active_pr_);  // /4 .. /256 (RM0091 25.4.2)
    return static_cast<Time>(std::llround(divider / lsi_hz_ * 1e9));
}

uint32_t Stm32f0Iwdg::counter(Time now) const {
    if (!running_) return rlr_;
    const Time elapsed = (now - reloaded_at_) / tick();
    return elapsed >= static_cast<Time>(rlr_) ? 0 : rlr_ - static_cast<uint32_t>(elapsed);
}

void Stm32f0Iwdg::reload(Time now) {
    active_pr_ = pr_;
    reloaded_at_ = now;
    sched_.at(timeout_, now + static_cast<Time>(rlr_ + 1) * tick());
}

uint32_t Stm32f0Iwdg::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case KR: return kKr.read(0);  // write-only: reads its reset value
    case PR: return kPr.read(pr_);
    case RLR: return kRlr.read(rlr_);
    case WINR: return kWinr.read(winr_);
    case SR:
        return kSr.read(PVU.put(0, now < busy_until_[0]) | RVU.put(0, now < busy_until_[1]) |
                        WVU.put(0, now < busy_until_[2]));
    }
    sink_.guest_error(now, offset, "IWDG read of reserved offset");
    return 0;
}

void Stm32f0Iwdg::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    const Time update = static_cast<Time>(std::llround(kUpdateLsiCycles / lsi_hz_ * 1e9));
    switch (offset) {
    case KR:
        switch (KEY.get(v)) {
        case kKeyAccess: unlocked_ = true; return;
        case kKeyStart:
            unlocked_ = false;
            if (!running_) {
                running_ = true;
                sink_.event(now, "watchdog", "IWDG started");
                if (on_start) on_start(now);
                reload(now);
            }
            return;
        case kKeyReload:
            unlocked_ = false;
            if (!running_) return;
            // RM0091 25.3.3: with the window enabled, a reload while the counter is above WINR resets.
            if (winr_ != kWinr.reset() && counter(now) > winr_) {
                running_ = false;
                sched_.cancel(timeout_);
                sink_.event(now, "watchdog", "IWDG reloaded outside its window");
                expire_(now, "IWDG window violation");
                return;
            }
            reload(now);
            return;
        default:
            unlocked_ = false;  // any other key write-protects PR/RLR/WINR again
            return;
        }
    case PR: case RLR: case WINR:
        if (!unlocked_) {
            sink_.guest_error(now, offset, "IWDG register written without the 0x5555 access key; ignored");
            return;
        }
        if (offset == PR) { pr_ = kPr.write(pr_, v); busy_until_[0] = now + update; }
        if (offset == RLR) { rlr_ = kRlr.write(rlr_, v); busy_until_[1] = now + update; }
        if (offset == WINR) {
            winr_ = kWinr.write(winr_, v);
            busy_until_[2] = now + update;
            if (running_) reload(now);  // RM0091 25.3.3: writing WINR reloads the counter
        }
        return;
    case SR: sink_.guest_error(now, offset, "IWDG_SR is read-only"); return;
    }
    sink_.guest_error(now, offset, "IWDG write of reserved offset");
}

}  // namespace hil
