// SPDX-License-Identifier: MIT
// STM32F0 timers, the input side: the TIx inputs with their filters and edge detectors,
// input capture (CCxS direct, indirect, TRC; ICxPSC; CCxP/CCxNP; CCxIF, CCxOF, CCxDE),
// the slave-mode controller (encoder modes 1-3, reset, gated, trigger, external clock
// modes 1 and 2), TRGO (CR2 MMS) and ITR chaining, the break input, and TIM14's TI1
// remapped to a clock (TIM14_OR). Captures take the counter at the edge's time from the
// analytic counter; nothing is stepped per tick.
// RM0091 17.3.4-17.3.7, 17.3.12, 17.3.14-17.3.19 (TIM1); 18.3.4-18.3.7, 18.3.14-18.3.19
// (TIM2/3); 19.3, 19.4.11 (TIM14); 20.3 (TIM15/16/17).
#include <algorithm>

#include "hil/stm32f0_tim.hpp"

namespace hil {
using namespace tim;

namespace {
// ICxF (18.4.7): the sampling clock as a divider of fCK_INT or fDTS, and the samples N
// an edge needs to be stable for.
struct FilterSetting {
    bool dts;          // sampled at fDTS / 2^div, else at fCK_INT
    unsigned div_log2;
    unsigned samples;
};
constexpr FilterSetting kFilter[16] = {
    {false, 0, 0}, {false, 0, 2}, {false, 0, 4}, {false, 0, 8}, {true, 1, 6}, {true, 1, 8}, {true, 2, 6}, {true, 2, 8},
    {true, 3, 6},  {true, 3, 8},  {true, 4, 5},  {true, 4, 6},  {true, 4, 8}, {true, 5, 5}, {true, 5, 6}, {true, 5, 8},
};

bool external_clock(uint32_t smcr) {
    const uint32_t sms = SMS.get(smcr);
    return (sms >= kEncoder1 && sms <= kEncoder3) || sms == kExternalClock1 || ECE.on(smcr);
}
}  // namespace

// ---- the counter's clock ----

bool Stm32f0Tim::externally_clocked() const { return external_clock(smcr_); }

// The rate the counter runs at from CK_INT: none while external edges clock it (18.3.3) or
// the gate of gated mode is closed (18.3.15).
uint64_t Stm32f0Tim::count_hz() const {
    if (externally_clocked()) return 0;
    if (SMS.get(smcr_) == kSlaveGated && !trgi_) return 0;
    return kernel_hz_();
}

// The count goes on from now at the clock count_hz() now gives, the prescaler's phase kept.
void Stm32f0Tim::recount(Time now) {
    const uint32_t cnt = counter(now);
    const uint64_t phase = prescaler_count(now);
    rebase(now, cnt, down_, externally_clocked() ? 0 : phase);
    if (!CEN.on(cr1_)) stopped_cnt_ = cnt;
}

// One CK_PSC edge from an external source (TRGI in external clock mode 1, ETRF in mode 2,
// the encoder): the prescaler counts it, and every PSC+1 of them tick CNT up or down.
void Stm32f0Tim::external_tick(Time t, bool down) {
    if (!CEN.on(cr1_) || arr_active_ == 0) return;  // 18.4.12: ARR = 0 blocks the counter
    if (ext_prescale_ < psc_active_) {
        ++ext_prescale_;
        return;
    }
    ext_prescale_ = 0;
    uint32_t cnt = base_cnt_;
    bool wrapped = false;
    if (down) {
        wrapped = cnt == 0;
        if (!wrapped) --cnt;
    } else if (cnt == arr_active_) {
        wrapped = true;
        cnt = 0;
    } else {
        cnt = cnt == shape_.counter_max ? 0 : cnt + 1;
    }
    const bool update = wrapped && overflow_update(t);
    if (wrapped && down) cnt = arr_active_;  // 18.3.2: the underflow reloads ARR (the new one after the update)
    base_cnt_ = cnt;
    down_ = down;
    done_ticks_ = 0;
    for (unsigned ch = 0; ch < shape_.channels; ++ch)
        if (output_channel(ch) && ccr_active_[ch] == cnt) compare_match(ch, t);
    if (update && OPM.on(cr1_)) {
        cr1_ &= ~CEN.bit();
        stopped_cnt_ = cnt;
    }
    if (wrapped) publish(t);
}

// ---- the inputs ----

unsigned Stm32f0Tim::capture_source(unsigned ch) const {
    switch (ccmr_field(ch, CCS)) {
    case kCcDirect: return ch;      // IC1 on TI1FP1, IC2 on TI2FP2, ...
    case kCcIndirect: return ch ^ 1u;  // IC1 on TI2FP1, IC2 on TI1FP2, IC3 on TI4FP3, IC4 on TI3FP4
    default: return 4;              // TRC
    }
}

// ICxF of channel ti filters TIx (18.3.5): an edge is seen after N stable samples.
Time Stm32f0Tim::filter_delay(unsigned ti) const { return input_mode(ti) ? filter_time(ccmr_field(ti, ICF)) : 0; }

// The time N samples of a filter setting (ICxF, ETF: the same encoding, 18.4.3, 18.4.7) take.
Time Stm32f0Tim::filter_time(uint32_t setting) const {
    const FilterSetting &f = kFilter[setting & 15u];
    if (f.samples == 0) return 0;
    const uint64_t per_sample = (uint64_t{1} << f.div_log2) << (f.dts ? CKD.get(cr1_) : 0);  // fDTS = fCK_INT / 2^CKD
    const uint64_t hz = kernel_hz_();
    if (!hz) return 0;
    // Rounded up: the edge is seen at the sampling clock edge that completes N samples.
    const unsigned __int128 ns = static_cast<unsigned __int128>(f.samples * per_sample) * kNsPerS;
    return static_cast<Time>((ns + hz - 1) / hz);
}

void Stm32f0Tim::channel_input(unsigned ch, bool level, Time t) {
    if (ch >= 4 || level == pin_[ch]) return;  // before settling: an unchanged pin changes nothing
    advance(t);
    pin_[ch] = level;
    const bool remapped = shape_.opt && TI1_RMP.get(or_) != kTi1Gpio;  // TI1 is then a clock, not the pin
    const bool xored = TI1S.on(cr2_);
    if (!remapped && (ch == 0 || (xored && ch <= 2))) raw_input(0, xored ? (pin_[0] != pin_[1]) != pin_[2] : pin_[0], t);
    if (ch >= 1) raw_input(ch, pin_[ch], t);
    update_irq();
    schedule();
}

// The level of TIx from the pins: TI1 is CH1, or CH1 ^ CH2 ^ CH3 with TI1S (18.4.2), or
// TIM14's remapped clock (no pin then).
void Stm32f0Tim::raw_input(unsigned ti, bool level, Time t) {
    if (level == ti_raw_[ti]) return;
    ti_raw_[ti] = level;
    const Time delay = filter_delay(ti);
    if (delay == 0) {
        ti_due_[ti] = kNever;
        if (level != ti_f_[ti]) filtered_edge(ti, level, t);
        return;
    }
    // Back at the filtered level before N samples: the pulse is rejected; else the filter restarts.
    ti_due_[ti] = level == ti_f_[ti] ? kNever : t + delay;
}

void Stm32f0Tim::filtered_edge(unsigned ti, bool level, Time t) {
    ti_f_[ti] = level;
    for (unsigned ch = 0; ch < shape_.channels; ++ch)
        if (input_mode(ch) && capture_source(ch) == ti) capture_edge(ch, level, t);
    if (!shape_.smcr) return;
    const uint32_t sms = SMS.get(smcr_), ts = TS.get(smcr_);
    if (sms >= kEncoder1 && sms <= kEncoder3 && ti < 2) encoder_edge(ti, t);
    if (ti == 0 && ts == kTi1fEd) trigger_changed(t, true);  // TI1F_ED: a pulse at each edge of TI1F
    if ((ti == 0 && ts == kTi1fp1) || (ti == 1 && ts == kTi2fp2)) trigger_changed(t, false);
}

// The edge detector of channel ch (18.4.9 CCxP/CCxNP: 00 rising, 01 falling, 11 both) and
// its prescaler ICxPSC (a capture every 1, 2, 4 or 8 events); CCxE enables the capture.
void Stm32f0Tim::capture_edge(unsigned ch, bool level, Time t) {
    const bool p = nth(CCP, ch, 4).on(ccer_), np = nth(CCNP, ch, 4).on(ccer_);
    const bool active = p && np ? true : p ? !level : level;
    if (active) count_capture(ch, t);
}

void Stm32f0Tim::count_capture(unsigned ch, Time t) {
    if (!nth(CCE, ch, 4).on(ccer_)) return;
    if (++ic_events_[ch] < (1u << ccmr_field(ch, ICPSC))) return;
    ic_events_[ch] = 0;
    capture(ch, t);
}

// 18.3.6: the counter into CCRx, CCxIF set (CCxOF if it still was), the DMA request.
void Stm32f0Tim::capture(unsigned ch, Time t) {
    if (nth(CC1IF, ch, 1).on(sr_)) sr_ |= nth(CC1OF, ch, 1).bit();
    sr_ |= nth(CC1IF, ch, 1).bit();
    ccr_[ch] = counter(t);
    if (nth(CC1DE, ch, 1).on(dier_) && !CCDS.on(cr2_)) dma_pending_ |= 1u << (kDmaCc1 + ch);
    cc_event(ch, t);
}

// A capture or a compare match of ch: MMS = 011 pulses TRGO on channel 1's (18.4.2), the hook.
void Stm32f0Tim::cc_event(unsigned ch, Time t) {
    if (ch == 0 && (MMS.mask() & shape_.cr2) && MMS.get(cr2_) == kMmsComparePulse) trgo_pulse(t);
    if (on_cc_event) on_cc_event(t, ch);
}

// 18.3.16 encoder interface: TI1FP1 and TI2FP2 (CCxP inverts them) count each other's edges
// up or down (table "Counting direction versus encoder signals"); mode 1 counts TI1's
// edges, mode 2 TI2's, mode 3 both.
void Stm32f0Tim::encoder_edge(unsigned ti, Time t) {
    const uint32_t sms = SMS.get(smcr_);
    if ((sms == kEncoder1 && ti != 0) || (sms == kEncoder2 && ti != 1)) return;
    const bool a = ti_f_[0] != CCP.on(ccer_), b = ti_f_[1] != nth(CCP, 1, 4).on(ccer_);
    // TI1FP1 rising counts up while TI2FP2 is low; TI2FP2 rising counts up while TI1FP1 is high.
    const bool down = ti == 0 ? a == b : a != b;
    external_tick(t, down);
    cr1_ = DIR.put(cr1_, down);
}

void Stm32f0Tim::etr_input(bool level, Time t) {
    if (level == etr_raw_) return;
    advance(t);
    etr_raw_ = level;
    const Time delay = shape_.smcr & ETF.mask() ? filter_time(ETF.get(smcr_)) : 0;  // 18.4.3 ETF, as ICxF
    if (delay == 0) {
        etr_due_ = kNever;
        if (level != etr_) etr_edge(level, t);
    } else {
        etr_due_ = level == etr_ ? kNever : t + delay;
    }
    update_irq();
    schedule();
}

void Stm32f0Tim::etr_edge(bool level, Time t) {
    etr_ = level;
    if (shape_.smcr & ETP.mask()) {
        // 18.3.3 external clock mode 2: ETRP = ETR inverted by ETP, divided by ETPS; ETRF
        // counts the counter with ECE, and is TRGI with TS = 111.
        const bool etrp = level != ETP.on(smcr_);
        bool etrf_rise = false;
        if (etrp && ++etr_events_ >= (1u << ETPS.get(smcr_))) {
            etr_events_ = 0;
            etrf_rise = true;
        }
        if (etrf_rise && ECE.on(smcr_)) external_tick(t, DIR.on(cr1_) && !center());
        if (TS.get(smcr_) == kEtrf) {
            if (ETPS.get(smcr_) == 0) trigger_changed(t, false);
            else if (etrf_rise) trigger_changed(t, true);
        }
    }
}

// ---- the break input (17.3.12) ----

bool Stm32f0Tim::break_active() const { return has_bdtr() && BKE.on(bdtr_) && bkin_ == BKP.on(bdtr_); }

void Stm32f0Tim::break_input(bool level, Time t) {
    if (level == bkin_) return;
    advance(t);
    bkin_ = level;
    if (break_active()) {  // MOE cleared asynchronously, BIF set; AOE sets MOE again after the break
        sr_ |= BIF.bit();
        bdtr_ &= ~MOE.bit();
        publish(t);
    }
    update_irq();
    schedule();
}

// ---- the slave-mode controller (18.3.14-18.3.15, 18.4.3) ----

// TRGI as TS selects it; TI1F_ED, and ETRF divided by ETPS, are pulses only (low between).
bool Stm32f0Tim::trigger_level() const {
    const uint32_t ts = TS.get(smcr_);
    switch (ts) {
    case kTi1fp1: return ti_f_[0] != CCP.on(ccer_);
    case kTi2fp2: return ti_f_[1] != nth(CCP, 1, 4).on(ccer_);
    case kEtrf: return ETPS.get(smcr_) == 0 && etr_ != ETP.on(smcr_);
    case kTi1fEd: return false;
    default: return itr_[ts] && itr_[ts]->trgo_;
    }
}

void Stm32f0Tim::trigger_changed(Time t, bool pulse) {
    if (pulse) {
        slave_trigger(true, t);
        slave_trigger(false, t);
    } else {
        slave_trigger(trigger_level(), t);
    }
}

void Stm32f0Tim::slave_trigger(bool level, Time t) {
    if (level == trgi_) return;
    const uint32_t sms = SMS.get(smcr_);
    const uint32_t cnt = counter(t);
    const uint64_t phase = prescaler_count(t);
    trgi_ = level;
    if (level)  // CCxS = 11: the channel captures on TRC, TRGI's active edge
        for (unsigned ch = 0; ch < shape_.channels; ++ch)
            if (input_mode(ch) && capture_source(ch) == 4) count_capture(ch, t);
    switch (sms) {
    case kSlaveReset:  // the counter and prescaler restart; an update event (UIF unless URS)
        if (!level) break;
        sr_ |= TIF.bit();
        software_update(t);
        break;
    case kSlaveGated:  // counting while TRGI is high; TIF at both edges
        sr_ |= TIF.bit();
        rebase(t, cnt, down_, phase);
        if (!CEN.on(cr1_)) stopped_cnt_ = cnt;
        publish(t);
        break;
    case kSlaveTrigger:  // the rising edge sets CEN
        if (!level) break;
        sr_ |= TIF.bit();
        if (!CEN.on(cr1_)) {
            cr1_ |= CEN.bit();
            rebase(t, stopped_cnt_, !center() && DIR.on(cr1_));
            publish(t);
        }
        break;
    case kExternalClock1:  // the rising edge clocks the counter (ETRF with ECE clocks it already)
        if (!level) break;
        sr_ |= TIF.bit();
        if (!(ECE.on(smcr_) && TS.get(smcr_) == kEtrf)) external_tick(t, DIR.on(cr1_) && !center());
        break;
    default: break;
    }
}

void Stm32f0Tim::write_smcr(uint32_t v, Time now) {
    const uint32_t old = smcr_;
    const auto master = [this](uint32_t smcr) -> Stm32f0Tim * {
        const uint32_t ts = TS.get(smcr);
        return ts <= kItr3 ? itr_[ts] : nullptr;
    };
    smcr_ = accept(SMCR, v, shape_.smcr, now);
    if (externally_clocked() && center())
        report_gap(now, SMCR, "_SMCR: centre-aligned counting on an external clock not modelled; it counts edge-aligned");
    // 18.4.3: TS is to be changed with SMS = 000, so a new source is taken at its level, not as an edge.
    if (TS.get(old) != TS.get(smcr_) || SMS.get(old) == kSlaveOff) trgi_ = trigger_level();
    if (SMS.get(old) != SMS.get(smcr_) || ECE.on(old) != ECE.on(smcr_) || TS.get(old) != TS.get(smcr_)) {
        ext_prescale_ = 0;
        recount(now);  // the clock may now be external, or gated
    }
    publish(now);
    for (Stm32f0Tim *m : {master(old), master(smcr_)})  // whether its TRGO is listened to may have changed
        if (m) {
            m->advance(now);
            m->schedule();
        }
}

// ---- master mode: TRGO (18.3.19, 18.4.2) ----

void Stm32f0Tim::connect_itr(unsigned n, Stm32f0Tim &master) {
    if (n > kItr3) return;
    itr_[n] = &master;
    master.slaves_.push_back(this);
}

// Whether this timer acts on `master`'s TRGO: TS selects it, and the slave mode or a TRC
// capture uses TRGI.
bool Stm32f0Tim::follows(const Stm32f0Tim &master) const {
    const uint32_t ts = TS.get(smcr_);
    if (ts > kItr3 || itr_[ts] != &master) return false;
    if (SMS.get(smcr_) >= kSlaveReset) return true;
    for (unsigned ch = 0; ch < shape_.channels; ++ch)
        if (input_mode(ch) && capture_source(ch) == 4 && nth(CCE, ch, 4).on(ccer_)) return true;
    return false;
}

// A slave follows its ITR master's TRGO: settle the selected master first.
void Stm32f0Tim::sync_masters(Time now) {
    const uint32_t ts = TS.get(smcr_);
    if (ts <= kItr3 && itr_[ts] && follows(*itr_[ts])) itr_[ts]->advance(now);
}

void Stm32f0Tim::itr_changed(const Stm32f0Tim &master, Time t, bool pulse) {
    const uint32_t ts = TS.get(smcr_);
    if (ts > kItr3 || itr_[ts] != &master) return;
    advance(t);
    trigger_changed(t, pulse);
    update_irq();
    schedule();
}

// TIM14, TIM16 and TIM17 have no CR2 MMS: what their ITR connection carries is taken to be
// OC1REF (RM0091 gives the connection, not the signal).
void Stm32f0Tim::trgo_pulse(Time t) {
    for (Stm32f0Tim *s : slaves_) s->itr_changed(*this, t, true);
    if (on_trgo) on_trgo(t);
}

// The level TRGO carries with MMS = 001 (CNT_EN: CEN, or TRGI in gated mode) and 1xx (OCxREF).
void Stm32f0Tim::refresh_trgo(Time t) {
    const uint32_t mms = MMS.mask() & shape_.cr2 ? MMS.get(cr2_) : kMmsOc1Ref;
    bool level = false;
    if (mms == kMmsEnable) {
        level = CEN.on(cr1_) || (SMS.get(smcr_) == kSlaveGated && trgi_);
    } else if (mms >= kMmsOc1Ref) {
        const unsigned ch = mms - kMmsOc1Ref;
        level = output_channel(ch) && reference_level(ch, t);
    }
    if (level == trgo_) return;
    trgo_ = level;
    for (Stm32f0Tim *s : slaves_) s->itr_changed(*this, t, false);
    if (level && on_trgo) on_trgo(t);
}

void Stm32f0Tim::listeners_changed(Time now) {
    advance(now);
    update_irq();
    schedule();
}

// A slave timer acting on TRGO, or a hook that says it listens.
bool Stm32f0Tim::trgo_observable() const {
    for (const Stm32f0Tim *s : slaves_)
        if (s->follows(*this)) return true;
    return trgo_listened && trgo_listened();
}

// ---- inputs due in time: filtered edges, the remapped clock's captures ----

Time Stm32f0Tim::next_input_time(bool observable_only) const {
    Time t = kNever;
    for (unsigned ti = 0; ti < 4; ++ti) t = std::min(t, ti_due_[ti]);
    t = std::min(t, etr_due_);
    if (periodic_step_ && (!observable_only || capture_observable(0))) t = std::min(t, periodic_time(periodic_next_));
    return t;
}

void Stm32f0Tim::inputs_due(Time now) {
    for (;;) {
        const Time te = next_input_time(false);
        if (te > now) return;
        advance_counter(te);
        unsigned first = 4;
        for (unsigned ti = 0; ti < 4; ++ti)
            if (ti_due_[ti] == te && first == 4) first = ti;
        if (first < 4) {
            ti_due_[first] = kNever;
            filtered_edge(first, ti_raw_[first], te);
            continue;
        }
        if (etr_due_ == te) {
            etr_due_ = kNever;
            etr_edge(etr_raw_, te);
            continue;
        }
        // The remapped clock's captures, up to the end of this counter segment or the next filtered edge.
        Time upto = now;
        if (CEN.on(cr1_) && hz_ && segment_ticks()) upto = std::min(upto, time_at_tick(segment_ticks()) - 1);
        for (unsigned ti = 0; ti < 4; ++ti)
            if (ti_due_[ti] != kNever) upto = std::min(upto, ti_due_[ti] - 1);
        if (etr_due_ != kNever) upto = std::min(upto, etr_due_ - 1);
        periodic_captures(std::max(upto, te));
    }
}

// Would software see channel ch's next capture: an interrupt, a DMA request, a listener?
bool Stm32f0Tim::capture_observable(unsigned ch) const {
    const bool irq = nth(CC1IE, ch, 1).on(dier_) && !nth(CC1IF, ch, 1).on(sr_);
    const bool dma = nth(CC1DE, ch, 1).on(dier_) && !CCDS.on(cr2_) && !((dma_pending_ >> (kDmaCc1 + ch)) & 1u);
    const bool trgo = ch == 0 && (MMS.mask() & shape_.cr2) && MMS.get(cr2_) == kMmsComparePulse && trgo_observable();
    return irq || dma || trgo || cc_listened(ch);
}

// Edge j of the remapped clock (even: rising, odd: falling), after the filter.
Time Stm32f0Tim::periodic_time(uint64_t edge) const {
    const unsigned __int128 ns = static_cast<unsigned __int128>(edge) * kNsPerS;
    return periodic_phase_ + periodic_delay_ + static_cast<Time>((ns + 2 * periodic_hz_ - 1) / (2 * periodic_hz_));
}

// 19.4.11 TIM14_OR TI1_RMP: TI1 is a clock (RTC clock, HSE/32, MCO); a 50 % square wave.
// Its captures are counted analytically: the next capturing edge and the step between them.
void Stm32f0Tim::restart_periodic(Time now) {
    periodic_step_ = 0;
    if (!shape_.opt || TI1_RMP.get(or_) == kTi1Gpio) {
        periodic_hz_ = 0;
        return;
    }
    const uint64_t hz = remap_source_hz ? remap_source_hz(static_cast<Ti1Remap>(TI1_RMP.get(or_)), now) : 0;
    if (hz != periodic_hz_) {
        periodic_hz_ = hz;
        periodic_phase_ = now;
    }
    if (!hz || !input_mode(0) || capture_source(0) != 0 || !CCE.on(ccer_)) return;
    periodic_delay_ = filter_delay(0);
    if (static_cast<Time>(kNsPerS / (2 * hz)) < periodic_delay_) return;  // each level shorter than the filter: no edge gets through
    const bool p = CCP.on(ccer_), np = CCNP.on(ccer_);
    const bool both = p && np, falling = p && !np;
    const uint64_t stride = both ? 1 : 2;
    uint64_t j = 0;
    if (now > periodic_phase_ + periodic_delay_)
        j = static_cast<uint64_t>((static_cast<unsigned __int128>(now - periodic_phase_ - periodic_delay_) * 2 * hz) / kNsPerS);
    while (periodic_time(j) <= now) ++j;
    if (!both && (j & 1u) != (falling ? 1u : 0u)) ++j;
    const uint64_t events = uint64_t{1} << ccmr_field(0, ICPSC);
    periodic_next_ = j + (events - 1) * stride;
    periodic_step_ = events * stride;
}

void Stm32f0Tim::remap_source_changed(Time now) {
    if (!shape_.opt || TI1_RMP.get(or_) == kTi1Gpio || !remap_source_hz) return;
    if (remap_source_hz(static_cast<Ti1Remap>(TI1_RMP.get(or_)), now) == periodic_hz_) return;
    advance(now);
    restart_periodic(now);
    update_irq();
    schedule();
}

// The captures of the remapped clock up to `upto` (all in one counter segment): CCR1 holds
// the last, CC1OF is set if one found CC1IF still set.
void Stm32f0Tim::periodic_captures(Time upto) {
    if (!periodic_step_ || periodic_time(periodic_next_) > upto) return;
    const uint64_t step = periodic_step_;
    uint64_t last = periodic_next_;
    const uint64_t at = static_cast<uint64_t>(
        (static_cast<unsigned __int128>(upto - periodic_phase_ - periodic_delay_) * 2 * periodic_hz_) / kNsPerS);
    if (at > last) last += (at - last) / step * step;
    while (periodic_time(last + step) <= upto) last += step;
    while (last > periodic_next_ && periodic_time(last) > upto) last -= step;
    const uint64_t n = (last - periodic_next_) / step + 1;
    if (on_cc_event)
        for (uint64_t j = periodic_next_; j < last; j += step) on_cc_event(periodic_time(j), 0);
    if (n > 1) sr_ |= CC1IF.bit();  // the earlier ones: the last one then overcaptures
    periodic_next_ = last + step;
    capture(0, periodic_time(last));
}

// After a write that changes how the inputs are seen: TI1S, TIM14's remap, the capture
// settings. 18.3.6: a channel's prescaler restarts when CCxE is cleared.
void Stm32f0Tim::input_config_changed(Time now) {
    for (unsigned ch = 0; ch < shape_.channels; ++ch)
        if (!nth(CCE, ch, 4).on(ccer_)) ic_events_[ch] = 0;
    const bool remapped = shape_.opt && TI1_RMP.get(or_) != kTi1Gpio;
    if (!remapped) raw_input(0, TI1S.on(cr2_) ? (pin_[0] != pin_[1]) != pin_[2] : pin_[0], now);
    for (unsigned ti = 1; ti < 4; ++ti) raw_input(ti, pin_[ti], now);
    restart_periodic(now);
}

}  // namespace hil
