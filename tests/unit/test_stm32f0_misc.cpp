// SPDX-License-Identifier: MIT
// GPIO (RM0091 8.4), FLASH (3), IWDG (25.3) and WWDG (24) behaviour.
#include <gtest/gtest.h>

#include <cstring>

#include "hil/stm32f0_flash.hpp"
#include "hil/stm32f0_gpio.hpp"
#include "hil/stm32f0_iwdg.hpp"
#include "hil/stm32f0_wwdg.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
// A flash array in a vector, as the host keeps it, with the FLASH model on top.
struct FlashBench {
    TestSink sink;
    Scheduler sched;
    std::vector<uint8_t> array = std::vector<uint8_t>(flash::kSize, 0xFF);
    bool irq = false;
    Stm32f0Flash f{sink, sched, [this](bool l) { irq = l; },
                   FlashArray{[this](uint32_t off, void *buf, unsigned n) {
                                  std::memcpy(buf, array.data() + off, n);
                                  return true;
                              },
                              [this](uint32_t off, const void *buf, unsigned n) {
                                  std::memcpy(array.data() + off, buf, n);
                                  return true;
                              }}};
    void unlock() {
        f.write(flash::KEYR, 4, flash::kKey1, 0);
        f.write(flash::KEYR, 4, flash::kKey2, 0);
    }
    uint16_t half(uint32_t off) const { return static_cast<uint16_t>(array[off] | array[off + 1] << 8); }
};
}  // namespace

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
    FlashBench fb;
    Stm32f0Flash &f = fb.f;
    EXPECT_TRUE(flash::LOCK.on(f.read(flash::CR, 4, 0)));
    f.write(flash::KEYR, 4, flash::kKey1, 0);
    f.write(flash::KEYR, 4, flash::kKey2, 0);
    EXPECT_FALSE(flash::LOCK.on(f.read(flash::CR, 4, 0)));
}

TEST(Flash, WrongKeyLocksUntilReset) {
    FlashBench fb;
    Stm32f0Flash &f = fb.f;
    f.write(flash::KEYR, 4, 0x12345678, 0);
    f.write(flash::KEYR, 4, flash::kKey1, 0);
    f.write(flash::KEYR, 4, flash::kKey2, 0);
    EXPECT_TRUE(flash::LOCK.on(f.read(flash::CR, 4, 0)));
    f.reset(0);
    f.write(flash::KEYR, 4, flash::kKey1, 0);
    f.write(flash::KEYR, 4, flash::kKey2, 0);
    EXPECT_FALSE(flash::LOCK.on(f.read(flash::CR, 4, 0)));
}

TEST(Flash, HalfWordProgramSetsBsyThenEop) {
    FlashBench fb;
    fb.unlock();
    fb.f.write(flash::CR, 4, flash::PG.bit(), 0);
    ASSERT_TRUE(fb.f.program(0x1F800, 2, 0x1234, 1000));
    EXPECT_EQ(fb.half(0x1F800), 0x1234);
    EXPECT_TRUE(flash::BSY.on(fb.f.read(flash::SR, 4, 1000)));
    run_until(fb.sched, 1000 + 53'500);  // RM0091 3.2.2; datasheet tPROG typical 53.5 us
    const uint32_t sr = fb.f.read(flash::SR, 4, 60'000);
    EXPECT_FALSE(flash::BSY.on(sr));
    EXPECT_TRUE(flash::EOP.on(sr));
    fb.f.write(flash::SR, 4, flash::EOP.bit(), 60'000);  // write 1 to clear
    EXPECT_FALSE(flash::EOP.on(fb.f.read(flash::SR, 4, 60'000)));
}

TEST(Flash, ProgrammingNeedsPgAndHalfWords) {
    FlashBench fb;
    EXPECT_TRUE(fb.f.program(0x100, 2, 0x0000, 0));  // PG = 0: ignored, logged
    EXPECT_EQ(fb.half(0x100), 0xFFFF);
    EXPECT_EQ(fb.sink.errors.size(), 1u);
    fb.unlock();
    fb.f.write(flash::CR, 4, flash::PG.bit(), 0);
    EXPECT_FALSE(fb.f.program(0x100, 4, 0x0, 0));  // a word store is a bus error
    EXPECT_FALSE(fb.f.program(0x101, 1, 0x0, 0));
    EXPECT_EQ(fb.half(0x100), 0xFFFF);
}

TEST(Flash, ProgrammingAWrittenHalfWordIsPgerr) {
    FlashBench fb;
    fb.unlock();
    fb.f.write(flash::CR, 4, flash::PG.bit() | flash::ERRIE.bit(), 0);
    fb.f.program(0x200, 2, 0x00F0, 0);
    run_until(fb.sched, 100'000);
    fb.f.program(0x200, 2, 0x000F, 100'000);  // not erased, not 0x0000
    EXPECT_TRUE(flash::PGERR.on(fb.f.read(flash::SR, 4, 100'000)));
    EXPECT_EQ(fb.half(0x200), 0x00F0);
    EXPECT_TRUE(fb.irq);  // ERRIE
    fb.f.write(flash::SR, 4, flash::PGERR.bit(), 100'000);
    EXPECT_FALSE(fb.irq);
    fb.f.program(0x200, 2, 0x0000, 100'000);  // 0x0000 may always be written
    EXPECT_EQ(fb.half(0x200), 0x0000);
}

TEST(Flash, PageEraseClearsOnePageAndTakesMilliseconds) {
    FlashBench fb;
    std::fill(fb.array.begin(), fb.array.end(), 0x00);
    fb.unlock();
    fb.f.write(flash::CR, 4, flash::PER.bit(), 0);
    fb.f.write(flash::AR, 4, flash::kBase + 63 * flash::kPageSize + 0x10, 0);  // any address in page 63
    fb.f.write(flash::CR, 4, flash::PER.bit() | flash::STRT.bit(), 0);
    EXPECT_EQ(fb.half(63 * flash::kPageSize), 0xFFFF);
    EXPECT_EQ(fb.half(63 * flash::kPageSize + flash::kPageSize - 2), 0xFFFF);
    EXPECT_EQ(fb.half(62 * flash::kPageSize + flash::kPageSize - 2), 0x0000);
    EXPECT_TRUE(flash::BSY.on(fb.f.read(flash::SR, 4, 39'000'000)));
    fb.f.write(flash::CR, 4, 0, 39'000'000);  // refused while BSY
    EXPECT_TRUE(flash::PER.on(fb.f.read(flash::CR, 4, 39'000'000)));
    run_until(fb.sched, 40'000'000);
    EXPECT_FALSE(flash::BSY.on(fb.f.read(flash::SR, 4, 40'000'000)));
    EXPECT_FALSE(flash::STRT.on(fb.f.read(flash::CR, 4, 40'000'000)));
}

TEST(Flash, AHeldEraseKeepsBsyUntilTheHoldEndsThenSetsEop) {
    FlashBench fb;
    const Time hold_end = 500'000'000;
    fb.f.erase_held_until = [&](Time t) { return t < hold_end ? hold_end : t; };
    fb.unlock();
    fb.f.write(flash::CR, 4, flash::PER.bit(), 0);
    fb.f.write(flash::AR, 4, flash::kBase + 63 * flash::kPageSize, 0);
    fb.f.write(flash::CR, 4, flash::PER.bit() | flash::STRT.bit(), 0);
    run_until(fb.sched, 499'000'000);  // far past the 40 ms an erase takes at most
    uint32_t sr = fb.f.read(flash::SR, 4, 499'000'000);
    EXPECT_TRUE(flash::BSY.on(sr));
    EXPECT_FALSE(flash::EOP.on(sr));
    run_until(fb.sched, hold_end);
    sr = fb.f.read(flash::SR, 4, hold_end);
    EXPECT_FALSE(flash::BSY.on(sr));
    EXPECT_TRUE(flash::EOP.on(sr));
    // An erase started after the hold takes its usual 40 ms again.
    fb.f.write(flash::SR, 4, flash::EOP.bit(), hold_end);
    fb.f.write(flash::CR, 4, flash::PER.bit() | flash::STRT.bit(), hold_end);
    run_until(fb.sched, hold_end + 40'000'000);
    EXPECT_FALSE(flash::BSY.on(fb.f.read(flash::SR, 4, hold_end + 40'000'000)));
    EXPECT_TRUE(fb.sink.errors.empty()) << fb.sink.errors.front();
}

TEST(Flash, ContentsSurviveResetRegistersDoNot) {
    FlashBench fb;
    fb.unlock();
    fb.f.write(flash::CR, 4, flash::PG.bit(), 0);
    fb.f.program(0x400, 2, 0xBEEF, 0);
    fb.f.reset(1'000'000);
    EXPECT_EQ(fb.half(0x400), 0xBEEF);
    EXPECT_TRUE(flash::LOCK.on(fb.f.read(flash::CR, 4, 1'000'000)));
    EXPECT_EQ(fb.f.read(flash::SR, 4, 1'000'000), 0u);
}

TEST(Flash, FactoryOptionBytes) {
    FlashBench fb;
    EXPECT_EQ(fb.f.option_word(0), 0x00FF55AAu);  // RDP level 0, USER 0xFF
    EXPECT_EQ(fb.f.read(flash::OBR, 4, 0), 0xFFFFFF00u);
    EXPECT_EQ(fb.f.read(flash::WRPR, 4, 0), 0xFFFFFFFFu);
}

TEST(Flash, PrefetchStatusFollowsEnable) {
    FlashBench fb;
    Stm32f0Flash &f = fb.f;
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


namespace {
struct WwdgBench {
    TestSink sink;
    Scheduler sched;
    bool irq = false;
    int resets = 0;
    uint64_t pclk_hz = 48'000'000;
    Stm32f0Wwdg w{sink, sched, [this](bool l) { irq = l; }, [this] { return pclk_hz; },
                  [this](Time, const char *) { ++resets; }};
};
constexpr Time kTick = 85'333;  // 4096 PCLK cycles at 48 MHz, WDGTB 0
}  // namespace

TEST(Wwdg, ResetValuesAndFreeRunningCounter) {
    WwdgBench b;
    EXPECT_EQ(b.w.read(wwdg::CR, 4, 0), 0x7Fu);
    EXPECT_EQ(b.w.read(wwdg::CFR, 4, 0), 0x7Fu);
    EXPECT_EQ(b.w.read(wwdg::CR, 4, 10 * kTick + 10), 0x75u) << "the counter counts down even when not enabled";
}

TEST(Wwdg, EnabledResetsWhenT6Falls) {
    WwdgBench b;
    b.w.write(wwdg::CR, 4, wwdg::WDGA.bit() | 0x41u, 0);  // two ticks above the reset
    b.sched.run_due(kTick + 1);
    EXPECT_EQ(b.resets, 0);
    b.sched.run_due(2 * kTick + 10);
    EXPECT_EQ(b.resets, 1) << "no reset when the counter passed 0x40 -> 0x3F";
}

TEST(Wwdg, RefreshAboveTheWindowResets) {
    WwdgBench b;
    b.w.write(wwdg::CFR, 4, 0x50u, 0);                    // window 0x50
    b.w.write(wwdg::CR, 4, wwdg::WDGA.bit() | 0x7Fu, 0);  // counter 0x7F > 0x50
    b.w.write(wwdg::CR, 4, wwdg::WDGA.bit() | 0x7Fu, kTick);
    EXPECT_EQ(b.resets, 1);
}

TEST(Wwdg, EarlyWakeupInterruptAt0x40) {
    WwdgBench b;
    b.w.write(wwdg::CFR, 4, wwdg::EWI.bit() | 0x7Fu, 0);
    b.w.write(wwdg::CR, 4, wwdg::WDGA.bit() | 0x42u, 0);
    b.sched.run_due(2 * kTick + 10);
    EXPECT_TRUE(b.irq);
    EXPECT_TRUE(wwdg::EWIF.on(b.w.read(wwdg::SR, 4, 2 * kTick + 10)));
    b.w.write(wwdg::SR, 4, 0, 2 * kTick + 20);  // rc_w0
    EXPECT_FALSE(b.irq);
    EXPECT_EQ(b.resets, 0);
}

TEST(Wwdg, PclkChangeSlowsTheCounterFromThen) {
    WwdgBench b;
    b.w.write(wwdg::CR, 4, 0x7Fu, 0);
    EXPECT_EQ(b.w.read(wwdg::CR, 4, 4 * kTick + 10), 0x7Bu);
    b.pclk_hz = 8'000'000;  // SYSCLK back to HSI: each tick is 6 times longer
    b.w.clock_changed(4 * kTick + 10);
    EXPECT_EQ(b.w.read(wwdg::CR, 4, 4 * kTick + 6 * kTick - 100), 0x7Bu) << "the old rate must not run on";
    EXPECT_EQ(b.w.read(wwdg::CR, 4, 4 * kTick + 6 * kTick + 100), 0x7Au);
}

// RM0091 25.3: the counter is clocked by PCLK divided by 4096 x 2^WDGTB, so the divider
// counts PCLK periods: those counted before a PCLK change stay counted, and only the rest of
// the step runs at the new rate (a switch half-way through a step leaves half a step of
// PCLK periods, 2048, at the new PCLK).
TEST(Wwdg, PclkChangeMidStepKeepsThePeriodsCounted) {
    WwdgBench b;
    b.w.write(wwdg::CFR, 4, wwdg::EWI.bit() | 0x7Fu, 0);
    b.w.write(wwdg::CR, 4, wwdg::WDGA.bit() | 0x7Fu, 0);
    const Time half = kTick / 2;                      // 2048 periods of 48 MHz
    const Time rest = cycles_to_ns(2048, 8'000'000);  // the other 2048 at 8 MHz: 256 us
    const Time at = 4 * kTick + half;
    EXPECT_EQ(b.w.read(wwdg::CR, 4, at), 0x80u | 0x7Bu);
    b.pclk_hz = 8'000'000;
    b.w.clock_changed(at);
    EXPECT_EQ(b.w.read(wwdg::CR, 4, at + rest - 200), 0x80u | 0x7Bu);
    EXPECT_EQ(b.w.read(wwdg::CR, 4, at + rest + 200), 0x80u | 0x7Au)
        << "the half step counted at 48 MHz was lost: the decrement came a whole 8 MHz step after the last one";
    // EWIF at 0x40: 0x7A - 0x40 = 58 more steps of 4096 periods at 8 MHz (512 us).
    const Time ewif = at + rest + 58 * cycles_to_ns(4096, 8'000'000);
    b.sched.run_due(ewif - 200);
    EXPECT_FALSE(b.irq);
    b.sched.run_due(ewif + 200);
    EXPECT_TRUE(b.irq);
}

// The scheduler runs callbacks earliest first, ties by lowest id, and follows re-arming
// and cancelling of the earliest slot (it keeps the earliest rather than searching).
TEST(Scheduler, EarliestFirstTiesByIdAndFollowsRearming) {
    hil::Scheduler s;
    std::vector<int> order;
    hil::Scheduler::Id ids[4];
    for (int i = 0; i < 4; ++i) ids[i] = s.add([&order, i](hil::Time) { order.push_back(i); });
    EXPECT_EQ(s.next(), hil::kNever);
    s.at(ids[2], 100);
    s.at(ids[1], 100);  // a tie: the lower id runs first
    s.at(ids[3], 50);
    EXPECT_EQ(s.next(), 50);
    s.at(ids[3], 300);  // the earliest moves later
    EXPECT_EQ(s.next(), 100);
    s.at(ids[0], 200);
    s.cancel(ids[1]);  // the earliest is cancelled
    EXPECT_EQ(s.next(), 100);
    s.run_due(250);
    EXPECT_EQ(order, (std::vector<int>{2, 0}));
    EXPECT_EQ(s.next(), 300);
    s.run_due(1000);
    EXPECT_EQ(order, (std::vector<int>{2, 0, 3}));
    EXPECT_EQ(s.next(), hil::kNever);
}
