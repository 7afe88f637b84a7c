/* SPDX-License-Identifier: MIT */
/* The clock security system (RM0091 6.2.7): with CSSON set, a crystal that stops switches
 * HSE off, sets CSSF and raises the NMI, which "is executed indefinitely unless the CSS
 * interrupt pending bit is cleared". The case stops the crystal at 20 ms; the handler
 * leaves CSSF set for its first three entries and clears it (CSSC) on the fourth, so the
 * NMI must be taken exactly four times. HSI 8 MHz throughout. */
#include "testlib.h"

#define RCC_CIR REG32(RCC_BASE + 0x08)
#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_CR_CSSON (1u << 19)
#define RCC_CIR_CSSF (1u << 7)
#define RCC_CIR_CSSC (1u << 23)
#define ENTRIES_BEFORE_CLEAR 4u

static volatile uint32_t nmi_entries;

void NMI_Handler(void) {
    if (++nmi_entries >= ENTRIES_BEFORE_CLEAR) RCC_CIR |= RCC_CIR_CSSC;
}

int main(void) {
    uart_init(8000000u);
    RCC_CR |= RCC_CR_HSEON;
    int ready = 0;
    for (uint32_t n = 0; n < 100000u && !ready; ++n) ready = (RCC_CR & RCC_CR_HSERDY) != 0;
    RCC_CR |= RCC_CR_CSSON;
    report(ready, "hse_ready_then_csson", "HSERDY never set");
    for (uint32_t n = 0; n < 300000u && nmi_entries < ENTRIES_BEFORE_CLEAR; ++n) { /* about 50 ms */
    }
    for (volatile uint32_t n = 0; n < 20000u; ++n) { /* room for a fifth entry, if it came */
    }
    uart_puts("NMI entries: ");
    uart_putu(nmi_entries);
    uart_puts("\n");
    report(nmi_entries == ENTRIES_BEFORE_CLEAR, "css_nmi_repeats_until_cssc", "not taken exactly 4 times");
    report(!(RCC_CIR & RCC_CIR_CSSF), "cssf_cleared_by_cssc", "");
    report(!(RCC_CR & (RCC_CR_HSEON | RCC_CR_HSERDY)), "css_switched_hse_off", "");
    idle_forever();
}
