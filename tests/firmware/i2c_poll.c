/* SPDX-License-Identifier: MIT */
/* A flag-polling I2C read as HAL firmware does it (hal_lite.c: I2C_WaitOnFlagUntilTimeout
 * polling ISR's TXIS, TC, RXNE and STOPF with a SysTick timeout): the L3GD20's WHO_AM_I and
 * its six OUT registers read back to back for 2 s of virtual time at 400 kHz. Each pair must
 * succeed with WHO_AM_I 0xD4; the pairs' time on TIM2 (microseconds, independent of SysTick
 * and of the I2C model) must be what the bus takes: 121 SCL clocks a pair (two transfers, each
 * a START and address, the register, a repeated START and address, then 1 or 6 data bytes: 4
 * STARTs and 13 bytes of 9 clocks) at tSCL = tSYNC1 + tSYNC2 + (SCLL+1 + SCLH+1) tPRESC
 * (RM0091 26.4.9; TIMINGR 0x00310309 on the 8 MHz HSI: 14 x 125 ns) with each tSYNC 2 I2CCLK
 * cycles plus the analog filter's delay of up to 260 ns (DS9826): 2250-2770 ns, and up to 10 %
 * more for the STOPs and the instructions between transfers.
 * The speed benchmark's flag-polling row (bench/hil_bench.cpp). */
#include "hal_lite.h"

#define GYRO 0x6Bu
#define WHO_AM_I 0x0Fu
#define CTRL_REG1 0x20u
#define OUT_X_L 0x28u
#define AUTO_INCREMENT 0x80u
#define TIMEOUT_MS 25u

enum { kPollMs = 2000, kClocksPerPair = 121, kSclMinNs = 2250, kSclMaxNs = 2770 };

int main(void) {
    SystemClock_Config();
    HAL_InitTick();
    uart_init(SYSCLK_HZ);
    tim2_microseconds();
    HAL_I2C1_Init();
    HAL_Delay(10); /* sensor boot */
    const int configured = HAL_I2C_Mem_Write(GYRO, CTRL_REG1, 0x0F, TIMEOUT_MS); /* power on, X Y Z */
    uint32_t pairs = 0, failures = 0;
    const uint32_t tick0 = HAL_GetTick(), us0 = TIM2_CNT;
    while (HAL_GetTick() - tick0 < kPollMs) {
        uint8_t who = 0, out[6];
        if (HAL_I2C_Mem_Read(GYRO, WHO_AM_I, &who, 1, TIMEOUT_MS) && who == 0xD4 &&
            HAL_I2C_Mem_Read(GYRO, OUT_X_L | AUTO_INCREMENT, out, 6, TIMEOUT_MS))
            ++pairs;
        else
            ++failures;
    }
    const uint32_t us = TIM2_CNT - us0;
    const uint32_t ns_per_pair = pairs ? (uint32_t)((uint64_t)us * 1000u / pairs) : 0;
    uart_puts("pairs ");
    uart_putu(pairs);
    uart_puts(" failures ");
    uart_putu(failures);
    uart_puts(" ns_per_pair ");
    uart_putu(ns_per_pair);
    uart_puts("\n");
    const int bus_time = ns_per_pair >= kClocksPerPair * kSclMinNs && ns_per_pair <= kClocksPerPair * kSclMaxNs * 11u / 10u;
    report(configured && failures == 0 && bus_time, "i2c_poll_2s", "a read failed or a pair took other than the bus time");
    idle_forever();
}
