/* Detune firmware, Cortex-M7 link-only image: a typical 1 MB flash / 512 KB
 * RAM part (STM32H7-class: flash at 0x08000000, AXI SRAM at 0x24000000).
 * Written for firmware/arm/ (`make firmware-arm`); there is no C runtime
 * start-up (-nostartfiles). The firmware has no initialised or zeroed data
 * (check_map.py verifies it object by object); newlib's libm wrappers bring
 * errno's re-entrancy block (_impure_ptr, ~1 KB of .data), which main.c's
 * reset handler copies from flash with the symbols below. */
ENTRY(Reset_Handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x24000000, LENGTH = 512K
}

/* Stack reserved at the top of RAM; the stack report checks the worst case
 * of the bridge cycle against it. */
__stack_size = 16K;

SECTIONS
{
    .isr_vector ORIGIN(FLASH) :
    {
        KEEP(*(.isr_vector))
    } > FLASH

    .text :
    {
        . = ALIGN(4);
        *(.text .text.*)
        *(.glue_7 .glue_7t .vfp11_veneer .v4_bx)
        . = ALIGN(4);
    } > FLASH

    .rodata :
    {
        . = ALIGN(8);
        *(.rodata .rodata.*)
        . = ALIGN(8);
    } > FLASH

    /* Unwind tables: the firmware is C built with -fno-exceptions; whatever a
     * library object brings is kept here so that its size is visible (the
     * map check fails on any unwinder or personality routine). */
    .ARM.exidx :
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH

    .data :
    {
        . = ALIGN(8);
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(8);
        _edata = .;
    } > RAM AT > FLASH
    _sidata = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(8);
        _sbss = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(8);
        _ebss = .;
    } > RAM

    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        . = . + __stack_size;
        . = ALIGN(8);
    } > RAM
    _estack = ORIGIN(RAM) + LENGTH(RAM);
    ASSERT(ADDR(.stack) + SIZEOF(.stack) <= _estack, "RAM overflow: data + bss + stack do not fit")

    /DISCARD/ :
    {
        *(.comment .note.* .ARM.attributes.unused)
    }
}
