/* SPDX-License-Identifier: MIT */
/* Start-up, vector table and UART reporting shared by the test images. */
#include "testlib.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
void reset_handler(void);
void default_handler(void);
void SysTick_Handler(void) __attribute__((weak, alias("default_handler")));
void TIM3_IRQHandler(void) __attribute__((weak, alias("default_handler")));
void I2C1_IRQHandler(void) __attribute__((weak, alias("default_handler")));
void USART1_IRQHandler(void) __attribute__((weak, alias("default_handler")));
void HardFault_Handler(void) __attribute__((weak, alias("default_handler")));
void NMI_Handler(void) __attribute__((weak, alias("default_handler")));
void EXTI0_1_IRQHandler(void) __attribute__((weak, alias("default_handler")));
void RTC_IRQHandler(void) __attribute__((weak, alias("default_handler")));

__attribute__((section(".vectors"), used)) static void (*const vectors[16 + 32])(void) = {
    (void (*)(void))&_estack, reset_handler, NMI_Handler, HardFault_Handler,
    [11] = default_handler, [14] = default_handler, [15] = SysTick_Handler,
    [16 + 2] = RTC_IRQHandler,
    [16 + 5] = EXTI0_1_IRQHandler, [16 + 16] = TIM3_IRQHandler, [16 + 23] = I2C1_IRQHandler, [16 + 27] = USART1_IRQHandler,
};

void reset_handler(void) {
    uint32_t *src = &_sidata, *dst = &_sdata;
    while (dst < &_edata) *dst++ = *src++;
    for (dst = &_sbss; dst < &_ebss;) *dst++ = 0;
    main();
    idle_forever();
}

void default_handler(void) {
    uart_puts("FAIL unexpected exception\n");
    idle_forever();
}

void idle_forever(void) {
    for (;;) __asm volatile("wfi");
}


void tim3_free_running(void) {
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN;
    TIM3_PSC = 0;
    TIM3_ARR = 0xFFFF;
    TIM3_EGR = TIM_EGR_UG;
    TIM3_CR1 = TIM_CR1_CEN;
}

void uart_init(uint32_t pclk_hz) {
    RCC_AHBENR |= RCC_AHBENR_IOPAEN;
    RCC_APB2ENR |= RCC_APB2ENR_USART1EN;
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~(3u << 18)) | (2u << 18);  /* PA9 alternate */
    GPIO_AFRH(GPIOA_BASE) = (GPIO_AFRH(GPIOA_BASE) & ~(0xFu << 4)) | (1u << 4);    /* PA9 AF1 = USART1_TX */
    USART1_BRR = (pclk_hz + 115200u / 2) / 115200u;
    USART1_CR1 = USART_CR1_TE | USART_CR1_UE;
}

void uart_puts(const char *s) {
    for (; *s; ++s) {
        for (uint32_t n = 0; !(USART1_ISR & USART_ISR_TXE); ++n)
            if (n > 100000u) return;  /* bounded: a stuck transmitter ends the report */
        USART1_TDR = (uint8_t)*s;
    }
}

int uart_wait(uint32_t flag) {
    for (uint32_t n = 0; n < 1000000u; ++n)
        if (USART1_ISR & flag) return 1;
    return 0;
}

uint32_t uart_send_ticks(unsigned n, char c) {
    uart_wait(USART_ISR_TC);
    USART1_ICR = USART_ICR_TCCF;
    const uint32_t t0 = TIM3_CNT;
    for (unsigned i = 0; i < n; ++i) {
        uart_wait(USART_ISR_TXE);
        USART1_TDR = (uint8_t)c;
    }
    uart_wait(USART_ISR_TC);
    return (TIM3_CNT - t0) & 0xFFFFu;
}

void uart_putu(uint32_t v) {
    char b[11];
    int i = 10;
    b[i] = 0;
    do { b[--i] = (char)('0' + v % 10); v /= 10; } while (v && i > 0);
    uart_puts(&b[i]);
}

void report(int ok, const char *name, const char *detail) {
    uart_puts(ok ? "PASS " : "FAIL ");
    uart_puts(name);
    if (!ok && detail && *detail) { uart_puts(": "); uart_puts(detail); }
    uart_puts("\n");
}

/* I2C1 master on PB6/PB7 (AF1, open drain), 100 kHz from the 8 MHz HSI (RM0091 table 83);
 * register transfers polled with bounded spins (RM0091 26.4.8-26.4.9). */
#define I2C_SPINS 100000u

void i2c1_init(void) {
    RCC_AHBENR |= RCC_AHBENR_IOPBEN;
    RCC_APB1ENR |= RCC_APB1ENR_I2C1EN;
    GPIO_MODER(GPIOB_BASE) = (GPIO_MODER(GPIOB_BASE) & ~(0xFu << 12)) | (0xAu << 12);
    GPIO_OTYPER(GPIOB_BASE) |= (1u << 6) | (1u << 7);
    GPIO_AFRL(GPIOB_BASE) = (GPIO_AFRL(GPIOB_BASE) & ~(0xFFu << 24)) | (0x11u << 24);
    I2C1_TIMINGR = 0x10420F13u;
    I2C1_CR1 = 1u;
}

static int i2c1_wait(uint32_t flag) {
    for (uint32_t i = 0; i < I2C_SPINS; ++i) {
        const uint32_t isr = I2C1_ISR;
        if (isr & flag) return 1;
        if (isr & I2C_ISR_NACKF) return 0;
    }
    return 0;
}

static int i2c1_stop(void) {
    if (!i2c1_wait(I2C_ISR_STOPF)) return 0;
    I2C1_ICR = I2C_ISR_STOPF;
    return 1;
}

int i2c1_write_reg(uint8_t addr, uint8_t reg, uint8_t value) {
    I2C1_CR2 = ((uint32_t)addr << 1) | (2u << 16) | I2C_CR2_AUTOEND | I2C_CR2_START;
    if (!i2c1_wait(I2C_ISR_TXIS)) return 0;
    I2C1_TXDR = reg;
    if (!i2c1_wait(I2C_ISR_TXIS)) return 0;
    I2C1_TXDR = value;
    return i2c1_stop();
}

int i2c1_read(uint8_t addr, uint8_t reg, uint8_t *buf, uint32_t n) {
    I2C1_CR2 = ((uint32_t)addr << 1) | (1u << 16) | I2C_CR2_START;
    if (!i2c1_wait(I2C_ISR_TXIS)) return 0;
    I2C1_TXDR = reg;
    if (!i2c1_wait(I2C_ISR_TC)) return 0;
    I2C1_CR2 = ((uint32_t)addr << 1) | (n << 16) | I2C_CR2_RD_WRN | I2C_CR2_AUTOEND | I2C_CR2_START;
    for (uint32_t i = 0; i < n; ++i) {
        if (!i2c1_wait(I2C_ISR_RXNE)) return 0;
        buf[i] = (uint8_t)I2C1_RXDR;
    }
    return i2c1_stop();
}
