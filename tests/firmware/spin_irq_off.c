/* SPDX-License-Identifier: MIT */
/* A firmware that spins forever with interrupts masked: the case must still
 * end on its virtual-time limit, with the bundle written. */
#include "testlib.h"

int main(void) {
    uart_init(8000000u);
    uart_puts("spinning with PRIMASK set\n");
    __asm volatile("cpsid i");
    for (;;) {
    }
}
