// SPDX-License-Identifier: MIT
// A Stm32f072::Host for unit tests: IRQ lines to a callback (or nowhere), every other host
// service a no-op that succeeds (no DMA bus error, flash programming accepted).
#pragma once
#include <functional>

#include "hil/stm32f072.hpp"

inline hil::Stm32f072::Host test_host(std::function<void(unsigned line, bool level)> set_irq = [](unsigned, bool) {}) {
    return {std::move(set_irq), [](uint64_t) {}, [](hil::Time, hil::Stm32f0Rcc::ResetCause, const char *) {},
            [](uint32_t, void *, unsigned) { return true; }, [](uint32_t, const void *, unsigned) { return true; },
            [](uint32_t, const void *, unsigned) { return true; }};
}
