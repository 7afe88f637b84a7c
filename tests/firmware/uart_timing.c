/* SPDX-License-Identifier: MIT */
/* USART1 frame timing in virtual time (RM0091 27.5.2, 27.5.4): at BRR = 69 from the 8 MHz
 * HSI (115942 baud, the nearest to 115200) one 8N1 byte is 10 bit times, 86.25 us, from
 * the TDR write to TC; ten back-to-back bytes are 862.5 us. TIM3 at 1 MHz measures it. */
#include "testlib.h"

#define USART1_ISR REG32(0x4001381Cu)
#define USART1_ICR REG32(0x40013820u)
#define USART1_TDR REG32(0x40013828u)
#define USART_ISR_TC (1u << 6)
#define USART_ISR_TXE (1u << 7)
#define USART_ICR_TCCF (1u << 6)

static int wait_flag(uint32_t flag) {
    for (uint32_t n = 0; n < 100000u; ++n)
        if (USART1_ISR & flag) return 1;
    return 0;
}

/* Sends `n` bytes as fast as TXE allows; returns the TIM3 microseconds from the first
 * TDR write to TC. */
static uint32_t send_us(unsigned n) {
    wait_flag(USART_ISR_TC);
    USART1_ICR = USART_ICR_TCCF;
    const uint32_t t0 = TIM3_CNT;
    for (unsigned i = 0; i < n; ++i) {
        wait_flag(USART_ISR_TXE);
        USART1_TDR = 'U';
    }
    wait_flag(USART_ISR_TC);
    return (TIM3_CNT - t0) & 0xFFFFu;
}

static void check(uint32_t us, uint32_t lo, uint32_t hi, const char *name) {
    uart_puts(name);
    uart_puts(" took ");
    uart_putu(us);
    uart_puts(" us\n");
    report(us >= lo && us <= hi, name, "not 10 bit times a byte");
}

int main(void) {
    uart_init(8000000u);
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN;
    TIM3_PSC = 7; /* 1 MHz */
    TIM3_ARR = 0xFFFF;
    TIM3_EGR = TIM_EGR_UG;
    TIM3_CR1 = TIM_CR1_CEN;
    const uint32_t one = send_us(1);
    const uint32_t ten = send_us(10);
    uart_puts("\n");
    check(one, 85, 88, "uart_one_byte_is_ten_bit_times");
    check(ten, 861, 865, "uart_ten_bytes_back_to_back");
    idle_forever();
}
