/* SPDX-License-Identifier: MIT */
/* The PLL changes how fast the timers count (RM0091 6.2.3, 6.4.2): USART1 runs from the
 * HSI (CFGR3.USART1SW = 11) whatever SYSCLK is, so four bytes at 115942 baud take the same
 * 345 us before and after the switch; TIM3 (PSC 0, from PCLK) counts them at 8 MHz on the
 * HSI and six times as many at 48 MHz on the PLL (HSI/2 x 12). */
#include "testlib.h"

#define RCC_CFGR3 REG32(RCC_BASE + 0x30)
#define FLASH_ACR REG32(0x40022000u)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_CFGR_PLLMUL12 (10u << 18) /* PLLSRC 00: HSI/2 */
#define RCC_CFGR_SW_PLL 2u
#define RCC_CFGR_SWS_PLL (2u << 2)

int main(void) {
    RCC_CFGR3 = (RCC_CFGR3 & ~3u) | 3u; /* USART1 from HSI */
    uart_init(8000000u);
    tim3_free_running(); /* 8 MHz: one PCLK cycle a tick */
    const uint32_t hsi = uart_send_ticks(4, '-');
    FLASH_ACR = 0x11u; /* prefetch, one wait state above 24 MHz (RM0091 3.5.1) */
    RCC_CFGR = RCC_CFGR_PLLMUL12;
    RCC_CR |= RCC_CR_PLLON;
    for (uint32_t n = 0; n < 100000u && !(RCC_CR & RCC_CR_PLLRDY); ++n) {
    }
    RCC_CFGR = RCC_CFGR_PLLMUL12 | RCC_CFGR_SW_PLL;
    for (uint32_t n = 0; n < 100000u && (RCC_CFGR & (3u << 2)) != RCC_CFGR_SWS_PLL; ++n) {
    }
    const int on_pll = (RCC_CFGR & (3u << 2)) == RCC_CFGR_SWS_PLL;
    report(on_pll, "pll_sysclk_switched", "SWS never showed the PLL");
    const uint32_t pll = uart_send_ticks(4, '-');
    uart_puts("TIM3 ticks for 4 bytes: HSI ");
    uart_putu(hsi);
    uart_puts(", PLL ");
    uart_putu(pll);
    uart_puts("\n");
    const uint32_t ratio_x100 = hsi ? pll * 100u / hsi : 0;
    report(hsi >= 2700 && hsi <= 2800, "timer_counts_8mhz_on_hsi", "not 8 MHz");
    report(ratio_x100 >= 595 && ratio_x100 <= 605, "timer_counts_six_times_faster_on_the_pll", "not 6x");
    idle_forever();
}
