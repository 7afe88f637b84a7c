// SPDX-License-Identifier: MIT
// STM32F0 system configuration controller (SYSCFG), RM0091 section 9, as on the STM32F07x:
// the EXTI line multiplexers (which port drives EXTI line x), the DMA request remap bits
// that move USART1/USART2/I2C1 requests to other channels, the FM+ bits and CFGR2's lock
// and SRAM parity flag. MEM_MODE reads back, but the memory at 0 stays main flash
// (remapping system memory or SRAM is not modelled, and a write asking for it says so).
#pragma once
#include "hil/periph.hpp"
#include "hil/stm32f0_comp.hpp"

namespace hil {

namespace syscfg {
enum Offset : uint32_t { CFGR1 = 0x00, EXTICR1 = 0x08, EXTICR2 = 0x0C, EXTICR3 = 0x10, EXTICR4 = 0x14, CFGR2 = 0x18 };
// SYSCFG_CFGR1 (9.1.1), the bits an STM32F07x has, all rw; reset 0 but MEM_MODE, which
// takes the boot mode (this board boots from main flash: 00)
constexpr Field MEM_MODE{0, 2}, ADC_DMA_RMP{8}, USART1_TX_DMA_RMP{9}, USART1_RX_DMA_RMP{10}, TIM16_DMA_RMP{11},
    TIM17_DMA_RMP{12}, TIM16_DMA_RMP2{13}, TIM17_DMA_RMP2{14}, I2C_PBx_FMP{16, 4}, I2C1_FMP{20}, I2C2_FMP{21},
    SPI2_DMA_RMP{24}, USART2_DMA_RMP{25}, USART3_DMA_RMP{26}, I2C1_DMA_RMP{27}, TIM1_DMA_RMP{28}, TIM2_DMA_RMP{29},
    TIM3_DMA_RMP{30};
constexpr Field kCfgr1Fields[] = {MEM_MODE, ADC_DMA_RMP, USART1_TX_DMA_RMP, USART1_RX_DMA_RMP, TIM16_DMA_RMP,
                                  TIM17_DMA_RMP, TIM16_DMA_RMP2, TIM17_DMA_RMP2, I2C_PBx_FMP, I2C1_FMP, I2C2_FMP,
                                  SPI2_DMA_RMP, USART2_DMA_RMP, USART3_DMA_RMP, I2C1_DMA_RMP, TIM1_DMA_RMP,
                                  TIM2_DMA_RMP, TIM3_DMA_RMP};
// SYSCFG_EXTICRx (9.1.2-9.1.5), reset 0: four rw bits per line, 0 = port A ... 5 = port F
constexpr unsigned kPortBits = 4, kLinesPerReg = 4, kPorts = 6;
constexpr Field kExticrFields[] = {{0, 4}, {4, 4}, {8, 4}, {12, 4}};
// SYSCFG_CFGR2 (9.1.6), reset 0: lock bits are set-only until reset (rs); SRAM_PEF is rc_w1
constexpr Field LOCKUP_LOCK{0, 1, Access::rs}, SRAM_PARITY_LOCK{1, 1, Access::rs}, PVD_LOCK{2, 1, Access::rs},
    SRAM_PEF{8, 1, Access::rc_w1};
constexpr Field kCfgr2Fields[] = {LOCKUP_LOCK, SRAM_PARITY_LOCK, PVD_LOCK, SRAM_PEF};
constexpr Reg kCfgr1 = reg("SYSCFG_CFGR1", CFGR1, kCfgr1Fields), kExticr = reg("SYSCFG_EXTICRx", EXTICR1, kExticrFields),
              kCfgr2 = reg("SYSCFG_CFGR2", CFGR2, kCfgr2Fields);
}  // namespace syscfg

class Stm32f0Syscfg : public BusBlock {
public:
    explicit Stm32f0Syscfg(EventSink &sink);
    const char *name() const override { return "SYSCFG"; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;

    // The port (0 = A .. 5 = F) whose pin `line` drives EXTI line `line` (0..15).
    unsigned exti_port(unsigned line) const {
        return (exticr_[line / syscfg::kLinesPerReg] >> (syscfg::kPortBits * (line % syscfg::kLinesPerReg))) & 0xFu;
    }
    bool remapped(Field f) const { return f.on(cfgr1_); }
    uint32_t cfgr1() const { return cfgr1_; }
    // An EXTICR write changed which port feeds some EXTI lines.
    std::function<void(Time)> on_exti_mux;
    // COMP_CSR (offset 0x1C) belongs to the comparators, in this block's page (RM0091 15.5.1).
    Stm32f0Comp *comp = nullptr;

private:
    EventSink &sink_;
    uint32_t cfgr1_ = 0, cfgr2_ = 0;
    uint32_t exticr_[4] = {};
};

}  // namespace hil
