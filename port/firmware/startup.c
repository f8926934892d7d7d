/* SPDX-License-Identifier: BSD-3-Clause */
/* startup.c - minimal Cortex-M4F start-up for the pst firmware example:
 * vector table, reset handler (FPU on, .data copied, .bss zeroed, stack painted
 * for the high-water mark), fault handler. No C library start-up code. */
#include <stdint.h>

#include "fw.h"

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_limit[], __stack_top[];
int main(void);
void pst_fw_reset(void);
void pst_fw_fault(void);

#define CPACR (*(volatile uint32_t *)0xE000ED88u)
#define STACK_PAINT 0x5A5AA5A5u

/* Cortex-M vector table: initial stack pointer, reset, NMI, HardFault, ... */
__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)__stack_top, pst_fw_reset, pst_fw_fault, pst_fw_fault,
    pst_fw_fault, pst_fw_fault, pst_fw_fault,
};

void pst_fw_reset(void)
{
    uint32_t *p;
    uint32_t *sp;
    /* CP10/CP11 full access before any floating-point instruction */
    CPACR |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (p = __data_start; p < __data_end; p++) *p = __data_load[p - __data_start];
    for (p = __bss_start; p < __bss_end; p++) *p = 0;
    /* paint the unused stack below the current frame (256 bytes of margin) */
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    for (p = __stack_limit; p < sp - 64; p++) *p = STACK_PAINT;
    pst_fw_exit(main());
}

uint32_t pst_fw_stack_used(void)
{
    const uint32_t *p = __stack_limit;
    while (p < __stack_top && *p == STACK_PAINT) p++;
    return (uint32_t)((uintptr_t)__stack_top - (uintptr_t)p);
}

void pst_fw_fault(void)
{
    pst_fw_puts("fault\n");
    pst_fw_exit(3);
}
