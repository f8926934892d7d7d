/* SPDX-License-Identifier: BSD-3-Clause */
/* mps2_an386.ld - memory map of the Arm MPS2+ AN386 (Cortex-M4F) image, as
 * qemu-system-arm -M mps2-an386 models it: 4 MiB ZBT SRAM1 at 0 holds the
 * vector table and code, 4 MiB ZBT SRAM2/3 at 0x20000000 the data.
 * A real board with flash needs only the MEMORY lines changed. */
MEMORY
{
    CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_SIZE = DEFINED(STACK_SIZE) ? STACK_SIZE : 16K;
ENTRY(pst_fw_reset)

SECTIONS
{
    .text : {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > CODE
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE
    __data_load = LOADADDR(.data);
    .data : {
        . = ALIGN(4);
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM AT > CODE
    .bss (NOLOAD) : {
        . = ALIGN(4);
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        __bss_end = .;
    } > RAM
    /* no heap: pst and this example allocate nothing */
    .stack (NOLOAD) : {
        . = ALIGN(8);
        __stack_limit = .;
        . = . + STACK_SIZE;
        . = ALIGN(8);
        __stack_top = .;
    } > RAM
    end = .;   /* newlib's _sbrk symbol; nothing here calls it */
}
