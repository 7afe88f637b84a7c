/* SPDX-License-Identifier: MIT */
/* Touches blocks the models do not implement (CRS) and a peripheral
 * whose clock is off: each access must be logged with its address and the
 * guest PC, and counted, while the image keeps running. */
#include "testlib.h"

#define CRS_CR REG32(0x40006C00u)
#define TIM3_PSC_ADDR REG32(0x40000428u)

int main(void) {
    uart_init(8000000u);
    (void)CRS_CR;                /* unmodelled block: read */
    TIM3_PSC_ADDR = 7;           /* TIM3 clock not enabled in RCC_APB1ENR: ignored */
    report(1, "still_running_after_unmodelled_accesses", "");
    idle_forever();
}
