// SPDX-License-Identifier: MIT
// CRC unit per RM0091 section 7, checked against numbers the model was not derived
// from: the CRC catalogue's check values of "123456789" (CRC-32/MPEG-2, CRC-32/ISO-HDLC,
// CRC-16/IBM-3740, CRC-8/SMBUS), the reversal examples of RM0091 7.3, and the expected
// values of ST's STM32F072B-Discovery CRC examples (STM32CubeF0, computed on silicon).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "chip_host.hpp"
#include "hil/stm32f072.hpp"
#include "hil/stm32f0_crc.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::crc;

namespace {
const char kCheck[] = "123456789";

struct CrcTest : ::testing::Test {
    TestSink sink;
    Stm32f0Crc c{sink};
    void bytes(const void *data, size_t n) {
        for (size_t i = 0; i < n; ++i) c.write(DR, 1, static_cast<const uint8_t *>(data)[i], 0);
    }
    uint32_t dr() { return c.read(DR, 4, 0); }
    // How HAL_CRC_Accumulate feeds a byte buffer (stm32f0xx_hal_crc.c, CRC_Handle_8): words
    // assembled first byte most significant, then a half-word and/or a byte for the rest.
    void hal_bytes(const std::vector<uint8_t> &b) {
        size_t i = 0;
        for (; i + 4 <= b.size(); i += 4)
            c.write(DR, 4, (uint32_t{b[i]} << 24) | (uint32_t{b[i + 1]} << 16) | (uint32_t{b[i + 2]} << 8) | b[i + 3], 0);
        if (b.size() - i >= 2) {
            c.write(DR, 2, (uint32_t{b[i]} << 8) | b[i + 1], 0);
            i += 2;
        }
        if (i < b.size()) c.write(DR, 1, b[i], 0);
    }
};
}  // namespace

// 7.4: reset values of every register.
TEST_F(CrcTest, ResetValues) {
    EXPECT_EQ(c.read(DR, 4, 0), 0xFFFFFFFFu);
    EXPECT_EQ(c.read(IDR, 4, 0), 0u);
    EXPECT_EQ(c.read(CR, 4, 0), 0u);
    EXPECT_EQ(c.read(INIT, 4, 0), 0xFFFFFFFFu);
    EXPECT_EQ(c.read(POL, 4, 0), 0x04C11DB7u);
    EXPECT_TRUE(sink.errors.empty());
}

// 7.3 with the reset configuration: CRC-32 polynomial, init 0xFFFFFFFF, no reversal, no
// final XOR is CRC-32/MPEG-2 (catalogue check 0x0376E6E7), fed a byte at a time.
TEST_F(CrcTest, ResetConfigurationIsCrc32Mpeg2) {
    bytes(kCheck, 9);
    EXPECT_EQ(dr(), 0x0376E6E7u);
}

// Byte input reversal and output reversal with a final XOR by software: CRC-32/ISO-HDLC
// (the zlib/Ethernet CRC, catalogue check 0xCBF43926).
TEST_F(CrcTest, ReversedIsCrc32IsoHdlc) {
    c.write(CR, 4, REV_IN.put(0, kRevByte) | REV_OUT.bit() | RESET.bit(), 0);
    bytes(kCheck, 9);
    EXPECT_EQ(dr() ^ 0xFFFFFFFFu, 0xCBF43926u);
}

// 7.3: "the data size can be dynamically adjusted": two little-endian words with REV_IN by
// word (the first byte in memory ends up first on the wire) and the ninth byte as a byte
// write, which is reversed as a byte, give the same CRC-32/ISO-HDLC.
TEST_F(CrcTest, WordWritesWithWordReversalThenAByte) {
    c.write(CR, 4, REV_IN.put(0, kRevWord) | REV_OUT.bit() | RESET.bit(), 0);
    uint32_t w[2];
    std::memcpy(w, kCheck, 8);  // the Cortex-M0 reads these bytes as little-endian words
    c.write(DR, 4, w[0], 0);
    c.write(DR, 4, w[1], 0);
    c.write(DR, 1, static_cast<uint8_t>(kCheck[8]), 0);
    EXPECT_EQ(dr() ^ 0xFFFFFFFFu, 0xCBF43926u);
}

// Half-word writes with REV_IN by half-word: the same again.
TEST_F(CrcTest, HalfWordWritesWithHalfWordReversal) {
    c.write(CR, 4, REV_IN.put(0, kRevHalfWord) | REV_OUT.bit() | RESET.bit(), 0);
    for (int i = 0; i < 8; i += 2)
        c.write(DR, 2, static_cast<uint8_t>(kCheck[i]) | (uint32_t{static_cast<uint8_t>(kCheck[i + 1])} << 8), 0);
    c.write(DR, 1, static_cast<uint8_t>(kCheck[8]), 0);
    EXPECT_EQ(dr() ^ 0xFFFFFFFFu, 0xCBF43926u);
}

// 7.3's own examples: 0x1A2B3C4D is processed as 0x58D43CB2 reversed by byte, 0xD458B23C
// by half-word and 0xB23CD458 by word; output 0x11223344 reads 0x22CC4488 with REV_OUT.
TEST_F(CrcTest, ReversalExamplesOfTheManual) {
    const struct { uint32_t rev_in, processed; } cases[] = {
        {kRevByte, 0x58D43CB2u}, {kRevHalfWord, 0xD458B23Cu}, {kRevWord, 0xB23CD458u}};
    for (const auto &k : cases) {
        c.write(CR, 4, RESET.bit(), 0);
        c.write(DR, 4, k.processed, 0);
        const uint32_t expected = dr();
        c.write(CR, 4, REV_IN.put(0, k.rev_in) | RESET.bit(), 0);
        c.write(DR, 4, 0x1A2B3C4Du, 0);
        EXPECT_EQ(dr(), expected) << "REV_IN " << k.rev_in;
    }
    c.write(CR, 4, REV_OUT.bit(), 0);
    c.write(INIT, 4, 0x11223344u, 0);
    EXPECT_EQ(dr(), 0x22CC4488u);
}

// 7.4.3 RESET loads DR from INIT and reads back 0; 7.3: writing INIT loads DR too.
TEST_F(CrcTest, ResetAndInitLoadDr) {
    bytes(kCheck, 3);
    c.write(CR, 4, RESET.bit(), 0);
    EXPECT_EQ(dr(), 0xFFFFFFFFu);
    EXPECT_EQ(c.read(CR, 4, 0) & RESET.bit(), 0u) << "RESET is cleared by hardware";
    c.write(INIT, 4, 0x12345678u, 0);
    EXPECT_EQ(dr(), 0x12345678u) << "a CRC_INIT write initialises DR";
    bytes(kCheck, 1);
    c.write(CR, 4, RESET.bit(), 0);
    EXPECT_EQ(dr(), 0x12345678u);
}

// 7.4.2: IDR is 8 bits of scratch that RESET leaves alone.
TEST_F(CrcTest, IndependentDataRegister) {
    c.write(IDR, 4, 0x1A5u, 0);
    EXPECT_EQ(c.read(IDR, 4, 0), 0xA5u);
    c.write(CR, 4, RESET.bit(), 0);
    EXPECT_EQ(c.read(IDR, 4, 0), 0xA5u);
}

// POLYSIZE 16 with POL 0x1021 and INIT 0xFFFF: CRC-16/IBM-3740 (CCITT-FALSE, check 0x29B1).
TEST_F(CrcTest, Polysize16IsCrc16Ibm3740) {
    c.write(POL, 4, 0x1021u, 0);
    c.write(INIT, 4, 0xFFFFu, 0);
    c.write(CR, 4, POLYSIZE.put(0, kPoly16) | RESET.bit(), 0);
    bytes(kCheck, 9);
    EXPECT_EQ(dr(), 0x29B1u);
}

// POLYSIZE 8 with POL 0x07 and INIT 0: CRC-8/SMBUS (check 0xF4).
TEST_F(CrcTest, Polysize8IsCrc8Smbus) {
    c.write(POL, 4, 0x07u, 0);
    c.write(INIT, 4, 0u, 0);
    c.write(CR, 4, POLYSIZE.put(0, kPoly8) | RESET.bit(), 0);
    bytes(kCheck, 9);
    EXPECT_EQ(dr(), 0xF4u);
}

// ST's CRC_Data_Reversing_16bit_CRC example for the STM32F072B-Discovery: POL 0x1021, 16 bits,
// INIT 0x5ABE, REV_IN by word, REV_OUT; its nine bytes give 0x5043 (0xC20A unreversed), and
// the pre-reversed bytes with no reversal give 0xC20A.
TEST_F(CrcTest, StF072Example16BitWithReversal) {
    c.write(POL, 4, 0x1021u, 0);
    c.write(INIT, 4, 0x5ABEu, 0);
    c.write(CR, 4, POLYSIZE.put(0, kPoly16) | REV_IN.put(0, kRevWord) | REV_OUT.bit() | RESET.bit(), 0);
    hal_bytes({0x4D, 0x3C, 0x2B, 0x1A, 0xBE, 0x71, 0xC9, 0x8A, 0x5E});
    EXPECT_EQ(dr(), 0x5043u);
    c.write(CR, 4, POLYSIZE.put(0, kPoly16) | RESET.bit(), 0);
    hal_bytes({0x58, 0xD4, 0x3C, 0xB2, 0x51, 0x93, 0x8E, 0x7D, 0x7A});
    EXPECT_EQ(dr(), 0xC20Au);
}

// ST's CRC_Bytes_Stream_7bit_CRC example: POL 0x65, 7 bits, default INIT (0x7F in 7 bits);
// three accumulated streams then a fresh one.
TEST_F(CrcTest, StF072Example7Bit) {
    c.write(POL, 4, 0x65u, 0);
    c.write(CR, 4, POLYSIZE.put(0, kPoly7) | RESET.bit(), 0);
    hal_bytes({0x12, 0x34, 0xBA, 0x71, 0xAD});
    EXPECT_EQ(dr() & 0x7Fu, 0x57u);
    hal_bytes({0x12, 0x34, 0xBA, 0x71, 0xAD, 0x11, 0x56, 0xDC, 0x88, 0x1B, 0xEE, 0x4D, 0x82, 0x93, 0xA6, 0x7F, 0xC3});
    EXPECT_EQ(dr() & 0x7Fu, 0x6Eu);
    hal_bytes({0x19});
    EXPECT_EQ(dr() & 0x7Fu, 0x4Bu);
    c.write(CR, 4, POLYSIZE.put(0, kPoly7) | RESET.bit(), 0);
    hal_bytes({0xAB, 0xCD});
    EXPECT_EQ(dr() & 0x7Fu, 0x26u);
}

// 7.3: even polynomials are not supported: reported as the guest's mistake.
TEST_F(CrcTest, EvenPolynomialIsReported) {
    c.write(POL, 4, 0x1020u, 0);
    EXPECT_EQ(sink.errors.size(), 1u);
}

// On the chip: at 0x40023000 behind CRCEN (RCC_AHBENR bit 6), narrow writes through the bus.
TEST(Stm32f072Crc, AnswersOnceCrcenIsSetAndTakesByteWrites) {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    Stm32f072 chip{sink, sched, bus,
                   test_host()};
    uint32_t v = 0;
    chip.read(kBase + DR, 4, 0, v);
    EXPECT_EQ(v, 0u) << "clock off: reads zero";
    EXPECT_EQ(sink.errors.size(), 1u);
    chip.write(0x40021014u, 4, (1u << 6) | 0x14u, 0);  // RCC_AHBENR: CRCEN (SRAMEN, FLITFEN kept)
    for (int i = 0; i < 9; ++i) chip.write(kBase + DR, 1, static_cast<uint8_t>(kCheck[i]), 0);
    chip.read(kBase + DR, 4, 0, v);
    EXPECT_EQ(v, 0x0376E6E7u);
    uint32_t low = 0;
    chip.read(kBase + DR, 2, 0, low);
    EXPECT_EQ(low, 0xE6E7u);
    EXPECT_EQ(sink.errors.size(), 1u);
}
