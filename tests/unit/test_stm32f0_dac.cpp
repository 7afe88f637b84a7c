// SPDX-License-Identifier: MIT
// The DAC per RM0091 section 14, alone and on the chip, where the ADC reads its pin back: the
// data formats of 14.5.1, DOR at once or on a trigger, the triangle's period from MAMP
// (14.5.6: 2^(MAMP+1) steps up and as many down), the noise generator's maximal sequence,
// DMA underrun, and DS9826's (DAC characteristics) buffered output swing (0.2 V to VDDA - 0.2 V).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "chip_host.hpp"
#include "hil/stm32f072.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::dac;

namespace {
struct Dac : ::testing::Test {
    TestSink sink;
    bool irq = false;
    Stm32f0Dac d{sink, [this](bool l) { irq = l; }, [] { return 3.3; }};
};
}  // namespace

// 14.10: reset values.
TEST_F(Dac, ResetValues) {
    for (uint32_t off : {CR, DHR12R1, DHR12R2, DOR1, DOR2, SR}) EXPECT_EQ(d.read(off, 4, 0), 0u) << off;
    EXPECT_TRUE(std::isnan(d.output_v(0))) << "a disabled channel drives nothing";
}

// 14.5.1: the 12-bit right, 12-bit left and 8-bit formats, single and dual, land in the same DHR.
TEST_F(Dac, DataFormats) {
    d.write(CR, 4, EN.bit() | EN.bit() << kChannelShift, 0);
    d.write(DHR12R1, 4, 0xABC, 0);
    EXPECT_EQ(d.read(DOR1, 4, 0), 0xABCu);
    d.write(DHR12L1, 4, 0x1230, 0);
    EXPECT_EQ(d.read(DOR1, 4, 0), 0x123u);
    d.write(DHR8R2, 4, 0x5A, 0);
    EXPECT_EQ(d.read(DOR2, 4, 0), 0x5A0u);
    d.write(DHR12RD, 4, 0x0456'0789u, 0);
    EXPECT_EQ(d.read(DOR1, 4, 0), 0x789u);
    EXPECT_EQ(d.read(DOR2, 4, 0), 0x456u);
    d.write(DHR8RD, 4, 0x1122u, 0);
    EXPECT_EQ(d.read(DOR1, 4, 0), 0x220u);
    EXPECT_EQ(d.read(DOR2, 4, 0), 0x110u);
    EXPECT_EQ(d.read(DHR12LD, 4, 0), (0x220u << 4) | (0x110u << 20));
}

// 14.5.4 and DS9826's DAC characteristics: VDDA x DOR / 4096; the buffer cannot swing within 0.2 V of the rails.
TEST_F(Dac, OutputVoltageAndBufferSwing) {
    d.write(CR, 4, EN.bit() | BOFF.bit(), 0);
    d.write(DHR12R1, 4, 2048, 0);
    EXPECT_DOUBLE_EQ(d.output_v(0), 1.65);
    d.write(DHR12R1, 4, 0, 0);
    EXPECT_DOUBLE_EQ(d.output_v(0), 0.0);
    d.write(CR, 4, EN.bit(), 0);  // buffer on
    EXPECT_DOUBLE_EQ(d.output_v(0), 0.2);
    d.write(DHR12R1, 4, 4095, 0);
    EXPECT_DOUBLE_EQ(d.output_v(0), 3.1);
}

// 14.5.3: with TEN, DHR reaches DOR only on the selected trigger; SWTRIGR is trigger 7.
TEST_F(Dac, TriggeredLoad) {
    d.write(CR, 4, EN.bit() | TEN.bit() | TSEL.put(0, kSoftwareTrigger), 0);
    d.write(DHR12R1, 4, 1000, 0);
    EXPECT_EQ(d.read(DOR1, 4, 0), 0u);
    d.external_trigger(3, 0);  // another source: nothing
    EXPECT_EQ(d.read(DOR1, 4, 0), 0u);
    d.write(SWTRIGR, 4, 1, 0);
    EXPECT_EQ(d.read(DOR1, 4, 0), 1000u);
    EXPECT_EQ(d.read(SWTRIGR, 4, 0), 0u);
    d.write(CR, 4, EN.bit() | TEN.bit() | TSEL.put(0, 1), 0);  // TIM3 TRGO
    EXPECT_TRUE(d.listens_to(1));
    d.write(DHR12R1, 4, 2000, 0);
    d.external_trigger(1, 0);
    EXPECT_EQ(d.read(DOR1, 4, 0), 2000u);
}

// 14.5.6: MAMP = 3 counts 0..15 up and back down, added to DHR: a period of 2 x 15 triggers.
TEST_F(Dac, TrianglePeriodFromAmplitude) {
    d.write(CR, 4, EN.bit() | TEN.bit() | TSEL.put(0, kSoftwareTrigger) | WAVE.put(0, kTriangle) | MAMP.put(0, 3), 0);
    d.write(DHR12R1, 4, 100, 0);
    std::vector<uint32_t> out;
    for (int i = 0; i < 31; ++i) {
        d.write(SWTRIGR, 4, 1, 0);
        out.push_back(d.read(DOR1, 4, 0));
    }
    EXPECT_EQ(out.front(), 101u);
    EXPECT_EQ(*std::max_element(out.begin(), out.end()), 115u);
    EXPECT_EQ(out[14], 115u);
    EXPECT_EQ(out[29], 100u);
    EXPECT_EQ(out[30], 101u) << "the period is 30 triggers";
}

// 14.5.5: the noise is a maximal-length LFSR: with all 12 bits unmasked it visits 4095 values
// before repeating, never 0.
TEST_F(Dac, NoiseIsAMaximalSequence) {
    d.write(CR, 4, EN.bit() | BOFF.bit() | TEN.bit() | TSEL.put(0, kSoftwareTrigger) | WAVE.put(0, kNoise) | MAMP.put(0, 11), 0);
    std::set<uint32_t> seen;
    for (int i = 0; i < 4095; ++i) {
        d.write(SWTRIGR, 4, 1, 0);
        seen.insert(d.read(DOR1, 4, 0));
    }
    EXPECT_EQ(seen.size(), 4095u);
    EXPECT_EQ(seen.count(0), 0u);
}

// 14.6: a trigger with DMAEN requests the next data; a second before the DMA answered is an
// underrun (DMAUDR1, and the TIM6_DAC line with DMAUDRIE1).
TEST_F(Dac, DmaUnderrun) {
    d.write(CR, 4, EN.bit() | TEN.bit() | TSEL.put(0, 4) | DMAEN.bit() | DMAUDRIE.bit(), 0);
    d.external_trigger(4, 0);
    EXPECT_TRUE(d.dma_request(0));
    d.dma_acknowledge(0);
    d.external_trigger(4, 10);
    EXPECT_FALSE(irq);
    d.external_trigger(4, 20);
    EXPECT_TRUE(DMAUDR.on(d.read(SR, 4, 20)));
    EXPECT_TRUE(irq);
    d.write(SR, 4, DMAUDR.bit(), 30);
    EXPECT_FALSE(irq);
}

// On the chip: DAC channel 1 drives PA4, and the ADC's channel 4 reads it back (a second
// peripheral as the check): 1000 of 4096 at 3.3 V is 0.806 V, converted back to 1000.
TEST(DacOnChip, AdcReadsTheDacPin) {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    Stm32f072 chip{sink, sched, bus, test_host()};
    Time now = 0;
    const auto wr = [&](uint32_t a, uint32_t v) { chip.write(a, 4, v, now); };
    const auto rd = [&](uint32_t a) { uint32_t v = 0; chip.read(a, 4, now, v); return v; };
    wr(0x4002101Cu, 1u << 29);                      // APB1ENR DACEN
    wr(0x40021018u, 1u << 9);                       // APB2ENR ADCEN
    wr(0x40021014u, (1u << 17) | 0x14u);            // AHBENR IOPAEN
    wr(0x48000000u, 0x28000000u | (3u << 8));       // PA4 analog
    wr(kBase + CR, EN.bit() | BOFF.bit());
    wr(kBase + DHR12R1, 1000);
    wr(adc::kBase + adc::CR, adc::ADEN.bit());
    now = sched.next();
    sched.run_due(now);
    wr(adc::kBase + adc::CHSELR, 1u << 4);
    wr(adc::kBase + adc::CR, adc::ADSTART.bit());
    now = sched.next();
    sched.run_due(now);
    EXPECT_NEAR(static_cast<double>(rd(adc::kBase + adc::DR)), 1000.0, 1.0);
    EXPECT_TRUE(sink.errors.empty());
    EXPECT_TRUE(sink.gaps.empty());
}

// RM0091 21 and 14.5.3 on the chip: the basic timer TIM6 (no channels: CCMR1 is reserved) with
// MMS = update triggers the DAC (TSEL 000) at each update, its UIF shares NVIC line 17 with the
// DAC's underrun, and TIM7's update is its own line 18.
TEST(DacOnChip, Tim6TriggersTheDacAndSharesItsLine) {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    bool nvic[33] = {};
    Stm32f072 chip{sink, sched, bus, test_host([&](unsigned line, bool l) { nvic[line] = l; })};
    Time now = 0;
    const auto wr = [&](uint32_t a, uint32_t v) { chip.write(a, 4, v, now); };
    const auto rd = [&](uint32_t a) { uint32_t v = 0; chip.read(a, 4, now, v); return v; };
    constexpr uint32_t kTim6 = 0x40001000u, kTim7 = 0x40001400u;
    wr(0x4002101Cu, (1u << 4) | (1u << 5) | (1u << 29));  // APB1ENR TIM6EN, TIM7EN, DACEN
    wr(kTim6 + 0x18, 0x68);  // CCMR1: reserved on a basic timer
    EXPECT_EQ(sink.errors.size(), 1u);
    wr(kTim6 + 0x28, 7);
    wr(kTim6 + 0x2C, 99);    // 10 kHz
    wr(kTim6 + 0x14, 1);     // UG
    wr(kTim6 + 0x10, 0);
    wr(kTim6 + 0x04, 2u << 4);
    wr(kBase + CR, EN.bit() | TEN.bit() | TSEL.put(0, 0) | WAVE.put(0, kTriangle) | MAMP.put(0, 5));
    wr(kTim6 + 0x0C, 1);     // UIE
    wr(kTim6 + 0x00, 1);
    sched.run_due(now = 1'000'000 + 50'000);
    EXPECT_EQ(rd(kBase + DOR1), 10u);
    EXPECT_TRUE(nvic[kIrqTim6Dac]);
    wr(kTim6 + 0x10, 0);
    EXPECT_FALSE(nvic[kIrqTim6Dac]);
    wr(kTim7 + 0x2C, 9);
    wr(kTim7 + 0x0C, 1);
    wr(kTim7 + 0x00, 1);
    sched.run_due(now += 2'000);
    EXPECT_TRUE(nvic[kIrqTim7]);
    EXPECT_EQ(sink.errors.size(), 1u);
    EXPECT_TRUE(sink.gaps.empty());
}
