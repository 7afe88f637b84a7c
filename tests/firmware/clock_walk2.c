/* SPDX-License-Identifier: MIT */
/* Time after every clock change, the rest of issue 14 item 1: I2C bit timing, USART2,
 * WWDG, IWDG and DMA pacing on every clock of tests/firmware/clock_walk.c's walk (the HSI
 * after reset, HSI48, the PLL from HSI/2 and from the HSE, HPRE and PPRE, back to the HSI).
 * Each measurement is bracketed by '<' and '>' bytes on USART1, written with the
 * transmitter idle, or is a run of bytes on USART1, or an I2C transfer, or a watchdog reset,
 * so tests/clock_walk2.py reads its length from the virtual times of the bundle
 * (uart1_tx.tsv, events.tsv), not from any clock of the chip. On each configuration:
 *   - DMA: 16 bytes from memory to USART1_TDR on the USART1_TX request (RM0091 10.3.7,
 *     table 29): back to back, one frame of BRR / f_PCLK x 10 apart (27.5.4);
 *   - I2C1 (RM0091 26.4.9): a 6-byte read from the L3GD20 with I2C1SW = HSI and
 *     TIMINGR 0x10420F13 (table 83: 100 kHz at 8 MHz), then with I2C1SW = SYSCLK
 *     (6.4.13) and PRESC = SYSCLK / 4 MHz - 1 (the same SCLL, SCLH at a 4 MHz prescaled
 *     clock, as table 83's 48 MHz column): each byte is 9 SCL periods of
 *     tSYNC1 + tSYNC2 + ((SCLL + 1) + (SCLH + 1)) x (PRESC + 1) x tI2CCLK;
 *   - USART2 (27.5.4) clocked by PCLK, SYSCLK and HSI (RCC_CFGR3.USART2SW, 6.4.13): 16 bytes
 *     from the first TDR write to TC;
 *   - WWDG (RM0091 25.3, 25.4): the counter, refreshed to 0x7F, reaches 0x40 (EWIF) after
 *     63 steps of 4096 x 2^WDGTB PCLK periods; and the same with PPRE divided once more
 *     part-way through the step after 0x60, marked by a '|' byte ending at the switch: the
 *     watchdog follows a PCLK change while it counts, its prescaler keeping the PCLK
 *     periods it has counted;
 *   - DMA across the switch to the next configuration: 64 bytes to USART1_TDR with the
 *     clock switched under them (the bytes after it follow the old BRR at the new PCLK),
 *     then the DMA request paused (DMAT), BRR re-programmed for the new PCLK and resumed:
 *     the bytes after it follow the new BRR.
 * And the IWDG, clocked by the LSI (25.3, datasheet 6.3.8: 30-50 kHz, typically 40): one
 * boot per configuration, started there with PR 0 and RLR 499 (50 ms at 40 kHz),
 * then SYSCLK switched to the next configuration while it counts; the checker times its
 * reset in events.tsv, which must not depend on SYSCLK. The boot index survives the IWDG
 * reset in SRAM (not cleared by a system reset); after the last IWDG boot comes the walk. */
#include "clocks.h"

/* RCC (RM0091 6.4) beyond clock switching */
#define RCC_CFGR3_I2C1SW (1u << 4)          /* 0: HSI, 1: SYSCLK */
#define RCC_CFGR3_USART2SW_SHIFT 16
#define RCC_CFGR3_USART2SW_MASK (3u << 16)  /* 00: PCLK, 01: SYSCLK, 10: LSE, 11: HSI */
#define RCC_APB1ENR_WWDGEN (1u << 11)
#define RCC_APB1ENR_USART2EN (1u << 17)
#define RCC_CSR_LSIRDY (1u << 1)
#define RCC_CSR_RMVF (1u << 24)
#define RCC_CSR_IWDGRSTF (1u << 29)
#define RCC_CSR_WWDGRSTF (1u << 30)

/* USART2 (RM0091 27.8) */
#define USART2_BASE 0x40004400u
#define USART2_CR1 REG32(USART2_BASE + 0x00)
#define USART2_BRR REG32(USART2_BASE + 0x0C)
#define USART2_ISR REG32(USART2_BASE + 0x1C)
#define USART2_TDR REG32(USART2_BASE + 0x28)

/* I2C1 (RM0091 26.7) */
#define I2C_CR1_PE (1u << 0)
#define I2C_CR1_ANFOFF (1u << 12)  /* no analog filter delay in tSYNC (26.4.9) */
#define I2C_TIMINGR(presc, scldel, sdadel, sclh, scll) \
    (((uint32_t)(presc) << 28) | ((uint32_t)(scldel) << 20) | ((uint32_t)(sdadel) << 16) | ((uint32_t)(sclh) << 8) | (scll))
#define I2C_TIMINGR_HSI_100K 0x10420F13u  /* RM0091 table 83, 100 kHz at fI2CCLK = 8 MHz */
#define I2C_PRESCALED_HZ 4000000u         /* the same table's PRESC at 8 and 48 MHz: 4 MHz */
#define GYRO_ADDR 0x6Bu
#define GYRO_OUT_X_L_AUTOINC (0x28u | 0x80u)  /* L3GD20 datasheet 7: MSB of the sub-address increments */
#define I2C_READ_BYTES 6u

/* WWDG (RM0091 25.6) */
#define WWDG_BASE 0x40002C00u
#define WWDG_CR REG32(WWDG_BASE + 0x00)
#define WWDG_CFR REG32(WWDG_BASE + 0x04)
#define WWDG_SR REG32(WWDG_BASE + 0x08)
#define WWDG_CR_WDGA (1u << 7)
#define WWDG_CR_T_MASK 0x7Fu
#define WWDG_CFR_W_MAX 0x7Fu           /* window open all the way: a refresh is always allowed */
#define WWDG_CFR_WDGTB_SHIFT 7
#define WWDG_CFR_EWI (1u << 9)         /* EWIF at 0x40; the NVIC line stays disabled: polled */
#define WWDG_SR_EWIF (1u << 0)
#define WWDG_REFRESH 0x7Fu
#define WWDG_SWITCH_AT 0x60u           /* PPRE changes in the step after the counter reads this */
#define WWDG_SWITCH_SPINS 1000u        /* with the byte, about 0.3 ms into that step */
#define WWDG_MIN_STEP_HZ 2000u         /* WDGTB: the smallest giving steps of >= 0.5 ms */
#define WWDG_SAFE_WDGTB 3u             /* between measurements: >= 43 ms to the reset at 48 MHz */

/* IWDG (RM0091 25.4) */
#define IWDG_KR REG32(0x40003000u)
#define IWDG_PR REG32(0x40003004u)
#define IWDG_RLR REG32(0x40003008u)
#define IWDG_SR REG32(0x4000300Cu)
#define IWDG_KEY_START 0xCCCCu
#define IWDG_KEY_ACCESS 0x5555u
#define IWDG_KEY_RELOAD 0xAAAAu
#define IWDG_PR_DIV4 0u
#define IWDG_RLR_50MS 499u             /* (499 + 1) x 4 / 40 kHz */

/* The boot index across IWDG resets: SRAM keeps its contents through a system reset; the
 * address is far from .data/.bss (bottom) and the stack (top). */
#define BOOT_STATE REG32(0x20002000u)
#define BOOT_MAGIC 0xC1C20000u
#define BOOT_INDEX_MASK 0xFFFFu

#define DMA_CH_USART1_TX 2u  /* RM0091 table 29 */
#define DMA_BURST 16u
#define XDMA_BYTES 64u
#define XDMA_OLD_BYTES 8u     /* sent before the switch */
#define XDMA_STALE_BYTES 12u  /* sent after it on the old BRR */

#define USART2_BYTES 64u  /* 5.6 ms: the polls around them are < 0.03 % of it */
#define FEED_HZ 100u  /* SysTick feeding the WWDG after the walk */
#define ANNOUNCED (ANNOUNCE_SYSCLK)  /* what tests/clock_walk2.py checks: sysclk, hclk, pclk */

static int failures;
static int wwdg_running, measuring;
static char dma_burst[DMA_BURST], xdma_bytes[XDMA_BYTES];

/* While the WWDG runs, every wait outside a measurement refreshes it (window fully open). */
static void feed(void) {
    if (wwdg_running && !measuring) WWDG_CR = WWDG_CR_WDGA | WWDG_REFRESH;
}

void SysTick_Handler(void) { feed(); }

static void check(int ok, const char *name, const char *what) {
    if (!ok) ++failures;
    report(ok, name, what);
}

/* Every wait is bounded by a spin count and feeds the WWDG while it polls. */
static const struct wait_bound kFed = {SPIN_LIMIT, 0, feed};
static const struct wait_bound kFedLong = {4u * SPIN_LIMIT, 0, feed};  /* refresh to EWIF: 63 WWDG steps */
/* No tick is counted here: a timeout in ms does not bound a wait, the spins do. */
#define NO_TIMEOUT_MS 0u

static void puts_fed(const char *s) { uart_puts_bounded(&kFed, s); }
static void putu_fed(uint32_t v) { uart_putu_bounded(&kFed, v); }
static void puthex_fed(uint32_t v) {
    char b[11] = "0x";
    for (int i = 0; i < 8; ++i) b[2 + i] = "0123456789ABCDEF"[(v >> (28 - 4 * i)) & 0xFu];
    b[10] = 0;
    puts_fed(b);
}

/* --- DMA to USART1 ------------------------------------------------------------------ */

static uint32_t dma_sent(uint32_t total) { return total - DMA_CNDTR(DMA_CH_USART1_TX); }

static void dma_start(const char *bytes, uint32_t n) {
    DMA_CCR(DMA_CH_USART1_TX) = 0;
    DMA_IFCR = 0xFu << (4 * (DMA_CH_USART1_TX - 1));
    DMA_CPAR(DMA_CH_USART1_TX) = USART1_TDR_ADDR;
    DMA_CMAR(DMA_CH_USART1_TX) = (uint32_t)bytes;
    DMA_CNDTR(DMA_CH_USART1_TX) = n;
    DMA_CCR(DMA_CH_USART1_TX) = DMA_CCR_DIR | DMA_CCR_MINC | DMA_CCR_EN;
    USART1_CR3 |= USART_CR3_DMAT;
}

static int dma_finish(void) {
    const int ok = wait_reg(&kFed, &DMA_ISR, DMA_ISR_TCIF(DMA_CH_USART1_TX), DMA_ISR_TCIF(DMA_CH_USART1_TX), NO_TIMEOUT_MS);
    uart_drain(&kFed);
    USART1_CR3 &= ~USART_CR3_DMAT;
    DMA_CCR(DMA_CH_USART1_TX) = 0;
    DMA_IFCR = 0xFu << (4 * (DMA_CH_USART1_TX - 1));
    return ok;
}

static void dma_burst_line(const struct clock_config *c) {
    puts_fed("dma ");
    uart_drain(&kFed);
    dma_start(dma_burst, DMA_BURST);
    const int ok = dma_finish();
    puts_fed("\n");
    check(ok, "dma_burst_done", c->name);
}

/* Waits (bounded) until the DMA has taken `n` bytes of `total`; returns how many it has. */
static uint32_t dma_wait_sent(uint32_t total, uint32_t n) {
    for (uint32_t k = 0; k < SPIN_LIMIT; ++k) {
        const uint32_t s = dma_sent(total);
        if (s >= n) return s;
        feed();
    }
    return dma_sent(total);
}

/* 64 bytes by DMA across the switch from `from` to `to`: bytes 2..s0-1 shifted entirely on
 * the old clock, bytes n1..m on the new PCLK with the old BRR, bytes m+2.. on the new BRR. */
static uint32_t dma_across_switch(const struct clock_config *from, const struct clock_config *to, uint32_t brr_old) {
    puts_fed("xdma ");
    uart_drain(&kFed);
    dma_start(xdma_bytes, XDMA_BYTES);
    const uint32_t s0 = dma_wait_sent(XDMA_BYTES, XDMA_OLD_BYTES);
    int ok = set_clock(&kFed, to, 0);
    const uint32_t n1 = dma_sent(XDMA_BYTES);
    dma_wait_sent(XDMA_BYTES, n1 + XDMA_STALE_BYTES);
    USART1_CR3 &= ~USART_CR3_DMAT;  /* pause the request; the byte in TDR still goes */
    const uint32_t m = dma_sent(XDMA_BYTES);
    const uint32_t brr_new = uart_set_baud(&kFed, to->pclk_hz);
    USART1_CR3 |= USART_CR3_DMAT;
    ok &= dma_finish();
    puts_fed("\nxdma_info from ");
    puts_fed(from->name);
    puts_fed(" to ");
    puts_fed(to->name);
    puts_fed(" brr_old ");
    putu_fed(brr_old);
    puts_fed(" brr_new ");
    putu_fed(brr_new);
    puts_fed(" s0 ");
    putu_fed(s0);
    puts_fed(" n1 ");
    putu_fed(n1);
    puts_fed(" m ");
    putu_fed(m);
    puts_fed("\n");
    check(ok, "dma_across_switch", to->name);
    return brr_new;
}

/* --- I2C1 ----------------------------------------------------------------------------- */

static void i2c_measure(const struct clock_config *c, int on_sysclk) {
    const uint32_t timingr = on_sysclk ? I2C_TIMINGR(c->sysclk_hz / I2C_PRESCALED_HZ - 1u, 4, 2, 0x0F, 0x13)
                                       : I2C_TIMINGR_HSI_100K;
    I2C1_CR1 = 0;  /* TIMINGR only while PE=0 (26.7.5) */
    RCC_CFGR3 = (RCC_CFGR3 & ~RCC_CFGR3_I2C1SW) | (on_sysclk ? RCC_CFGR3_I2C1SW : 0);
    I2C1_TIMINGR = timingr;
    I2C1_CR1 = I2C_CR1_PE | I2C_CR1_ANFOFF;
    puts_fed(on_sysclk ? "i2c sysclk timingr " : "i2c hsi timingr ");
    puthex_fed(timingr);
    puts_fed(" ");
    uint8_t buf[I2C_READ_BYTES];
    marker(&kFed, '<');
    const int ok = i2c1_read(GYRO_ADDR, GYRO_OUT_X_L_AUTOINC, buf, I2C_READ_BYTES);
    marker(&kFed, '>');
    puts_fed("\n");
    check(ok, on_sysclk ? "i2c_read_on_sysclk" : "i2c_read_on_hsi", c->name);
}

/* --- USART2 --------------------------------------------------------------------------- */

enum { U2_PCLK = 0, U2_SYSCLK = 1, U2_HSI = 3 };  /* RCC_CFGR3.USART2SW */

static void usart2_measure(const struct clock_config *c, uint32_t sw) {
    const uint32_t clk = sw == U2_PCLK ? c->pclk_hz : sw == U2_SYSCLK ? c->sysclk_hz : HSI_HZ;
    USART2_CR1 = 0;
    RCC_CFGR3 = (RCC_CFGR3 & ~RCC_CFGR3_USART2SW_MASK) | (sw << RCC_CFGR3_USART2SW_SHIFT);
    const uint32_t brr = brr_for(clk);
    USART2_BRR = brr;
    USART2_CR1 = USART_CR1_TE | USART_CR1_UE;
    puts_fed(sw == U2_PCLK ? "usart2 pclk brr " : sw == U2_SYSCLK ? "usart2 sysclk brr " : "usart2 hsi brr ");
    putu_fed(brr);
    puts_fed(" ");
    marker(&kFed, '<');
    int ok = 1;
    for (unsigned i = 0; i < USART2_BYTES && ok; ++i) {
        ok = wait_reg(&kFed, &USART2_ISR, USART_ISR_TXE, USART_ISR_TXE, NO_TIMEOUT_MS);
        USART2_TDR = 'u';
    }
    ok = ok && wait_reg(&kFed, &USART2_ISR, USART_ISR_TC, USART_ISR_TC, NO_TIMEOUT_MS);
    USART1_TDR = '>';  /* the transmitter is idle: nothing was sent since '<' */
    puts_fed("\n");
    check(ok, "usart2_sent", c->name);
}

/* --- WWDG ----------------------------------------------------------------------------- */

static uint32_t wwdg_wdgtb(uint32_t pclk_hz) {
    uint32_t tb = 0;
    while (tb < 3u && pclk_hz / (4096u << tb) > WWDG_MIN_STEP_HZ) ++tb;
    return tb;
}

static void wwdg_configure(uint32_t tb) {
    WWDG_CFR = WWDG_CFR_W_MAX | (tb << WWDG_CFR_WDGTB_SHIFT) | WWDG_CFR_EWI;
}

static uint32_t ppre_slower(uint32_t hpre_ppre) {
    const uint32_t ppre = hpre_ppre & RCC_CFGR_PPRE_MASK;
    return ppre == 0 ? RCC_CFGR_PPRE_DIV2 : ppre + (1u << RCC_CFGR_PPRE_SHIFT);
}

/* From a refresh to EWIF; with `switch_ppre`, PPRE divided once more at counter 0x60. */
static void wwdg_measure(const struct clock_config *c, int switch_ppre) {
    const uint32_t tb = wwdg_wdgtb(c->pclk_hz);
    const uint32_t slower = ppre_slower(c->hpre_ppre);
    puts_fed(switch_ppre ? "wwdg_ppre wdgtb " : "wwdg wdgtb ");
    putu_fed(tb);
    if (switch_ppre) {
        puts_fed(" ppre_to ");
        putu_fed(slower >> RCC_CFGR_PPRE_SHIFT);
    }
    puts_fed(" ");
    uart_drain(&kFed);
    wwdg_configure(tb);
    WWDG_SR = 0;
    measuring = 1;
    WWDG_CR = WWDG_CR_WDGA | WWDG_REFRESH;
    USART1_TDR = '<';
    wwdg_running = 1;
    int ok = 1;
    if (switch_ppre) {
        /* Into the step after 0x60, so the switch falls inside a prescaler period: '|' ends
         * (TC) at the switch, which the checker reads from its virtual time. */
        ok = wait_reg(&kFed, &WWDG_CR, WWDG_CR_T_MASK, WWDG_SWITCH_AT, NO_TIMEOUT_MS);
        for (volatile uint32_t n = 0; n < WWDG_SWITCH_SPINS; ++n) {
        }
        USART1_TDR = '|';
        uart_drain(&kFed);
        RCC_CFGR = (RCC_CFGR & ~RCC_CFGR_PPRE_MASK) | slower;
    }
    ok = ok && wait_reg(&kFedLong, &WWDG_SR, WWDG_SR_EWIF, WWDG_SR_EWIF, NO_TIMEOUT_MS);
    RCC_CFGR = (RCC_CFGR & ~RCC_CFGR_PPRE_MASK) | (c->hpre_ppre & RCC_CFGR_PPRE_MASK);
    USART1_TDR = '>';
    measuring = 0;
    feed();
    WWDG_SR = 0;
    wwdg_configure(WWDG_SAFE_WDGTB);
    puts_fed("\n");
    check(ok, switch_ppre ? "wwdg_ewif_across_ppre" : "wwdg_ewif", c->name);
}

/* --- IWDG: one boot per configuration ------------------------------------------------- */

static void iwdg_boot(unsigned k) {
    const struct clock_config *c = &clock_walk[k], *next = &clock_walk[(k + 1) % CLOCK_WALK_LEN];
    const int switched = set_clock(&kFed, c, 1);
    const uint32_t brr = uart_set_baud(&kFed, c->pclk_hz);  /* before any output on the new clock */
    check(switched, "clock_switched", c->name);
    announce(&kFed, c, brr, ANNOUNCED);
    BOOT_STATE = BOOT_MAGIC | (k + 1u);
    puts_fed("iwdg pr 0 rlr ");
    putu_fed(IWDG_RLR_50MS);
    puts_fed(" ");
    IWDG_KR = IWDG_KEY_START;
    IWDG_KR = IWDG_KEY_ACCESS;
    IWDG_PR = IWDG_PR_DIV4;
    IWDG_RLR = IWDG_RLR_50MS;
    wait_reg(&kFed, &IWDG_SR, 0x7u, 0, NO_TIMEOUT_MS);  /* PVU, RVU, WVU: the values reached the LSI domain */
    marker(&kFed, '<');
    IWDG_KR = IWDG_KEY_RELOAD;
    /* RM0091 6.2.5, 25.3: a started IWDG forces the LSI on. */
    const uint32_t lsirdy = (RCC_CSR & RCC_CSR_LSIRDY) != 0;
    const int switched_next = set_clock(&kFed, next, 1);
    uart_set_baud(&kFed, next->pclk_hz);
    puts_fed("\niwdg_counting_on ");
    puts_fed(next->name);
    puts_fed(" lsirdy ");
    putu_fed(lsirdy);
    puts_fed("\n");
    check(switched_next, "clock_switched", next->name);
    for (;;) {  /* no refresh: the IWDG resets */
    }
}

static void walk(void) {
    uint32_t brr = 0;
    for (unsigned i = 0; i < CLOCK_WALK_LEN; ++i) {
        const struct clock_config *c = &clock_walk[i];
        if (i == 0) {
            const int switched = set_clock(&kFed, c, 1);
            brr = uart_set_baud(&kFed, c->pclk_hz);
            check(switched, "clock_switched", c->name);
        }
        announce(&kFed, c, brr, ANNOUNCED);
        dma_burst_line(c);
        i2c_measure(c, 0);
        i2c_measure(c, 1);
        usart2_measure(c, U2_PCLK);
        usart2_measure(c, U2_SYSCLK);
        usart2_measure(c, U2_HSI);
        wwdg_measure(c, 0);
        wwdg_measure(c, 1);
        if (i + 1 < CLOCK_WALK_LEN) brr = dma_across_switch(c, &clock_walk[i + 1], brr);
    }
}

int main(void) {
    FLASH_ACR = FLASH_ACR_LATENCY_1WS | FLASH_ACR_PRFTBE;
    RCC_CFGR3 &= ~RCC_CFGR3_USART1SW_MASK;
    uart_init(HSI_HZ);
    const uint32_t csr = RCC_CSR;
    RCC_CSR |= RCC_CSR_RMVF;
    const uint32_t state = BOOT_STATE;
    const unsigned boot = (csr & RCC_CSR_IWDGRSTF) && (state & ~BOOT_INDEX_MASK) == BOOT_MAGIC ? (state & BOOT_INDEX_MASK) : 0u;
    uart_puts("clock_walk2 boot ");
    uart_putu(boot);
    uart_puts(boot ? " after an IWDG reset\n" : "\n");
    if (csr & RCC_CSR_WWDGRSTF) {
        report(0, "no_wwdg_reset", "the WWDG reset the MCU: a wait went unfed");
        idle_forever();
    }
    if (boot < CLOCK_WALK_LEN) iwdg_boot(boot);
    BOOT_STATE = 0;
    for (unsigned i = 0; i < DMA_BURST; ++i) dma_burst[i] = 'D';
    for (unsigned i = 0; i < XDMA_BYTES; ++i) xdma_bytes[i] = 'S';
    RCC_AHBENR |= RCC_AHBENR_DMAEN;
    RCC_APB1ENR |= RCC_APB1ENR_WWDGEN | RCC_APB1ENR_USART2EN;
    i2c1_init();
    uart_puts("clock_walk2: DMA, I2C1, USART2 and WWDG on each clock, against virtual time\n");
    walk();
    puts_fed(failures ? "clock_walk2 failed\n" : "clock_walk2 done\n");
    /* The WWDG cannot be stopped (RM0091 25.3): SysTick feeds it while the core sleeps. */
    SYST_RVR = clock_walk[CLOCK_WALK_LEN - 1].hclk_hz / FEED_HZ - 1u;
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_CLKSOURCE | SYST_CSR_TICKINT | SYST_CSR_ENABLE;
    idle_forever();
}
