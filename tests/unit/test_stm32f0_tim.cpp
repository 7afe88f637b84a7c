// SPDX-License-Identifier: MIT
// The STM32F0 timers per RM0091 17-20: TIM3's PWM mode 1 pulse = CCR/(ARR+1) of the
// period at the pin, preloaded CCR changes at the next update event; down and
// centre-aligned counting, the repetition counter, one-pulse mode, compare flags,
// interrupts and DMA requests, output-compare modes, and the instance shapes
// (TIM1's MOE and dead time, TIM14's single channel, TIM2's 32-bit counter).
#include <gtest/gtest.h>

#include "hil/stm32f0_tim.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::tim;

namespace {
struct TimTest : ::testing::Test {
    TestSink sink;
    Scheduler sched;
    bool irq = false;
    uint64_t hz = 48'000'000;
    Stm32f0Tim tim{"TIM3", sink, sched, [this](bool l) { irq = l; }, [this] { return hz; }};
    std::vector<std::pair<Time, PwmWave>> ch1;
    void SetUp() override {
        tim.on_wave = [this](Time t, unsigned ch, PwmWave w) { if (ch == 0) ch1.push_back({t, w}); };
    }
    void start_pwm(uint32_t ccr1) {
        tim.write(PSC, 4, 47, 0);     // 1 MHz tick
        tim.write(ARR, 4, 2499, 0);   // 2.5 ms period
        tim.write(CCMR1, 4, OCM.put(0, kPwm1) | OCPE.bit(), 0);
        tim.write(CCR1, 4, ccr1, 0);
        tim.write(CCER, 4, CCE.bit(), 0);
        tim.write(CR1, 4, ARPE.bit(), 0);
        tim.write(EGR, 4, UG.bit(), 0);
        tim.write(CR1, 4, ARPE.bit() | CEN.bit(), 0);
    }
};
}  // namespace

TEST_F(TimTest, PwmPulseIsCcrTicksOfThePeriod) {
    start_pwm(1500);
    const PwmWave w = tim.wave(0);
    EXPECT_NEAR(w.period_s, 2500e-6, 1e-12);
    EXPECT_NEAR(w.high_s, 1500e-6, 1e-12);
}

TEST_F(TimTest, PreloadedCcrTakesEffectAtNextUpdate) {
    start_pwm(1000);
    ch1.clear();
    tim.write(CCR1, 4, 1800, 1'000'000);  // mid-period
    EXPECT_NEAR(tim.wave(0).high_s, 1000e-6, 1e-12) << "preloaded CCR applied before the update event";
    sched.run_due(2'499'999);
    EXPECT_TRUE(ch1.empty());
    sched.run_due(2'500'000);
    ASSERT_EQ(ch1.size(), 1u);
    EXPECT_EQ(ch1[0].first, 2'500'000) << "update event not at (PSC+1)(ARR+1)/f";
    EXPECT_NEAR(ch1[0].second.high_s, 1800e-6, 1e-12);
}

TEST_F(TimTest, UpdateInterruptAndCounter) {
    start_pwm(1000);
    tim.write(DIER, 4, UIE.bit(), 0);
    EXPECT_EQ(tim.read(CNT, 4, 1'234'567), 1234u);
    sched.run_due(2'500'000);
    EXPECT_TRUE(irq);
    EXPECT_TRUE(UIF.on(tim.read(SR, 4, 2'500'000)));
    tim.write(SR, 4, ~UIF.bit(), 2'500'100);  // rc_w0
    EXPECT_FALSE(irq);
}

TEST_F(TimTest, FasterClockCountsFaster) {
    start_pwm(1000);
    hz = 24'000'000;  // e.g. the PLL reprogrammed to half speed
    tim.clock_changed(0);
    EXPECT_NEAR(tim.wave(0).period_s, 5000e-6, 1e-12);
}

// ---- The other counting modes, compare events and the instance shapes (RM0091 17-20) ----

namespace {
// One timer of a given shape, its IRQ line and a 48 MHz kernel clock.
struct Rig {
    TestSink sink;
    Scheduler sched;
    bool irq = false;
    uint64_t hz = 48'000'000;
    Stm32f0Tim tim;
    std::vector<std::pair<Time, PwmWave>> ch1;
    Rig(const char *name, const Shape &shape)
        : tim{name, sink, sched, [this](bool l) { irq = l; }, [this] { return hz; }, shape} {
        tim.on_wave = [this](Time t, unsigned ch, PwmWave w) { if (ch == 0) ch1.push_back({t, w}); };
    }
    uint32_t rd(uint32_t offset, Time t) { return tim.read(offset, 4, t); }
    void wr(uint32_t offset, uint32_t v, Time t) { tim.write(offset, 4, v, t); }
    // 1 us ticks (PSC = 47), ARR and CR1 (without CEN) loaded by UG, flags cleared: all at t = 0.
    void one_mhz(uint32_t arr, uint32_t cr1) {
        wr(PSC, 47, 0);
        wr(ARR, arr, 0);
        wr(CR1, cr1, 0);
        wr(EGR, UG.bit(), 0);
        wr(SR, 0, 0);
    }
    std::string errors() const {
        std::string s;
        for (const auto &e : sink.errors) s += "\n  " + e;
        return s.empty() ? " (none)" : s;
    }
};
}  // namespace

TEST(TimCounting, DownCountingDecreasesAndUnderflowSetsUif) {
    // RM0091 18.3.2: counting down from ARR to 0, then an underflow update event and ARR again.
    Rig r("TIM3", kTim3Shape);
    r.one_mhz(999, DIR.bit());
    r.wr(DIER, UIE.bit(), 0);
    r.wr(CR1, DIR.bit() | CEN.bit(), 0);
    EXPECT_EQ(r.rd(CNT, 100'000), 899u);
    EXPECT_EQ(r.rd(CNT, 500'000), 499u);
    r.sched.run_due(999'999);
    EXPECT_FALSE(r.irq) << "update before the counter passed 0";
    EXPECT_FALSE(UIF.on(r.rd(SR, 999'999)));
    r.sched.run_due(1'000'000);
    EXPECT_TRUE(r.irq) << "no update interrupt at the underflow, (ARR+1)/f = 1 ms";
    EXPECT_TRUE(UIF.on(r.rd(SR, 1'000'000)));
    EXPECT_EQ(r.rd(CNT, 1'000'000), 999u) << "the underflow reloads ARR";
    EXPECT_EQ(r.rd(CNT, 1'250'000), 749u);
    EXPECT_TRUE(r.sink.errors.empty()) << r.errors();
}

TEST(TimCounting, CentreAlignedPwmPeriodIsTwiceArrAndMode1HighIsTwiceCcr) {
    // RM0091 18.3.9: centre-aligned the counter runs 0..ARR..0 (period 2*ARR ticks);
    // PWM mode 1 is active while CNT < CCR up and CNT <= CCR down: 2*CCR ticks; mode 2 the rest.
    Rig r("TIM3", kTim3Shape);
    r.wr(CCMR1, OCM.put(0, kPwm1) | OCPE.bit() | (OCM.put(0, kPwm2) | OCPE.bit()) << 8, 0);
    r.wr(CCR1, 250, 0);
    r.wr(CCR2, 250, 0);
    r.wr(CCER, CCE.bit() | CCE.bit() << 4, 0);
    r.one_mhz(1000, CMS.put(0, kCenter1) | ARPE.bit());
    r.wr(DIER, UIE.bit(), 0);
    r.wr(CR1, CMS.put(0, kCenter1) | ARPE.bit() | CEN.bit(), 0);
    EXPECT_NEAR(r.tim.wave(0).period_s, 2000e-6, 1e-12);
    EXPECT_NEAR(r.tim.wave(0).high_s, 500e-6, 1e-12);
    EXPECT_NEAR(r.tim.wave(1).high_s, 1500e-6, 1e-12) << "PWM mode 2 is the complement of mode 1";
    // 18.3.2: an update event at the overflow (CNT = ARR) and at the underflow (CNT = 0).
    r.sched.run_due(999'999);
    EXPECT_FALSE(r.irq);
    r.sched.run_due(1'000'000);
    EXPECT_TRUE(r.irq) << "no update at the overflow";
    EXPECT_TRUE(DIR.on(r.rd(CR1, 1'500'000))) << "DIR must read 1 while counting down";
    r.wr(CR1, CMS.put(0, kCenter1) | ARPE.bit() | CEN.bit(), 1'500'000);  // DIR = 0 written: read-only here
    EXPECT_EQ(r.rd(CNT, 1'600'000), 400u) << "writing DIR in centre-aligned mode changed the direction";
    r.wr(SR, ~UIF.bit(), 1'600'000);
    EXPECT_FALSE(r.irq);
    r.sched.run_due(1'999'999);
    EXPECT_FALSE(r.irq);
    r.sched.run_due(2'000'000);
    EXPECT_TRUE(r.irq) << "no update at the underflow";
    EXPECT_FALSE(DIR.on(r.rd(CR1, 2'500'000)));
    EXPECT_TRUE(r.sink.errors.empty()) << r.errors();
}

TEST(TimCounting, RepetitionCounterTwoGivesOneUpdateEveryThreePeriods) {
    // RM0091 17.3.3: the update event comes every RCR+1 overflows.
    Rig r("TIM1", kTim1Shape);
    r.wr(RCR, 2, 0);
    r.one_mhz(999, 0);  // UG also loads the repetition counter
    r.wr(DIER, UIE.bit(), 0);
    r.wr(CR1, CEN.bit(), 0);
    std::vector<Time> updates;
    for (Time t = 0; t <= 9'000'000; t += 100'000) {
        r.sched.run_due(t);
        if (r.irq) {
            updates.push_back(t);
            r.wr(SR, ~UIF.bit(), t);
        }
    }
    EXPECT_EQ(updates, (std::vector<Time>{3'000'000, 6'000'000, 9'000'000}));
    EXPECT_EQ(r.rd(CNT, 1'500'000 + 9'000'000), 500u) << "the counter itself still wraps every period";
    EXPECT_TRUE(r.sink.errors.empty()) << r.errors();
}

TEST(TimCounting, OnePulseModeStopsTheCounterAtTheUpdateEvent) {
    // RM0091 18.3.10 / 18.4.1 OPM: the counter stops (CEN cleared) at the next update event.
    Rig r("TIM3", kTim3Shape);
    r.one_mhz(999, OPM.bit());
    r.wr(CR1, OPM.bit() | CEN.bit(), 0);
    EXPECT_EQ(r.rd(CNT, 900'000), 900u);
    EXPECT_FALSE(CEN.on(r.rd(CR1, 1'500'000))) << "CEN still set after the update event";
    EXPECT_TRUE(UIF.on(r.rd(SR, 1'500'000)));
    EXPECT_EQ(r.rd(CNT, 1'500'000), 0u);
    EXPECT_EQ(r.rd(CNT, 5'000'000), 0u) << "the counter went on after the one pulse";
}

TEST(TimCompare, Cc1ifAtCcr1MatchTimeRaisesTheIrqWithCc1ie) {
    // RM0091 18.4.5 CCxIF: set when the counter matches CCRx; 18.4.4 CCxIE enables its interrupt.
    Rig r("TIM3", kTim3Shape);
    r.one_mhz(999, 0);
    r.wr(CCR1, 300, 0);  // CCMR1 = 0: output, frozen
    r.wr(CCR2, 600, 0);
    r.wr(DIER, CC1IE.bit(), 0);
    r.wr(CR1, CEN.bit(), 0);
    r.sched.run_due(299'999);
    EXPECT_FALSE(r.irq);
    r.sched.run_due(300'000);
    EXPECT_TRUE(r.irq) << "CC1 interrupt not at CCR1 / 1 MHz = 300 us";
    const uint32_t sr = r.rd(SR, 300'000);
    EXPECT_TRUE(nth(CC1IF, 0, 1).on(sr));
    EXPECT_FALSE(UIF.on(sr));
    EXPECT_FALSE(nth(CC1IF, 1, 1).on(sr)) << "CC2IF before CCR2";
    EXPECT_TRUE(nth(CC1IF, 1, 1).on(r.rd(SR, 700'000))) << "CC2IF (no interrupt) not set once CNT passed CCR2";
    r.wr(SR, ~nth(CC1IF, 0, 1).bit(), 700'000);
    EXPECT_FALSE(r.irq);
    r.sched.run_due(1'299'999);
    EXPECT_FALSE(r.irq);
    r.sched.run_due(1'300'000);
    EXPECT_TRUE(r.irq) << "no CC1 interrupt one period later";
}

TEST(TimCompare, CentreMode1SetsCompareFlagsOnlyCountingDown) {
    // RM0091 18.4.1 CMS = 01: output-compare flags are set only when the counter counts down.
    Rig r("TIM3", kTim3Shape);
    r.one_mhz(1000, CMS.put(0, kCenter1));
    r.wr(CCR1, 300, 0);
    r.wr(DIER, CC1IE.bit(), 0);
    r.wr(CR1, CMS.put(0, kCenter1) | CEN.bit(), 0);
    r.sched.run_due(1'699'999);
    EXPECT_FALSE(r.irq) << "CC1IF set counting up (CNT = 300 at 300 us) with CMS = 1";
    r.sched.run_due(1'700'000);
    EXPECT_TRUE(r.irq) << "CC1IF not set counting down through CCR1 (2*ARR - CCR1 = 1700 us)";
}

TEST(TimCompare, SrFlagsClearOnZeroAndIgnoreOnes) {
    // RM0091 18.4.5: the flags are rc_w0, software writes 0 to clear, 1 has no effect.
    Rig r("TIM3", kTim3Shape);
    r.wr(EGR, UG.bit() | CC1G.bit(), 0);  // 18.4.6: UG sets UIF, CC1G sets CC1IF
    const uint32_t both = UIF.bit() | CC1IF.bit();
    EXPECT_EQ(r.rd(SR, 0), both);
    r.wr(SR, ~CC1IF.bit(), 0);
    EXPECT_EQ(r.rd(SR, 0), UIF.bit()) << "writing 1 cleared UIF or writing 0 left CC1IF";
    r.wr(SR, kTim3Shape.sr, 0);
    EXPECT_EQ(r.rd(SR, 0), UIF.bit()) << "writing 1 must not set a flag";
    r.wr(SR, 0, 0);
    EXPECT_EQ(r.rd(SR, 0), 0u);
    r.wr(CR1, URS.bit(), 0);
    r.wr(EGR, UG.bit(), 0);
    EXPECT_EQ(r.rd(SR, 0), 0u) << "18.4.1 URS: UG must not set UIF";
    EXPECT_TRUE(r.sink.errors.empty()) << r.errors();
}

TEST(TimCompare, DmaRequestsAtMatchAndUpdateUntilAcknowledged) {
    // RM0091 18.4.4 CCxDE/UDE: a DMA request on the compare event and on the update event.
    Rig r("TIM3", kTim3Shape);
    r.one_mhz(999, 0);
    r.wr(CCR1, 300, 0);
    r.wr(DIER, UDE.bit() | CC1DE.bit(), 0);
    r.wr(CR1, CEN.bit(), 0);
    EXPECT_FALSE(r.tim.dma_request(kDmaCc1));
    r.sched.run_due(300'000);
    EXPECT_TRUE(r.tim.dma_request(kDmaCc1)) << "no CC1 DMA request at the match";
    EXPECT_FALSE(r.tim.dma_request(kDmaUpdate));
    r.tim.dma_acknowledge(kDmaCc1);
    EXPECT_FALSE(r.tim.dma_request(kDmaCc1));
    r.sched.run_due(1'000'000);
    EXPECT_TRUE(r.tim.dma_request(kDmaUpdate)) << "no update DMA request at the overflow";
    r.tim.dma_acknowledge(kDmaUpdate);
    EXPECT_FALSE(r.tim.dma_request(kDmaUpdate));
    r.sched.run_due(1'300'000);
    EXPECT_TRUE(r.tim.dma_request(kDmaCc1)) << "no CC1 DMA request in the second period";
}

TEST(TimOutputCompare, ToggleIsHalfDutyAtTwicePeriod) {
    // RM0091 18.3.8: OCxREF toggles at each match, once a counter period.
    Rig r("TIM3", kTim3Shape);
    r.one_mhz(999, 0);
    r.wr(CCMR1, OCM.put(0, kToggle), 0);
    r.wr(CCR1, 100, 0);
    r.wr(CCER, CCE.bit(), 0);
    r.wr(CR1, CEN.bit(), 0);
    EXPECT_NEAR(r.tim.wave(0).period_s, 2000e-6, 1e-12);
    EXPECT_NEAR(r.tim.wave(0).high_s, 1000e-6, 1e-12);
}

TEST(TimOutputCompare, ActiveOnMatchGoesHighAtTheMatch) {
    // RM0091 18.4.7 OC1M = 001: OC1REF is forced high when CNT matches CCR1, and stays.
    Rig r("TIM3", kTim3Shape);
    r.one_mhz(999, 0);
    r.wr(CCMR1, OCM.put(0, kActiveOnMatch), 0);
    r.wr(CCR1, 300, 0);
    r.wr(CCER, CCE.bit(), 0);
    r.wr(CR1, CEN.bit(), 0);
    EXPECT_EQ(r.tim.wave(0).high_s, 0.0);
    r.sched.run_due(2'000'000);
    ASSERT_FALSE(r.ch1.empty());
    EXPECT_EQ(r.ch1.back().first, 300'000) << "pin went high away from the match";
    EXPECT_NEAR(r.ch1.back().second.high_s, r.ch1.back().second.period_s, 1e-12);
    r.wr(CCMR1, OCM.put(0, kFrozen), 2'000'000);
    EXPECT_NEAR(r.tim.wave(0).high_s, 1000e-6, 1e-12) << "frozen must keep OC1REF's level";
    r.wr(CCMR1, OCM.put(0, kForceInactive), 2'000'000);
    EXPECT_EQ(r.tim.wave(0).high_s, 0.0);
}

TEST(TimOutputCompare, CentreAlignedToggleIsReportedUnmodelled) {
    Rig r("TIM3", kTim3Shape);
    r.one_mhz(999, CMS.put(0, kCenter3));
    r.wr(CCER, CCE.bit(), 0);
    r.wr(CR1, CMS.put(0, kCenter3) | CEN.bit(), 0);
    r.wr(CCMR1, OCM.put(0, kToggle), 0);
    EXPECT_TRUE(r.sink.errors.empty()) << "a mode the model lacks is the bench's gap, not the firmware's mistake" << r.errors();
    ASSERT_EQ(r.sink.gaps.size(), 1u) << r.errors();
    EXPECT_NE(r.sink.gaps[0].find("TIM3_CCMR1"), std::string::npos) << r.errors();
    EXPECT_NE(r.sink.gaps[0].find("toggle"), std::string::npos) << r.errors();
    EXPECT_EQ(r.tim.wave(0).period_s, 0.0) << "an unmodelled mode must not show a wave";
}

TEST(TimShapes, Tim1OutputsAreSilentUntilMoe) {
    // RM0091 17.4.18 MOE: with MOE = 0 the outputs are disabled; BG (17.4.6) clears MOE,
    // and AOE sets it again at the next update event.
    Rig r("TIM1", kTim1Shape);
    r.wr(CCMR1, OCM.put(0, kPwm1) | OCPE.bit(), 0);
    r.wr(CCR1, 1500, 0);
    r.wr(CCER, CCE.bit(), 0);
    r.one_mhz(2499, ARPE.bit());
    r.wr(CR1, ARPE.bit() | CEN.bit(), 0);
    EXPECT_EQ(r.tim.wave(0).period_s, 0.0) << "TIM1 output active with MOE = 0";
    r.wr(BDTR, MOE.bit() | AOE.bit(), 0);
    EXPECT_NEAR(r.tim.wave(0).period_s, 2500e-6, 1e-12);
    EXPECT_NEAR(r.tim.wave(0).high_s, 1500e-6, 1e-12);
    r.wr(EGR, BG.bit(), 1'000'000);
    EXPECT_EQ(r.tim.wave(0).period_s, 0.0) << "a break must clear MOE";
    EXPECT_TRUE(BIF.on(r.rd(SR, 1'000'000)));
    r.sched.run_due(2'500'000);
    EXPECT_TRUE(MOE.on(r.rd(BDTR, 2'500'000))) << "AOE did not set MOE at the update event";
    EXPECT_EQ(r.ch1.back().first, 2'500'000);
    EXPECT_NEAR(r.tim.wave(0).high_s, 1500e-6, 1e-12);
    EXPECT_TRUE(r.sink.errors.empty()) << r.errors();
}

TEST(TimShapes, Tim1ComplementaryOutputWithDeadTime) {
    // RM0091 17.3.11: CH1N is the complement of OC1REF; each rising edge is delayed by
    // the dead time, DTG = 48 steps of tDTS = 1/48 MHz (CKD = 0): 1 us.
    Rig r("TIM1", kTim1Shape);
    r.wr(CCMR1, OCM.put(0, kPwm1), 0);
    r.wr(CCR1, 250, 0);
    r.wr(CCER, CCE.bit() | CCNE.bit(), 0);
    r.wr(BDTR, MOE.bit() | DTG.put(0, 48), 0);
    r.one_mhz(999, 0);
    r.wr(CR1, CEN.bit(), 0);
    EXPECT_NEAR(r.tim.wave(0).high_s, 249e-6, 1e-12);
    EXPECT_NEAR(r.tim.complementary_wave(0).period_s, 1000e-6, 1e-12);
    EXPECT_NEAR(r.tim.complementary_wave(0).high_s, 749e-6, 1e-12);
    EXPECT_TRUE(r.sink.errors.empty()) << r.errors();
}

TEST(TimShapes, Tim14HasOneChannelAndDirIsReserved) {
    // RM0091 19.4.1: TIM14_CR1 has no DIR, CMS or OPM (up-counting only); 19.4: one channel.
    Rig r("TIM14", kTim14Shape);
    EXPECT_EQ(r.tim.shape().channels, 1u);
    r.wr(CR1, DIR.bit() | CEN.bit(), 0);
    EXPECT_EQ(r.rd(CR1, 0), CEN.bit()) << "DIR was stored on TIM14";
    EXPECT_EQ(r.rd(CNT, 1'000), 48u) << "TIM14 must count up";
    ASSERT_EQ(r.sink.errors.size(), 1u) << r.errors();
    EXPECT_NE(r.sink.errors[0].find("TIM14_CR1"), std::string::npos) << r.errors();
    r.wr(CR1, DIR.bit() | CEN.bit(), 2'000);
    EXPECT_EQ(r.sink.errors.size(), 1u) << "reserved bits must be reported once per register" << r.errors();
    r.wr(CCR2, 5, 2'000);
    EXPECT_EQ(r.sink.errors.size(), 2u) << "TIM14 has no CCR2" << r.errors();
    r.wr(DIER, UDE.bit(), 2'000);
    EXPECT_EQ(r.rd(DIER, 2'000), 0u) << "TIM14 has no DMA requests";
}

TEST(TimShapes, Tim2CountsThirtyTwoBits) {
    // RM0091 18.1: TIM2's counter, ARR and CCRx are 32 bits; ARR resets to 0xFFFFFFFF.
    Rig r("TIM2", kTim2Shape);
    EXPECT_EQ(r.rd(ARR, 0), 0xFFFFFFFFu);
    r.wr(ARR, 0xFFFFFFFFu, 0);
    r.wr(CNT, 0xFFFFFFD0u, 0);  // 48 ticks (1 us at 48 MHz) before the overflow
    r.wr(DIER, UIE.bit(), 0);
    r.wr(CR1, CEN.bit(), 0);
    EXPECT_EQ(r.rd(CNT, 500), 0xFFFFFFE8u);
    r.sched.run_due(999);
    EXPECT_FALSE(r.irq);
    r.sched.run_due(1'000);
    EXPECT_TRUE(r.irq) << "no overflow at 0xFFFFFFFF";
    EXPECT_EQ(r.rd(CNT, 1'000), 0u);
    EXPECT_TRUE(r.sink.errors.empty()) << r.errors();

    Rig t3("TIM3", kTim3Shape);  // the same write on a 16-bit timer
    t3.wr(CNT, 0x12345u, 0);
    EXPECT_EQ(t3.rd(CNT, 0), 0x2345u);
    EXPECT_EQ(t3.sink.errors.size(), 1u) << t3.errors();
}

// RM0091 17.3.1, 18.3.1 (time-base unit, prescaler): the prescaler is a counter of CK_PSC
// periods that ticks CNT when it passes PSC; a TIMCLK change does not reset it, so the
// periods it has counted in the current step stay counted and only the rest of the step
// runs at the new clock. PSC 47999 at 48 MHz: 1 ms ticks. Switched to 8 MHz half-way
// through the step after CNT = 3 (24000 periods counted), the other 24000 take 3 ms: CNT
// reads 4 at 6.5 ms (a step restarted at the switch would put it at 9.5 ms), and the update
// event at ARR = 9 comes 6 steps of 6 ms later, at 42.5 ms. Then back to 48 MHz a quarter
// into a step (12000 periods at 8 MHz): the other 36000 take 0.75 ms. One model serves every
// instance, so all seven run it.
TEST(TimPrescaler, ClockChangeMidStepKeepsThePeriodsCounted) {
    const struct { const char *name; const Shape *shape; } timers[] = {
        {"TIM1", &kTim1Shape},   {"TIM2", &kTim2Shape},   {"TIM3", &kTim3Shape},   {"TIM14", &kTim14Shape},
        {"TIM15", &kTim15Shape}, {"TIM16", &kTim16Shape}, {"TIM17", &kTim17Shape},
    };
    constexpr uint64_t kFast = 48'000'000, kSlow = 8'000'000, kStep = 48'000;  // PSC + 1
    for (const auto &t : timers) {
        SCOPED_TRACE(t.name);
        Rig r(t.name, *t.shape);
        r.wr(PSC, kStep - 1, 0);
        r.wr(ARR, 9, 0);
        r.wr(EGR, UG.bit(), 0);  // loads PSC
        r.wr(SR, 0, 0);
        r.wr(DIER, UIE.bit(), 0);
        r.wr(CR1, CEN.bit(), 0);

        const Time slow_at = 3'500'000;
        EXPECT_EQ(r.rd(CNT, slow_at), 3u);
        r.hz = kSlow;
        r.tim.clock_changed(slow_at);
        const Time tick4 = slow_at + cycles_to_ns(kStep / 2, kSlow);  // 6.5 ms
        EXPECT_EQ(r.rd(CNT, tick4 - 1), 3u);
        EXPECT_EQ(r.rd(CNT, tick4), 4u) << "CNT did not tick " << kStep / 2 << " periods of 8 MHz after the switch "
                                        << "at " << slow_at << " ns: the periods counted at 48 MHz were lost";
        const Time update = tick4 + 6 * cycles_to_ns(kStep, kSlow);  // 42.5 ms
        r.sched.run_due(update - 1);
        EXPECT_FALSE(r.irq) << "update event before " << update << " ns";
        r.sched.run_due(update);
        EXPECT_TRUE(r.irq) << "no update event at " << update << " ns (ARR = 9, 6 steps of 6 ms after CNT = 4)";
        EXPECT_EQ(r.rd(CNT, update), 0u);
        r.wr(SR, ~UIF.bit(), update);

        const Time fast_at = update + cycles_to_ns(kStep / 4, kSlow);  // 44.0 ms
        r.hz = kFast;
        r.tim.clock_changed(fast_at);
        const Time tick1 = fast_at + cycles_to_ns(3 * kStep / 4, kFast);  // 44.75 ms
        EXPECT_EQ(r.rd(CNT, tick1 - 1), 0u);
        EXPECT_EQ(r.rd(CNT, tick1), 1u) << "the periods counted at 8 MHz were lost on the way back to 48 MHz";
        EXPECT_TRUE(r.sink.errors.empty()) << r.errors();
    }
}
