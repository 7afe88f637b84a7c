// SPDX-License-Identifier: MIT
// USART per RM0091 27.5: a byte at 115200 baud takes 10 bit times (start, 8
// data, stop); TXE/TC double buffering; RXNE and overrun on receive.
#include <gtest/gtest.h>

#include "hil/stm32f0_usart.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::usart;

namespace {
struct UsartTest : ::testing::Test {
    TestSink sink;
    Scheduler sched;
    bool irq = false;
    Stm32f0Usart u{"USART1", sink, sched, [this](bool l) { irq = l; }, [] { return uint64_t{48'000'000}; }};
    std::vector<std::pair<Time, uint8_t>> sent;
    void SetUp() override {
        u.on_transmit = [this](Time t, uint8_t b) { sent.push_back({t, b}); };
        u.write(BRR, 4, 417, 0);  // 48 MHz / 115200
        u.write(CR1, 4, UE.bit() | TE.bit() | RE.bit(), 0);
    }
};
}  // namespace

TEST_F(UsartTest, ByteTakesTenBitTimes) {
    const Time bit = static_cast<Time>(1e9 * 417 / 48e6);
    u.write(TDR, 4, 'A', 1000);
    EXPECT_FALSE(TC.on(u.read(ISR, 4, 1000 + 10 * bit - 100)));
    EXPECT_TRUE(TC.on(u.read(ISR, 4, 1000 + 10 * bit + 100)));
    ASSERT_EQ(sent.size(), 1u);
    EXPECT_NEAR(static_cast<double>(sent[0].first - 1000), 10.0 * 1e9 * 417 / 48e6, 2.0);
    EXPECT_EQ(sent[0].second, 'A');
}

TEST_F(UsartTest, TdrIsDoubleBuffered) {
    u.write(TDR, 4, '1', 0);
    EXPECT_TRUE(TXE.on(u.read(ISR, 4, 0))) << "TDR moves to the idle shift register at once";
    u.write(TDR, 4, '2', 0);
    EXPECT_FALSE(TXE.on(u.read(ISR, 4, 0)));
    sched.run_due(1'000'000);
    EXPECT_EQ(sent.size(), 2u);
}

TEST_F(UsartTest, ReceiveOverrunKeepsFirstByte) {
    u.receive(100, 0x11, 115200);
    u.receive(200, 0x22, 115200);
    const uint32_t isr = u.read(ISR, 4, 300);
    EXPECT_TRUE(RXNE.on(isr));
    EXPECT_TRUE(ORE.on(isr));
    EXPECT_EQ(u.read(RDR, 4, 300), 0x11u);
}

TEST_F(UsartTest, WrongBaudIsAFramingError) {
    u.receive(100, 0x55, 9600);
    EXPECT_TRUE(FE.on(u.read(ISR, 4, 200)));
}
