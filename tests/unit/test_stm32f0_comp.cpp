// SPDX-License-Identifier: MIT
// The comparators (RM0091 section 15) and MCO (6.2.13) on the chip. The comparators' thresholds
// are checked against VREFINT as the factory calibration in system memory gives it (DS9826 3.10.2,
// VREFINT_CAL at 3.3 V), their delays against the virtual clock and TIM2's capture of the output,
// their edges against EXTI lines 21/22 and NVIC line 12; MCO against the RCC's clocks and TIM14's
// capture of it.
#include <gtest/gtest.h>

#include <cmath>

#include "chip_host.hpp"
#include "hil/stm32f072.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
constexpr uint32_t kRcc = 0x40021000u, kApb2Enr = kRcc + 0x18, kApb1Enr = kRcc + 0x1C, kAhbEnr = kRcc + 0x14,
                   kApb2Rstr = kRcc + 0x0C;
constexpr uint32_t kGpioA = 0x48000000u, kCompCsr = 0x4001001Cu, kExti = 0x40010400u, kTim2 = 0x40000000u;
constexpr uint32_t kVrefintCal = 0x1FFFF7BAu;
constexpr Time kUs = 1000;

struct TimedSink : TestSink {
    std::vector<std::pair<Time, std::string>> timed;
    void event(Time t, const char *kind, const std::string &text) override {
        TestSink::event(t, kind, text);
        timed.push_back({t, std::string(kind) + " " + text});
    }
};

struct Chip {
    bool nvic[33] = {};
    TimedSink sink;
    Scheduler sched;
    I2cBus bus;
    Stm32f072 chip{sink, sched, bus, test_host([this](unsigned line, bool level) { nvic[line] = level; })};
    Chip() { chip.system_reset(0, Stm32f0Rcc::ResetCause::PowerOn); }
    uint32_t rd(uint32_t a, Time t) {
        sched.run_due(t);
        uint32_t v = 0;
        chip.read(a, 4, t, v);
        return v;
    }
    void wr(uint32_t a, uint32_t v, Time t) {
        sched.run_due(t);
        chip.write(a, 4, v, t);
    }
    // SYSCFG+COMP, the DAC and port A clocked; PA1 and PA4 analog; DAC channel 1 unbuffered.
    void comparators(Time t = 0) {
        wr(kApb2Enr, 1u << 0, t);   // SYSCFGCOMPEN
        wr(kApb1Enr, 1u << 29, t);  // DACEN
        wr(kAhbEnr, (1u << 17) | 0x14u, t);
        wr(kGpioA, 0x28000000u | (3u << 2) | (3u << 8), t);  // PA1, PA4 analog (PA13/PA14 SWD kept)
        wr(dac::kBase + dac::CR, dac::EN.bit() | dac::BOFF.bit(), t);
    }
    void dac(uint32_t code, Time t) { wr(dac::kBase + dac::DHR12R1, code, t); }
    // VREFINT from the factory value (DS9826 3.10.2): VREFINT_CAL is its conversion at VDDA = 3.3 V.
    double vrefint_from_cal() {
        const uint32_t w = rd(kVrefintCal & ~3u, 0) >> 16;
        return 3.3 * w / 4095.0;
    }
};

using namespace comp;

// The DAC code at which the DAC's output first exceeds `volts` (unbuffered: VDDA x code / 4096).
uint32_t first_code_above(double volts) { return static_cast<uint32_t>(std::floor(volts * 4096.0 / 3.3)) + 1; }
}  // namespace

// 15.3.2-15.3.6: COMP1 with SW1 (PA1 joined to the DAC's PA4) against 1/2 VREFINT, high
// hysteresis: OUT rises one code above VREFINT/2 and falls only below VREFINT/2 - Vhys.
TEST(Comp, FollowsTheDacAcrossHalfVrefintWithHysteresis) {
    Chip c;
    c.comparators();
    c.wr(kCompCsr, EN.bit() | SW1.bit() | INSEL.put(0, kHalfVrefint) | HYST.put(0, 3), 0);
    const double half = c.vrefint_from_cal() / 2;
    const uint32_t up = first_code_above(half), down = first_code_above(half - 0.031) - 1;
    Time t = 10 * kUs;
    uint32_t rose_at = 0, fell_at = 0;
    for (uint32_t code = up - 20; code <= up + 20 && !rose_at; ++code, t += 10 * kUs) {
        c.dac(code, t);
        if (OUT.on(c.rd(kCompCsr, t + 5 * kUs))) rose_at = code;
    }
    for (uint32_t code = up + 20; code >= down - 20 && !fell_at; --code, t += 10 * kUs) {
        c.dac(code, t);
        if (!OUT.on(c.rd(kCompCsr, t + 5 * kUs))) fell_at = code;
    }
    EXPECT_NEAR(static_cast<double>(rose_at), up, 1.0) << "VREFINT/2 = " << half << " V from VREFINT_CAL";
    EXPECT_NEAR(static_cast<double>(fell_at), down, 1.0) << "31 mV of high hysteresis (DS9826)";
    EXPECT_GT(rose_at - fell_at, 35u) << "the output falls about 38 codes (31 mV) below where it rose";
    EXPECT_TRUE(c.sink.errors.empty() && c.sink.gaps.empty());
}

// 15.3.6: POL inverts OUT and what follows it; EXTI line 21 (11.2.5) takes its edges onto NVIC
// line 12 (ADC_COMP), line 22 is COMP2's.
TEST(Comp, PolarityAndExtiLines21And22) {
    Chip c;
    c.comparators();
    c.wr(kExti + exti::IMR, (1u << 21) | (1u << 22), 0);
    c.wr(kExti + exti::RTSR, 1u << 21, 0);
    c.wr(kExti + exti::FTSR, 1u << 22, 0);
    c.dac(100, 0);  // 80 mV
    c.wr(kCompCsr, EN.bit() | SW1.bit() | INSEL.put(0, kQuarterVrefint), kUs);
    EXPECT_FALSE(OUT.on(c.rd(kCompCsr, 2 * kUs)));
    c.dac(2000, 3 * kUs);  // 1.61 V
    EXPECT_TRUE(OUT.on(c.rd(kCompCsr, 4 * kUs)));
    EXPECT_EQ(c.rd(kExti + exti::PR, 4 * kUs), 1u << 21) << "COMP1's rising edge on line 21";
    EXPECT_TRUE(c.nvic[kIrqAdcComp]);
    c.wr(kExti + exti::PR, 1u << 21, 5 * kUs);
    EXPECT_FALSE(c.nvic[kIrqAdcComp]);
    c.wr(kCompCsr, EN.bit() | SW1.bit() | INSEL.put(0, kQuarterVrefint) | POL.bit(), 6 * kUs);
    EXPECT_FALSE(OUT.on(c.rd(kCompCsr, 6 * kUs))) << "POL: inverted at once";
    EXPECT_EQ(c.rd(kExti + exti::PR, 6 * kUs), 0u) << "a falling edge on line 21, which only rises";
    // COMP2 with the window input (PA1, through SW1 the DAC) against 1/2 VREFINT: high, then its fall on line 22.
    c.wr(kCompCsr, EN.bit() | SW1.bit() | INSEL.put(0, kQuarterVrefint) | POL.bit() | WNDWEN.mask() |
                       ((EN.bit() | INSEL.put(0, kHalfVrefint)) << kComp2Shift), 7 * kUs);
    EXPECT_TRUE(c.rd(kCompCsr, 8 * kUs) & (OUT.bit() << kComp2Shift));
    c.dac(100, 9 * kUs);
    EXPECT_TRUE(c.rd(kExti + exti::PR, 10 * kUs) & (1u << 22)) << "COMP2's falling edge on line 22";
    EXPECT_TRUE(c.nvic[kIrqAdcComp]);
}

// 15.3.7 and DS9826's tD by mode: the output follows an input step 50 ns (high speed) to
// 2 us (ultra-low power) later; TIM2's IC4 (OUTSEL 100) captures it then, on the virtual clock.
TEST(Comp, PropagationDelayByModeSeenByTim2Ic4) {
    for (const auto &[mode, delay] : {std::pair{kHighSpeed, Time{50}}, std::pair{kMediumSpeed, Time{300}},
                                     std::pair{kLowPower, Time{700}}, std::pair{kUltraLowPower, Time{2000}}}) {
        Chip c;
        c.comparators();
        c.wr(kApb1Enr, (1u << 29) | 1u, 0);  // DACEN, TIM2EN
        c.wr(kTim2 + tim::CCMR2, tim::CCS.put(0, 1) << 8, 0);  // CC4S = 01: IC4 on TI4
        c.wr(kTim2 + tim::CCER, tim::CCE.bit() << 12, 0);
        c.wr(kTim2 + tim::ARR, 0xFFFFFFFFu, 0);
        c.wr(kTim2 + tim::CR1, tim::CEN.bit(), 0);  // 8 MHz: 125 ns a count
        c.dac(100, 0);
        c.wr(kCompCsr, EN.bit() | SW1.bit() | MODE.put(0, mode) | INSEL.put(0, kHalfVrefint) | OUTSEL.put(0, kTim2Ic4), kUs);
        const Time step = 100 * kUs;
        c.dac(2000, step);
        EXPECT_FALSE(OUT.on(c.rd(kCompCsr, step + delay - 1))) << "mode " << mode;
        EXPECT_TRUE(OUT.on(c.rd(kCompCsr, step + delay))) << "mode " << mode;
        EXPECT_TRUE(c.rd(kTim2 + tim::SR, step + 10 * kUs) & (tim::CC1IF.bit() << 3)) << "CC4IF";
        EXPECT_EQ(c.rd(kTim2 + tim::CCR4, step + 10 * kUs), (step + delay) / 125) << "captured at the output's edge";
        EXPECT_TRUE(c.sink.errors.empty() && c.sink.gaps.empty());
    }
}

// 15.3.8: LOCK makes a comparator's half of COMP_CSR read-only until a system reset; the
// SYSCFG+COMP block reset keeps it too; the other half stays writable.
TEST(Comp, LockMakesTheCsrReadOnlyUntilReset) {
    Chip c;
    c.comparators();
    const uint32_t locked = EN.bit() | INSEL.put(0, kVrefint) | LOCK.bit();
    c.wr(kCompCsr, locked, 0);
    c.wr(kCompCsr, 0, kUs);
    EXPECT_EQ(c.rd(kCompCsr, kUs) & 0xBFFFu, locked) << "COMP1 locked";
    EXPECT_EQ(c.sink.errors.size(), 1u);
    c.wr(kCompCsr, locked | (EN.bit() << kComp2Shift), 2 * kUs);
    EXPECT_TRUE(c.rd(kCompCsr, 2 * kUs) & (EN.bit() << kComp2Shift)) << "COMP2 is not locked";
    c.wr(kApb2Rstr, 1u, 3 * kUs);  // SYSCFGRST
    c.wr(kApb2Rstr, 0u, 3 * kUs);
    EXPECT_EQ(c.rd(kCompCsr, 4 * kUs) & 0xBFFFu, locked) << "a block reset leaves a locked comparator";
    EXPECT_FALSE(c.rd(kCompCsr, 4 * kUs) & (EN.bit() << kComp2Shift)) << "and resets the unlocked one";
    c.chip.system_reset(5 * kUs, Stm32f0Rcc::ResetCause::Pin);
    c.comparators(6 * kUs);
    EXPECT_EQ(c.rd(kCompCsr, 6 * kUs), 0u);
    c.wr(kCompCsr, EN.bit(), 7 * kUs);
    EXPECT_EQ(c.rd(kCompCsr, 7 * kUs) & EN.bit(), EN.bit()) << "writable again after the system reset";
}

// 15.3.5: window mode, COMP2's non-inverting input on COMP1's (PA1): between 1/4 and 3/4
// VREFINT COMP1 (against 3/4) is low and COMP2 (against 1/4) high; without WNDWEN COMP2 sees PA3.
TEST(Comp, WindowMode) {
    Chip c;
    c.comparators();
    const uint32_t both = EN.bit() | SW1.bit() | INSEL.put(0, kThreeQuarterVrefint) |
                          ((EN.bit() | INSEL.put(0, kQuarterVrefint)) << kComp2Shift);
    c.wr(kCompCsr, both | WNDWEN.mask(), 0);
    const double vref = c.vrefint_from_cal();
    const auto in_window = [&](double volts, Time t) {
        c.dac(static_cast<uint32_t>(volts * 4096 / 3.3), t);
        const uint32_t v = c.rd(kCompCsr, t + kUs);
        return !OUT.on(v) && (v & (OUT.bit() << kComp2Shift));
    };
    EXPECT_FALSE(in_window(vref * 0.2, 10 * kUs));
    EXPECT_TRUE(in_window(vref * 0.5, 20 * kUs));
    EXPECT_FALSE(in_window(vref * 0.8, 30 * kUs));
    c.wr(kCompCsr, both, 40 * kUs);
    EXPECT_FALSE(in_window(vref * 0.5, 50 * kUs)) << "COMP2 on PA3 (nothing on it: 0 V)";
}

// An outside source that changes in time without telling the chip (a board analog input, the
// flight battery) is compared every 100 us: a ramp's crossing shows within one poll period.
TEST(Comp, PollsAnOutsideSourceOnItsPin) {
    Chip c;
    c.chip.analog_in = [](unsigned port, unsigned pin, Time t) {
        return port == 0 && pin == 1 ? static_cast<double>(t) / 1e6 : std::nan("");  // 1 V per ms on PA1
    };
    c.comparators();
    c.wr(kCompCsr, EN.bit() | INSEL.put(0, kHalfVrefint), 0);
    const double cross_us = c.vrefint_from_cal() / 2 * 1000;
    Time rose = kNever;
    for (Time t = 0; t < 2000 * kUs && rose == kNever; t = c.sched.next()) {
        c.sched.run_due(t);
        for (const auto &[when, what] : c.sink.timed)
            if (what.rfind("comp COMP1 OUT 1", 0) == 0) rose = when;
    }
    ASSERT_NE(rose, kNever);
    EXPECT_GE(rose, static_cast<Time>(cross_us * kUs));
    EXPECT_LE(rose, static_cast<Time>(cross_us * kUs) + Stm32f0Comp::kPinPollPeriod + 50);
}

// 15.3.2: SW1 joins PA1 to PA4: the ADC's channel 1 (PA1) converts the DAC's output then, and
// 0 V (nothing on PA1) with the switch open.
TEST(Comp, Sw1JoinsPa1ToTheDacForTheAdcToo) {
    Chip c;
    c.comparators();
    c.wr(kApb2Enr, (1u << 0) | (1u << 9), 0);  // SYSCFGCOMPEN, ADCEN
    c.dac(1000, 0);
    const auto convert = [&](Time t) {
        c.wr(adc::kBase + adc::CR, adc::ADEN.bit(), t);
        c.wr(adc::kBase + adc::CHSELR, 1u << 1, t + 10 * kUs);
        c.wr(adc::kBase + adc::CR, adc::ADEN.bit() | adc::ADSTART.bit(), t + 10 * kUs);
        return c.rd(adc::kBase + adc::DR, t + 100 * kUs);
    };
    EXPECT_EQ(convert(0), 0u) << "PA1 floating: 0 V";
    c.wr(kCompCsr, SW1.bit(), 200 * kUs);
    EXPECT_NEAR(static_cast<double>(convert(200 * kUs)), 1000.0, 1.0) << "the DAC's 1000 through SW1";
}

// Guest errors: INSEL 111 and COMP2's bit 17 are reserved; OCREF_CLR is the bench's gap.
TEST(Comp, ReservedSelectionsAndTheUnmodelledOcrefClear) {
    Chip c;
    c.comparators();
    c.wr(kCompCsr, INSEL.put(0, kInselReserved), 0);
    EXPECT_EQ(INSEL.get(c.rd(kCompCsr, 0)), 0u);
    c.wr(kCompCsr, SW1.bit() << kComp2Shift, 0);
    EXPECT_EQ(c.sink.errors.size(), 2u);
    c.wr(kCompCsr, EN.bit() | OUTSEL.put(0, kTim3OcrefClr), 0);
    EXPECT_EQ(c.sink.gaps.size(), 1u);
}

// ---- MCO (RM0091 6.2.13, CFGR MCO/MCOPRE/PLLNODIV 6.4.2) on PA8 ----

namespace {
void route_pa8_to_mco(Chip &c, Time t) {
    c.wr(kAhbEnr, (1u << 17) | 0x14u, t);
    c.wr(kGpioA, 0x28000000u | (2u << 16), t);  // PA8 alternate function, AFRH 0 = MCO
}
uint64_t pa8_hz(Chip &c) { return c.chip.pin_clock(0, 8).hz; }
}  // namespace

TEST(Mco, FrequencyPerSourceAndPrescaler) {
    Chip c;
    constexpr uint32_t kCfgr = kRcc + 0x04, kCr = kRcc + 0x00, kCr2 = kRcc + 0x34, kCsr = kRcc + 0x24;
    c.wr(kCfgr, rcc::MCO.put(0, rcc::kMcoHsi), 0);
    EXPECT_EQ(pa8_hz(c), 0u) << "PA8 not routed to MCO";
    EXPECT_EQ(c.chip.mco_output_hz(), 8'000'000u);
    route_pa8_to_mco(c, 0);
    EXPECT_EQ(pa8_hz(c), 8'000'000u);
    EXPECT_EQ(c.chip.pin_clock(0, 8).duty, 0.5);
    for (unsigned pre = 0; pre < 8; ++pre) {
        c.wr(kCfgr, rcc::MCO.put(0, rcc::kMcoHsi) | rcc::MCOPRE.put(0, pre), kUs);
        EXPECT_EQ(pa8_hz(c), 8'000'000u >> pre) << "MCOPRE /" << (1u << pre);
    }
    c.wr(kCfgr, rcc::MCO.put(0, rcc::kMcoHsi14), 2 * kUs);
    EXPECT_EQ(pa8_hz(c), 0u) << "HSI14 off";
    c.wr(kCr2, rcc::HSI14ON.bit(), 2 * kUs);
    c.rd(kCr2, 2 * kUs + 999);
    EXPECT_EQ(pa8_hz(c), 0u) << "before tsu(HSI14) = 1 us";
    c.rd(kCr2, 3 * kUs);
    EXPECT_EQ(pa8_hz(c), 14'000'000u);
    c.wr(kCfgr, rcc::MCO.put(0, rcc::kMcoLsi), 4 * kUs);
    c.wr(kCsr, rcc::LSION.bit(), 4 * kUs);
    c.sched.run_due(90 * kUs);
    EXPECT_EQ(pa8_hz(c), 40'000u) << "LSI after its 85 us start-up, seen without reading RCC";
    c.wr(kCfgr, rcc::MCO.put(0, rcc::kMcoHsi48), 100 * kUs);
    c.wr(kCr2, rcc::HSI48ON.bit(), 100 * kUs);
    c.sched.run_due(110 * kUs);
    EXPECT_EQ(pa8_hz(c), 48'000'000u);
    // PLL: HSI/2 x 12 = 48 MHz; MCO gives it halved unless PLLNODIV.
    const uint32_t pll = rcc::PLLMUL.put(0, 10);
    c.wr(kCfgr, pll | rcc::MCO.put(0, rcc::kMcoPll), 200 * kUs);
    c.wr(kCr, c.rd(kCr, 200 * kUs) | rcc::PLLON.bit(), 200 * kUs);
    c.sched.run_due(300 * kUs);
    EXPECT_EQ(pa8_hz(c), 0u) << "the PLL locks in 200 us";
    c.sched.run_due(401 * kUs);
    EXPECT_EQ(pa8_hz(c), 24'000'000u);
    c.wr(kCfgr, pll | rcc::MCO.put(0, rcc::kMcoPll) | rcc::PLLNODIV.bit(), 402 * kUs);
    EXPECT_EQ(pa8_hz(c), 48'000'000u);
    c.wr(kCfgr, pll | rcc::MCO.put(0, rcc::kMcoHse), 403 * kUs);
    c.wr(kCr, c.rd(kCr, 403 * kUs) | rcc::HSEON.bit(), 403 * kUs);
    c.sched.run_due(403 * kUs + 2'000'000);
    EXPECT_EQ(pa8_hz(c), 8'000'000u) << "HSE after its 2 ms start-up";
    c.wr(kCfgr, pll, 3'000 * kUs);
    EXPECT_EQ(pa8_hz(c), 0u) << "MCO off";
    std::string log;
    for (const auto &[t, e] : c.sink.timed)
        if (e.rfind("pin PA8 clock", 0) == 0) log += e + "\n";
    EXPECT_NE(log.find("pin PA8 clock 62500 Hz\n"), std::string::npos) << log;
    EXPECT_NE(log.find("pin PA8 clock 24000000 Hz\npin PA8 clock 48000000 Hz\n"), std::string::npos) << log;
    EXPECT_TRUE(c.sink.errors.empty() && c.sink.gaps.empty());
}

// MCO = SYSCLK follows a switch from HSI to the PLL at the moment SWS changes (6.2.6).
TEST(Mco, FollowsAClockSwitch) {
    Chip c;
    constexpr uint32_t kCfgr = kRcc + 0x04, kCr = kRcc + 0x00;
    route_pa8_to_mco(c, 0);
    const uint32_t cfg = rcc::PLLMUL.put(0, 4) | rcc::MCO.put(0, rcc::kMcoSysclk);  // HSI/2 x 6 = 24 MHz
    c.wr(kCfgr, cfg, 0);
    EXPECT_EQ(pa8_hz(c), 8'000'000u);
    c.wr(kCr, c.rd(kCr, 0) | rcc::PLLON.bit(), 10 * kUs);
    c.wr(kCfgr, cfg | rcc::SW.put(0, rcc::kPll), 20 * kUs);
    c.sched.run_due(209 * kUs);
    EXPECT_EQ(pa8_hz(c), 8'000'000u) << "still HSI before the PLL locks at 210 us";
    c.sched.run_due(210 * kUs);
    EXPECT_EQ(pa8_hz(c), 24'000'000u);
    Time at = kNever;
    for (const auto &[t, e] : c.sink.timed)
        if (e == "pin PA8 clock 24000000 Hz") at = t;
    EXPECT_EQ(at, 210 * kUs);
}

// TIM14's TI1 on MCO (19.4.11) sees the prescaled clock: HSI / 4 = 2 MHz, every 8th edge
// captured, 32 counts of an 8 MHz timer apart.
TEST(Mco, Tim14CapturesThePrescaledMco) {
    Chip c;
    constexpr uint32_t kTim14 = 0x40002000u;
    c.wr(kRcc + 0x04, rcc::MCO.put(0, rcc::kMcoHsi) | rcc::MCOPRE.put(0, 2), 0);
    c.wr(kApb1Enr, 1u << 8, 0);
    c.wr(kTim14 + tim::OR, tim::kTi1Mco, 0);
    c.wr(kTim14 + tim::CCMR1, tim::CCS.put(0, 1) | tim::ICPSC.put(0, 3), 0);
    c.wr(kTim14 + tim::CCER, tim::CCE.bit(), 0);
    c.wr(kTim14 + tim::CR1, tim::CEN.bit(), 0);
    c.rd(kTim14 + tim::CCR1, 100 * kUs);
    std::vector<uint32_t> captures;
    for (Time t = 100 * kUs + 250; t <= 140 * kUs; t += 250)
        if (c.rd(kTim14 + tim::SR, t) & tim::CC1IF.bit()) captures.push_back(c.rd(kTim14 + tim::CCR1, t));  // the read clears CC1IF
    ASSERT_EQ(captures.size(), 10u) << "every 8th edge of 2 MHz: one capture each 4 us, 10 in 40 us";
    for (size_t i = 1; i < captures.size(); ++i) EXPECT_EQ((captures[i] - captures[i - 1]) & 0xFFFFu, 32u) << "32 ticks of 8 MHz";
}
