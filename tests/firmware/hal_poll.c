/* SPDX-License-Identifier: MIT */
/* A HAL-style image: the polling idioms of ST's STM32Cube HAL, written out in plain
 * register code. SystemClock_Config (HSI/2 x 12 = 48 MHz), a 1 kHz SysTick tick,
 * HAL_Delay that spins on the tick, HAL_I2C_Mem_Read that polls ISR flags with
 * tick-based timeouts. Every 5 ms it reads the L3GD20 and the LSM303DLHC
 * accelerometer and never sleeps: the polling-heavy end of the speed benchmark, and
 * a fidelity check that such code runs unmodified. The HAL idioms are hal_lite.c's.
 * RM0091 6 (RCC), 26.4.8 (I2C master), ARMv6-M ARM B3.3 (SysTick). */
#include "hal_lite.h"

#define GYRO 0x6Bu
#define ACCEL 0x19u
#define TIMEOUT_MS HAL_I2C_TIMEOUT_BUSY_MS

int main(void) {
    SystemClock_Config();
    HAL_InitTick();
    uart_init(SYSCLK_HZ);
    HAL_I2C1_Init();
    HAL_Delay(10); /* sensor boot */

    uint8_t who = 0;
    const int ok = HAL_I2C_Mem_Read(GYRO, 0x0F, &who, 1, TIMEOUT_MS) && who == 0xD4 &&
                   HAL_I2C_Mem_Write(GYRO, 0x20, 0x0F, TIMEOUT_MS) &&
                   HAL_I2C_Mem_Write(ACCEL, 0x20, 0x57, TIMEOUT_MS);
    report(ok, "hal_poll_init", "WHO_AM_I or configuration failed");
    uint32_t reads = 0, failures = 0;
    for (;;) {
        uint8_t g[6], a[6];
        if (HAL_I2C_Mem_Read(GYRO, 0x28 | 0x80, g, 6, TIMEOUT_MS) && HAL_I2C_Mem_Read(ACCEL, 0x28 | 0x80, a, 6, TIMEOUT_MS))
            ++reads;
        else ++failures;
        if (reads == 200u) report(failures == 0, "hal_poll_200_reads", "a read failed");
        HAL_Delay(4);
    }
}
