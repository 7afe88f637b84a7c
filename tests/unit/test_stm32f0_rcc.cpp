// SPDX-License-Identifier: MIT
// RCC per RM0091 section 6: ready bits follow enables after the start-up time,
// the SYSCLK switch waits for its source, PLL configuration is locked while on.
#include <gtest/gtest.h>

#include "hil/stm32f0_rcc.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::rcc;

struct RccTest : ::testing::Test {
    TestSink sink;
    Scheduler sched;
    int clock_changes = 0;
    Stm32f0Rcc rcc{sink, sched, [this](Time) { ++clock_changes; }};
};

TEST_F(RccTest, ResetStateIsHsiReady) {
    const uint32_t cr = rcc.read(CR, 4, 0);
    EXPECT_TRUE(HSION.on(cr));
    EXPECT_TRUE(HSIRDY.on(cr));
    EXPECT_FALSE(PLLRDY.on(cr));
    EXPECT_EQ(SWS.get(rcc.read(CFGR, 4, 0)), kHsi);
    EXPECT_EQ(rcc.sysclk_hz(), 8'000'000u);
    EXPECT_EQ(rcc.read(AHBENR, 4, 0), 0x14u);  // SRAMEN | FLITFEN
}

TEST_F(RccTest, PllReadyOnlyAfterLockTime) {
    rcc.write(CFGR, 4, PLLMUL.put(0, 10), 1000);  // HSI/2 x12
    rcc.write(CR, 4, rcc.read(CR, 4, 1000) | PLLON.bit(), 1000);
    EXPECT_FALSE(PLLRDY.on(rcc.read(CR, 4, 1000 + 199'000))) << "PLLRDY before tLOCK = 200 us";
    EXPECT_TRUE(PLLRDY.on(rcc.read(CR, 4, 1000 + 200'000)));
}

TEST_F(RccTest, SwitchWaitsForPllThenClocksAre48MHz) {
    rcc.write(CFGR, 4, PLLMUL.put(0, 10), 0);
    rcc.write(CR, 4, rcc.read(CR, 4, 0) | PLLON.bit(), 0);
    rcc.write(CFGR, 4, SW.put(PLLMUL.put(0, 10), kPll), 10'000);
    EXPECT_EQ(SWS.get(rcc.read(CFGR, 4, 10'000)), kHsi) << "switched before the PLL locked";
    run_until(sched, 300'000);
    EXPECT_EQ(SWS.get(rcc.read(CFGR, 4, 300'000)), kPll);
    EXPECT_EQ(rcc.sysclk_hz(), 48'000'000u);
    EXPECT_EQ(rcc.timclk_hz(), 48'000'000u);
    EXPECT_GE(clock_changes, 1);
}

TEST_F(RccTest, PllConfigurationIgnoredWhilePllOn) {
    rcc.write(CFGR, 4, PLLMUL.put(0, 4), 0);
    rcc.write(CR, 4, rcc.read(CR, 4, 0) | PLLON.bit(), 0);
    rcc.write(CFGR, 4, PLLMUL.put(0, 10), 1000);
    EXPECT_EQ(PLLMUL.get(rcc.read(CFGR, 4, 1000)), 4u);
    ASSERT_EQ(sink.errors.size(), 1u);
}

TEST_F(RccTest, ApbPrescalerDoublesTimerClock) {
    rcc.write(CFGR, 4, PPRE.put(0, 4), 0);  // APB /2
    EXPECT_EQ(rcc.pclk_hz(), 4'000'000u);
    EXPECT_EQ(rcc.timclk_hz(), 8'000'000u);
}

TEST_F(RccTest, HseReadyAfterStartupAndFeedsThePll) {
    rcc.write(CR, 4, rcc.read(CR, 4, 0) | HSEON.bit(), 0);
    EXPECT_FALSE(HSERDY.on(rcc.read(CR, 4, 1'999'000))) << "HSERDY before tsu(HSE) = 2 ms";
    EXPECT_TRUE(HSERDY.on(rcc.read(CR, 4, 2'000'000)));
    rcc.write(CFGR2, 4, 1, 2'000'000);                                  // PREDIV /2
    rcc.write(CFGR, 4, PLLSRC.put(PLLMUL.put(0, 10), 2), 2'000'000);   // HSE/PREDIV x12
    rcc.write(CR, 4, rcc.read(CR, 4, 2'000'000) | PLLON.bit(), 2'000'000);
    EXPECT_TRUE(PLLRDY.on(rcc.read(CR, 4, 2'200'000)));
    rcc.write(CFGR, 4, SW.put(PLLSRC.put(PLLMUL.put(0, 10), 2), kPll), 2'200'000);
    EXPECT_EQ(rcc.sysclk_hz(), 48'000'000u);
}

TEST_F(RccTest, FailedCrystalNeverReadyAndItsPllNeverLocks) {
    rcc.crystal_fails = [](Time) { return true; };
    rcc.write(CR, 4, rcc.read(CR, 4, 0) | HSEON.bit(), 0);
    EXPECT_FALSE(HSERDY.on(rcc.read(CR, 4, 50'000'000)));
    rcc.write(CFGR, 4, PLLSRC.put(PLLMUL.put(0, 10), 2), 50'000'000);
    rcc.write(CR, 4, rcc.read(CR, 4, 50'000'000) | PLLON.bit(), 50'000'000);
    EXPECT_FALSE(PLLRDY.on(rcc.read(CR, 4, 60'000'000))) << "a PLL without an input clock must not lock";
}

TEST_F(RccTest, APllSwitchedOnWhileItFailsNeverLocksAndSysclkStaysOnHsi) {
    const Time fails_until = 100'000'000;
    rcc.pll_fails = [&](Time t) { return t < fails_until; };
    rcc.write(CFGR, 4, PLLMUL.put(0, 10), 0);  // HSI/2 x12
    rcc.write(CR, 4, rcc.read(CR, 4, 0) | PLLON.bit(), 0);
    rcc.write(CFGR, 4, SW.put(PLLMUL.put(0, 10), kPll), 0);
    run_until(sched, 150'000'000);  // past the fault's end too: PLLON came while it held
    EXPECT_FALSE(PLLRDY.on(rcc.read(CR, 4, 150'000'000)));
    EXPECT_EQ(SWS.get(rcc.read(CFGR, 4, 150'000'000)), kHsi) << "RM0091 6.2.6: no switch to a source that is not ready";
    EXPECT_EQ(rcc.sysclk_hz(), 8'000'000u);
    // Off and on again once the fault is over: it locks in its 200 us.
    rcc.write(CFGR, 4, PLLMUL.put(0, 10), 150'000'000);
    rcc.write(CR, 4, rcc.read(CR, 4, 150'000'000) & ~PLLON.bit(), 150'000'000);
    rcc.write(CR, 4, rcc.read(CR, 4, 150'000'000) | PLLON.bit(), 150'000'000);
    EXPECT_TRUE(PLLRDY.on(rcc.read(CR, 4, 150'200'000)));
}

TEST_F(RccTest, APllThatLockedKeepsItsLockWhenTheFaultStartsLater) {
    rcc.pll_fails = [](Time t) { return t >= 1'000'000; };
    rcc.write(CFGR, 4, PLLMUL.put(0, 10), 0);
    rcc.write(CR, 4, rcc.read(CR, 4, 0) | PLLON.bit(), 0);
    EXPECT_TRUE(PLLRDY.on(rcc.read(CR, 4, 5'000'000)));
}

namespace {
// SYSCLK = HSE / 2 x 12 = 48 MHz at 2.2 ms, as the flight firmware sets it.
void run_on_hse_pll(Stm32f0Rcc &rcc) {
    rcc.write(CR, 4, rcc.read(CR, 4, 0) | HSEON.bit(), 0);
    rcc.write(CFGR2, 4, 1, 2'000'000);
    rcc.write(CFGR, 4, PLLSRC.put(PLLMUL.put(0, 10), 2), 2'000'000);
    rcc.write(CR, 4, rcc.read(CR, 4, 2'000'000) | PLLON.bit(), 2'000'000);
    rcc.write(CFGR, 4, SW.put(PLLSRC.put(PLLMUL.put(0, 10), 2), kPll), 2'200'000);
}
}  // namespace

TEST_F(RccTest, ClockSecuritySystemMovesSysclkToHsiAndRaisesNmi) {
    bool nmi = false, crystal_ok = true;
    rcc.nmi = [&](bool l) { nmi = l; };
    rcc.crystal_fails = [&](Time) { return !crystal_ok; };
    run_on_hse_pll(rcc);
    ASSERT_EQ(rcc.sysclk_hz(), 48'000'000u);
    rcc.write(CR, 4, rcc.read(CR, 4, 3'000'000) | CSSON.bit(), 3'000'000);
    crystal_ok = false;
    rcc.crystal_stopped(5'000'000);
    EXPECT_TRUE(nmi) << "CSSI is linked to the NMI (RM0091 6.2.7)";
    EXPECT_TRUE(CSSF.on(rcc.read(CIR, 4, 5'000'000)));
    EXPECT_EQ(SWS.get(rcc.read(CFGR, 4, 5'000'000)), kHsi);
    EXPECT_EQ(rcc.sysclk_hz(), 8'000'000u);
    const uint32_t cr = rcc.read(CR, 4, 5'000'000);
    EXPECT_FALSE(HSEON.on(cr)) << "the CSS switches HSE off";
    EXPECT_FALSE(PLLON.on(cr)) << "and the PLL it fed";
    rcc.write(CIR, 4, 1u << 23, 5'010'000);  // CSSC
    EXPECT_FALSE(CSSF.on(rcc.read(CIR, 4, 5'010'000)));
    EXPECT_FALSE(nmi);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST_F(RccTest, CrystalLossWithoutCssIsLoud) {
    bool nmi = false, crystal_ok = true;
    rcc.nmi = [&](bool l) { nmi = l; };
    rcc.crystal_fails = [&](Time) { return !crystal_ok; };
    run_on_hse_pll(rcc);
    crystal_ok = false;
    rcc.crystal_stopped(5'000'000);
    EXPECT_FALSE(nmi);
    EXPECT_FALSE(sink.gaps.empty()) << "a SYSCLK without a clock (CSSON=0) must be reported (a stopped core is not modelled)";
}

TEST_F(RccTest, ReadyInterruptFlagsOnlyWithTheirEnable) {
    bool irq = false;
    rcc.irq = [&](bool l) { irq = l; };
    rcc.write(CIR, 4, PLLRDYF.bit() << kCirEnableShift, 0);  // PLLRDYIE
    rcc.write(CFGR, 4, PLLMUL.put(0, 10), 0);
    rcc.write(CR, 4, rcc.read(CR, 4, 0) | PLLON.bit(), 1000);
    run_until(sched, 1000 + 199'000);
    EXPECT_FALSE(irq);
    run_until(sched, 1000 + 200'000);
    EXPECT_TRUE(PLLRDYF.on(rcc.read(CIR, 4, 201'000))) << "PLLRDYF at the lock time (RM0091 6.4.3)";
    EXPECT_TRUE(irq);
    rcc.write(CIR, 4, (PLLRDYF.bit() << kCirEnableShift) | (PLLRDYF.bit() << kCirClearShift), 202'000);
    EXPECT_FALSE(irq);
    rcc.write(CR, 4, rcc.read(CR, 4, 202'000) | HSEON.bit(), 202'000);  // HSERDYIE off: no flag
    run_until(sched, 3'000'000);
    EXPECT_FALSE(HSERDYF.on(rcc.read(CIR, 4, 3'000'000)));
}

// RM0091 6.2 (watchdog clock): the IWDG forces the LSI on; LSIRDY after tsu(LSI) (85 us);
// LSION reads 1 and cannot be cleared while forced. An LSI that LSION started earlier keeps
// running and stays ready; the system reset ends the forcing.
TEST_F(RccTest, IwdgForcesTheLsiOnUntilReset) {
    rcc.force_lsi_on(1'000);
    EXPECT_EQ(rcc.read(CSR, 4, 1'000) & (LSION.bit() | LSIRDY.bit()), LSION.bit());
    EXPECT_FALSE(LSIRDY.on(rcc.read(CSR, 4, 85'999)));
    EXPECT_TRUE(LSIRDY.on(rcc.read(CSR, 4, 86'000)));
    rcc.write(CSR, 4, 0, 100'000);
    EXPECT_EQ(rcc.read(CSR, 4, 100'000) & (LSION.bit() | LSIRDY.bit()), LSION.bit() | LSIRDY.bit())
        << "clearing LSION stopped the LSI the IWDG forces on";
    rcc.system_reset(200'000, Stm32f0Rcc::ResetCause::Iwdg);
    EXPECT_EQ(rcc.read(CSR, 4, 200'000) & (LSION.bit() | LSIRDY.bit()), 0u);

    rcc.write(CSR, 4, LSION.bit(), 300'000);  // started by software, then forced: ready from the first start
    rcc.force_lsi_on(350'000);
    EXPECT_TRUE(LSIRDY.on(rcc.read(CSR, 4, 385'000)));
    rcc.write(CSR, 4, 0, 400'000);
    EXPECT_TRUE(LSIRDY.on(rcc.read(CSR, 4, 400'000))) << "clearing LSION under the IWDG restarted the LSI";
    EXPECT_TRUE(sink.errors.empty());
}
