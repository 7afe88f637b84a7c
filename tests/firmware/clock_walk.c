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
#include "clocks.h"

#define SYST_CSR_COUNTFLAG (1u << 16)
#define USART_ISR_RXNE (1u << 5)  /* RM0091 27.8.8 */

#define TICK_HZ 1000u              /* SysTick period: 1 ms */
#define TICKS 100u                 /* ticks per measured interval: 100 ms */
#define TIM_HZ 1000000u            /* TIM2 count rate */
#define TIM_COUNTS 100000u         /* TIM2 counts per measured interval: 100 ms */
#define RUNNING_TIM_PSC 79u        /* TIM3: 10000 counts in 100 ms at 8 MHz, 60000 at 48 MHz */
#define HAL_DELAY_MS 100u
#define HAL_TIMEOUT_MS 50u
#define HAL_SWITCH_BEFORE_MS 20u   /* of the interval across the switch, before it */
#define HAL_SWITCH_TOTAL_MS 120u
#define LONG_SPIN_LIMIT (20u * SPIN_LIMIT) /* bound of a poll over many ticks */
#define BURST_BYTES 16u

/* SYST_CSR.CLKSOURCE selected while switching to each point of clock_walk (see the header). */
#define CPU SYST_CSR_CLKSOURCE
#define REF 0u
static const uint32_t kClksourceAtSwitch[] = {
    CPU, /* hsi8 */
    CPU, /* hsi48: a switch of source up */
    REF, /* pll_hsi2_x12 */
    REF, /* pll_hse_x6 */
    CPU, /* pll_hse_x6_hpre2: an HPRE divide */
    REF, /* pll_hse_x6_hpre2_ppre2 */
    REF, /* pll_hse_x6_ppre4 */
    CPU, /* pll_hse_div2_x9: a PLL reconfiguration */
    REF, /* hsi8_again */
};
_Static_assert(sizeof kClksourceAtSwitch / sizeof kClksourceAtSwitch[0] == CLOCK_WALK_LEN,
               "one CLKSOURCE per point of the walk");
#define HAL_START 0u   /* clock_walk index: the HSI after reset */
#define HAL_TARGET 3u  /* clock_walk index: the PLL on HSE, 48 MHz (CubeMX's usual F072 clock) */
#define ANNOUNCED (ANNOUNCE_TIMCLK)  /* what tests/clock_walk.py checks: hclk, pclk, timclk */

/* The HAL part's millisecond counter (HAL_IncTick). */
static volatile uint32_t ms_ticks;
static int failures;

void SysTick_Handler(void) { ++ms_ticks; }

/* Waits are bounded by a spin count; in the HAL part also by ms_ticks, as HAL's
 * HAL_GetTick() - tickstart > Timeout. */
static const struct wait_bound kSpins = {SPIN_LIMIT, 0, 0};
static const struct wait_bound kTicks = {SPIN_LIMIT, &ms_ticks, 0};

static void check(int ok, const char *name, const char *what) {
    if (!ok) ++failures;
    report(ok, name, what);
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
    marker(&kSpins, '<');
    const uint32_t t0 = TIM2_CNT, r0 = TIM3_CNT;
    for (unsigned i = 0; i < TICKS && ok; ++i) ok = wait_countflag();
    const uint32_t t1 = TIM2_CNT, r1 = TIM3_CNT;
    marker(&kSpins, '>');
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
    uart_drain(&kSpins);
    const uint32_t t0 = TIM2_CNT;
    USART1_TDR = '<';
    int ok = 0;
    for (uint32_t n = 0; n < LONG_SPIN_LIMIT && !ok; ++n) ok = TIM2_CNT - t0 >= TIM_COUNTS;
    USART1_TDR = '>';
    uart_puts("\n");
    check(ok, "tim2_counts", c->name);
}

static void walk(void) {
    SYST_RVR = clock_walk[0].hclk_hz / TICK_HZ - 1u;
    for (unsigned i = 0; i < CLOCK_WALK_LEN; ++i) {
        const struct clock_config *c = &clock_walk[i];
        const uint32_t clksource = kClksourceAtSwitch[i];
        systick_select(clksource);  /* on the previous clock: toggling is safe here */
        check(set_clock(&kSpins, c, 1), "clock_switched", c->name);
        announce(&kSpins, c, uart_set_baud(&kSpins, c->pclk_hz), ANNOUNCED);
        uart_burst();
        tim2_start(c);
        systick_interval(c, clksource);
        systick_interval(c, clksource ^ SYST_CSR_CLKSOURCE);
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
    uart_drain(&kTicks);
    const uint32_t start = hal_sync();
    marker(&kTicks, '<');
    const int ok = hal_wait_ms(start, HAL_DELAY_MS);
    marker(&kTicks, '>');
    uart_puts("\n");
    check(ok, "hal_delay_returned", name);
}

/* A flag that never comes (RXNE with nothing on RX), polled with a tick timeout. */
static void hal_timeout(const char *name) {
    uart_puts("hal timeout ");
    uart_puts(name);
    uart_puts(" ");
    uart_drain(&kTicks);
    const uint32_t start = hal_sync();
    marker(&kTicks, '<');
    const int timed_out = !wait_reg(&kTicks, &USART1_ISR, USART_ISR_RXNE, USART_ISR_RXNE, HAL_TIMEOUT_MS - 1u);
    marker(&kTicks, '>');
    uart_puts("\n");
    check(timed_out && ms_ticks - start == HAL_TIMEOUT_MS, "hal_timeout_expired", name);
}

static void hal_part(void) {
    const struct clock_config *from = &clock_walk[HAL_START], *to = &clock_walk[HAL_TARGET];
    check(set_clock(&kSpins, from, 1), "clock_switched", from->name);
    announce(&kSpins, from, uart_set_baud(&kSpins, from->pclk_hz), ANNOUNCED);
    systick_select(SYST_CSR_CLKSOURCE);
    hal_init_tick(from->hclk_hz);  /* from here on, waits are bounded by ticks too */
    hal_delay(from->name);
    hal_timeout(from->name);
    /* One interval across the switch: 20 ticks before it, then the switch (HSE start-up,
     * PLL lock) with tick timeouts, HAL_InitTick and the new BRR, then up to 120 ticks. */
    uart_puts("hal switch ");
    uart_drain(&kTicks);
    const uint32_t start = hal_sync();
    marker(&kTicks, '<');
    int ok = hal_wait_ms(start, HAL_SWITCH_BEFORE_MS);
    ok &= set_clock(&kTicks, to, 1);
    hal_init_tick(to->hclk_hz);
    const uint32_t brr = uart_set_baud(&kTicks, to->pclk_hz);
    ok &= hal_wait_ms(start, HAL_SWITCH_TOTAL_MS);
    marker(&kTicks, '>');
    uart_puts("\n");
    check(ok, "hal_switch_with_tick_timeouts", to->name);
    announce(&kTicks, to, brr, ANNOUNCED);
    hal_delay(to->name);
    hal_timeout(to->name);
}

int main(void) {
    FLASH_ACR = FLASH_ACR_LATENCY_1WS | FLASH_ACR_PRFTBE;
    RCC_CFGR3 &= ~RCC_CFGR3_USART1SW_MASK;
    uart_init(clock_walk[0].pclk_hz);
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
