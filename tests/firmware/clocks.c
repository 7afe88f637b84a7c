/* SPDX-License-Identifier: MIT */
/* Clock switching for the clock-walk test images: the walk, set_clock and USART1 re-timed
 * for the new PCLK (RM0091 6.2, 6.4.1-6.4.2, 27.5.4). */
#include "clocks.h"

#define PLLMUL(x) ((uint32_t)((x) - 2) << RCC_CFGR_PLLMUL_SHIFT)
const struct clock_config clock_walk[CLOCK_WALK_LEN] = {
    {"hsi8", SRC_HSI, 0, 1, 0, 8000000u, 8000000u, 8000000u},
    {"hsi48", SRC_HSI48, 0, 1, 0, 48000000u, 48000000u, 48000000u},
    /* the same 48 MHz: HCLK does not change */
    {"pll_hsi2_x12", SRC_PLL, RCC_CFGR_PLLSRC_HSI_DIV2 | PLLMUL(12), 1, 0, 48000000u, 48000000u, 48000000u},
    /* through the HSI while the PLL is reconfigured */
    {"pll_hse_x6", SRC_PLL, RCC_CFGR_PLLSRC_HSE_PREDIV | PLLMUL(6), 1, 0, 48000000u, 48000000u, 48000000u},
    /* HPRE alone: SYSCLK stays, HCLK halves */
    {"pll_hse_x6_hpre2", SRC_PLL, RCC_CFGR_PLLSRC_HSE_PREDIV | PLLMUL(6), 1, RCC_CFGR_HPRE_DIV2, 48000000u, 24000000u,
     24000000u},
    /* PPRE alone: HCLK stays, PCLK halves, TIMCLK = 2 x PCLK */
    {"pll_hse_x6_hpre2_ppre2", SRC_PLL, RCC_CFGR_PLLSRC_HSE_PREDIV | PLLMUL(6), 1,
     RCC_CFGR_HPRE_DIV2 | RCC_CFGR_PPRE_DIV2, 48000000u, 24000000u, 12000000u},
    /* HPRE back to 1, PPRE 4: HCLK doubles, TIMCLK = 2 x PCLK */
    {"pll_hse_x6_ppre4", SRC_PLL, RCC_CFGR_PLLSRC_HSE_PREDIV | PLLMUL(6), 1, RCC_CFGR_PPRE_DIV4, 48000000u, 48000000u,
     12000000u},
    /* PREDIV: HSE/2 x 9, through the HSI */
    {"pll_hse_div2_x9", SRC_PLL, RCC_CFGR_PLLSRC_HSE_PREDIV | RCC_CFGR_PLLXTPRE | PLLMUL(9), 2, 0, 36000000u, 36000000u,
     36000000u},
    {"hsi8_again", SRC_HSI, 0, 1, 0, 8000000u, 8000000u, 8000000u},
};

uint32_t timclk_hz(const struct clock_config *c) {
    return (c->hpre_ppre & RCC_CFGR_PPRE_MASK) ? 2u * c->pclk_hz : c->pclk_hz;
}

int set_clock(const struct wait_bound *b, const struct clock_config *c, int drain) {
    if (drain) uart_drain(b);
    int ok = 1;
    if (c->source == SRC_HSI48) {
        RCC_CR2 |= RCC_CR2_HSI48ON;
        ok &= wait_reg(b, &RCC_CR2, RCC_CR2_HSI48RDY, RCC_CR2_HSI48RDY, HSI48_TIMEOUT_MS);
    }
    const int pll_on_hse = c->source == SRC_PLL && (c->pll_cfgr & RCC_CFGR_PLLSRC_MASK) == RCC_CFGR_PLLSRC_HSE_PREDIV;
    if (pll_on_hse) {
        RCC_CR |= RCC_CR_HSEON;
        ok &= wait_reg(b, &RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY, HSE_TIMEOUT_MS);
    }
    const uint32_t pll_fields = RCC_CFGR_PLLSRC_MASK | RCC_CFGR_PLLXTPRE | RCC_CFGR_PLLMUL_MASK;
    const int pll_running = (RCC_CR & RCC_CR_PLLON) != 0;
    const int pll_differs = (RCC_CFGR & pll_fields) != c->pll_cfgr || (RCC_CFGR2 & RCC_CFGR2_PREDIV_MASK) != c->prediv - 1u;
    if (c->source == SRC_PLL && (!pll_running || pll_differs)) {
        if ((RCC_CFGR & RCC_CFGR_SWS_MASK) == (SRC_PLL << RCC_CFGR_SWS_SHIFT)) {
            RCC_CFGR = (RCC_CFGR & ~RCC_CFGR_SW_MASK) | SRC_HSI;  /* the PLL is reconfigured only while off */
            ok &= wait_reg(b, &RCC_CFGR, RCC_CFGR_SWS_MASK, SRC_HSI << RCC_CFGR_SWS_SHIFT, SWITCH_TIMEOUT_MS);
        }
        RCC_CR &= ~RCC_CR_PLLON;
        ok &= wait_reg(b, &RCC_CR, RCC_CR_PLLRDY, 0, PLL_TIMEOUT_MS);
        RCC_CFGR2 = c->prediv - 1u;
        RCC_CFGR = (RCC_CFGR & ~pll_fields) | c->pll_cfgr;
        RCC_CR |= RCC_CR_PLLON;
        ok &= wait_reg(b, &RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY, PLL_TIMEOUT_MS);
    }
    RCC_CFGR = (RCC_CFGR & ~(RCC_CFGR_HPRE_MASK | RCC_CFGR_PPRE_MASK | RCC_CFGR_SW_MASK)) | c->hpre_ppre |
               ((uint32_t)c->source << RCC_CFGR_SW_SHIFT);
    ok &= wait_reg(b, &RCC_CFGR, RCC_CFGR_SWS_MASK, (uint32_t)c->source << RCC_CFGR_SWS_SHIFT, SWITCH_TIMEOUT_MS);
    if (c->source != SRC_PLL) {
        RCC_CR &= ~RCC_CR_PLLON;
        ok &= wait_reg(b, &RCC_CR, RCC_CR_PLLRDY, 0, PLL_TIMEOUT_MS);
    }
    if (!pll_on_hse) RCC_CR &= ~RCC_CR_HSEON;
    if (c->source != SRC_HSI48) RCC_CR2 &= ~RCC_CR2_HSI48ON;
    return ok;
}

uint32_t brr_for(uint32_t clk_hz) { return (clk_hz + BAUD / 2) / BAUD; }

uint32_t uart_set_baud(const struct wait_bound *b, uint32_t pclk_hz) {
    uart_drain(b);
    USART1_CR1 = 0;
    const uint32_t brr = brr_for(pclk_hz);
    USART1_BRR = brr;
    USART1_CR1 = USART_CR1_TE | USART_CR1_UE;
    return brr;
}

void uart_puts_bounded(const struct wait_bound *b, const char *s) {
    for (; *s; ++s) {
        wait_reg(b, &USART1_ISR, USART_ISR_TXE, USART_ISR_TXE, UART_TIMEOUT_MS);
        USART1_TDR = (uint8_t)*s;
    }
}

void uart_putu_bounded(const struct wait_bound *b, uint32_t v) {
    char d[11];
    int i = 10;
    d[i] = 0;
    do { d[--i] = (char)('0' + v % 10); v /= 10; } while (v && i > 0);
    uart_puts_bounded(b, &d[i]);
}

void announce(const struct wait_bound *b, const struct clock_config *c, uint32_t brr, unsigned fields) {
    uart_puts_bounded(b, "cfg ");
    uart_puts_bounded(b, c->name);
    if (fields & ANNOUNCE_SYSCLK) {
        uart_puts_bounded(b, " sysclk ");
        uart_putu_bounded(b, c->sysclk_hz);
    }
    uart_puts_bounded(b, " hclk ");
    uart_putu_bounded(b, c->hclk_hz);
    uart_puts_bounded(b, " pclk ");
    uart_putu_bounded(b, c->pclk_hz);
    if (fields & ANNOUNCE_TIMCLK) {
        uart_puts_bounded(b, " timclk ");
        uart_putu_bounded(b, timclk_hz(c));
    }
    uart_puts_bounded(b, " brr ");
    uart_putu_bounded(b, brr);
    uart_puts_bounded(b, "\n");
}
