// SPDX-License-Identifier: MIT
// STM32F0 general-purpose timer: prescaler and auto-reload with preload, the
// update event (overflow or UG), CCR preload, output compare / PWM modes 1 and
// 2 with polarity and enable, update interrupt. Edge-aligned up-counting only;
// other counting modes are reported as unmodelled. RM0091 section 18.
#include "hil/stm32f0_tim.hpp"

namespace hil {
using namespace tim;

namespace {
constexpr uint32_t kCounterMask = 0xFFFFu;  // TIM3 is 16-bit
}

Stm32f0Tim::Stm32f0Tim(const char *name, EventSink &sink, Scheduler &sched, IrqFn irq,
                       std::function<uint64_t()> kernel_hz)
    : TimedBlock(name, sink, sched, std::move(irq), std::move(kernel_hz)) {
    reset(0);
}

void Stm32f0Tim::reset(Time now) {
    cr1_ = cr2_ = smcr_ = dier_ = sr_ = ccer_ = 0;
    ccmr_[0] = ccmr_[1] = 0;
    psc_ = psc_active_ = 0;
    arr_ = arr_active_ = kCounterMask;  // RM0091 18.4.12: ARR resets to 0xFFFF
    ccr_.fill(0);
    ccr_active_.fill(0);
    compare_written_ = false;
    epoch_ = now;
    hz_ = kernel_hz_();
    base_cycle_ = 0;
    base_cnt_ = stopped_cnt_ = 0;
    sched_.cancel(event_);
    publish(now);
    drive_irq(false);
}

uint64_t Stm32f0Tim::cycles_at(Time t) const {
    return static_cast<uint64_t>((static_cast<unsigned __int128>(t - epoch_) * hz_) / kNsPerS);
}

Time Stm32f0Tim::time_of(uint64_t cycle) const {
    const unsigned __int128 ns = static_cast<unsigned __int128>(cycle) * kNsPerS;
    return epoch_ + static_cast<Time>((ns + hz_ - 1) / hz_);
}

uint64_t Stm32f0Tim::update_cycle() const {
    // Above ARR the counter runs on to 0xFFFF and wraps before it can match ARR.
    const uint64_t to_go = base_cnt_ <= arr_active_ ? arr_active_ - base_cnt_ + 1
                                                    : (kCounterMask + 1 - base_cnt_) + arr_active_ + 1;
    return base_cycle_ + to_go * (psc_active_ + 1);
}

uint32_t Stm32f0Tim::counter(Time now) const {
    if (!CEN.on(cr1_)) return stopped_cnt_;
    return base_cnt_ + static_cast<uint32_t>((cycles_at(now) - base_cycle_) / (psc_active_ + 1));
}

bool Stm32f0Tim::preload(unsigned ch) const { return ccmr_field(ch, OCPE) != 0; }

uint32_t Stm32f0Tim::ccmr_field(unsigned ch, Field f) const {
    return f.get(ccmr_[ch / 2] >> (8 * (ch % 2)));
}

void Stm32f0Tim::rebase(Time now, uint32_t cnt) {
    epoch_ = now;
    hz_ = kernel_hz_();
    base_cycle_ = 0;
    base_cnt_ = cnt;
}

void Stm32f0Tim::update_event(Time t, uint64_t cycle, bool from_software) {
    // RM0091 18.3.2: the update event loads PSC, ARR (if ARPE) and the CCR preloads.
    psc_active_ = psc_;
    arr_active_ = arr_;
    for (unsigned ch = 0; ch < 4; ++ch)
        if (preload(ch)) ccr_active_[ch] = ccr_[ch];
    base_cycle_ = cycle;
    base_cnt_ = 0;
    if (!from_software || !URS.on(cr1_)) sr_ |= UIF.bit();
    if (compare_written_) {
        compare_written_ = false;
        if (on_compare_load) on_compare_load(t);
    }
    if (OPM.on(cr1_) && !from_software) {
        cr1_ &= ~CEN.bit();
        stopped_cnt_ = 0;
    }
    publish(t);
}

void Stm32f0Tim::advance(Time now) {
    while (CEN.on(cr1_) && hz_) {
        const uint64_t c = update_cycle();
        const Time t = time_of(c);
        if (t > now) return;
        if (UDIS.on(cr1_)) {  // overflow without update event: counter wraps, shadows stay
            base_cycle_ = c;
            base_cnt_ = 0;
            continue;
        }
        update_event(t, c, false);
    }
}

void Stm32f0Tim::publish(Time t) {
    for (unsigned ch = 0; ch < 4; ++ch) {
        PwmWave w;
        const bool enabled = (ccer_ >> (4 * ch)) & CCE.bit();
        if (CEN.on(cr1_) && enabled && hz_) {
            const double tick = static_cast<double>(psc_active_ + 1) / static_cast<double>(hz_);
            const uint32_t period_ticks = arr_active_ + 1;
            const uint32_t ccr = ccr_active_[ch] > period_ticks ? period_ticks : ccr_active_[ch];
            uint32_t active = 0;  // ticks per period the reference signal OCxREF is active
            switch (ccmr_field(ch, OCM)) {
            case kPwm1: active = ccr; break;
            case kPwm2: active = period_ticks - ccr; break;
            case kForceActive: active = period_ticks; break;
            default: active = 0; break;
            }
            const bool inverted = (ccer_ >> (4 * ch)) & CCP.bit();
            w.period_s = tick * period_ticks;
            w.high_s = tick * (inverted ? period_ticks - active : active);
        }
        if (w != wave_[ch]) {
            wave_[ch] = w;
            if (on_wave) on_wave(t, ch, w);
        }
    }
}

void Stm32f0Tim::clock_changed(Time now) {
    advance(now);
    const uint32_t cnt = counter(now);
    rebase(now, cnt);
    if (!CEN.on(cr1_)) stopped_cnt_ = cnt;
    publish(now);
    schedule();
}

void Stm32f0Tim::on_event(Time t) {
    advance(t);
    update_irq();
    schedule();
}

void Stm32f0Tim::update_irq() {
    const bool level = (sr_ & dier_ & 0x1Fu) != 0;
    drive_irq(level);
}

void Stm32f0Tim::schedule() {
    // Wake only when an update event is observable: an interrupt, a pending preload, one-pulse stop.
    const bool needed = CEN.on(cr1_) && (UIE.on(dier_) || compare_written_ || OPM.on(cr1_) || psc_ != psc_active_ || arr_ != arr_active_);
    if (needed && hz_) sched_.at(event_, time_of(update_cycle()));
    else sched_.cancel(event_);
}

uint32_t Stm32f0Tim::read(uint32_t offset, unsigned, Time now) {
    advance(now);
    uint32_t v = 0;
    switch (offset) {
    case CR1: v = cr1_; break;
    case CR2: v = cr2_; break;
    case SMCR: v = smcr_; break;
    case DIER: v = dier_; break;
    case SR: v = sr_; break;
    case EGR: v = 0; break;
    case CCMR1: v = ccmr_[0]; break;
    case CCMR2: v = ccmr_[1]; break;
    case CCER: v = ccer_; break;
    case CNT: v = counter(now) & kCounterMask; break;
    case PSC: v = psc_; break;
    case ARR: v = arr_; break;
    case CCR1: case CCR2: case CCR3: case CCR4: v = ccr_[(offset - CCR1) / 4]; break;
    case RCR: case BDTR: case DCR: case DMAR: v = 0; break;
    default: sink_.guest_error(now, offset, std::string(name_) + " read of reserved offset"); break;
    }
    update_irq();
    schedule();
    return v;
}

void Stm32f0Tim::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    advance(now);
    switch (offset) {
    case CR1: {
        const bool was_on = CEN.on(cr1_);
        const uint32_t cnt = counter(now);
        cr1_ = v & 0x3FFu;
        if (DIR.on(cr1_) || CMS.get(cr1_))
            sink_.guest_error(now, offset, std::string(name_) + "_CR1: down/centre-aligned counting not modelled");
        if (!was_on && CEN.on(cr1_)) rebase(now, stopped_cnt_);
        if (was_on && !CEN.on(cr1_)) stopped_cnt_ = cnt;
        publish(now);
        break;
    }
    case CR2: cr2_ = v & 0xF8u; break;
    case SMCR:
        smcr_ = v & 0xFFF7u;
        if (smcr_) sink_.guest_error(now, offset, std::string(name_) + "_SMCR: slave modes not modelled");
        break;
    case DIER:
        dier_ = v & 0x5F5Fu;
        if (dier_ & ~(UIE.mask() | 0x1Eu)) sink_.guest_error(now, offset, std::string(name_) + "_DIER: DMA requests not modelled");
        if (dier_ & 0x1Eu) sink_.guest_error(now, offset, std::string(name_) + "_DIER: compare interrupts not modelled");
        break;
    case SR: sr_ &= v; break;  // rc_w0: writing 0 clears, 1 leaves
    case EGR:
        if (UG.on(v)) {
            const uint64_t c = CEN.on(cr1_) ? cycles_at(now) : 0;
            if (!CEN.on(cr1_)) { rebase(now, 0); stopped_cnt_ = 0; }
            update_event(now, c, true);
        }
        if (v & ~UG.mask()) sink_.guest_error(now, offset, std::string(name_) + "_EGR: capture/compare generation not modelled");
        break;
    case CCMR1: case CCMR2: {
        const unsigned i = offset == CCMR1 ? 0 : 1;
        ccmr_[i] = v & 0xFFFFu;
        if (CCS.get(ccmr_[i]) || CCS.get(ccmr_[i] >> 8))
            sink_.guest_error(now, offset, std::string(name_) + "_CCMR: input capture not modelled");
        publish(now);
        break;
    }
    case CCER: ccer_ = v & 0xBBBBu; publish(now); break;
    case CNT: {
        const uint32_t cnt = v & kCounterMask;
        if (CEN.on(cr1_)) rebase(now, cnt);
        else stopped_cnt_ = cnt;
        break;
    }
    case PSC: psc_ = v & 0xFFFFu; break;  // takes effect at the next update event
    case ARR:
        arr_ = v & kCounterMask;
        if (!ARPE.on(cr1_)) arr_active_ = arr_;
        publish(now);
        break;
    case CCR1: case CCR2: case CCR3: case CCR4: {
        const unsigned ch = (offset - CCR1) / 4;
        ccr_[ch] = v & kCounterMask;
        if (on_compare_write) on_compare_write(now, ch);
        if (preload(ch)) {
            compare_written_ = true;
        } else {
            ccr_active_[ch] = ccr_[ch];
            if (on_compare_load) on_compare_load(now);
            publish(now);
        }
        break;
    }
    case RCR: case BDTR: case DCR: case DMAR:
        if (v) sink_.guest_error(now, offset, std::string(name_) + ": register has no effect on this timer or is not modelled");
        break;
    default: sink_.guest_error(now, offset, std::string(name_) + " write of reserved offset"); break;
    }
    update_irq();
    schedule();
}

}  // namespace hil
