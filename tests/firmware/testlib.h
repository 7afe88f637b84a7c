/* SPDX-License-Identifier: MIT */
/* Minimal register access and reporting for test images (RM0091 register map). Kept apart
   from the models' and the flight firmware's maps on purpose: written from RM0091 a third
   time, as plain C a HAL user would write, so a test image checks the models independently. */
#ifndef TESTLIB_H
#define TESTLIB_H
#include <stdint.h>

#define REG32(addr) (*(volatile uint32_t *)(addr))

/* RCC (RM0091 6.4) */
#define RCC_BASE 0x40021000u
#define RCC_CR REG32(RCC_BASE + 0x00)
#define RCC_CFGR REG32(RCC_BASE + 0x04)
#define RCC_AHBENR REG32(RCC_BASE + 0x14)
#define RCC_APB2ENR REG32(RCC_BASE + 0x18)
#define RCC_APB1ENR REG32(RCC_BASE + 0x1C)
#define RCC_CSR REG32(RCC_BASE + 0x24)
#define RCC_AHBENR_IOPAEN (1u << 17)
#define RCC_AHBENR_IOPBEN (1u << 18)
#define RCC_APB2ENR_USART1EN (1u << 14)
#define RCC_APB1ENR_TIM2EN (1u << 0)
#define RCC_APB1ENR_TIM3EN (1u << 1)
#define RCC_APB1ENR_I2C1EN (1u << 21)

/* GPIO (RM0091 8.4) */
#define GPIOA_BASE 0x48000000u
#define GPIOB_BASE 0x48000400u
#define GPIO_MODER(b) REG32((b) + 0x00)
#define GPIO_OTYPER(b) REG32((b) + 0x04)
#define GPIO_AFRL(b) REG32((b) + 0x20)
#define GPIO_AFRH(b) REG32((b) + 0x24)

/* TIM2, the 32-bit general-purpose timer (RM0091 18.4) */
#define TIM2_BASE 0x40000000u
#define TIM2_CR1 REG32(TIM2_BASE + 0x00)
#define TIM2_EGR REG32(TIM2_BASE + 0x14)
#define TIM2_CNT REG32(TIM2_BASE + 0x24)
#define TIM2_PSC REG32(TIM2_BASE + 0x28)
#define TIM2_ARR REG32(TIM2_BASE + 0x2C)

/* TIM3 (RM0091 18.4) */
#define TIM3_BASE 0x40000400u
#define TIM3_CR1 REG32(TIM3_BASE + 0x00)
#define TIM3_DIER REG32(TIM3_BASE + 0x0C)
#define TIM3_SR REG32(TIM3_BASE + 0x10)
#define TIM3_EGR REG32(TIM3_BASE + 0x14)
#define TIM3_CNT REG32(TIM3_BASE + 0x24)
#define TIM3_PSC REG32(TIM3_BASE + 0x28)
#define TIM3_ARR REG32(TIM3_BASE + 0x2C)
#define TIM3_CCMR1 REG32(TIM3_BASE + 0x18)
#define TIM3_CCER REG32(TIM3_BASE + 0x20)
#define TIM3_CCR1 REG32(TIM3_BASE + 0x34)
#define TIM_CR1_CEN (1u << 0)
#define TIM_CR1_ARPE (1u << 7)
#define TIM_CCMR1_OC1PE (1u << 3)
#define TIM_CCMR1_OC1M_PWM1 (6u << 4)
#define TIM_CCER_CC1E (1u << 0)
#define TIM_SR_UIF (1u << 0)
#define TIM_EGR_UG (1u << 0)

/* I2C1 (RM0091 26.7) */
#define I2C1_BASE 0x40005400u
#define I2C1_CR1 REG32(I2C1_BASE + 0x00)
#define I2C1_CR2 REG32(I2C1_BASE + 0x04)
#define I2C1_TIMINGR REG32(I2C1_BASE + 0x10)
#define I2C1_ISR REG32(I2C1_BASE + 0x18)
#define I2C1_ICR REG32(I2C1_BASE + 0x1C)
#define I2C1_RXDR REG32(I2C1_BASE + 0x24)
#define I2C1_TXDR REG32(I2C1_BASE + 0x28)
#define I2C_ISR_TXIS (1u << 1)
#define I2C_ISR_RXNE (1u << 2)
#define I2C_ISR_NACKF (1u << 4)
#define I2C_ISR_STOPF (1u << 5)
#define I2C_ISR_TC (1u << 6)
#define I2C_CR2_RD_WRN (1u << 10)
#define I2C_CR2_START (1u << 13)
#define I2C_CR2_AUTOEND (1u << 25)
#define I2C_ISR_BUSY (1u << 15)

/* SysTick and SCB (ARMv6-M ARM B3.3) */
#define SYST_CSR REG32(0xE000E010u)
#define SYST_RVR REG32(0xE000E014u)
#define SYST_CVR REG32(0xE000E018u)
#define SYST_CSR_ENABLE (1u << 0)
#define SYST_CSR_TICKINT (1u << 1)
#define SYST_CSR_CLKSOURCE (1u << 2)
#define SCB_AIRCR REG32(0xE000ED0Cu)

/* USART1 (RM0091 27.8) */
#define USART1_BASE 0x40013800u
#define USART1_CR1 REG32(USART1_BASE + 0x00)
#define USART1_BRR REG32(USART1_BASE + 0x0C)
#define USART1_ISR REG32(USART1_BASE + 0x1C)
#define USART1_ICR REG32(USART1_BASE + 0x20)
#define USART1_TDR REG32(USART1_BASE + 0x28)
#define USART_CR1_UE (1u << 0)
#define USART_CR1_TE (1u << 3)
#define USART_ISR_TC (1u << 6)
#define USART_ISR_TXE (1u << 7)
#define USART_ICR_TCCF (1u << 6)

/* DMA1 (RM0091 10.6) and USART1's DMA enable (27.8.3) */
#define DMA1_BASE 0x40020000u
#define DMA_ISR REG32(DMA1_BASE + 0x00)
#define DMA_IFCR REG32(DMA1_BASE + 0x04)
#define DMA_CCR(ch) REG32(DMA1_BASE + 0x08 + 0x14 * ((ch) - 1))
#define DMA_CNDTR(ch) REG32(DMA1_BASE + 0x0C + 0x14 * ((ch) - 1))
#define DMA_CPAR(ch) REG32(DMA1_BASE + 0x10 + 0x14 * ((ch) - 1))
#define DMA_CMAR(ch) REG32(DMA1_BASE + 0x14 + 0x14 * ((ch) - 1))
#define DMA_CCR_EN (1u << 0)
#define DMA_CCR_DIR (1u << 4)
#define DMA_CCR_CIRC (1u << 5)
#define DMA_CCR_PINC (1u << 6)
#define DMA_CCR_MINC (1u << 7)
#define DMA_CCR_MEM2MEM (1u << 14)
#define DMA_ISR_TCIF(ch) (1u << (4 * ((ch) - 1) + 1))
#define RCC_AHBENR_DMAEN (1u << 0)
#define USART1_CR3 REG32(0x40013808u)
#define USART1_TDR_ADDR 0x40013828u
#define USART_CR3_DMAT (1u << 7)

/* USART1 at 115200 baud on PA9/PA10 (AF1), clocked from PCLK. */
void uart_init(uint32_t pclk_hz);
/* Waits (bounded) for an ISR flag; 0 if it never came. */
int uart_wait(uint32_t flag);
/* Sends n bytes c back to back; the TIM3_CNT ticks from the first TDR write to TC. */
uint32_t uart_send_ticks(unsigned n, char c);
void uart_puts(const char *s);
void uart_putu(uint32_t v);
/* I2C1 master on PB6/PB7 at 100 kHz from HSI; transfers are polled with bounded spins and
 * return 0 on a NACK or a timeout. */
void i2c1_init(void);
int i2c1_write_reg(uint8_t addr, uint8_t reg, uint8_t value);
int i2c1_read(uint8_t addr, uint8_t reg, uint8_t *buf, uint32_t n);
/* Print "PASS name" or "FAIL name: detail" lines (detail only on failure); the case checks
 * them with console criteria. */
void report(int ok, const char *name, const char *detail);
/* TIM3 counting every PCLK cycle from 0 to 0xFFFF and round again: the images' stopwatch. */
void tim3_free_running(void);
/* Spin forever (the case ends on its own virtual-time limit). */
void idle_forever(void) __attribute__((noreturn));
int main(void);
#endif
