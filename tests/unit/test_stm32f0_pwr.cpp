// SPDX-License-Identifier: MIT
// PWR per RM0091 section 5: registers, the backup domain's DBP (5.1.4), the PVD against the
// thresholds of DS9826 table 23 with their hysteresis and EXTI line 16 (5.2.3), and
// the low-power configuration bits (5.3, 5.4).
#include <gtest/gtest.h>

#include "chip_host.hpp"
#include "hil/stm32f072.hpp"
#include "hil/stm32f0_pwr.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::pwr;

namespace {
struct Pwr : ::testing::Test {
    TestSink sink;
    std::vector<bool> pvd;
    Stm32f0Pwr p{sink, [this](bool level, Time) { pvd.push_back(level); }};
};
}  // namespace

// 5.4: reset values; VREFINTRDY reads 1 once the regulator is up.
TEST_F(Pwr, ResetValues) {
    EXPECT_EQ(p.read(CR, 4, 0), 0u);
    EXPECT_EQ(p.read(CSR, 4, 0), VREFINTRDY.bit());
    EXPECT_FALSE(p.backup_writable());
    p.write(CR, 4, DBP.bit(), 0);
    EXPECT_TRUE(p.backup_writable());
    p.reset(0);
    EXPECT_FALSE(p.backup_writable()) << "a system reset clears DBP";
}

// 5.2.3, DS9826 table 23 at PLS = 0 (rising 2.18 V, falling 2.08 V): PVDO sets below the falling
// threshold and clears above the rising one; each change is an edge of the PVD output.
TEST_F(Pwr, PvdHysteresisAtLevel0) {
    p.write(CR, 4, PVDE.bit(), 0);
    EXPECT_EQ(p.read(CSR, 4, 0) & PVDO.bit(), 0u) << "3.3 V";
    p.set_vdd(2.10, 0);
    EXPECT_EQ(p.read(CSR, 4, 0) & PVDO.bit(), 0u) << "2.10 V is above the falling threshold";
    p.set_vdd(2.05, 0);
    EXPECT_TRUE(p.read(CSR, 4, 0) & PVDO.bit());
    p.set_vdd(2.15, 0);
    EXPECT_TRUE(p.read(CSR, 4, 0) & PVDO.bit()) << "2.15 V is below the rising threshold";
    p.set_vdd(2.20, 0);
    EXPECT_EQ(p.read(CSR, 4, 0) & PVDO.bit(), 0u);
    EXPECT_EQ(pvd, (std::vector<bool>{true, false}));
}

// PLS = 7 (rising 2.88 V, falling 2.78 V) and PVDE off: no output.
TEST_F(Pwr, PvdLevel7AndDisabled) {
    p.set_vdd(2.80, 0);
    p.write(CR, 4, PVDE.bit() | PLS.put(0, 7), 0);
    EXPECT_EQ(p.read(CSR, 4, 0) & PVDO.bit(), 0u);
    p.set_vdd(2.70, 0);
    EXPECT_TRUE(p.read(CSR, 4, 0) & PVDO.bit());
    p.write(CR, 4, PLS.put(0, 7), 0);
    EXPECT_EQ(p.read(CSR, 4, 0) & PVDO.bit(), 0u) << "PVDE = 0";
}

// 5.4.1: LPDS and PDDS are stored (what a deep sleep enters, test_stm32f0_lowpower.cpp), not
// a gap any more; CWUF and CSBF read 0; PVDO is read-only.
TEST_F(Pwr, LowPowerBitsStoredAndFlagsReadOnly) {
    p.write(CR, 4, DBP.bit() | PDDS.bit() | LPDS.bit() | CWUF.bit() | CSBF.bit(), 0);
    EXPECT_EQ(p.read(CR, 4, 0), DBP.bit() | PDDS.bit() | LPDS.bit());
    EXPECT_TRUE(sink.gaps.empty());
    EXPECT_EQ(p.deep_sleep(0), DeepSleep::standby);
    p.write(CR, 4, LPDS.bit(), 0);
    EXPECT_EQ(p.deep_sleep(0), DeepSleep::stop_low_power_regulator);
    p.write(CSR, 4, PVDO.bit() | SBF.bit(), 0);
    EXPECT_EQ(sink.errors.size(), 1u) << "PVDO and SBF are read-only";
    EXPECT_EQ(p.read(CSR, 4, 0) & (SBF.bit() | WUF.bit()), 0u);
    p.write(CSR, 4, p.read(CSR, 4, 0) | EWUP.put(0, 1), 0);  // HAL_PWR_EnableWakeUpPin: VREFINTRDY written back
    EXPECT_EQ(sink.errors.size(), 1u) << "writing back what the read-only bits read is no mistake";
    EXPECT_EQ(p.read(CSR, 4, 0) & EWUP.mask(), EWUP.put(0, 1));
}

// On the chip: PWR behind APB1ENR.PWREN (bit 28); the PVD rising edge on EXTI line 16 reaches
// NVIC line 1 (PVD_VDDIO2).
TEST(PwrChip, ClockEnableAndPvdInterrupt) {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    bool line1 = false;
    Stm32f072 chip{sink, sched, bus, test_host([&](unsigned line, bool level) {
                       if (line == 1) line1 = level;
                   })};
    chip.write(0x40007000u, 4, DBP.bit(), 0);
    EXPECT_EQ(sink.errors.size(), 1u) << "PWR written with its clock off";
    chip.write(0x4002101Cu, 4, 1u << 28, 0);
    chip.write(0x40010400u + 0x00, 4, exti::kImr.reset() | 1u << 16, 0);
    chip.write(0x40010400u + 0x08, 4, 1u << 16, 0);
    chip.write(0x40007000u, 4, PVDE.bit() | PLS.put(0, 3), 0);  // 2.48 / 2.38 V
    chip.pwr.set_vdd(2.30, 1);
    EXPECT_TRUE(line1);
    EXPECT_EQ(sink.errors.size(), 1u);
}
