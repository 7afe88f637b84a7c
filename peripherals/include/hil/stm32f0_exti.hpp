// SPDX-License-Identifier: MIT
// STM32F0 extended interrupt and event controller (EXTI), RM0091 section 11.2-11.3, as on
// the STM32F07x: 32 lines, of which 0-15 follow GPIO pins (through SYSCFG's multiplexers)
// and 16, 17, 19-22 and 31 are configurable lines of other blocks; edge detection on
// the rising and falling trigger selections, software triggers, rc_w1 pending bits, and
// the NVIC lines the EXTI lines share. Event requests (EMR: wake from WFE) are accepted
// and reported as not modelled when they would fire.
#pragma once
#include "hil/periph.hpp"

namespace hil {

namespace exti {
enum Offset : uint32_t { IMR = 0x00, EMR = 0x04, RTSR = 0x08, FTSR = 0x0C, SWIER = 0x10, PR = 0x14 };
// EXTI_IMR (11.3.1): MRx rw, x = 0..31; reset as on the STM32F07x, the internal lines unmasked
// EXTI_EMR (11.3.2): MRx rw, x = 0..31
constexpr Field kMaskFields[] = {{0, 32}}, kImrFields[] = {{0, 32, Access::rw, 0x7F840000u}};
// EXTI_RTSR, EXTI_FTSR, EXTI_SWIER (11.3.3-11.3.5) rw and EXTI_PR (11.3.6) rc_w1: bits x of the
// lines with edge triggers, 0-17, 19-22 and 31; 18 and 23-30 are direct lines with none
constexpr Field kTriggerFields[] = {{0, 18}, {19, 4}, {31, 1}};
constexpr Field kPendingFields[] = {{0, 18, Access::rc_w1}, {19, 4, Access::rc_w1}, {31, 1, Access::rc_w1}};
constexpr Reg kImr = reg("EXTI_IMR", IMR, kImrFields), kEmr = reg("EXTI_EMR", EMR, kMaskFields),
              kRtsr = reg("EXTI_RTSR", RTSR, kTriggerFields), kFtsr = reg("EXTI_FTSR", FTSR, kTriggerFields),
              kSwier = reg("EXTI_SWIER", SWIER, kTriggerFields), kPr = reg("EXTI_PR", PR, kPendingFields);
constexpr unsigned kGpioLines = 16;
// The NVIC line each group of EXTI lines drives (RM0091 table 37).
struct IrqGroup {
    uint32_t lines;
    unsigned nvic;
};
constexpr IrqGroup kIrqGroups[] = {
    {0x00000003u, 5},   // EXTI0_1
    {0x0000000Cu, 6},   // EXTI2_3
    {0x0000FFF0u, 7},   // EXTI4_15
    {0x80010000u, 1},   // PVD_VDDIO2: lines 16 and 31
    {0x001A0000u, 2},   // RTC: lines 17, 19 and 20
    {0x00600000u, 12},  // ADC_COMP: lines 21 and 22
};
}  // namespace exti

class Stm32f0Exti : public BusBlock {
public:
    // irq(nvic_line, level): the one function that drives the NVIC lines of table 37.
    Stm32f0Exti(EventSink &sink, std::function<void(unsigned nvic, bool level)> irq);
    const char *name() const override { return "EXTI"; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    // The level of line `line`'s input (a GPIO pin through SYSCFG): edges trigger it.
    void input(unsigned line, bool level, Time now);
    // Lines triggered in interrupt mode (IMR) at `now`: what wakes the core from Stop
    // (RM0091 5.3.5, table 18).
    std::function<void(uint32_t lines, Time now)> on_interrupt_request;
    uint32_t imr() const { return imr_; }

private:
    void trigger(uint32_t lines, Time now);
    void update_irq();

    EventSink &sink_;
    std::function<void(unsigned, bool)> irq_;
    uint32_t imr_ = exti::kImr.reset(), emr_ = 0, rtsr_ = 0, ftsr_ = 0, swier_ = 0, pr_ = 0;
    uint32_t level_ = 0;
    bool group_level_[sizeof exti::kIrqGroups / sizeof exti::kIrqGroups[0]] = {};
};

}  // namespace hil
