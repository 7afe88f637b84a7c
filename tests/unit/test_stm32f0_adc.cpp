// SPDX-License-Identifier: MIT
// The ADC per RM0091 section 13, on the chip's composition (clock from RCC, pins from GPIO,
// calibration values in system memory, DMA channel 1), checked against numbers the model was
// not derived from: the datasheet's conversion and calibration times at 14 MHz (DS9826's
// ADC characteristics: tCONV 1 us at 1.5 cycles, 18 us at 239.5; tCAL 5.9 us), and the readings firmware
// makes of VDDA and the die temperature with the formulas of RM0091 A.7.16 and 13.9, fed
// from the factory calibration values it reads back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <tuple>
#include <vector>

#include "chip_host.hpp"
#include "hil/stm32f072.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::adc;

namespace {
constexpr uint32_t kApb2Enr = 0x40021018u, kAhbEnr = 0x40021014u, kCr2 = 0x40021034u, kGpioA = 0x48000000u;
constexpr uint32_t kDma = 0x40020000u, kSyscfg = 0x40010000u;
constexpr uint32_t kAdcEn = 1u << 9, kDmaEn = 1u, kGpioAEn = 1u << 17;

struct AdcChip {
    bool nvic[33] = {};
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    std::map<uint32_t, uint16_t> ram;  // half-words the DMA stored
    Stm32f072 chip{sink, sched, bus,
                   [this] {
                       auto h = test_host([this](unsigned line, bool level) { nvic[line] = level; });
                       h.mem_write = [this](uint32_t a, const void *b, unsigned n) {
                           uint16_t v = 0;
                           std::memcpy(&v, b, n < 2 ? n : 2);
                           ram[a] = v;
                           return true;
                       };
                       return h;
                   }()};
    std::map<unsigned, double> volts;  // PAx volts
    Time now = 0;
    AdcChip() {
        chip.analog_in = [this](unsigned port, unsigned pin, Time) {
            const auto it = volts.find(pin);
            return port == 0 && it != volts.end() ? it->second : std::nan("");
        };
        wr(kApb2Enr, kAdcEn);
        wr(kAhbEnr, kGpioAEn | kDmaEn | 0x14u);  // keep SRAM and FLITF enabled as at reset
        wr(kGpioA + 0x00, 0xFFFFu | 0x28000000u);  // PA0-PA7 analog; SWD pins as at reset
    }
    uint32_t rd(uint32_t a) {
        uint32_t v = 0;
        chip.read(a, 4, now, v);
        return v;
    }
    uint16_t rd16(uint32_t a) {
        uint32_t v = 0;
        chip.read(a, 2, now, v);
        return static_cast<uint16_t>(v);
    }
    void wr(uint32_t a, uint32_t v) { chip.write(a, 4, v, now); }
    uint32_t reg(uint32_t off) { return rd(kBase + off); }
    void set(uint32_t off, uint32_t v) { wr(kBase + off, v); }
    void run_to(Time t) {
        for (;;) {
            const Time n = sched.next();
            if (n > t) break;
            sched.run_due(n);
            now = n;
            chip.service_dma(now);
        }
        now = t;
        chip.service_dma(now);
    }
    // Polls a flag as HAL does, stepping 10 ns; returns the time it rose (kNever: within limit).
    Time wait_for(uint32_t off, uint32_t mask, bool level, Time limit) {
        for (Time end = now + limit; now <= end; run_to(now + 10))
            if (((reg(off) & mask) != 0) == level) return now;
        return kNever;
    }
    // HAL_ADCEx_Calibration_Start, then ADC_Enable.
    void calibrate_and_enable() {
        set(CR, ADCAL.bit());
        ASSERT_NE(wait_for(CR, ADCAL.bit(), false, 100'000), kNever);
        set(CR, ADEN.bit());
        ASSERT_NE(wait_for(ISR, ADRDY.bit(), true, 100'000), kNever);
    }
    uint16_t convert_one() {  // software start, poll EOC, read DR
        set(CR, ADSTART.bit());
        EXPECT_NE(wait_for(ISR, EOC.bit(), true, 100'000), kNever);
        return static_cast<uint16_t>(reg(DR));
    }
};
}  // namespace

// 13.12: reset values; TR is 0x0FFF0000.
TEST(Adc, ResetValues) {
    AdcChip c;
    for (uint32_t off : {ISR, IER, CR, CFGR1, CFGR2, SMPR, CHSELR, DR, CCR}) EXPECT_EQ(c.reg(off), 0u) << off;
    EXPECT_EQ(c.reg(TR), 0x0FFF0000u);
    EXPECT_TRUE(c.sink.errors.empty());
}

// 13.4.1 and DS9826's ADC characteristics: calibration takes 83 ADC cycles (5.9 us at 14 MHz, the HSI14 the ADC
// switches on by itself while HSI14DIS = 0), then CALFACT is in DR[6:0].
TEST(Adc, CalibrationTimeAndFactor) {
    AdcChip c;
    c.set(CR, ADCAL.bit());
    EXPECT_TRUE(ADCAL.on(c.reg(CR)));
    const Time done = c.wait_for(CR, ADCAL.bit(), false, 100'000);
    EXPECT_NEAR(static_cast<double>(done), 5'930.0, 15.0);
    EXPECT_EQ(c.reg(DR) & 0x7Fu, AdcSilicon{}.calibration_factor);
    EXPECT_TRUE(c.sink.errors.empty());
}

// 6.4.14 HSI14DIS: with it set and HSI14 off there is no ADC clock: calibration never ends
// (HAL's 10 ms timeout fires), and the firmware's mistake is reported.
TEST(Adc, NoClockWithHsi14Disabled) {
    AdcChip c;
    c.wr(kCr2, 1u << 2);
    c.set(CR, ADCAL.bit());
    EXPECT_EQ(c.wait_for(CR, ADCAL.bit(), false, 20'000), kNever);
    EXPECT_FALSE(c.sink.errors.empty());
}

// DS9826's ADC characteristics: tCONV = sampling + 12.5 cycles: 1 us with 1.5 cycles, 18 us with 239.5, at 14 MHz;
// the EOSMP flag rises after the sampling time (0.107 us and 17.1 us).
TEST(Adc, ConversionTimeAtFourteenMegahertz) {
    for (const auto &[smp, eoc_ns, eosmp_ns] : {std::tuple{0u, 1000.0, 107.0}, std::tuple{7u, 18000.0, 17107.0}}) {
        AdcChip c;
        c.calibrate_and_enable();
        c.set(CHSELR, 1u);
        c.set(SMPR, smp);
        const Time t0 = c.now;
        c.set(CR, ADSTART.bit());
        const Time sampled = c.wait_for(ISR, EOSMP.bit(), true, 100'000);
        const Time done = c.wait_for(ISR, EOC.bit(), true, 100'000);
        EXPECT_NEAR(static_cast<double>(sampled - t0), eosmp_ns, 10.0) << "SMP " << smp;
        EXPECT_NEAR(static_cast<double>(done - t0), eoc_ns, 10.0) << "SMP " << smp;
        EXPECT_FALSE(ADSTART.on(c.reg(CR))) << "13.12.3: a single software sequence clears ADSTART at its end";
    }
}

// The synchronous clocks (CKMODE 01: PCLK/2, 10: PCLK/4) at the reset PCLK of 8 MHz: 14 cycles take
// 3.5 us and 7 us.
TEST(Adc, SynchronousClockFollowsPclk) {
    for (const auto &[ckmode, ns] : {std::pair{1u, 3500.0}, std::pair{2u, 7000.0}}) {
        AdcChip c;
        c.set(CFGR2, ckmode << 30);
        c.calibrate_and_enable();
        c.set(CHSELR, 1u);
        const Time t0 = c.now;
        c.set(CR, ADSTART.bit());
        EXPECT_NEAR(static_cast<double>(c.wait_for(ISR, EOC.bit(), true, 100'000) - t0), ns, 10.0);
    }
}

// A pin's voltage read at 12 bits: 1.65 V of 3.3 V is 2048; 6-bit left-aligned puts the code in bits 7:2
// (13.7.1 figure 36); 10-bit left-aligned in bits 15:6.
TEST(Adc, ResolutionAndAlignment) {
    AdcChip c;
    c.volts[3] = 1.65;
    c.calibrate_and_enable();
    c.set(CHSELR, 1u << 3);
    EXPECT_EQ(c.convert_one(), 2048u);
    c.set(CFGR1, RES.put(0, 3) | ALIGN.bit());
    EXPECT_EQ(c.convert_one(), 32u << 2);
    c.set(CFGR1, RES.put(0, 1) | ALIGN.bit());
    EXPECT_EQ(c.convert_one(), 512u << 6);
    c.volts[3] = 5.0;  // beyond VREF+: full scale
    c.set(CFGR1, 0);
    EXPECT_EQ(c.convert_one(), 4095u);
}

// A pin driven as a digital output reads VDDA or 0.
TEST(Adc, DigitalPinLevels) {
    AdcChip c;
    c.calibrate_and_enable();
    c.wr(kGpioA + 0x00, 0x28000000u | (1u << 2));  // PA1 output
    c.wr(kGpioA + 0x14, 1u << 1);
    c.set(CHSELR, 1u << 1);
    EXPECT_EQ(c.convert_one(), 4095u);
    c.wr(kGpioA + 0x14, 0);
    EXPECT_EQ(c.convert_one(), 0u);
}

// RM0091 A.7.16 and 13.9: what firmware computes from VREFINT and the temperature sensor with the
// factory values at 0x1FFFF7BA, 0x1FFFF7B8, 0x1FFFF7C2: VDDA = 3.3 V x VREFINT_CAL / VREFINT_DATA,
// T = (80 degC / (TS_CAL2 - TS_CAL1)) x (TS_DATA x VDDA / 3.3 - TS_CAL1) + 30 degC.
TEST(Adc, InternalChannelsAndFactoryCalibration) {
    const uint16_t vrefint_cal = AdcChip{}.rd16(kVrefintCalAddr);
    const uint16_t ts_cal1 = AdcChip{}.rd16(kTsCal1Addr), ts_cal2 = AdcChip{}.rd16(kTsCal2Addr);
    EXPECT_GT(vrefint_cal, 1480u);  // 1.20 .. 1.25 V of 3.3 V at 12 bits
    EXPECT_LT(vrefint_cal, 1552u);
    EXPECT_GT(ts_cal1, 1662u);  // V30 1.34 .. 1.52 V
    EXPECT_LT(ts_cal1, 1887u);
    EXPECT_LT(ts_cal2, ts_cal1);  // the sensor's output falls as it warms
    for (const auto &[vdda, celsius] : {std::pair{3.3, 30.0}, std::pair{3.0, 45.0}, std::pair{2.7, 85.0}}) {
        TestSink sink;
        Scheduler sched;
        Stm32f0Adc adc(sink, sched, [](bool) {}, [](uint32_t) { return uint64_t{14'000'000}; },
                       AdcInputs{[v = vdda] { return v; }, [] { return 3.3; }, [c = celsius] { return c; }, nullptr});
        Time now = 0;
        const auto step = [&] { now = sched.next(); sched.run_due(now); };
        adc.write(CR, 4, ADEN.bit(), now);
        step();
        adc.write(SMPR, 4, 7, now);  // 17 us: the 4 us both need
        adc.write(CCR, 4, VREFEN.bit() | TSEN.bit(), now);
        adc.write(CHSELR, 4, (1u << kChTemp) | (1u << kChVrefint), now);
        adc.write(CR, 4, ADSTART.bit(), now);
        step();
        const double ts_data = adc.read(DR, 4, now);
        step();
        const double vrefint_data = adc.read(DR, 4, now);
        const double vdda_read = 3.3 * vrefint_cal / vrefint_data;
        EXPECT_NEAR(vdda_read, vdda, 0.005) << vdda;
        const double t = 80.0 / (ts_cal2 - ts_cal1) * (ts_data * vdda_read / 3.3 - ts_cal1) + 30.0;
        EXPECT_NEAR(t, celsius, 1.0) << vdda << " V, " << celsius << " degC";
        EXPECT_TRUE(sink.errors.empty());
    }
}

// Sampling the temperature sensor for less than the datasheet's 4 us is the firmware's mistake.
TEST(Adc, InternalChannelNeedsItsSamplingTime) {
    AdcChip c;
    c.calibrate_and_enable();
    c.set(CCR, TSEN.bit());
    c.set(CHSELR, 1u << kChTemp);
    c.convert_one();
    ASSERT_EQ(c.sink.errors.size(), 1u);
    EXPECT_NE(c.sink.errors[0].find("4 us"), std::string::npos);
}

// 13.5: CHSELR's channels in ascending order, or descending with SCANDIR; EOSEQ after the last.
TEST(Adc, ScanDirectionAndEndOfSequence) {
    for (bool down : {false, true}) {
        AdcChip c;
        c.volts = {{0, 0.5}, {2, 1.0}, {5, 2.0}};
        c.calibrate_and_enable();
        c.set(CFGR1, down ? SCANDIR.bit() : 0);
        c.set(CHSELR, (1u << 0) | (1u << 2) | (1u << 5));
        c.set(CR, ADSTART.bit());
        std::vector<uint32_t> got;
        for (int i = 0; i < 3; ++i) {
            ASSERT_NE(c.wait_for(ISR, EOC.bit(), true, 100'000), kNever);
            EXPECT_EQ(EOSEQ.on(c.reg(ISR)), i == 2);
            got.push_back(c.reg(DR));
        }
        const std::vector<uint32_t> up = {620, 1241, 2482};
        EXPECT_EQ(got, down ? std::vector<uint32_t>(up.rbegin(), up.rend()) : up);
    }
}

// 13.7.2: a conversion ending while EOC is still set is an overrun; OVRMOD = 0 keeps the old data,
// OVRMOD = 1 overwrites it.
TEST(Adc, OverrunKeepsOrOverwrites) {
    for (bool overwrite : {false, true}) {
        AdcChip c;
        c.volts = {{0, 0.5}, {1, 1.0}};
        c.calibrate_and_enable();
        c.set(CFGR1, overwrite ? OVRMOD.bit() : 0);
        c.set(CHSELR, 3u);
        c.set(CR, ADSTART.bit());
        c.run_to(c.now + 5'000);  // both converted, DR never read
        EXPECT_TRUE(OVR.on(c.reg(ISR)));
        EXPECT_EQ(c.reg(DR), overwrite ? 1241u : 620u);
    }
}

// 13.6.3 WAIT: the next conversion starts only once DR is read, so there is no overrun.
TEST(Adc, WaitModeHoldsTheNextConversion) {
    AdcChip c;
    c.volts = {{0, 0.5}, {1, 1.0}};
    c.calibrate_and_enable();
    c.set(CFGR1, WAIT.bit());
    c.set(CHSELR, 3u);
    c.set(CR, ADSTART.bit());
    c.run_to(c.now + 50'000);
    EXPECT_FALSE(OVR.on(c.reg(ISR)));
    EXPECT_EQ(c.reg(DR), 620u);
    c.run_to(c.now + 2'000);
    EXPECT_EQ(c.reg(DR), 1241u);
}

// 13.5.2 DISCEN: each trigger converts the next channel of the sequence.
TEST(Adc, DiscontinuousOneChannelPerTrigger) {
    AdcChip c;
    c.volts = {{0, 0.5}, {1, 1.0}};
    c.calibrate_and_enable();
    c.set(CFGR1, DISCEN.bit());
    c.set(CHSELR, 3u);
    EXPECT_EQ(c.convert_one(), 620u);
    EXPECT_FALSE(EOSEQ.on(c.reg(ISR)));
    EXPECT_FALSE(ADSTART.on(c.reg(CR)));
    EXPECT_EQ(c.convert_one(), 1241u);
    EXPECT_TRUE(EOSEQ.on(c.reg(ISR)));
}

// 13.8: the analog watchdog flags a guarded channel outside [LT, HT], and raises the ADC_COMP line.
TEST(Adc, AnalogWatchdog) {
    AdcChip c;
    c.volts = {{0, 0.5}, {1, 3.0}};
    c.calibrate_and_enable();
    c.set(TR, LT.put(0, 100) | HT.put(0, 3000));
    c.set(IER, AWD.bit());
    c.set(CFGR1, AWDEN.bit() | AWDSGL.bit() | AWDCH.put(0, 0));
    c.set(CHSELR, 1u);
    c.convert_one();
    EXPECT_FALSE(AWD.on(c.reg(ISR))) << "620 is inside [100, 3000]";
    c.set(CFGR1, AWDEN.bit() | AWDSGL.bit() | AWDCH.put(0, 1));
    c.set(CHSELR, 2u);
    c.convert_one();
    EXPECT_TRUE(AWD.on(c.reg(ISR)));
    EXPECT_TRUE(c.nvic[kIrqAdcComp]);
    c.set(ISR, AWD.bit());
    EXPECT_FALSE(c.nvic[kIrqAdcComp]);
}

// 13.5.5 with DMA channel 1 (SYSCFG ADC_DMA_RMP = 0): circular mode keeps converting into the buffer;
// one-shot mode stops requesting after the DMA's last transfer, so the next conversion overruns.
TEST(Adc, DmaCircularAndOneShot) {
    for (bool circular : {true, false}) {
        AdcChip c;
        c.volts = {{0, 0.5}, {1, 1.0}};
        c.calibrate_and_enable();
        c.wr(kDma + 0x10, 0x40012440u);                              // CPAR1 = ADC_DR
        c.wr(kDma + 0x14, 0x20000100u);                              // CMAR1
        c.wr(kDma + 0x0C, 2);                                        // CNDTR1
        c.wr(kDma + 0x08, (1u << 10) | (1u << 8) | (1u << 7) | (circular ? 1u << 5 : 0) | 1u);  // 16-bit, MINC, EN
        c.set(CFGR1, DMAEN.bit() | (circular ? DMACFG.bit() : 0) | CONT.bit());
        c.set(CHSELR, 3u);
        c.set(CR, ADSTART.bit());
        c.run_to(c.now + 20'000);  // about ten conversions
        EXPECT_EQ(c.ram[0x20000100u], 620u);
        EXPECT_EQ(c.ram[0x20000102u], 1241u);
        EXPECT_EQ(OVR.on(c.reg(ISR)), !circular) << (circular ? "circular" : "one-shot");
        EXPECT_EQ(c.rd(kDma + 0x0C), circular ? 2u : 0u);
    }
    (void)kSyscfg;
}

// 13.6.1: with EXTEN set, ADSTART only arms the ADC; each edge of the selected trigger converts.
TEST(Adc, HardwareTriggerStartsEachSequence) {
    AdcChip c;
    c.volts = {{0, 0.5}};
    c.calibrate_and_enable();
    c.set(CFGR1, EXTEN.put(0, 1) | EXTSEL.put(0, 3));  // TRG3: TIM3_TRGO
    c.set(CHSELR, 1u);
    c.set(CR, ADSTART.bit());
    c.run_to(c.now + 5'000);
    EXPECT_FALSE(EOC.on(c.reg(ISR)));
    EXPECT_TRUE(c.chip.adc.listens_to(3));
    EXPECT_FALSE(c.chip.adc.listens_to(0));
    c.chip.adc.external_trigger(0, c.now);  // another trigger: nothing
    c.run_to(c.now + 5'000);
    EXPECT_FALSE(EOC.on(c.reg(ISR)));
    c.chip.adc.external_trigger(3, c.now);
    c.run_to(c.now + 5'000);
    EXPECT_TRUE(EOC.on(c.reg(ISR)));
    EXPECT_TRUE(ADSTART.on(c.reg(CR))) << "hardware-triggered: stays armed";
}

// The firmware's mistakes of 13.4 and 13.12: ADSTART before ADRDY, CFGR1 while converting, CFGR2 while enabled.
TEST(Adc, ProceduresOutOfOrderAreReported) {
    AdcChip c;
    c.set(CR, ADSTART.bit());
    EXPECT_EQ(c.sink.errors.size(), 1u);
    c.calibrate_and_enable();
    c.set(CFGR2, 1u << 30);
    EXPECT_EQ(c.sink.errors.size(), 2u);
    EXPECT_EQ(c.reg(CFGR2), 0u);
    c.set(CFGR1, EXTEN.put(0, 1));
    c.set(CHSELR, 1u);
    c.set(CR, ADSTART.bit());
    c.set(CFGR1, 0);
    EXPECT_EQ(c.sink.errors.size(), 3u);
    c.set(CR, ADSTP.bit());
    EXPECT_FALSE(ADSTART.on(c.reg(CR)));
    c.set(CR, ADDIS.bit());
    EXPECT_FALSE(ADEN.on(c.reg(CR)));
    EXPECT_EQ(c.sink.errors.size(), 3u);
}

// 13.6.1 on the chip: TIM3 with MMS = update (18.4.2) at 1 kHz starts a conversion at each of its
// updates (TRG3, rising edge), and nothing else does; a 10 ms run gives 10 conversions, each at a
// whole millisecond of the timer's 8 MHz clock.
TEST(AdcOnChip, Tim3UpdatePacesConversions) {
    AdcChip c;
    std::vector<Time> ends;
    c.volts = {{0, 1.0}};
    c.calibrate_and_enable();
    constexpr uint32_t kTim3 = 0x40000400u;
    c.wr(0x4002101Cu, 1u << 1);      // APB1ENR TIM3EN
    c.wr(kTim3 + 0x28, 7);           // PSC: 1 MHz
    c.wr(kTim3 + 0x2C, 999);         // ARR: 1 kHz
    c.wr(kTim3 + 0x14, 1);           // EGR UG: PSC is preloaded, taken at an update (18.3.2)
    c.wr(kTim3 + 0x04, 2u << 4);     // CR2 MMS = update (after UG, which would be a TRGO too)
    c.set(CFGR1, EXTEN.put(0, 1) | EXTSEL.put(0, 3));
    c.set(CHSELR, 1u);
    c.set(IER, EOC.bit());
    c.set(CR, ADSTART.bit());
    const Time t0 = c.now;
    c.wr(kTim3 + 0x00, 1);           // CEN
    for (Time t = t0; t < t0 + 10'500'000; t += 1'000) {
        c.run_to(t);
        if (c.nvic[kIrqAdcComp]) {
            ends.push_back(c.now);
            EXPECT_EQ(c.reg(DR), 1241u);
        }
    }
    ASSERT_EQ(ends.size(), 10u);
    for (size_t i = 0; i < ends.size(); ++i)  // each ends 1 us (14 cycles of 14 MHz) after its update, seen within 1 us
        EXPECT_NEAR(static_cast<double>(ends[i] - t0), 1e6 * static_cast<double>(i + 1) + 1000.0, 1000.0) << i;
    EXPECT_TRUE(c.sink.errors.empty());
}

// 14.5.3 on the chip: the DAC's triangle stepped by TIM2's update TRGO (TSEL 100) at 10 kHz.
TEST(AdcOnChip, Tim2UpdateStepsTheDacTriangle) {
    AdcChip c;
    constexpr uint32_t kTim2 = 0x40000000u, kDac = 0x40007400u;
    c.wr(0x4002101Cu, (1u << 0) | (1u << 29));  // APB1ENR TIM2EN, DACEN
    c.wr(kTim2 + 0x28, 7);
    c.wr(kTim2 + 0x2C, 99);          // 10 kHz
    c.wr(kTim2 + 0x14, 1);           // UG loads PSC (and is TRGO with MMS = reset: before the DAC listens)
    c.wr(kTim2 + 0x04, 2u << 4);     // MMS = update
    c.wr(kDac + 0x00, 1u | (1u << 2) | (4u << 3) | (2u << 6) | (3u << 8));  // EN1, TEN1, TSEL1 TIM2, triangle, MAMP 3
    c.wr(kTim2 + 0x00, 1);
    c.run_to(c.now + 1'000'000 + 50'000);  // 10 updates: the counter climbs to 10
    EXPECT_EQ(c.rd(kDac + 0x2C), 10u);
}
