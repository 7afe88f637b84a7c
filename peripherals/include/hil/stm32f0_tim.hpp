// SPDX-License-Identifier: MIT
// STM32F0 general-purpose timer (TIM2/TIM3 layout), edge-aligned up-counting
// with PWM outputs. RM0091 section 18.
#pragma once
#include <array>

#include "hil/periph.hpp"

namespace hil {

namespace tim {
enum Offset : uint32_t {
    CR1 = 0x00, CR2 = 0x04, SMCR = 0x08, DIER = 0x0C, SR = 0x10, EGR = 0x14, CCMR1 = 0x18, CCMR2 = 0x1C,
    CCER = 0x20, CNT = 0x24, PSC = 0x28, ARR = 0x2C, RCR = 0x30, CCR1 = 0x34, CCR2 = 0x38, CCR3 = 0x3C,
    CCR4 = 0x40, BDTR = 0x44, DCR = 0x48, DMAR = 0x4C,
};
// TIMx_CR1 (18.4.1)
constexpr Field CEN{0}, UDIS{1}, URS{2}, OPM{3}, DIR{4}, CMS{5, 2}, ARPE{7}, CKD{8, 2};
// TIMx_DIER (18.4.4), TIMx_SR (18.4.5), TIMx_EGR (18.4.6): bit 0 update, bits 1..4 channels
constexpr Field UIE{0}, UDE{8}, UIF{0}, UG{0};
// TIMx_CCMRx output-compare fields for the first channel of the pair (+8 bits for the second)
constexpr Field CCS{0, 2}, OCFE{2}, OCPE{3}, OCM{4, 3}, OCCE{7};
// TIMx_CCER per channel (+4 bits per channel)
constexpr Field CCE{0}, CCP{1}, CCNP{3};
enum OcMode : uint32_t { kFrozen = 0, kActiveOnMatch = 1, kInactiveOnMatch = 2, kToggle = 3,
                         kForceInactive = 4, kForceActive = 5, kPwm1 = 6, kPwm2 = 7 };
}  // namespace tim

// The waveform a channel puts on its pin: what a logic analyser measures.
struct PwmWave {
    double period_s = 0;  // 0: no signal (counter stopped or output disabled)
    double high_s = 0;    // time the pin is high in each period
    bool operator==(const PwmWave &o) const { return period_s == o.period_s && high_s == o.high_s; }
    bool operator!=(const PwmWave &o) const { return !(*this == o); }
};

class Stm32f0Tim : public TimedBlock {
public:
    Stm32f0Tim(const char *name, EventSink &sink, Scheduler &sched, IrqFn irq, std::function<uint64_t()> kernel_hz);
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    // The kernel clock is about to change: settle at the old rate, then rebase.
    void clock_changed(Time now);
    PwmWave wave(unsigned ch) const { return wave_[ch]; }

    // Bench observers (pins and bus as a logic analyser sees them).
    std::function<void(Time, unsigned ch, PwmWave)> on_wave;  // a channel's waveform changed
    std::function<void(Time, unsigned ch)> on_compare_write;  // software wrote CCRx
    std::function<void(Time)> on_compare_load;                // an update event loaded written CCRx

private:
    uint64_t cycles_at(Time t) const;
    Time time_of(uint64_t cycle) const;
    uint32_t counter(Time now) const;
    uint64_t update_cycle() const;
    void advance(Time now);
    void update_event(Time t, uint64_t cycle, bool from_software);
    void rebase(Time now, uint32_t cnt);
    void publish(Time t);
    bool preload(unsigned ch) const;
    uint32_t ccmr_field(unsigned ch, Field f) const;
    void on_event(Time t) override;
    void update_irq();
    void schedule();

    uint32_t cr1_ = 0, cr2_ = 0, smcr_ = 0, dier_ = 0, sr_ = 0, ccmr_[2] = {0, 0}, ccer_ = 0;
    uint32_t psc_ = 0, psc_active_ = 0, arr_ = 0, arr_active_ = 0;
    std::array<uint32_t, 4> ccr_{}, ccr_active_{};
    bool compare_written_ = false;
    // Counting: kernel clock `hz_` since `epoch_`; the counter was `base_cnt_` at cycle `base_cycle_`.
    Time epoch_ = 0;
    uint64_t hz_ = 0;
    uint64_t base_cycle_ = 0;
    uint32_t base_cnt_ = 0;
    uint32_t stopped_cnt_ = 0;
    std::array<PwmWave, 4> wave_{};
};

}  // namespace hil
