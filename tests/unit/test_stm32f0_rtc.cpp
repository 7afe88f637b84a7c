// SPDX-License-Identifier: MIT
// RTC per RM0091 section 22 on the STM32F072 composition (with RCC_BDCR and PWR_CR.DBP in
// front of it), timed against the virtual clock: LSI 40 kHz / (124 + 1) / (319 + 1) and
// LSE 32768 Hz / 128 / 256 are each 1 Hz, so N seconds of virtual time must advance the
// calendar by N seconds. Dates are checked against the Gregorian calendar (2024 leap, 2023 not).
#include <gtest/gtest.h>

#include <vector>

#include "chip_host.hpp"
#include "hil/stm32f072.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
constexpr uint32_t kRcc = 0x40021000u, kPwr = 0x40007000u, kRtc = 0x40002800u, kExti = 0x40010400u;
constexpr uint32_t kApb1Enr = kRcc + 0x1C, kBdcr = kRcc + 0x20, kCsr = kRcc + 0x24;
constexpr uint32_t kTr = kRtc + 0x00, kDr = kRtc + 0x04, kCr = kRtc + 0x08, kIsr = kRtc + 0x0C, kPrer = kRtc + 0x10,
                   kWutr = kRtc + 0x14, kAlrmar = kRtc + 0x1C, kWpr = kRtc + 0x24, kSsr = kRtc + 0x28, kBkp0 = kRtc + 0x50;
constexpr uint32_t kPwrEn = 1u << 28, kDbp = 1u << 8, kLsiOn = 1u << 0, kLsiRdy = 1u << 1;
constexpr uint32_t kLseOn = 1u << 0, kLseRdy = 1u << 1, kRtcSelLse = 1u << 8, kRtcSelLsi = 2u << 8, kRtcEn = 1u << 15,
                   kBdRst = 1u << 16;
constexpr uint32_t kInit = 1u << 7, kInitF = 1u << 6, kRsf = 1u << 5, kAlraf = 1u << 8, kWutf = 1u << 10;
constexpr uint32_t kFmt = 1u << 6, kAlrae = 1u << 8, kAlraie = 1u << 12, kWute = 1u << 10, kWutie = 1u << 14;
constexpr Time kMs = 1'000'000, kS = 1'000'000'000;

struct Rtc : ::testing::Test {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    std::vector<std::pair<Time, bool>> rtc_irq;  // NVIC line 2
    Time now = 0;
    RccTiming timing() {
        RccTiming t;
        return t;
    }
    std::unique_ptr<Stm32f072> chip = make(timing());
    std::unique_ptr<Stm32f072> make(RccTiming t) {
        return std::make_unique<Stm32f072>(sink, sched, bus, test_host([this](unsigned line, bool level) {
                                               if (line == 2) rtc_irq.push_back({sched.running_at(), level});
                                           }),
                                           t);
    }
    void w(uint32_t a, uint32_t v) { chip->write(a, 4, v, now); }
    uint32_t r(uint32_t a) {
        uint32_t v = 0;
        chip->read(a, 4, now, v);
        return v;
    }
    void advance(Time dt) {
        now += dt;
        sched.run_due(now);
    }
    // Polls `a` until (value & mask) == want, 10 us apart, for at most `limit`: a bounded wait.
    bool wait(uint32_t a, uint32_t mask, uint32_t want, Time limit) {
        for (Time waited = 0; waited <= limit; waited += 10'000) {
            if ((r(a) & mask) == want) return true;
            advance(10'000);
        }
        return false;
    }
    // HAL_RTC_Init + HAL_RTC_SetTime/SetDate (stm32f0xx_hal_rtc.c, RTC_EnterInitMode, RTC_ExitInitMode)
    // on the clock source of MX_RTC_Init's msp: DBP, the oscillator, RTCSEL, RTCEN, then the RTC.
    void hal_init(bool lse, uint32_t tr, uint32_t dr, uint32_t cr = 0) {
        w(kApb1Enr, r(kApb1Enr) | kPwrEn);
        w(kPwr, r(kPwr) | kDbp);
        if (lse) {
            w(kBdcr, r(kBdcr) | kLseOn);
            ASSERT_TRUE(wait(kBdcr, kLseRdy, kLseRdy, 5 * kS)) << "LSERDY within HAL's 5 s LSE timeout";
            w(kBdcr, r(kBdcr) | kRtcSelLse);
        } else {
            w(kCsr, r(kCsr) | kLsiOn);
            ASSERT_TRUE(wait(kCsr, kLsiRdy, kLsiRdy, 2 * kMs));
            w(kBdcr, r(kBdcr) | kRtcSelLsi);
        }
        w(kBdcr, r(kBdcr) | kRtcEn);
        w(kWpr, 0xCA);
        w(kWpr, 0x53);
        w(kIsr, 0xFFFFFFFFu);  // RTC_EnterInitMode: ISR = RTC_INIT_MASK
        ASSERT_TRUE(wait(kIsr, kInitF, kInitF, 1 * kS)) << "INITF within RTC_TIMEOUT_VALUE";
        w(kCr, cr);
        const uint32_t sync = lse ? 255 : 319, async = lse ? 127 : 124;
        w(kPrer, sync);
        w(kPrer, r(kPrer) | async << 16);
        w(kTr, tr);
        w(kDr, dr);
        exit_init = now;  // the calendar counts again 4 RTCCLK cycles later (22.3.7)
        w(kIsr, r(kIsr) & ~kInit);  // RTC_ExitInitMode
        w(kIsr, r(kIsr) & 0xFFFFFF5Fu);  // HAL_RTC_WaitForSynchro: clear RSF, wait for it
        ASSERT_TRUE(wait(kIsr, kRsf, kRsf, 1 * kS));
        w(kWpr, 0xFF);
    }
    Time exit_init = 0;
    // HAL_RTC_GetTime then HAL_RTC_GetDate: SSR, TR (which lock the shadows), DR.
    std::pair<uint32_t, uint32_t> get() {
        r(kSsr);
        const uint32_t tr = r(kTr);
        return {tr, r(kDr)};
    }
};
}  // namespace

// 22.7: the registers after a backup domain reset.
TEST_F(Rtc, ResetValues) {
    EXPECT_EQ(r(kTr), 0u);
    EXPECT_EQ(r(kDr), 0x00002101u);
    EXPECT_EQ(r(kCr), 0u);
    EXPECT_EQ(r(kIsr) & 0x5u, 0x5u) << "ALRAWF and WUTWF";
    EXPECT_EQ(r(kPrer), 0x007F00FFu);
    EXPECT_EQ(r(kWutr), 0xFFFFu);
    EXPECT_TRUE(sink.errors.empty());
    EXPECT_TRUE(sink.gaps.empty()) << "the RTC and PWR are modelled";
}

// 22.3.7 (calendar initialization) as HAL does it on the LSI, then 1 h 1 min 1 s of virtual time
// (22.3.3: 40 kHz / 125 / 320 = 1 Hz; the calendar restarts 4 RTCCLK cycles after leaving init).
TEST_F(Rtc, HalInitOnLsiThenOneHourOneMinuteOneSecond) {
    hal_init(false, 0x00120000u, 0x0024A315u);  // 12:00:00, Friday (5) 2024-03-15
    ASSERT_TRUE(sink.errors.empty()) << sink.errors.front();
    EXPECT_EQ(r(kPrer), (124u << 16) | 319u);
    advance(3661 * kS - kMs);
    EXPECT_EQ(get().first, 0x00130100u) << "1 ms short of 3661 s";
    advance(2 * kMs);
    const auto [tr, dr] = get();
    EXPECT_EQ(tr, 0x00130101u);
    EXPECT_EQ(dr, 0x0024A315u);
    EXPECT_TRUE(sink.errors.empty());
}

// The same on the LSE (32768 / 128 / 256), after tsu(LSE) (DS9826 6.3.6).
TEST_F(Rtc, HalInitOnLseCountsOneHertz) {
    hal_init(true, 0x00235958u, 0x0024A315u);
    EXPECT_GE(exit_init, 2 * kS) << "LSERDY after the crystal's start-up";
    advance(2 * kS + kMs);
    const auto [tr, dr] = get();
    EXPECT_EQ(tr, 0x00000000u);
    EXPECT_EQ(dr, 0x0024C316u) << "Saturday 16 March";
    EXPECT_TRUE(sink.errors.empty());
}

// No crystal fitted: LSERDY never sets, and an RTC on the LSE does not count.
TEST_F(Rtc, NoLseCrystalNeverReady) {
    RccTiming t;
    t.lse_crystal = false;
    chip = make(t);
    w(kApb1Enr, kPwrEn);
    w(kPwr, kDbp);
    w(kBdcr, kLseOn);
    EXPECT_FALSE(wait(kBdcr, kLseRdy, kLseRdy, 5 * kS));
}

// 22.3.4: February has 29 days in 2024 and 28 in 2023; the weekday counts on.
TEST_F(Rtc, LeapYear2024RollsOverToFebruary29) {
    hal_init(false, 0x00235959u, 0x00246228u);  // Wednesday 2024-02-28 23:59:59
    advance(1 * kS + kMs);
    EXPECT_EQ(get().second, 0x00248229u) << "Thursday 29 February 2024";
    advance(86400 * kS);
    EXPECT_EQ(get().second, 0x0024A301u) << "Friday 1 March 2024";
}

TEST_F(Rtc, Year2023RollsOverToMarch1) {
    hal_init(false, 0x00235959u, 0x00234228u);  // Tuesday 2023-02-28 23:59:59
    advance(1 * kS + kMs);
    EXPECT_EQ(get().second, 0x00236301u) << "Wednesday 1 March 2023";
}

TEST_F(Rtc, YearAndMonthEnds) {
    hal_init(false, 0x00235959u, 0x0023F231u);  // Sunday 2023-12-31 23:59:59
    advance(1 * kS + kMs);
    EXPECT_EQ(get().second, 0x00242101u) << "Monday 1 January 2024";
    hal_init(false, 0x00235959u, 0x00244430u);  // Tuesday 2024-04-30
    advance(1 * kS + kMs);
    EXPECT_EQ(get().second, 0x00246501u) << "Wednesday 1 May 2024";
}

// 22.7.1: FMT = 1 counts 1-12 with PM: 11:59:59 AM, then 12:00:00 PM.
TEST_F(Rtc, TwelveHourFormat) {
    hal_init(false, 0x00115959u, 0x0024A315u, kFmt);
    advance(1 * kS + kMs);
    EXPECT_EQ(get().first, 0x00520000u) << "12:00:00 PM";
}

// 22.3.8: with BYPSHAD = 0 a read of TR locks the date until DR is read, across midnight.
TEST_F(Rtc, ShadowLockHoldsDateUntilDrIsRead) {
    hal_init(false, 0x00235959u, 0x0024A315u);
    advance(1 * kS - 10 * kMs);
    EXPECT_EQ(r(kTr), 0x00235959u);
    advance(20 * kMs);
    EXPECT_EQ(r(kDr), 0x0024A315u) << "the date as locked with TR";
    EXPECT_EQ(r(kDr), 0x0024C316u);
}

// 22.3.5, 22.7.7: alarm A every minute at :30 (MSK4, MSK3, MSK2 set), ALRAF at the start of the
// second, NVIC line 2 through EXTI line 17 (rising edge, unmasked).
TEST_F(Rtc, AlarmAWithMasksEveryMinuteAtThirty) {
    hal_init(false, 0x00100000u, 0x0024A315u);  // 10:00:00
    const Time start = exit_init;
    w(kExti + 0x00, r(kExti) | 1u << 17);        // IMR
    w(kExti + 0x08, r(kExti + 0x08) | 1u << 17); // RTSR
    w(kWpr, 0xCA);
    w(kWpr, 0x53);
    w(kAlrmar, (1u << 31) | (1u << 23) | (1u << 15) | 0x30u);
    w(kCr, r(kCr) | kAlrae | kAlraie);
    w(kWpr, 0xFF);
    advance(29 * kS);
    EXPECT_TRUE(rtc_irq.empty());
    EXPECT_EQ(r(kIsr) & kAlraf, 0u);
    advance(2 * kS);
    ASSERT_EQ(rtc_irq.size(), 1u);
    EXPECT_TRUE(rtc_irq[0].second);
    // 30 s of 1 Hz after the calendar restarted (4 LSI cycles = 100 us after leaving init).
    EXPECT_NEAR(static_cast<double>(rtc_irq[0].first - start), 30e9 + 1e5, 1e3);
    EXPECT_TRUE(r(kIsr) & kAlraf);
    w(kIsr, (~(kAlraf | kInit) & 0xFFFFu) | (r(kIsr) & kInit));  // __HAL_RTC_ALARM_CLEAR_FLAG: not write-protected
    EXPECT_EQ(r(kIsr) & kAlraf, 0u);
    w(kExti + 0x14, 1u << 17);  // EXTI_PR
    advance(60 * kS);
    ASSERT_GE(rtc_irq.size(), 3u);
    EXPECT_NEAR(static_cast<double>(rtc_irq[2].first - start), 90e9 + 1e5, 1e3);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

// An alarm on a date: day 16 at 00:00:05, not before.
TEST_F(Rtc, AlarmAOnDate) {
    hal_init(false, 0x00235950u, 0x0024A315u);  // 15th 23:59:50
    w(kWpr, 0xCA);
    w(kWpr, 0x53);
    w(kAlrmar, (1u << 28) | (6u << 24) | 0x05u);  // DT 1 DU 6, 00:00:05, nothing masked
    w(kCr, r(kCr) | kAlrae);
    advance(14 * kS);
    EXPECT_EQ(r(kIsr) & kAlraf, 0u);
    advance(2 * kS);
    EXPECT_TRUE(r(kIsr) & kAlraf);
}

// 22.3.6: the wakeup timer on ck_spre (WUCKSEL 10x) with WUT = 4 sets WUTF every 5 s, EXTI line 20.
TEST_F(Rtc, WakeupTimerOnCkSpre) {
    hal_init(false, 0x00100000u, 0x0024A315u);
    w(kExti + 0x00, r(kExti) | 1u << 20);
    w(kExti + 0x08, r(kExti + 0x08) | 1u << 20);
    w(kWpr, 0xCA);
    w(kWpr, 0x53);
    w(kWutr, 4);
    w(kCr, r(kCr) | 4u | kWute | kWutie);
    advance(4 * kS);
    EXPECT_EQ(r(kIsr) & kWutf, 0u);
    advance(1 * kS + kMs);
    EXPECT_TRUE(r(kIsr) & kWutf);
    ASSERT_EQ(rtc_irq.size(), 1u);
}

// 22.7.17, 6.1.3: the backup registers keep their values over a system reset; BDRST clears them.
TEST_F(Rtc, BackupRegistersSurviveSystemResetNotBdrst) {
    hal_init(false, 0x00100000u, 0x0024A315u);
    for (uint32_t i = 0; i < 5; ++i) w(kBkp0 + 4 * i, 0xA5A50000u + i);
    advance(10 * kS + kMs);
    chip->system_reset(now, Stm32f0Rcc::ResetCause::Software);
    for (uint32_t i = 0; i < 5; ++i) EXPECT_EQ(r(kBkp0 + 4 * i), 0xA5A50000u + i) << i;
    EXPECT_EQ(r(kBdcr) & (kRtcEn | 3u << 8), kRtcEn | kRtcSelLsi) << "RCC_BDCR is in the backup domain";
    EXPECT_EQ(r(kIsr) & kRsf, 0u) << "22.3.8: RSF clears on a system reset (and the LSI is off now)";
    EXPECT_EQ(r(kTr), 0x00100010u) << "the calendar kept its 10 s";
    w(kApb1Enr, kPwrEn);  // a system reset clears PWREN too
    EXPECT_EQ(r(kPwr) & kDbp, 0u) << "PWR_CR resets: DBP is 0 again";
    w(kPwr, kDbp);
    w(kBdcr, kBdRst);
    w(kBdcr, 0);
    for (uint32_t i = 0; i < 5; ++i) EXPECT_EQ(r(kBkp0 + 4 * i), 0u) << i;
    EXPECT_EQ(r(kBdcr), 0u);
    EXPECT_EQ(r(kDr), 0x00002101u);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

// 5.1.4, 6.4.9: without DBP the backup domain ignores writes, each a guest error.
TEST_F(Rtc, WritesRefusedWithoutDbp) {
    w(kApb1Enr, kPwrEn);
    w(kBdcr, kRtcSelLsi | kRtcEn);
    EXPECT_EQ(r(kBdcr), 0u);
    w(kBkp0, 0x1234u);
    EXPECT_EQ(r(kBkp0), 0u);
    w(kWpr, 0xCA);
    w(kWpr, 0x53);
    w(kIsr, kInit);
    EXPECT_EQ(r(kIsr) & kInit, 0u);
    EXPECT_EQ(sink.errors.size(), 5u);
    w(kPwr, kDbp);
    w(kBkp0, 0x1234u);
    EXPECT_EQ(r(kBkp0), 0x1234u);
}

// 22.3.7: a wrong second key relocks; so does any write after unlocking.
TEST_F(Rtc, WrongWprKeysKeepTheRegistersLocked) {
    w(kApb1Enr, kPwrEn);
    w(kPwr, kDbp);
    w(kWpr, 0xCA);
    w(kWpr, 0x54);
    w(kIsr, kInit);
    EXPECT_EQ(r(kIsr) & kInit, 0u);
    EXPECT_EQ(sink.errors.size(), 1u);
    w(kWpr, 0x53);  // the second key alone
    w(kCr, kFmt);
    EXPECT_EQ(r(kCr), 0u);
    w(kWpr, 0xCA);
    w(kWpr, 0x53);
    w(kWpr, 0x00);  // relock
    w(kCr, kAlrae);
    EXPECT_EQ(r(kCr), 0u);
    EXPECT_EQ(sink.errors.size(), 3u);
    w(kWpr, 0xCA);
    w(kWpr, 0x53);
    w(kCr, kAlrae);
    EXPECT_EQ(r(kCr), kAlrae);
}

// 22.3.7: TR, DR and PRER are written in init mode only (INITF).
TEST_F(Rtc, CalendarWrittenOnlyInInitMode) {
    hal_init(false, 0x00100000u, 0x0024A315u);
    w(kWpr, 0xCA);
    w(kWpr, 0x53);
    w(kTr, 0x00200000u);
    w(kPrer, 0);
    EXPECT_EQ(r(kPrer), (124u << 16) | 319u);
    EXPECT_EQ(sink.errors.size(), 2u);
    EXPECT_EQ(get().first, 0x00100000u);
}
