/* SPDX-License-Identifier: GPL-2.0-or-later */
/*
 * stm32f072-rig: an STM32F072RB (RM0091) whose peripherals are served by the
 * hilbench peripherals library through the hil-bridge device.
 * Memory map per the STM32F072 datasheet, section 5 (memory mapping):
 * flash 128 KiB at 0x08000000 (aliased at 0 for boot from main flash),
 * SRAM 16 KiB at 0x20000000.  Core, NVIC and SysTick are QEMU's own.
 * Flash is a ROM device: the guest reads it directly; its writes go to the
 * library's flash interface model (programming, erase), RM0091 section 3.
 * -kernel takes the raw flash contents (a .bin from 0x08000000); they are
 * placed once at start-up, so what the firmware programs survives a system
 * reset, as on the chip.
 */
#include "qemu/osdep.h"
#include "qapi/error.h"
#include "qemu/units.h"
#include "qemu/error-report.h"
#include "hw/boards.h"
#include "hw/qdev-properties.h"
#include "hw/qdev-clock.h"
#include "hw/clock.h"
#include "hw/arm/armv7m.h"
#include "hw/arm/boot.h"
#include "exec/address-spaces.h"
#include "hw/misc/hil_bridge.h"
#include "qom/object.h"

#define STM32F072_FLASH_BASE 0x08000000u
#define STM32F072_FLASH_SIZE (128 * KiB)
#define STM32F072_SRAM_BASE 0x20000000u
#define STM32F072_SRAM_SIZE (16 * KiB)
#define STM32F072_NUM_IRQ 32
#define STM32F072_HSI_HZ 8000000u /* SYSCLK after reset: HSI (RM0091 6.2) */
#define STM32F072_FLASH_ERASED 0xFF  /* erased flash reads all ones (RM0091 3.2.2) */

struct Stm32f072RigMachineState {
    MachineState parent_obj;
    ARMv7MState armv7m;
    MemoryRegion flash;
    MemoryRegion flash_alias;
    MemoryRegion sram;
    Clock *hclk;
    Clock *refclk;
    char *periph_lib;
    char *periph_config;
};

#define TYPE_STM32F072_RIG_MACHINE MACHINE_TYPE_NAME("stm32f072-rig")
OBJECT_DECLARE_SIMPLE_TYPE(Stm32f072RigMachineState, STM32F072_RIG_MACHINE)

/* Copies the raw image into flash; the rest of flash reads erased. */
static void stm32f072_rig_load_flash(MemoryRegion *flash, const char *path)
{
    uint8_t *array = memory_region_get_ram_ptr(flash);
    memset(array, STM32F072_FLASH_ERASED, STM32F072_FLASH_SIZE);
    if (!path) {
        return;
    }
    gchar *data = NULL;
    gsize len = 0;
    GError *gerr = NULL;
    if (!g_file_get_contents(path, &data, &len, &gerr)) {
        error_report("stm32f072-rig: cannot read %s: %s", path, gerr->message);
        exit(1);
    }
    if (len >= 4 && memcmp(data, "\x7f" "ELF", 4) == 0) {
        error_report("stm32f072-rig: %s is an ELF file; -kernel takes the raw flash "
                     "contents from 0x%08x (objcopy -O binary)", path, STM32F072_FLASH_BASE);
        exit(1);
    }
    if (len > STM32F072_FLASH_SIZE) {
        error_report("stm32f072-rig: %s is %zu bytes, flash holds %u", path,
                     (size_t)len, (unsigned)STM32F072_FLASH_SIZE);
        exit(1);
    }
    memcpy(array, data, len);
    g_free(data);
}

static void stm32f072_rig_init(MachineState *machine)
{
    Stm32f072RigMachineState *s = STM32F072_RIG_MACHINE(machine);
    MemoryRegion *sysmem = get_system_memory();

    /*
     * HCLK, SYSCLK after the AHB prescaler (RM0091 6.2, figure 12), clocks the core and
     * SysTick's processor clock (CLKSOURCE=1); the RCC model sets it (set_cpu_clock_hz)
     * at every change of SYSCLK source, PLL or HPRE.  SysTick's external reference
     * (CLKSOURCE=0) is HCLK/8.
     */
    s->hclk = clock_new(OBJECT(machine), "HCLK");
    clock_set_hz(s->hclk, STM32F072_HSI_HZ);
    s->refclk = clock_new(OBJECT(machine), "REFCLK");
    clock_set_mul_div(s->refclk, 8, 1);
    clock_set_source(s->refclk, s->hclk);

    DeviceState *bridge = qdev_new(TYPE_HIL_BRIDGE);
    /*
     * Flash and SRAM have no device as owner (a machine is not one: these calls cast the
     * owner to DEVICE for the RAM's migration name), as other boards' system memory.
     */
    memory_region_init_rom_device(&s->flash, NULL, &hil_bridge_flash_ops,
                                  bridge, "stm32f072.flash", STM32F072_FLASH_SIZE,
                                  &error_fatal);
    memory_region_init_alias(&s->flash_alias, OBJECT(machine), "stm32f072.flash.alias",
                             &s->flash, 0, STM32F072_FLASH_SIZE);
    memory_region_add_subregion(sysmem, STM32F072_FLASH_BASE, &s->flash);
    memory_region_add_subregion(sysmem, 0, &s->flash_alias);
    memory_region_init_ram(&s->sram, NULL, "stm32f072.sram",
                           STM32F072_SRAM_SIZE, &error_fatal);
    memory_region_add_subregion(sysmem, STM32F072_SRAM_BASE, &s->sram);

    object_initialize_child(OBJECT(machine), "armv7m", &s->armv7m, TYPE_ARMV7M);
    DeviceState *armv7m = DEVICE(&s->armv7m);
    qdev_prop_set_uint32(armv7m, "num-irq", STM32F072_NUM_IRQ);
    qdev_prop_set_string(armv7m, "cpu-type", ARM_CPU_TYPE_NAME("cortex-m0"));
    qdev_connect_clock_in(armv7m, "cpuclk", s->hclk);
    qdev_connect_clock_in(armv7m, "refclk", s->refclk);
    object_property_set_link(OBJECT(&s->armv7m), "memory", OBJECT(sysmem), &error_abort);
    sysbus_realize(SYS_BUS_DEVICE(&s->armv7m), &error_fatal);

    HIL_BRIDGE(bridge)->cpuclk = s->hclk;
    HIL_BRIDGE(bridge)->flash = &s->flash;
    HIL_BRIDGE(bridge)->nvic = &s->armv7m.nvic;
    qdev_prop_set_string(bridge, "lib", s->periph_lib ? s->periph_lib : "");
    qdev_prop_set_string(bridge, "config", s->periph_config ? s->periph_config : "");
    sysbus_realize_and_unref(SYS_BUS_DEVICE(bridge), &error_fatal);
    for (int i = 0; i < HIL_BRIDGE_NUM_WINDOWS; i++) {
        sysbus_mmio_map(SYS_BUS_DEVICE(bridge), i, hil_bridge_window_base(i));
    }
    for (int i = 0; i < STM32F072_NUM_IRQ; i++) {
        sysbus_connect_irq(SYS_BUS_DEVICE(bridge), i, qdev_get_gpio_in(armv7m, i));
    }
    sysbus_connect_irq(SYS_BUS_DEVICE(bridge), HIL_BRIDGE_IRQ_NMI, qdev_get_gpio_in_named(armv7m, "NMI", 0));

    stm32f072_rig_load_flash(&s->flash, machine->kernel_filename);
    /* No image for the loader: it would copy it back over flash at every reset. */
    armv7m_load_kernel(ARM_CPU(first_cpu), NULL, 0, STM32F072_FLASH_SIZE);
}

static char *rig_get_lib(Object *obj, Error **errp)
{
    return g_strdup(STM32F072_RIG_MACHINE(obj)->periph_lib);
}

static void rig_set_lib(Object *obj, const char *value, Error **errp)
{
    Stm32f072RigMachineState *s = STM32F072_RIG_MACHINE(obj);
    g_free(s->periph_lib);
    s->periph_lib = g_strdup(value);
}

static char *rig_get_config(Object *obj, Error **errp)
{
    return g_strdup(STM32F072_RIG_MACHINE(obj)->periph_config);
}

static void rig_set_config(Object *obj, const char *value, Error **errp)
{
    Stm32f072RigMachineState *s = STM32F072_RIG_MACHINE(obj);
    g_free(s->periph_config);
    s->periph_config = g_strdup(value);
}

static void stm32f072_rig_class_init(ObjectClass *oc, void *data)
{
    MachineClass *mc = MACHINE_CLASS(oc);
    mc->desc = "STM32F072RB flight controller on the hilbench rig (Cortex-M0)";
    mc->init = stm32f072_rig_init;
    mc->default_cpu_type = ARM_CPU_TYPE_NAME("cortex-m0");
    mc->default_ram_size = 0;
    object_class_property_add_str(oc, "lib", rig_get_lib, rig_set_lib);
    object_class_property_set_description(oc, "lib", "path of the hilbench peripherals library");
    object_class_property_add_str(oc, "config", rig_get_config, rig_set_config);
    object_class_property_set_description(oc, "config", "run configuration handed to the library");
}

static const TypeInfo stm32f072_rig_info = {
    .name = TYPE_STM32F072_RIG_MACHINE,
    .parent = TYPE_MACHINE,
    .instance_size = sizeof(Stm32f072RigMachineState),
    .class_init = stm32f072_rig_class_init,
};

static void stm32f072_rig_register(void)
{
    type_register_static(&stm32f072_rig_info);
}

type_init(stm32f072_rig_register)
