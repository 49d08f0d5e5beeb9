/*
 * mps2.ld — linker script for QEMU's Arm MPS2 FPGA images mps2-an385 (Cortex-M3) and
 * mps2-an386 (Cortex-M4F), which share one memory map (QEMU hw/arm/mps2.c):
 *
 *   0x00000000 .. 0x003fffff  ZBT SSRAM1, 4 MB: code and const data ("flash"; the vector
 *                             table sits at 0, where VTOR points at reset)
 *   0x20000000 .. 0x203fffff  ZBT SSRAM2/3, 4 MB: .data, .bss, the stack at the top
 *
 * QEMU's -kernel loads the ELF's segments at their load addresses, so .data's initial
 * values are in "flash" and the reset handler (startup.c) copies them, then zeroes .bss.
 * The stack is the top MPS2_STACK_BYTES of RAM (default 64 KB; -Wl,--defsym to change):
 * __stack_limit .. __stack_top, which mps2_stack_paint() / mps2_stack_lowest() use.
 */
ENTRY(mps2_reset)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

MPS2_STACK_BYTES = DEFINED(MPS2_STACK_BYTES) ? MPS2_STACK_BYTES : 64K;
__stack_top = ORIGIN(RAM) + LENGTH(RAM);
__stack_limit = __stack_top - MPS2_STACK_BYTES;

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        . = ALIGN(4);
    } > FLASH

    /* Apart from the code, so that a disassembly of .text holds only instructions. */
    .rodata :
    {
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    .data :
    {
        . = ALIGN(4);
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        __bss_start = .;
        *(.bss .bss.*)
        *(COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM

    ASSERT(__bss_end <= __stack_limit, "qemu-mps2: .data + .bss overlap the stack")
}
