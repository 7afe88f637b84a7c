/* Pins as a logic analyser sees them (issue 17 items 3 and 6), on the STM32F072B-DISCO's
 * pins, from the 8 MHz HSI:
 *  - LD3 (PC6), a GPIO output (RM0091 8.4.7 BSRR), toggled every 100 SysTick ticks of 1 ms;
 *  - LD4 (PC7) in AF0 as TIM3_CH2 (DS9826 table 16), PWM mode 1 at 1 kHz, 25 % duty
 *    (PSC 7: 1 MHz, ARR 999, CCR2 250; RM0091 18.3.9);
 *  - TIM1_CH1 on PA8 and TIM1_CH1N on PA7 (AF2), complementary at 20 kHz (ARR 399), CCR1 200,
 *    dead time DTG = 8: 8 tDTS = 1 us at 8 MHz (RM0091 17.4.18), MOE set (17.3.11);
 *  - PB12 a debug pin: high at the start of every fifth SysTick interrupt (a 5 ms "control
 *    period") and low at its end, so the period can be judged from the pin.
 * The case (tests/emulator/pins.yaml) judges all of it with pin criteria. */
#include "testlib.h"

#define GPIOC_BASE 0x48000800u
#define GPIO_BSRR(b) REG32((b) + 0x18)
#define RCC_AHBENR_IOPCEN (1u << 19)
#define RCC_APB2ENR_TIM1EN (1u << 11)
#define TIM1_BASE 0x40012C00u
#define TIM_CR1(b) REG32((b) + 0x00)
#define TIM_EGR(b) REG32((b) + 0x14)
#define TIM_CCMR1(b) REG32((b) + 0x18)
#define TIM_CCER(b) REG32((b) + 0x20)
#define TIM_PSC(b) REG32((b) + 0x28)
#define TIM_ARR(b) REG32((b) + 0x2C)
#define TIM_CCR1(b) REG32((b) + 0x34)
#define TIM_CCR2(b) REG32((b) + 0x38)
#define TIM_BDTR(b) REG32((b) + 0x44)
#define TIM_CCMR1_OC2M_PWM1 (6u << 12)
#define TIM_CCMR1_OC2PE (1u << 11)
#define TIM_CCER_CC2E (1u << 4)
#define TIM_CCER_CC1NE (1u << 2)
#define TIM_BDTR_MOE (1u << 15)

#define LD3 6u     /* PC6 */
#define DEBUG 12u  /* PB12 */

static volatile uint32_t ticks;

void SysTick_Handler(void) {
    ++ticks;
    if (ticks % 5u == 0) {
        GPIO_BSRR(GPIOB_BASE) = 1u << DEBUG;
        for (volatile unsigned i = 0; i < 20; ++i) {}  /* the period's work */
        GPIO_BSRR(GPIOB_BASE) = 1u << (DEBUG + 16);
    }
    if (ticks % 100u == 0) {  /* toggle LD3 from its ODR (RM0091 8.4.6) */
        const int on = (REG32(GPIOC_BASE + 0x14) >> LD3) & 1u;
        GPIO_BSRR(GPIOC_BASE) = on ? 1u << (LD3 + 16) : 1u << LD3;
    }
}

int main(void) {
    uart_init(8000000u);
    RCC_AHBENR |= RCC_AHBENR_IOPAEN | RCC_AHBENR_IOPBEN | RCC_AHBENR_IOPCEN;
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN;
    RCC_APB2ENR |= RCC_APB2ENR_TIM1EN;

    /* PC6 output low, PC7 AF0; PB12 output low; PA7, PA8 AF2 (USART1 keeps PA9/PA10). */
    GPIO_BSRR(GPIOC_BASE) = 1u << (LD3 + 16);
    GPIO_MODER(GPIOC_BASE) = (GPIO_MODER(GPIOC_BASE) & ~(0xFu << 12)) | (1u << 12) | (2u << 14);
    GPIO_BSRR(GPIOB_BASE) = 1u << (DEBUG + 16);
    GPIO_MODER(GPIOB_BASE) = (GPIO_MODER(GPIOB_BASE) & ~(3u << 24)) | (1u << 24);
    GPIO_AFRL(GPIOA_BASE) = (GPIO_AFRL(GPIOA_BASE) & ~(0xFu << 28)) | (2u << 28);
    GPIO_AFRH(GPIOA_BASE) = (GPIO_AFRH(GPIOA_BASE) & ~0xFu) | 2u;
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~((3u << 14) | (3u << 16))) | (2u << 14) | (2u << 16);

    /* TIM3_CH2: 1 kHz, 25 %. */
    TIM3_PSC = 7;
    TIM3_ARR = 999;
    TIM_CCR2(TIM3_BASE) = 250;
    TIM3_CCMR1 = TIM_CCMR1_OC2M_PWM1 | TIM_CCMR1_OC2PE;
    TIM3_CCER = TIM_CCER_CC2E;
    TIM3_EGR = TIM_EGR_UG;
    TIM3_CR1 = TIM_CR1_ARPE | TIM_CR1_CEN;

    /* TIM1 CH1 + CH1N: 20 kHz, half and half, 1 us dead time. */
    TIM_PSC(TIM1_BASE) = 0;
    TIM_ARR(TIM1_BASE) = 399;
    TIM_CCR1(TIM1_BASE) = 200;
    TIM_CCMR1(TIM1_BASE) = TIM_CCMR1_OC1M_PWM1 | TIM_CCMR1_OC1PE;
    TIM_BDTR(TIM1_BASE) = 8u;  /* DTG: 8 x tDTS (CKD = 0: tDTS = tCK_INT = 125 ns) */
    TIM_CCER(TIM1_BASE) = TIM_CCER_CC1E | TIM_CCER_CC1NE;
    TIM_EGR(TIM1_BASE) = TIM_EGR_UG;
    TIM_BDTR(TIM1_BASE) |= TIM_BDTR_MOE;
    TIM_CR1(TIM1_BASE) = TIM_CR1_ARPE | TIM_CR1_CEN;

    SYST_RVR = 8000u - 1u;  /* 1 ms at 8 MHz */
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    uart_puts("pins running\n");
    return 0;  /* idle_forever: the interrupts do the rest */
}
