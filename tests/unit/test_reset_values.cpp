// SPDX-License-Identifier: MIT
// Every modelled register's value after reset, as a debugger reads it (peek), against the
// reset values of RM0091's register descriptions written out here by hand: addresses and
// values are this table's own reading of the manual, not taken from the models' headers.
// Bits the manual gives as unknown (factory calibration, option bytes, pin levels) are
// left out by the row's mask. Then the register-map DSL's own reset values (Reg::reset())
// against the same table.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "chip_host.hpp"
#include "hil/stm32f0_adc.hpp"
#include "hil/stm32f0_comp.hpp"
#include "hil/stm32f0_crc.hpp"
#include "hil/stm32f0_dac.hpp"
#include "hil/stm32f0_dma.hpp"
#include "hil/stm32f0_exti.hpp"
#include "hil/stm32f0_flash.hpp"
#include "hil/stm32f0_gpio.hpp"
#include "hil/stm32f0_i2c.hpp"
#include "hil/stm32f0_iwdg.hpp"
#include "hil/stm32f0_rtc.hpp"
#include "hil/stm32f0_spi.hpp"
#include "hil/stm32f0_syscfg.hpp"
#include "hil/stm32f0_wwdg.hpp"
#include "hil/stm32f072.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
struct Row {
    std::string name;  // as RM0091 names the register
    uint32_t addr;
    uint32_t reset;
    uint32_t mask = 0xFFFFFFFFu;  // the bits whose reset value the manual gives
};

// RCC (RM0091 6.4) and FLASH (3.5): read before any clock is enabled.
const std::vector<Row> kUngated = {
    {"RCC_CR", 0x40021000, 0x00000083, 0xFFFF00FF},  // HSITRIM 16, HSIRDY, HSION; HSICAL factory
    {"RCC_CFGR", 0x40021004, 0},
    {"RCC_CIR", 0x40021008, 0},
    {"RCC_APB2RSTR", 0x4002100C, 0},
    {"RCC_APB1RSTR", 0x40021010, 0},
    {"RCC_AHBENR", 0x40021014, 0x00000014},  // SRAMEN, FLITFEN
    {"RCC_APB2ENR", 0x40021018, 0},
    {"RCC_APB1ENR", 0x4002101C, 0},
    {"RCC_AHBRSTR", 0x40021028, 0},
    {"RCC_CFGR2", 0x4002102C, 0},
    {"RCC_CFGR3", 0x40021030, 0},
    {"RCC_CR2", 0x40021034, 0x00000080, 0x00FF00FF},  // HSI14TRIM 16; HSI14CAL, HSI48CAL factory
    {"FLASH_ACR", 0x40022000, 0x00000030},            // PRFTBS, PRFTBE
    {"FLASH_KEYR", 0x40022004, 0},
    {"FLASH_OPTKEYR", 0x40022008, 0},
    {"FLASH_SR", 0x4002200C, 0},
    {"FLASH_CR", 0x40022010, 0x00000080},  // LOCK
    {"FLASH_AR", 0x40022014, 0},
    {"IWDG_PR", 0x40003004, 0},  // IWDG (25.4): no bus clock gate
    {"IWDG_RLR", 0x40003008, 0x00000FFF},
    {"IWDG_SR", 0x4000300C, 0},
    {"IWDG_WINR", 0x40003010, 0x00000FFF},
    {"EXTI_EMR", 0x40010404, 0},  // EXTI (11.3); IMR's reset differs by device line-up, PR is undefined
    {"EXTI_RTSR", 0x40010408, 0},
    {"EXTI_FTSR", 0x4001040C, 0},
    {"EXTI_SWIER", 0x40010410, 0},
    {"RTC_TR", 0x40002800, 0},  // RTC (26.7), after a backup-domain reset
    {"RTC_DR", 0x40002804, 0x00002101},
    {"RTC_CR", 0x40002808, 0},
    {"RTC_PRER", 0x40002810, 0x007F00FF},
    {"RTC_ALRMAR", 0x4000281C, 0},
};

// A register of a block type: its name, offset and reset value.
struct RegAt {
    const char *reg;
    uint32_t off, reset;
};

std::vector<Row> gated_rows() {
    std::vector<Row> rows = {
        {"SYSCFG_CFGR1", 0x40010000, 0, 0xFFFFFFFC},  // MEM_MODE: the boot mode
        {"SYSCFG_EXTICR1", 0x40010008, 0},
        {"SYSCFG_EXTICR2", 0x4001000C, 0},
        {"SYSCFG_EXTICR3", 0x40010010, 0},
        {"SYSCFG_EXTICR4", 0x40010014, 0},
        {"SYSCFG_CFGR2", 0x40010018, 0},
        {"COMP_CSR", 0x4001001C, 0},  // COMP (15.5.1), in the SYSCFG page
        {"DMA_ISR", 0x40020000, 0},
        {"CRC_DR", 0x40023000, 0xFFFFFFFF},
        {"CRC_IDR", 0x40023004, 0},
        {"CRC_CR", 0x40023008, 0},
        {"CRC_INIT", 0x40023010, 0xFFFFFFFF},
        {"CRC_POL", 0x40023014, 0x04C11DB7},
        {"WWDG_CR", 0x40002C00, 0x0000007F},
        {"WWDG_CFR", 0x40002C04, 0x0000007F},
        {"WWDG_SR", 0x40002C08, 0},
        {"PWR_CR", 0x40007000, 0},
        {"DAC_CR", 0x40007400, 0},
        {"DAC_DHR12R1", 0x40007408, 0},
        {"DAC_DOR1", 0x4000742C, 0},
        {"DAC_SR", 0x40007434, 0},
        {"ADC_ISR", 0x40012400, 0},
        {"ADC_IER", 0x40012404, 0},
        {"ADC_CR", 0x40012408, 0},
        {"ADC_CFGR1", 0x4001240C, 0},
        {"ADC_CFGR2", 0x40012410, 0},
        {"ADC_SMPR", 0x40012414, 0},
        {"ADC_TR", 0x40012420, 0x0FFF0000},
        {"ADC_CHSELR", 0x40012428, 0},
        {"ADC_DR", 0x40012440, 0},
        {"ADC_CCR", 0x40012708, 0},
    };
    // DMA channels (10.6): CCRx, CNDTRx, CPARx, CMARx all 0.
    for (unsigned ch = 1; ch <= 7; ++ch) {
        const uint32_t base = 0x40020008u + 20u * (ch - 1);
        const char *regs[4] = {"CCR", "CNDTR", "CPAR", "CMAR"};
        for (unsigned i = 0; i < 4; ++i) {
            rows.push_back({std::string("DMA_") + regs[i] + std::to_string(ch), base + 4 * i, 0});
        }
    }
    // GPIO (8.4): port A's SWD pins (PA13 AF pull-up, PA14 AF pull-down, fast PA13) differ.
    const uint32_t ports[6] = {0x48000000, 0x48000400, 0x48000800, 0x48000C00, 0x48001000, 0x48001400};
    for (unsigned p = 0; p < 6; ++p) {
        const bool a = p == 0;
        const std::string port = std::string("GPIO") + static_cast<char>('A' + p);
        const struct {
            const char *reg;
            uint32_t off, reset;
        } g[] = {{"MODER", 0x00, a ? 0x28000000u : 0u}, {"OTYPER", 0x04, 0},  {"OSPEEDR", 0x08, a ? 0x0C000000u : 0u},
                 {"PUPDR", 0x0C, a ? 0x24000000u : 0u}, {"ODR", 0x14, 0},      {"LCKR", 0x1C, 0},
                 {"AFRL", 0x20, 0},                     {"AFRH", 0x24, 0}};
        for (const auto &r : g) {
            rows.push_back({port + "_" + r.reg, ports[p] + r.off, r.reset});
        }
    }
    // Timers (17.4, 18.4, 19.4, 20.4, 21.4): ARR all ones, 32 bits on TIM2, the rest 0; TIM6/7
    // have no capture/compare channel, TIM14 no CR2.
    const struct {
        const char *name;
        uint32_t base;
        bool ccr1, cr2;
        uint32_t arr;
    } tims[] = {{"TIM1", 0x40012C00, true, true, 0xFFFF},  {"TIM2", 0x40000000, true, true, 0xFFFFFFFF},
                {"TIM3", 0x40000400, true, true, 0xFFFF},  {"TIM6", 0x40001000, false, true, 0xFFFF},
                {"TIM7", 0x40001400, false, true, 0xFFFF}, {"TIM14", 0x40002000, true, false, 0xFFFF},
                {"TIM15", 0x40014000, true, true, 0xFFFF}, {"TIM16", 0x40014400, true, true, 0xFFFF},
                {"TIM17", 0x40014800, true, true, 0xFFFF}};
    for (const auto &t : tims) {
        const struct {
            const char *reg;
            uint32_t off, reset;
        } r[] = {{"CR1", 0x00, 0}, {"CR2", 0x04, 0}, {"DIER", 0x0C, 0}, {"SR", 0x10, 0},
                 {"CNT", 0x24, 0}, {"PSC", 0x28, 0}, {"ARR", 0x2C, t.arr}, {"CCR1", 0x34, 0}};
        for (const auto &x : r) {
            if ((!t.ccr1 && x.off == 0x34) || (!t.cr2 && x.off == 0x04)) continue;
            rows.push_back({std::string(t.name) + "_" + x.reg, t.base + x.off, x.reset});
        }
    }
    // USART (27.8): ISR has TXE and TC set; I2C (26.7): ISR has TXE set; SPI (28.9): CR2 DS
    // 8-bit, SR TXE, CRCPR 7, I2SPR I2SDIV 2.
    const std::vector<RegAt> usart = {{"CR1", 0x00, 0},  {"CR2", 0x04, 0},     {"CR3", 0x08, 0},
                                      {"BRR", 0x0C, 0},  {"GTPR", 0x10, 0},    {"RTOR", 0x14, 0},
                                      {"ISR", 0x1C, 0xC0}, {"RDR", 0x24, 0},   {"TDR", 0x28, 0}};
    const std::vector<RegAt> i2c = {{"CR1", 0x00, 0},      {"CR2", 0x04, 0},      {"OAR1", 0x08, 0},
                                    {"OAR2", 0x0C, 0},     {"TIMINGR", 0x10, 0},  {"TIMEOUTR", 0x14, 0},
                                    {"ISR", 0x18, 0x01},   {"PECR", 0x20, 0},     {"RXDR", 0x24, 0},
                                    {"TXDR", 0x28, 0}};
    const std::vector<RegAt> spi = {{"CR1", 0x00, 0},    {"CR2", 0x04, 0x0700}, {"SR", 0x08, 0x0002},
                                    {"CRCPR", 0x10, 0x0007}, {"RXCRCR", 0x14, 0}, {"TXCRCR", 0x18, 0},
                                    {"I2SCFGR", 0x1C, 0}, {"I2SPR", 0x20, 0x0002}};
    const struct {
        const char *name;
        uint32_t base;
        const std::vector<RegAt> &regs;
    } blocks[] = {{"USART1", 0x40013800, usart}, {"USART2", 0x40004400, usart}, {"I2C1", 0x40005400, i2c},
                  {"I2C2", 0x40005800, i2c},     {"SPI1", 0x40013000, spi},     {"SPI2", 0x40003800, spi}};
    for (const auto &blk : blocks)
        for (const RegAt &x : blk.regs) rows.push_back({std::string(blk.name) + "_" + x.reg, blk.base + x.off, x.reset});
    return rows;
}

struct Chip {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    Stm32f072 chip{sink, sched, bus, test_host()};
    size_t checked = 0;
    void check(const std::vector<Row> &rows) {
        for (const Row &r : rows) {
            ++checked;
            uint32_t v = 0xDEADBEEF;
            ASSERT_TRUE(chip.peek(r.addr, 4, 0, v)) << r.name;
            char b[160];
            std::snprintf(b, sizeof b, "%s at 0x%08X reads 0x%08X after reset, RM0091 gives 0x%08X (mask 0x%08X)", r.name.c_str(), r.addr,
                          v, r.reset, r.mask);
            EXPECT_EQ(v & r.mask, r.reset & r.mask) << b;
        }
        EXPECT_TRUE(sink.errors.empty()) << "a reset-value read was a guest error: " << sink.errors.front();
    }
};
}  // namespace

TEST(ResetValues, EveryModelledRegisterMatchesRm0091) {
    Chip c;
    c.check(kUngated);
    // Every modelled block's bus clock on (6.4.6-6.4.8), so the gated blocks answer.
    c.chip.write(0x40021014, 4, 0x007E0055u, 0);  // AHBENR: GPIOA-F, CRC, FLITF, SRAM, DMA
    c.chip.write(0x40021018, 4, 0x00075A01u, 0);  // APB2ENR: SYSCFG, ADC, TIM1, SPI1, USART1, TIM15-17
    c.chip.write(0x4002101C, 4, 0x30624933u, 0);  // APB1ENR: TIM2/3/6/7/14, WWDG, SPI2, USART2, I2C1/2, PWR, DAC
    c.check(gated_rows());
    EXPECT_GT(c.checked, 250u) << "the table lost rows";
}

// The register-map DSL's reset values, from the fields' own, against the same table.
TEST(ResetValues, RegisterMapsCarryRm0091ResetValues) {
    const struct {
        Reg reg;
        uint32_t base;
    } maps[] = {{crc::kDr, 0x40023000},    {crc::kIdr, 0x40023000},       {crc::kCr, 0x40023000},
                {crc::kInit, 0x40023000},  {crc::kPol, 0x40023000},       {wwdg::kCr, 0x40002C00},
                {wwdg::kCfr, 0x40002C00},  {wwdg::kSr, 0x40002C00},       {syscfg::kCfgr1, 0x40010000},
                {syscfg::kExticr, 0x40010000}, {syscfg::kCfgr2, 0x40010000},
                // GPIO: port A with its SWD pins, port B as every other port
                {gpio::kModerA, 0x48000000}, {gpio::kOspeedrA, 0x48000000}, {gpio::kPupdrA, 0x48000000},
                {gpio::kModer, 0x48000400}, {gpio::kOspeedr, 0x48000400}, {gpio::kPupdr, 0x48000400},
                {gpio::kOtyper, 0x48000400}, {gpio::kOdr, 0x48000400}, {gpio::kLckr, 0x48000400},
                {gpio::kAfrl, 0x48000400}, {gpio::kAfrh, 0x48000400},
                // EXTI: IMR differs by device line-up, PR is undefined
                {exti::kEmr, 0x40010400}, {exti::kRtsr, 0x40010400}, {exti::kFtsr, 0x40010400},
                {exti::kSwier, 0x40010400},
                {iwdg::kPr, 0x40003000}, {iwdg::kRlr, 0x40003000}, {iwdg::kSr, 0x40003000}, {iwdg::kWinr, 0x40003000},
                // DMA: channel 1 for all seven
                {dma::kIsr, 0x40020000}, {dma::kCcr, 0x40020008}, {dma::kCndtr, 0x40020008}, {dma::kCpar, 0x40020008},
                {dma::kCmar, 0x40020008},
                {spi::kCr1, 0x40013000}, {spi::kCr2, 0x40013000}, {spi::kSr, 0x40013000}, {spi::kCrcpr, 0x40013000},
                {spi::kRxcrcr, 0x40013000}, {spi::kTxcrcr, 0x40013000}, {spi::kI2scfgr, 0x40013000},
                {spi::kI2spr, 0x40013000},
                {dac::kCr, 0x40007400}, {dac::kDhr12r1, 0x40007400}, {dac::kDor1, 0x40007400}, {dac::kSr, 0x40007400},
                {adc::kIsr, 0x40012400}, {adc::kIer, 0x40012400}, {adc::kCr, 0x40012400}, {adc::kCfgr1, 0x40012400},
                {adc::kCfgr2, 0x40012400}, {adc::kSmpr, 0x40012400}, {adc::kTr, 0x40012400},
                {adc::kChselr, 0x40012400}, {adc::kDr, 0x40012400}, {adc::kCcr, 0x40012400},
                {rtc::kTr, 0x40002800}, {rtc::kDr, 0x40002800}, {rtc::kCr, 0x40002800}, {rtc::kPrer, 0x40002800},
                {rtc::kAlrmar, 0x40002800},
                {comp::kCsr, 0x40010000},
                {flash::kAcr, 0x40022000}, {flash::kKeyr, 0x40022000}, {flash::kOptkeyr, 0x40022000},
                {flash::kSr, 0x40022000}, {flash::kCr, 0x40022000}, {flash::kAr, 0x40022000},
                {i2c::kCr1, 0x40005400}, {i2c::kCr2, 0x40005400}, {i2c::kOar1, 0x40005400}, {i2c::kOar2, 0x40005400},
                {i2c::kTimingr, 0x40005400}, {i2c::kTimeoutr, 0x40005400}, {i2c::kIsr, 0x40005400},
                {i2c::kPecr, 0x40005400}, {i2c::kRxdr, 0x40005400}, {i2c::kTxdr, 0x40005400}};
    std::vector<Row> all = kUngated;
    for (const Row &r : gated_rows()) all.push_back(r);
    for (const auto &m : maps) {
        const Row *row = nullptr;
        for (const Row &r : all)
            if (r.addr == m.base + m.reg.offset) row = &r;
        ASSERT_NE(row, nullptr) << m.reg.name << ": no row in the table";
        EXPECT_EQ(m.reg.reset() & row->mask, row->reset & row->mask) << m.reg.name << " vs " << row->name;
    }
}

// The access types as RM0091 1.1 defines them, on one register of each.
TEST(ResetValues, AccessTypesActAsRm0091Defines) {
    static constexpr Field f[] = {{0, 4, Access::rw}, {4, 4, Access::r, 0x5}, {8, 1, Access::rc_w1}, {9, 1, Access::rc_w0},
                           {10, 1, Access::rs}, {11, 1, Access::t}, {12, 4, Access::w, 0x3}, {16, 1, Access::rc_r}};
    constexpr Reg r = reg("TEST", 0, f);
    EXPECT_EQ(r.reset(), 0x00003050u);
    EXPECT_EQ(r.defined(), 0x0001FFFFu);
    const uint32_t old = 0x00010F5Au | (1u << 8) | (1u << 9);
    EXPECT_EQ(r.write(old, 0xFFFFFFFFu) & 0xFu, 0xFu);            // rw takes the value
    EXPECT_EQ((r.write(old, 0xFFFFFFFFu) >> 4) & 0xFu, 0x5u);     // r keeps what it holds
    EXPECT_FALSE(r.write(old, 1u << 8) & (1u << 8));              // rc_w1: a 1 clears
    EXPECT_TRUE(r.write(old, 0) & (1u << 8));                     // rc_w1: a 0 does nothing
    EXPECT_FALSE(r.write(old, 0) & (1u << 9));                    // rc_w0: a 0 clears
    EXPECT_TRUE(r.write(old, 1u << 9) & (1u << 9));               // rc_w0: a 1 does nothing
    EXPECT_TRUE(r.write(0, 1u << 10) & (1u << 10));               // rs: a 1 sets
    EXPECT_TRUE(r.write(1u << 10, 0) & (1u << 10));               // rs: a 0 does nothing
    EXPECT_EQ(r.write(1u << 11, 1u << 11) & (1u << 11), 0u);      // t: a 1 toggles
    EXPECT_EQ((r.read(r.write(0, 0x9000u)) >> 12) & 0xFu, 0x3u);  // w reads its reset value
    EXPECT_TRUE(r.write(old, 0) & (1u << 16));                    // rc_r: a write does nothing
    EXPECT_EQ(r.read(0xFFFF0000u), 0x00013000u);                  // reserved bits read 0
    EXPECT_EQ(r.write(0, 0xFFFE0000u), 0u);                       // and take no write
    EXPECT_EQ(r.reserved_ones(0xFFFFFFFFu), 0xFFFE0000u);
}

// RM0091's FIELDy, y = 0..N-1: fields side by side, each taking its bits of the register's reset.
TEST(ResetValues, RepeatedFieldsSplitTheRegisterResetValue) {
    static constexpr auto moder = repeat<16>(Field{0, 2}, 0x28000000u);
    constexpr Reg r = reg("GPIOA_MODER", 0, moder);
    EXPECT_EQ(r.reset(), 0x28000000u);
    EXPECT_EQ(r.defined(), 0xFFFFFFFFu);
    EXPECT_EQ(moder[15].shift, 30u);
    EXPECT_EQ(moder[13].reset, 2u) << "PA13 alternate (SWDIO)";
    EXPECT_EQ(moder[14].reset, 2u) << "PA14 alternate (SWCLK)";
    EXPECT_EQ(moder[12].reset, 0u);
    static constexpr auto afr = repeat<8>(Field{0, 4, Access::r});
    EXPECT_EQ(reg("AFR", 0, afr).bits(Access::r), 0xFFFFFFFFu);
    EXPECT_EQ(afr[7].mask(), 0xF0000000u);
}
