/* SPDX-License-Identifier: GPL-2.0-or-later */
/* hil-bridge: QEMU side of the hilbench peripherals library interface. */
#ifndef HW_MISC_HIL_BRIDGE_H
#define HW_MISC_HIL_BRIDGE_H

#include "hw/sysbus.h"
#include "qom/object.h"
#include "hw/misc/hil_bridge_abi.h"

#define TYPE_HIL_BRIDGE "hil-bridge"
OBJECT_DECLARE_SIMPLE_TYPE(HilBridgeState, HIL_BRIDGE)

#define HIL_BRIDGE_NUM_WINDOWS 2

typedef struct HilWindow {
    MemoryRegion mr;
    hwaddr base;
    struct HilBridgeState *bridge;
} HilWindow;

struct HilBridgeState {
    SysBusDevice parent_obj;
    HilWindow window[HIL_BRIDGE_NUM_WINDOWS];
    qemu_irq irq[HIL_BRIDGE_NUM_IRQS];
    QEMUTimer *timer;
    bool in_timer_cb;       /* in hil_timer_cb: call_me_at only notes next_ns */
    int64_t next_ns;        /* the library's next event asked in the callback, -1: none */
    Clock *cpuclk;          /* set by the board: the clock SysTick counts */
    MemoryRegion *flash;    /* set by the board: main flash, a ROM device */
    struct NVICState *nvic; /* set by the board: whose enables say which lines wake the core */
    char *lib_path;
    char *config;
    bool fast_forward;      /* property fast-forward: polling loops run forward (hil_fastfwd.c) */
    void *dl;
    const hil_library *lib;
    void *inst;
    hil_host host;
};

/* Guest address at which MMIO window n must be mapped. */
hwaddr hil_bridge_window_base(int n);

/* Main flash as a ROM device: reads are direct, writes go to the library. */
#define HIL_BRIDGE_FLASH_BASE 0x08000000u
extern const MemoryRegionOps hil_bridge_flash_ops;

#endif
