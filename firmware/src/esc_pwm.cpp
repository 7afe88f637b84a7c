// SPDX-License-Identifier: MIT
// ESC PWM and control-period clock on TIM1, TIM2 or TIM3: RM0091 §18.3 (TIM2/TIM3
// functional description), §17.3 (TIM1: the same, plus the main output enable), §18.4, §17.4.
// With DShot ESCs (esc_dshot.hpp) the period clock is TIM7 (§21, the same counter registers)
// and its update starts the DShot frame written since the last one.
#include "esc_pwm.hpp"

#include "board.hpp"
#include "cortex_m.hpp"
#include "esc_dshot.hpp"
#include "regs/tim.hpp"

namespace esc_pwm {
namespace {

using tim::Ccer;
using tim::Ccmr;
using tim::Cr1;
using tim::Dier;
using tim::Sr;

constexpr uint32_t kPrescaler = board::kTimerClockHz / kTickHz - 1u;  // PSC = 47
constexpr uint32_t kAutoReload = kTickHz / kPwmHz - 1u;              // ARR = 2499
static_assert(kPrescaler == 47 && kAutoReload == 2499, "bench contract: PSC 47, ARR 2499");
static_assert(kPulseMax_us <= kAutoReload, "a full ESC pulse fits in one PWM frame");
static_assert(board::kEscCount == kChannels, "one ESC on each timer channel");

constexpr bool kAdvancedTimer = board::kPeriodTimer == 1;  // TIM1: BDTR, two more status flags
// TIM7 has UIF alone (§21.4.4): the other bits are reserved, so 0 is written, clearing UIF.
constexpr bool kBasicTimer = board::kPeriodTimer == 7;
constexpr reg::Bits<Sr> kAllFlags = kBasicTimer ? Sr::UIF : kAdvancedTimer ? Sr::kAllFlagsAdvanced : Sr::kAllFlags;

tim::Registers &timer() { return tim::regs(board::kPeriodTimer); }

// PWM mode 1 with preload for both channels of one CCMR register.
constexpr reg::Bits<Ccmr> kPwmPreloadBothChannels = Ccmr::CC1S::of(Ccmr::kCcOutput) |
                                                     Ccmr::OC1M::of(Ccmr::kOcPwmMode1) | Ccmr::OC1PE |
                                                     Ccmr::CC2S::of(Ccmr::kCcOutput) |
                                                     Ccmr::OC2M::of(Ccmr::kOcPwmMode1) | Ccmr::OC2PE;

volatile uint32_t g_updates = 0;
volatile bool g_started = false;
volatile bool g_due = false;
volatile bool g_running = false;
volatile uint16_t g_overruns = 0;
volatile uint32_t g_period_update = 0;  // g_updates when the current period was signalled

uint16_t clamp_pulse(uint16_t us) {
    if (us < kPulseMin_us) return kPulseMin_us;
    if (us > kPulseMax_us) return kPulseMax_us;
    return us;
}

}  // namespace

void init(uint16_t safe_pulse_us) {
    auto &t = timer();
    t.psc.write(tim::Psc::PSC::of(kPrescaler));
    t.arr.write(tim::Arr::ARR::of(kAutoReload));
    if constexpr (!board::kEscDshot) {
        for (unsigned ch = 0; ch < kChannels; ++ch) t.ccr[ch].write(tim::Ccr::CCR::of(clamp_pulse(safe_pulse_us)));
        t.ccmr1.write(kPwmPreloadBothChannels);  // CH1, CH2
        t.ccmr2.write(kPwmPreloadBothChannels);  // CH3, CH4
    } else {
        (void)safe_pulse_us;
        esc_dshot::init();  // the ESCs see DShot 0 (disarmed) at each update from here on
    }
    t.cr1.write(Cr1::ARPE);                  // edge-aligned, up-counting, ARR preloaded
    // UG loads PSC, ARR and CCRx into their shadow registers (RM0091 §18.3.1); the
    // update flag it raises is cleared before the interrupt is enabled.
    t.egr.write(tim::Egr::UG);
    t.sr.write(kAllFlags & ~Sr::UIF);
    if constexpr (!board::kEscDshot) t.ccer.write(Ccer::CC1E | Ccer::CC2E | Ccer::CC3E | Ccer::CC4E);  // active high
    // TIM1's outputs also need MOE (RM0091 §17.4.18); OSSR = OSSI = 0, no break, no dead time.
    if constexpr (kAdvancedTimer) t.bdtr.write(tim::Bdtr::MOE);
    t.dier.write(Dier::UIE);
    t.cr1.write(Cr1::ARPE | Cr1::CEN);
}

void write_pulses(const uint16_t pulse_us[kChannels]) {
    auto &t = timer();
    for (unsigned esc = 0; esc < kChannels; ++esc)
        t.ccr[board::esc_channel_index(esc)].write(tim::Ccr::CCR::of(clamp_pulse(pulse_us[esc])));
}

void start_periods() { g_started = true; }
bool period_due() { return g_due; }

void begin_period() {
    // Running is raised before due is dropped, so the ISR never sees the period as free.
    g_running = true;
    g_due = false;
}

void end_period() { g_running = false; }
uint16_t overrun_count() { return g_overruns; }
uint32_t update_count() { return g_updates; }

uint32_t period_elapsed_us() {
    auto &t = timer();
    cortex::CriticalSection lock;  // the update ISR must not run between the reads
    uint32_t cnt = tim::Cnt::CNT::get(t.cnt.read());
    uint32_t updates = g_updates;
    if (t.sr.read().any(Sr::UIF)) {  // wrapped, ISR not yet run: count that update too
        cnt = tim::Cnt::CNT::get(t.cnt.read());
        ++updates;
    }
    return (updates - g_period_update) * (kAutoReload + 1u) + cnt;
}

}  // namespace esc_pwm

extern "C" void EscTimer_IRQHandler() {
    using namespace esc_pwm;
    auto &t = timer();
    if (!t.sr.read().any(Sr::UIF)) return;
    t.sr.write(kAllFlags & ~Sr::UIF);  // rc_w0: clears UIF only
    if constexpr (board::kEscDshot) esc_dshot::on_update();
    const uint32_t updates = g_updates + 1u;
    g_updates = updates;
    if (!g_started || updates % kUpdatesPerPeriod != 0u) return;
    if ((g_due || g_running) && g_overruns != UINT16_MAX) g_overruns = static_cast<uint16_t>(g_overruns + 1u);
    g_period_update = updates;
    g_due = true;
}
