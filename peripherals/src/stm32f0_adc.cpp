// SPDX-License-Identifier: MIT
// STM32F0 ADC: self-calibration, enable/disable with the power-up time, the
// sequence of CHSELR's channels in either scan direction, single, continuous and
// discontinuous conversion, software and timer triggers, sampling and conversion
// time in ADC clock cycles, data resolution and alignment, overrun with OVRMOD,
// WAIT and AUTOFF, the analog watchdog, DMA in one-shot and circular mode, and the
// interrupt line. RM0091 section 13 (13.4 calibration and enable, 13.5 conversion
// modes, 13.6 triggers and timing, 13.7 data management, 13.8 watchdog, 13.9-13.10
// internal channels, 13.12 registers).
#include "hil/stm32f0_adc.hpp"

#include <cmath>
#include <cstdio>

namespace hil {
using namespace adc;

namespace {
// Sampling time by SMP (13.12.6) and successive-approximation time by RES (13.6.4), in ADC cycles.
constexpr double kSampleCycles[8] = {1.5, 7.5, 13.5, 28.5, 41.5, 55.5, 71.5, 239.5};
constexpr double kSarCycles[4] = {12.5, 11.5, 9.5, 7.5};
// DS9826, the embedded reference voltage and temperature sensor characteristics: each needs at
// least 4 us of sampling.
constexpr Time kInternalMinSample = 4'000;
}  // namespace

Stm32f0Adc::Stm32f0Adc(EventSink &sink, Scheduler &sched, IrqFn irq, std::function<uint64_t(uint32_t)> clock,
                       AdcInputs inputs, AdcSilicon silicon)
    : TimedBlock("ADC", sink, sched, std::move(irq), nullptr),
      clock_(std::move(clock)),
      inputs_(std::move(inputs)),
      silicon_(silicon) {
    reset(0);
}

void Stm32f0Adc::reset(Time now) {
    isr_ = kIsr.reset();
    ier_ = kIer.reset();
    cfgr1_ = kCfgr1.reset();
    cfgr2_ = kCfgr2.reset();
    smpr_ = kSmpr.reset();
    tr_ = kTr.reset();
    chselr_ = kChselr.reset();
    dr_ = kDr.reset();
    ccr_ = kCcr.reset();
    state_ = State::off;
    adstart_ = converting_ = sampled_ = wait_dr_ = dma_pending_ = dma_done_ = sequence_started_ = false;
    channel_ = -1;
    end_at_ = ready_at_ = kNever;
    warned_ = 0;
    sched_.cancel(event_);
    drive_irq(false);
    listening_changed(now);
}

uint16_t Stm32f0Adc::code_at(double volts, double vref, unsigned bits) {
    if (!(vref > 0) || !(volts > 0)) return 0;
    const double full = std::ldexp(1.0, static_cast<int>(bits));
    const double code = std::floor(volts / vref * full);
    return static_cast<uint16_t>(code >= full ? full - 1 : code);
}

Time Stm32f0Adc::cycles(double n) const {
    const uint64_t hz = adc_hz();
    return hz ? static_cast<Time>(std::llround(n * 1e9 / static_cast<double>(hz))) : kNever;
}

double Stm32f0Adc::channel_v(unsigned ch, Time t) {
    // 13.9-13.10: the internal channels are connected only while their CCR enable is set.
    const struct { Field enable; const char *what; } internal[3] = {
        {TSEN, "temperature sensor (TSEN)"}, {VREFEN, "VREFINT (VREFEN)"}, {VBATEN, "VBAT (VBATEN)"}};
    if (ch < kChTemp) return inputs_.pin_v ? inputs_.pin_v(ch, t) : 0.0;
    const unsigned i = ch - kChTemp;
    if (!internal[i].enable.on(ccr_)) {
        if (!(warned_ & (1u << i))) report(t, CCR, std::string("ADC channel ") + std::to_string(ch) + " converted with the " +
                                                       internal[i].what + " not connected (RM0091 13.12.11)");
        warned_ |= 1u << i;
        return 0.0;
    }
    if (ch != kChVbat && cycles(kSampleCycles[SMP.get(smpr_)]) < kInternalMinSample && !(warned_ & (8u << i))) {
        warned_ |= 8u << i;
        report(t, SMPR, std::string("ADC channel ") + std::to_string(ch) +
                            " sampled for less than the 4 us the datasheet requires (DS9826: ts_vrefint, ts_temp): the reading is not accurate");
    }
    if (ch == kChTemp) return temperature_v(inputs_.die_temperature_c());
    if (ch == kChVrefint) return silicon_.vrefint_v;
    return inputs_.vbat_v() / 2.0;  // 13.10: VBAT through a bridge divider by 2
}

bool Stm32f0Adc::next_channel(bool first) {
    const bool down = SCANDIR.on(cfgr1_);
    int ch = first ? (down ? static_cast<int>(kChannels) - 1 : 0) : channel_ + (down ? -1 : 1);
    for (; ch >= 0 && ch < static_cast<int>(kChannels); ch += down ? -1 : 1)
        if (kChselrFields[ch].on(chselr_)) {
            channel_ = ch;
            return true;
        }
    return false;
}

// A trigger (ADSTART with software trigger, or an edge of the selected TRGx): conversions
// in progress ignore it (13.6.1).
void Stm32f0Adc::start(Time now) {
    if (converting_ || wait_dr_) return;
    if (!sequence_started_) {
        if (!next_channel(true)) {
            report(now, CHSELR, "ADC conversion started with no channel selected in ADC_CHSELR");
            return;
        }
        sequence_started_ = true;
    }
    begin_conversion(AUTOFF.on(cfgr1_) ? now + silicon_.power_up : now);  // 13.6.2: AUTOFF wakes first
}

void Stm32f0Adc::begin_conversion(Time t0) {
    const Time sample = cycles(kSampleCycles[SMP.get(smpr_)]);
    if (sample == kNever) {
        report(t0, CFGR2, "ADC conversion with no ADC clock running (CKMODE's clock is off)");
        return;
    }
    converting_ = true;
    sampled_ = false;
    sample_at_ = t0 + sample;
    end_at_ = sample_at_ + cycles(kSarCycles[RES.get(cfgr1_)]);
    sched_.at(event_, EOSMP.on(ier_) ? sample_at_ : end_at_);  // EOSMP is settled on read otherwise
}

void Stm32f0Adc::end_conversion(Time t) {
    converting_ = false;
    end_at_ = kNever;
    const unsigned bits = resolution_bits();
    const uint16_t raw = code_at(channel_v(static_cast<unsigned>(channel_), sample_at_), inputs_.vdda_v(), bits);
    isr_ |= EOSMP.bit();
    // 13.8: the watchdog compares the raw result with the thresholds at the same resolution.
    const bool guarded = AWDEN.on(cfgr1_) && (!AWDSGL.on(cfgr1_) || AWDCH.get(cfgr1_) == static_cast<uint32_t>(channel_));
    const unsigned drop = 12 - bits;
    if (guarded && (raw < (LT.get(tr_) >> drop) || raw > (HT.get(tr_) >> drop))) isr_ |= AWD.bit();
    // 13.7.1: right or left alignment; 6 bits align left within a byte.
    const uint32_t aligned = !ALIGN.on(cfgr1_) ? raw : bits == 6 ? raw << 2 : raw << (16 - bits);
    if (EOC.on(isr_)) {  // 13.7.2: the previous data was not read
        isr_ |= OVR.bit();
        if (OVRMOD.on(cfgr1_)) dr_ = aligned;
        dma_pending_ = false;  // 13.5.5: DMA requests blocked until OVR is cleared
        sink_.event(t, "adc_overrun", "channel " + std::to_string(channel_));
    } else {
        dr_ = aligned;
        isr_ |= EOC.bit();
        dma_pending_ = DMAEN.on(cfgr1_) && !dma_done_;
    }
    if (sink_.recording()) sink_.event(t, "adc", "channel " + std::to_string(channel_) + " = " + std::to_string(raw));
    const bool more = next_channel(false);
    if (!more) {
        isr_ |= EOSEQ.bit();
        sequence_started_ = false;
    }
    const bool software = EXTEN.get(cfgr1_) == 0;
    bool go_on = false;
    if (DISCEN.on(cfgr1_)) {
        if (software) adstart_ = false;  // 13.12.3: ADSTART clears at each EOC in discontinuous software mode
    } else if (more) {
        go_on = true;
    } else if (CONT.on(cfgr1_)) {
        go_on = true;
    } else if (software) {
        adstart_ = false;  // 13.12.3: single software-triggered sequence ends at EOSEQ
    }
    if (go_on) {
        if (WAIT.on(cfgr1_) && EOC.on(isr_)) wait_dr_ = true;  // 13.6.3: the next waits until DR is read
        else start(t);
    }
    update_irq();
}

void Stm32f0Adc::stop(Time) {
    converting_ = sampled_ = wait_dr_ = sequence_started_ = false;
    adstart_ = false;
    end_at_ = kNever;
    channel_ = -1;
    sched_.cancel(event_);
}

void Stm32f0Adc::on_event(Time t) {
    switch (state_) {
    case State::calibrating:
        state_ = State::off;
        dr_ = CALFACT.put(0, silicon_.calibration_factor);
        break;
    case State::powering_up:
        state_ = State::ready;
        isr_ |= ADRDY.bit();
        break;
    case State::ready:
        if (converting_ && !sampled_ && t < end_at_) {
            sampled_ = true;
            isr_ |= EOSMP.bit();
            sched_.at(event_, end_at_);
        } else if (converting_) {
            end_conversion(t);
        }
        break;
    case State::off: break;
    }
    update_irq();
}

void Stm32f0Adc::update_irq() { drive_irq((kIsr.read(isr_) & kIer.read(ier_)) != 0); }  // a flag's enable shares its bit

void Stm32f0Adc::external_trigger(unsigned trg, Time t) {
    if (listens_to(trg)) start(t);
}

bool Stm32f0Adc::listens_to(unsigned trg) const {
    return state_ == State::ready && adstart_ && EXTEN.get(cfgr1_) != 0 && EXTSEL.get(cfgr1_) == trg;
}

uint32_t Stm32f0Adc::peek(uint32_t offset, Time now) {
    switch (offset) {
    case ISR: return kIsr.read(isr_ | EOSMP.put(0, converting_ && now >= sample_at_));
    case IER: return kIer.read(ier_);
    case CR:
        return kCr.read(ADEN.put(0, state_ == State::powering_up || state_ == State::ready) | ADSTART.put(0, adstart_) |
                        ADCAL.put(0, state_ == State::calibrating));
    case CFGR1: return kCfgr1.read(cfgr1_);
    case CFGR2: return kCfgr2.read(cfgr2_);
    case SMPR: return kSmpr.read(smpr_);
    case TR: return kTr.read(tr_);
    case CHSELR: return kChselr.read(chselr_);
    case DR: return kDr.read(dr_);
    case CCR: return kCcr.read(ccr_);
    default: return 0;
    }
}

uint32_t Stm32f0Adc::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case ISR:
        if (converting_ && now >= sample_at_) isr_ |= EOSMP.bit();  // settled here when no interrupt wants it
        return kIsr.read(isr_);
    case DR: {
        const uint32_t v = kDr.read(dr_);
        isr_ &= ~EOC.bit();  // 13.12.1: reading DR clears EOC
        dma_pending_ = false;
        if (wait_dr_) {
            wait_dr_ = false;
            start(now);
        }
        update_irq();
        return v;
    }
    case IER: case CR: case CFGR1: case CFGR2: case SMPR: case TR: case CHSELR: case CCR: return peek(offset, now);
    default: break;
    }
    report(now, offset, "ADC read of reserved offset");
    return 0;
}

void Stm32f0Adc::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    const auto idle = [&](const char *reg) {  // 13.12: written only while no conversion is ongoing
        if (!adstart_) return true;
        report(now, offset, std::string("ADC_") + reg + " written while ADSTART = 1: ignored (RM0091 13.12)");
        return false;
    };
    switch (offset) {
    case ISR:
        isr_ = kIsr.write(isr_, v);
        if (OVR.on(v) && EOC.on(isr_) && DMAEN.on(cfgr1_) && !dma_done_) dma_pending_ = true;
        update_irq();
        return;
    case IER: ier_ = kIer.write(ier_, v); update_irq(); return;
    case CR: {
        const bool enabled = state_ == State::powering_up || state_ == State::ready;
        if (ADCAL.on(v)) {
            if (state_ != State::off) {
                report(now, offset, "ADCAL set while the ADC is enabled or calibrating (RM0091 13.4.1: ADEN must be 0)");
            } else {
                const Time t = cycles(silicon_.calibration_cycles);
                if (t == kNever) report(now, offset, "ADC calibration with no ADC clock running: ADCAL stays set");
                else sched_.at(event_, now + t);
                state_ = State::calibrating;
            }
        }
        if (ADEN.on(v) && !enabled && state_ != State::calibrating) {
            if (adc_hz() == 0) report(now, offset, "ADEN set with no ADC clock running: ADRDY will not rise");
            else sched_.at(event_, now + silicon_.power_up);
            state_ = State::powering_up;
        } else if (ADEN.on(v) && state_ == State::calibrating) {
            report(now, offset, "ADEN set during calibration (RM0091 13.4.2: only when ADCAL = 0)");
        }
        if (ADSTART.on(v)) {
            if (state_ != State::ready || ADDIS.on(v)) {
                report(now, offset, "ADSTART set before ADRDY (RM0091 13.4.2): ignored");
            } else if (!adstart_) {
                if (DISCEN.on(cfgr1_) && CONT.on(cfgr1_))
                    report(now, CFGR1, "ADC started with both DISCEN and CONT set, which RM0091 13.12.4 forbids");
                adstart_ = true;
                dma_done_ = false;
                if (EXTEN.get(cfgr1_) == 0) start(now);
            }
        }
        if (ADSTP.on(v) && adstart_) stop(now);  // 13.5.3: the conversion is abandoned, ADSTART clears
        if (ADDIS.on(v)) {
            if (!enabled || adstart_) {
                report(now, offset, "ADDIS set while the ADC is off or converting (RM0091 13.4.3: ADSTART must be 0)");
            } else {
                stop(now);
                state_ = State::off;
            }
        }
        update_irq();
        if (v & (ADSTART.bit() | ADSTP.bit() | ADDIS.bit())) listening_changed(now);
        return;
    }
    case CFGR1:
        if (!idle("CFGR1")) return;
        if (kCfgr1.reserved_ones(v)) report(now, offset, "ADC_CFGR1 reserved bits written");
        if (EXTEN.get(v) != 0 && EXTSEL.get(v) > 4) report(now, offset, "ADC_CFGR1 EXTSEL TRG5-TRG7 are reserved (RM0091 13.6.1, external triggers)");
        cfgr1_ = kCfgr1.write(cfgr1_, v);
        dma_done_ = false;
        listening_changed(now);
        return;
    case CFGR2:
        if (state_ != State::off) {
            report(now, offset, "ADC_CFGR2 written while ADEN = 1: ignored (RM0091 13.12.5)");
            return;
        }
        if (CKMODE.get(v) == 3) report(now, offset, "ADC_CFGR2 CKMODE = 11 is reserved");
        cfgr2_ = kCfgr2.write(cfgr2_, v);
        return;
    case SMPR: if (idle("SMPR")) smpr_ = kSmpr.write(smpr_, v); return;
    case TR: if (idle("TR")) tr_ = kTr.write(tr_, v); return;
    case CHSELR: if (idle("CHSELR")) chselr_ = kChselr.write(chselr_, v); return;
    case CCR: if (idle("CCR")) ccr_ = kCcr.write(ccr_, v); return;
    case DR: report(now, offset, "ADC_DR is read-only"); return;
    default: break;
    }
    report(now, offset, "ADC write of reserved offset");
}

}  // namespace hil
