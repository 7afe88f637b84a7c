/* SPDX-License-Identifier: MIT */
/* TIM3 channel 1 in PWM mode 1 on PA6 (AF1), RM0091 18.3.9-18.3.10: at 1 MHz with
 * ARR = 999 the pin carries a 1000 us period and CCR1 = 250 a 250 us pulse, that is
 * CCR/(ARR+1) of it. With the CCR1 preload (OC1PE) a new CCR1 written mid-period takes
 * effect at the next update event only. The case checks the wave at the pin from the
 * event log and the ESC column of the trace. HSI 8 MHz, no PLL. */
#include "testlib.h"

int main(void) {
    uart_init(8000000u);
    RCC_AHBENR |= RCC_AHBENR_IOPAEN;
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN;
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~(3u << 12)) | (2u << 12); /* PA6 alternate */
    GPIO_AFRL(GPIOA_BASE) = (GPIO_AFRL(GPIOA_BASE) & ~(0xFu << 24)) | (1u << 24);  /* AF1 = TIM3_CH1 */
    TIM3_PSC = 7;   /* 8 MHz / 8 = 1 MHz */
    TIM3_ARR = 999; /* 1000 us */
    TIM3_CCR1 = 250;
    TIM3_CCMR1 = TIM_CCMR1_OC1M_PWM1 | TIM_CCMR1_OC1PE;
    TIM3_CCER = TIM_CCER_CC1E;
    TIM3_EGR = TIM_EGR_UG; /* load PSC, ARR and CCR1 */
    TIM3_CR1 = TIM_CR1_ARPE | TIM_CR1_CEN;
    uart_puts("pwm started\n");
    /* 20 periods on, wait for the count to pass 400 in a period, then change CCR1 */
    uint32_t updates = 0;
    for (uint32_t n = 0; n < 1000000u && updates < 20; ++n) {
        if (TIM3_SR & TIM_SR_UIF) {
            TIM3_SR = ~TIM_SR_UIF; /* rc_w0 */
            ++updates;
        }
    }
    for (uint32_t n = 0; n < 100000u && TIM3_CNT < 400; ++n) {
    }
    const uint32_t cnt = TIM3_CNT;
    TIM3_CCR1 = 600;
    report(updates == 20 && cnt >= 400 && cnt < 990, "pwm_ccr1_written_mid_period", "timer not counting");
    idle_forever();
}
