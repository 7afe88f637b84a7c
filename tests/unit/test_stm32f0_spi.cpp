// SPDX-License-Identifier: MIT
// SPI per RM0091 section 28 in master mode: reset values (28.9), frame time from
// PCLK / 2^(BR+1), the 32-bit FIFOs with FTLVL/FRLVL, TXE at half the TXFIFO, RXNE by
// FRXTH, packing on 16-bit access (28.5.9), OVR and MODF with their clearing sequences
// (28.5.10), data sizes above 8 bits, LSBFIRST and the clock mode on the wire, the
// hardware CRC (28.5.12; TXCRCR against the CRC catalogue's CRC-8/SMBUS and
// CRC-16/XMODEM check values), DMA requests, the interrupt line, and the L3GD20 answering
// on SPI (datasheet 5.2) from the same register file as on I2C; and on the chip, SPI2 on
// PB13-PB15 with the gyro's chip select on PC0 as the STM32F072B-Discovery wires it.
#include <gtest/gtest.h>

#include <vector>

#include "chip_host.hpp"
#include "hil/l3gd20.hpp"
#include "hil/stm32f072.hpp"
#include "hil/stm32f0_spi.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::spi;

namespace {
constexpr uint64_t kPclk = 48'000'000;

// A device that records what it was sent and answers with a fixed pattern (or loops back).
struct Recorder : SpiTarget {
    bool selected = false, loopback = false;
    uint32_t answer = 0xA5;
    struct Frame { Time t; uint32_t mosi; unsigned bits, mode; };
    std::vector<Frame> frames;
    void select(Time) override { selected = true; }
    void deselect(Time) override { selected = false; }
    uint32_t exchange(Time t, uint32_t mosi, unsigned bits, unsigned mode) override {
        frames.push_back({t, mosi, bits, mode});
        return loopback ? mosi : answer;
    }
};

struct SpiTest : ::testing::Test {
    TestSink sink;
    Scheduler sched;
    bool irq = false;
    Stm32f0Spi s{"SPI1", sink, sched, [this](bool l) { irq = l; }, [] { return kPclk; }};
    Recorder dev;
    void SetUp() override {
        s.exchange = [this](Time t, uint32_t mosi, unsigned bits, unsigned mode) { return dev.exchange(t, mosi, bits, mode); };
    }
    // Master, software NSS held high, BR as given, 8-bit frames with the 8-bit RX threshold.
    void master(uint32_t br, uint32_t extra_cr1 = 0, uint32_t cr2 = DS.put(0, 7) | FRXTH.bit()) {
        s.write(CR2, 4, cr2, 0);
        s.write(CR1, 4, MSTR.bit() | SSM.bit() | SSI.bit() | BR.put(0, br) | extra_cr1, 0);
        s.write(CR1, 4, MSTR.bit() | SSM.bit() | SSI.bit() | BR.put(0, br) | extra_cr1 | SPE.bit(), 0);
    }
    uint32_t sr(Time t) { return s.read(SR, 4, t); }
};
}  // namespace

// 28.9: CR1 0, CR2 0x0700 (DS 8 bits), SR 0x0002 (TXE), CRCPR 0x0007, I2SPR 0x0002.
TEST_F(SpiTest, ResetValues) {
    EXPECT_EQ(s.read(CR1, 4, 0), 0u);
    EXPECT_EQ(s.read(CR2, 4, 0), 0x0700u);
    EXPECT_EQ(s.read(SR, 4, 0), 0x0002u);
    EXPECT_EQ(s.read(CRCPR, 4, 0), 0x0007u);
    EXPECT_EQ(s.read(RXCRCR, 4, 0), 0u);
    EXPECT_EQ(s.read(TXCRCR, 4, 0), 0u);
    EXPECT_EQ(s.read(I2SCFGR, 4, 0), 0u);
    EXPECT_EQ(s.read(I2SPR, 4, 0), 0x0002u);
}

// 28.9.1 BR: f_PCLK / 2^(BR+1). A byte at BR = 3 (48 MHz / 16 = 3 MHz) takes 8 / 3 MHz = 2.667 us:
// BSY until then, RXNE after.
TEST_F(SpiTest, ByteTakesEightSckPeriods) {
    master(3);
    EXPECT_DOUBLE_EQ(s.sck_hz(), 3e6);
    const Time t0 = 1000, byte_ns = 2667;
    s.write(DR, 1, 0x3C, t0);
    EXPECT_TRUE(BSY.on(sr(t0 + byte_ns - 5)));
    EXPECT_FALSE(RXNE.on(sr(t0 + byte_ns - 5)));
    sched.run_due(t0 + byte_ns + 5);
    const uint32_t after = sr(t0 + byte_ns + 5);
    EXPECT_FALSE(BSY.on(after));
    EXPECT_TRUE(RXNE.on(after));
    ASSERT_EQ(dev.frames.size(), 1u);
    EXPECT_NEAR(static_cast<double>(dev.frames[0].t - t0), 8 * 16 * 1e9 / 48e6, 1.0);
    EXPECT_EQ(dev.frames[0].mosi, 0x3Cu);
    EXPECT_EQ(dev.frames[0].bits, 8u);
    EXPECT_EQ(s.read(DR, 1, after), 0xA5u);
    EXPECT_FALSE(RXNE.on(sr(t0 + byte_ns + 5)));
}

// Back-to-back frames leave no gap (the master's FIFO keeps the clock running); every BR code.
TEST_F(SpiTest, EveryPrescalerAndContinuousFrames) {
    for (uint32_t br = 0; br < 8; ++br) {
        s.reset(0);
        dev.frames.clear();
        master(br);
        for (int i = 0; i < 3; ++i) s.write(DR, 1, 0x10 + i, 0);
        sched.run_due(1'000'000'000);
        ASSERT_EQ(dev.frames.size(), 3u);
        const double byte_ns = 8.0 * (2u << br) * 1e9 / 48e6;
        EXPECT_NEAR(static_cast<double>(dev.frames[2].t), 3 * byte_ns, 2.0) << "BR " << br;
    }
}

// 28.5.9: TXE while the TXFIFO holds at most half (2 bytes); FTLVL 11 above a half.
TEST_F(SpiTest, TxFifoLevelsAndTxe) {
    master(7);
    for (int i = 0; i < 4; ++i) s.write(DR, 1, i, 0);  // one in the shift register, three queued
    uint32_t v = sr(0);
    EXPECT_EQ(FTLVL.get(v), 3u);
    EXPECT_FALSE(TXE.on(v));
    const Time byte_ns = cycles_to_ns(8 * 256, kPclk);
    sched.run_due(byte_ns);
    v = sr(byte_ns);
    EXPECT_EQ(FTLVL.get(v), 2u);
    EXPECT_TRUE(TXE.on(v));
    EXPECT_EQ(FRLVL.get(v), 1u);
    s.write(DR, 1, 9, byte_ns);
    s.write(DR, 1, 9, byte_ns);
    EXPECT_TRUE(sink.errors.empty());
    s.write(DR, 1, 9, byte_ns);  // a fifth byte with four queued
    EXPECT_EQ(sink.errors.size(), 1u);
}

// 28.5.9 data packing: a 16-bit write with DS <= 8 bits is two frames, low byte first; with
// FRXTH = 0 RXNE waits for both, and a 16-bit read returns them, first in the low byte.
TEST_F(SpiTest, PackingOnHalfWordAccess) {
    dev.loopback = true;
    master(0, 0, DS.put(0, 7));  // FRXTH = 0: 16-bit threshold
    s.write(DR, 2, 0xBBAA, 0);
    const Time byte_ns = cycles_to_ns(16, kPclk);
    sched.run_due(byte_ns);
    EXPECT_FALSE(RXNE.on(sr(byte_ns))) << "one byte is below the 16-bit threshold";
    sched.run_due(2 * byte_ns);
    EXPECT_TRUE(RXNE.on(sr(2 * byte_ns)));
    ASSERT_EQ(dev.frames.size(), 2u);
    EXPECT_EQ(dev.frames[0].mosi, 0xAAu);
    EXPECT_EQ(dev.frames[1].mosi, 0xBBu);
    EXPECT_EQ(s.read(DR, 2, 2 * byte_ns), 0xBBAAu);
    EXPECT_EQ(FRLVL.get(sr(2 * byte_ns)), 0u);
}

// 28.5.10: a frame that finds the RXFIFO full is lost and sets OVR; OVR clears on a DR read
// followed by an SR read.
TEST_F(SpiTest, OverrunAndItsClearingSequence) {
    dev.loopback = true;
    master(0);
    for (int i = 0; i < 4; ++i) s.write(DR, 1, 0x40 + i, 0);
    sched.run_due(1'000'000);
    s.write(DR, 1, 0x44, 1'000'000);
    sched.run_due(2'000'000);
    EXPECT_TRUE(OVR.on(sr(2'000'000)));
    EXPECT_TRUE(OVR.on(sr(2'000'000))) << "an SR read alone does not clear OVR";
    EXPECT_EQ(s.read(DR, 1, 2'000'000), 0x40u) << "the RXFIFO keeps the frames it had";
    EXPECT_TRUE(OVR.on(sr(2'000'000)));
    EXPECT_FALSE(OVR.on(sr(2'000'000)));
    EXPECT_EQ(s.read(DR, 1, 2'000'000), 0x41u);
}

// 28.5.10: SSM = 1 with SSI = 0 in master mode is a mode fault: MODF, SPE and MSTR cleared;
// MODF clears on an SR access followed by a CR1 write. The error interrupt follows ERRIE.
TEST_F(SpiTest, ModeFaultAndItsClearingSequence) {
    s.write(CR2, 4, DS.put(0, 7) | ERRIE.bit(), 0);
    s.write(CR1, 4, MSTR.bit() | SSM.bit() | SPE.bit(), 0);
    uint32_t cr1 = s.read(CR1, 4, 0);
    EXPECT_FALSE(SPE.on(cr1));
    EXPECT_FALSE(MSTR.on(cr1));
    EXPECT_TRUE(irq);
    s.write(CR1, 4, MSTR.bit() | SSM.bit() | SSI.bit(), 0);
    EXPECT_TRUE(MODF.on(sr(0))) << "a CR1 write alone does not clear MODF";
    s.write(CR1, 4, MSTR.bit() | SSM.bit() | SSI.bit(), 0);
    EXPECT_FALSE(MODF.on(sr(0)));
    EXPECT_FALSE(irq);
}

// Hardware NSS (SSM = 0, SSOE = 0): the NSS pin low makes the fault.
TEST_F(SpiTest, HardwareNssLowIsAModeFault) {
    bool nss_low = false;
    s.nss_input_low = [&] { return nss_low; };
    s.write(CR1, 4, MSTR.bit() | SPE.bit(), 0);
    EXPECT_FALSE(MODF.on(sr(0)));
    nss_low = true;
    s.write(CR1, 4, MSTR.bit() | SPE.bit() | BR.put(0, 1), 0);
    EXPECT_TRUE(MODF.on(sr(0)));
}

// DS = 1011 (12 bits): a half-word write is one frame of 12 bits taking 12 SCK periods, and
// takes two bytes of the FIFOs; LSBFIRST and CPOL/CPHA reach the device as the wire has them.
TEST_F(SpiTest, TwelveBitFramesLsbFirstMode3) {
    dev.answer = 0x801;  // wire order: 1000 0000 0001
    master(1, LSBFIRST.bit() | CPOL.bit() | CPHA.bit(), DS.put(0, 11));
    s.write(DR, 2, 0x0123, 0);
    EXPECT_EQ(FTLVL.get(sr(0)), 0u) << "the frame went to the shift register";
    sched.run_due(1'000'000);
    ASSERT_EQ(dev.frames.size(), 1u);
    EXPECT_EQ(dev.frames[0].bits, 12u);
    EXPECT_EQ(dev.frames[0].mode, 3u);
    EXPECT_EQ(dev.frames[0].mosi, 0xC48u) << "0x123 sent LSB first";
    EXPECT_EQ(dev.frames[0].t, cycles_to_ns(12 * 4, kPclk));
    EXPECT_EQ(FRLVL.get(sr(1'000'000)), 2u);
    EXPECT_EQ(s.read(DR, 2, 1'000'000), 0x801u);
}

// 28.9.2: DS codes 0000-0010 are forced to 0111 (8 bits).
TEST_F(SpiTest, ForbiddenDataSizesBecomeEightBits) {
    s.write(CR2, 4, DS.put(0, 1), 0);
    EXPECT_EQ(DS.get(s.read(CR2, 4, 0)), 7u);
}

// 28.5.12: the CRC over the frames with CRCPR; TXCRCR after "123456789" with CRCPR 0x07 is
// CRC-8/SMBUS's check value 0xF4, and with CRCL and 0x1021 CRC-16/XMODEM's 0x31C3. With
// CRCNEXT the CRC follows the data; received back unchanged it raises no CRCERR, and it lands
// in the RXFIFO.
TEST_F(SpiTest, HardwareCrcCheckValues) {
    const char *check = "123456789";
    dev.loopback = true;
    master(0, CRCEN.bit());
    for (int i = 0; i < 9; ++i) {
        s.write(DR, 1, static_cast<uint8_t>(check[i]), 0);
        sched.run_due(1'000'000 * (i + 1));
        s.read(DR, 1, 1'000'000 * (i + 1));
    }
    EXPECT_EQ(s.read(TXCRCR, 4, 10'000'000), 0xF4u);
    EXPECT_EQ(s.read(RXCRCR, 4, 10'000'000), 0xF4u);
    s.write(CR1, 4, s.read(CR1, 4, 10'000'000) | CRCNEXT.bit(), 10'000'000);
    sched.run_due(11'000'000);
    EXPECT_EQ(dev.frames.back().mosi, 0xF4u) << "the CRC follows the data";
    EXPECT_FALSE(CRCNEXT.on(s.read(CR1, 4, 11'000'000))) << "cleared by hardware";
    EXPECT_FALSE(CRCERR.on(sr(11'000'000)));
    EXPECT_EQ(s.read(DR, 1, 11'000'000), 0xF4u);

    s.reset(0);
    dev.frames.clear();
    s.write(CRCPR, 4, 0x1021, 0);
    master(0, CRCEN.bit() | CRCL.bit());
    for (int i = 0; i < 9; ++i) {
        s.write(DR, 1, static_cast<uint8_t>(check[i]), 0);
        sched.run_due(1'000'000 * (i + 1));
        s.read(DR, 1, 1'000'000 * (i + 1));
    }
    EXPECT_EQ(s.read(TXCRCR, 4, 10'000'000), 0x31C3u);
}

TEST_F(SpiTest, CorruptedCrcSetsCrcerrClearedByWritingZero) {
    master(0, CRCEN.bit());
    dev.answer = 0x00;
    s.write(DR, 1, 0x31, 0);
    sched.run_due(1'000'000);
    s.read(DR, 1, 1'000'000);
    dev.answer = 0x5A;  // not the CRC of what it sent (0x00's CRC is 0x00)
    s.write(CR1, 4, s.read(CR1, 4, 1'000'000) | CRCNEXT.bit(), 1'000'000);
    sched.run_due(2'000'000);
    EXPECT_TRUE(CRCERR.on(sr(2'000'000)));
    s.write(SR, 4, 0, 2'000'000);
    EXPECT_FALSE(CRCERR.on(sr(2'000'000)));
}

// 28.5.10: DMA requests while TXE (TXDMAEN) and RXNE (RXDMAEN); RXNEIE raises the line.
TEST_F(SpiTest, DmaRequestsAndRxneInterrupt) {
    master(0, 0, DS.put(0, 7) | FRXTH.bit() | TXDMAEN.bit() | RXDMAEN.bit() | RXNEIE.bit());
    EXPECT_TRUE(s.dma_tx_request());
    EXPECT_FALSE(s.dma_rx_request());
    for (int i = 0; i < 4; ++i) s.write(DR, 1, i, 0);
    EXPECT_FALSE(s.dma_tx_request()) << "three bytes queued: above half";
    sched.run_due(cycles_to_ns(16, kPclk));
    EXPECT_TRUE(s.dma_rx_request());
    EXPECT_TRUE(irq);
}

// Receive-only (RXONLY): the master clocks frames on its own while SPE = 1.
TEST_F(SpiTest, ReceiveOnlyClocksContinuously) {
    master(2, RXONLY.bit());
    sched.run_due(cycles_to_ns(8 * 8 * 2, kPclk));
    EXPECT_EQ(dev.frames.size(), 2u);
    EXPECT_EQ(FRLVL.get(sr(cycles_to_ns(8 * 8 * 2, kPclk))), 2u);
}

// Slave mode and I2S are the bench's gaps, reported once each.
TEST_F(SpiTest, SlaveModeAndI2sAreReportedOnce) {
    s.write(CR1, 4, SPE.bit(), 0);
    s.write(CR1, 4, SPE.bit() | CPOL.bit(), 0);
    s.write(I2SCFGR, 4, I2SMOD.bit(), 0);
    s.write(I2SCFGR, 4, I2SMOD.bit(), 0);
    EXPECT_EQ(sink.gaps.size(), 2u);
    EXPECT_TRUE(sink.errors.empty());
}

// Datasheet 5.2: the L3GD20 on SPI from the same register file as on I2C.
namespace {
SensorTruth turning(Time) {
    SensorTruth s;
    s.rate_rad_s[0] = 1.0;
    s.rate_rad_s[1] = -0.5;
    s.rate_rad_s[2] = 0.25;
    return s;
}
L3gd20Params noiseless() {
    L3gd20Params p;
    for (auto &a : p.axis) a = AxisErrorModel{};
    return p;
}
std::vector<uint8_t> spi_transaction(L3gd20 &g, Time t, std::vector<uint8_t> bytes, unsigned mode = 3) {
    g.select(t);
    std::vector<uint8_t> out;
    for (uint8_t b : bytes) out.push_back(static_cast<uint8_t>(g.exchange(t, b, 8, mode)));
    g.deselect(t);
    return out;
}
}  // namespace

TEST(L3gd20Spi, WhoAmIAndBurstMatchI2c) {
    TestSink sink;
    L3gd20 g(sink, turning, noiseless());
    EXPECT_EQ(spi_transaction(g, 0, {0x8F, 0x00})[1], 0xD4) << "RW = 1, address 0x0F";
    spi_transaction(g, 0, {0x20, 0x0F});  // write CTRL_REG1: power on, X/Y/Z
    g.start(0, false);
    g.write(0, l3gd20::CTRL_REG1);
    g.start(0, true);
    EXPECT_EQ(g.read(0), 0x0F) << "written over SPI, read over I2C";
    g.stop(0);
    const Time t = 50'000'000;
    const auto spi = spi_transaction(g, t, {0xE8, 0, 0, 0, 0, 0, 0});  // RW, MS, OUT_X_L
    g.start(t, false);
    g.write(t, 0x80 | l3gd20::OUT_X_L);
    g.start(t, true);
    for (int i = 0; i < 6; ++i) EXPECT_EQ(spi[1 + i], g.read(t)) << "byte " << i;
    g.stop(t);
    const int16_t x = static_cast<int16_t>(spi[1] | (spi[2] << 8));
    EXPECT_NEAR(x * 8.75e-3, 57.2958, 0.01);
    EXPECT_EQ(spi[0], 0xFF) << "SDO is not driven during the command byte";
}

// MS = 0 reads one register again and again; a write with MS = 1 walks the addresses.
TEST(L3gd20Spi, MsBitSelectsAutoIncrement) {
    TestSink sink;
    L3gd20 g(sink, turning, noiseless());
    const auto same = spi_transaction(g, 0, {0x8F, 0, 0, 0});
    EXPECT_EQ(same[1], 0xD4);
    EXPECT_EQ(same[3], 0xD4);
    spi_transaction(g, 0, {0x40 | 0x20, 0x0F, 0x00, 0x00, 0x30});  // CTRL_REG1..CTRL_REG4
    EXPECT_EQ(spi_transaction(g, 0, {0x80 | 0x23, 0})[1], 0x30);
    EXPECT_TRUE(sink.errors.empty());
}

// Clocked in mode 1 the chip samples SDI on the wrong edge: the firmware's mistake, reported.
TEST(L3gd20Spi, WrongClockModeIsReportedAndGarbles) {
    TestSink sink;
    L3gd20 g(sink, turning, noiseless());
    EXPECT_NE(spi_transaction(g, 0, {0x8F, 0x00}, 1)[1], 0xD4);
    EXPECT_EQ(sink.errors.size(), 1u);
}

// On the chip: SPI2 on PB13/PB14/PB15 (AF0) with CS on PC0, as the STM32F072B-Discovery.
TEST(Stm32f072Spi, GyroOnSpi2WithGpioChipSelect) {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    bool nvic[33] = {};
    Stm32f072 chip{sink, sched, bus,
                   test_host([&](unsigned line, bool level) { nvic[line] = level; })};
    L3gd20 g(sink, turning, noiseless());
    chip.attach_spi({2, {1, 13, 0}, {1, 14, 0}, {1, 15, 0}, 2, 0}, g);
    const auto wr = [&](uint32_t a, uint32_t v, unsigned size = 4) { chip.write(a, size, v, 0); };
    const auto rd = [&](uint32_t a, unsigned size = 4) {
        uint32_t v = 0;
        chip.read(a, size, 0, v);
        return v;
    };
    const uint32_t spi2 = 0x40003800u, gpiob = 0x48000400u, gpioc = 0x48000800u;
    wr(0x40021014u, 0x14u | (1u << 18) | (1u << 19));  // AHBENR: IOPBEN, IOPCEN
    wr(0x4002101Cu, 1u << 14);                         // APB1ENR: SPI2EN
    wr(gpioc + 0x18, 1u);                              // PC0 high first: deselected
    wr(gpioc + 0x00, 1u);                              // PC0 output
    auto who_am_i = [&] {
        wr(gpioc + 0x18, 1u << 16);  // CS low
        wr(spi2 + DR, 0x8F, 1);
        wr(spi2 + DR, 0x00, 1);
        sched.run_due(1'000'000);
        rd(spi2 + DR, 1);
        const uint32_t v = rd(spi2 + DR, 1);
        wr(gpioc + 0x18, 1u);  // CS high
        return v;
    };
    wr(spi2 + CR2, DS.put(0, 7) | FRXTH.bit());
    wr(spi2 + CR1, MSTR.bit() | SSM.bit() | SSI.bit() | CPOL.bit() | CPHA.bit() | BR.put(0, 2) | SPE.bit());
    EXPECT_EQ(who_am_i(), 0u) << "SCK/MISO/MOSI not routed: nothing answers";
    wr(gpiob + 0x00, (2u << 26) | (2u << 28) | (2u << 30));  // PB13-15 alternate function (AF0)
    EXPECT_EQ(who_am_i(), 0xD4u);
    wr(spi2 + CR2, DS.put(0, 7) | FRXTH.bit() | RXNEIE.bit());
    wr(gpioc + 0x18, 1u << 16);
    wr(spi2 + DR, 0x8F, 1);
    sched.run_due(2'000'000);
    EXPECT_TRUE(nvic[kIrqSpi2]);
    EXPECT_TRUE(sink.errors.empty());
}
