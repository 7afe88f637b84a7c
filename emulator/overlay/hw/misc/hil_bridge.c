/* SPDX-License-Identifier: GPL-2.0-or-later */
/*
 * hil-bridge: forwards a bus window to a dlopen()ed peripherals library
 * (hilbench, peripherals/include/hil/bridge_abi.h) and gives that library
 * NVIC lines, a virtual-clock timer, the guest PC and the core's sleeps
 * (WFI, sleep-on-exit, with SCR.SLEEPDEEP).  It models nothing itself:
 * every register lives in the library.
 */
#include "qemu/osdep.h"
#include "qapi/error.h"
#include "qemu/log.h"
#include "qemu/timer.h"
#include "qemu/main-loop.h"
#include "hw/sysbus.h"
#include "hw/irq.h"
#include "hw/qdev-properties.h"
#include "hw/qdev-clock.h"
#include "hw/clock.h"
#include "hw/core/cpu.h"
#include "exec/exec-all.h"
#include "cpu.h"
#include "sysemu/runstate.h"
#include "sysemu/cpu-timers.h"
#include "exec/address-spaces.h"
#include "hw/misc/hil_bridge.h"
#include "hw/misc/hil_fastfwd.h"
#include "hw/intc/armv7m_nvic.h"
#include <dlfcn.h>

/* Bus windows forwarded to the library, absolute guest addresses. */
static const struct {
    hwaddr base;
    uint64_t size;
    const char *name;
} hil_windows[HIL_BRIDGE_NUM_WINDOWS] = {
    { 0x1FFFF000u, 0x1000u, "hil-bridge.sysmem" },      /* UID, flash size, option bytes */
    { 0x40000000u, 0x08002000u, "hil-bridge.periph" },  /* APB, AHB1, AHB2 (GPIO) */
};

/*
 * The bus windows do not take the BQL for each access (MemoryRegion.
 * io_without_bql, patches/0004): only the vCPU thread calls into the library (MMIO from
 * translated code; its virtual timer runs in that thread too, with the BQL,
 * see patches/0001), and resets run while the vCPU is paused.  What the
 * library asks of the rest of QEMU (NVIC lines, the CPU clock, flash
 * contents, reset and shutdown requests) takes the BQL here, if not held.
 */
static bool bql_take(void)
{
    if (qemu_mutex_iothread_locked()) {
        return false;
    }
    qemu_mutex_lock_iothread();
    return true;
}

static void bql_give(bool taken)
{
    if (taken) {
        qemu_mutex_unlock_iothread();
    }
}

static void hil_set_irq(void *ctx, unsigned line, int level)
{
    HilBridgeState *s = ctx;
    if (line < HIL_BRIDGE_NUM_IRQS) {
        bool taken = bql_take();
        qemu_set_irq(s->irq[line], level);
        bql_give(taken);
    }
}

static void hil_call_me_at(void *ctx, int64_t when_ns)
{
    HilBridgeState *s = ctx;
    if (s->in_timer_cb) {  /* the callback arms the timer, or skips to when_ns, once it returns */
        s->next_ns = when_ns;
        return;
    }
    /* The library asks after every access; re-arming an unchanged timer costs a list update. */
    if (timer_pending(s->timer) && timer_expire_time_ns(s->timer) == when_ns) {
        return;
    }
    timer_mod(s->timer, when_ns);
}

static uint32_t hil_guest_pc(void *ctx)
{
    uint64_t data[TARGET_INSN_START_WORDS];
    if (current_cpu && current_cpu->mem_io_pc &&
        cpu_unwind_state_data(current_cpu, current_cpu->mem_io_pc, data)) {
        /* As arm_restore_state_to_opc: PC-relative TBs record only the page offset. */
        if (TARGET_TB_PCREL) {
            CPUARMState *env = &ARM_CPU(current_cpu)->env;
            return (uint32_t)((env->regs[15] & TARGET_PAGE_MASK) | data[0]);
        }
        return (uint32_t)data[0];
    }
    return 0;
}

static void hil_set_cpu_clock_hz(void *ctx, uint64_t hz)
{
    HilBridgeState *s = ctx;
    if (s->cpuclk) {
        bool taken = bql_take();
        clock_update_hz(s->cpuclk, hz);
        bql_give(taken);
    }
}

static void hil_request_reset(void *ctx)
{
    bool taken = bql_take();
    qemu_system_reset_request(SHUTDOWN_CAUSE_GUEST_RESET);
    bql_give(taken);
}

/*
 * The run's end: the vCPU stops at once, not when the main loop gets round to the request
 * (it ran on for a wall-time-dependent stretch, which the coverage plugin counted).
 */
static void hil_request_shutdown(void *ctx)
{
    bool taken = bql_take();
    qemu_system_shutdown_request(SHUTDOWN_CAUSE_GUEST_SHUTDOWN);
    if (current_cpu) {
        current_cpu->stop = true;
        cpu_exit(current_cpu);
    }
    bql_give(taken);
}

static int hil_mem_read(void *ctx, uint32_t addr, void *buf, unsigned len)
{
    return address_space_read(&address_space_memory, addr, MEMTXATTRS_UNSPECIFIED, buf, len) == MEMTX_OK ? 0 : -1;
}

static int hil_mem_write(void *ctx, uint32_t addr, const void *buf, unsigned len)
{
    return address_space_write(&address_space_memory, addr, MEMTXATTRS_UNSPECIFIED, buf, len) == MEMTX_OK ? 0 : -1;
}

static int hil_flash_store(void *ctx, uint32_t offset, const void *buf, unsigned len)
{
    HilBridgeState *s = ctx;
    if (!s->flash || offset > memory_region_size(s->flash) ||
        len > memory_region_size(s->flash) - offset) {
        return -1;
    }
    bool taken = bql_take();
    memcpy((uint8_t *)memory_region_get_ram_ptr(s->flash) + offset, buf, len);
    memory_region_flush_rom_device(s->flash, offset, len);  /* drops stale TBs */
    bql_give(taken);
    return 0;
}

static void hil_cpu_stats(void *ctx, uint64_t *instructions, uint64_t *sleeps)
{
    *instructions = icount_enabled() ? (uint64_t)icount_get_raw() : 0;
    *sleeps = icount_vcpu_warps;  /* emulator/patches/0002 */
}

/* NVIC_ISER's bit for the line (ARMv6-M B3.4.3); the NMI cannot be disabled. */
static int hil_irq_enabled(void *ctx, unsigned line)
{
    HilBridgeState *s = ctx;
    if (line == HIL_BRIDGE_IRQ_NMI || !s->nvic) {
        return 1;
    }
    return line < HIL_BRIDGE_IRQ_NMI && s->nvic->vectors[NVIC_INTERNAL_VECTORS + line].enabled;
}

/*
 * The core goes to sleep (target/arm's sleep hook, patches/0009): a WFI with nothing
 * pending, a WFE, or sleep-on-exit.  Called from the vCPU thread with the instruction
 * counter at the sleeping instruction, so the virtual clock reads its time.
 */
static void hil_on_sleep(void *opaque, bool deep, bool on_exit, bool wfe)
{
    HilBridgeState *s = opaque;
    unsigned how = (deep ? HIL_SLEEP_DEEP : 0u) | (on_exit ? HIL_SLEEP_ON_EXIT : 0u) |
                   (wfe ? HIL_SLEEP_WFE : 0u);
    if (s->inst) {
        s->lib->on_sleep(s->inst, qemu_clock_get_ns(QEMU_CLOCK_VIRTUAL), how);
    }
}

/* hil-fastfwd's questions (hw/misc/hil_fastfwd.c): a bridge register's value and how long it holds. */
bool hil_bridge_peek_stable(HilBridgeState *s, uint32_t addr, unsigned size, uint32_t pc,
                            uint32_t *value, int64_t *stable_until_ns)
{
    for (int i = 0; i < HIL_BRIDGE_NUM_WINDOWS; i++) {
        if (addr >= hil_windows[i].base && addr - hil_windows[i].base < hil_windows[i].size) {
            return s->inst && s->lib->peek_stable(s->inst, addr, size, pc, qemu_clock_get_ns(QEMU_CLOCK_VIRTUAL),
                                                  value, stable_until_ns) == 1;
        }
    }
    return false;
}

void hil_bridge_reads_skipped(HilBridgeState *s, uint32_t addr, unsigned size, uint32_t pc, uint64_t count)
{
    if (s->inst) {
        s->lib->reads_skipped(s->inst, addr, size, pc, count, qemu_clock_get_ns(QEMU_CLOCK_VIRTUAL));
    }
}

static MemTxResult hil_read(void *opaque, hwaddr offset, uint64_t *data,
                            unsigned size, MemTxAttrs attrs)
{
    HilWindow *w = opaque;
    HilBridgeState *s = w->bridge;
    uint32_t value = 0;
    int rc = s->lib->read(s->inst, (uint32_t)(w->base + offset), size,
                          qemu_clock_get_ns(QEMU_CLOCK_VIRTUAL), &value);
    *data = value;
    return rc == HIL_BUS_OK ? MEMTX_OK : MEMTX_ERROR;
}

static MemTxResult hil_write(void *opaque, hwaddr offset, uint64_t data,
                             unsigned size, MemTxAttrs attrs)
{
    HilWindow *w = opaque;
    HilBridgeState *s = w->bridge;
    int rc = s->lib->write(s->inst, (uint32_t)(w->base + offset), size,
                           (uint32_t)data, qemu_clock_get_ns(QEMU_CLOCK_VIRTUAL));
    return rc == HIL_BUS_OK ? MEMTX_OK : MEMTX_ERROR;
}

static const MemoryRegionOps hil_ops = {
    .read_with_attrs = hil_read,
    .write_with_attrs = hil_write,
    .endianness = DEVICE_LITTLE_ENDIAN,
    .valid.min_access_size = 1,
    .valid.max_access_size = 4,
    .impl.min_access_size = 1,
    .impl.max_access_size = 4,
};

/* Writes to main flash (programming, or a stray store): the library decides. */
static MemTxResult hil_flash_write(void *opaque, hwaddr offset, uint64_t data,
                                   unsigned size, MemTxAttrs attrs)
{
    HilBridgeState *s = opaque;
    int rc = s->lib->write(s->inst, (uint32_t)(HIL_BRIDGE_FLASH_BASE + offset), size,
                           (uint32_t)data, qemu_clock_get_ns(QEMU_CLOCK_VIRTUAL));
    return rc == HIL_BUS_OK ? MEMTX_OK : MEMTX_ERROR;
}

/* Only used outside ROMD mode, which the board never leaves. */
static MemTxResult hil_flash_read(void *opaque, hwaddr offset, uint64_t *data,
                                  unsigned size, MemTxAttrs attrs)
{
    HilBridgeState *s = opaque;
    *data = 0;
    memcpy(data, (uint8_t *)memory_region_get_ram_ptr(s->flash) + offset, size);
    return MEMTX_OK;
}

const MemoryRegionOps hil_bridge_flash_ops = {
    .read_with_attrs = hil_flash_read,
    .write_with_attrs = hil_flash_write,
    .endianness = DEVICE_LITTLE_ENDIAN,
    .valid.min_access_size = 1,
    .valid.max_access_size = 4,
    .impl.min_access_size = 1,
    .impl.max_access_size = 4,
};

/*
 * While the core sleeps, the library's events (a USART byte fed by DMA, an
 * I2C byte) follow one another with nothing for the guest to do in between.
 * If nothing else in QEMU is due first and no event has woken the core, the
 * clock goes straight on to the library's next event (patches/0005): the warp
 * the vCPU loop would make next, without the trip round it.
 */
static void hil_timer_cb(void *opaque)
{
    HilBridgeState *s = opaque;
    int64_t now = qemu_clock_get_ns(QEMU_CLOCK_VIRTUAL);

    /* The timer has fired and is not armed: what the library asks for is noted, not armed. */
    s->in_timer_cb = true;
    for (;;) {
        s->next_ns = -1;
        s->lib->on_timer(s->inst, now);
        if (s->next_ns < 0 || !icount_skip_idle_to(s->next_ns)) {
            break;
        }
        now = s->next_ns;
    }
    s->in_timer_cb = false;
    if (s->next_ns >= 0) {
        timer_mod(s->timer, s->next_ns);
    }
}

static void hil_bridge_reset(DeviceState *dev)
{
    HilBridgeState *s = HIL_BRIDGE(dev);
    if (s->inst) {
        s->lib->on_reset(s->inst, qemu_clock_get_ns(QEMU_CLOCK_VIRTUAL));
    }
}

static void hil_bridge_realize(DeviceState *dev, Error **errp)
{
    HilBridgeState *s = HIL_BRIDGE(dev);
    char err[512] = "";

    if (!s->lib_path || !*s->lib_path) {
        error_setg(errp, "hil-bridge: property 'lib' (peripherals library) is required");
        return;
    }
    s->dl = dlopen(s->lib_path, RTLD_NOW | RTLD_LOCAL);
    if (!s->dl) {
        error_setg(errp, "hil-bridge: cannot load %s: %s", s->lib_path, dlerror());
        return;
    }
    hil_bridge_entry_fn entry = (hil_bridge_entry_fn)dlsym(s->dl, HIL_BRIDGE_ENTRY);
    if (!entry) {
        error_setg(errp, "hil-bridge: %s has no %s()", s->lib_path, HIL_BRIDGE_ENTRY);
        return;
    }
    s->lib = entry();
    if (!s->lib || s->lib->abi_version != HIL_BRIDGE_ABI_VERSION) {
        error_setg(errp, "hil-bridge: %s speaks ABI %u, this QEMU speaks %u",
                   s->lib_path, s->lib ? s->lib->abi_version : 0u,
                   HIL_BRIDGE_ABI_VERSION);
        return;
    }
    s->host = (hil_host){
        .ctx = s,
        .set_irq = hil_set_irq,
        .call_me_at = hil_call_me_at,
        .guest_pc = hil_guest_pc,
        .set_cpu_clock_hz = hil_set_cpu_clock_hz,
        .request_reset = hil_request_reset,
        .request_shutdown = hil_request_shutdown,
        .mem_read = hil_mem_read,
        .mem_write = hil_mem_write,
        .flash_store = hil_flash_store,
        .cpu_stats = hil_cpu_stats,
        .irq_enabled = hil_irq_enabled,
    };
    s->timer = timer_new_ns(QEMU_CLOCK_VIRTUAL, hil_timer_cb, s);
    s->inst = s->lib->create(&s->host, s->config ? s->config : "", err, sizeof(err));
    if (!s->inst) {
        error_setg(errp, "hil-bridge: %s", err[0] ? err : "library refused to start");
        return;
    }
    arm_m_set_sleep_hook(hil_on_sleep, s);
    hil_fastfwd_start(s, s->fast_forward);
}

static void hil_bridge_init(Object *obj)
{
    HilBridgeState *s = HIL_BRIDGE(obj);
    SysBusDevice *sbd = SYS_BUS_DEVICE(obj);

    for (int i = 0; i < HIL_BRIDGE_NUM_WINDOWS; i++) {
        s->window[i].bridge = s;
        s->window[i].base = hil_windows[i].base;
        memory_region_init_io(&s->window[i].mr, obj, &hil_ops, &s->window[i],
                              hil_windows[i].name, hil_windows[i].size);
        s->window[i].mr.io_without_bql = true;  /* patches/0004 */
        sysbus_init_mmio(sbd, &s->window[i].mr);
    }
    for (int i = 0; i < HIL_BRIDGE_NUM_IRQS; i++) {
        sysbus_init_irq(sbd, &s->irq[i]);
    }
}

hwaddr hil_bridge_window_base(int n)
{
    return hil_windows[n].base;
}

static void hil_bridge_finalize(Object *obj)
{
    HilBridgeState *s = HIL_BRIDGE(obj);
    if (s->inst) {
        arm_m_set_sleep_hook(NULL, NULL);
        hil_fastfwd_stop();
        s->lib->destroy(s->inst);
        s->inst = NULL;
    }
}

static Property hil_bridge_properties[] = {
    DEFINE_PROP_STRING("lib", HilBridgeState, lib_path),
    DEFINE_PROP_STRING("config", HilBridgeState, config),
    DEFINE_PROP_BOOL("fast-forward", HilBridgeState, fast_forward, true),  /* hw/misc/hil_fastfwd.c */
    DEFINE_PROP_END_OF_LIST(),
};

static void hil_bridge_class_init(ObjectClass *klass, void *data)
{
    DeviceClass *dc = DEVICE_CLASS(klass);
    dc->realize = hil_bridge_realize;
    dc->reset = hil_bridge_reset;
    dc->desc = "hilbench peripherals bridge";
    device_class_set_props(dc, hil_bridge_properties);
}

static const TypeInfo hil_bridge_info = {
    .name = TYPE_HIL_BRIDGE,
    .parent = TYPE_SYS_BUS_DEVICE,
    .instance_size = sizeof(HilBridgeState),
    .instance_init = hil_bridge_init,
    .instance_finalize = hil_bridge_finalize,
    .class_init = hil_bridge_class_init,
};

static void hil_bridge_register_types(void)
{
    type_register_static(&hil_bridge_info);
}

type_init(hil_bridge_register_types)
