// SPDX-License-Identifier: MIT
// DShot on the ESC timer and its update DMA (esc_dshot.hpp): RM0091 §18.3.9, §18.3.17 and
// §17.3.19 (DMA burst), §18.4.19-18.4.20 (DCR, DMAR), §10.6 (DMA channel registers),
// table 30 (TIM1_UP channel 5, TIM2_UP 2, TIM3_UP 3), §9.1.1 (I2C1_DMA_RMP).
#include "esc_dshot.hpp"

#include <stddef.h>

#include "cortex_m.hpp"
#include "regs/dma.hpp"
#include "regs/syscfg.hpp"
#include "regs/tim.hpp"

namespace esc_dshot {
namespace {

using tim::Ccer;
using tim::Ccmr;
using tim::Cr1;
using tim::Dier;
using tim::Sr;

constexpr unsigned kDmaChannel = board::dma_channel::kEscUpdate;
constexpr bool kAdvancedTimer = board::kEscTimer == 1;  // TIM1: the outputs need BDTR MOE
// The burst: DBA = CCR1 (word 13 from CR1), DBL + 1 = 4 transfers, CCR1..CCR4 in turn.
constexpr uint32_t kBurstBase = offsetof(tim::Registers, ccr) / 4u;
static_assert(kBurstBase == 13, "RM0091 §18.4.19: CCR1 is DBA 01101");
constexpr reg::Bits<tim::Dcr> kBurst = tim::Dcr::DBA::of(kBurstBase) | tim::Dcr::DBL::of(kChannels - 1u);
// Memory to DMAR, half-words both sides, the memory address stepping (RM0091 §10.6.3).
constexpr uint32_t kHalfWord = 0b01;
constexpr reg::Bits<dma::Ccr> kDmaConfig = dma::Ccr::DIR | dma::Ccr::MINC | dma::Ccr::PSIZE::of(kHalfWord) |
                                             dma::Ccr::MSIZE::of(kHalfWord);
constexpr reg::Bits<Ccmr> kPwmPreloadBothChannels = Ccmr::CC1S::of(Ccmr::kCcOutput) |
                                                     Ccmr::OC1M::of(Ccmr::kOcPwmMode1) | Ccmr::OC1PE |
                                                     Ccmr::CC2S::of(Ccmr::kCcOutput) |
                                                     Ccmr::OC2M::of(Ccmr::kOcPwmMode1) | Ccmr::OC2PE;

// CCR1..CCR4 for each bit of the frame, then the gap's zeros (never written: the line low).
uint16_t g_slots[kSlots][kChannels];
volatile uint16_t g_next[kChannels];
volatile bool g_pending = false;  // g_next written since the last frame went out
volatile bool g_written = false;  // written at least once (before: the disarmed frame each update)

tim::Registers &timer() { return tim::regs(board::kEscTimer); }
dma::Channel &channel() { return dma::dma1().ch[kDmaChannel - 1u]; }

void encode(const volatile uint16_t value[kChannels]) {
    for (unsigned esc = 0; esc < kChannels; ++esc) {
        const uint16_t f = frame(value[esc], false);
        const unsigned ch = board::esc_channel_index(esc);
        for (unsigned bit = 0; bit < kFrameBits; ++bit)
            g_slots[bit][ch] = ((f >> (kFrameBits - 1u - bit)) & 1u) ? kOneTicks : kZeroTicks;
    }
}

// The DMA serves the request the last update left pending at once (slot 0 into the CCR
// preloads), then one burst at each update: slot n reaches the pins one bit after it is written.
void start_frame() {
    auto &ch = channel();
    // A frame lasts 18 bits (60 us at DShot300), the updates are 2.5 ms apart: a frame still
    // running here would be a fault of this driver, and it is left to finish.
    if (ch.ccr.read().any(dma::Ccr::EN) && dma::Cndtr::NDT::get(ch.cndtr.read()) != 0u) return;
    ch.ccr.write(reg::Bits<dma::Ccr>());  // EN = 0 before reprogramming (RM0091 §10.6.3)
    ch.cpar.write(reg::Bits<dma::Cpar>(static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&timer().dmar))));
    ch.cmar.write(reg::Bits<dma::Cmar>(static_cast<uint32_t>(reinterpret_cast<uintptr_t>(g_slots))));
    ch.cndtr.write(dma::Cndtr::NDT::of(kSlots * kChannels));
    ch.ccr.write(kDmaConfig | dma::Ccr::EN);
}

}  // namespace

uint16_t value_from_pulse(uint16_t pulse_us, bool armed, float min_us, float max_us) {
    if (!armed) return kDisarmed;
    const float span = max_us - min_us;
    float f = span > 0.0f ? (static_cast<float>(pulse_us) - min_us) / span : 0.0f;
    if (!(f > 0.0f)) f = 0.0f;  // NaN too
    if (f > 1.0f) f = 1.0f;
    return static_cast<uint16_t>(kThrottleMin + static_cast<uint16_t>(f * static_cast<float>(kThrottleMax - kThrottleMin) + 0.5f));
}

void init() {
    if constexpr (board::dma_channel::kI2c1Remapped) syscfg::regs().cfgr1.set(syscfg::Cfgr1::I2C1_DMA_RMP);
    const uint16_t disarmed[kChannels] = {kDisarmed, kDisarmed, kDisarmed, kDisarmed};
    encode(disarmed);
    auto &t = timer();
    t.psc.write(tim::Psc::PSC::of(0));
    t.arr.write(tim::Arr::ARR::of(kBitTicks - 1u));
    for (unsigned ch = 0; ch < kChannels; ++ch) t.ccr[ch].write(tim::Ccr::CCR::of(0));  // the line low
    t.ccmr1.write(kPwmPreloadBothChannels);
    t.ccmr2.write(kPwmPreloadBothChannels);
    t.cr1.write(Cr1::ARPE);
    t.dcr.write(kBurst);
    t.egr.write(tim::Egr::UG);  // loads PSC, ARR and the CCRs (RM0091 §18.3.1)
    t.sr.write(reg::Bits<Sr>());  // rc_w0: the flags UG raised
    t.ccer.write(Ccer::CC1E | Ccer::CC2E | Ccer::CC3E | Ccer::CC4E);
    if constexpr (kAdvancedTimer) t.bdtr.write(tim::Bdtr::MOE);
    t.dier.write(Dier::UDE);  // no interrupt: the DMA takes each update
    t.cr1.write(Cr1::ARPE | Cr1::CEN);
}

void write(const uint16_t value[kChannels]) {
    cortex::CriticalSection lock;  // the period clock's update must not see half a frame
    for (unsigned esc = 0; esc < kChannels; ++esc) g_next[esc] = value[esc];
    g_pending = true;
    g_written = true;
}

void on_update() {
    if (g_written && !g_pending) return;
    if (g_pending) {
        encode(g_next);
        g_pending = false;
    }
    start_frame();
}

}  // namespace esc_dshot
