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
#define USART1_ISR REG32(0x4001381Cu)
#define USART1_ICR REG32(0x40013820u)
#define USART1_TDR REG32(0x40013828u)
#define USART_ISR_TC (1u << 6)
#define USART_ISR_TXE (1u << 7)

static int wait_flag(uint32_t flag) {
    for (uint32_t n = 0; n < 1000000u; ++n)
        if (USART1_ISR & flag) return 1;
    return 0;
}

/* TIM3 ticks while four bytes go out on the HSI-clocked USART1. */
static uint32_t ticks_for_four_bytes(void) {
    wait_flag(USART_ISR_TC);
    USART1_ICR = USART_ISR_TC;
    const uint32_t t0 = TIM3_CNT;
    for (int i = 0; i < 4; ++i) {
        wait_flag(USART_ISR_TXE);
        USART1_TDR = '-';
    }
    wait_flag(USART_ISR_TC);
    return (TIM3_CNT - t0) & 0xFFFFu;
}

int main(void) {
    RCC_CFGR3 = (RCC_CFGR3 & ~3u) | 3u; /* USART1 from HSI */
    uart_init(8000000u);
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN;
    TIM3_PSC = 0;
    TIM3_ARR = 0xFFFF;
    TIM3_EGR = TIM_EGR_UG;
    TIM3_CR1 = TIM_CR1_CEN;
    const uint32_t hsi = ticks_for_four_bytes();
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
    const uint32_t pll = ticks_for_four_bytes();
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
