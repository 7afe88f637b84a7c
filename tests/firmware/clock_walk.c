/* SPDX-License-Identifier: MIT */
/* Time after every clock change (issue 14 item 1). The image walks SYSCLK through the
 * RM0091 6.2 clock tree: the HSI after reset, HSI48, the PLL from HSI/2 and from the HSE
 * crystal, the AHB (HPRE) and APB (PPRE) prescalers, and back to the HSI. On each it
 * programs, from the frequency it believes it runs at:
 *   - USART1 BRR from PCLK (27.5.4), and sends a burst of back-to-back bytes;
 *   - SysTick for 1 ms ticks on the processor clock (CLKSOURCE=1, HCLK) and on the
 *     external reference (CLKSOURCE=0, HCLK/8; RM0091 figure 12), 100 ticks each;
 *   - TIM2 at 1 MHz from TIMCLK (PCLK, twice PCLK when PPRE divides: 6.2, figure 12),
 *     for 100000 counts;
 *   - and TIM3, started once with PSC 79 and never re-programmed, runs through every
 *     switch: over each SysTick interval it counts TIMCLK / 80 x 100 ms.
 * Each interval starts with a '<' byte and ends with a '>' byte on USART1, written with
 * the transmitter idle, so tests/clock_walk.py reads its length from the virtual time of
 * those bytes in the bundle (uart1_tx.tsv), not from any clock of the chip. The TIM2 and
 * TIM3 counts over each SysTick interval are printed too.
 * Then, as HAL-based firmware does: a SysTick-interrupt millisecond counter, delays and
 * timeouts polled on it, across a switch from the HSI to the PLL on the HSE with
 * tick-based timeouts and the reload re-programmed after it (HAL_InitTick).
 * CSR's CLKSOURCE is never toggled between a clock switch and the measurement that
 * follows it (HAL writes CSR with the value it already holds): a toggle would make QEMU
 * recompute SysTick's period and hide a wrong one. Each configuration names the CLKSOURCE
 * selected while it is switched to, and that one is measured first: the processor clock
 * for a switch of source up, an HPRE divide and a PLL reconfiguration (HAL's case),
 * HCLK/8 for others, so both clocks' update paths are crossed. */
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
#define RCC_APB1ENR_TIM2EN (1u << 0)
enum sysclk_source { SRC_HSI = 0, SRC_HSE = 1, SRC_PLL = 2, SRC_HSI48 = 3 };

/* FLASH_ACR (RM0091 3.5.1): one wait state above 24 MHz, prefetch on; valid at any SYSCLK. */
#define FLASH_ACR REG32(0x40022000u)
#define FLASH_ACR_LATENCY_1WS 1u
#define FLASH_ACR_PRFTBE (1u << 4)

/* TIM2, the 32-bit general-purpose timer (RM0091 18.4) */
#define TIM2_BASE 0x40000000u
#define TIM2_CR1 REG32(TIM2_BASE + 0x00)
#define TIM2_EGR REG32(TIM2_BASE + 0x14)
#define TIM2_CNT REG32(TIM2_BASE + 0x24)
#define TIM2_PSC REG32(TIM2_BASE + 0x28)
#define TIM2_ARR REG32(TIM2_BASE + 0x2C)

#define SYST_CSR_COUNTFLAG (1u << 16)

#define BAUD 115200u
#define TICK_HZ 1000u              /* SysTick period: 1 ms */
#define TICKS 100u                 /* ticks per measured interval: 100 ms */
#define TIM_HZ 1000000u            /* TIM2 count rate */
#define TIM_COUNTS 100000u         /* TIM2 counts per measured interval: 100 ms */
#define RUNNING_TIM_PSC 79u        /* TIM3: 10000 counts in 100 ms at 8 MHz, 60000 at 48 MHz */
#define HAL_DELAY_MS 100u
#define HAL_TIMEOUT_MS 50u
#define HAL_SWITCH_BEFORE_MS 20u   /* of the interval across the switch, before it */
#define HAL_SWITCH_TOTAL_MS 120u
#define HSE_TIMEOUT_MS 100u        /* HAL's HSE_TIMEOUT_VALUE */
#define HSI48_TIMEOUT_MS 2u        /* HAL's HSI48_TIMEOUT_VALUE */
#define PLL_TIMEOUT_MS 2u          /* HAL's PLL_TIMEOUT_VALUE */
#define SWITCH_TIMEOUT_MS 5000u    /* HAL's CLOCKSWITCH_TIMEOUT_VALUE */
#define SPIN_LIMIT 2000000u        /* bound of a poll for one event (a tick, a flag): 0.3 s */
#define LONG_SPIN_LIMIT (20u * SPIN_LIMIT) /* bound of a poll over many ticks */
#define BURST_BYTES 16u

/* One point of the walk: how SYSCLK is made, the prescalers, and what the firmware
 * believes the clocks are (RM0091 6.2, figure 12). */
struct clock_config {
    const char *name;
    enum sysclk_source source;
    uint32_t pll_cfgr;    /* PLLSRC | PLLXTPRE | PLLMUL, for source PLL */
    uint32_t prediv;      /* CFGR2.PREDIV + 1, for a PLL on HSE */
    uint32_t hpre_ppre;   /* CFGR.HPRE | CFGR.PPRE */
    uint32_t hclk_hz;
    uint32_t pclk_hz;
    uint32_t clksource_at_switch; /* SYST_CSR.CLKSOURCE while switching to it */
};
#define CPU SYST_CSR_CLKSOURCE
#define REF 0u

#define PLLMUL(x) ((uint32_t)((x) - 2) << RCC_CFGR_PLLMUL_SHIFT)
static const struct clock_config kWalk[] = {
    {"hsi8", SRC_HSI, 0, 1, 0, 8000000u, 8000000u, CPU},
    {"hsi48", SRC_HSI48, 0, 1, 0, 48000000u, 48000000u, CPU},
    /* the same 48 MHz: HCLK does not change */
    {"pll_hsi2_x12", SRC_PLL, RCC_CFGR_PLLSRC_HSI_DIV2 | PLLMUL(12), 1, 0, 48000000u, 48000000u, REF},
    /* through the HSI while the PLL is reconfigured */
    {"pll_hse_x6", SRC_PLL, RCC_CFGR_PLLSRC_HSE_PREDIV | PLLMUL(6), 1, 0, 48000000u, 48000000u, REF},
    /* HPRE alone: SYSCLK stays, HCLK halves */
    {"pll_hse_x6_hpre2", SRC_PLL, RCC_CFGR_PLLSRC_HSE_PREDIV | PLLMUL(6), 1, RCC_CFGR_HPRE_DIV2, 24000000u, 24000000u, CPU},
    /* PPRE alone: HCLK stays, PCLK halves, TIMCLK = 2 x PCLK */
    {"pll_hse_x6_hpre2_ppre2", SRC_PLL, RCC_CFGR_PLLSRC_HSE_PREDIV | PLLMUL(6), 1,
     RCC_CFGR_HPRE_DIV2 | RCC_CFGR_PPRE_DIV2, 24000000u, 12000000u, REF},
    /* HPRE back to 1, PPRE 4: HCLK doubles, TIMCLK = 2 x PCLK */
    {"pll_hse_x6_ppre4", SRC_PLL, RCC_CFGR_PLLSRC_HSE_PREDIV | PLLMUL(6), 1, RCC_CFGR_PPRE_DIV4, 48000000u, 12000000u, REF},
    /* PREDIV: HSE/2 x 9, through the HSI */
    {"pll_hse_div2_x9", SRC_PLL, RCC_CFGR_PLLSRC_HSE_PREDIV | RCC_CFGR_PLLXTPRE | PLLMUL(9), 2, 0, 36000000u, 36000000u, CPU},
    {"hsi8_again", SRC_HSI, 0, 1, 0, 8000000u, 8000000u, REF},
};
#define WALK_LEN (sizeof kWalk / sizeof kWalk[0])
#define HAL_START 0u   /* kWalk index: the HSI after reset */
#define HAL_TARGET 3u  /* kWalk index: the PLL on HSE, 48 MHz (CubeMX's usual F072 clock) */

static uint32_t timclk_hz(const struct clock_config *c) {
    return (c->hpre_ppre & RCC_CFGR_PPRE_MASK) ? 2u * c->pclk_hz : c->pclk_hz;
}

/* The HAL part's millisecond counter (HAL_IncTick) and whether waits are bounded by it. */
static volatile uint32_t ms_ticks;
static int tick_timeouts;
static int failures;

void SysTick_Handler(void) { ++ms_ticks; }

/* Waits until (reg & mask) == want; bounded by ms_ticks in the HAL part (as HAL's
 * HAL_GetTick() - tickstart > Timeout), and always by a spin count. */
static int wait_reg(volatile uint32_t *reg, uint32_t mask, uint32_t want, uint32_t timeout_ms) {
    const uint32_t start = ms_ticks;
    for (uint32_t n = 0; n < SPIN_LIMIT; ++n) {
        if ((*reg & mask) == want) return 1;
        if (tick_timeouts && ms_ticks - start > timeout_ms) return 0;
    }
    return 0;
}

static void check(int ok, const char *name, const char *what) {
    if (!ok) ++failures;
    report(ok, name, what);
}

/* USART1 (RM0091 27.8): BRR only while UE=0 (27.8.4), USARTDIV = f_ck / baud. */
static void uart_drain(void) { uart_wait(USART_ISR_TC); }
static uint32_t uart_set_baud(uint32_t pclk_hz) {
    uart_drain();
    USART1_CR1 = 0;
    const uint32_t brr = (pclk_hz + BAUD / 2) / BAUD;
    USART1_BRR = brr;
    USART1_CR1 = USART_CR1_TE | USART_CR1_UE;
    return brr;
}
/* A marker byte starts shifting at its TDR write: the transmitter is idle before it. */
static void marker(char c) {
    uart_drain();
    USART1_TDR = (uint8_t)c;
}

/* RM0091 6.2, 6.4.1-6.4.2: oscillator on and ready, the PLL (re)configured off SYSCLK,
 * prescalers and the switch, then what is no longer needed switched off. */
static int set_clock(const struct clock_config *c) {
    uart_drain();
    int ok = 1;
    if (c->source == SRC_HSI48) {
        RCC_CR2 |= RCC_CR2_HSI48ON;
        ok &= wait_reg(&RCC_CR2, RCC_CR2_HSI48RDY, RCC_CR2_HSI48RDY, HSI48_TIMEOUT_MS);
    }
    const int pll_on_hse = c->source == SRC_PLL && (c->pll_cfgr & RCC_CFGR_PLLSRC_MASK) == RCC_CFGR_PLLSRC_HSE_PREDIV;
    if (pll_on_hse) {
        RCC_CR |= RCC_CR_HSEON;
        ok &= wait_reg(&RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY, HSE_TIMEOUT_MS);
    }
    const uint32_t pll_fields = RCC_CFGR_PLLSRC_MASK | RCC_CFGR_PLLXTPRE | RCC_CFGR_PLLMUL_MASK;
    const int pll_running = (RCC_CR & RCC_CR_PLLON) != 0;
    const int pll_differs = (RCC_CFGR & pll_fields) != c->pll_cfgr || (RCC_CFGR2 & RCC_CFGR2_PREDIV_MASK) != c->prediv - 1u;
    if (c->source == SRC_PLL && (!pll_running || pll_differs)) {
        if ((RCC_CFGR & RCC_CFGR_SWS_MASK) == (SRC_PLL << RCC_CFGR_SWS_SHIFT)) {
            RCC_CFGR = (RCC_CFGR & ~RCC_CFGR_SW_MASK) | SRC_HSI;  /* the PLL is reconfigured only while off */
            ok &= wait_reg(&RCC_CFGR, RCC_CFGR_SWS_MASK, SRC_HSI << RCC_CFGR_SWS_SHIFT, SWITCH_TIMEOUT_MS);
        }
        RCC_CR &= ~RCC_CR_PLLON;
        ok &= wait_reg(&RCC_CR, RCC_CR_PLLRDY, 0, PLL_TIMEOUT_MS);
        RCC_CFGR2 = c->prediv - 1u;
        RCC_CFGR = (RCC_CFGR & ~pll_fields) | c->pll_cfgr;
        RCC_CR |= RCC_CR_PLLON;
        ok &= wait_reg(&RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY, PLL_TIMEOUT_MS);
    }
    RCC_CFGR = (RCC_CFGR & ~(RCC_CFGR_HPRE_MASK | RCC_CFGR_PPRE_MASK | RCC_CFGR_SW_MASK)) | c->hpre_ppre |
               ((uint32_t)c->source << RCC_CFGR_SW_SHIFT);
    ok &= wait_reg(&RCC_CFGR, RCC_CFGR_SWS_MASK, (uint32_t)c->source << RCC_CFGR_SWS_SHIFT, SWITCH_TIMEOUT_MS);
    if (c->source != SRC_PLL) {
        RCC_CR &= ~RCC_CR_PLLON;
        ok &= wait_reg(&RCC_CR, RCC_CR_PLLRDY, 0, PLL_TIMEOUT_MS);
    }
    if (!pll_on_hse) RCC_CR &= ~RCC_CR_HSEON;
    if (c->source != SRC_HSI48) RCC_CR2 &= ~RCC_CR2_HSI48ON;
    return ok;
}

/* The line the checker reads the configuration from (names and numbers as it knows them). */
static void announce(const struct clock_config *c, uint32_t brr) {
    uart_puts("cfg ");
    uart_puts(c->name);
    uart_puts(" hclk ");
    uart_putu(c->hclk_hz);
    uart_puts(" pclk ");
    uart_putu(c->pclk_hz);
    uart_puts(" timclk ");
    uart_putu(timclk_hz(c));
    uart_puts(" brr ");
    uart_putu(brr);
    uart_puts("\n");
}

static void uart_burst(void) {
    uart_puts("uart ");
    for (unsigned i = 0; i < BURST_BYTES; ++i) uart_puts("U");
    uart_puts("\n");
}

static void tim2_start(const struct clock_config *c) {
    TIM2_CR1 = 0;
    TIM2_PSC = timclk_hz(c) / TIM_HZ - 1u;
    TIM2_ARR = 0xFFFFFFFFu;
    TIM2_EGR = TIM_EGR_UG;  /* loads PSC, clears CNT (RM0091 18.3.1) */
    TIM2_CR1 = TIM_CR1_CEN;
}

static void systick_select(uint32_t clksource) {
    const uint32_t csr = SYST_CSR & (SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE);
    if ((csr & SYST_CSR_CLKSOURCE) != clksource || !(csr & SYST_CSR_ENABLE))
        SYST_CSR = (csr & ~SYST_CSR_CLKSOURCE) | clksource | SYST_CSR_ENABLE;
}

static int wait_countflag(void) {
    for (uint32_t n = 0; n < SPIN_LIMIT; ++n)
        if (SYST_CSR & SYST_CSR_COUNTFLAG) return 1;
    return 0;
}

/* 100 SysTick periods between '<' and '>'; the TIM2 counts over them. CSR is written only
 * if CLKSOURCE changes (see the header). */
static void systick_interval(const struct clock_config *c, uint32_t clksource) {
    const uint32_t counter_hz = clksource ? c->hclk_hz : c->hclk_hz / 8u;
    const uint32_t reload = counter_hz / TICK_HZ - 1u;
    uart_puts(clksource ? "systick cpu reload " : "systick ref reload ");
    uart_putu(reload);
    uart_puts(" ");
    SYST_RVR = reload;  /* before the enable: QEMU stops a SysTick enabled with RVR = 0 */
    systick_select(clksource);
    SYST_CVR = 0;  /* clears COUNTFLAG; the counter reloads on the next clock edge */
    int ok = wait_countflag();
    marker('<');
    const uint32_t t0 = TIM2_CNT, r0 = TIM3_CNT;
    for (unsigned i = 0; i < TICKS && ok; ++i) ok = wait_countflag();
    const uint32_t t1 = TIM2_CNT, r1 = TIM3_CNT;
    marker('>');
    uart_puts(" tim2 ");
    uart_putu(t1 - t0);
    uart_puts(" tim3 ");
    uart_putu((r1 - r0) & 0xFFFFu);
    uart_puts("\n");
    /* The image's own check against the second peripheral: 100000 +- 0.1 %. */
    const uint32_t d = t1 - t0;
    check(ok && d >= TIM_COUNTS - TIM_COUNTS / 1000u && d <= TIM_COUNTS + TIM_COUNTS / 1000u,
          clksource ? "systick_cpu_matches_tim2" : "systick_ref_matches_tim2", c->name);
}

static void tim2_interval(const struct clock_config *c) {
    uart_puts("tim2 psc ");
    uart_putu(timclk_hz(c) / TIM_HZ - 1u);
    uart_puts(" ");
    uart_drain();
    const uint32_t t0 = TIM2_CNT;
    USART1_TDR = '<';
    int ok = 0;
    for (uint32_t n = 0; n < LONG_SPIN_LIMIT && !ok; ++n) ok = TIM2_CNT - t0 >= TIM_COUNTS;
    USART1_TDR = '>';
    uart_puts("\n");
    check(ok, "tim2_counts", c->name);
}

static void walk(void) {
    SYST_RVR = kWalk[0].hclk_hz / TICK_HZ - 1u;
    for (unsigned i = 0; i < WALK_LEN; ++i) {
        const struct clock_config *c = &kWalk[i];
        systick_select(c->clksource_at_switch);  /* on the previous clock: toggling is safe here */
        check(set_clock(c), "clock_switched", c->name);
        announce(c, uart_set_baud(c->pclk_hz));
        uart_burst();
        tim2_start(c);
        systick_interval(c, c->clksource_at_switch);
        systick_interval(c, c->clksource_at_switch ^ SYST_CSR_CLKSOURCE);
        tim2_interval(c);
    }
}

/* HAL_InitTick: reload for 1 ms from what the firmware believes HCLK is, processor clock,
 * interrupt on; CSR written with the value it already holds after the first call. */
static void hal_init_tick(uint32_t hclk_hz) {
    SYST_RVR = hclk_hz / TICK_HZ - 1u;
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_CLKSOURCE | SYST_CSR_TICKINT | SYST_CSR_ENABLE;
}

/* Waits for the next tick, so an interval starts on a tick edge. */
static uint32_t hal_sync(void) {
    const uint32_t t = ms_ticks;
    for (uint32_t n = 0; n < SPIN_LIMIT && ms_ticks == t; ++n) {
    }
    return ms_ticks;
}

static int hal_wait_ms(uint32_t start, uint32_t ms) {
    for (uint32_t n = 0; n < LONG_SPIN_LIMIT; ++n)
        if (ms_ticks - start >= ms) return 1;
    return 0;
}

static void hal_delay(const char *name) {
    uart_puts("hal delay ");
    uart_puts(name);
    uart_puts(" ");
    uart_drain();
    const uint32_t start = hal_sync();
    marker('<');
    const int ok = hal_wait_ms(start, HAL_DELAY_MS);
    marker('>');
    uart_puts("\n");
    check(ok, "hal_delay_returned", name);
}

/* A flag that never comes (RXNE with nothing on RX), polled with a tick timeout. */
static void hal_timeout(const char *name) {
    uart_puts("hal timeout ");
    uart_puts(name);
    uart_puts(" ");
    uart_drain();
    const uint32_t start = hal_sync();
    marker('<');
    tick_timeouts = 1;
    const int timed_out = !wait_reg(&USART1_ISR, 1u << 5, 1u << 5, HAL_TIMEOUT_MS - 1u);
    marker('>');
    uart_puts("\n");
    check(timed_out && ms_ticks - start == HAL_TIMEOUT_MS, "hal_timeout_expired", name);
}

static void hal_part(void) {
    const struct clock_config *from = &kWalk[HAL_START], *to = &kWalk[HAL_TARGET];
    tick_timeouts = 0;
    check(set_clock(from), "clock_switched", from->name);
    announce(from, uart_set_baud(from->pclk_hz));
    systick_select(SYST_CSR_CLKSOURCE);
    hal_init_tick(from->hclk_hz);
    tick_timeouts = 1;
    hal_delay(from->name);
    hal_timeout(from->name);
    /* One interval across the switch: 20 ticks before it, then the switch (HSE start-up,
     * PLL lock) with tick timeouts, HAL_InitTick and the new BRR, then up to 120 ticks. */
    uart_puts("hal switch ");
    uart_drain();
    const uint32_t start = hal_sync();
    marker('<');
    int ok = hal_wait_ms(start, HAL_SWITCH_BEFORE_MS);
    ok &= set_clock(to);
    hal_init_tick(to->hclk_hz);
    const uint32_t brr = uart_set_baud(to->pclk_hz);
    ok &= hal_wait_ms(start, HAL_SWITCH_TOTAL_MS);
    marker('>');
    uart_puts("\n");
    check(ok, "hal_switch_with_tick_timeouts", to->name);
    announce(to, brr);
    hal_delay(to->name);
    hal_timeout(to->name);
}

int main(void) {
    FLASH_ACR = FLASH_ACR_LATENCY_1WS | FLASH_ACR_PRFTBE;
    RCC_CFGR3 &= ~RCC_CFGR3_USART1SW_MASK;
    uart_init(kWalk[0].pclk_hz);
    RCC_APB1ENR |= RCC_APB1ENR_TIM2EN | RCC_APB1ENR_TIM3EN;
    TIM3_PSC = RUNNING_TIM_PSC;
    TIM3_ARR = 0xFFFFu;
    TIM3_EGR = TIM_EGR_UG;
    TIM3_CR1 = TIM_CR1_CEN;
    uart_puts("clock_walk: SysTick, TIM2 and USART1 on each clock, against virtual time\n");
    walk();
    hal_part();
    uart_puts(failures ? "clock_walk failed\n" : "clock_walk done\n");
    idle_forever();
}
