// SPDX-License-Identifier: MIT
// STM32F0 comparators COMP1/COMP2: COMP_CSR (RM0091 15.5.1), the input selection of 15.3.2-15.3.3
// (SW1, INSEL, the window mode WNDWEN of 15.3.5), polarity, hysteresis (15.3.6) and the power
// modes' propagation delays (15.3.7) with DS9826's values, LOCK (15.3.8).
//
// When it compares: at once after a COMP_CSR write and whenever the chip says an input may
// have moved (the DAC's output, a GPIOA write or pin level), and every kPinPollPeriod while a
// comparator is on, since its non-inverting input is always a pin whose outside source (a
// board analog input, the flight battery) changes in virtual time without telling anyone.
// A decision reaches the output tD (by MODE) later; an input that crosses back before then
// leaves the output as it was (a pulse shorter than the delay does not get through).
#include "hil/stm32f0_comp.hpp"

#include <algorithm>
#include <cstdio>

namespace hil {
using namespace comp;

Stm32f0Comp::Stm32f0Comp(EventSink &sink, Scheduler &sched, CompInputs inputs, CompSilicon silicon)
    : sink_(sink), sched_(sched), inputs_(std::move(inputs)), silicon_(silicon) {
    event_ = sched_.add([this](Time t) { on_event(t); });
}

void Stm32f0Comp::reset(Time now) {
    csr_ = kCsr.reset();
    raw_ = {};
    pending_at_ = {kNever, kNever};
    next_poll_ = kNever;
    warned_ = {};
    for (unsigned c = 0; c < 2; ++c)
        if (out_[c]) {
            out_[c] = false;
            if (on_output) on_output(c, false, now);
        }
    schedule(now);
}

void Stm32f0Comp::block_reset(Time now) {
    for (unsigned c = 0; c < 2; ++c) {
        if (LOCK.on(half(c))) continue;
        csr_ &= ~kHalves[c].mask();
        raw_[c] = false;
        pending_at_[c] = kNever;
        warned_[c] = 0;
        if (out_[c]) {
            out_[c] = false;
            if (on_output) on_output(c, false, now);
        }
    }
    if (!enabled(0) && !enabled(1)) next_poll_ = kNever;
    schedule(now);
}

// 15.3.2: COMP1's non-inverting input is PA1, or PA4 with SW1 closed (the two pins joined);
// COMP2's is PA3, or COMP1's with WNDWEN (15.3.5).
double Stm32f0Comp::inp_v(unsigned c, Time t) const {
    const bool from_comp1 = c == 0 || WNDWEN.on(csr_);
    const unsigned pin = from_comp1 ? (sw1_closed() ? kInm4Pin : kInpPin[0]) : kInpPin[1];
    const double v = inputs_.pin_v ? inputs_.pin_v(pin, t) : 0.0;
    return v == v ? v : 0.0;
}

// 15.3.3: the inverting input, VREFINT or a fraction of it (its resistor bridge), or a pin.
double Stm32f0Comp::inm_v(unsigned c, Time t) const {
    const double vref = inputs_.vrefint_v ? inputs_.vrefint_v() : 0.0;
    double v = 0;
    switch (INSEL.get(half(c))) {
    case kQuarterVrefint: v = vref / 4; break;
    case kHalfVrefint: v = vref / 2; break;
    case kThreeQuarterVrefint: v = 3 * vref / 4; break;
    case kVrefint: v = vref; break;
    case kInm4Pa4: v = inputs_.pin_v ? inputs_.pin_v(kInm4Pin, t) : 0.0; break;
    case kInm5Pa5: v = inputs_.pin_v ? inputs_.pin_v(kInm5Pin, t) : 0.0; break;
    case kInm6: v = inputs_.pin_v ? inputs_.pin_v(kInm6Pin[c], t) : 0.0; break;
    default: break;  // reserved: refused on write
    }
    return v == v ? v : 0.0;
}

// The comparators' decisions at now; a changed one shows at the output tD later. With
// hysteresis the output that is high falls only below INM - Vhys (15.3.6, figure "comparator
// hysteresis": it rises at INM).
void Stm32f0Comp::compare(Time now) {
    for (unsigned c = 0; c < 2; ++c) {
        if (!enabled(c)) continue;
        const uint32_t h = half(c);
        const bool deciding = pending_at_[c] != kNever ? !raw_[c] : raw_[c];  // the latest decision
        const double hyst = silicon_.hysteresis_v[HYST.get(h)];
        const double inp = inp_v(c, now), inm = inm_v(c, now);
        const bool above = deciding ? inp > inm - hyst : inp > inm;
        if (above == deciding) continue;
        if (pending_at_[c] != kNever) pending_at_[c] = kNever;  // crossed back within tD: no change
        else pending_at_[c] = now + silicon_.delay[MODE.get(h)];
    }
}

void Stm32f0Comp::inputs_changed(Time now) {
    if (!enabled(0) && !enabled(1)) return;
    compare(now);
    schedule(now);
}

void Stm32f0Comp::on_event(Time t) {
    for (unsigned c = 0; c < 2; ++c) {
        if (pending_at_[c] > t) continue;
        pending_at_[c] = kNever;
        raw_[c] = !raw_[c];
        const bool o = enabled(c) && (raw_[c] != POL.on(half(c)));
        if (o != out_[c]) {
            out_[c] = o;
            if (on_output) on_output(c, o, t);
        }
    }
    if (next_poll_ <= t) {
        next_poll_ = t + kPinPollPeriod;
        compare(t);
    }
    schedule(t);
}

void Stm32f0Comp::schedule(Time now) {
    next_poll_ = enabled(0) || enabled(1) ? (next_poll_ == kNever ? now + kPinPollPeriod : next_poll_) : kNever;
    Time next = std::min(pending_at_[0], pending_at_[1]);
    if (next_poll_ != kNever) next = std::min(next, next_poll_);
    if (next == kNever) sched_.cancel(event_);
    else sched_.at(event_, next);
}

uint32_t Stm32f0Comp::read_csr(Time) {
    return kCsr.read(csr_ | OUT.put(0, out_[0]) | comp2(OUT).put(0, out_[1]));
}

void Stm32f0Comp::write_csr(uint32_t v, Time now) {
    char msg[160];
    if (comp2(SW1).on(v)) {
        sink_.guest_error(now, kCsrOffset, "COMP_CSR bit 17 is reserved (COMP2 has no SW1, RM0091 15.5.1); ignored");
    }
    uint32_t next = csr_;
    for (unsigned c = 0; c < 2; ++c) {
        const unsigned shift = c * kComp2Shift;
        const uint32_t writable = comp::writable(c);
        uint32_t want = (v & writable) | (csr_ & ~writable & kHalves[c].mask());
        if (LOCK.on(half(c))) {  // 15.3.8: COMP_CSR[15:0] (COMP1) or [31:16] (COMP2) read-only until a system reset
            if ((want & writable) != (csr_ & writable)) {
                std::snprintf(msg, sizeof msg, "COMP_CSR: COMP%u is locked (COMP%uLOCK, RM0091 15.5.1); write 0x%04X ignored", c + 1,
                              c + 1, kHalves[c].get(v));
                sink_.guest_error(now, kCsrOffset, msg);
            }
            continue;
        }
        if (INSEL.get(want >> shift) == kInselReserved) {
            std::snprintf(msg, sizeof msg, "COMP_CSR: COMP%uINSEL = 111 is reserved (RM0091 15.5.1); INSEL kept", c + 1);
            sink_.guest_error(now, kCsrOffset, msg);
            want = (want & ~(INSEL.mask() << shift)) | (csr_ & (INSEL.mask() << shift));
        }
        const uint32_t mask = writable;
        next = (next & ~mask) | (want & mask);
    }
    const uint32_t before = csr_;
    csr_ = next;
    for (unsigned c = 0; c < 2; ++c) {
        const bool was = EN.on(before >> (c * kComp2Shift));
        if (was && !enabled(c)) {  // off: the output drops at once, nothing pending
            raw_[c] = false;
            pending_at_[c] = kNever;
        }
        const Outsel sel = outsel(c);
        if (enabled(c) && (sel == kTim1OcrefClr || sel == kTim2OcrefClr || sel == kTim3OcrefClr) && warned_[c] != sel) {
            warned_[c] = sel;
            std::snprintf(msg, sizeof msg, "COMP%u output to TIM%u OCREF_CLR: the timers' OCREF clear input is not modelled", c + 1,
                          sel == kTim1OcrefClr ? 1 : sel == kTim2OcrefClr ? 2 : 3);
            sink_.unmodelled(now, kCsrOffset, msg);
        }
        // POL and EN act after the comparator: at once.
        const bool o = enabled(c) && (raw_[c] != POL.on(half(c)));
        if (o != out_[c]) {
            out_[c] = o;
            if (on_output) on_output(c, o, now);
        }
    }
    compare(now);
    schedule(now);
}

}  // namespace hil
