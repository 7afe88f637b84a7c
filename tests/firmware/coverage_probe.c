/* SPDX-License-Identifier: MIT */
/* Known counts for the coverage plugin (issue 19), from the source alone:
 *  - counted() is called exactly 37 times;
 *  - in a loop of 30, the branch on i % 3 == 0 goes one way 10 times and the other 20;
 *  - the branch on `armed` goes one way only (armed stays 0), so never_called() never runs.
 * The lines are marked (cov:NAME) for tests/coverage_check.py, which reads them from this
 * file, not from the DWARF. ARMv6-M has no conditional execution: each `if` with a call in
 * it is a B<cond> (ARMv6-M ARM A6.7.10). */
#include "testlib.h"

#define HSI_HZ 8000000u
static volatile uint32_t armed;  /* never set: a failsafe that never fires */
static volatile uint32_t sink;

__attribute__((noipa)) void never_called(uint32_t why) {
    sink = why;                              /* cov:never_body */
    uart_puts("never_called ran\n");
}

__attribute__((noipa)) void counted(uint32_t i) {
    sink += i;                               /* cov:counted_body */
}

__attribute__((noipa)) void thirds(void) {
    for (uint32_t i = 0; i < 30; ++i) {
        if (sink % 3u == 0u) uart_puts("");  /* cov:thirds_branch */
        sink = sink + 1u;
    }
}

int main(void) {
    uart_init(HSI_HZ);
    sink = 0;
    for (uint32_t i = 0; i < 37; ++i) counted(0);
    sink = 0;
    thirds();
    if (armed) never_called(1);              /* cov:armed_branch */
    uart_putu(sink);
    uart_puts(" after thirds\n");
    report(sink == 30u, "coverage_probe_ran", "");
    idle_forever();
}
