/* SPDX-License-Identifier: MIT */
/* Clock switching for the clock-walk test images (tests/firmware/clock_walk.c,
 * clock_walk2.c): the walk through the RM0091 6.2 clock tree, switching SYSCLK to one of
 * its points (6.4.1-6.4.2), bounded register waits, and USART1 re-timed for the new PCLK
 * (27.5.4, 27.8). */
#ifndef CLOCKS_H
#define CLOCKS_H
#include "testlib.h"

/* RCC (RM0091 6.4) */
#define RCC_CFGR2 REG32(RCC_BASE + 0x2C)
#define RCC_CFGR3 REG32(RCC_BASE + 0x30)
#define RCC_CR2 REG32(RCC_BASE + 0x34)
#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_CR2_HSI48ON (1u << 16)
#define RCC_CR2_HSI48RDY (1u << 17)
#define RCC_CFGR_SW_SHIFT 0
#define RCC_CFGR_SW_MASK (3u << 0)
#define RCC_CFGR_SWS_SHIFT 2
#define RCC_CFGR_SWS_MASK (3u << 2)
#define RCC_CFGR_HPRE_MASK (0xFu << 4)
#define RCC_CFGR_HPRE_DIV2 (0x8u << 4)
#define RCC_CFGR_PPRE_SHIFT 8
#define RCC_CFGR_PPRE_MASK (7u << 8)
#define RCC_CFGR_PPRE_DIV2 (4u << 8)
#define RCC_CFGR_PPRE_DIV4 (5u << 8)
#define RCC_CFGR_PLLSRC_MASK (3u << 15)
#define RCC_CFGR_PLLSRC_HSI_DIV2 (0u << 15)
#define RCC_CFGR_PLLSRC_HSE_PREDIV (2u << 15)
#define RCC_CFGR_PLLXTPRE (1u << 17)
#define RCC_CFGR_PLLMUL_SHIFT 18
#define RCC_CFGR_PLLMUL_MASK (0xFu << 18)
#define RCC_CFGR2_PREDIV_MASK 0xFu /* divider - 1 */
#define RCC_CFGR3_USART1SW_MASK (3u << 0) /* 00: PCLK */
enum sysclk_source { SRC_HSI = 0, SRC_HSE = 1, SRC_PLL = 2, SRC_HSI48 = 3 };
#define HSI_HZ 8000000u

/* FLASH_ACR (RM0091 3.5.1): one wait state above 24 MHz, prefetch on; valid at any SYSCLK. */
#define FLASH_ACR REG32(0x40022000u)
#define FLASH_ACR_LATENCY_1WS 1u
#define FLASH_ACR_PRFTBE (1u << 4)

#define BAUD 115200u
#define SPIN_LIMIT 2000000u /* bound of a poll for one event (a tick, a flag): 0.3 s of 32 ns instructions */

/* HAL's timeouts of the clock switch (stm32f0xx_hal_rcc.h), in ms: they bound a wait only
 * where the image counts milliseconds (struct wait_bound.ms_ticks). */
#define HSE_TIMEOUT_MS 100u     /* HSE_TIMEOUT_VALUE */
#define HSI48_TIMEOUT_MS 2u     /* HSI48_TIMEOUT_VALUE */
#define PLL_TIMEOUT_MS 2u       /* PLL_TIMEOUT_VALUE */
#define SWITCH_TIMEOUT_MS 5000u /* CLOCKSWITCH_TIMEOUT_VALUE */

/* How an image bounds a wait. Every wait ends after `spins` polls; with a millisecond
 * counter, also once more than its timeout has passed on it (as HAL's
 * HAL_GetTick() - tickstart > Timeout); `each_poll` runs on every poll (a watchdog refresh). */
struct wait_bound {
    uint32_t spins;
    const volatile uint32_t *ms_ticks; /* 0: the spin count alone bounds the wait */
    void (*each_poll)(void);           /* 0: nothing to do while polling */
};

/* Waits until (reg & mask) == want; 0 if the bound ran out first. Inline: an image's
 * measurements poll through it, and with its bound known the poll costs what a
 * hand-written one would. */
static inline __attribute__((always_inline)) int wait_reg(const struct wait_bound *b, volatile uint32_t *reg,
                                                          uint32_t mask, uint32_t want, uint32_t timeout_ms) {
    const uint32_t start = b->ms_ticks ? *b->ms_ticks : 0u;
    for (uint32_t n = 0; n < b->spins; ++n) {
        if ((*reg & mask) == want) return 1;
        if (b->ms_ticks && *b->ms_ticks - start > timeout_ms) return 0;
        if (b->each_poll) b->each_poll();
    }
    return 0;
}

/* One point of the walk: how SYSCLK is made, the prescalers, and what the firmware
 * believes the clocks are (RM0091 6.2, figure 12). */
struct clock_config {
    const char *name;
    enum sysclk_source source;
    uint32_t pll_cfgr;  /* PLLSRC | PLLXTPRE | PLLMUL, for source PLL */
    uint32_t prediv;    /* CFGR2.PREDIV + 1, for a PLL on HSE */
    uint32_t hpre_ppre; /* CFGR.HPRE | CFGR.PPRE */
    uint32_t sysclk_hz;
    uint32_t hclk_hz;
    uint32_t pclk_hz;
};

/* The walk (tests/clock_walk.py's WALK has the same names, its clock tree the frequencies):
 * the HSI after reset, HSI48, the PLL from HSI/2 and from the HSE crystal, the AHB (HPRE)
 * and APB (PPRE) prescalers, and back to the HSI. */
#define CLOCK_WALK_LEN 9u
extern const struct clock_config clock_walk[CLOCK_WALK_LEN];

/* TIMCLK: PCLK, twice PCLK when PPRE divides (RM0091 6.2, figure 12). */
uint32_t timclk_hz(const struct clock_config *c);

/* RM0091 6.2, 6.4.1-6.4.2: oscillator on and ready, the PLL (re)configured off SYSCLK,
 * prescalers and the switch, then what is no longer needed switched off; 0 if a wait ran
 * out. `drain` false leaves USART1 (and a DMA feeding it) running through the switch. */
int set_clock(const struct wait_bound *b, const struct clock_config *c, int drain);

/* USART1 (RM0091 27.8): USARTDIV = f_ck / baud (27.5.4). */
uint32_t brr_for(uint32_t clk_hz);
/* Where milliseconds are counted: far above a byte's 87 us at 115200 baud. */
#define UART_TIMEOUT_MS 100u
/* Waits for TC: the transmitter idle. */
static inline __attribute__((always_inline)) void uart_drain(const struct wait_bound *b) {
    wait_reg(b, &USART1_ISR, USART_ISR_TC, USART_ISR_TC, UART_TIMEOUT_MS);
}
/* BRR for PCLK, written while UE=0 (27.8.4) after the transmitter went idle; returns it. */
uint32_t uart_set_baud(const struct wait_bound *b, uint32_t pclk_hz);
/* A marker byte starts shifting at its TDR write: the transmitter is idle before it. */
static inline __attribute__((always_inline)) void marker(const struct wait_bound *b, char c) {
    uart_drain(b);
    USART1_TDR = (uint8_t)c;
}
/* Text and decimals on USART1, each byte after a bounded wait for TXE. */
void uart_puts_bounded(const struct wait_bound *b, const char *s);
void uart_putu_bounded(const struct wait_bound *b, uint32_t v);

/* The line a checker reads the configuration from, names and numbers as the image
 * believes them: "cfg NAME [sysclk S] hclk H pclk P [timclk T] brr B", the bracketed
 * ones if `fields` has them (each checker gets the clocks it checks, no more). */
enum announce_fields { ANNOUNCE_SYSCLK = 1u << 0, ANNOUNCE_TIMCLK = 1u << 1 };
void announce(const struct wait_bound *b, const struct clock_config *c, uint32_t brr, unsigned fields);
#endif
