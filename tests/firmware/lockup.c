/* SPDX-License-Identifier: MIT */
/* A firmware whose HardFault handler faults again: the core locks up
 * (ARMv6-M ARM B1.5.15). The bench must end the run with a clear verdict. */
#include "testlib.h"

#define UNMAPPED REG32(0x60000000u) /* no memory or peripheral decodes here */

void HardFault_Handler(void) {
    uart_puts("hardfault\n");
    (void)UNMAPPED; /* a fault inside the HardFault handler: lockup */
    idle_forever();
}

int main(void) {
    uart_init(8000000u);
    uart_puts("faulting\n");
    (void)UNMAPPED;
    report(0, "lockup", "returned from a bus fault");
    idle_forever();
}
