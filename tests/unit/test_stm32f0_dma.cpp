// SPDX-License-Identifier: MIT
// DMA1 per RM0091 section 10: transfers only on request, half and full transfer
// flags, circular reload, configuration locked while enabled, CGIF clears all.
#include <gtest/gtest.h>

#include <map>

#include "hil/stm32f0_dma.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::dma;

namespace {
struct DmaTest : ::testing::Test {
    TestSink sink;
    std::map<uint32_t, uint32_t> mem;   // word-addressed fake bus
    std::vector<uint32_t> periph_writes;
    bool request = false;
    bool irq = false;
    Stm32f0Dma dma{sink,
                   DmaBus{[this](uint32_t a, unsigned, Time, uint32_t &v) { v = mem[a]; return true; },
                          [this](uint32_t a, unsigned, uint32_t v, Time) {
                              if (a == 0x40013828u) periph_writes.push_back(v);
                              else mem[a] = v;
                              return true;
                          }},
                   [this](unsigned ch, bool level) { if (ch == 1) irq = level; }};
    uint32_t ccr2() const { return CCR1 + kChannelStride; }
    void program_tx(uint32_t n, uint32_t extra) {
        for (uint32_t i = 0; i < n; ++i) mem[0x20000000u + i] = 'a' + i;
        dma.request[1] = [this] { return request; };
        dma.write(ccr2() + CPAR, 4, 0x40013828u, 0);
        dma.write(ccr2() + CMAR, 4, 0x20000000u, 0);
        dma.write(ccr2() + CNDTR, 4, n, 0);
        dma.write(ccr2() + CCR, 4, DIR.bit() | MINC.bit() | extra | EN.bit(), 0);
    }
};
}  // namespace

TEST_F(DmaTest, TransfersOnlyWhileRequested) {
    program_tx(4, TCIE.bit());
    dma.service(0);
    EXPECT_TRUE(periph_writes.empty()) << "moved data without a request";
    request = true;
    dma.service(1);
    ASSERT_EQ(periph_writes.size(), 4u);
    EXPECT_EQ(periph_writes[3], static_cast<uint32_t>('d'));
    EXPECT_EQ(dma.read(ccr2() + CNDTR, 4, 1), 0u);
    EXPECT_TRUE(dma.read(ISR, 4, 1) & (1u << 5));  // TCIF2
    EXPECT_TRUE(irq);
    dma.write(IFCR, 4, 1u << 4, 2);  // CGIF2 clears the channel's flags
    EXPECT_EQ(dma.read(ISR, 4, 2) & (0xFu << 4), 0u);
    EXPECT_FALSE(irq);
}

TEST_F(DmaTest, HalfTransferFlag) {
    program_tx(4, HTIE.bit());
    int served = 0;
    dma.request[1] = [&] { return served++ < 2; };
    dma.service(0);
    EXPECT_TRUE(dma.read(ISR, 4, 0) & (1u << 6));   // HTIF2
    EXPECT_FALSE(dma.read(ISR, 4, 0) & (1u << 5));  // TCIF2
}

TEST_F(DmaTest, CircularModeReloads) {
    program_tx(3, CIRC.bit());
    int served = 0;
    dma.request[1] = [&] { return served++ < 5; };
    for (int i = 0; i < 3; ++i) dma.service(i);
    ASSERT_EQ(periph_writes.size(), 5u);
    EXPECT_EQ(periph_writes[3], static_cast<uint32_t>('a')) << "circular mode did not restart at CMAR";
    EXPECT_EQ(dma.read(ccr2() + CNDTR, 4, 3), 1u);
}

TEST_F(DmaTest, ConfigurationLockedWhileEnabled) {
    program_tx(4, 0);
    dma.write(ccr2() + CNDTR, 4, 99, 0);
    EXPECT_EQ(dma.read(ccr2() + CNDTR, 4, 0), 4u);
    EXPECT_EQ(sink.errors.size(), 1u);
}
