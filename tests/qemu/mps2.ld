/* SPDX-License-Identifier: BSD-3-Clause */
/* mps2.ld - memory map of qemu's mps2-an386 (Cortex-M4F) for the semihosted
 * test binaries: code and data in the 4 MiB ZBT SRAM1 at 0 (qemu loads the
 * ELF there directly, so .data needs no copy), stack at the top of SRAM2/3. */
MEMORY
{
    SRAM1 (rwx) : ORIGIN = 0x00000000, LENGTH = 4M
    SRAM2 (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(pst_reset)
__stack = ORIGIN(SRAM2) + LENGTH(SRAM2);
_stack = __stack;
__stack_top = __stack;
SECTIONS
{
    .vectors : { KEEP(*(.vectors)) } > SRAM1
    .text : {
        *(.text .text.*)
        KEEP(*(.init)) KEEP(*(.fini))
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > SRAM1
    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > SRAM1
    .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > SRAM1
    .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array)) PROVIDE_HIDDEN(__preinit_array_end = .); } > SRAM1
    .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) PROVIDE_HIDDEN(__init_array_end = .); } > SRAM1
    .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array)) PROVIDE_HIDDEN(__fini_array_end = .); } > SRAM1
    .data : { *(.data .data.*) . = ALIGN(4); } > SRAM1
    .bss (NOLOAD) : {
        __bss_start__ = .; __bss_start = .;
        *(.bss .bss.*) *(COMMON)
        . = ALIGN(8);
        __bss_end__ = .; _bss_end__ = .;
    } > SRAM1
    end = .; _end = .; __end__ = .;
    __heap_limit = ORIGIN(SRAM1) + LENGTH(SRAM1);
}
