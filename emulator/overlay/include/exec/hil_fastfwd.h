/* SPDX-License-Identifier: GPL-2.0-or-later */
/*
 * hilbench: exact fast-forward of polling loops under icount (hypersimulation).
 *
 * When the vCPU's instruction decrementer runs out (accel/tcg/cpu-exec.c), the hook may
 * prove that the code at the CPU's PC is a loop whose iteration changes nothing (the same
 * registers and flags at the same PC, no store that changes memory, every load stable until
 * the next event) and return how many instructions of whole iterations to count as executed
 * without running them; it always says after how many instructions it wants to look again.
 * NULL: off.  hw/misc/hil_fastfwd.c sets it for the hil-bridge machine.
 */
#ifndef EXEC_HIL_FASTFWD_H
#define EXEC_HIL_FASTFWD_H

/* budget: instructions left before the next timer deadline (>= 0); *next_chunk: instructions
 * until the hook is called again (in, 0xffff; out, 1..0xffff).  Returns 0..budget. */
typedef int64_t (*HilFastForwardHook)(CPUState *cpu, int64_t budget, int64_t *next_chunk);
extern HilFastForwardHook hil_fast_forward_hook;
/* The decrementer's first chunk of a new budget (after an event): 0xffff when off. */
extern int64_t hil_fast_forward_first_chunk;

#endif
