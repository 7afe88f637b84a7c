/* SPDX-License-Identifier: MIT */
/* The polling idioms of ST's STM32Cube HAL for the STM32F0 (stm32f0xx_hal.c, stm32f0xx_hal_i2c.c),
 * written out in plain register code for the test images that poll as HAL firmware does:
 * SystemClock_Config (HSI/2 x 12 = 48 MHz), HAL_InitTick (a 1 kHz SysTick whose handler
 * increments the volatile uwTick), HAL_GetTick, HAL_Delay, I2C_WaitOnFlagUntilTimeout and
 * HAL_I2C_Mem_Read/Write on I2C1 (PB6/PB7, 400 kHz), and TIM2 counting microseconds as a
 * clock independent of SysTick. RM0091 6 (RCC), 18.4 (TIM2), 26.4.8 (I2C master), ARMv6-M
 * ARM B3.3 (SysTick). */
#ifndef HAL_LITE_H
#define HAL_LITE_H
#include "testlib.h"

#define SYSCLK_HZ 48000000u
#define HAL_I2C_TIMEOUT_BUSY_MS 25u /* HAL's I2C_TIMEOUT_BUSY */

extern volatile uint32_t uwTick;
/* 48 MHz from the PLL on HSI/2, one flash wait state; each ready wait bounded by RCC's own
 * start-up (the model raises PLLRDY and SWS, nothing else ends them, as on the chip). */
void SystemClock_Config(void);
/* SysTick at 1 kHz on the 48 MHz core clock, its interrupt incrementing uwTick. */
void HAL_InitTick(void);
uint32_t HAL_GetTick(void);
/* ST's HAL_Delay: at least `delay` ms, one tick added (uwTickFreq), spinning on uwTick. */
void HAL_Delay(uint32_t delay);
/* TIM2 counting microseconds from 0 (PSC 47 on the 48 MHz PCLK, 32-bit). */
void tim2_microseconds(void);

/* I2C1 master on PB6/PB7 (AF1, open drain), 400 kHz (TIMINGR from RM0091 table 83, 8 MHz HSI). */
void HAL_I2C1_Init(void);
/* ST's I2C_WaitOnFlagUntilTimeout: waits while ISR's `flag` reads `status` (0 or 1); 0 on
 * NACKF (I2C_IsErrorOccurred in the TXIS, RXNE and STOPF waits) or once more than
 * `timeout_ms` ticks have passed since `tickstart`, else 1. */
int I2C_WaitOnFlagUntilTimeout(uint32_t flag, uint32_t status, uint32_t timeout_ms, uint32_t tickstart);
/* HAL_I2C_Mem_Read/Write with an 8-bit register address; 1 on success, 0 on a NACK or a timeout. */
int HAL_I2C_Mem_Read(uint8_t addr, uint8_t mem, uint8_t *buf, uint32_t n, uint32_t timeout_ms);
int HAL_I2C_Mem_Write(uint8_t addr, uint8_t mem, uint8_t value, uint32_t timeout_ms);
#endif
