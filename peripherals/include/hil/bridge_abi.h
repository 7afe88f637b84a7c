/* SPDX-License-Identifier: MIT */
/* hil-bridge ABI: the small, versioned C interface between QEMU's hil-bridge
 * device (emulator/overlay) and the peripherals library it dlopen()s.
 *
 * The bridge owns one MMIO window per bus range, 32 interrupt lines into the
 * NVIC, the core's NMI input and one virtual-clock timer.  The library owns every register model.
 * Main flash (0x08000000, aliased at 0) is memory the guest reads directly;
 * its writes come to the library's write() at 0x08000000 + offset, and the
 * library changes the array with flash_store() (programming, erase).
 * All times are QEMU_CLOCK_VIRTUAL nanoseconds (icount-driven, deterministic).
 *
 * Bump HIL_BRIDGE_ABI_VERSION on any change to these structs; the bridge
 * refuses a library whose version differs. */
#ifndef HIL_BRIDGE_ABI_H
#define HIL_BRIDGE_ABI_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define HIL_BRIDGE_ABI_VERSION 7u  /* 2: guest memory (DMA); 3: flash programming; 4: CPU counters; 5: NMI;
                                      6: the core's sleep (on_sleep) and the NVIC's enables (irq_enabled);
                                      7: fast-forward of polling loops (peek_stable, reads_skipped) */
#define HIL_BRIDGE_NUM_IRQS 33u    /* NVIC inputs 0..31, then the NMI */
#define HIL_BRIDGE_IRQ_NMI 32u     /* the Cortex-M0 NMI input (RM0091: the RCC's clock security system) */
#define HIL_BRIDGE_ENTRY "hil_bridge_entry"

/* How the core went to sleep, the `how` bits of on_sleep (PM0215 2.5, ARMv6-M B3.2.7 SCR). */
#define HIL_SLEEP_DEEP 1u     /* SCB_SCR.SLEEPDEEP was set: the chip's deep sleep (Stop, Standby) */
#define HIL_SLEEP_ON_EXIT 2u  /* SCR.SLEEPONEXIT: an exception return to Thread mode, not a WFI */
#define HIL_SLEEP_WFE 4u      /* a WFE: QEMU 7.2 does not halt for it (no event register), the core runs on */

/* Result of a bus access, mapped to MemTxResult by the bridge. */
enum hil_bus_result { HIL_BUS_OK = 0, HIL_BUS_ERROR = 1 };

/* Services the bridge offers the library. */
typedef struct hil_host {
    void *ctx;
    /* Drive NVIC input `line` (0..31) or the NMI (HIL_BRIDGE_IRQ_NMI) to `level` (0/1);
     * the NMI is taken on a rising level. */
    void (*set_irq)(void *ctx, unsigned line, int level);
    /* Call the library's on_timer at virtual time `when_ns` (replaces any
     * earlier request; a time in the past fires as soon as possible). */
    void (*call_me_at)(void *ctx, int64_t when_ns);
    /* Guest PC of the instruction doing the current bus access (0 if unknown). */
    uint32_t (*guest_pc)(void *ctx);
    /* The CPU core clock (SysTick cpuclk; refclk follows at /8). */
    void (*set_cpu_clock_hz)(void *ctx, uint64_t hz);
    /* Ask QEMU for a system reset (as NVIC SYSRESETREQ does). */
    void (*request_reset)(void *ctx);
    /* End the run: QEMU exits after the current instruction. */
    void (*request_shutdown)(void *ctx);
    /* Guest memory (SRAM, flash) as a bus master such as DMA sees it; 0 on success. */
    int (*mem_read)(void *ctx, uint32_t addr, void *buf, unsigned len);
    int (*mem_write)(void *ctx, uint32_t addr, const void *buf, unsigned len);
    /* Replace main-flash bytes [offset, offset + len) (offset from 0x08000000);
     * translated code from those bytes is discarded.  0 on success. */
    int (*flash_store)(void *ctx, uint32_t offset, const void *buf, unsigned len);
    /* Guest instructions executed so far (icount) and how often the guest slept
     * (every vCPU idle, the clock moved to the next deadline). */
    void (*cpu_stats)(void *ctx, uint64_t *instructions, uint64_t *sleeps);
    /* Whether the NVIC has interrupt `line` (0..31) enabled (NVIC_ISER): a pending line wakes
     * the core from WFI only then.  1 for the NMI. */
    int (*irq_enabled)(void *ctx, unsigned line);
} hil_host;

/* What the library offers the bridge. */
typedef struct hil_library {
    uint32_t abi_version;
    /* Build one instance; `config` is the machine's config= string (a path).
     * Returns NULL and fills err[0..errlen) on failure. */
    void *(*create)(const hil_host *host, const char *config, char *err, unsigned errlen);
    int (*read)(void *inst, uint32_t addr, unsigned size, int64_t now_ns, uint32_t *value);
    int (*write)(void *inst, uint32_t addr, unsigned size, uint32_t value, int64_t now_ns);
    void (*on_timer)(void *inst, int64_t now_ns);
    /* System reset (power-on at start, then every SYSRESETREQ or watchdog). */
    void (*on_reset)(void *inst, int64_t now_ns);
    /* The core goes to sleep at now_ns: a WFI (or WFE) with nothing pending, or an exception
     * return with SLEEPONEXIT; `how` is HIL_SLEEP_* bits.  The vCPU halts once this returns
     * (except for HIL_SLEEP_WFE); an interrupt line the NVIC takes wakes it. */
    void (*on_sleep)(void *inst, int64_t now_ns, unsigned how);
    /* Fast-forward of polling loops (emulator/overlay/hw/misc/hil_fastfwd.c). The value a read
     * of `size` bytes at `addr` by the load at `pc` would return at now_ns, without its effects;
     * 1 if every such read from now_ns until *stable_until_ns would return that value and do
     * nothing but count findings (unless the library's next event or a write comes first: either
     * ends the fast-forward anyway); 0 if the library cannot promise it (then *value is unspecified). */
    int (*peek_stable)(void *inst, uint32_t addr, unsigned size, uint32_t pc, int64_t now_ns,
                       uint32_t *value, int64_t *stable_until_ns);
    /* `count` reads that peek_stable promised were run forward, not made: count what they report. */
    void (*reads_skipped)(void *inst, uint32_t addr, unsigned size, uint32_t pc, uint64_t count, int64_t now_ns);
    void (*destroy)(void *inst);
} hil_library;

typedef const hil_library *(*hil_bridge_entry_fn)(void);

#ifdef __cplusplus
}
#endif
#endif
