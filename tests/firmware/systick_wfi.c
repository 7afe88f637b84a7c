/* SPDX-License-Identifier: MIT */
/* SysTick at 1 kHz from the 8 MHz HSI core clock, WFI between interrupts.
 * An independent time base (TIM3, 1 s update) ends the count: the bench must
 * deliver 1000 SysTick interrupts per virtual second even while the core
 * sleeps (the QEMU 7.2 icount/ptimer trap the overlay fixes).
 * ARMv6-M ARM B3.3 (SysTick), RM0091 18 (TIM3). */
#include "testlib.h"

#define HSI_HZ 8000000u
static volatile uint32_t ticks;

void SysTick_Handler(void) { ++ticks; }

int main(void) {
    uart_init(HSI_HZ);
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN;
    TIM3_PSC = 7999;       /* 1 kHz counter from the 8 MHz timer clock */
    TIM3_ARR = 999;        /* update after exactly 1 s */
    TIM3_EGR = TIM_EGR_UG; /* load PSC now */
    TIM3_SR = 0;
    SYST_RVR = HSI_HZ / 1000u - 1u;
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    TIM3_CR1 = TIM_CR1_CEN;
    const uint32_t start = ticks;
    while (!(TIM3_SR & TIM_SR_UIF)) __asm volatile("wfi");
    const uint32_t n = ticks - start;
    SYST_CSR = 0;
    uart_puts("systick ");
    uart_putu(n);
    uart_puts(" per second\n");
    report(n >= 999u && n <= 1001u, "systick_1khz_with_wfi", "");
    idle_forever();
}
