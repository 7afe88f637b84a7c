/* SPDX-License-Identifier: MIT */
/* ST's HAL polling idioms (hal_lite.h), each written as the HAL writes it. */
#include "hal_lite.h"

#define FLASH_ACR REG32(0x40022000u)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_CFGR_SW_PLL 2u
#define RCC_CFGR_SWS_MASK (3u << 2)
#define RCC_CFGR_PLLMUL12 (10u << 18)
#define CLOCK_SPINS 100000u /* RCC's PLL lock is 200 us at most (DS9826 table 41): far fewer */

volatile uint32_t uwTick;
void SysTick_Handler(void) { ++uwTick; }  /* HAL_IncTick */
uint32_t HAL_GetTick(void) { return uwTick; }

void HAL_Delay(uint32_t delay) {
    const uint32_t tickstart = HAL_GetTick();
    uint32_t wait = delay;
    if (wait < 0xFFFFFFFFu) wait += 1u; /* uwTickFreq: guarantees the minimum wait */
    while ((HAL_GetTick() - tickstart) < wait) {
    }
}

void SystemClock_Config(void) {
    FLASH_ACR = 0x11u;            /* prefetch, one wait state (RM0091 3.5.1) */
    RCC_CFGR = RCC_CFGR_PLLMUL12; /* PLL source HSI/2 */
    RCC_CR |= RCC_CR_PLLON;
    for (uint32_t n = 0; !(RCC_CR & RCC_CR_PLLRDY) && n < CLOCK_SPINS; ++n) {
    }
    RCC_CFGR = RCC_CFGR_PLLMUL12 | RCC_CFGR_SW_PLL;
    for (uint32_t n = 0; (RCC_CFGR & RCC_CFGR_SWS_MASK) != (RCC_CFGR_SW_PLL << 2) && n < CLOCK_SPINS; ++n) {
    }
}

void HAL_InitTick(void) {
    SYST_RVR = SYSCLK_HZ / 1000u - 1u;
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
}

void tim2_microseconds(void) {
    RCC_APB1ENR |= RCC_APB1ENR_TIM2EN;
    TIM2_PSC = SYSCLK_HZ / 1000000u - 1u;
    TIM2_ARR = 0xFFFFFFFFu;
    TIM2_EGR = TIM_EGR_UG; /* load the prescaler now (RM0091 18.3.1) */
    TIM2_CR1 = TIM_CR1_CEN;
}

void HAL_I2C1_Init(void) {
    RCC_AHBENR |= RCC_AHBENR_IOPBEN;
    RCC_APB1ENR |= RCC_APB1ENR_I2C1EN;
    GPIO_MODER(GPIOB_BASE) = (GPIO_MODER(GPIOB_BASE) & ~(0xFu << 12)) | (0xAu << 12); /* PB6, PB7 alternate */
    GPIO_OTYPER(GPIOB_BASE) |= (1u << 6) | (1u << 7);                                 /* open drain */
    GPIO_AFRL(GPIOB_BASE) = (GPIO_AFRL(GPIOB_BASE) & ~(0xFFu << 24)) | (0x11u << 24);  /* AF1: I2C1 */
    I2C1_TIMINGR = 0x00310309u; /* 400 kHz from the 8 MHz HSI I2C clock (RM0091 table 83) */
    I2C1_CR1 = 1u;              /* PE */
}

int I2C_WaitOnFlagUntilTimeout(uint32_t flag, uint32_t status, uint32_t timeout_ms, uint32_t tickstart) {
    while (((I2C1_ISR & flag) ? 1u : 0u) == status) {
        if (I2C1_ISR & I2C_ISR_NACKF) return 0;
        if ((HAL_GetTick() - tickstart) > timeout_ms) return 0;
    }
    return 1;
}

/* The end of a transfer: STOPF, cleared, and CR2 reset (I2C_RESET_CR2). */
static int i2c_stop(uint32_t timeout_ms, uint32_t tickstart) {
    if (!I2C_WaitOnFlagUntilTimeout(I2C_ISR_STOPF, 0, timeout_ms, tickstart)) return 0;
    I2C1_ICR = I2C_ISR_STOPF;
    I2C1_CR2 = 0;
    return 1;
}

int HAL_I2C_Mem_Write(uint8_t addr, uint8_t mem, uint8_t value, uint32_t timeout_ms) {
    const uint32_t tickstart = HAL_GetTick();
    if (!I2C_WaitOnFlagUntilTimeout(I2C_ISR_BUSY, 1, HAL_I2C_TIMEOUT_BUSY_MS, tickstart)) return 0;
    I2C1_CR2 = ((uint32_t)addr << 1) | (2u << 16) | I2C_CR2_AUTOEND | I2C_CR2_START;
    if (!I2C_WaitOnFlagUntilTimeout(I2C_ISR_TXIS, 0, timeout_ms, tickstart)) return 0;
    I2C1_TXDR = mem;
    if (!I2C_WaitOnFlagUntilTimeout(I2C_ISR_TXIS, 0, timeout_ms, tickstart)) return 0;
    I2C1_TXDR = value;
    return i2c_stop(timeout_ms, tickstart);
}

int HAL_I2C_Mem_Read(uint8_t addr, uint8_t mem, uint8_t *buf, uint32_t n, uint32_t timeout_ms) {
    const uint32_t tickstart = HAL_GetTick();
    if (!I2C_WaitOnFlagUntilTimeout(I2C_ISR_BUSY, 1, HAL_I2C_TIMEOUT_BUSY_MS, tickstart)) return 0;
    I2C1_CR2 = ((uint32_t)addr << 1) | (1u << 16) | I2C_CR2_START; /* I2C_RequestMemoryRead: SOFTEND */
    if (!I2C_WaitOnFlagUntilTimeout(I2C_ISR_TXIS, 0, timeout_ms, tickstart)) return 0;
    I2C1_TXDR = mem;
    if (!I2C_WaitOnFlagUntilTimeout(I2C_ISR_TC, 0, timeout_ms, tickstart)) return 0;
    I2C1_CR2 = ((uint32_t)addr << 1) | (n << 16) | I2C_CR2_RD_WRN | I2C_CR2_AUTOEND | I2C_CR2_START;
    for (uint32_t i = 0; i < n; ++i) {
        if (!I2C_WaitOnFlagUntilTimeout(I2C_ISR_RXNE, 0, timeout_ms, tickstart)) return 0;
        buf[i] = (uint8_t)I2C1_RXDR;
    }
    return i2c_stop(timeout_ms, tickstart);
}
