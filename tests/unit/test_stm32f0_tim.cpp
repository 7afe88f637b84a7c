// SPDX-License-Identifier: MIT
// TIM3 per RM0091 18.3: PWM mode 1 pulse = CCR/(ARR+1) of the period at the
// pin; with preload a CCR change takes effect at the next update event.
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
