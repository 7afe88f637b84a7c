/* SPDX-License-Identifier: MIT */
/* A HAL-style image: the polling idioms of ST's STM32Cube HAL, written out in plain
 * register code. SystemClock_Config (HSI/2 x 12 = 48 MHz), a 1 kHz SysTick tick,
 * HAL_Delay that spins on the tick, HAL_I2C_Mem_Read that polls ISR flags with
 * tick-based timeouts. Every 5 ms it reads the L3GD20 and the LSM303DLHC
 * accelerometer and never sleeps: the polling-heavy end of the speed benchmark, and
 * a fidelity check that such code runs unmodified.
 * RM0091 6 (RCC), 26.4.8 (I2C master), ARMv6-M ARM B3.3 (SysTick). */
#include "testlib.h"

#define SYSCLK_HZ 48000000u
#define FLASH_ACR REG32(0x40022000u)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_CFGR_SW_PLL 2u
#define RCC_CFGR_SWS_MASK (3u << 2)
#define RCC_CFGR_PLLMUL12 (10u << 18)


#define GYRO 0x6Bu
#define ACCEL 0x19u
#define TIMEOUT_MS 25u /* HAL's I2C_TIMEOUT_BUSY */

static volatile uint32_t uwTick;
void SysTick_Handler(void) { ++uwTick; }
static uint32_t HAL_GetTick(void) { return uwTick; }
static void HAL_Delay(uint32_t ms) {
    const uint32_t start = HAL_GetTick();
    while (HAL_GetTick() - start < ms + 1u) {
    }
}

static int wait_flag(uint32_t flag) {
    const uint32_t start = HAL_GetTick();
    while (!(I2C1_ISR & flag)) {
        if (I2C1_ISR & I2C_ISR_NACKF) return 0;
        if (HAL_GetTick() - start > TIMEOUT_MS) return 0;
    }
    return 1;
}

static int HAL_I2C_Mem_Write(uint8_t addr, uint8_t mem, uint8_t value) {
    if (!wait_flag(0) && (I2C1_ISR & I2C_ISR_BUSY)) return 0;
    I2C1_CR2 = (addr << 1) | (2u << 16) | I2C_CR2_AUTOEND | I2C_CR2_START;
    if (!wait_flag(I2C_ISR_TXIS)) return 0;
    I2C1_TXDR = mem;
    if (!wait_flag(I2C_ISR_TXIS)) return 0;
    I2C1_TXDR = value;
    if (!wait_flag(I2C_ISR_STOPF)) return 0;
    I2C1_ICR = I2C_ISR_STOPF;
    return 1;
}

static int HAL_I2C_Mem_Read(uint8_t addr, uint8_t mem, uint8_t *buf, uint32_t n) {
    const uint32_t start = HAL_GetTick();
    while (I2C1_ISR & I2C_ISR_BUSY)
        if (HAL_GetTick() - start > TIMEOUT_MS) return 0;
    I2C1_CR2 = (addr << 1) | (1u << 16) | I2C_CR2_START;
    if (!wait_flag(I2C_ISR_TXIS)) return 0;
    I2C1_TXDR = mem;
    if (!wait_flag(I2C_ISR_TC)) return 0;
    I2C1_CR2 = (addr << 1) | (n << 16) | I2C_CR2_RD_WRN | I2C_CR2_AUTOEND | I2C_CR2_START;
    for (uint32_t i = 0; i < n; ++i) {
        if (!wait_flag(I2C_ISR_RXNE)) return 0;
        buf[i] = (uint8_t)I2C1_RXDR;
    }
    if (!wait_flag(I2C_ISR_STOPF)) return 0;
    I2C1_ICR = I2C_ISR_STOPF;
    return 1;
}

static void SystemClock_Config(void) {
    FLASH_ACR = 0x11u; /* prefetch, one wait state (RM0091 3.5.1) */
    RCC_CFGR = RCC_CFGR_PLLMUL12; /* PLL source HSI/2 */
    RCC_CR |= RCC_CR_PLLON;
    while (!(RCC_CR & RCC_CR_PLLRDY)) {
    }
    RCC_CFGR = RCC_CFGR_PLLMUL12 | RCC_CFGR_SW_PLL;
    while ((RCC_CFGR & RCC_CFGR_SWS_MASK) != (RCC_CFGR_SW_PLL << 2)) {
    }
}

int main(void) {
    SystemClock_Config();
    SYST_RVR = SYSCLK_HZ / 1000u - 1u; /* HAL_InitTick: 1 ms */
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    uart_init(SYSCLK_HZ);
    RCC_AHBENR |= RCC_AHBENR_IOPBEN;
    RCC_APB1ENR |= RCC_APB1ENR_I2C1EN;
    GPIO_MODER(GPIOB_BASE) = (GPIO_MODER(GPIOB_BASE) & ~(0xFu << 12)) | (0xAu << 12); /* PB6, PB7 alternate */
    GPIO_OTYPER(GPIOB_BASE) |= (1u << 6) | (1u << 7);                                 /* open drain */
    GPIO_AFRL(GPIOB_BASE) = (GPIO_AFRL(GPIOB_BASE) & ~(0xFFu << 24)) | (0x11u << 24);  /* AF1: I2C1 */
    I2C1_TIMINGR = 0x00310309u; /* 400 kHz from the 8 MHz HSI I2C clock (RM0091 table 83) */
    I2C1_CR1 = 1u;              /* PE */
    HAL_Delay(10);              /* sensor boot */

    uint8_t who = 0;
    const int ok = HAL_I2C_Mem_Read(GYRO, 0x0F, &who, 1) && who == 0xD4 &&
                   HAL_I2C_Mem_Write(GYRO, 0x20, 0x0F) && HAL_I2C_Mem_Write(ACCEL, 0x20, 0x57);
    report(ok, "hal_poll_init", "WHO_AM_I or configuration failed");
    uint32_t reads = 0, failures = 0;
    for (;;) {
        uint8_t g[6], a[6];
        if (HAL_I2C_Mem_Read(GYRO, 0x28 | 0x80, g, 6) && HAL_I2C_Mem_Read(ACCEL, 0x28 | 0x80, a, 6)) ++reads;
        else ++failures;
        if (reads == 200u) report(failures == 0, "hal_poll_200_reads", "a read failed");
        HAL_Delay(4);
    }
}
