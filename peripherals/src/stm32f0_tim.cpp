// SPDX-License-Identifier: MIT
// STM32F0 timers TIM1/2/3/14/15/16/17: prescaler and auto-reload with preload; up,
// down and centre-aligned counting; repetition counter; one-pulse mode; the update
// event (overflow, underflow or UG); CCR preload; compare matches (CCxIF, their
// interrupts and DMA requests, CMS flag selection); output compare modes frozen,
// active/inactive on match, toggle, forced and PWM 1/2 with polarity and enable;
// complementary outputs with dead time; MOE/AOE; the break input and LOCK; EGR event
// generation. Input capture, slave modes, TRGO and ITR chaining: stm32f0_tim_input.cpp.
// The counter is computed from virtual time, never ticked: the model wakes only for
// events software can observe. DMA bursts through DMAR. COM preload (CCPC) and OCREF clear
// are reported as unmodelled. RM0091 sections 17 (TIM1), 18 (TIM2/3), 19 (TIM14),
// 20 (TIM15/16/17).
#include "hil/stm32f0_tim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

namespace hil {
using namespace tim;

namespace {
constexpr Field kPrescaler{0, 16};                          // TIMx_PSC (18.4.11): 16 bits on every instance
constexpr uint32_t kCcmrChannel = bits(CCS, OCFE, OCPE, OCM, OCCE);  // one channel's byte of TIMx_CCMRx
// DTG[7:5] picks the dead-time step (17.4.18); the low 6 or 5 bits count steps.
constexpr Field kDtgRange{5, 3}, kDtgSteps6{0, 6}, kDtgSteps5{0, 5};
// Each interrupt enable in TIMx_DIER sits at its flag's bit in TIMx_SR (17.4.4, 17.4.5).
constexpr uint32_t kUpdateLineFlags = bits(UIF, COMIF, TIF, BIF);
constexpr uint32_t kCcFlags = cc_bits(CC1IF, 4);

const char *reg_name(uint32_t offset) {
    static const char *const names[] = {"CR1", "CR2",  "SMCR", "DIER", "SR",   "EGR",  "CCMR1",
                                        "CCMR2", "CCER", "CNT",  "PSC",  "ARR",  "RCR",  "CCR1",
                                        "CCR2", "CCR3", "CCR4", "BDTR", "DCR",  "DMAR", "OR"};
    return offset % 4 == 0 && offset / 4 < std::size(names) ? names[offset / 4] : "?";
}

const char *const kOcModeName[] = {"frozen",         "active on match", "inactive on match", "toggle",
                                   "force inactive", "force active",    "PWM mode 1",        "PWM mode 2"};

std::string hex(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%08X", v);
    return b;
}
}  // namespace

Stm32f0Tim::Stm32f0Tim(const char *name, EventSink &sink, Scheduler &sched, IrqFn irq,
                       std::function<uint64_t()> kernel_hz, const Shape &shape)
    : TimedBlock(name, sink, sched, std::move(irq), std::move(kernel_hz)), shape_(shape) {
    reset(0);
}

void Stm32f0Tim::split_cc_irq(IrqFn cc_irq) {
    cc_irq_ = std::move(cc_irq);
    cc_irq_level_ = false;
    update_irq();
}

void Stm32f0Tim::reset(Time now) {
    cr1_ = cr2_ = smcr_ = dier_ = sr_ = ccer_ = 0;
    ccmr_[0] = ccmr_[1] = 0;
    psc_ = psc_active_ = 0;
    arr_ = arr_active_ = shape_.counter_max;  // RM0091 18.4.12: ARR resets to all ones (TIM2: 32 bits)
    rcr_ = repetition_ = bdtr_ = dcr_ = or_ = 0;
    ccr_.fill(0);
    ccr_active_.fill(0);
    ref_.fill(false);
    compare_written_ = false;
    dma_pending_ = 0;
    ti_due_.fill(kNever);
    etr_due_ = kNever;
    etr_ = etr_raw_;
    ic_events_.fill(0);
    etr_events_ = ext_prescale_ = 0;
    periodic_hz_ = periodic_next_ = periodic_step_ = 0;
    trgo_ = lock_written_ = false;
    burst_index_ = 0;
    burst_line_ = -1;
    trgi_ = false;
    for (unsigned i = 0; i < 4; ++i) ti_f_[i] = ti_raw_[i];  // the pins keep their levels; no edge from the reset
    epoch_ = now;
    epoch_cycle_ = 0;
    hz_ = kernel_hz_();
    base_cycle_ = 0;
    base_cnt_ = stopped_cnt_ = 0;
    down_ = false;
    done_ticks_ = 0;
    sched_.cancel(event_);
    publish(now);
    update_irq();
}

// ---- time and the counter ----

uint64_t Stm32f0Tim::cycles_at(Time t) const {
    return epoch_cycle_ + static_cast<uint64_t>((static_cast<unsigned __int128>(t - epoch_) * hz_) / kNsPerS);
}

Time Stm32f0Tim::time_of(uint64_t cycle) const {
    if (cycle <= epoch_cycle_) return epoch_;
    const unsigned __int128 ns = static_cast<unsigned __int128>(cycle - epoch_cycle_) * kNsPerS;
    return epoch_ + static_cast<Time>((ns + hz_ - 1) / hz_);
}

uint64_t Stm32f0Tim::ticks_at(Time t) const {
    const uint64_t c = cycles_at(t);
    return c > base_cycle_ ? (c - base_cycle_) / (uint64_t{psc_active_} + 1) : 0;
}

Time Stm32f0Tim::time_at_tick(uint64_t tick) const {
    return time_of(base_cycle_ + tick * (uint64_t{psc_active_} + 1));
}

// Ticks from the segment's start to its overflow or underflow; 0 while the counter is
// blocked (RM0091 18.4.12: ARR = 0 blocks it).
uint64_t Stm32f0Tim::segment_ticks() const {
    const uint64_t arr = arr_active_, cnt = base_cnt_, span = uint64_t{shape_.counter_max} + 1;
    if (arr == 0) return 0;
    if (!center()) {
        if (down_) return cnt + 1;  // 18.3.2: ..., 1, 0, then the underflow reloads ARR
        return cnt <= arr ? arr - cnt + 1 : span - cnt + arr + 1;  // above ARR it runs on and wraps first
    }
    if (down_) return cnt;  // reaches 0: underflow (a segment never starts at 0 counting down)
    return cnt < arr ? arr - cnt : span - cnt + arr;  // reaches ARR: overflow
}

uint32_t Stm32f0Tim::value_at(uint64_t tick) const {
    const uint64_t span = uint64_t{shape_.counter_max} + 1;
    return static_cast<uint32_t>(down_ ? base_cnt_ - tick : (base_cnt_ + tick) % span);
}

// The tick of this segment (1 .. segment-1) at which the counter becomes CCRx; 0 if none.
// The value reached at the overflow or underflow itself belongs to the next segment.
uint64_t Stm32f0Tim::match_tick(unsigned ch, uint64_t segment) const {
    const uint64_t span = uint64_t{shape_.counter_max} + 1, ccr = ccr_active_[ch], cnt = base_cnt_;
    uint64_t k = 0;
    if (down_) {
        if (ccr > cnt) return 0;
        k = cnt - ccr;
    } else {
        k = (ccr + span - cnt) % span;
    }
    return k >= 1 && k < segment ? k : 0;
}

uint32_t Stm32f0Tim::counter(Time now) const {
    if (!CEN.on(cr1_)) return stopped_cnt_;
    if (segment_ticks() == 0) return base_cnt_;
    return value_at(ticks_at(now));
}

void Stm32f0Tim::rebase(Time now, uint32_t cnt, bool down, uint64_t prescaler_count) {
    epoch_ = now;
    epoch_cycle_ = prescaler_count;
    hz_ = count_hz();
    restart_segment(0, cnt, down);
}

// PSC_CNT (RM0091 17.3.1, 18.3.1: the prescaler is a counter of CK_PSC periods): the kernel
// clock periods counted toward the next CNT tick; 0 while the counter is stopped or blocked.
uint64_t Stm32f0Tim::prescaler_count(Time now) const {
    if (!CEN.on(cr1_) || segment_ticks() == 0) return 0;  // hz_ = 0 (gate closed): the count held
    const uint64_t c = cycles_at(now);
    return c > base_cycle_ ? (c - base_cycle_) % (uint64_t{psc_active_} + 1) : 0;
}

void Stm32f0Tim::restart_segment(uint64_t cycle, uint32_t cnt, bool down) {
    base_cycle_ = cycle;
    base_cnt_ = cnt;
    done_ticks_ = 0;
    // 18.3.2 centre-aligned: the counter turns round at 0 and at ARR.
    if (center() && down && cnt == 0) down = false;
    else if (center() && !down && cnt == arr_active_ && cnt != 0) down = true;
    down_ = down;
}

// A new segment from the current tick with the counter at `cnt`, keeping the prescaler's
// phase: for a change of direction, counting mode or (unpreloaded) ARR while the counter runs.
void Stm32f0Tim::restart_here(Time now, uint32_t cnt, bool down) {
    restart_segment(base_cycle_ + ticks_at(now) * (uint64_t{psc_active_} + 1), cnt, down);
}

// ---- events ----

// Settles the model at `now`: the masters first (their TRGO drives this timer), then the
// inputs due (filtered edges, the remapped clock's captures) in time order with the counter.
void Stm32f0Tim::advance(Time now) {
    if (advancing_) return;  // a master's TRGO reached us while it settles: we are already behind it
    advancing_ = true;
    sync_masters(now);
    inputs_due(now);
    advance_counter(now);
    advancing_ = false;
}

void Stm32f0Tim::advance_counter(Time now) {
    while (CEN.on(cr1_) && hz_) {
        const uint64_t segment = segment_ticks();
        if (segment == 0) return;
        const uint64_t elapsed = ticks_at(now);
        const uint64_t upto = std::min(elapsed, segment - 1);
        if (upto > done_ticks_) {
            matches(done_ticks_, upto);
            done_ticks_ = upto;
        }
        if (elapsed < segment) return;
        boundary(segment);
    }
}

// Compare matches at ticks after `after` up to `upto` of the current segment, earliest first.
void Stm32f0Tim::matches(uint64_t after, uint64_t upto) {
    const uint64_t segment = segment_ticks();
    const auto tick_of = [&](unsigned ch) { return output_channel(ch) ? match_tick(ch, segment) : 0; };
    for (uint64_t from = after;;) {
        uint64_t next = 0;
        for (unsigned ch = 0; ch < shape_.channels; ++ch) {
            const uint64_t k = tick_of(ch);
            if (k > from && k <= upto && (next == 0 || k < next)) next = k;
        }
        if (next == 0) return;
        for (unsigned ch = 0; ch < shape_.channels; ++ch)
            if (tick_of(ch) == next) compare_match(ch, time_at_tick(next));
        from = next;
    }
}

void Stm32f0Tim::compare_match(unsigned ch, Time t) {
    // 18.4.1 CMS: centre-aligned modes 1 and 2 set output-compare flags only counting down
    // (mode 1) or only counting up (mode 2); mode 3 and edge-aligned counting, always.
    const uint32_t cms = CMS.get(cr1_);
    if (cms == kEdgeAligned || cms == kCenter3 || (cms == kCenter1) == down_) {
        sr_ |= nth(CC1IF, ch, 1).bit();
        if (nth(CC1DE, ch, 1).on(dier_) && !CCDS.on(cr2_)) dma_pending_ |= 1u << (kDmaCc1 + ch);
    }
    cc_event(ch, t);
    const bool before = ref_[ch];
    switch (ccmr_field(ch, OCM)) {  // 18.3.8: what a match does to OCxREF
    case kActiveOnMatch: ref_[ch] = true; break;
    case kInactiveOnMatch: ref_[ch] = false; break;
    case kToggle: ref_[ch] = !ref_[ch]; break;
    default: break;
    }
    if (ref_[ch] != before) publish(t);
    else refresh_trgo(t);  // PWM modes: OCxREF changes at the match without a wave change
}

// The counter overflows or underflows at the segment's last tick.
void Stm32f0Tim::boundary(uint64_t segment) {
    const uint64_t cycle = base_cycle_ + segment * (uint64_t{psc_active_} + 1);
    const Time t = time_of(cycle);
    const bool overflow = !down_;
    const uint32_t top = arr_active_;
    const bool update = overflow_update(t);
    // 18.3.2: counting up the counter restarts from 0, counting down from ARR;
    // centre-aligned it turns round at ARR and at 0.
    const uint32_t cnt = center() ? (overflow ? top : 0) : (down_ ? arr_active_ : 0);
    restart_segment(cycle, cnt, center() ? overflow : down_);
    for (unsigned ch = 0; ch < shape_.channels; ++ch)
        if (output_channel(ch) && ccr_active_[ch] == cnt) compare_match(ch, t);
    if (update && OPM.on(cr1_)) {  // 18.3.10 one-pulse mode: the counter stops at the update event
        cr1_ &= ~CEN.bit();
        stopped_cnt_ = cnt;
    }
    publish(t);
}

// An overflow or underflow at t: 17.3.3, the repetition counter counts them down and the
// update event comes when it has run out; UDIS suppresses the update event (18.4.1).
bool Stm32f0Tim::overflow_update(Time t) {
    bool update = false;
    if (!UDIS.on(cr1_)) {
        if (repetition_ == 0) update = true;
        else --repetition_;
    }
    if (update) {
        load_shadows(t);
        update_requests(false, t);
    }
    return update;
}

void Stm32f0Tim::load_shadows(Time t) {
    // 18.3.2: the update event loads PSC, ARR (if ARPE) and the CCR preloads; 17.3.3: and RCR.
    psc_active_ = psc_;
    arr_active_ = arr_;
    for (unsigned ch = 0; ch < shape_.channels; ++ch)
        if (preload(ch)) ccr_active_[ch] = ccr_[ch];
    repetition_ = rcr_;
    if (has_bdtr() && AOE.on(bdtr_) && !break_active()) bdtr_ |= MOE.bit();  // 17.4.18 AOE: MOE set at the next update event
    if (compare_written_) {
        compare_written_ = false;
        if (on_compare_load) on_compare_load(t);
    }
}

void Stm32f0Tim::update_requests(bool from_software, Time t) {
    // 18.4.1 URS: with URS set only an overflow or underflow sets UIF and requests DMA.
    if (!from_software || !URS.on(cr1_)) {
        sr_ |= UIF.bit();
        if (UDE.on(dier_)) dma_pending_ |= 1u << kDmaUpdate;
    }
    if (CCDS.on(cr2_))  // 18.4.2 CCDS: the CCx DMA requests go out at the update event instead
        for (unsigned ch = 0; ch < shape_.channels; ++ch)
            if (nth(CC1DE, ch, 1).on(dier_)) dma_pending_ |= 1u << (kDmaCc1 + ch);
    if (MMS.mask() & shape_.cr2 && MMS.get(cr2_) == kMmsUpdate) trgo_pulse(t);  // 18.4.2 MMS = 010
}

void Stm32f0Tim::software_update(Time now) {
    // 18.4.6 UG: reinitialises the counter (0 counting up or centre-aligned, ARR counting
    // down) and the prescaler; with UDIS set the shadow registers keep their values.
    if (!UDIS.on(cr1_)) {
        load_shadows(now);
        update_requests(true, now);
    }
    const bool down = !center() && DIR.on(cr1_);
    const uint32_t cnt = down ? arr_active_ : 0;
    ext_prescale_ = 0;
    rebase(now, cnt, down);
    if (MMS.mask() & shape_.cr2 && MMS.get(cr2_) == kMmsReset) trgo_pulse(now);  // 18.4.2 MMS = 000: UG is TRGO
    if (!CEN.on(cr1_)) stopped_cnt_ = cnt;
    publish(now);
}

void Stm32f0Tim::generate_events(uint32_t egr, Time now) {
    if (UG.on(egr)) software_update(now);
    for (unsigned ch = 0; ch < shape_.channels; ++ch) {
        if (!nth(CC1G, ch, 1).on(egr)) continue;
        // 18.4.6 CCxG: on an input channel CCRx captures the counter (CCxOF if CCxIF was
        // still set); on an output channel CCxIF is set. Either way its interrupt or DMA request.
        if (input_mode(ch)) {
            capture(ch, now);
            continue;
        }
        sr_ |= nth(CC1IF, ch, 1).bit();
        if (nth(CC1DE, ch, 1).on(dier_)) dma_pending_ |= 1u << (kDmaCc1 + ch);
    }
    if (COMG.on(egr)) sr_ |= COMIF.bit();  // 17.4.6: the COM event (its CCPC preload transfer is not modelled)
    if (TG.on(egr)) sr_ |= TIF.bit();      // 17.4.6: the trigger event (its slave-mode action is not modelled)
    if (BG.on(egr)) {                      // 17.4.6 BG: a break: MOE cleared, BIF set (17.3.12)
        sr_ |= BIF.bit();
        bdtr_ &= ~MOE.bit();
        publish(now);
    }
}

// ---- outputs ----

bool Stm32f0Tim::output_channel(unsigned ch) const { return ch < shape_.channels && ccmr_field(ch, CCS) == 0; }

bool Stm32f0Tim::preload(unsigned ch) const { return ccmr_field(ch, OCPE) != 0; }

uint32_t Stm32f0Tim::ccmr_field(unsigned ch, Field f) const { return f.get(ccmr_[ch / 2] >> (8 * (ch % 2))); }

uint32_t Stm32f0Tim::ccmr_writable(unsigned index) const {
    uint32_t m = 0;
    if (shape_.channels > 2 * index) m |= kCcmrChannel;
    if (shape_.channels > 2 * index + 1) m |= kCcmrChannel << 8;
    return m;
}

// OCxREF now, as the current mode makes it (kept when software switches to a mode that holds it).
bool Stm32f0Tim::reference_level(unsigned ch, Time now) const {
    const uint32_t mode = ccmr_field(ch, OCM);
    switch (mode) {
    case kForceActive: return true;
    case kForceInactive: return false;
    case kPwm1: case kPwm2: {
        // 18.3.9: PWM mode 1 is active while CNT < CCR counting up, while CNT <= CCR counting down.
        const uint32_t cnt = counter(now), ccr = ccr_active_[ch];
        const bool pwm1_active = down_ ? cnt <= ccr : cnt < ccr;
        return (mode == kPwm1) == pwm1_active;
    }
    default: return ref_[ch];
    }
}

double Stm32f0Tim::dead_time_s() const {
    // 17.4.18 DTG, in steps of tDTS = 2^CKD kernel clock periods (17.4.1 CKD).
    const double t_dts = static_cast<double>(1u << CKD.get(cr1_)) / static_cast<double>(hz_);
    const uint32_t dtg = DTG.get(bdtr_);
    switch (kDtgRange.get(dtg)) {
    case 0: case 1: case 2: case 3: return dtg * t_dts;
    case 4: case 5: return (64 + kDtgSteps6.get(dtg)) * 2 * t_dts;
    case 6: return (32 + kDtgSteps5.get(dtg)) * 8 * t_dts;
    default: return (32 + kDtgSteps5.get(dtg)) * 16 * t_dts;
    }
}

Stm32f0Tim::Outputs Stm32f0Tim::outputs(unsigned ch) const {
    Outputs o;
    if (!CEN.on(cr1_) || !hz_ || !output_channel(ch)) return o;
    if (has_bdtr() && !MOE.on(bdtr_)) return o;  // 17.4.18 MOE = 0: outputs off or idle, no signal
    const bool main_on = nth(CCE, ch, 4).on(ccer_);
    const bool comp_on = ch < shape_.complementary && nth(CCNE, ch, 4).on(ccer_);
    const uint64_t arr = arr_active_, ccr = ccr_active_[ch];
    if ((!main_on && !comp_on) || arr == 0) return o;
    // OCxREF over one counter period: edge-aligned ARR+1 ticks, centre-aligned 2*ARR (18.3.9),
    // high for `active` ticks from tick `start` of the period (modulo the period).
    uint64_t period = center() ? 2 * arr : arr + 1;
    uint64_t active = 0, start = 0;
    const uint32_t mode = ccmr_field(ch, OCM);
    switch (mode) {
    case kPwm1: case kPwm2: {
        // PWM mode 1 is active while CNT < CCR counting up, CNT <= CCR counting down (18.3.9, 18.3.10).
        uint64_t pwm1 = 0, pwm1_start = 0;
        if (center()) {  // high while CNT < CCR on the way up and on the way down: one pulse round CNT = 0
            pwm1 = ccr >= arr ? period : 2 * ccr;
            pwm1_start = period - pwm1 / 2;
        } else if (down_) {  // from ARR down: inactive until CNT reaches CCR
            pwm1 = std::min(ccr + 1, period);
            pwm1_start = period - pwm1;
        } else {
            pwm1 = std::min(ccr, period);
        }
        active = mode == kPwm1 ? pwm1 : period - pwm1;
        start = mode == kPwm1 ? pwm1_start : pwm1_start + pwm1;
        break;
    }
    case kToggle:
        if (center()) return o;  // reported as unmodelled when selected
        if (ccr <= arr) {        // 18.3.8: one toggle per counter period, at the match
            period *= 2;
            active = period / 2;
            start = ccr;
        } else {
            active = ref_[ch] ? period : 0;  // CCR beyond ARR: never matches, the level holds
        }
        break;
    case kForceActive: active = period; break;
    case kForceInactive: active = 0; break;
    default: active = ref_[ch] ? period : 0; break;  // frozen, active/inactive on match: the level held
    }
    const double tick = static_cast<double>(uint64_t{psc_active_} + 1) / static_cast<double>(hz_);
    const double period_s = tick * static_cast<double>(period);
    const bool main_inverted = nth(CCP, ch, 4).on(ccer_), comp_inverted = nth(CCNP, ch, 4).on(ccer_);
    // A pin high from tick `from` for `len` ticks, or its complement (the polarity bit inverts it).
    const auto wave = [&](double from, double len, bool inverted) {
        if (inverted) {
            from += len;
            len = static_cast<double>(period) - len;
        }
        return PwmWave{period_s, tick * len, len <= 0 || len >= static_cast<double>(period) ? 0.0 : std::fmod(from, static_cast<double>(period))};
    };
    const double a = static_cast<double>(start), on = static_cast<double>(active), off = static_cast<double>(period - active);
    if (!(main_on && comp_on)) {
        // 17.4.9 (CCxE/CCxNE output control): one output alone is OCxREF with its polarity, no dead time.
        (main_on ? o.main : o.complementary) = wave(a, on, main_on ? main_inverted : comp_inverted);
        return o;
    }
    // Both: CHx is OCxREF, CHxN its complement, each rising edge delayed by the dead time;
    // a pulse shorter than the dead time is not generated (17.3.11).
    const double dead = dead_time_s() / tick;
    const auto delayed = [&](double from, double len) {
        if (len <= 0 || len >= static_cast<double>(period)) return std::pair{from, len};
        return std::pair{from + dead, std::max(len - dead, 0.0)};
    };
    const auto [main_from, main_len] = delayed(a, on);
    const auto [comp_from, comp_len] = delayed(a + on, off);
    o.main = wave(main_from, main_len, main_inverted);
    o.complementary = wave(comp_from, comp_len, comp_inverted);
    return o;
}

// Where the counter is in its period at t, in ticks (RM0091 18.3.2: up from 0, down from
// ARR, centre-aligned up then down): what turns a wave's rising tick into a time.
double Stm32f0Tim::period_position(Time t) const {
    const double arr = arr_active_, cnt = counter(t);
    const double frac = static_cast<double>(prescaler_count(t)) / static_cast<double>(uint64_t{psc_active_} + 1);
    if (center()) return (down_ ? 2 * arr - cnt : cnt) + frac;
    return (down_ ? arr - cnt : cnt) + frac;
}

void Stm32f0Tim::publish(Time t) {
    for (unsigned ch = 0; ch < 4; ++ch) {
        Outputs o = outputs(ch);
        if (o.main.period_s > 0 || o.complementary.period_s > 0) {
            const double tick = static_cast<double>(uint64_t{psc_active_} + 1) / static_cast<double>(hz_);
            const double period_ticks = o.main.period_s > 0 ? o.main.period_s / tick : o.complementary.period_s / tick;
            const double now_at = period_position(t);
            for (PwmWave *w : {&o.main, &o.complementary})
                if (w->high_s > 0 && w->high_s < w->period_s) w->rise_s = tick * std::fmod(w->rise_s - now_at + 2 * period_ticks, period_ticks);
        }
        if (o.main != wave_[ch]) {
            wave_[ch] = o.main;
            if (on_wave) on_wave(t, ch, o.main);
        }
        if (o.complementary != wave_n_[ch]) {
            wave_n_[ch] = o.complementary;
            if (on_complementary_wave) on_complementary_wave(t, ch, o.complementary);
        }
    }
    refresh_trgo(t);
}

// RM0091 17.3.1, 18.3.1 (time-base unit, prescaler): the prescaler counts CK_PSC periods up
// to PSC and then ticks CNT. A TIMCLK change does not reset that counter, so the periods
// counted in the current step at the old rate stay counted and only the rest of the step
// (PSC + 1 minus those) runs at the new rate.
void Stm32f0Tim::clock_changed(Time now) {
    advance(now);
    const uint32_t cnt = counter(now);
    rebase(now, cnt, down_, prescaler_count(now));
    if (!CEN.on(cr1_)) stopped_cnt_ = cnt;
    restart_periodic(now);  // the filter's sampling clock, and a remapped MCO, may have moved
    publish(now);
    update_irq();
    schedule();
}

// ---- interrupts, DMA requests, wake-ups ----

bool Stm32f0Tim::dma_request(unsigned line) const {
    if (line > kDmaCc4) return false;
    const Field enable = line == kDmaUpdate ? UDE : nth(CC1DE, line - kDmaCc1, 1);
    return ((dma_pending_ >> line) & 1u) && enable.on(dier_);
}

void Stm32f0Tim::dma_acknowledge(unsigned line) {
    if (line > kDmaCc4) return;
    dma_pending_ &= ~(1u << line);
    if (DBL.get(dcr_) > 0 && burst_index_ == 0) burst_line_ = static_cast<int>(line);  // a burst may start
    schedule();
}

void Stm32f0Tim::on_event(Time t) {
    advance(t);
    update_irq();
    schedule();
}

void Stm32f0Tim::update_irq() {
    const uint32_t raised = sr_ & dier_;
    if (!cc_irq_) {
        drive_irq((raised & (kUpdateLineFlags | kCcFlags)) != 0);
        return;
    }
    drive_irq((raised & kUpdateLineFlags) != 0);
    const bool cc = (raised & kCcFlags) != 0;
    if (cc != cc_irq_level_) {
        cc_irq_level_ = cc;
        cc_irq_(cc);
    }
}

// Would software see the next compare match of `ch`: an interrupt, a DMA request or a pin change?
// Or a listener: the CC event hook, or TRGO (compare pulse on channel 1, OCxREF of ch).
bool Stm32f0Tim::match_observable(unsigned ch) const {
    if (!output_channel(ch)) return false;
    const bool irq = nth(CC1IE, ch, 1).on(dier_) && !nth(CC1IF, ch, 1).on(sr_);
    const bool dma = nth(CC1DE, ch, 1).on(dier_) && !CCDS.on(cr2_) && !((dma_pending_ >> (kDmaCc1 + ch)) & 1u);
    const uint32_t mode = ccmr_field(ch, OCM);
    const bool pin = (mode == kActiveOnMatch && !ref_[ch]) || (mode == kInactiveOnMatch && ref_[ch]);
    if (irq || dma || pin || cc_listened(ch)) return true;
    const uint32_t mms = MMS.mask() & shape_.cr2 ? MMS.get(cr2_) : kMmsOc1Ref;  // TIM14/16/17: OC1REF (see trgo_pulse)
    return (mms == kMmsOc1Ref + ch || (ch == 0 && mms == kMmsComparePulse)) && trgo_observable();
}

// Would software see the next overflow or underflow: an interrupt, a DMA request, a shadow
// load, a one-pulse stop or MOE set by AOE?
bool Stm32f0Tim::update_observable() const {
    const bool irq = UIE.on(dier_) && !UIF.on(sr_);
    const bool dma = (UDE.on(dier_) && !((dma_pending_ >> kDmaUpdate) & 1u)) ||
                     (CCDS.on(cr2_) && (dier_ & cc_bits(CC1DE, shape_.channels)) != 0);
    const bool outputs_on = has_bdtr() && AOE.on(bdtr_) && !MOE.on(bdtr_);
    if (irq || dma || outputs_on || compare_written_ || OPM.on(cr1_) || psc_ != psc_active_ || arr_ != arr_active_)
        return true;
    // TRGO: an update pulse, or OCxREF's rise at the update in PWM mode, that something listens to.
    const uint32_t mms = MMS.mask() & shape_.cr2 ? MMS.get(cr2_) : kMmsOc1Ref;
    return (mms == kMmsUpdate || mms >= kMmsOc1Ref) && trgo_observable();
}

void Stm32f0Tim::schedule() {
    Time next = kNever;
    const uint64_t segment = CEN.on(cr1_) && hz_ ? segment_ticks() : 0;
    if (segment != 0) {
        bool at_boundary = update_observable();
        for (unsigned ch = 0; ch < shape_.channels; ++ch) {
            if (!match_observable(ch)) continue;
            const uint64_t k = match_tick(ch, segment);
            if (k > done_ticks_) next = std::min(next, time_at_tick(k));
            else at_boundary = true;  // its next match lies in a later segment
        }
        if (at_boundary) next = std::min(next, time_at_tick(segment));
    }
    next = std::min(next, next_input_time(true));
    if (next == kNever) sched_.cancel(event_);
    else sched_.at(event_, next);
}

// ---- the bus ----

void Stm32f0Tim::report(Time now, uint32_t offset, const std::string &what) {
    sink_.guest_error(now, offset, std::string(name_) + what);
}

void Stm32f0Tim::report_gap(Time now, uint32_t offset, const std::string &what) {
    sink_.unmodelled(now, offset, std::string(name_) + what);
}

// The bits of `value` the register has; bits it does not have are dropped and reported
// once per register.
uint32_t Stm32f0Tim::accept(uint32_t offset, uint32_t value, uint32_t writable, Time now) {
    const uint32_t stray = value & ~writable;
    const uint32_t slot = 1u << (offset / 4);
    if (stray && !(reserved_reported_ & slot)) {
        reserved_reported_ |= slot;
        report(now, offset, std::string("_") + reg_name(offset) + ": write of " + hex(stray) +
                                " to bits this timer does not have, ignored (reported once)");
    }
    return value & writable;
}

bool Stm32f0Tim::present(uint32_t offset) const {
    switch (offset) {
    case CR1: case DIER: case SR: case EGR: case CNT: case PSC: case ARR: return true;
    case CCMR1: case CCER: case CCR1: return shape_.channels > 0;  // the basic timers have none
    case CR2: return shape_.cr2 != 0;
    case SMCR: return shape_.smcr != 0;
    case CCMR2: case CCR3: return shape_.channels > 2;
    case CCR2: return shape_.channels > 1;
    case CCR4: return shape_.channels > 3;
    case RCR: return shape_.rcr != 0;
    case BDTR: return shape_.bdtr != 0;
    case DCR: case DMAR: return shape_.dcr != 0;
    case OR: return shape_.opt != 0;
    default: return false;
    }
}

void Stm32f0Tim::report_unmodelled_outputs(Time now, uint32_t offset) {
    for (unsigned ch = 0; ch < shape_.channels; ++ch)
        if (output_channel(ch) && center() && ccmr_field(ch, OCM) == kToggle)
            report_gap(now, offset, std::string("_") + reg_name(offset) + ": OC" + std::to_string(ch + 1) +
                                    "M=" + std::to_string(kToggle) + " (" + kOcModeName[kToggle] + ") with CMS=" + std::to_string(CMS.get(cr1_)) +
                                    " (centre-aligned) not modelled; the channel shows no wave");
}

// The counter and its flags move between events (schedule() asks only for what an interrupt,
// a DMA request or a pin sees): a read holds until the next tick that sets a flag or changes a
// register (the segment's end, a compare match) or the next input edge. Not followed: CNT while
// it counts, a slave mode or an external clock (a master's trigger), reads that clear a flag.
bool Stm32f0Tim::read_is_stable(uint32_t offset, Time now, Time &until) {
    if (!present(offset) || offset == DMAR) return false;
    if (offset >= CCR1 && offset <= CCR4 && input_mode((offset - CCR1) / 4)) return false;  // clears CCxIF
    advance(now);
    if (externally_clocked() || SMS.get(smcr_) != 0) return false;
    until = std::min(until, next_input_time(false));
    const uint64_t segment = CEN.on(cr1_) && hz_ ? segment_ticks() : 0;
    if (segment == 0) return true;  // stopped, gated or blocked: nothing moves
    if (offset == CNT) return false;
    Time next = time_at_tick(segment);
    for (unsigned ch = 0; ch < shape_.channels; ++ch) {
        const uint64_t k = match_tick(ch, segment);
        if (k > done_ticks_) next = std::min(next, time_at_tick(k));
    }
    until = std::min(until, next);
    return true;
}

uint32_t Stm32f0Tim::read(uint32_t offset, unsigned, Time now) {
    advance(now);
    uint32_t v = 0;
    if (!present(offset)) {
        report(now, offset, " read of reserved offset");
    } else {
        switch (offset) {
        case CR1: v = center() || externally_clocked() ? DIR.put(cr1_, down_) : cr1_; break;  // 18.4.1: DIR shows the direction
        case CR2: v = cr2_; break;
        case SMCR: v = smcr_; break;
        case DIER: v = dier_; break;
        case SR: v = sr_; break;
        case EGR: v = 0; break;
        case CCMR1: v = ccmr_[0]; break;
        case CCMR2: v = ccmr_[1]; break;
        case CCER: v = ccer_; break;
        case CNT: v = counter(now); break;
        case PSC: v = psc_; break;
        case ARR: v = arr_; break;
        case CCR1: case CCR2: case CCR3: case CCR4: {
            const unsigned ch = (offset - CCR1) / 4;
            v = ccr_[ch];
            if (input_mode(ch)) sr_ &= ~nth(CC1IF, ch, 1).bit();  // 18.4.5: reading CCRx clears CCxIF
            break;
        }
        case RCR: v = rcr_; break;
        case BDTR: v = bdtr_; break;
        case DCR: v = dcr_; break;
        case DMAR: {  // 17.4.20: the register DBA + the burst's transfer count
            const uint32_t target = burst_offset(now);
            if (target != DMAR) v = read(target, 4, now);
            break;
        }
        case OR: v = or_; break;
        default: break;
        }
    }
    update_irq();
    schedule();
    return v;
}

// DMA burst (17.4.19 TIMx_DCR, 17.4.20 TIMx_DMAR): the n-th access to DMAR reaches the register
// at DBA + n (words from CR1), n counting 0..DBL and starting again, as the DMA's DBL+1
// transfers per request step it.
uint32_t Stm32f0Tim::burst_offset(Time now) {
    const uint32_t target = 4 * (DBA.get(dcr_) + burst_index_);
    burst_index_ = burst_index_ >= DBL.get(dcr_) ? 0 : burst_index_ + 1;
    // 17.3.19 (18.3.17): "on a given timer event, the timer launches a sequence of DMA
    // requests (burst)": the request that started the burst is raised again until the
    // DBL + 1 transfers are done.
    if (burst_index_ == 0) burst_line_ = -1;
    else if (burst_line_ >= 0) dma_pending_ |= 1u << burst_line_;
    if (target == DMAR || DBL.get(dcr_) > 17) {
        report(now, DMAR, "_DMAR: DCR's DBA/DBL point the burst at DMAR itself or past 18 transfers (RM0091 17.4.19)");
        return DMAR;
    }
    return target;
}

// A debugger's read: CCRx without clearing CCxIF (the only register whose read has an effect).
uint32_t Stm32f0Tim::peek(uint32_t offset, Time now) {
    if (offset < CCR1 || offset > CCR4 || !present(offset)) return read(offset, 4, now);
    advance(now);
    update_irq();
    schedule();
    return ccr_[(offset - CCR1) / 4];
}

void Stm32f0Tim::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    advance(now);
    if (!present(offset)) {
        report(now, offset, " write of reserved offset");
        schedule();
        return;
    }
    switch (offset) {
    case CR1: {
        const uint32_t old = cr1_;
        const uint32_t cnt = counter(now);
        const uint32_t next = accept(offset, v, shape_.cr1, now);
        if (CKD.get(next) == 3) report(now, offset, "_CR1: CKD=3 is reserved (RM0091 18.4.1)");
        if (CEN.on(old) && CMS.get(old) != CMS.get(next))
            report(now, offset, "_CR1: CMS changed while the counter is enabled, which RM0091 18.4.1 does not allow");
        cr1_ = next;
        const uint32_t sms = SMS.get(smcr_);
        const bool encoder = sms >= kEncoder1 && sms <= kEncoder3;
        const bool down = center() || encoder ? down_ : DIR.on(next);  // 18.4.1: centre-aligned or encoder, DIR is read-only
        const bool on = CEN.on(next), was_on = CEN.on(old);
        if (was_on && !on) stopped_cnt_ = cnt;
        if (on && !was_on) rebase(now, stopped_cnt_, down);
        else if (on && (down != down_ || CMS.get(old) != CMS.get(next))) restart_here(now, cnt, down);
        else down_ = down;
        report_unmodelled_outputs(now, offset);
        publish(now);
        break;
    }
    case CR2: {
        // 17.4.18 LOCK level 1 and above: the OISx/OISxN bits are frozen.
        const uint32_t frozen = LOCK.get(bdtr_) >= 1 ? bits(OIS1, OIS1N, OIS2, OIS2N, OIS3, OIS3N, OIS4) & shape_.cr2 : 0;
        cr2_ = (accept(offset, v, shape_.cr2, now) & ~frozen) | (cr2_ & frozen);
        if (CCPC.on(cr2_)) report_gap(now, offset, "_CR2: CCPC (CCxE/CCxNE/OCxM preloaded until COM) not modelled");
        input_config_changed(now);  // TI1S
        publish(now);               // TRGO as MMS now makes it
        break;
    }
    case SMCR: write_smcr(v, now); break;
    case DIER:
        dier_ = accept(offset, v, shape_.dier, now);
        if (dier_ & bits(TDE, COMDE)) report_gap(now, offset, "_DIER: trigger and COM DMA requests not modelled");
        break;
    case SR:
        // rc_w0: writing 0 clears a flag, writing 1 leaves it; since a 1 has no effect on any
        // bit, the usual `SR = ~FLAG` (ones in reserved bits) is not reported.
        sr_ &= v;
        break;
    case EGR: generate_events(accept(offset, v, shape_.egr, now), now); break;
    case CCMR1: case CCMR2: {
        const unsigned i = offset == CCMR1 ? 0 : 1;
        uint32_t next = accept(offset, v, ccmr_writable(i), now);
        for (unsigned ch = 2 * i; ch < 2 * i + 2 && ch < shape_.channels; ++ch) {
            const unsigned lane = 8 * (ch % 2);
            // 17.4.18 LOCK level 3: OCxM and OCxPE of an output channel are frozen.
            if (LOCK.get(bdtr_) == 3 && output_channel(ch) && CCS.get(next >> lane) == kCcOutput) {
                const uint32_t frozen = bits(OCM, OCPE) << lane;
                next = (next & ~frozen) | (ccmr_[i] & frozen);
            }
            if (output_channel(ch) && OCM.get(next >> lane) != ccmr_field(ch, OCM)) ref_[ch] = reference_level(ch, now);
        }
        ccmr_[i] = next;
        for (unsigned ch = 2 * i; ch < 2 * i + 2 && ch < shape_.channels; ++ch) {
            const std::string n = std::to_string(ch + 1);
            if (input_mode(ch)) {
                if (ccmr_field(ch, CCS) == kCcTrc && !shape_.smcr)
                    report(now, offset, std::string("_") + reg_name(offset) + ": CC" + n + "S=11 (TRC) is reserved on this timer");
                continue;
            }
            if (ccmr_field(ch, OCCE))
                report_gap(now, offset, std::string("_") + reg_name(offset) + ": OC" + n + "CE (OCREF clear) not modelled");
            const uint32_t mode = ccmr_field(ch, OCM);
            if (mode == kForceActive || mode == kForceInactive) ref_[ch] = mode == kForceActive;
        }
        input_config_changed(now);
        report_unmodelled_outputs(now, offset);
        publish(now);
        break;
    }
    case CCER: {
        uint32_t next = accept(offset, v, shape_.ccer, now);
        if (LOCK.get(bdtr_) >= 2)  // 17.4.18 LOCK level 2: the polarity bits of output channels are frozen
            for (unsigned ch = 0; ch < shape_.channels; ++ch)
                if (output_channel(ch)) {
                    const uint32_t frozen = (CCP.mask() | CCNP.mask()) << (4 * ch);
                    next = (next & ~frozen) | (ccer_ & frozen);
                }
        ccer_ = next;
        for (unsigned ch = shape_.complementary; ch < shape_.channels; ++ch)
            if (output_channel(ch) && nth(CCNP, ch, 4).on(ccer_))
                report(now, offset, "_CCER: CC" + std::to_string(ch + 1) +
                                        "NP must be kept cleared on an output channel (RM0091 18.4.9)");
        for (unsigned ch = 0; ch < shape_.channels; ++ch)
            if (input_mode(ch) && nth(CCNP, ch, 4).on(ccer_) && !nth(CCP, ch, 4).on(ccer_))
                report(now, offset, "_CCER: CC" + std::to_string(ch + 1) + "P/CC" + std::to_string(ch + 1) +
                                        "NP = 0/1 is reserved on an input channel (RM0091 18.4.9)");
        input_config_changed(now);
        publish(now);
        break;
    }
    case CNT: {
        const uint32_t cnt = accept(offset, v, shape_.counter_max, now);
        if (CEN.on(cr1_)) rebase(now, cnt, down_);
        else stopped_cnt_ = cnt;
        break;
    }
    case PSC: psc_ = accept(offset, v, kPrescaler.mask(), now); break;  // takes effect at the next update event
    case ARR:
        arr_ = accept(offset, v, shape_.counter_max, now);
        if (!ARPE.on(cr1_)) {  // 18.4.1 ARPE = 0: ARR is not buffered
            const uint32_t cnt = counter(now);
            arr_active_ = arr_;
            if (CEN.on(cr1_)) restart_here(now, cnt, down_);
        }
        publish(now);
        break;
    case CCR1: case CCR2: case CCR3: case CCR4: {
        const unsigned ch = (offset - CCR1) / 4;
        if (input_mode(ch)) {  // 18.4.13: CCRx is read-only in input mode
            report(now, offset, std::string("_") + reg_name(offset) + ": write to a capture register (channel in input mode), ignored");
            break;
        }
        ccr_[ch] = accept(offset, v, shape_.counter_max, now);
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
    case RCR: rcr_ = accept(offset, v, shape_.rcr, now); break;  // 17.4.13: loaded at the next update event
    case BDTR: {
        // 17.4.18: LOCK can be written once after reset (the first write of BDTR freezes it);
        // level 1 freezes DTG, BKE, BKP and AOE, level 2 also OSSR and OSSI (level 3 adds CCMR bits).
        const uint32_t lock = LOCK.get(bdtr_);
        uint32_t frozen = lock_written_ ? LOCK.mask() : 0;
        if (lock >= 1) frozen |= bits(DTG, BKE, BKP, AOE);
        if (lock >= 2) frozen |= bits(OSSR, OSSI);
        bdtr_ = (accept(offset, v, shape_.bdtr, now) & ~frozen) | (bdtr_ & frozen);
        lock_written_ = true;
        if (break_active() && MOE.on(bdtr_)) {  // 17.3.12: MOE cannot be set while the break input is active
            bdtr_ &= ~MOE.bit();
            sr_ |= BIF.bit();
        }
        publish(now);
        break;
    }
    case DCR:
        dcr_ = accept(offset, v, shape_.dcr, now);
        burst_index_ = 0;
        burst_line_ = -1;
        break;
    case DMAR: {
        const uint32_t target = burst_offset(now);
        if (target != DMAR) write(target, 4, v, now);
        break;
    }
    case OR:
        or_ = accept(offset, v, shape_.opt, now);
        if (TI1_RMP.get(or_) == kTi1RtcClk)
            report_gap(now, offset, "_OR: TI1_RMP=01 (RTC clock): the RTC and LSE are not modelled, TI1 has no edges");
        input_config_changed(now);
        break;
    default: break;
    }
    update_irq();
    schedule();
}

}  // namespace hil
