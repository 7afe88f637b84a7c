/* SPDX-License-Identifier: MIT */
/* Linker script for the STM32F072RB: 128 KiB flash at 0x08000000 (aliased at 0 on
   boot from main flash), 16 KiB SRAM at 0x20000000 (RM0091 §2.2.2, §2.5).
   Only flash holds file contents; RAM-only sections have load address = run address. */

ENTRY(Reset_Handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 126K
    PARAMS (r)  : ORIGIN = 0x0801F800, LENGTH = 2K   /* parameter page: flash_page.hpp kParamPage */
    RAM   (rw)  : ORIGIN = 0x20000000, LENGTH = 16K
}

/* Stack at the top of SRAM, full-descending; at least this much must stay free. */
_stack_reserve = 2K;
_estack = ORIGIN(RAM) + LENGTH(RAM);
_ram_start = ORIGIN(RAM);
_ram_end = ORIGIN(RAM) + LENGTH(RAM);
__image_start = ORIGIN(FLASH);

SECTIONS
{
    .isr_vector : ALIGN(4)
    {
        KEEP(*(.isr_vector))
        . = ALIGN(4);
    } > FLASH

    .text : ALIGN(4)
    {
        *(.text .text.*)
        *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
        . = ALIGN(4);
    } > FLASH

    .rodata : ALIGN(4)
    {
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    /* Unwind tables from libgcc/newlib objects; the firmware itself has no exceptions. */
    .ARM.extab : ALIGN(4)
    {
        *(.ARM.extab* .gnu.linkonce.armextab.*)
    } > FLASH
    .ARM.exidx : ALIGN(4)
    {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > FLASH

    .preinit_array : ALIGN(4)
    {
        __preinit_array_start = .;
        KEEP(*(.preinit_array*))
        __preinit_array_end = .;
    } > FLASH
    .init_array : ALIGN(4)
    {
        __init_array_start = .;
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array*))
        __init_array_end = .;
        . = ALIGN(4);
    } > FLASH

    /* Initialised data: runs in RAM, loaded from flash by Reset_Handler. */
    .data : ALIGN(4)
    {
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH
    _sidata = LOADADDR(.data);

    /* The image trailer (link/image_trailer_layout.hpp): magic, length, CRC-32 of every image
       byte before it. Last in flash, after the .data load image, so that it ends the
       image; cmake/seal_image.py fills it in after linking. */
    .image_trailer : ALIGN(4)
    {
        KEEP(*(.image_trailer))
    } > FLASH

    .bss (NOLOAD) : ALIGN(4)
    {
        _sbss = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM AT > RAM

    /* Survives a reset: not zeroed, not loaded (fault record). */
    .noinit (NOLOAD) : ALIGN(4)
    {
        *(.noinit .noinit.*)
        . = ALIGN(4);
    } > RAM AT > RAM

    /* Reserves the stack so that the link fails when data + bss + stack exceed SRAM. */
    .stack (NOLOAD) : ALIGN(8)
    {
        _sstack = .;  /* lowest address the stack may reach: painted at reset (stack_watermark) */
        . = . + _stack_reserve;
    } > RAM AT > RAM

    /* The firmware never exits: destructors and exit handlers are not kept. */
    /DISCARD/ :
    {
        *(.fini_array*)
        *(.fini)
    }

    .ARM.attributes 0 : { *(.ARM.attributes) }
}

ASSERT(_estack == ORIGIN(RAM) + LENGTH(RAM), "initial SP must be the top of SRAM")
ASSERT(ADDR(.isr_vector) == ORIGIN(FLASH), "vector table must start the flash")
ASSERT(_sidata % 4 == 0, ".data load address must be word aligned")
ASSERT(SIZEOF(.image_trailer) == 12, "the image trailer is 12 bytes (link/image_trailer_layout.hpp)")
ASSERT(ADDR(.image_trailer) == LOADADDR(.data) + SIZEOF(.data), "the image trailer must follow the .data load image")
