/* SPDX-License-Identifier: MIT */
/* HAL_Delay as ST's HAL writes it (hal_lite.c): a 1 kHz SysTick whose handler increments
 * the volatile uwTick, and `while ((HAL_GetTick() - tickstart) < wait) {}`. The image spends
 * 2 s of virtual time in 20 HAL_Delay(99) calls (each 100 ticks: the HAL adds one), then
 * checks the ticks against TIM2 counting microseconds, a clock the SysTick does not drive:
 * 2000 ticks, and 2 s on TIM2 within 20 us (the instructions between a tick and the reads).
 * The speed benchmark's SysTick polling row (bench/hil_bench.cpp). */
#include "hal_lite.h"

enum { kDelays = 20, kDelayMs = 99, kTicks = kDelays * (kDelayMs + 1), kToleranceUs = 20 };

int main(void) {
    SystemClock_Config();
    HAL_InitTick();
    uart_init(SYSCLK_HZ);
    tim2_microseconds();
    const uint32_t edge = HAL_GetTick();
    while (HAL_GetTick() == edge) { /* start just after a tick, as the delays end */
    }
    const uint32_t tick0 = HAL_GetTick(), us0 = TIM2_CNT;
    for (int i = 0; i < kDelays; ++i) HAL_Delay(kDelayMs);
    const uint32_t ticks = HAL_GetTick() - tick0, us = TIM2_CNT - us0;
    uart_puts("ticks ");
    uart_putu(ticks);
    uart_puts(" tim2_us ");
    uart_putu(us);
    uart_puts("\n");
    const uint32_t want_us = kTicks * 1000u;
    const int on_time = us + kToleranceUs >= want_us && us <= want_us + kToleranceUs;
    report(ticks == kTicks && on_time, "hal_delay_2s", "SysTick ticks or their time on TIM2 off");
    idle_forever();
}
