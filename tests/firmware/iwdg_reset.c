/* SPDX-License-Identifier: MIT */
/* The independent watchdog resets the MCU after its timeout, and RCC_CSR says
 * why (RM0091 25.3, 6.4.10). First boot: start the IWDG (LSI/4, reload 99:
 * 10 ms) and stop refreshing it. Second boot: IWDGRSTF must be set. */
#include "testlib.h"

#define IWDG_KR REG32(0x40003000u)
#define IWDG_PR REG32(0x40003004u)
#define IWDG_RLR REG32(0x40003008u)
#define IWDG_SR REG32(0x4000300Cu)
#define RCC_CSR_IWDGRSTF (1u << 29)
#define RCC_CSR_RMVF (1u << 24)

int main(void) {
    uart_init(8000000u);
    const uint32_t csr = RCC_CSR;
    if (csr & RCC_CSR_IWDGRSTF) {
        RCC_CSR |= RCC_CSR_RMVF;
        report(!(RCC_CSR & RCC_CSR_IWDGRSTF), "iwdg_reset_flag_set_then_cleared", "");
        idle_forever();
    }
    uart_puts("starting watchdog\n");
    IWDG_KR = 0xCCCC;
    IWDG_KR = 0x5555;
    IWDG_PR = 0;   /* LSI/4 = 10 kHz */
    IWDG_RLR = 99; /* 100 ticks = 10 ms */
    for (uint32_t n = 0; IWDG_SR != 0 && n < 100000u; ++n) {
    }
    IWDG_KR = 0xAAAA;
    for (;;) {  /* no refresh: the watchdog must reset us */
    }
}
