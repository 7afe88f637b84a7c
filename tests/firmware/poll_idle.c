/* SPDX-License-Identifier: MIT */
/* A firmware polling a register that never changes, in a loop whose iteration changes no
 * register and stores nothing: `while (ticks < 2000) { if (REG & BIT) ++seen; }` for 2 s of
 * virtual time on the HAL's 1 kHz SysTick (hal_lite.c), the ticks then checked against TIM2
 * counting microseconds. Built twice (tests/firmware/CMakeLists.txt):
 *   POLLED=1 (poll_idle_gpio): GPIOC_IDR bit 13, an input with its pull-down that the board
 *            leaves unconnected (modelled; RM0091 8.4.5);
 *   POLLED=2 (poll_idle_usb): USB_ISTR.RESET (RM0091 30.6.2; USB stays unmodelled on the bench).
 * Same loop shape, so the speed benchmark compares polling a modelled register with polling
 * an unmodelled one (bench/hil_bench.cpp). */
#include "hal_lite.h"

#if POLLED == 1
#define GPIOC_BASE 0x48000800u
#define RCC_AHBENR_IOPCEN (1u << 19)
#define GPIO_PUPDR(b) REG32((b) + 0x0C)
#define POLLED_REG REG32(GPIOC_BASE + 0x10)
#define POLLED_BIT (1u << 13)
#define POLLED_NAME "poll_idle_gpio_2s"
#elif POLLED == 2
#define POLLED_REG REG32(0x40005C44u)
#define POLLED_BIT (1u << 10)
#define POLLED_NAME "poll_idle_usb_2s"
#else
#error "POLLED: 1 (GPIOC_IDR) or 2 (USB_ISTR)"
#endif

enum { kPollMs = 2000, kToleranceUs = 20 };

int main(void) {
    SystemClock_Config();
    HAL_InitTick();
    uart_init(SYSCLK_HZ);
    tim2_microseconds();
#if POLLED == 1
    RCC_AHBENR |= RCC_AHBENR_IOPCEN;
    GPIO_MODER(GPIOC_BASE) &= ~(3u << 26);                                        /* PC13 input */
    GPIO_PUPDR(GPIOC_BASE) = (GPIO_PUPDR(GPIOC_BASE) & ~(3u << 26)) | (2u << 26); /* pull-down */
#endif
    const uint32_t edge = HAL_GetTick();
    while (HAL_GetTick() == edge) {
    }
    const uint32_t tick0 = HAL_GetTick(), us0 = TIM2_CNT;
    uint32_t seen = 0;
    while (HAL_GetTick() - tick0 < kPollMs) {
        if (POLLED_REG & POLLED_BIT) ++seen;
    }
    const uint32_t us = TIM2_CNT - us0;
    uart_puts("tim2_us ");
    uart_putu(us);
    uart_puts(" seen ");
    uart_putu(seen);
    uart_puts("\n");
    const int on_time = us + kToleranceUs >= kPollMs * 1000u && us <= kPollMs * 1000u + kToleranceUs;
    report(seen == 0 && on_time, POLLED_NAME, "the bit read as set, or the ticks' time on TIM2 off");
    idle_forever();
}
