/* SPDX-License-Identifier: MIT */
/* Cost probes for the speed benchmark's cost model (bench/hil_bench.cpp), one per
 * build (PROBE=1..3), each busy for the whole run at the reset clock (8 MHz HSI):
 *   1 ALU:  a register-only loop, no bus access, never sleeping (cost of an instruction)
 *   2 MMIO: the same loop with one I2C1_ISR read per iteration, as polling code does
 *           (cost of a bus access through the bridge and a model)
 *   3 WFI:  SysTick at 20 kHz and WFI between its interrupts (cost of a guest wake)
 *   4 DMA:  USART1 at 500 kbaud fed by circular DMA while the core sleeps, no interrupt:
 *           50,000 bytes a second, each a model event with nothing for the core to do
 *           (cost of one model event, as the flight firmware's telemetry bytes)
 *   5 MMIO writes with effects: the probe 2 loop writing TIM3_CCR1 of a running PWM
 *           channel (no preload) instead of reading I2C1_ISR: each write moves the next
 *           compare, so the model reschedules (cost of a write as the firmware's)
 * ARMv6-M ARM B3.3 (SysTick), RM0091 26.7.7 (I2C_ISR), 10.4.5 (circular DMA), 27.5.4 (BRR), 18.3.9 (PWM). */
#include "testlib.h"

#ifndef PROBE
#error "build with -DPROBE=1 (ALU), 2 (MMIO read), 3 (WFI), 4 (DMA) or 5 (MMIO write)"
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
#elif PROBE == 4
    static const uint8_t frame[64] = "cost probe 4: one USART1 byte by DMA is one model event....\r\n";
    RCC_AHBENR |= RCC_AHBENR_DMAEN;
    RCC_APB2ENR |= RCC_APB2ENR_USART1EN;
    USART1_BRR = 16u;  /* 8 MHz / 16: 500 kbaud, 20 us a byte */
    USART1_CR3 = USART_CR3_DMAT;
    USART1_CR1 = USART_CR1_TE | USART_CR1_UE;
    DMA_CPAR(2) = USART1_TDR_ADDR;
    DMA_CMAR(2) = (uint32_t)frame;
    DMA_CNDTR(2) = sizeof frame;
    DMA_CCR(2) = DMA_CCR_DIR | DMA_CCR_MINC | DMA_CCR_CIRC | DMA_CCR_EN;
    for (;;) __asm volatile("wfi");
#else
#if PROBE == 5
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN;
    TIM3_ARR = 999;  /* 8 kHz PWM at 8 MHz */
    TIM3_CCMR1 = TIM_CCMR1_OC1M_PWM1;
    TIM3_CCER = TIM_CCER_CC1E;
    TIM3_CR1 = TIM_CR1_CEN;
#endif
    uint32_t acc = 0;
    for (uint32_t i = 0;; ++i) {
#if PROBE == 2
        acc += I2C1_ISR;
#elif PROBE == 5
        TIM3_CCR1 = 100u + (i & 511u);
#endif
        acc = acc * 33u + i;
        __asm volatile("" : "+r"(acc));
    }
#endif
}
