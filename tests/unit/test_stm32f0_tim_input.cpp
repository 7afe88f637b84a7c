// SPDX-License-Identifier: MIT
// The STM32F0 timers' input side per RM0091: input capture (18.3.6: the counter at the
// edge into CCRx, CCxIF, CCxOF, CCRx read clears CCxIF), the input filter (18.4.7 ICxF),
// the capture prescaler (ICxPSC), polarity (CCxP/CCxNP), PWM input (18.3.7) on a pin driven
// through the GPIO, the encoder interface (18.3.16), the slave modes reset, gated and
// trigger (18.3.14-18.3.15), TRGO to ITR chaining (18.3.19, the ITR table of 18.4.3),
// TIM14's TI1 on HSE/32 (19.4.11), the break input and LOCK (17.3.12, 17.4.18), the hooks
// the ADC listens on, and the chip's timer-pin table against boards/mcu/stm32f072rb.yaml.
// Expected values come from the manual's arithmetic (time x fCK_INT / (PSC+1)), not from
// the model's counter functions.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "chip_host.hpp"
#include "hil/stm32f072.hpp"
#include "hil/stm32f0_tim.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::tim;

namespace {
constexpr Time kUs = 1000;

// One timer at a 48 MHz kernel clock, counting at 1 MHz (PSC = 47) unless told otherwise.
struct Rig {
    TestSink sink;
    Scheduler sched;
    bool irq = false;
    uint64_t hz = 48'000'000;
    Stm32f0Tim tim;
    explicit Rig(const char *name = "TIM3", const Shape &shape = kTim3Shape)
        : tim{name, sink, sched, [this](bool l) { irq = l; }, [this] { return hz; }, shape} {}
    uint32_t rd(uint32_t offset, Time t) { return tim.read(offset, 4, t); }
    void wr(uint32_t offset, uint32_t v, Time t) { tim.write(offset, 4, v, t); }
    void start(uint32_t psc = 47, uint32_t arr = 0xFFFF) {
        wr(PSC, psc, 0);
        wr(ARR, arr, 0);
        wr(EGR, UG.bit(), 0);
        wr(SR, 0, 0);
        wr(CR1, CEN.bit(), 0);
    }
    // A square wave on CH1 from `from`: rising every period, high for `high`, n periods.
    void wave(unsigned ch, Time from, Time period, Time high, unsigned n) {
        for (unsigned k = 0; k < n; ++k) {
            tim.channel_input(ch, true, from + k * period);
            tim.channel_input(ch, false, from + k * period + high);
        }
    }
    std::string errors() const {
        std::string s;
        for (const auto &e : sink.errors) s += "\n  " + e;
        for (const auto &e : sink.gaps) s += "\n  (gap) " + e;
        return s.empty() ? " (none)" : s;
    }
};

// The counter at time t counting from 0 at time 0: t x fCK_INT / (PSC + 1), by the manual's arithmetic.
uint32_t ticks(Time t, uint64_t hz = 48'000'000, uint32_t psc = 47) {
    return static_cast<uint32_t>((static_cast<unsigned __int128>(t) * hz / 1'000'000'000u) / (psc + 1));
}
}  // namespace

// ---- 18.3.6 input capture ----

TEST(TimCapture, CapturesTheCounterAtTheEdgeAndSetsTheFlags) {
    Rig r;
    r.wr(CCMR1, CCS.put(0, kCcDirect), 0);  // IC1 on TI1, rising edge (CC1P = CC1NP = 0)
    r.wr(CCER, CCE.bit(), 0);
    r.wr(DIER, CC1IE.bit(), 0);
    r.start();
    r.tim.channel_input(0, true, 1'234'000);
    EXPECT_TRUE(CC1IF.on(r.rd(SR, 1'300'000)));
    EXPECT_TRUE(r.irq) << "CC1IE set: the capture raises the interrupt";
    EXPECT_EQ(r.rd(CCR1, 1'300'000), ticks(1'234'000)) << "CCR1 is the counter at the edge, not at the read";
    EXPECT_FALSE(CC1IF.on(r.rd(SR, 1'300'000))) << "reading CCR1 clears CC1IF (18.4.5)";
    EXPECT_FALSE(r.irq);
    r.tim.channel_input(0, false, 1'500'000);  // a falling edge: not the selected one
    EXPECT_FALSE(CC1IF.on(r.rd(SR, 1'600'000)));
    // Two captures without reading CCR1: the second overcaptures.
    r.tim.channel_input(0, true, 2'000'000);
    r.tim.channel_input(0, false, 2'100'000);
    r.tim.channel_input(0, true, 2'200'000);
    const uint32_t sr = r.rd(SR, 2'300'000);
    EXPECT_TRUE(CC1IF.on(sr));
    EXPECT_TRUE(CC1OF.on(sr)) << "a capture while CC1IF was still set sets CC1OF";
    EXPECT_EQ(r.rd(CCR1, 2'300'000), ticks(2'200'000));
    EXPECT_TRUE(r.sink.errors.empty() && r.sink.gaps.empty()) << r.errors();
}

TEST(TimCapture, CaptureRaisesItsDmaRequestAndTheCcHook) {
    Rig r;
    std::vector<std::pair<Time, unsigned>> events;
    r.tim.on_cc_event = [&](Time t, unsigned ch) { events.push_back({t, ch}); };
    r.wr(CCMR2, CCS.put(0, kCcDirect) << 8, 0);  // IC4 on TI4
    r.wr(CCER, CCE.bit() << 12, 0);
    r.wr(DIER, nth(CC1DE, 3, 1).bit(), 0);
    r.start();
    EXPECT_FALSE(r.tim.dma_request(kDmaCc4));
    r.tim.channel_input(3, true, 42 * kUs);
    EXPECT_TRUE(r.tim.dma_request(kDmaCc4)) << "18.4.4 CC4DE: the capture requests DMA";
    EXPECT_EQ(events, (std::vector<std::pair<Time, unsigned>>{{42 * kUs, 3}}));
    EXPECT_EQ(r.rd(CCR4, 50 * kUs), 42u);
}

TEST(TimCapture, CcrIsReadOnlyInInputModeAndPeekLeavesTheFlag) {
    Rig r;
    r.wr(CCMR1, CCS.put(0, kCcDirect), 0);
    r.wr(CCER, CCE.bit(), 0);
    r.start();
    r.tim.channel_input(0, true, 10 * kUs);
    r.wr(CCR1, 77, 20 * kUs);
    EXPECT_EQ(r.sink.errors.size(), 1u) << "a write to a capture register is the firmware's mistake";
    EXPECT_EQ(r.tim.peek(CCR1, 20 * kUs), ticks(10 * kUs));
    EXPECT_TRUE(CC1IF.on(r.rd(SR, 20 * kUs))) << "a debugger's read must not clear CC1IF";
}

TEST(TimCapture, BothEdgesAndFallingPolarity) {
    Rig r;
    r.wr(CCMR1, CCS.put(0, kCcDirect) | (CCS.put(0, kCcDirect) << 8), 0);
    // CC1: both edges (CC1P = CC1NP = 1); CC2: falling (CC2P = 1)
    r.wr(CCER, CCE.bit() | CCP.bit() | CCNP.bit() | (CCE.bit() << 4) | (CCP.bit() << 4), 0);
    r.start();
    r.tim.channel_input(0, true, 100 * kUs);
    EXPECT_EQ(r.rd(CCR1, 150 * kUs), ticks(100 * kUs));
    r.tim.channel_input(0, false, 170 * kUs);
    EXPECT_EQ(r.rd(CCR1, 200 * kUs), ticks(170 * kUs)) << "both edges capture";
    r.tim.channel_input(1, true, 300 * kUs);
    EXPECT_FALSE(nth(CC1IF, 1, 1).on(r.rd(SR, 310 * kUs))) << "CC2P: a rising edge of TI2 does not capture";
    r.tim.channel_input(1, false, 320 * kUs);
    EXPECT_EQ(r.rd(CCR2, 330 * kUs), ticks(320 * kUs));
}

// 18.4.7 ICxF = 1111: fSAMPLING = fDTS/32, N = 8: an edge counts after 256 kernel clock
// periods (5.33 us at 48 MHz) of a stable level; a shorter pulse is rejected.
TEST(TimCapture, FilterDelaysEdgesAndRejectsShortPulses) {
    Rig r;
    r.wr(CCMR1, CCS.put(0, kCcDirect) | ICF.put(0, 15), 0);
    r.wr(CCER, CCE.bit(), 0);
    r.wr(DIER, CC1IE.bit(), 0);
    r.start(0);  // 48 MHz counting: the delay shows in full
    r.tim.channel_input(0, true, 100 * kUs);
    r.tim.channel_input(0, false, 105 * kUs);  // a 5 us pulse: shorter than 5.33 us
    r.sched.run_due(200 * kUs);
    EXPECT_FALSE(CC1IF.on(r.rd(SR, 200 * kUs))) << "a pulse shorter than the filter got through";
    r.tim.channel_input(0, true, 300 * kUs);
    r.sched.run_due(305 * kUs);
    EXPECT_FALSE(r.irq) << "captured before the filter's 8 samples";
    r.sched.run_due(306 * kUs);
    EXPECT_TRUE(r.irq) << "the filtered edge's interrupt comes on time (scheduled)";
    EXPECT_EQ(r.rd(CCR1, 310 * kUs), 300u * 48u + 256u) << "the counter 256 kernel clock periods after the pin's edge";
}

// 18.4.7 ICxPSC = 10: a capture every 4 events.
TEST(TimCapture, PrescalerCapturesEveryFourthEdge) {
    Rig r;
    r.wr(CCMR1, CCS.put(0, kCcDirect) | ICPSC.put(0, 2), 0);
    r.wr(CCER, CCE.bit(), 0);
    r.start();
    r.wave(0, 100 * kUs, 100 * kUs, 50 * kUs, 3);  // rising at 100, 200, 300 us
    EXPECT_FALSE(CC1IF.on(r.rd(SR, 350 * kUs)));
    r.wave(0, 400 * kUs, 100 * kUs, 50 * kUs, 5);  // the 4th rising edge at 400 us, the 8th at 800
    EXPECT_EQ(r.rd(CCR1, 900 * kUs), ticks(800 * kUs));
    EXPECT_TRUE(CC1OF.on(r.rd(SR, 900 * kUs))) << "captures at the 4th and the 8th edge, CCR1 not read between";
}

// ---- 18.3.16 encoder interface ----

TEST(TimEncoder, QuadratureCountsBothDirectionsAndWraps) {
    Rig r;
    r.wr(CCMR1, CCS.put(0, kCcDirect) | (CCS.put(0, kCcDirect) << 8), 0);
    r.wr(SMCR, SMS.put(0, kEncoder3), 0);
    r.wr(ARR, 999, 0);
    r.wr(EGR, UG.bit(), 0);
    r.wr(SR, 0, 0);
    r.wr(CR1, CEN.bit(), 0);
    // Forward (TI1 leads TI2), 5 cycles = 20 edges, then 8 edges back.
    Time t = 10 * kUs;
    const bool fwd[4][2] = {{true, false}, {true, true}, {false, true}, {false, false}};
    for (unsigned c = 0; c < 5; ++c)
        for (auto s : fwd) {
            r.tim.channel_input(0, s[0], t);
            r.tim.channel_input(1, s[1], t);
            t += 10 * kUs;
        }
    EXPECT_EQ(r.rd(CNT, t), 20u) << "encoder mode 3 counts every edge of both inputs";
    EXPECT_FALSE(DIR.on(r.rd(CR1, t)));
    for (unsigned c = 0; c < 7; ++c)  // backward: the sequence reversed, 28 edges from 20: below 0
        for (int i = 3; i >= 0; --i) {
            const unsigned k = static_cast<unsigned>((i + 3) % 4);  // the state before fwd[i]
            r.tim.channel_input(0, fwd[k][0], t);
            r.tim.channel_input(1, fwd[k][1], t);
            t += 10 * kUs;
        }
    EXPECT_EQ(r.rd(CNT, t), 992u) << "20 - 28 wraps through 0 to ARR (999)";
    EXPECT_TRUE(DIR.on(r.rd(CR1, t))) << "DIR shows the direction counted";
    EXPECT_TRUE(UIF.on(r.rd(SR, t))) << "the underflow is an update event";
}

// ---- 18.3.14, 18.3.15 slave modes ----

TEST(TimSlave, GatedCountsWhileTi1IsHigh) {
    Rig r;
    r.wr(CCMR1, CCS.put(0, kCcDirect), 0);
    r.wr(SMCR, TS.put(0, kTi1fp1) | SMS.put(0, kSlaveGated), 0);
    r.start();
    r.tim.channel_input(0, true, 100 * kUs);
    r.tim.channel_input(0, false, 400 * kUs);
    EXPECT_EQ(r.rd(CNT, 700 * kUs), 300u);
    r.tim.channel_input(0, true, 800 * kUs);
    EXPECT_EQ(r.rd(CNT, 1000 * kUs), 500u) << "the count holds while the gate is closed";
    EXPECT_TRUE(TIF.on(r.rd(SR, 1000 * kUs)));
}

TEST(TimSlave, TriggerModeStartsTheCounter) {
    Rig r;
    r.wr(CCMR1, CCS.put(0, kCcDirect), 0);
    r.wr(SMCR, TS.put(0, kTi1fp1) | SMS.put(0, kSlaveTrigger), 0);
    r.wr(PSC, 47, 0);
    r.wr(EGR, UG.bit(), 0);
    r.wr(SR, 0, 0);
    EXPECT_EQ(r.rd(CNT, 200 * kUs), 0u);
    r.tim.channel_input(0, true, 250 * kUs);
    EXPECT_TRUE(CEN.on(r.rd(CR1, 300 * kUs))) << "the rising edge of TRGI sets CEN";
    EXPECT_EQ(r.rd(CNT, 600 * kUs), 350u);
    EXPECT_TRUE(TIF.on(r.rd(SR, 600 * kUs)));
}

TEST(TimSlave, ResetModeRestartsTheCounterWithAnUpdate) {
    Rig r;
    r.wr(CCMR1, CCS.put(0, kCcDirect), 0);
    r.wr(SMCR, TS.put(0, kTi1fp1) | SMS.put(0, kSlaveReset), 0);
    r.start();
    r.tim.channel_input(0, true, 700 * kUs);
    EXPECT_EQ(r.rd(CNT, 900 * kUs), 200u);
    const uint32_t sr = r.rd(SR, 900 * kUs);
    EXPECT_TRUE(UIF.on(sr)) << "URS = 0: the reset by the trigger is an update event";
    EXPECT_TRUE(TIF.on(sr));
}

// ---- 18.3.7 PWM input, through a pin (PA6 AF1 = TIM3_CH1, DS9826 table 14) ----

namespace {
struct Chip {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    Stm32f072 chip{sink, sched, bus, test_host([](unsigned, bool) {})};
    uint32_t rd(uint32_t a, Time t) {
        uint32_t v = 0;
        chip.read(a, 4, t, v);
        return v;
    }
    void wr(uint32_t a, uint32_t v, Time t) { chip.write(a, 4, v, t); }
};
constexpr uint32_t kRcc = 0x40021000u, kGpioA = 0x48000000u, kTim2 = 0x40000000u, kTim3 = 0x40000400u,
                   kTim14 = 0x40002000u;
}  // namespace

TEST(TimPwmInput, MeasuresPeriodAndDutyOfAPinDrivenSignal) {
    Chip c;
    c.wr(kRcc + 0x14, 1u << 17, 0);                     // AHBENR IOPAEN
    c.wr(kRcc + 0x1C, 1u << 1, 0);                      // APB1ENR TIM3EN
    c.wr(kGpioA + 0x00, 0x28000000u | (2u << 12), 0);   // PA6 alternate (SWD pins kept)
    c.wr(kGpioA + 0x20, 1u << 24, 0);                   // AFRL: PA6 AF1 = TIM3_CH1
    c.wr(kTim3 + PSC, 7, 0);                            // HSI 8 MHz / 8: 1 MHz
    c.wr(kTim3 + CCMR1, CCS.put(0, kCcDirect) | (CCS.put(0, kCcIndirect) << 8), 0);  // IC1, IC2 both on TI1
    c.wr(kTim3 + CCER, CCE.bit() | (CCE.bit() << 4) | (CCP.bit() << 4), 0);       // IC1 rising, IC2 falling
    c.wr(kTim3 + SMCR, TS.put(0, kTi1fp1) | SMS.put(0, kSlaveReset), 0);          // TI1FP1 resets the counter
    c.wr(kTim3 + EGR, UG.bit(), 0);
    c.wr(kTim3 + CR1, CEN.bit(), 0);
    // 2.5 kHz, 30 %: period 400 us, high 120 us
    for (unsigned k = 0; k < 5; ++k) {
        c.chip.gpio[0]->drive(6, 1, 1000 * kUs + k * 400 * kUs);
        c.chip.gpio[0]->drive(6, 0, 1120 * kUs + k * 400 * kUs);
    }
    EXPECT_EQ(c.rd(kTim3 + CCR1, 3000 * kUs), 400u) << "CCR1: the period in ticks";
    EXPECT_EQ(c.rd(kTim3 + CCR2, 3000 * kUs), 120u) << "CCR2: the high time in ticks";
    EXPECT_TRUE(c.sink.errors.empty());
}

TEST(TimPwmInput, APinNotInTheTimersAlternateFunctionIsNotSeen) {
    Chip c;
    c.wr(kRcc + 0x14, 1u << 17, 0);
    c.wr(kRcc + 0x1C, 1u << 1, 0);
    c.wr(kGpioA + 0x00, 0x28000000u | (2u << 12), 0);
    c.wr(kGpioA + 0x20, 5u << 24, 0);  // PA6 AF5 = TIM16_CH1, not TIM3's
    c.wr(kTim3 + CCMR1, CCS.put(0, kCcDirect), 0);
    c.wr(kTim3 + CCER, CCE.bit(), 0);
    c.wr(kTim3 + CR1, CEN.bit(), 0);
    c.chip.gpio[0]->drive(6, 1, 100 * kUs);
    EXPECT_FALSE(CC1IF.on(c.rd(kTim3 + SR, 200 * kUs)));
}

TEST(TimPwmInput, APinAlreadyHighWhenRoutedIsSeenAtItsLevel) {
    Chip c;
    c.wr(kRcc + 0x14, 1u << 17, 0);
    c.wr(kRcc + 0x1C, 1u << 1, 0);
    c.wr(kTim3 + PSC, 7, 0);
    c.wr(kTim3 + CCMR1, CCS.put(0, kCcDirect), 0);
    c.wr(kTim3 + CCER, CCE.bit() | CCP.bit(), 0);  // falling edges
    c.wr(kTim3 + EGR, UG.bit(), 0);
    c.wr(kTim3 + CR1, CEN.bit(), 0);
    c.chip.gpio[0]->drive(6, 1, 10 * kUs);          // high while PA6 is still an input
    c.wr(kGpioA + 0x20, 1u << 24, 20 * kUs);         // AF1 = TIM3_CH1
    c.wr(kGpioA + 0x00, 0x28000000u | (2u << 12), 30 * kUs);
    c.chip.gpio[0]->drive(6, 0, 100 * kUs);
    EXPECT_EQ(c.rd(kTim3 + CCR1, 200 * kUs), 100u) << "the falling edge after routing is captured";
}

// ---- 18.3.19 TRGO and ITR: TIM3's update event clocks TIM2 (ITR2 = TIM3, RM0091 18.4.3) ----

TEST(TimChain, Tim3UpdateClocksTim2ThroughItr2OnTheChip) {
    Chip c;
    c.wr(kRcc + 0x1C, 3u, 0);  // TIM2EN, TIM3EN
    c.wr(kTim3 + PSC, 7, 0);
    c.wr(kTim3 + ARR, 99, 0);  // 100 us per update at 1 MHz
    c.wr(kTim3 + EGR, UG.bit(), 0);
    c.wr(kTim3 + CR2, MMS.put(0, kMmsUpdate), 0);
    c.wr(kTim2 + SMCR, TS.put(0, 2) | SMS.put(0, kExternalClock1), 0);
    c.wr(kTim2 + CR1, CEN.bit(), 0);
    c.wr(kTim3 + CR1, CEN.bit(), 0);
    EXPECT_EQ(c.rd(kTim2 + CNT, 1050 * kUs), 10u) << "TIM2 counts TIM3's update events";
    EXPECT_EQ(c.rd(kTim2 + CNT, 10'050 * kUs), 100u);
    EXPECT_TRUE(c.sink.errors.empty() && c.sink.gaps.empty());
}

TEST(TimChain, TrgoWakesTheMasterOnlyWhenSomethingListens) {
    TestSink sink;
    Scheduler sched;
    Stm32f0Tim master{"TIM3", sink, sched, [](bool) {}, [] { return uint64_t{48'000'000}; }, kTim3Shape};
    Stm32f0Tim slave{"TIM2", sink, sched, [](bool) {}, [] { return uint64_t{48'000'000}; }, kTim2Shape};
    slave.connect_itr(2, master);
    master.write(PSC, 4, 47, 0);
    master.write(ARR, 4, 999, 0);
    master.write(CR2, 4, MMS.put(0, kMmsUpdate), 0);
    master.write(EGR, 4, UG.bit(), 0);
    master.write(SR, 4, 0, 0);
    master.write(CR1, 4, CEN.bit(), 0);
    EXPECT_EQ(sched.next(), kNever) << "no listener: the updates cost nothing";
    std::vector<Time> pulses;
    bool adc_enabled = true;
    master.on_trgo = [&](Time t) { pulses.push_back(t); };
    master.trgo_listened = [&] { return adc_enabled; };
    master.listeners_changed(0);
    EXPECT_EQ(sched.next(), 1'000'000) << "a listener makes the update observable";
    sched.run_due(3'000'000);
    EXPECT_EQ(pulses, (std::vector<Time>{1'000'000, 2'000'000, 3'000'000}));
    adc_enabled = false;
    master.listeners_changed(3'000'000);
    EXPECT_EQ(sched.next(), kNever) << "the listener stopped: no more wake-ups";
    slave.write(SMCR, 4, TS.put(0, 2) | SMS.put(0, kExternalClock1), 3'000'000);
    EXPECT_EQ(sched.next(), 4'000'000) << "a slave using ITR2 makes it observable";
}

// 18.4.2 MMS = 100: TRGO is OC1REF; TIM2 gated by it counts while TIM3's PWM pulse is high.
TEST(TimChain, GatedByTheMastersOc1Ref) {
    TestSink sink;
    Scheduler sched;
    const auto hz = [] { return uint64_t{48'000'000}; };
    Stm32f0Tim master{"TIM3", sink, sched, [](bool) {}, hz, kTim3Shape};
    Stm32f0Tim slave{"TIM2", sink, sched, [](bool) {}, hz, kTim2Shape};
    slave.connect_itr(2, master);
    slave.write(PSC, 4, 47, 0);
    slave.write(EGR, 4, UG.bit(), 0);
    slave.write(SMCR, 4, TS.put(0, 2) | SMS.put(0, kSlaveGated), 0);
    slave.write(CR1, 4, CEN.bit(), 0);
    master.write(PSC, 4, 47, 0);
    master.write(ARR, 4, 999, 0);
    master.write(CCR1, 4, 300, 0);
    master.write(CCMR1, 4, OCM.put(0, kPwm1), 0);
    master.write(CR2, 4, MMS.put(0, kMmsOc1Ref), 0);
    master.write(EGR, 4, UG.bit(), 0);
    master.write(CR1, 4, CEN.bit(), 0);
    sched.run_due(5'500'000);
    EXPECT_EQ(slave.read(CNT, 4, 5'500'000), 5u * 300u + 300u) << "300 us of each 1000 us period, 5.5 periods";
    EXPECT_TRUE(sink.errors.empty() && sink.gaps.empty());
}

// CCxS = 11: IC1 on TRC, here TRGI = ITR2 = the master's update pulses (18.4.7).
TEST(TimChain, CaptureOnTrc) {
    TestSink sink;
    Scheduler sched;
    const auto hz = [] { return uint64_t{48'000'000}; };
    Stm32f0Tim master{"TIM3", sink, sched, [](bool) {}, hz, kTim3Shape};
    Stm32f0Tim slave{"TIM2", sink, sched, [](bool) {}, hz, kTim2Shape};
    slave.connect_itr(2, master);
    slave.write(SMCR, 4, TS.put(0, 2), 0);
    slave.write(CCMR1, 4, CCS.put(0, kCcTrc), 0);
    slave.write(CCER, 4, CCE.bit(), 0);
    slave.write(CR1, 4, CEN.bit(), 0);  // 48 MHz counting, PSC = 0
    master.write(PSC, 4, 47, 0);
    master.write(ARR, 4, 249, 0);
    master.write(EGR, 4, UG.bit(), 0);  // PSC takes effect at an update event (18.3.2); MMS = 000: a TRGO pulse
    master.write(CR2, 4, MMS.put(0, kMmsUpdate), 0);
    master.write(CR1, 4, CEN.bit(), 0);
    EXPECT_EQ(slave.read(CCR1, 4, 600'000), 500'000u * 48u / 1000u) << "the second update, at 500 us";
    EXPECT_TRUE(CC1OF.on(slave.read(SR, 4, 600'000)));
}

// 18.3.3 external clock mode 2: ECE counts ETR's edges (ETP: falling), ETPS = /2.
TEST(TimSlave, ExternalClockMode2CountsEtrEdges) {
    Rig r;
    r.wr(SMCR, ECE.bit() | ETP.bit() | ETPS.put(0, 1), 0);
    r.wr(CR1, CEN.bit(), 0);
    for (unsigned k = 0; k < 9; ++k) {
        r.tim.etr_input(true, (2 * k + 1) * kUs);
        r.tim.etr_input(false, (2 * k + 2) * kUs);
    }
    EXPECT_EQ(r.rd(CNT, 100 * kUs), 4u) << "9 falling edges, every second counts";
}

// 18.4.3 ETF = 1111 (fDTS/32, N = 8: 5.33 us at 48 MHz) on ETR: 2 us pulses are rejected.
TEST(TimSlave, EtrFilterRejectsShortPulses) {
    Rig r;
    r.wr(SMCR, ECE.bit() | ETF.put(0, 15), 0);
    r.wr(CR1, CEN.bit(), 0);
    for (unsigned k = 0; k < 5; ++k) {  // 5 short pulses, then 3 long ones
        r.tim.etr_input(true, (10 * k + 10) * kUs);
        r.tim.etr_input(false, (10 * k + 12) * kUs);
    }
    for (unsigned k = 0; k < 3; ++k) {
        r.tim.etr_input(true, (20 * k + 100) * kUs);
        r.tim.etr_input(false, (20 * k + 110) * kUs);
    }
    EXPECT_EQ(r.rd(CNT, 200 * kUs), 3u);
    EXPECT_TRUE(r.sink.gaps.empty()) << r.errors();
}

TEST(TimChain, CcEventHookAndItsListener) {
    Rig r;
    std::vector<std::pair<Time, unsigned>> events;
    r.tim.on_cc_event = [&](Time t, unsigned ch) { events.push_back({t, ch}); };
    r.tim.cc_event_listened = [](unsigned ch) { return ch == 1; };
    r.wr(CCR2, 250, 0);
    r.wr(CCMR1, 0, 0);  // channel 2 frozen: nothing else observes its matches
    r.start(47, 999);
    EXPECT_EQ(r.sched.next(), 250'000);
    r.sched.run_due(1'300'000);
    std::vector<Time> ch2;
    for (const auto &[t, ch] : events)
        if (ch == 1) ch2.push_back(t);
    EXPECT_EQ(ch2, (std::vector<Time>{250'000, 1'250'000})) << "CCR2 = 250 at 1 MHz, ARR = 999";
}

// ---- 19.4.11 TIM14's TI1 on HSE/32: a capture every 32 TIMCLK periods of an 8 MHz crystal ----

TEST(TimTim14, CapturesHseDiv32) {
    Chip c;
    c.wr(kRcc + 0x00, c.rd(kRcc, 0) | (1u << 16), 0);  // HSEON; HSERDY after tsu(HSE) = 2 ms
    c.wr(kRcc + 0x1C, 1u << 8, 3'000'000);             // TIM14EN
    ASSERT_TRUE((c.rd(kRcc, 3'000'000) >> 17) & 1u) << "HSERDY";
    c.wr(kTim14 + OR, kTi1HseDiv32, 3'000'000);
    c.wr(kTim14 + CCMR1, CCS.put(0, kCcDirect) | ICPSC.put(0, 3), 3'000'000);  // every 8th edge
    c.wr(kTim14 + CCER, CCE.bit(), 3'000'000);
    c.wr(kTim14 + DIER, CC1IE.bit(), 3'000'000);
    c.wr(kTim14 + CR1, CEN.bit(), 3'000'000);
    std::vector<uint32_t> captures;
    for (Time t = 3'000'000; captures.size() < 4 && t < 4'000'000; t = c.sched.next()) {
        c.sched.run_due(t);
        if (CC1IF.on(c.rd(kTim14 + SR, t))) captures.push_back(c.rd(kTim14 + CCR1, t));
    }
    ASSERT_EQ(captures.size(), 4u);
    // 8 periods of HSE/32 = 256 HSE periods = 256 TIMCLK periods (HSI 8 MHz, as the crystal)
    for (size_t i = 1; i < captures.size(); ++i) EXPECT_EQ((captures[i] - captures[i - 1]) & 0xFFFFu, 256u);
    EXPECT_TRUE(c.sink.errors.empty() && c.sink.gaps.empty());
}

TEST(TimTim14, FollowsHseStartingAfterTheRemap) {
    Chip c;
    c.wr(kRcc + 0x1C, 1u << 8, 0);
    c.wr(kTim14 + OR, kTi1HseDiv32, 0);
    c.wr(kTim14 + CCMR1, CCS.put(0, kCcDirect), 0);
    c.wr(kTim14 + CCER, CCE.bit(), 0);
    c.wr(kTim14 + CR1, CEN.bit(), 0);
    EXPECT_FALSE(CC1IF.on(c.rd(kTim14 + SR, 1000 * kUs))) << "HSE off: TI1 has no edges";
    c.wr(kRcc + 0x00, c.rd(kRcc, 1000 * kUs) | (1u << 16), 1000 * kUs);  // HSEON
    for (Time t = 1000 * kUs; t < 4000 * kUs && !((c.rd(kRcc, t) >> 17) & 1u); t += 10 * kUs) {
    }
    const uint32_t a = c.rd(kTim14 + CCR1, 4000 * kUs), b = c.rd(kTim14 + CCR1, 4000 * kUs + 40 * kUs);
    EXPECT_EQ((b - a) & 0xFFFFu, 320u) << "10 periods of HSE/32 once HSERDY is seen";
}

TEST(TimTim14, CapturesMcoOnSysclk) {
    Chip c;
    c.wr(kRcc + 0x04, 4u << 24, 0);  // CFGR MCO = SYSCLK (HSI 8 MHz), MCOPRE = /1
    c.wr(kRcc + 0x1C, 1u << 8, 0);
    c.wr(kTim14 + OR, kTi1Mco, 0);
    c.wr(kTim14 + CCMR1, CCS.put(0, kCcDirect) | ICPSC.put(0, 3), 0);
    c.wr(kTim14 + CCER, CCE.bit(), 0);
    c.wr(kTim14 + CR1, CEN.bit(), 0);
    const uint32_t a = c.rd(kTim14 + CCR1, 1000 * kUs), b = c.rd(kTim14 + CCR1, 1000 * kUs + 8 * 125 * 5);
    EXPECT_EQ((b - a) & 0xFFFFu, 40u) << "5 captures of 8 MCO periods, one TIMCLK period each";
    EXPECT_TRUE(CC1OF.on(c.rd(kTim14 + SR, 1000 * kUs + 8 * 125 * 5))) << "captures left unread overcapture";
}

// ---- 17.3.12 break, 17.4.18 LOCK ----

TEST(TimBreak, BreakInputClearsMoeAndLockFreezesBdtr) {
    Rig r("TIM1", kTim1Shape);
    r.wr(BDTR, MOE.bit() | BKE.bit() | BKP.bit() | DTG.put(0, 10) | LOCK.put(0, 1), 0);
    r.tim.break_input(true, 100 * kUs);
    const uint32_t bdtr = r.rd(BDTR, 200 * kUs);
    EXPECT_FALSE(MOE.on(bdtr)) << "BKIN at its active level (BKP = 1) clears MOE";
    EXPECT_TRUE(BIF.on(r.rd(SR, 200 * kUs)));
    r.wr(BDTR, MOE.bit() | DTG.put(0, 99), 300 * kUs);
    EXPECT_EQ(DTG.get(r.rd(BDTR, 300 * kUs)), 10u) << "LOCK level 1 freezes DTG";
    EXPECT_EQ(LOCK.get(r.rd(BDTR, 300 * kUs)), 1u) << "LOCK is written once after reset";
    EXPECT_TRUE(BKE.on(r.rd(BDTR, 300 * kUs)));
    EXPECT_FALSE(MOE.on(r.rd(BDTR, 300 * kUs))) << "MOE stays cleared while the break is active";
}

// ---- 17.4.19-17.4.20 DMA burst: DMAR reaches DBA, DBA + 1, ..., DBA + DBL in turn ----

TEST(TimBurst, DmarStepsThroughTheRegistersFromDba) {
    Rig r;
    r.wr(DCR, DBA.put(0, CCR1 / 4) | DBL.put(0, 2), 0);  // CCR1, CCR2, CCR3
    for (uint32_t v : {11u, 22u, 33u, 44u}) r.wr(DMAR, v, 0);
    EXPECT_EQ(r.rd(CCR1, 0), 44u) << "the 4th access starts the next burst at DBA";
    EXPECT_EQ(r.rd(CCR2, 0), 22u);
    EXPECT_EQ(r.rd(CCR3, 0), 33u);
    EXPECT_EQ(r.rd(DMAR, 0), 22u) << "reads step on from where the writes left off";
    EXPECT_TRUE(r.sink.errors.empty() && r.sink.gaps.empty()) << r.errors();
}

// ---- the chip's timer-pin table against the board data (DS9826 tables 14-15) ----

TEST(TimPins, TableMatchesTheMcuFile) {
    std::ifstream in(std::string(HIL_SOURCE_DIR) + "/boards/mcu/stm32f072rb.yaml");
    ASSERT_TRUE(in) << "boards/mcu/stm32f072rb.yaml";
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    const size_t from = text.find("\npins:"), to = text.find("\nanalog:");
    ASSERT_NE(from, std::string::npos);
    const std::string pins = text.substr(from, to - from);
    std::set<std::string> yaml, cpp;
    // Each pin row: "PA6: {0: ..., 1: TIM3_CH1, ...}" possibly over two lines.
    const std::regex row(R"(P([A-F])(\d+): \{([^}]*)\})"), af(R"((\d+): (\[[^\]]*\]|[A-Z0-9_]+))"),
        sig(R"(TIM(\d+)_(CH\dN?|ETR|BKIN|CH1_ETR)\b)");
    for (auto r = std::sregex_iterator(pins.begin(), pins.end(), row); r != std::sregex_iterator(); ++r) {
        const std::string body = (*r)[3];
        for (auto a = std::sregex_iterator(body.begin(), body.end(), af); a != std::sregex_iterator(); ++a) {
            const std::string signals = (*a)[2];
            for (auto s = std::sregex_iterator(signals.begin(), signals.end(), sig); s != std::sregex_iterator(); ++s) {
                const std::string key = std::string((*r)[1]) + std::string((*r)[2]) + "/" + std::string((*a)[1]) + "/" +
                                        std::string((*s)[1]) + "/";
                if ((*s)[2] == "CH1_ETR") {
                    yaml.insert(key + "CH1");
                    yaml.insert(key + "ETR");
                } else {
                    yaml.insert(key + std::string((*s)[2]));
                }
            }
        }
    }
    for (const auto &p : Stm32f072::timer_pins())
        cpp.insert(std::string(1, static_cast<char>('A' + p.port)) + std::to_string(p.pin) + "/" + std::to_string(p.af) +
                   "/" + std::to_string(p.tim) + "/" + p.signal);
    EXPECT_GT(yaml.size(), 40u) << "the parse found too few timer pins";
    std::string only_yaml, only_cpp;
    for (const auto &k : yaml)
        if (!cpp.count(k)) only_yaml += " " + k;
    for (const auto &k : cpp)
        if (!yaml.count(k)) only_cpp += " " + k;
    EXPECT_TRUE(only_yaml.empty() && only_cpp.empty())
        << "only in boards/mcu/stm32f072rb.yaml:" << only_yaml << "\nonly in Stm32f072::timer_pins():" << only_cpp;
}
