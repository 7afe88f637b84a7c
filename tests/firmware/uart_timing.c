/* SPDX-License-Identifier: MIT */
/* USART1 frame timing in virtual time (RM0091 27.5.2, 27.5.4): at BRR = 69 from the 8 MHz
 * HSI (115942 baud, the nearest to 115200) one 8N1 byte is 10 bit times, 86.25 us, from
 * the TDR write to TC; ten back-to-back bytes are 862.5 us. TIM3 at 1 MHz measures it. */
#include "testlib.h"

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
    const uint32_t one = uart_send_ticks(1, 'U');
    const uint32_t ten = uart_send_ticks(10, 'U');
    uart_puts("\n");
    check(one, 85, 88, "uart_one_byte_is_ten_bit_times");
    check(ten, 861, 865, "uart_ten_bytes_back_to_back");
    idle_forever();
}
