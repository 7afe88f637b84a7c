/* SPDX-License-Identifier: MIT */
/* The comparators (RM0091 15) as a HAL user drives them: COMP1 with SW1 closed (PA1 joined to
 * the DAC's PA4, 15.3.2) against 1/2 VREFINT (INSEL 001), high hysteresis; the DAC's channel 1
 * (buffer off, VDDA x code / 4096) ramps up and down one code at a time, and the image prints
 * the codes where COMP1OUT rises and falls. It expects them where VREFINT_CAL (the factory
 * conversion of VREFINT at 3.3 V, DS9826 3.10.2) and DS9826's high hysteresis (31 mV typical,
 * comparator characteristics) put them. EXTI line 21 (11.2.5) latches the rising edge, COMP1_OUT
 * is on PA11 (AF7), and TIM2's IC4 (OUTSEL 100) times the ultra-low-power mode's propagation
 * delay (2 us typical) at 8 MHz. */
#include "testlib.h"

#define SYSCFG_COMP_CSR REG32(0x4001001Cu)
#define COMP1EN (1u << 0)
#define COMP1SW1 (1u << 1)
#define COMP1MODE_ULP (3u << 2)
#define COMP1INSEL_HALF_VREFINT (1u << 4)
#define COMP1OUTSEL_TIM2_IC4 (4u << 8)
#define COMP1HYST_HIGH (3u << 12)
#define COMP1OUT (1u << 14)
#define RCC_APB2ENR_SYSCFGCOMPEN (1u << 0)
#define RCC_APB1ENR_DACEN (1u << 29)
#define DAC_CR REG32(0x40007400u)
#define DAC_DHR12R1 REG32(0x40007408u)
#define DAC_CR_EN1 (1u << 0)
#define DAC_CR_BOFF1 (1u << 1)
#define EXTI_IMR REG32(0x40010400u)
#define EXTI_RTSR REG32(0x40010408u)
#define EXTI_PR REG32(0x40010414u)
#define TIM2_SR REG32(TIM2_BASE + 0x10)
#define TIM2_CCMR2 REG32(TIM2_BASE + 0x1C)
#define TIM2_CCER REG32(TIM2_BASE + 0x20)
#define TIM2_CCR4 REG32(TIM2_BASE + 0x40)
#define TIM_SR_CC4IF (1u << 4)
#define VREFINT_CAL (*(volatile uint16_t *)0x1FFFF7BAu)
#define VDDA_UV 3300000u
#define HYST_HIGH_UV 31000u

static uint32_t dac_uv(uint32_t code) { return (uint32_t)((uint64_t)VDDA_UV * code / 4096u); }

/* A few microseconds at 8 MHz for the output to settle (the slowest mode's tD is 2 us). */
static void settle(void) {
    for (volatile int i = 0; i < 40; ++i) {
    }
}

static int out(void) { return (SYSCFG_COMP_CSR & COMP1OUT) != 0; }

int main(void) {
    uart_init(8000000u);
    RCC_AHBENR |= RCC_AHBENR_IOPAEN;
    RCC_APB2ENR |= RCC_APB2ENR_SYSCFGCOMPEN;
    RCC_APB1ENR |= RCC_APB1ENR_DACEN | RCC_APB1ENR_TIM2EN;
    GPIO_MODER(GPIOA_BASE) |= (3u << 2) | (3u << 8);                                 /* PA1, PA4 analog */
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~(3u << 22)) | (2u << 22);    /* PA11 alternate */
    GPIO_AFRH(GPIOA_BASE) = (GPIO_AFRH(GPIOA_BASE) & ~(0xFu << 12)) | (7u << 12);    /* AF7 = COMP1_OUT */
    DAC_CR = DAC_CR_EN1 | DAC_CR_BOFF1;
    DAC_DHR12R1 = 600;
    EXTI_IMR |= 1u << 21;
    EXTI_RTSR |= 1u << 21;
    SYSCFG_COMP_CSR = COMP1EN | COMP1SW1 | COMP1INSEL_HALF_VREFINT | COMP1HYST_HIGH;

    /* Where the datasheet puts the thresholds: VREFINT/2 from VREFINT_CAL, less 31 mV to fall. */
    const uint32_t half_uv = (uint32_t)((uint64_t)VDDA_UV * VREFINT_CAL / 4095u / 2u);
    uint32_t up = 0, down = 0;
    while (dac_uv(up) <= half_uv) ++up;
    down = up;
    while (dac_uv(down) >= half_uv - HYST_HIGH_UV) --down;

    settle();
    report(!out() && !(EXTI_PR & (1u << 21)), "comp_low_below_threshold", "OUT high at 600");
    uint32_t rose = 0, fell = 0;
    for (uint32_t code = 600; code < 1000 && !rose; ++code) {
        DAC_DHR12R1 = code;
        settle();
        if (out()) rose = code;
    }
    uart_puts("COMP1 OUT rises at DAC ");
    uart_putu(rose);
    uart_puts(", expected ");
    uart_putu(up);
    uart_puts("\n");
    report(rose + 1 >= up && rose <= up + 1, "comp_rises_at_half_vrefint", "not within one code");
    report((EXTI_PR & (1u << 21)) != 0, "comp_exti21_rising_edge", "PR21 not set");
    EXTI_PR = 1u << 21;
    for (uint32_t code = rose; code > 400 && !fell; --code) {
        DAC_DHR12R1 = code;
        settle();
        if (!out()) fell = code;
    }
    uart_puts("COMP1 OUT falls at DAC ");
    uart_putu(fell);
    uart_puts(", expected ");
    uart_putu(down);
    uart_puts("\n");
    report(fell + 1 >= down && fell <= down + 1, "comp_falls_below_the_hysteresis", "not within one code");
    report((EXTI_PR & (1u << 21)) == 0, "comp_exti21_ignores_the_fall", "PR21 set by a falling edge");

    /* Ultra-low power with the output to TIM2's IC4: the capture less the time of the DAC write. */
    TIM2_PSC = 0;
    TIM2_ARR = 0xFFFFFFFFu;
    TIM2_CCMR2 = 1u << 8; /* CC4S = 01: IC4 on TI4 */
    TIM2_CCER = 1u << 12; /* CC4E */
    TIM2_EGR = TIM_EGR_UG;
    TIM2_CR1 = TIM_CR1_CEN;
    DAC_DHR12R1 = 400;
    SYSCFG_COMP_CSR = COMP1EN | COMP1SW1 | COMP1MODE_ULP | COMP1INSEL_HALF_VREFINT | COMP1OUTSEL_TIM2_IC4;
    settle();
    TIM2_SR = 0;
    const uint32_t t0 = TIM2_CNT;
    DAC_DHR12R1 = 1200;
    settle();
    const int captured = (TIM2_SR & TIM_SR_CC4IF) != 0;
    const uint32_t ticks = TIM2_CCR4 - t0;
    uart_puts("tD ultra-low power ");
    uart_putu(ticks);
    uart_puts(" ticks of 125 ns\n");
    report(captured && ticks >= 16 && ticks <= 18, "comp_ulp_delay_on_tim2_ic4", "not 2 us after the step");
    uart_puts("DONE\n");
    idle_forever();
}
