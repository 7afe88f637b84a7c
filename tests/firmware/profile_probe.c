/* SPDX-License-Identifier: MIT */
/* Known call paths for the coverage plugin's profile (issue 19 item 4), from the source alone:
 *  - leaf() does the same work on every call; it is called 30 times from outer_a() and 10
 *    times from outer_b(), so its two call paths execute instructions in the ratio 3:1;
 *  - work(k) calls tick() k times, for k = 1..8, and rare() once when k == 3: the worst
 *    activation of work (the most instructions) is k = 8, whose tick path holds 8 of the 36
 *    calls and which never calls rare();
 *  - recurse(5) nests five frames and then calls deepest(), which prints its own SP: the
 *    deepest call path's measured stack is _estack minus that SP;
 *  - SysTick interrupts at 20 kHz land in the middle of whatever runs: exception frames on top
 *    of the interrupted path, and the interrupted calls still return where they were called.
 * tests/profile_check.py reads these facts from the source and the console, not the DWARF. */
#include "testlib.h"

#define HSI_HZ 8000000u
static volatile uint32_t sink;
static volatile uint32_t ticks;
extern uint32_t _estack;

void SysTick_Handler(void) { ticks = ticks + 1u; }

__attribute__((noipa)) void leaf(void) {
    for (uint32_t i = 0; i < 20u; ++i) sink = sink + i;
}
__attribute__((noipa)) void outer_a(void) { for (uint32_t i = 0; i < 30u; ++i) leaf(); }
__attribute__((noipa)) void outer_b(void) { for (uint32_t i = 0; i < 10u; ++i) leaf(); }

__attribute__((noipa)) void tick(void) {
    for (uint32_t i = 0; i < 50u; ++i) sink = sink ^ i;
}
__attribute__((noipa)) void rare(void) { sink = sink + 7u; }
__attribute__((noipa)) void work(uint32_t k) {
    for (uint32_t i = 0; i < k; ++i) tick();
    if (k == 3u) rare();
}

__attribute__((noipa)) void deepest(void) {
    volatile uint32_t buf[4];
    uint32_t sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    buf[0] = sp;
    buf[1] = 1u;
    buf[2] = 2u;
    buf[3] = 3u;
    uart_puts("deepest sp ");
    uart_putu(buf[0]);
    uart_puts(" estack ");
    uart_putu((uint32_t)&_estack);
    uart_puts("\n");
}
__attribute__((noipa)) void recurse(uint32_t n) {
    volatile uint32_t pad[2];
    pad[0] = n;
    pad[1] = sink;
    if (n > 1u) recurse(n - 1u);
    else deepest();
    sink = sink + pad[0] + pad[1];
}

int main(void) {
    uart_init(HSI_HZ);
    SYST_RVR = HSI_HZ / 20000u - 1u;
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    outer_a();
    outer_b();
    for (uint32_t k = 1; k <= 8u; ++k) work(k);
    recurse(5);
    SYST_CSR = 0;
    uart_puts("ticks ");
    uart_putu(ticks);
    uart_puts("\n");
    report(ticks > 10u, "profile_probe_ran", "");
    idle_forever();
}
