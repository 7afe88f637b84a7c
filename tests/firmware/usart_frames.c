/* SPDX-License-Identifier: MIT */
/* USART2 frame formats on the chip (RM0091 27), reported on USART1:
 * - frame time from the TDR write to TC, measured by TIM3 at 1 MHz, at BRR 69 from the
 *   8 MHz HSI (115942 baud, 8.625 us a bit): 7N1 (M = 7 bits) is 9 bits, 77.625 us; 7E1
 *   (M = 8 bits with PCE) is 10 bits, 86.25 us;
 *   8E1 (M = 9 bits with PCE) and 9N1 are 11 bits, 94.875 us: the parity bit is the word's
 *   MSB (27.5.2), not a bit more;
 * - half-duplex (HDSEL, 27.5.13): the word sent is received, with RDR's MSB the parity bit
 *   (27.8.10): 0x55 in 8E1 reads 0x055, in 8O1 0x155; 0x1A5 in 9N1 reads 0x1A5;
 * - from the bench (the case's inputs, 8N1 at 115200 into PA3): "ab\r" with ADD = '\r'
 *   (CMF on the '\r' only, 27.8.2) and the receiver timeout RTOR = 20 (RTOF 20 bit times,
 *   172.5 us, after the last stop bit, 27.8.6); then, the receiver set to 8E1, an 8N1 0x01
 *   reads its stop bit as parity 1, right for 0x01 (RDR 0x101, no PE), and an 8N1 0x03 gives PE. */
#include "testlib.h"

#define RCC_APB1ENR_USART2EN (1u << 17)
#define USART2_BASE 0x40004400u
#define U2_CR1 REG32(USART2_BASE + 0x00)
#define U2_CR2 REG32(USART2_BASE + 0x04)
#define U2_CR3 REG32(USART2_BASE + 0x08)
#define U2_BRR REG32(USART2_BASE + 0x0C)
#define U2_RTOR REG32(USART2_BASE + 0x14)
#define U2_ISR REG32(USART2_BASE + 0x1C)
#define U2_ICR REG32(USART2_BASE + 0x20)
#define U2_RDR REG32(USART2_BASE + 0x24)
#define U2_TDR REG32(USART2_BASE + 0x28)
#define CR1_UE (1u << 0)
#define CR1_RE (1u << 2)
#define CR1_TE (1u << 3)
#define CR1_PS (1u << 9)
#define CR1_PCE (1u << 10)
#define CR1_M0 (1u << 12)
#define CR1_M1 (1u << 28)
#define CR2_RTOEN (1u << 23)
#define CR2_ADD(c) ((uint32_t)(c) << 24)
#define CR3_HDSEL (1u << 3)
#define ISR_PE (1u << 0)
#define ISR_FE (1u << 1)
#define ISR_RXNE (1u << 5)
#define ISR_RTOF (1u << 11)
#define ISR_CMF (1u << 17)
#define ICR_ALL 0x00121B5Fu
#define BRR_115200_AT_8MHZ 69u
#define SPINS 200000u
#define LONG_SPINS 4000000u /* the bench's bytes come tens of ms later */

static void u2_config(uint32_t cr1, uint32_t cr2, uint32_t cr3) {
    U2_CR1 = 0; /* BRR, CR2 and the format while UE = 0 (27.5.2) */
    U2_BRR = BRR_115200_AT_8MHZ;
    U2_CR2 = cr2;
    U2_CR3 = cr3;
    U2_CR1 = cr1 | CR1_UE;
    U2_ICR = ICR_ALL;
}

static int u2_wait(uint32_t flag, uint32_t spins) {
    for (uint32_t i = 0; i < spins; ++i)
        if (U2_ISR & flag) return 1;
    return 0;
}

/* TIM3 ticks (1 us) from the TDR write to TC. */
static uint32_t frame_us(uint32_t cr1, uint32_t cr2, uint32_t word) {
    u2_config(cr1 | CR1_TE, cr2, 0);
    const uint16_t t0 = (uint16_t)TIM3_CNT;
    U2_TDR = word;
    if (!u2_wait(USART_ISR_TC, SPINS)) return 0;
    return (uint16_t)((uint16_t)TIM3_CNT - t0);
}

static void check_frame(const char *name, uint32_t us, uint32_t lo, uint32_t hi) {
    uart_puts(name);
    uart_puts(" took ");
    uart_putu(us);
    uart_puts(" us\n");
    report(us >= lo && us <= hi, name, "not the bit count RM0091 27.5.2 gives");
}

/* Half-duplex: what USART2 sends it receives; the RDR word, or 0xFFFF without RXNE. */
static uint32_t echo(uint32_t cr1, uint32_t word, uint32_t *isr) {
    u2_config(cr1 | CR1_TE | CR1_RE, 0, CR3_HDSEL);
    U2_TDR = word;
    if (!u2_wait(ISR_RXNE, SPINS)) return 0xFFFFu;
    *isr = U2_ISR;
    return U2_RDR;
}

int main(void) {
    uart_init(8000000u);
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN | RCC_APB1ENR_USART2EN;
    RCC_AHBENR |= RCC_AHBENR_IOPAEN;
    /* USART2 on PA2 (TX) / PA3 (RX), AF1. */
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~(0xFu << 4)) | (0xAu << 4);
    GPIO_AFRL(GPIOA_BASE) = (GPIO_AFRL(GPIOA_BASE) & ~(0xFFu << 8)) | (0x11u << 8);
    TIM3_PSC = 7; /* 1 MHz */
    TIM3_ARR = 0xFFFF;
    TIM3_EGR = TIM_EGR_UG;
    TIM3_CR1 = TIM_CR1_CEN;

    const uint32_t t7n1 = frame_us(CR1_M1, 0, 0x41);
    const uint32_t t7e1 = frame_us(CR1_PCE, 0, 0x41);
    const uint32_t t8e1 = frame_us(CR1_M0 | CR1_PCE, 0, 0x41);
    const uint32_t t9n1 = frame_us(CR1_M0, 0, 0x141);
    check_frame("usart2_7n1_is_9_bits", t7n1, 76, 79);
    check_frame("usart2_7e1_is_10_bits", t7e1, 85, 88);
    check_frame("usart2_8e1_is_11_bits", t8e1, 94, 97);
    check_frame("usart2_9n1_is_11_bits", t9n1, 94, 97);

    uint32_t isr = 0;
    uint32_t v = echo(CR1_M0 | CR1_PCE, 0x55, &isr);
    report(v == 0x055u && !(isr & ISR_PE), "usart2_half_duplex_8e1", "0x55 not read back as 0x055 without PE");
    v = echo(CR1_M0 | CR1_PCE | CR1_PS, 0x55, &isr);
    report(v == 0x155u && !(isr & ISR_PE), "usart2_half_duplex_8o1", "0x55 not read back as 0x155 without PE");
    v = echo(CR1_M0, 0x1A5, &isr);
    report(v == 0x1A5u && !(isr & (ISR_PE | ISR_FE)), "usart2_half_duplex_9n1", "0x1A5 not read back");

    /* The bench sends "ab\r" at 50 ms. */
    u2_config(CR1_RE, CR2_RTOEN | CR2_ADD('\r'), 0);
    U2_RTOR = 20;
    char got[3] = {0, 0, 0};
    uint32_t n = 0, early_flags = 0, cmf = 0, rto_us = 0;
    uint16_t t_last = 0;
    while (n < 3 && u2_wait(ISR_RXNE, LONG_SPINS)) {
        const uint32_t flags = U2_ISR;
        t_last = (uint16_t)TIM3_CNT;
        got[n] = (char)U2_RDR;
        if (got[n] == '\r') cmf = flags & ISR_CMF;
        else early_flags |= flags & (ISR_CMF | ISR_RTOF);
        ++n;
    }
    if (n == 3 && u2_wait(ISR_RTOF, SPINS)) rto_us = (uint16_t)((uint16_t)TIM3_CNT - t_last);

    /* 8E1 receiver; the bench sends 8N1 0x01 at 60 ms and 0x03 at 65 ms. */
    u2_config(CR1_RE | CR1_M0 | CR1_PCE, 0, 0);
    uint32_t first = 0xFFFFu, first_isr = 0, second_isr = 0;
    if (u2_wait(ISR_RXNE, LONG_SPINS)) {
        first_isr = U2_ISR;
        first = U2_RDR;
        U2_ICR = ICR_ALL;
    }
    if (u2_wait(ISR_RXNE, LONG_SPINS)) {
        second_isr = U2_ISR;
        (void)U2_RDR;
    }

    report(n == 3 && got[0] == 'a' && got[1] == 'b' && got[2] == '\r', "usart2_rx_bytes", "not \"ab\\r\"");
    report(cmf && !(early_flags & ISR_CMF), "usart2_cmf_on_add", "CMF not on the '\\r' alone");
    report(!(early_flags & ISR_RTOF), "usart2_no_rtof_between_bytes", "RTOF inside the burst");
    /* 20 bit times (172.5 us) after the stop bit, less the poll's latency to t_last. */
    check_frame("usart2_rtof_after_20_bits", rto_us, 165, 176);
    report(first == 0x101u && !(first_isr & ISR_PE), "usart2_8n1_0x01_into_8e1", "not 0x101 without PE");
    report((second_isr & ISR_PE) != 0, "usart2_8n1_0x03_into_8e1_pe", "no PE");
    idle_forever();
}
