/* SPDX-License-Identifier: MIT */
/* Cost probes for the speed benchmark's cost model (bench/hil_bench.cpp), one per
 * build (PROBE=1..3), each busy for the whole run at the reset clock (8 MHz HSI):
 *   1 ALU:  a register-only loop, no bus access, never sleeping (cost of an instruction)
 *   2 MMIO: the same loop with one I2C1_ISR read per iteration, as polling code does
 *           (cost of a bus access through the bridge and a model)
 *   3 WFI:  SysTick at 20 kHz and WFI between its interrupts (cost of a guest wake)
 * ARMv6-M ARM B3.3 (SysTick), RM0091 26.7.7 (I2C_ISR). */
#include "testlib.h"

#ifndef PROBE
#error "build with -DPROBE=1 (ALU), 2 (MMIO) or 3 (WFI)"
#endif


void SysTick_Handler(void) {}

int main(void) {
    RCC_APB1ENR |= RCC_APB1ENR_I2C1EN;
    I2C1_CR1 = 1u; /* PE */
#if PROBE == 3
    SYST_RVR = 8000000u / 20000u - 1u;
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    for (;;) __asm volatile("wfi");
#else
    uint32_t acc = 0;
    for (uint32_t i = 0;; ++i) {
#if PROBE == 2
        acc += I2C1_ISR;
#endif
        acc = acc * 33u + i;
        __asm volatile("" : "+r"(acc));
    }
#endif
}
