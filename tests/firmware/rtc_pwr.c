/* SPDX-License-Identifier: MIT */
/* PWR and the RTC (RM0091 sections 5 and 22) as a HAL user drives them, timed by TIM3 at
 * 8 MHz from HSI (a clock independent of the RTC's): DBP opens the backup domain (5.1.4),
 * the LSI clocks the RTC (RTCSEL, RTCEN), the calendar is set in init mode behind the WPR
 * keys with the LSI's prescalers 124/319 (40 kHz / 125 / 320 = 1 Hz), then one RTC second is
 * measured against TIM3, the calendar rolls over 28 February 2024 into the leap day, and
 * alarm A (date masked) raises EXTI line 17 and NVIC line 2 when the second it names begins.
 * The backup registers hold what is written; VREFINTRDY and the PVD at VDD 3.3 V read as
 * the datasheet says. */
#include "testlib.h"

#define PWR_CR REG32(0x40007000u)
#define PWR_CSR REG32(0x40007004u)
#define PWR_CR_DBP (1u << 8)
#define PWR_CR_PVDE (1u << 4)
#define PWR_CR_PLS(x) ((uint32_t)(x) << 5)
#define PWR_CSR_PVDO (1u << 2)
#define PWR_CSR_VREFINTRDY (1u << 3)
#define RCC_APB1ENR_PWREN (1u << 28)
#define RCC_CSR_LSION (1u << 0)
#define RCC_CSR_LSIRDY (1u << 1)
#define RCC_BDCR REG32(RCC_BASE + 0x20)
#define RCC_BDCR_RTCSEL_LSI (2u << 8)
#define RCC_BDCR_RTCEN (1u << 15)

#define RTC_BASE 0x40002800u
#define RTC_TR REG32(RTC_BASE + 0x00)
#define RTC_DR REG32(RTC_BASE + 0x04)
#define RTC_CR REG32(RTC_BASE + 0x08)
#define RTC_ISR REG32(RTC_BASE + 0x0C)
#define RTC_PRER REG32(RTC_BASE + 0x10)
#define RTC_ALRMAR REG32(RTC_BASE + 0x1C)
#define RTC_WPR REG32(RTC_BASE + 0x24)
#define RTC_SSR REG32(RTC_BASE + 0x28)
#define RTC_BKPR(n) REG32(RTC_BASE + 0x50 + 4 * (n))
#define RTC_ISR_RSF (1u << 5)
#define RTC_ISR_INITF (1u << 6)
#define RTC_ISR_INIT (1u << 7)
#define RTC_ISR_ALRAF (1u << 8)
#define RTC_CR_ALRAE (1u << 8)
#define RTC_CR_ALRAIE (1u << 12)
#define RTC_ALRMAR_MSK4 (1u << 31)

#define EXTI_IMR REG32(0x40010400u)
#define EXTI_RTSR REG32(0x40010408u)
#define EXTI_PR REG32(0x40010414u)
#define EXTI_LINE_RTC_ALARM (1u << 17)
#define NVIC_ISPR REG32(0xE000E200u)
#define NVIC_ICPR REG32(0xE000E280u)
#define RTC_IRQ 2u

#define TIM3_HZ 8000000u
#define SPINS 100000u

/* Elapsed TIM3 ticks, accumulated over the counter's 16-bit wraps (poll at least every 8 ms). */
static uint32_t last_cnt, elapsed;
static void tick(void) {
    const uint32_t c = TIM3_CNT;
    elapsed += (c - last_cnt) & 0xFFFFu;
    last_cnt = c;
}

static int wait_flag(volatile uint32_t *reg, uint32_t mask, uint32_t want) {
    for (uint32_t n = 0; n < SPINS; ++n)
        if ((*reg & mask) == want) return 1;
    return 0;
}

/* HAL_RTC_GetTime then HAL_RTC_GetDate: TR locks the shadow registers until DR is read. */
static uint32_t read_time(uint32_t *date) {
    (void)RTC_SSR;
    const uint32_t tr = RTC_TR;
    *date = RTC_DR;
    return tr;
}

static void print_value(const char *name, uint32_t v) {
    uart_puts(name);
    uart_puts(" ");
    uart_putu(v);
    uart_puts("\n");
}

int main(void) {
    tim3_free_running();
    uart_init(8000000u);

    /* HAL_PWR_EnableBkUpAccess, then the LSI and the RTC clock (HAL_RCCEx_PeriphCLKConfig). */
    RCC_APB1ENR |= RCC_APB1ENR_PWREN;
    PWR_CR |= PWR_CR_DBP;
    RCC_CSR |= RCC_CSR_LSION;
    int ok = wait_flag(&RCC_CSR, RCC_CSR_LSIRDY, RCC_CSR_LSIRDY);
    RCC_BDCR |= RCC_BDCR_RTCSEL_LSI;
    RCC_BDCR |= RCC_BDCR_RTCEN;
    report(ok && (RCC_BDCR & (3u << 8 | RCC_BDCR_RTCEN)) == (RCC_BDCR_RTCSEL_LSI | RCC_BDCR_RTCEN), "rtc_clock_lsi", "LSIRDY or BDCR");

    /* HAL_RTC_Init and HAL_RTC_SetTime/SetDate: 23:59:57, Wednesday 28 February 2024. */
    RTC_WPR = 0xCA;
    RTC_WPR = 0x53;
    RTC_ISR = 0xFFFFFFFFu;
    ok = wait_flag(&RTC_ISR, RTC_ISR_INITF, RTC_ISR_INITF);
    RTC_CR = 0;
    RTC_PRER = 319u;
    RTC_PRER |= 124u << 16;
    RTC_TR = 0x00235957u;
    RTC_DR = 0x00246228u;
    /* HAL_RTC_SetAlarm_IT: alarm A at 00:00:00 on any date, its EXTI line on a rising edge. */
    RTC_ALRMAR = RTC_ALRMAR_MSK4;
    RTC_CR = RTC_CR_ALRAE | RTC_CR_ALRAIE;
    EXTI_IMR |= EXTI_LINE_RTC_ALARM;
    EXTI_RTSR |= EXTI_LINE_RTC_ALARM;
    last_cnt = TIM3_CNT;
    elapsed = 0;
    RTC_ISR &= ~RTC_ISR_INIT;
    RTC_ISR &= 0xFFFFFF5Fu;  /* HAL_RTC_WaitForSynchro */
    ok = ok && wait_flag(&RTC_ISR, RTC_ISR_RSF, RTC_ISR_RSF);
    RTC_WPR = 0xFF;
    tick();
    report(ok && RTC_PRER == (124u << 16 | 319u), "rtc_init_mode", "INITF, RSF or PRER");

    /* One RTC second against TIM3: from the 23:59:58 edge to the 23:59:59 edge. */
    uint32_t date, start = 0, second = 0;
    int seen = 0;
    while (elapsed < 3u * TIM3_HZ && seen < 2) {
        const uint32_t tr = read_time(&date);
        tick();
        if (seen == 0 && tr == 0x00235958u) start = elapsed, seen = 1;
        else if (seen == 1 && tr == 0x00235959u) second = elapsed - start, seen = 2;
    }
    print_value("rtc_second_tim3_ticks", second);
    /* 40 kHz / 125 / 320 is 1 s: 8000000 ticks, to within the polling loop's few microseconds. */
    report(second > TIM3_HZ - 400u && second < TIM3_HZ + 400u, "rtc_second_on_lsi", "RTC second against TIM3");

    /* Alarm A: NVIC line 2 pending 3 s after the calendar restarted at 23:59:57. */
    uint32_t alarm_at = 0;
    while (elapsed < 5u * TIM3_HZ) {
        tick();
        if (NVIC_ISPR & (1u << RTC_IRQ)) {
            alarm_at = elapsed;
            break;
        }
    }
    print_value("rtc_alarm_tim3_ticks", alarm_at);
    report(alarm_at > 3u * TIM3_HZ - 8000u && alarm_at < 3u * TIM3_HZ + 8000u && (RTC_ISR & RTC_ISR_ALRAF) &&
               (EXTI_PR & EXTI_LINE_RTC_ALARM),
           "rtc_alarm_a_irq", "alarm A, EXTI line 17 or NVIC line 2");
    const uint32_t tr = read_time(&date);
    report(tr == 0x00000000u && date == 0x00248229u, "rtc_leap_day", "not Thursday 29 February 2024 00:00:00");
    RTC_ISR = (~(RTC_ISR_ALRAF | RTC_ISR_INIT) & 0xFFFFu) | (RTC_ISR & RTC_ISR_INIT);  /* __HAL_RTC_ALARM_CLEAR_FLAG */
    EXTI_PR = EXTI_LINE_RTC_ALARM;
    NVIC_ICPR = 1u << RTC_IRQ;
    report(!(RTC_ISR & RTC_ISR_ALRAF) && !(NVIC_ISPR & (1u << RTC_IRQ)), "rtc_alarm_cleared", "ALRAF or pending");

    /* The backup registers (not write-protected by WPR, only by DBP). */
    for (uint32_t i = 0; i < 5; ++i) RTC_BKPR(i) = 0xB0C0FFEEu + i;
    ok = 1;
    for (uint32_t i = 0; i < 5; ++i) ok = ok && RTC_BKPR(i) == 0xB0C0FFEEu + i;
    report(ok, "rtc_backup_registers", "BKPxR");

    /* PWR: the reference is ready; at VDD 3.3 V the PVD at its highest level (2.88 V) is not low. */
    PWR_CR |= PWR_CR_PVDE | PWR_CR_PLS(7);
    report((PWR_CSR & (PWR_CSR_VREFINTRDY | PWR_CSR_PVDO)) == PWR_CSR_VREFINTRDY, "pwr_vrefintrdy_pvd", "PWR_CSR");
    uart_puts("DONE\n");
    idle_forever();
}
