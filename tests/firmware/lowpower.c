/* SPDX-License-Identifier: MIT */
/* The low-power modes (RM0091 5.3, tables 16-19; PM0215 SCB_SCR) as a HAL user enters them.
 * USART1 reports on HSI (CFGR3.USART1SW), so it runs from 8 MHz before and after Stop.
 *
 * First boot (PWR_CSR.SBF = 0):
 *  (a) SYSCLK on the 48 MHz PLL, TIM2 free-running on it, SysTick at 1 ms; the RTC on the LSI
 *      (1 Hz calendar, 320 Hz sub-seconds) with its wakeup timer every 100 ms (EXTI line 20,
 *      NVIC line 2). Stop (SLEEPDEEP, PDDS = 0) until the wakeup interrupt: the RTC measures
 *      the time slept (SysTick would have woken the core within 1 ms had it run on), SYSCLK
 *      is HSI after it, and over the next full wakeup period (100 ms of LSI time) SysTick
 *      reprogrammed for 8 MHz counts 100 ms and TIM2 800000 ticks: 8 MHz against the LSI.
 *  (b) TIM2 counted (almost) nothing while in Stop: a few instructions' worth, not 100 ms.
 *  (c) A marker in SRAM, WUF cleared (the RTC wakeup set it), EWUP1 (PA0), Standby. The case
 *      raises PA0 at 0.6 s.
 * Second boot (SBF = 1, the power reset of the wake-up from Standby):
 *  (c) SBF and WUF read 1, the marker is gone, the RTC calendar ran on.
 *  (d) Sleep-on-exit: main sets SCR.SLEEPONEXIT and sleeps in WFI; TIM3's 1 kHz update
 *      interrupt does the work; after ten, main's loop body has run zero times. */
#include "testlib.h"

#define RCC_CFGR3 REG32(RCC_BASE + 0x30)
#define RCC_BDCR REG32(RCC_BASE + 0x20)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_CFGR_PLLMUL12 (10u << 18) /* PLLSRC 00: HSI/2 */
#define RCC_CFGR_SW_PLL 2u
#define RCC_CFGR_SWS_MASK (3u << 2)
#define RCC_CFGR_SWS_PLL (2u << 2)
#define RCC_APB1ENR_PWREN (1u << 28)
#define RCC_CSR_LSION (1u << 0)
#define RCC_CSR_LSIRDY (1u << 1)
#define RCC_BDCR_RTCSEL_LSI (2u << 8)
#define RCC_BDCR_RTCEN (1u << 15)
#define FLASH_ACR REG32(0x40022000u)

#define PWR_CR REG32(0x40007000u)
#define PWR_CSR REG32(0x40007004u)
#define PWR_CR_PDDS (1u << 1)
#define PWR_CR_CWUF (1u << 2)
#define PWR_CR_CSBF (1u << 3)
#define PWR_CR_DBP (1u << 8)
#define PWR_CSR_WUF (1u << 0)
#define PWR_CSR_SBF (1u << 1)
#define PWR_CSR_EWUP1 (1u << 8)

#define RTC_BASE 0x40002800u
#define RTC_TR REG32(RTC_BASE + 0x00)
#define RTC_DR REG32(RTC_BASE + 0x04)
#define RTC_CR REG32(RTC_BASE + 0x08)
#define RTC_ISR REG32(RTC_BASE + 0x0C)
#define RTC_PRER REG32(RTC_BASE + 0x10)
#define RTC_WUTR REG32(RTC_BASE + 0x14)
#define RTC_WPR REG32(RTC_BASE + 0x24)
#define RTC_SSR REG32(RTC_BASE + 0x28)
#define RTC_ISR_WUTWF (1u << 2)
#define RTC_ISR_INITS (1u << 4)
#define RTC_ISR_RSF (1u << 5)
#define RTC_ISR_INITF (1u << 6)
#define RTC_ISR_INIT (1u << 7)
#define RTC_ISR_WUTF (1u << 10)
#define RTC_CR_WUTE (1u << 10)
#define RTC_CR_WUTIE (1u << 14)

#define EXTI_IMR REG32(0x40010400u)
#define EXTI_RTSR REG32(0x40010408u)
#define EXTI_PR REG32(0x40010414u)
#define EXTI_LINE_RTC_WAKEUP (1u << 20)
#define NVIC_ISER REG32(0xE000E100u)
#define NVIC_ICER REG32(0xE000E180u)
#define RTC_IRQ 2u
#define TIM3_IRQ 16u
#define SCB_SCR REG32(0xE000ED10u)
#define SCB_SCR_SLEEPONEXIT (1u << 1)
#define SCB_SCR_SLEEPDEEP (1u << 2)
#define TIM_DIER_UIE (1u << 0)

#define SRAM_MARKER ((volatile uint32_t *)0x20002000u) /* above .bss, below the stack */
#define MARKER_WORDS 16u
#define MARKER(i) (0x5AA5C33Cu ^ (i) * 0x01010101u)
#define SPINS 200000u
#define SUBSECOND_HZ 320u /* LSI 40 kHz / (PREDIV_A 124 + 1) */

static volatile uint32_t systicks, rtc_wakeups, tim2_at_wakeup[4], systicks_at_wakeup[4], tim3_updates, main_loop_runs;

void SysTick_Handler(void) { ++systicks; }

void RTC_IRQHandler(void) {
    const uint32_t n = rtc_wakeups;
    if (n < 4) {
        tim2_at_wakeup[n] = TIM2_CNT;
        systicks_at_wakeup[n] = systicks;
    }
    rtc_wakeups = n + 1;
    RTC_ISR = ~(RTC_ISR_WUTF | RTC_ISR_INIT) & 0xFFFFu; /* rc_w0; not write-protected (22.4.7) */
    EXTI_PR = EXTI_LINE_RTC_WAKEUP;
}

static void finish_uart(void) { uart_wait(USART_ISR_TC); }

void TIM3_IRQHandler(void) {
    TIM3_SR = ~TIM_SR_UIF;
    if (++tim3_updates == 10u) {
        uart_puts("sleep_on_exit updates 10 main_loop_runs ");
        uart_putu(main_loop_runs);
        uart_puts("\n");
        report(main_loop_runs == 0, "sleep_on_exit", "main's loop ran after a WFI");
        uart_puts("DONE\n");
        finish_uart();
        TIM3_CR1 = 0; /* no more work: the core sleeps on for good */
    }
}

static int wait_flag(volatile uint32_t *reg, uint32_t mask, uint32_t want) {
    for (uint32_t n = 0; n < SPINS; ++n)
        if ((*reg & mask) == want) return 1;
    return 0;
}

static void print_value(const char *name, uint32_t v) {
    uart_puts(name);
    uart_puts(" ");
    uart_putu(v);
    uart_puts("\n");
}

/* The calendar in 1/320 s since midnight: SSR, then TR and DR (HAL_RTC_GetTime, GetDate). */
static uint32_t rtc_now(void) {
    const uint32_t ssr = RTC_SSR, tr = RTC_TR;
    (void)RTC_DR;
    const uint32_t s = ((tr >> 20) & 3u) * 36000u + ((tr >> 16) & 15u) * 3600u + ((tr >> 12) & 7u) * 600u +
                       ((tr >> 8) & 15u) * 60u + ((tr >> 4) & 7u) * 10u + (tr & 15u);
    return s * SUBSECOND_HZ + (SUBSECOND_HZ - 1u - ssr);
}

/* RM0091 22.4.x: after a wake-up from a low-power mode the shadow registers are stale until
 * RSF is set again. */
static int rtc_resync(void) {
    RTC_WPR = 0xCA;
    RTC_WPR = 0x53;
    RTC_ISR &= ~(RTC_ISR_RSF | RTC_ISR_INIT) & 0xFFFFu;
    const int ok = wait_flag(&RTC_ISR, RTC_ISR_RSF, RTC_ISR_RSF);
    RTC_WPR = 0xFF;
    return ok;
}

static void rtc_start(void) {
    RCC_CSR |= RCC_CSR_LSION;
    wait_flag(&RCC_CSR, RCC_CSR_LSIRDY, RCC_CSR_LSIRDY);
    RCC_BDCR |= RCC_BDCR_RTCSEL_LSI;
    RCC_BDCR |= RCC_BDCR_RTCEN;
    RTC_WPR = 0xCA;
    RTC_WPR = 0x53;
    RTC_ISR = 0xFFFFFFFFu;
    wait_flag(&RTC_ISR, RTC_ISR_INITF, RTC_ISR_INITF);
    RTC_PRER = 319u;
    RTC_PRER |= 124u << 16;
    RTC_TR = 0x00120000u; /* 12:00:00 */
    RTC_DR = 0x00246228u;
    RTC_ISR &= ~RTC_ISR_INIT & 0xFFFFu;
    /* HAL_RTCEx_SetWakeUpTimer_IT: WUTE off, WUTWF, WUTR, then WUTE with WUTIE, RTCCLK/16. */
    RTC_CR &= ~RTC_CR_WUTE;
    wait_flag(&RTC_ISR, RTC_ISR_WUTWF, RTC_ISR_WUTWF);
    RTC_WUTR = 249u; /* (249 + 1) x 16 / 40 kHz = 100 ms */
    EXTI_IMR |= EXTI_LINE_RTC_WAKEUP;
    EXTI_RTSR |= EXTI_LINE_RTC_WAKEUP;
    NVIC_ISER = 1u << RTC_IRQ;
    RTC_CR |= RTC_CR_WUTE | RTC_CR_WUTIE;
    RTC_WPR = 0xFF;
}

static void first_boot(void) {
    uart_puts("lowpower first boot\n");
    /* (a) 48 MHz from the PLL (HSI/2 x 12), one flash wait state (RM0091 3.5.1). */
    FLASH_ACR = 0x11u;
    RCC_CFGR = RCC_CFGR_PLLMUL12;
    RCC_CR |= RCC_CR_PLLON;
    int ok = wait_flag(&RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY);
    RCC_CFGR = RCC_CFGR_PLLMUL12 | RCC_CFGR_SW_PLL;
    ok = ok && wait_flag(&RCC_CFGR, RCC_CFGR_SWS_MASK, RCC_CFGR_SWS_PLL);
    report(ok, "sysclk_pll_48mhz", "the PLL never clocked SYSCLK");
    RCC_APB1ENR |= RCC_APB1ENR_TIM2EN;
    TIM2_PSC = 0;
    TIM2_ARR = 0xFFFFFFFFu;
    TIM2_EGR = TIM_EGR_UG;
    TIM2_CR1 = TIM_CR1_CEN;
    SYST_RVR = 47999u; /* 1 ms at 48 MHz */
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    rtc_start();
    rtc_resync();

    /* Stop with the regulator on (PDDS = 0, LPDS = 0), entered by WFI with SLEEPDEEP. */
    finish_uart();
    PWR_CR = PWR_CR_DBP;
    SCB_SCR = SCB_SCR_SLEEPDEEP;
    const uint32_t wakeups = rtc_wakeups, rtc_before = rtc_now(), tim2_before = TIM2_CNT;
    __asm volatile("wfi");
    SCB_SCR = 0;
    const uint32_t tim2_in_stop = tim2_at_wakeup[0] - tim2_before;
    const int woke_by_rtc = rtc_wakeups == wakeups + 1;
    ok = rtc_resync();
    const uint32_t slept_ms = (rtc_now() - rtc_before) * 1000u / SUBSECOND_HZ;
    const uint32_t cfgr = RCC_CFGR, cr = RCC_CR;
    print_value("stop_slept_rtc_ms", slept_ms);
    report(woke_by_rtc && ok && slept_ms >= 90u && slept_ms <= 103u, "stop_until_rtc_wakeup", "not the 100 ms wakeup period");
    report((cfgr & (RCC_CFGR_SWS_MASK | 3u)) == 0 && !(cr & RCC_CR_PLLON), "stop_exit_on_hsi", "SYSCLK is not HSI, or the PLL is on");
    report((PWR_CSR & PWR_CSR_WUF) != 0, "wuf_after_rtc_wakeup", "WUF clear");
    /* (b) TIM2 stood still in Stop: it counted the instructions around the WFI only. */
    print_value("tim2_ticks_across_stop", tim2_in_stop);
    report(tim2_in_stop < 1000u, "tim2_frozen_in_stop", "TIM2 counted while the clocks were stopped");

    /* 8 MHz after the wake-up against one LSI period of the wakeup timer: SysTick at 1 ms
     * (RVR for 8 MHz) counts 100, TIM2 800000 ticks. */
    SYST_RVR = 7999u;
    SYST_CVR = 0;
    for (uint32_t n = 0; n < 1000u && rtc_wakeups < 3u; ++n) __asm volatile("wfi");
    const uint32_t ms = systicks_at_wakeup[2] - systicks_at_wakeup[1], ticks = tim2_at_wakeup[2] - tim2_at_wakeup[1];
    print_value("systick_ms_per_rtc_period", ms);
    print_value("tim2_ticks_per_rtc_period", ticks);
    report(rtc_wakeups >= 3u && ms == 100u, "systick_on_hsi_after_stop", "SysTick not at 1 ms from 8 MHz");
    report(ticks > 800000u - 200u && ticks < 800000u + 200u, "tim2_on_hsi_after_stop", "TIM2 not at 8 MHz");

    /* (c) Standby (PDDS) with the wakeup timer off, WUF cleared first (table 19), WKUP1 on. */
    SYST_CSR = 0;
    RTC_WPR = 0xCA;
    RTC_WPR = 0x53;
    RTC_CR &= ~(RTC_CR_WUTE | RTC_CR_WUTIE);
    RTC_WPR = 0xFF;
    RTC_ISR = ~(RTC_ISR_WUTF | RTC_ISR_INIT) & 0xFFFFu;
    EXTI_PR = EXTI_LINE_RTC_WAKEUP;
    for (uint32_t i = 0; i < MARKER_WORDS; ++i) SRAM_MARKER[i] = MARKER(i);
    PWR_CSR |= PWR_CSR_EWUP1;
    PWR_CR = PWR_CR_DBP | PWR_CR_PDDS | PWR_CR_CWUF;
    uart_puts("standby_enter\n");
    finish_uart();
    SCB_SCR = SCB_SCR_SLEEPDEEP;
    __asm volatile("wfi");
    report(0, "standby_entered", "WFI returned: the core did not enter Standby");
}

static void after_standby(void) {
    uart_puts("lowpower boot after standby\n");
    const uint32_t csr = PWR_CSR;
    report((csr & PWR_CSR_SBF) != 0, "standby_sbf", "SBF clear after the wake-up");
    report((csr & PWR_CSR_WUF) != 0 && (csr & PWR_CSR_EWUP1), "standby_wuf_wkup1", "WUF or EWUP1 clear");
    uint32_t kept = 0;
    for (uint32_t i = 0; i < MARKER_WORDS; ++i) kept += SRAM_MARKER[i] == MARKER(i);
    print_value("sram_marker_words_kept", kept);
    report(kept == 0, "standby_sram_lost", "SRAM kept its content through Standby");
    PWR_CR = PWR_CR_DBP | PWR_CR_CSBF | PWR_CR_CWUF;
    report((PWR_CSR & (PWR_CSR_SBF | PWR_CSR_WUF)) == 0, "csbf_cwuf", "SBF or WUF still set");
    /* RCC_CSR.LSION is reset by the system reset (RM0091 6.4.10): the RTC on the LSI counts
     * again once the LSI runs again. */
    RCC_CSR |= RCC_CSR_LSION;
    wait_flag(&RCC_CSR, RCC_CSR_LSIRDY, RCC_CSR_LSIRDY);
    const int synced = rtc_resync();
    report(synced && (RTC_ISR & RTC_ISR_INITS) && rtc_now() > 12u * 3600u * SUBSECOND_HZ, "rtc_ran_through_standby",
           "the backup domain's calendar was lost");

    /* (d) Sleep-on-exit: TIM3's update at 1 kHz (8 MHz / 8 / 1000) does the work. */
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN;
    TIM3_PSC = 7u;
    TIM3_ARR = 999u;
    TIM3_EGR = TIM_EGR_UG;
    TIM3_SR = 0;
    TIM3_DIER = TIM_DIER_UIE;
    NVIC_ISER = 1u << TIM3_IRQ;
    finish_uart();
    SCB_SCR = SCB_SCR_SLEEPONEXIT;
    TIM3_CR1 = TIM_CR1_CEN;
    for (;;) {
        __asm volatile("wfi");
        ++main_loop_runs;
    }
}

int main(void) {
    RCC_CFGR3 = (RCC_CFGR3 & ~3u) | 3u; /* USART1 from HSI: 115200 baud before and after Stop */
    uart_init(8000000u);
    RCC_APB1ENR |= RCC_APB1ENR_PWREN;
    PWR_CR = PWR_CR_DBP;
    if (PWR_CSR & PWR_CSR_SBF) after_standby();
    else first_boot();
    return 0;
}
