// SPDX-License-Identifier: MIT
// The low-power modes on the chip (RM0091 5.3, tables 16-19): Stop stops every clock of the
// 1.8 V domain and holds the NVIC lines until an EXTI interrupt wakes the core after DS9826's
// tWUSTOP, on HSI; Standby ends in a power reset that sets SBF; Sleep changes nothing. The
// times are checked against the RTC's own LSI period and TIM2 counting HSI, not against the
// wake-up code's arithmetic.
#include <gtest/gtest.h>

#include <algorithm>

#include "hil/stm32f072.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
constexpr uint32_t kRcc = 0x40021000u, kPwr = 0x40007000u, kRtc = 0x40002800u, kExti = 0x40010400u, kTim2 = 0x40000000u;
constexpr uint32_t kGpioA = 0x48000000u;
constexpr Time kUs = 1'000, kMs = 1'000'000;

struct LowPower : ::testing::Test {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    std::array<bool, 33> line{};
    std::vector<uint64_t> cpu_hz;
    struct Reset {
        Time t;
        Stm32f0Rcc::ResetCause cause;
    };
    std::vector<Reset> resets;
    bool nvic_enabled = true;
    Stm32f072 chip{sink, sched, bus,
                   Stm32f072::Host{[this](unsigned l, bool level) { line[l] = level; },
                                   [this](uint64_t hz) { cpu_hz.push_back(hz); },
                                   [this](Time t, Stm32f0Rcc::ResetCause c, const char *) { resets.push_back({t, c}); },
                                   [](uint32_t, void *, unsigned) { return true; },
                                   [](uint32_t, const void *, unsigned) { return true; },
                                   [](uint32_t, const void *, unsigned) { return true; },
                                   [this](unsigned) { return nvic_enabled; }}};

    void w(uint32_t addr, uint32_t v, Time t) { chip.write(addr, 4, v, t); }
    uint32_t r(uint32_t addr, Time t) {
        uint32_t v = 0;
        chip.read(addr, 4, t, v);
        return v;
    }
    void run(Time t) { sched.run_due(t); }
    bool has_event(const std::string &text) const {
        return std::any_of(sink.events.begin(), sink.events.end(), [&](const std::string &e) { return e.find(text) != std::string::npos; });
    }

    // SYSCLK from the PLL at 48 MHz (HSI/2 x 12, RM0091 6.4.2), TIM2 free-running on TIMCLK.
    void pll_48mhz_and_tim2(Time t) {
        w(kRcc + 0x04, 10u << 18, t);                    // CFGR: PLLMUL x12, PLLSRC HSI/2
        w(kRcc + 0x00, r(kRcc, t) | 1u << 24, t);        // PLLON
        run(t + 300 * kUs);                              // tLOCK 200 us
        w(kRcc + 0x04, 10u << 18 | 2u, t + 300 * kUs);   // SW = PLL
        run(t + 400 * kUs);
        ASSERT_EQ(chip.rcc.sysclk_hz(), 48'000'000u);
        w(kRcc + 0x1C, 1u << 28 | 1u << 0, t + 400 * kUs);  // APB1ENR: PWREN, TIM2EN
        w(kTim2 + 0x2C, 0xFFFFFFFFu, t + 400 * kUs);        // ARR
        w(kTim2 + 0x00, 1u, t + 400 * kUs);                 // CEN
    }
    // The RTC on the LSI (40 kHz), its wakeup timer every (249 + 1) x 16 / 40 kHz = 100 ms
    // from `start`, on EXTI line 20 in interrupt mode (RM0091 22.3.6, 11.2.5).
    void rtc_wakeup_every_100ms(Time t, Time start) {
        w(kPwr + 0x00, 1u << 8, t);                 // DBP
        w(kRcc + 0x24, 1u, t);                      // LSION; LSIRDY after 85 us
        w(kRcc + 0x20, 2u << 8 | 1u << 15, t);      // BDCR: RTCSEL LSI, RTCEN
        w(kRtc + 0x24, 0xCA, t);
        w(kRtc + 0x24, 0x53, t);
        w(kRtc + 0x14, 249, t);                     // WUTR
        w(kExti + 0x00, r(kExti, t) | 1u << 20, t); // IMR
        w(kExti + 0x08, 1u << 20, t);               // RTSR
        w(kRtc + 0x08, 1u << 10 | 1u << 14, start); // CR: WUTE, WUTIE, WUCKSEL RTCCLK/16
    }
};
}  // namespace

// 5.3.5: Stop from the 48 MHz PLL. The oscillators stop (RCC_CR's ready bits drop), TIM2 and
// the core's clock stop, the RTC's wakeup interrupt is held from the NVIC for tWUSTOP (3.2 us,
// regulator in run mode), then SYSCLK is HSI: TIM2 counts 8000 ticks a millisecond.
TEST_F(LowPower, StopFromPllWakesOnRtcWakeupTimerOnHsi) {
    pll_48mhz_and_tim2(0);
    rtc_wakeup_every_100ms(500 * kUs, 1 * kMs);
    const Time sleep_at = 2 * kMs;
    run(sleep_at);
    const uint32_t cnt_at_sleep = r(kTim2 + 0x24, sleep_at);
    EXPECT_EQ(cnt_at_sleep, 48'000u * 16 / 10) << "1.6 ms at 48 MHz";
    chip.core_sleep(sleep_at, true, false);
    EXPECT_EQ(chip.low_power(), Stm32f072::LowPower::stop);
    EXPECT_TRUE(has_event("Stop entered, regulator in run mode"));
    ASSERT_FALSE(cpu_hz.empty());
    EXPECT_EQ(cpu_hz.back(), 0u) << "the core's clock (SysTick) stops";
    const uint32_t cr = r(kRcc, sleep_at + kUs);
    EXPECT_EQ(cr & (1u << 1 | 1u << 25 | 1u << 24), 0u) << "HSIRDY, PLLRDY, PLLON clear in Stop: " << std::hex << cr;
    EXPECT_TRUE(r(kRcc + 0x24, sleep_at + kUs) & 2u) << "the LSI runs on";

    // The wakeup timer fires 100 ms after WUTE (LSI ready at 585 us, before WUTE at 1 ms).
    const Time wutf = 1 * kMs + 100 * kMs, wake = wutf + 3'200;
    run(wake - 1);
    EXPECT_FALSE(line[2]) << "the RTC line waits for the wake-up";
    EXPECT_EQ(chip.low_power(), Stm32f072::LowPower::stop);
    EXPECT_EQ(r(kTim2 + 0x24, wake - 1), cnt_at_sleep) << "TIM2 does not count in Stop";
    EXPECT_TRUE(r(kRtc + 0x0C, wake - 1) & (1u << 10)) << "WUTF";
    run(wake);
    EXPECT_TRUE(line[2]) << "NVIC line 2 (RTC) once tWUSTOP has passed";
    EXPECT_EQ(chip.low_power(), Stm32f072::LowPower::run);
    EXPECT_TRUE(has_event("Stop exit after 99003200 ns asleep"));
    EXPECT_EQ(cpu_hz.back(), 8'000'000u);
    const uint32_t cfgr = r(kRcc + 0x04, wake);
    EXPECT_EQ(cfgr & 0xFu, 0u) << "SW = SWS = HSI";
    EXPECT_EQ(r(kRcc, wake) & (1u << 24 | 1u << 16), 0u) << "PLL and HSE stay off";
    EXPECT_TRUE(r(kRcc, wake) & 2u) << "HSIRDY";
    EXPECT_EQ(r(kTim2 + 0x24, wake + kMs) - cnt_at_sleep, 8'000u) << "TIM2 on 8 MHz HSI";
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
    EXPECT_TRUE(r(kPwr + 0x04, wake) & 1u) << "the RTC wakeup is a wake-up event: WUF";
}

// LPDS = 1: the regulator in low-power mode wakes in tWUSTOP 7 us. A GPIO edge on EXTI line 0
// (PA0, EXTI0_1 on NVIC line 5) wakes the core.
TEST_F(LowPower, StopWithLowPowerRegulatorWakesOnPinEdge) {
    w(kRcc + 0x1C, 1u << 28, 0);
    w(kPwr + 0x00, 1u, 0);  // LPDS
    w(kExti + 0x00, r(kExti, 0) | 1u, 0);
    w(kExti + 0x08, 1u, 0);
    chip.core_sleep(10 * kUs, true, false);
    EXPECT_TRUE(has_event("regulator in low-power mode"));
    chip.gpio[0]->drive(0, 1, 50 * kUs);
    run(50 * kUs + 6'999);
    EXPECT_FALSE(line[5]);
    run(50 * kUs + 7'000);
    EXPECT_TRUE(line[5]);
    EXPECT_EQ(chip.low_power(), Stm32f072::LowPower::run);
}

// Table 18: with WFI, an EXTI line wakes the core only if its NVIC vector is enabled; a pending
// line the NVIC has disabled leaves the chip in Stop.
TEST_F(LowPower, DisabledNvicVectorDoesNotWake) {
    w(kExti + 0x00, r(kExti, 0) | 1u, 0);
    w(kExti + 0x08, 1u, 0);
    nvic_enabled = false;
    chip.core_sleep(10 * kUs, true, false);
    chip.gpio[0]->drive(0, 1, 50 * kUs);
    run(10 * kMs);
    EXPECT_EQ(chip.low_power(), Stm32f072::LowPower::stop);
    EXPECT_FALSE(line[5]);
    EXPECT_EQ(r(kExti + 0x14, 10 * kMs) & 1u, 1u) << "EXTI_PR: the line is pending all the same";
}

// 5.3.3: without SLEEPDEEP the core sleeps, every clock runs: nothing changes.
TEST_F(LowPower, SleepModeChangesNothing) {
    pll_48mhz_and_tim2(0);
    const size_t clocks = cpu_hz.size();
    chip.core_sleep(1 * kMs, false, false);
    EXPECT_EQ(chip.low_power(), Stm32f072::LowPower::run);
    EXPECT_EQ(cpu_hz.size(), clocks);
    EXPECT_EQ(chip.rcc.sysclk_hz(), 48'000'000u);
    EXPECT_EQ(r(kTim2 + 0x24, 2 * kMs), 48'000u * 16 / 10);
}

// 5.3.6, table 19: Standby needs WUF cleared first. EWUP1 with PA0 already high is a wake-up
// event (5.4.2), so the entry is refused (a guest error) and the core only sleeps.
TEST_F(LowPower, StandbyRefusedWhileWufSet) {
    w(kRcc + 0x1C, 1u << 28, 0);
    chip.gpio[0]->drive(0, 1, 0);
    w(kPwr + 0x04, 1u << 8, 0);  // EWUP1
    EXPECT_TRUE(r(kPwr + 0x04, 0) & 1u) << "WUF";
    w(kPwr + 0x00, 1u << 1, 0);  // PDDS
    chip.core_sleep(10 * kUs, true, false);
    EXPECT_EQ(chip.low_power(), Stm32f072::LowPower::run);
    ASSERT_EQ(sink.errors.size(), 1u);
    EXPECT_NE(sink.errors[0].find("WUF"), std::string::npos);
    w(kPwr + 0x00, 1u << 1 | 1u << 2, 20 * kUs);  // CWUF
    EXPECT_FALSE(r(kPwr + 0x04, 20 * kUs) & 1u);
}

// 5.3.6: Standby, left by a rising edge on WKUP1 (PA0) after tWUSTANDBY (60 us) through a power
// reset: PWR_CR resets, PWR_CSR keeps EWUP1 and WUF and sets SBF, RCC_CSR reads its reset value
// (PORRSTF, PINRSTF), the backup domain (RCC_BDCR) is kept. CSBF clears SBF.
TEST_F(LowPower, StandbyWakesOnWkup1ThroughAPowerReset) {
    w(kRcc + 0x1C, 1u << 28, 0);
    w(kPwr + 0x00, 1u << 8, 0);               // DBP
    w(kRcc + 0x20, 1u << 15 | 2u << 8, 0);    // BDCR: RTCEN, LSI
    w(kPwr + 0x04, 1u << 8, 0);               // EWUP1, PA0 low
    w(kPwr + 0x00, 1u << 1 | 1u << 8 | 1u << 2, 0);  // PDDS, DBP, CWUF
    chip.core_sleep(10 * kUs, true, false);
    EXPECT_EQ(chip.low_power(), Stm32f072::LowPower::standby);
    EXPECT_EQ(cpu_hz.back(), 0u);
    chip.gpio[0]->drive(0, 1, 1 * kMs);
    run(1 * kMs + 59'999);
    EXPECT_TRUE(resets.empty());
    run(1 * kMs + 60'000);
    ASSERT_EQ(resets.size(), 1u);
    EXPECT_EQ(resets[0].t, 1 * kMs + 60'000);
    EXPECT_EQ(resets[0].cause, Stm32f0Rcc::ResetCause::Standby);
    chip.system_reset(resets[0].t, resets[0].cause);  // as the host does
    EXPECT_EQ(chip.low_power(), Stm32f072::LowPower::run);
    const Time t = resets[0].t;
    w(kRcc + 0x1C, 1u << 28, t);
    EXPECT_EQ(r(kPwr + 0x00, t), 0u);
    EXPECT_EQ(r(kPwr + 0x04, t) & 0xFF03u, 1u << 8 | 1u << 1 | 1u) << "EWUP1, SBF, WUF";
    EXPECT_EQ(r(kRcc + 0x24, t) & 0xFF000000u, 0x0C000000u);
    EXPECT_EQ(r(kRcc + 0x20, t) & (1u << 15 | 3u << 8), 1u << 15 | 2u << 8);
    w(kPwr + 0x00, 1u << 3, t);  // CSBF
    EXPECT_FALSE(r(kPwr + 0x04, t) & 2u);
    EXPECT_TRUE(has_event("Standby entered"));
    EXPECT_TRUE(has_event("wake-up: WKUP1 rising edge"));
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

// Standby is left by the RTC wakeup timer too (table 19); a system reset that is not out of
// Standby leaves SBF clear.
TEST_F(LowPower, StandbyWakesOnRtcWakeupTimer) {
    w(kRcc + 0x1C, 1u << 28, 0);
    rtc_wakeup_every_100ms(0, 1 * kMs);
    w(kPwr + 0x00, 1u << 1 | 1u << 8 | 1u << 2, 2 * kMs);
    chip.core_sleep(2 * kMs, true, false);
    run(200 * kMs);
    ASSERT_EQ(resets.size(), 1u);
    EXPECT_EQ(resets[0].t, 101 * kMs + 60'000);
    chip.system_reset(resets[0].t, resets[0].cause);
    w(kRcc + 0x1C, 1u << 28, resets[0].t);
    EXPECT_TRUE(r(kPwr + 0x04, resets[0].t) & 2u) << "SBF";
    chip.system_reset(300 * kMs, Stm32f0Rcc::ResetCause::Software);
    w(kRcc + 0x1C, 1u << 28, 300 * kMs);
    EXPECT_TRUE(r(kPwr + 0x04, 300 * kMs) & 2u) << "a system reset keeps SBF (5.4.2)";
    chip.system_reset(301 * kMs, Stm32f0Rcc::ResetCause::PowerOn);
    w(kRcc + 0x1C, 1u << 28, 301 * kMs);
    EXPECT_FALSE(r(kPwr + 0x04, 301 * kMs) & 3u) << "a power-on reset clears SBF and WUF";
}

// A WFE with SLEEPDEEP: QEMU's core runs on, so the entry is the bench's gap, reported once.
TEST_F(LowPower, DeepWfeIsReportedUnmodelled) {
    chip.core_sleep(0, true, true);
    chip.core_sleep(1, true, true);
    EXPECT_EQ(chip.low_power(), Stm32f072::LowPower::run);
    EXPECT_EQ(sink.gaps.size(), 1u);
}
