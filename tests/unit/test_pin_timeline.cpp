// SPDX-License-Identifier: MIT
// The pins as a logic analyser sees them: the chip's pin log (runtime/pin_observer.hpp) from
// GPIO and timer registers written as RM0091 gives them, and its reading back
// (pin_timeline.hpp): each measurement checked against the register arithmetic and against a
// brute-force sampler of the level that shares nothing with the edge walker.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "chip_host.hpp"
#include "pin_timeline.hpp"
#include "runtime/pin_observer.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
constexpr int64_t kMs = 1'000'000;

// The chip's pin events as evaluate reads them back.
struct PinLog : EventSink {
    std::vector<Event> events;
    void event(Time t, const char *kind, const std::string &text) override { events.push_back({t, kind, text}); }
    void guest_error(Time, uint32_t, const std::string &) override {}
    void unmodelled(Time, uint32_t, const std::string &, GapScope) override {}
};

// Edges by sampling the level every `step` ns: slow, obvious, independent of the walker.
std::vector<int64_t> sampled_edges(const PinHistory &h, int64_t from, int64_t to, int64_t step) {
    std::vector<int64_t> edges;
    int last = level_at(h, from);
    for (int64_t t = from + step; t <= to; t += step) {
        const int l = level_at(h, t);
        if (l >= 0 && last >= 0 && l != last) edges.push_back(t);
        last = l;
    }
    return edges;
}

PinSegment wave(int64_t t, double high, double period, double rise) {
    PinSegment s;
    s.t_ns = t;
    s.kind = PinSegment::Kind::wave;
    s.high_ns = high;
    s.period_ns = period;
    s.rise_ns = rise;
    return s;
}
PinSegment level(int64_t t, PinSegment::Kind k) {
    PinSegment s;
    s.t_ns = t;
    s.kind = k;
    return s;
}
}  // namespace

TEST(PinTimeline, EdgesOfWavesAndLevelsMatchASampler) {
    // 1 us resolution everywhere, so the sampler lands on every edge exactly.
    const PinHistory h = {level(0, PinSegment::Kind::low), wave(10'000, 3'000, 10'000, 4'000),
                          level(200'000, PinSegment::Kind::high), wave(250'000, 7'000, 20'000, 0),
                          level(400'000, PinSegment::Kind::undriven), level(450'000, PinSegment::Kind::low)};
    std::vector<int64_t> walked;
    for (int64_t e : pin_edges(h, 0, 500'000, EdgeDir::any, 100000)) walked.push_back(e);
    EXPECT_EQ(walked, sampled_edges(h, 0, 500'000, 1'000));
    EXPECT_EQ(pin_edges(h, 0, 500'000, EdgeDir::rising, 100000).size() + pin_edges(h, 0, 500'000, EdgeDir::falling, 100000).size(),
              walked.size());
}

TEST(PinTimeline, ALongWaveCountedInBulkEqualsItsPeriods) {
    // 1 kHz at 25 % for 10 s: 10000 periods, counted in O(1) between the first and last two.
    const PinHistory h = {wave(0, 250'000, 1'000'000, 0)};
    const PinStats s = pin_stats(h, 0, 10'000 * kMs / 1000 * 1000);
    EXPECT_EQ(s.rising, 10000u);
    EXPECT_EQ(s.falling, 10000u);
    EXPECT_DOUBLE_EQ(s.period.min, 1e6);
    EXPECT_DOUBLE_EQ(s.period.max, 1e6);
    EXPECT_EQ(s.period.n, 9999u);
    EXPECT_DOUBLE_EQ(s.high.min, 250'000);
    EXPECT_DOUBLE_EQ(s.high.max, 250'000);
    EXPECT_NEAR(100.0 * s.high_ns / s.known_ns, 25.0, 1e-9);
    // The same wave cut into 1000 segments of 10 periods (no bulk): the same counts.
    PinHistory cut;
    for (int k = 0; k < 1000; ++k) cut.push_back(wave(k * 10 * kMs, 250'000, 1'000'000, 0));
    const PinStats c = pin_stats(cut, 0, 10'000 * kMs);
    EXPECT_EQ(c.rising, s.rising);
    EXPECT_EQ(c.period.n, s.period.n);
    EXPECT_DOUBLE_EQ(c.high_ns, s.high_ns);
}

TEST(PinTimeline, AnUndrivenStretchBreaksTheIntervals) {
    const PinHistory h = {level(0, PinSegment::Kind::low), level(1 * kMs, PinSegment::Kind::high),
                          level(2 * kMs, PinSegment::Kind::undriven), level(10 * kMs, PinSegment::Kind::high),
                          level(11 * kMs, PinSegment::Kind::low)};
    const PinStats s = pin_stats(h, 0, 20 * kMs);
    EXPECT_EQ(s.rising, 1u);   // z -> 1 is no edge
    EXPECT_EQ(s.falling, 1u);  // 1 -> z neither; 1 -> 0 at 11 ms is
    EXPECT_EQ(s.toggle.n, 0u); // no interval spans the undriven 8 ms
    EXPECT_EQ(level_at(h, 5 * kMs), -1);
    EXPECT_EQ(level_at(h, 10 * kMs), 1);
}

TEST(PinTimeline, MalformedPinEventsAreInputErrors) {
    EXPECT_THROW(pin_histories({{0, "pin", "PA5 banana"}}), InputError);
    EXPECT_THROW(pin_histories({{0, "pin", "PA8 TIM1_CH1 high 9 us period 5 us rise 0 us"}}), InputError);  // high > period
    EXPECT_THROW(pin_histories({{0, "pin", ""}}), InputError);
}

// ---- the chip's pins: GPIO and timers as RM0091 gives them, into the pin log ----

namespace {
// A chip with the pin observer on it; clock() sets an RCC enable bit (RM0091 6.4.6, 6.4.7).
struct ObservedChip {
    PinLog log;
    Scheduler sched;
    I2cBus bus;
    Stm32f072 chip{log, sched, bus, test_host()};
    PinObserver obs{chip, log};
    ObservedChip() { obs.wire(); }
    void clock(uint32_t enr, unsigned bit) {
        uint32_t v = 0;
        chip.read(enr, 4, 0, v);
        chip.write(enr, 4, v | (1u << bit), 0);
    }
};
constexpr uint32_t kAhbEnr = 0x40021014u, kApb2Enr = 0x40021018u;
}  // namespace

TEST(PinObserver, GpioOutputsOpenDrainAndAlternateFunctions) {
    ObservedChip c;
    Stm32f072 &chip = c.chip;
    constexpr uint32_t gpioc = 0x48000800u;
    c.clock(kAhbEnr, 19);  // IOPCEN
    chip.write(gpioc + gpio::MODER, 4, 1u << 12, 1000);    // PC6 output: ODR 0 drives it low
    chip.write(gpioc + gpio::BSRR, 4, 1u << 6, 2000);      // BS6
    chip.write(gpioc + gpio::OTYPER, 4, 1u << 6, 3000);    // open drain at 1: released (8.3.10)
    chip.write(gpioc + gpio::BRR, 4, 1u << 6, 4000);       // open drain at 0: low again
    chip.write(gpioc + gpio::MODER, 4, 2u << 12, 5000);    // AF0: TIM3_CH1 (off: TIM3 not running)
    std::vector<std::string> got;
    for (const Event &e : c.log.events)
        if (e.kind == "pin" && e.detail.rfind("PC6", 0) == 0) got.push_back(std::to_string(e.t_ns) + " " + e.detail);
    EXPECT_EQ(got, (std::vector<std::string>{"1000 PC6 0", "2000 PC6 1", "3000 PC6 z", "4000 PC6 0", "5000 PC6 TIM3_CH1 off"}));
}

TEST(PinObserver, ComplementaryOutputsWithDeadTimeAtThePins) {
    ObservedChip c;
    Stm32f072 &chip = c.chip;
    constexpr uint32_t gpioa = 0x48000000u, tim1 = 0x40012C00u;
    c.clock(kAhbEnr, 17);   // IOPAEN
    c.clock(kApb2Enr, 11);  // TIM1EN
    // PA8 TIM1_CH1 and PA7 TIM1_CH1N, both AF2 (DS9826 table 14).
    chip.write(gpioa + gpio::AFRL, 4, 2u << 28, 0);
    chip.write(gpioa + gpio::AFRH, 4, 2u, 0);
    chip.write(gpioa + gpio::MODER, 4, 0x28000000u | (2u << 14) | (2u << 16), 0);
    // 8 MHz: ARR 399 (50 us), CCR1 100 (12.5 us of OCxREF), DTG 16 (2 us), PWM1, MOE.
    chip.write(tim1 + tim::ARR, 4, 399, 0);
    chip.write(tim1 + tim::CCR1, 4, 100, 0);
    chip.write(tim1 + tim::CCMR1, 4, 6u << 4, 0);
    chip.write(tim1 + tim::BDTR, 4, 16u | (1u << 15), 0);
    chip.write(tim1 + tim::CCER, 4, 1u | 4u, 0);
    chip.write(tim1 + tim::EGR, 4, 1, 0);
    chip.write(tim1 + tim::CR1, 4, 1, 10'000);
    const auto h = pin_histories(c.log.events);
    ASSERT_TRUE(h.count("PA8") && h.count("PA7"));
    const int64_t from = 100'000, to = 1'100'000;  // 20 periods
    const PinStats ch = pin_stats(h.at("PA8"), from, to), chn = pin_stats(h.at("PA7"), from, to);
    EXPECT_NEAR(ch.high.min, 12'500 - 2'000, 1);    // the rising edge is 2 us late
    EXPECT_NEAR(chn.high.min, 37'500 - 2'000, 1);   // the complement, also 2 us late
    EXPECT_NEAR(ch.period.max, 50'000, 1);
    // Never both high: at every sample, CH1 and CH1N are not 1 together.
    for (int64_t t = from; t < to; t += 250) EXPECT_FALSE(level_at(h.at("PA8"), t) == 1 && level_at(h.at("PA7"), t) == 1) << t;
    // RM0091 17.3.11 (figure "complementary output with dead-time insertion"): CH1 rises the
    // dead time after OC1REF, which rises at each update (the counter started at 10 us).
    for (int64_t r : pin_edges(h.at("PA8"), from, to, EdgeDir::rising, 100)) EXPECT_NEAR(static_cast<double>((r - 10'000) % 50'000), 2'000, 1) << r;
    // From CH1's fall to CH1N's rise, the dead time.
    const auto falls = pin_edges(h.at("PA8"), from, to, EdgeDir::falling, 100);
    const auto rises = pin_edges(h.at("PA7"), from, to + 50'000, EdgeDir::rising, 100);
    ASSERT_FALSE(falls.empty());
    const auto next = std::lower_bound(rises.begin(), rises.end(), falls.front());
    ASSERT_NE(next, rises.end());
    EXPECT_NEAR(static_cast<double>(*next - falls.front()), 2'000, 1);
}

TEST(PinTimeline, TheMcoClockOnPa8IsAWave) {
    // The chip logs MCO as a clock (stm32f072.cpp); the pin observer logs PA8's AF0 at the same moment.
    const auto h = pin_histories({{1000, "pin", "PA8 af0"}, {1000, "pin", "PA8 clock 8000000 Hz"},
                                  {11000, "pin", "PA8 clock 0 Hz"}, {11000, "pin", "PA8 1"}});
    ASSERT_TRUE(h.count("PA8"));
    const PinStats s = pin_stats(h.at("PA8"), 1000, 10999);
    EXPECT_EQ(s.rising, 79u);  // 8 MHz for 10 us: 80 periods, the first already high at the window start
    EXPECT_NEAR(s.period.min, 125, 1e-6);
    EXPECT_EQ(level_at(h.at("PA8"), 12000), 1);
    EXPECT_THROW(pin_histories({{0, "pin", "PA8 clock fast Hz"}}), InputError);
}
