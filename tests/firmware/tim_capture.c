/* SPDX-License-Identifier: MIT */
/* Timer inputs on the chip, against clocks of their own:
 * - TRGO to ITR (RM0091 18.3.19, 18.4.2 MMS = 010; TIM2_SMCR TS = 010 is ITR2 = TIM3, 18.4.3):
 *   TIM3 overflowing every 100 us (ARR 799 at 8 MHz) clocks TIM2 in external clock mode 1
 *   (SMS = 111). TIM2 * 100 us + TIM3 / 8 MHz is the time since TIM3 started, checked against
 *   TIM15 counting microseconds on its own.
 * - TIM14's TI1 on HSE/32 (19.4.11 TI1_RMP = 10): IC1 on TI1 with IC1PSC = /8 captures every
 *   8 periods of HSE/32, i.e. every 256 HSE periods; with TIMCLK = HSI 8 MHz and the board's
 *   8 MHz crystal the difference of two captures is 256 (+-3: HSI's 1 % on silicon).
 * - Overcapture (18.3.6): captures left unread set CC1OF; reading CCR1 clears CC1IF.
 * - PWM input (17.3.6): the case drives 2.5 kHz at 30 % into PA8 (AF2 = TIM1_CH1); IC1 (TI1FP1,
 *   rising) resets TIM1 in slave reset mode and captures the period, IC2 (TI1FP2, falling) the
 *   high time: 400 and 120 ticks of 1 MHz.
 * HSI 8 MHz, no PLL. */
#include "testlib.h"

#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_APB1ENR_TIM14EN (1u << 8)
#define RCC_APB2ENR_TIM15EN (1u << 16)

#define TIMR(base, off) REG32((base) + (off))
#define CR1 0x00u
#define CR2 0x04u
#define SMCR 0x08u
#define SR 0x10u
#define EGR 0x14u
#define CCMR1 0x18u
#define CCER 0x20u
#define CNT 0x24u
#define PSC 0x28u
#define ARR 0x2Cu
#define CCR1 0x34u
#define OR 0x50u
#define TIM1_BASE 0x40012C00u
#define TIM14_BASE 0x40002000u
#define RCC_APB2ENR_TIM1EN (1u << 11)
#define CCR2 0x38u
#define CC2S_TI1 (2u << 8)
#define TS_TI1FP1 (5u << 4)
#define SMS_RESET 4u
#define CCER_CC2E (1u << 4)
#define CCER_CC2P (1u << 5)
#define TIM15_BASE 0x40014000u
#define MMS_UPDATE (2u << 4)
#define TS_ITR2 (2u << 4)
#define SMS_EXT_CLOCK1 7u
#define CC1S_TI1 1u
#define IC1PSC_8 (3u << 2)
#define SR_CC1IF (1u << 1)
#define SR_CC1OF (1u << 9)
#define TI1_RMP_HSE_DIV32 2u

static void put_value(const char *name, uint32_t v) {
    uart_puts(name);
    uart_puts(" = ");
    uart_putu(v);
    uart_puts("\n");
}

static uint32_t diff(uint32_t a, uint32_t b) { return a > b ? a - b : b - a; }

/* Waits for CC1IF with a bounded spin; 1 if it came. */
static int wait_cc1(void) {
    for (uint32_t n = 0; n < 100000u; ++n)
        if (TIMR(TIM14_BASE, SR) & SR_CC1IF) return 1;
    return 0;
}

int main(void) {
    uart_init(8000000u);
    RCC_APB1ENR |= RCC_APB1ENR_TIM2EN | RCC_APB1ENR_TIM3EN | RCC_APB1ENR_TIM14EN;
    RCC_APB2ENR |= RCC_APB2ENR_TIM15EN;

    /* TIM15: the reference, 1 us ticks */
    TIMR(TIM15_BASE, PSC) = 7;
    TIMR(TIM15_BASE, ARR) = 0xFFFFu;
    TIMR(TIM15_BASE, EGR) = TIM_EGR_UG;
    /* TIM3: master, an update every 800 ticks of 8 MHz; UG before MMS so it sends no pulse */
    TIMR(TIM3_BASE, PSC) = 0;
    TIMR(TIM3_BASE, ARR) = 799;
    TIMR(TIM3_BASE, EGR) = TIM_EGR_UG;
    TIMR(TIM3_BASE, CR2) = MMS_UPDATE;
    /* TIM2: slave, clocked by ITR2 */
    TIMR(TIM2_BASE, ARR) = 0xFFFFFFFFu;
    TIMR(TIM2_BASE, SMCR) = TS_ITR2;
    TIMR(TIM2_BASE, SMCR) = TS_ITR2 | SMS_EXT_CLOCK1;
    TIMR(TIM2_BASE, CR1) = TIM_CR1_CEN;
    TIMR(TIM15_BASE, CR1) = TIM_CR1_CEN;
    TIMR(TIM3_BASE, CR1) = TIM_CR1_CEN;
    for (uint32_t n = 0; n < 200000u && TIMR(TIM2_BASE, CNT) < 50u; ++n) {
    }
    TIMR(TIM15_BASE, CR1) = 0;
    TIMR(TIM3_BASE, CR1) = 0;
    const uint32_t c2 = TIMR(TIM2_BASE, CNT), c3 = TIMR(TIM3_BASE, CNT), c15 = TIMR(TIM15_BASE, CNT);
    const uint32_t chain_us = c2 * 100u + c3 / 8u;
    put_value("tim2_itr_counts", c2);
    put_value("chain_us", chain_us);
    put_value("tim15_us", c15);
    report(c2 >= 50u && diff(chain_us, c15) <= 10u, "tim2_counts_tim3_updates", "TIM2 * 100 us + TIM3 is not TIM15's time");

    /* TIM14 on HSE/32 */
    RCC_CR |= RCC_CR_HSEON;
    uint32_t spins = 0;
    while (!(RCC_CR & RCC_CR_HSERDY) && spins < 200000u) ++spins;
    report((RCC_CR & RCC_CR_HSERDY) != 0, "hse_ready", "HSERDY never set");
    TIMR(TIM14_BASE, OR) = TI1_RMP_HSE_DIV32;
    TIMR(TIM14_BASE, CCMR1) = CC1S_TI1 | IC1PSC_8;
    TIMR(TIM14_BASE, CCER) = TIM_CCER_CC1E;
    TIMR(TIM14_BASE, PSC) = 0;
    TIMR(TIM14_BASE, ARR) = 0xFFFFu;
    TIMR(TIM14_BASE, EGR) = TIM_EGR_UG;
    TIMR(TIM14_BASE, SR) = 0;
    TIMR(TIM14_BASE, CR1) = TIM_CR1_CEN;
    int ok = wait_cc1();
    const uint32_t first = TIMR(TIM14_BASE, CCR1);
    const int cleared = !(TIMR(TIM14_BASE, SR) & SR_CC1IF);
    TIMR(TIM14_BASE, SR) = ~SR_CC1OF;
    ok = ok && wait_cc1();
    const uint32_t second = TIMR(TIM14_BASE, CCR1);
    const int overcaptured_early = (TIMR(TIM14_BASE, SR) & SR_CC1OF) != 0;
    const uint32_t period = (second - first) & 0xFFFFu;
    put_value("tim14_hse_div32_x8_ticks", period);
    report(ok && cleared, "tim14_ccr1_read_clears_cc1if", "CC1IF never set or not cleared by reading CCR1");
    report(ok && !overcaptured_early && diff(period, 256u) <= 3u, "tim14_measures_hse_div32",
           "8 periods of HSE/32 are not 256 HSI periods");
    /* leave two captures unread (64 us at least), then CC1OF */
    TIMR(TIM15_BASE, CNT) = 0;
    TIMR(TIM15_BASE, CR1) = TIM_CR1_CEN;
    for (uint32_t n = 0; n < 100000u && TIMR(TIM15_BASE, CNT) < 200u; ++n) {
    }
    const uint32_t sr = TIMR(TIM14_BASE, SR);
    report((sr & SR_CC1IF) && (sr & SR_CC1OF), "tim14_overcapture_sets_cc1of", "CC1OF not set");

    /* PWM input on TIM1 from PA8 */
    RCC_AHBENR |= RCC_AHBENR_IOPAEN;
    RCC_APB2ENR |= RCC_APB2ENR_TIM1EN;
    GPIO_AFRH(GPIOA_BASE) = (GPIO_AFRH(GPIOA_BASE) & ~0xFu) | 2u;                    /* PA8 AF2 = TIM1_CH1 */
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~(3u << 16)) | (2u << 16);  /* PA8 alternate */
    TIMR(TIM1_BASE, PSC) = 7;
    TIMR(TIM1_BASE, ARR) = 0xFFFFu;
    TIMR(TIM1_BASE, CCMR1) = CC1S_TI1 | CC2S_TI1;
    TIMR(TIM1_BASE, CCER) = TIM_CCER_CC1E | CCER_CC2E | CCER_CC2P;
    TIMR(TIM1_BASE, SMCR) = TS_TI1FP1;
    TIMR(TIM1_BASE, SMCR) = TS_TI1FP1 | SMS_RESET;
    TIMR(TIM1_BASE, EGR) = TIM_EGR_UG;
    TIMR(TIM1_BASE, CR1) = TIM_CR1_CEN;
    TIMR(TIM15_BASE, CNT) = 0;
    for (uint32_t n = 0; n < 100000u && TIMR(TIM15_BASE, CNT) < 1500u; ++n) {
    }
    const uint32_t pwm_period = TIMR(TIM1_BASE, CCR1), pwm_high = TIMR(TIM1_BASE, CCR2);
    put_value("pwm_input_period_ticks", pwm_period);
    put_value("pwm_input_high_ticks", pwm_high);
    report(diff(pwm_period, 400u) <= 1u, "pwm_input_period", "CCR1 is not the 400 us period");
    report(diff(pwm_high, 120u) <= 1u, "pwm_input_high_time", "CCR2 is not the 120 us high time");
    idle_forever();
}
