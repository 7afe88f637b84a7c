// SPDX-License-Identifier: MIT
// The chip's composition (RM0091 2.2.2 memory map, 6.4 clock enables): USART2 and I2C2
// answer at their addresses once their APB1 clocks are on, and not before; a pin reaches
// its EXTI line through SYSCFG's multiplexer and raises the NVIC line of table 37; the
// SYSCFG remap bits move DMA requests to the channels RM0091 9.1.1 names.
#include <gtest/gtest.h>

#include <vector>

#include "chip_host.hpp"
#include "hil/stm32f072.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
struct Chip {
    bool nvic[32] = {};
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    std::vector<uint8_t> flash_bytes = std::vector<uint8_t>(128 * 1024, 0xFF);
    Stm32f072 chip{sink, sched, bus,
                   test_host([this](unsigned line, bool level) { nvic[line] = level; })};
    uint32_t rd(uint32_t a, Time t) {
        uint32_t v = 0;
        chip.read(a, 4, t, v);
        return v;
    }
    void wr(uint32_t a, uint32_t v, Time t) { chip.write(a, 4, v, t); }
};
constexpr uint32_t kApb1Enr = 0x4002101Cu, kUsart2 = 0x40004400u, kI2c2 = 0x40005800u;
constexpr uint32_t kAhbEnr = 0x40021014u, kApb2Enr = 0x40021018u, kGpioC = 0x48000800u;
constexpr uint32_t kSyscfg = 0x40010000u, kExti = 0x40010400u;
constexpr uint32_t kImr = kExti + 0x00, kRtsr = kExti + 0x08, kFtsr = kExti + 0x0C, kSwier = kExti + 0x10, kPr = kExti + 0x14;
constexpr unsigned kExti0_1 = 5, kExti2_3 = 6, kExti4_15 = 7;
}  // namespace

TEST(Stm32f072, Usart2SendsOnceClocked) {
    Chip c;
    std::vector<uint8_t> sent;
    c.chip.usart2.on_transmit = [&](Time, uint8_t b) { sent.push_back(b); };
    c.wr(kUsart2 + 0x0C, 69, 0);  // BRR, clock off: ignored
    EXPECT_FALSE(c.sink.errors.empty()) << "a write with the RCC clock off must be reported";
    c.wr(kApb1Enr, 1u << 17, 0);  // USART2EN
    c.wr(kUsart2 + 0x0C, 69, 0);  // 115200 baud at 8 MHz
    c.wr(kUsart2 + 0x00, (1u << 3) | 1u, 0);  // TE | UE
    c.wr(kUsart2 + 0x28, 'h', 0);
    c.sched.run_due(200'000);  // one frame is 87 us
    c.rd(kUsart2 + 0x1C, 200'000);
    ASSERT_EQ(sent.size(), 1u);
    EXPECT_EQ(sent[0], 'h');
}

TEST(Stm32f072, I2c2NacksOnItsEmptyBus) {
    Chip c;
    c.wr(kApb1Enr, 1u << 22, 0);  // I2C2EN
    c.wr(kI2c2 + 0x10, 0x00310309u, 0);  // TIMINGR
    c.wr(kI2c2 + 0x00, 1u, 0);           // PE
    c.wr(kI2c2 + 0x04, (0x50u << 1) | (1u << 16) | (1u << 25) | (1u << 13), 0);  // SADD, NBYTES 1, AUTOEND, START
    Time t = 0;
    for (; t < 1'000'000 && !(c.rd(kI2c2 + 0x18, t) & (1u << 4)); t += 1000) c.sched.run_due(t);
    EXPECT_LT(t, 1'000'000) << "no NACKF from I2C2";
}

TEST(Stm32f072, ExtiResetValuesAreTheF07xOnes) {
    Chip c;
    EXPECT_EQ(c.rd(kImr, 0), 0x7F840000u);  // RM0091 11.3.1, STM32F07x
    EXPECT_EQ(c.rd(kRtsr, 0), 0u);
    c.wr(kRtsr, 0xFFFFFFFFu, 0);  // lines 18 and 23-30 have no trigger: reserved
    EXPECT_EQ(c.rd(kRtsr, 0), 0x807BFFFFu);
    EXPECT_FALSE(c.sink.errors.empty()) << "writing reserved trigger bits must be reported";
}

TEST(Stm32f072, PinEdgeThroughSyscfgRaisesItsNvicLine) {
    Chip c;
    c.wr(kAhbEnr, 1u << 19, 0);   // IOPCEN
    c.wr(kApb2Enr, 1u << 0, 0);   // SYSCFGCOMPEN
    c.wr(kSyscfg + 0x08, 2u << 4, 0);  // EXTICR1: EXTI1 = PC1
    c.wr(kImr, 1u << 1, 0);
    c.wr(kRtsr, 1u << 1, 0);
    auto &pc = *c.chip.gpio[2];
    pc.drive(1, 1, 100);
    EXPECT_EQ(c.rd(kPr, 100), 1u << 1);
    EXPECT_TRUE(c.nvic[kExti0_1]);
    c.wr(kPr, 1u << 1, 200);  // rc_w1
    EXPECT_EQ(c.rd(kPr, 200), 0u);
    EXPECT_FALSE(c.nvic[kExti0_1]);
    pc.drive(1, 0, 300);  // falling edge: not selected
    EXPECT_EQ(c.rd(kPr, 300), 0u);
    c.wr(kFtsr, 1u << 1, 300);
    pc.drive(1, 1, 400);
    pc.drive(1, 0, 500);
    EXPECT_EQ(c.rd(kPr, 500), 1u << 1) << "both edges selected: the falling one must trigger too";
}

TEST(Stm32f072, ExtiFollowsOnlyThePortSyscfgSelects) {
    Chip c;
    c.wr(kAhbEnr, (1u << 17) | (1u << 19), 0);  // IOPAEN, IOPCEN
    c.wr(kApb2Enr, 1u << 0, 0);
    c.wr(kImr, 1u << 2, 0);
    c.wr(kRtsr, 1u << 2, 0);
    c.chip.gpio[2]->drive(2, 1, 10);  // PC2, while EXTI2 still selects PA2
    EXPECT_EQ(c.rd(kPr, 10), 0u) << "PC2 is not routed to EXTI2 until EXTICR1 says so";
    c.chip.gpio[2]->drive(2, 0, 20);
    c.wr(kSyscfg + 0x08, 2u << 8, 30);  // EXTI2 = PC2
    c.chip.gpio[2]->drive(2, 1, 40);
    EXPECT_EQ(c.rd(kPr, 40), 1u << 2);
    EXPECT_TRUE(c.nvic[kExti2_3]);
}

TEST(Stm32f072, MaskedLineNeitherPendsNorInterrupts) {
    Chip c;
    c.wr(kAhbEnr, 1u << 19, 0);
    c.wr(kApb2Enr, 1u << 0, 0);
    c.wr(kSyscfg + 0x14, 2u << 4, 0);  // EXTICR4: EXTI13 = PC13
    c.wr(kRtsr, 1u << 13, 0);
    c.chip.gpio[2]->drive(13, 1, 10);
    EXPECT_EQ(c.rd(kPr, 10), 0u);
    EXPECT_FALSE(c.nvic[kExti4_15]);
}

TEST(Stm32f072, SoftwareTriggerSetsPendingUntilCleared) {
    Chip c;
    c.wr(kImr, 1u << 9, 0);
    c.wr(kSwier, 1u << 9, 0);
    EXPECT_EQ(c.rd(kPr, 0), 1u << 9);
    EXPECT_TRUE(c.nvic[kExti4_15]);
    EXPECT_EQ(c.rd(kSwier, 0), 1u << 9);
    c.wr(kPr, 1u << 9, 0);
    EXPECT_EQ(c.rd(kSwier, 0), 0u) << "SWIER clears with its pending bit (RM0091 11.3.5)";
    EXPECT_FALSE(c.nvic[kExti4_15]);
}

TEST(Stm32f072, OutputPinInAnalogModeReadsZeroAndDoesNotTrigger) {
    Chip c;
    c.wr(kAhbEnr, 1u << 19, 0);
    c.wr(kApb2Enr, 1u << 0, 0);
    c.wr(kSyscfg + 0x08, 2u << 0, 0);  // EXTI0 = PC0
    c.wr(kImr, 1u, 0);
    c.wr(kRtsr, 1u, 0);
    c.wr(kGpioC + 0x00, 3u, 0);  // PC0 analog: Schmitt trigger off (RM0091 8.3.12)
    c.chip.gpio[2]->drive(0, 1, 10);
    EXPECT_EQ(c.rd(kGpioC + 0x10, 10) & 1u, 0u);
    EXPECT_EQ(c.rd(kPr, 10), 0u);
    c.wr(kGpioC + 0x00, 0u, 20);  // back to input: the buffer sees the high pin, a rising edge
    EXPECT_EQ(c.rd(kPr, 20), 1u);
}

TEST(Stm32f072, SyscfgNeedsItsClockAndKeepsLocksSetOnly) {
    Chip c;
    c.wr(kSyscfg + 0x08, 0x1u, 0);
    EXPECT_EQ(c.rd(kSyscfg + 0x08, 0), 0u) << "SYSCFG with SYSCFGCOMPEN off must ignore writes";
    c.wr(kApb2Enr, 1u << 0, 0);
    c.wr(kSyscfg + 0x08, 0x6u, 0);  // port 6 does not exist: reserved
    EXPECT_EQ(c.rd(kSyscfg + 0x08, 0), 0u);
    c.wr(kSyscfg + 0x18, 0x7u, 0);  // CFGR2 locks
    c.wr(kSyscfg + 0x18, 0x0u, 0);
    EXPECT_EQ(c.rd(kSyscfg + 0x18, 0), 0x7u) << "CFGR2 lock bits clear only on a system reset";
    c.chip.system_reset(1000, Stm32f0Rcc::ResetCause::Software);
    c.wr(kApb2Enr, 1u << 0, 1000);
    EXPECT_EQ(c.rd(kSyscfg + 0x18, 1000), 0u);
}

TEST(Stm32f072, SyscfgRemapMovesUsart1TxDmaRequestToChannel4) {
    Chip c;
    c.wr(kApb2Enr, (1u << 0) | (1u << 14), 0);  // SYSCFG, USART1
    constexpr uint32_t kUsart1 = 0x40013800u;
    c.wr(kUsart1 + 0x0C, 69, 0);
    c.wr(kUsart1 + 0x08, 1u << 7, 0);  // CR3.DMAT
    c.wr(kUsart1 + 0x00, (1u << 3) | 1u, 0);  // TE | UE: TXE is set, so TX requests DMA
    EXPECT_TRUE(c.chip.dma.request[1]()) << "USART1_TX is on channel 2 without remap";
    EXPECT_FALSE(c.chip.dma.request[3]());
    c.wr(kSyscfg + 0x00, 1u << 9, 0);  // USART1_TX_DMA_RMP
    EXPECT_FALSE(c.chip.dma.request[1]());
    EXPECT_TRUE(c.chip.dma.request[3]()) << "USART1_TX_DMA_RMP moves it to channel 4 (RM0091 9.1.1)";
}

TEST(Stm32f072, Tim1AnswersOnApb2AndRaisesItsCcLine) {
    Chip c;
    constexpr uint32_t kTim1 = 0x40012C00u;
    c.wr(kTim1 + 0x2C, 999, 0);  // ARR, clock off: ignored
    EXPECT_EQ(c.rd(kTim1 + 0x2C, 0), 0u);
    c.wr(kApb2Enr, 1u << 11, 0);  // TIM1EN
    c.wr(kTim1 + 0x2C, 999, 0);
    c.wr(kTim1 + 0x34, 100, 0);                  // CCR1
    c.wr(kTim1 + 0x0C, (1u << 1) | (1u << 0), 0);  // CC1IE, UIE
    c.wr(kTim1 + 0x00, 1u, 0);                   // CEN: 8 MHz, 1 kHz period
    c.sched.run_due(20'000);                     // past the CC1 match at 100 ticks (12.5 us)
    EXPECT_TRUE(c.nvic[kIrqTim1Cc]) << "CC1IF must drive TIM1_CC (IRQ 14)";
    EXPECT_FALSE(c.nvic[kIrqTim1BrkUp]) << "no update yet";
    c.sched.run_due(130'000);  // past the update at 1000 ticks
    EXPECT_TRUE(c.nvic[kIrqTim1BrkUp]) << "UIF must drive TIM1_BRK_UP_TRG_COM (IRQ 13)";
}

TEST(Stm32f072, Tim2Counts32BitsAndRequestsDmaOnChannel2) {
    Chip c;
    constexpr uint32_t kTim2 = 0x40000000u;
    c.wr(kApb1Enr, 1u << 0, 0);  // TIM2EN
    c.wr(kTim2 + 0x2C, 0xFFFFFFFFu, 0);
    EXPECT_EQ(c.rd(kTim2 + 0x2C, 0), 0xFFFFFFFFu) << "TIM2's ARR is 32 bits (RM0091 18.1)";
    c.wr(kTim2 + 0x2C, 99, 0);
    c.wr(kTim2 + 0x0C, 1u << 8, 0);  // UDE
    c.wr(kTim2 + 0x00, 1u, 0);
    c.sched.run_due(13'000);  // one update at 100 ticks of 125 ns
    EXPECT_TRUE(c.chip.dma.request[1]()) << "TIM2_UP is on DMA channel 2 (RM0091 table 30)";
    EXPECT_FALSE(c.chip.dma.request[1]()) << "the request is served once";
}

TEST(Stm32f072, Tim3Ch1DmaMovesToChannel6WithItsRemapBit) {
    Chip c;
    constexpr uint32_t kTim3 = 0x40000400u;
    c.wr(kApb1Enr, 1u << 1, 0);
    c.wr(kApb2Enr, 1u << 0, 0);
    c.wr(kSyscfg + 0x00, 1u << 30, 0);  // TIM3_DMA_RMP
    c.wr(kTim3 + 0x2C, 999, 0);
    c.wr(kTim3 + 0x34, 10, 0);
    c.wr(kTim3 + 0x0C, 1u << 9, 0);  // CC1DE
    c.wr(kTim3 + 0x00, 1u, 0);
    c.sched.run_due(5'000);
    EXPECT_FALSE(c.chip.dma.request[3]()) << "remapped: not on channel 4";
    EXPECT_TRUE(c.chip.dma.request[5]()) << "TIM3_CH1 on channel 6 with TIM3_DMA_RMP";
}

// RM0091 6.2 (watchdog clock): "If the independent watchdog (IWDG) is started by either
// hardware option or software access, the LSI oscillator is forced ON and cannot be
// disabled"; LSIRDY then follows after the LSI start-up time (datasheet DS9826, tsu(LSI)
// 85 us), with its ready interrupt when LSIRDYIE is set (6.4.3). Checked through the bus:
// the start key written to IWDG_KR must reach the RCC.
TEST(Stm32f072, StartingTheIwdgForcesTheLsiOn) {
    Chip c;
    constexpr uint32_t kRccCir = 0x40021008u, kRccCsr = 0x40021024u, kIwdgKr = 0x40003000u;
    constexpr uint32_t kLsion = 1u << 0, kLsirdy = 1u << 1, kLsirdyie = 1u << 8, kLsirdyf = 1u << 0;
    constexpr Time kStart = 10'000, kLsiStartup = 85'000;
    c.wr(kRccCir, kLsirdyie, 0);
    EXPECT_EQ(c.rd(kRccCsr, kStart) & (kLsion | kLsirdy), 0u) << "the LSI runs out of reset";
    c.wr(kIwdgKr, 0xCCCCu, kStart);
    EXPECT_EQ(c.rd(kRccCsr, kStart) & (kLsion | kLsirdy), kLsion) << "the started IWDG did not force the LSI on";
    EXPECT_FALSE(c.rd(kRccCsr, kStart + kLsiStartup - 1) & kLsirdy) << "LSIRDY before tsu(LSI) = 85 us";
    c.sched.run_due(kStart + kLsiStartup);
    EXPECT_TRUE(c.rd(kRccCsr, kStart + kLsiStartup) & kLsirdy)
        << "LSIRDY still 0 " << kLsiStartup << " ns after the IWDG started (RCC_CSR = 0x" << std::hex
        << c.rd(kRccCsr, kStart + kLsiStartup) << ")";
    EXPECT_TRUE(c.rd(kRccCir, kStart + kLsiStartup) & kLsirdyf);
    EXPECT_TRUE(c.nvic[kIrqRccCrs]) << "no RCC interrupt for LSIRDYF with LSIRDYIE set";
    c.wr(kRccCsr, 0, 200'000);  // LSION cleared: the LSI is forced, it stays on
    EXPECT_EQ(c.rd(kRccCsr, 200'000) & (kLsion | kLsirdy), kLsion | kLsirdy) << "LSION cleared under a running IWDG";
    EXPECT_TRUE(c.sink.errors.empty());
    c.chip.system_reset(300'000, Stm32f0Rcc::ResetCause::Iwdg);  // the reset stops the IWDG and its forcing
    EXPECT_EQ(c.rd(kRccCsr, 300'000) & (kLsion | kLsirdy), 0u) << "the LSI still forced after the reset";
}
