// SPDX-License-Identifier: MIT
// STM32F0 EXTI, RM0091 11.2.3-11.2.5 (functional description, line mapping), 11.3 (registers).
#include "hil/stm32f0_exti.hpp"

#include <cstdio>

namespace hil {
using namespace exti;

Stm32f0Exti::Stm32f0Exti(EventSink &sink, std::function<void(unsigned, bool)> irq) : sink_(sink), irq_(std::move(irq)) {}

void Stm32f0Exti::reset(Time) {
    imr_ = kImr.reset();
    emr_ = kEmr.reset();
    rtsr_ = kRtsr.reset();
    ftsr_ = kFtsr.reset();
    swier_ = kSwier.reset();
    pr_ = kPr.reset();  // 11.3.6 says "undefined"; no edge has been seen after a reset
    update_irq();
}

void Stm32f0Exti::input(unsigned line, bool level, Time now) {
    const uint32_t bit = 1u << line;
    const bool was = (level_ & bit) != 0;
    if (level == was) return;
    level_ = level ? level_ | bit : level_ & ~bit;
    if ((level ? rtsr_ : ftsr_) & bit) trigger(bit, now);
}

// 11.2.3: a selected edge (or a software trigger) sets the pending bit of an unmasked line
// and requests its interrupt; on a line with its event unmasked it pulses an event.
void Stm32f0Exti::trigger(uint32_t lines, Time now) {
    if (lines & emr_) {
        char msg[96];
        std::snprintf(msg, sizeof msg, "EXTI event request on lines 0x%08X (EMR: wake from WFE) not modelled", lines & emr_);
        sink_.unmodelled(now, EMR, msg);
    }
    pr_ |= lines & imr_;
    update_irq();
    if ((lines & imr_) && on_interrupt_request) on_interrupt_request(lines & imr_, now);
}

void Stm32f0Exti::update_irq() {
    const uint32_t active = pr_ & imr_;
    for (size_t g = 0; g < sizeof kIrqGroups / sizeof kIrqGroups[0]; ++g) {
        const bool level = (active & kIrqGroups[g].lines) != 0;
        if (level == group_level_[g]) continue;
        group_level_[g] = level;
        irq_(kIrqGroups[g].nvic, level);
    }
}

uint32_t Stm32f0Exti::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case IMR: return kImr.read(imr_);
    case EMR: return kEmr.read(emr_);
    case RTSR: return kRtsr.read(rtsr_);
    case FTSR: return kFtsr.read(ftsr_);
    case SWIER: return kSwier.read(swier_);
    case PR: return kPr.read(pr_);
    }
    sink_.guest_error(now, offset, "EXTI read of reserved offset");
    return 0;
}

void Stm32f0Exti::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    const auto configurable = [&](const Reg &r, uint32_t old) {
        if (r.reserved_ones(v)) {
            char msg[112];
            std::snprintf(msg, sizeof msg, "%s bits 0x%08X are reserved (lines without edge triggers); ignored", r.name,
                          r.reserved_ones(v));
            sink_.guest_error(now, offset, msg);
        }
        return r.write(old, v);
    };
    switch (offset) {
    case IMR: imr_ = kImr.write(imr_, v); update_irq(); return;
    case EMR: emr_ = kEmr.write(emr_, v); return;
    case RTSR: rtsr_ = configurable(kRtsr, rtsr_); return;
    case FTSR: ftsr_ = configurable(kFtsr, ftsr_); return;
    case SWIER: {
        // 11.3.5: writing 1 to a bit at 0 triggers the line; the bit clears with its pending bit.
        const uint32_t rising = configurable(kSwier, swier_) & ~swier_;
        swier_ |= rising;
        trigger(rising, now);
        return;
    }
    case PR: {
        pr_ = kPr.write(pr_, v);
        swier_ &= ~(v & kPr.bits(Access::rc_w1));
        update_irq();
        return;
    }
    }
    sink_.guest_error(now, offset, "EXTI write of reserved offset");
}

}  // namespace hil
