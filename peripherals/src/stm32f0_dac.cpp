// SPDX-License-Identifier: MIT
// STM32F0 DAC: the data holding registers in their 12-bit right, 12-bit left and 8-bit
// formats (single and dual), DHR to DOR at once or on the selected trigger (a timer's
// TRGO, EXTI line 9, software), the noise (LFSR) and triangle generators, DMA requests
// per trigger with the underrun flag and interrupt, and the output voltage on the pin
// with or without the output buffer. RM0091 section 14 (14.5 functional description,
// 14.6 DMA, 14.10 registers).
#include "hil/stm32f0_dac.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace hil {
using namespace dac;

namespace {
constexpr uint32_t kFull = 0xFFFu;
constexpr uint32_t kLfsrReset = 0xAAAu;  // 14.5.5: the LFSR's preload
}  // namespace

Stm32f0Dac::Stm32f0Dac(EventSink &sink, IrqFn irq, std::function<double()> vdda)
    : sink_(sink), irq_(std::move(irq)), vdda_(std::move(vdda)) {
    reset(0);
}

void Stm32f0Dac::reset(Time now) {
    cr_ = kCr.reset();
    sr_ = kSr.reset();
    dhr_ = dor_ = triangle_ = {};
    lfsr_ = {kLfsrReset, kLfsrReset};
    triangle_down_ = dma_pending_ = {};
    update_irq();
    if (on_listening_changed) on_listening_changed(now);
}

double Stm32f0Dac::output_v(unsigned ch) const {
    if (!EN.on(channel_cr(ch))) return std::nan("");
    const double vdda = vdda_();
    const double v = vdda * dor_[ch] / 4096.0;  // 14.5.4: DACoutput = VDDA x DOR / 4096
    if (BOFF.on(channel_cr(ch))) return v;
    return std::fmin(std::fmax(v, kBufferHeadroomV), vdda - kBufferHeadroomV);  // the buffer's swing
}

// 14.5.5 noise: a 12-bit LFSR on X^12 + X^6 + X^4 + X + 1, stepped at each trigger, kept from
// locking at zero; MAMP unmasks its bits [MAMP:0], added to DHR without overflow. 14.5.6
// triangle: a counter up to 2^(MAMP+1) - 1 and back down, added the same way. The LFSR's bit
// order is the model's: the sequence is a maximal one of that polynomial, not ST's bit for bit.
void Stm32f0Dac::load(unsigned ch, Time t) {
    const uint32_t c = channel_cr(ch);
    const uint32_t mask = (2u << MAMP.get(c)) - 1u;
    uint32_t add = 0;
    switch (WAVE.get(c)) {
    case kNoise: {
        uint32_t &r = lfsr_[ch];
        const uint32_t bit = ((r >> 11) ^ (r >> 5) ^ (r >> 3) ^ r) & 1u;
        r = ((r << 1) | bit) & kFull;
        if (r == 0) r = 1;
        add = r & mask;
        break;
    }
    case kTriangle: {
        uint32_t &k = triangle_[ch];
        if (!triangle_down_[ch] && k >= mask) triangle_down_[ch] = true;
        else if (triangle_down_[ch] && k == 0) triangle_down_[ch] = false;
        k = triangle_down_[ch] ? k - 1 : k + 1;
        add = k;
        break;
    }
    default: break;
    }
    const uint32_t v = std::min(dhr_[ch] + add, kFull);
    if (v == dor_[ch]) return;
    dor_[ch] = v;
    if (on_output && EN.on(c)) on_output(t, ch, output_v(ch));
    if (sink_.recording()) sink_.event(t, "dac", "ch" + std::to_string(ch + 1) + " DOR " + std::to_string(v));
}

void Stm32f0Dac::trigger(unsigned ch, Time t) {
    const uint32_t c = channel_cr(ch);
    if (!EN.on(c) || !TEN.on(c)) return;
    if (DMAEN.on(c)) {
        if (dma_pending_[ch]) {  // 14.6: the previous request was not acknowledged: underrun
            sr_ |= chan(DMAUDR, ch).bit();
            sink_.event(t, "dac_underrun", "ch" + std::to_string(ch + 1));
            update_irq();
        } else if (!chan(DMAUDR, ch).on(sr_)) {
            dma_pending_[ch] = true;
        }
    }
    load(ch, t);
}

void Stm32f0Dac::external_trigger(unsigned trg, Time t) {
    for (unsigned ch = 0; ch < 2; ++ch)
        if (TSEL.get(channel_cr(ch)) == trg) trigger(ch, t);
}

bool Stm32f0Dac::listens_to(unsigned trg) const {
    for (unsigned ch = 0; ch < 2; ++ch) {
        const uint32_t c = channel_cr(ch);
        if (EN.on(c) && TEN.on(c) && TSEL.get(c) == trg) return true;
    }
    return false;
}

void Stm32f0Dac::set_dhr(unsigned ch, uint32_t v12, Time t) {
    dhr_[ch] = v12 & kFull;
    if (!TEN.on(channel_cr(ch))) load(ch, t);  // 14.5.2: without a trigger DOR follows one APB cycle later
}

void Stm32f0Dac::update_irq() {
    bool level = false;
    for (unsigned ch = 0; ch < 2; ++ch) level = level || (chan(DMAUDR, ch).on(sr_) && DMAUDRIE.on(channel_cr(ch)));
    if (level == irq_level_) return;
    irq_level_ = level;
    irq_(level);
}

uint32_t Stm32f0Dac::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case CR: return kCr.read(cr_);
    case SWTRIGR: return kSwtrigr.read(0);  // 14.10.2: cleared by hardware once DHR is loaded
    case DHR12R1: return kDhr12r1.read(DHR12R.put(0, dhr_[0]));
    case DHR12L1: return kDhr12l1.read(DHR12L.put(0, dhr_[0]));
    case DHR8R1: return kDhr8r1.read(DHR8R.put(0, dhr_[0] >> 4));
    case DHR12R2: return kDhr12r2.read(DHR12R.put(0, dhr_[1]));
    case DHR12L2: return kDhr12l2.read(DHR12L.put(0, dhr_[1]));
    case DHR8R2: return kDhr8r2.read(DHR8R.put(0, dhr_[1] >> 4));
    case DHR12RD: return kDhr12rd.read(DHR12R.put(0, dhr_[0]) | chan(DHR12R, 1).put(0, dhr_[1]));
    case DHR12LD: return kDhr12ld.read(DHR12L.put(0, dhr_[0]) | chan(DHR12L, 1).put(0, dhr_[1]));
    case DHR8RD: return kDhr8rd.read(DHR8R.put(0, dhr_[0] >> 4) | DHR8RD_2.put(0, dhr_[1] >> 4));
    case DOR1: return kDor1.read(dor_[0]);
    case DOR2: return kDor2.read(dor_[1]);
    case SR: return kSr.read(sr_);
    default: break;
    }
    sink_.guest_error(now, offset, "DAC read of reserved offset");
    return 0;
}

void Stm32f0Dac::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    switch (offset) {
    case CR: {
        const uint32_t old = cr_;
        cr_ = kCr.write(cr_, v);
        for (unsigned ch = 0; ch < 2; ++ch) {
            const uint32_t c = channel_cr(ch);
            if (WAVE.get(c) == 3) sink_.guest_error(now, offset, "DAC_CR WAVE" + std::to_string(ch + 1) + " = 11 is reserved");
            if (WAVE.get(c) != kNoWave && !TEN.on(c))
                sink_.guest_error(now, offset, "DAC wave generation without TEN" + std::to_string(ch + 1) + " (RM0091 14.5.5-14.5.6)");
            if (TSEL.get(c) == 5 && TEN.on(c)) sink_.guest_error(now, offset, "DAC_CR TSEL" + std::to_string(ch + 1) + " = 101 is reserved");
            if (TSEL.get(c) == 6 && TEN.on(c) && EN.on(c))
                sink_.unmodelled(now, offset, "DAC trigger on EXTI line 9 (TSEL" + std::to_string(ch + 1) + " = 110) not modelled");
            const bool was = EN.on(kCrChannels[ch].get(old));
            if (EN.on(c) != was && on_output) on_output(now, ch, output_v(ch));
        }
        update_irq();
        if (on_listening_changed) on_listening_changed(now);
        return;
    }
    case SWTRIGR:
        for (unsigned ch = 0; ch < 2; ++ch)
            if (kSwtrigrFields[ch].on(v) && TSEL.get(channel_cr(ch)) == kSoftwareTrigger) trigger(ch, now);
        return;
    case DHR12R1: set_dhr(0, DHR12R.get(v), now); return;
    case DHR12L1: set_dhr(0, DHR12L.get(v), now); return;
    case DHR8R1: set_dhr(0, DHR8R.get(v) << 4, now); return;
    case DHR12R2: set_dhr(1, DHR12R.get(v), now); return;
    case DHR12L2: set_dhr(1, DHR12L.get(v), now); return;
    case DHR8R2: set_dhr(1, DHR8R.get(v) << 4, now); return;
    case DHR12RD: set_dhr(0, DHR12R.get(v), now); set_dhr(1, chan(DHR12R, 1).get(v), now); return;
    case DHR12LD: set_dhr(0, DHR12L.get(v), now); set_dhr(1, chan(DHR12L, 1).get(v), now); return;
    case DHR8RD: set_dhr(0, DHR8R.get(v) << 4, now); set_dhr(1, DHR8RD_2.get(v) << 4, now); return;
    case SR:
        sr_ = kSr.write(sr_, v);
        update_irq();
        return;
    case DOR1: case DOR2: sink_.guest_error(now, offset, "DAC_DORx is read-only"); return;
    default: break;
    }
    sink_.guest_error(now, offset, "DAC write of reserved offset");
}

}  // namespace hil
