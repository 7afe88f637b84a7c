// SPDX-License-Identifier: MIT
// GPIO (RM0091 8.4), FLASH interface (3.5) and IWDG (25.3) behaviour.
#include <gtest/gtest.h>

#include "hil/stm32f0_flash.hpp"
#include "hil/stm32f0_gpio.hpp"
#include "hil/stm32f0_iwdg.hpp"
#include "test_sink.hpp"

using namespace hil;

TEST(Gpio, ResetValuesKeepSwdOnPortA) {
    TestSink sink;
    Stm32f0Gpio a(sink, 'A'), b(sink, 'B');
    EXPECT_EQ(a.read(gpio::MODER, 4, 0), 0x28000000u);
    EXPECT_EQ(a.read(gpio::PUPDR, 4, 0), 0x24000000u);
    EXPECT_EQ(b.read(gpio::MODER, 4, 0), 0u);
}

TEST(Gpio, BsrrSetWinsOverReset) {
    TestSink sink;
    Stm32f0Gpio g(sink, 'B');
    g.write(gpio::BSRR, 4, (1u << 3) | (1u << (16 + 3)) | (1u << (16 + 4)), 0);
    EXPECT_EQ(g.read(gpio::ODR, 4, 0), 1u << 3);
}

TEST(Gpio, AlternateFunctionRouting) {
    TestSink sink;
    Stm32f0Gpio g(sink, 'A');
    EXPECT_FALSE(g.routed(6, 1));
    g.write(gpio::MODER, 4, 2u << 12, 0);    // PA6 alternate
    g.write(gpio::AFRL, 4, 1u << 24, 0);     // AF1 (TIM3_CH1)
    EXPECT_TRUE(g.routed(6, 1));
    EXPECT_FALSE(g.routed(6, 2));
}

TEST(Gpio, LockSequenceFreezesConfiguration) {
    TestSink sink;
    Stm32f0Gpio g(sink, 'C');
    const uint32_t pin0 = 1u, lckk = 1u << 16;
    g.write(gpio::LCKR, 4, lckk | pin0, 0);
    g.write(gpio::LCKR, 4, pin0, 0);
    g.write(gpio::LCKR, 4, lckk | pin0, 0);
    EXPECT_TRUE(g.read(gpio::LCKR, 4, 0) & lckk);
    g.write(gpio::MODER, 4, 0x1u | (1u << 2), 0);  // try to make PC0 and PC1 outputs
    EXPECT_EQ(g.read(gpio::MODER, 4, 0), 1u << 2) << "locked PC0 changed mode";
}

TEST(Flash, UnlockNeedsBothKeysInOrder) {
    TestSink sink;
    Stm32f0Flash f(sink);
    EXPECT_TRUE(flash::LOCK.on(f.read(flash::CR, 4, 0)));
    f.write(flash::KEYR, 4, flash::kKey1, 0);
    f.write(flash::KEYR, 4, flash::kKey2, 0);
    EXPECT_FALSE(flash::LOCK.on(f.read(flash::CR, 4, 0)));
}

TEST(Flash, WrongKeyLocksUntilReset) {
    TestSink sink;
    Stm32f0Flash f(sink);
    f.write(flash::KEYR, 4, 0x12345678, 0);
    f.write(flash::KEYR, 4, flash::kKey1, 0);
    f.write(flash::KEYR, 4, flash::kKey2, 0);
    EXPECT_TRUE(flash::LOCK.on(f.read(flash::CR, 4, 0)));
    f.reset(0);
    f.write(flash::KEYR, 4, flash::kKey1, 0);
    f.write(flash::KEYR, 4, flash::kKey2, 0);
    EXPECT_FALSE(flash::LOCK.on(f.read(flash::CR, 4, 0)));
}

TEST(Flash, PrefetchStatusFollowsEnable) {
    TestSink sink;
    Stm32f0Flash f(sink);
    EXPECT_EQ(f.read(flash::ACR, 4, 0), 0x30u);  // reset: PRFTBE | PRFTBS
    f.write(flash::ACR, 4, 1, 0);                // latency 1, prefetch off
    EXPECT_EQ(f.read(flash::ACR, 4, 0), 0x01u);
}

TEST(Iwdg, ResetsAfterReloadTimesPrescaledLsi) {
    TestSink sink;
    Scheduler sched;
    Time fired = -1;
    Stm32f0Iwdg w(sink, sched, [&](Time t, const char *) { fired = t; });
    w.write(iwdg::KR, 4, iwdg::kKeyStart, 0);
    w.write(iwdg::KR, 4, iwdg::kKeyAccess, 0);
    w.write(iwdg::PR, 4, 0, 0);    // LSI/4: 100 us per tick at 40 kHz
    w.write(iwdg::RLR, 4, 99, 0);
    w.write(iwdg::KR, 4, iwdg::kKeyReload, 0);
    sched.run_due(9'999'999);
    EXPECT_EQ(fired, -1) << "reset before (RLR+1) ticks";
    sched.run_due(10'000'000);
    EXPECT_EQ(fired, 10'000'000);
}

TEST(Iwdg, RefreshPostponesTheReset) {
    TestSink sink;
    Scheduler sched;
    Time fired = -1;
    Stm32f0Iwdg w(sink, sched, [&](Time t, const char *) { fired = t; });
    w.write(iwdg::KR, 4, iwdg::kKeyStart, 0);  // RLR 0xFFF, LSI/4: 409.6 ms
    for (Time t = 100'000'000; t < 2'000'000'000; t += 100'000'000) {
        sched.run_due(t);
        w.write(iwdg::KR, 4, iwdg::kKeyReload, t);
    }
    EXPECT_EQ(fired, -1);
}

TEST(Iwdg, RegistersNeedTheAccessKey) {
    TestSink sink;
    Scheduler sched;
    Stm32f0Iwdg w(sink, sched, [](Time, const char *) {});
    w.write(iwdg::RLR, 4, 5, 0);
    EXPECT_EQ(w.read(iwdg::RLR, 4, 0), 0xFFFu);
    EXPECT_EQ(sink.errors.size(), 1u);
}
