/* SPDX-License-Identifier: MIT */
/* The bench's inputs as a firmware sees them (case tests/emulator/gpio_inputs.yaml, board
 * stm32f072b-disco): a PWM signal and then a pulse train on PA1 and the user button on PA0,
 * each through SYSCFG_EXTICR1 (RM0091 9.1.2) to EXTI lines 1 and 0 on both edges (11.3) and
 * NVIC line 5 (EXTI0_1), timed by TIM2 counting microseconds (PSC 7 from the 8 MHz HSI);
 * bytes the bench sends to USART2's RX (PA3, AF1) echoed to the console on USART1; and an
 * expect/send step: "READY\n" on USART2's TX (PA2) answered with "go\n" 1 ms later. The
 * numbers the case asks for are written here a second time, as a firmware author would. */
#include "testlib.h"

#define RCC_APB2ENR_SYSCFGEN (1u << 0)
#define RCC_APB1ENR_USART2EN (1u << 17)
#define SYSCFG_EXTICR1 REG32(0x40010008u)
#define EXTI_IMR REG32(0x40010400u)
#define EXTI_RTSR REG32(0x40010408u)
#define EXTI_FTSR REG32(0x4001040Cu)
#define EXTI_PR REG32(0x40010414u)
#define NVIC_ISER REG32(0xE000E100u)
#define EXTI0_1_IRQ 5u
#define GPIOA_IDR REG32(GPIOA_BASE + 0x10)
#define GPIO_PUPDR(b) REG32((b) + 0x0C)
#define GPIO_IDR(b) REG32((b) + 0x10)
#define USART2_BASE 0x40004400u
#define USART2_CR1 REG32(USART2_BASE + 0x00)
#define USART2_BRR REG32(USART2_BASE + 0x0C)
#define USART2_ISR REG32(USART2_BASE + 0x1C)
#define USART2_RDR REG32(USART2_BASE + 0x24)
#define USART2_TDR REG32(USART2_BASE + 0x28)
#define USART_CR1_RE (1u << 2)
#define USART_ISR_RXNE (1u << 5)
#define SYSCLK_HZ 8000000u

/* One EXTI line's edges: how many of each, the first and last rising edge, the last high time. */
struct edges {
    uint32_t rises, falls, first_rise_us, last_rise_us, high_us;
};
static volatile struct edges pa0, pa1;

void SysTick_Handler(void) {} /* wakes the WFI waits below every millisecond */

static void count_edge(volatile struct edges *e, int high, uint32_t now) {
    if (high) {
        if (e->rises++ == 0) e->first_rise_us = now;
        e->last_rise_us = now;
    } else {
        ++e->falls;
        e->high_us = now - e->last_rise_us;
    }
}

void EXTI0_1_IRQHandler(void) {
    const uint32_t now = TIM2_CNT, pending = EXTI_PR, levels = GPIOA_IDR;
    EXTI_PR = pending & 3u; /* rc_w1 */
    if (pending & 1u) count_edge(&pa0, (levels & 1u) != 0, now);
    if (pending & 2u) count_edge(&pa1, (levels & 2u) != 0, now);
}

static void reset_edges(volatile struct edges *e) { e->rises = e->falls = e->first_rise_us = e->last_rise_us = e->high_us = 0; }

static void put_number(const char *what, uint32_t v) {
    uart_puts(what);
    uart_putu(v);
    uart_puts("\n");
}

static int within(uint32_t v, uint32_t lo, uint32_t hi) { return v >= lo && v <= hi; }

/* Echo what USART2 receives to the console until TIM2 reads `until_us`; the bytes echoed. */
static uint32_t echo_until(uint32_t until_us) {
    uint32_t n = 0;
    while (TIM2_CNT < until_us)
        if (USART2_ISR & USART_ISR_RXNE) {
            const char s[2] = {(char)USART2_RDR, 0};
            uart_puts(s);
            ++n;
        }
    return n;
}

int main(void) {
    uart_init(SYSCLK_HZ);
    RCC_APB1ENR |= RCC_APB1ENR_TIM2EN | RCC_APB1ENR_USART2EN;
    RCC_APB2ENR |= RCC_APB2ENR_SYSCFGEN;
    TIM2_PSC = 7; /* 1 MHz */
    TIM2_ARR = 0xFFFFFFFFu;
    TIM2_EGR = TIM_EGR_UG;
    TIM2_CR1 = TIM_CR1_CEN;
    SYST_RVR = SYSCLK_HZ / 1000u - 1u;
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    /* USART2 on PA2 (TX) / PA3 (RX), AF1, 115200 baud (BRR 69 from 8 MHz: 115942, 0.6 % off). */
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~(0xFu << 4)) | (0xAu << 4);
    GPIO_AFRL(GPIOA_BASE) = (GPIO_AFRL(GPIOA_BASE) & ~(0xFFu << 8)) | (0x11u << 8);
    USART2_BRR = (SYSCLK_HZ + 115200u / 2) / 115200u;
    USART2_CR1 = USART_CR1_TE | USART_CR1_RE | USART_CR1_UE;
    /* PA0 and PA1 stay inputs (MODER reset value); EXTI0 = PA0, EXTI1 = PA1, both edges. */
    SYSCFG_EXTICR1 = 0;
    EXTI_RTSR = 3u;
    EXTI_FTSR = 3u;
    EXTI_IMR = 3u;
    NVIC_ISER = 1u << EXTI0_1_IRQ;

    /* The case sends "hello\n" to USART2 at 5 ms. */
    uart_puts("echo: ");
    const uint32_t echoed = echo_until(15000u);
    report(echoed == 6u, "usart2_rx_echoed", "not the 6 bytes of hello\\n");

    /* PWM 1 kHz, duty 0.25, from 20 ms until 70 ms: 50 cycles of 1000 us, high 250 us. The
     * counts are taken and cleared before the report, which takes longer than the gap. */
    reset_edges(&pa1);
    while (TIM2_CNT < 80000u) __asm volatile("wfi");
    const struct edges pwm = pa1;
    reset_edges(&pa1);
    const uint32_t period = (pwm.last_rise_us - pwm.first_rise_us) / (pwm.rises > 1 ? pwm.rises - 1 : 1);
    put_number("pwm rises ", pwm.rises);
    put_number("pwm period us ", period);
    put_number("pwm high us ", pwm.high_us);
    report(pwm.rises == 50u && pwm.falls == 50u, "pwm_edges_counted", "not 50 rising and 50 falling edges");
    report(within(period, 999u, 1001u), "pwm_period", "not 1000 us");
    report(within(pwm.high_us, 248u, 252u), "pwm_high_time", "not 250 us");

    /* 7 pulses of 20 us every 100 us from 90 ms. */
    while (TIM2_CNT < 100000u) __asm volatile("wfi");
    const struct edges pulses = pa1;
    put_number("pulses ", pulses.rises);
    report(pulses.rises == 7u && pulses.falls == 7u, "pulse_train_counted", "not 7 pulses");
    report(within(pulses.high_us, 18u, 22u) && within(pulses.last_rise_us - pulses.first_rise_us, 599u, 601u), "pulse_train_timing",
           "not 20 us every 100 us");

    /* The user button pressed at 110 ms for 5 ms (active high on this board). */
    while (TIM2_CNT < 120000u) __asm volatile("wfi");
    put_number("button presses ", pa0.rises);
    put_number("button held us ", pa0.high_us);
    report(pa0.rises == 1u && pa0.falls == 1u && within(pa0.high_us, 4990u, 5010u), "button_press", "not one press of 5 ms");

    /* Expect/send: "READY\n" out on USART2, the bench answers "go\n" 1 ms after its last byte. */
    const char *ready = "READY\n";
    for (; *ready; ++ready) {
        for (uint32_t n = 0; !(USART2_ISR & USART_ISR_TXE); ++n)
            if (n > 100000u) break;
        USART2_TDR = (uint8_t)*ready;
    }
    for (uint32_t n = 0; !(USART2_ISR & USART_ISR_TC); ++n)
        if (n > 100000u) break;
    const uint32_t sent_us = TIM2_CNT;
    char reply[4] = {0};
    uint32_t got = 0, first_us = 0;
    while (got < 3u && TIM2_CNT - sent_us < 20000u)
        if (USART2_ISR & USART_ISR_RXNE) {
            if (got == 0) first_us = TIM2_CNT;
            reply[got++] = (char)USART2_RDR;
        }
    put_number("reply after us ", first_us - sent_us);
    /* 1000 us of delay, then one 8N1 frame at 115200 (86.8 us) until the first byte's RXNE. */
    report(got == 3u && reply[0] == 'g' && reply[1] == 'o' && reply[2] == '\n', "usart2_expect_reply", "no \"go\\n\" reply");
    report(within(first_us - sent_us, 1080u, 1095u), "usart2_reply_delay", "not 1 ms + one frame");

    /* A linear sweep on PA1 from 1 kHz to 3 kHz over [150 ms, 160 ms): its phase reaches
     * (1000 + 3000) / 2 x 0.01 = 20 cycles, so 20 rising edges (and the last cycle's fall). */
    reset_edges(&pa1);
    while (TIM2_CNT < 165000u) __asm volatile("wfi");
    const struct edges sweep = pa1;
    put_number("sweep rises ", sweep.rises);
    report(sweep.rises == 20u && sweep.falls == 20u, "sweep_edges_counted", "not 20 cycles");

    /* PB4: the case holds it low from 170 ms, then releases it at 175 ms: with the pull-up on
     * it reads 1 again. */
    RCC_AHBENR |= RCC_AHBENR_IOPBEN;
    GPIO_PUPDR(GPIOB_BASE) = (GPIO_PUPDR(GPIOB_BASE) & ~(3u << 8)) | (1u << 8);
    const uint32_t before = (GPIO_IDR(GPIOB_BASE) >> 4) & 1u;
    while (TIM2_CNT < 172000u) __asm volatile("wfi");
    const uint32_t held = (GPIO_IDR(GPIOB_BASE) >> 4) & 1u;
    while (TIM2_CNT < 177000u) __asm volatile("wfi");
    const uint32_t released = (GPIO_IDR(GPIOB_BASE) >> 4) & 1u;
    report(before == 1u && held == 0u && released == 1u, "level_low_then_released", "PB4 not 1, 0, 1");

    /* PA3 back to an input: the bytes the case sends at 180 ms never reach USART2 (uart_rx_lost). */
    GPIO_MODER(GPIOA_BASE) &= ~(3u << 6);
    idle_forever();
}
