// SPDX-License-Identifier: MIT
// Cortex-M0 core intrinsics used by the firmware (ARMv6-M ARM §A6.7: CPSID, CPSIE, WFI, DSB, MRS).
#pragma once
#include <stdint.h>

namespace cortex {

inline void irq_disable() { __asm volatile("cpsid i" ::: "memory"); }
inline void irq_enable() { __asm volatile("cpsie i" ::: "memory"); }
inline void wait_for_interrupt() { __asm volatile("wfi" ::: "memory"); }
inline void data_sync_barrier() { __asm volatile("dsb" ::: "memory"); }
// Orders plain memory accesses around volatile index updates (ISR/main hand-over).
inline void compiler_barrier() { __asm volatile("" ::: "memory"); }

inline uint32_t primask() {
    uint32_t value;
    __asm volatile("mrs %0, primask" : "=r"(value));
    return value;
}
inline void set_primask(uint32_t value) { __asm volatile("msr primask, %0" ::"r"(value) : "memory"); }

inline uint32_t ipsr() {
    uint32_t value;
    __asm volatile("mrs %0, ipsr" : "=r"(value));
    return value;
}

// Masks interrupts for its lifetime and restores the previous PRIMASK.
class CriticalSection {
public:
    CriticalSection() : saved_(primask()) { irq_disable(); }
    ~CriticalSection() { set_primask(saved_); }
    CriticalSection(const CriticalSection &) = delete;
    CriticalSection &operator=(const CriticalSection &) = delete;

private:
    uint32_t saved_;
};

// Busy delay of at least `cycles` core cycles. Each iteration of the volatile loop
// is a load, subtract, store, compare and taken branch: >= 4 cycles on Cortex-M0.
inline void delay_cycles(uint32_t cycles) {
    for (volatile uint32_t n = cycles / 4u; n != 0u; n = n - 1u) {
    }
}

}  // namespace cortex
