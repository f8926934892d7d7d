/* SPDX-License-Identifier: BSD-3-Clause */
/* startup.c - vector table and reset for the semihosted tests on qemu's
 * mps2-an386: enable the FPU (CP10/CP11 full access), then newlib's _start
 * (rdimon crt0: zeroes .bss, sets up semihosting stdio, calls main, exit). */
#include <stdint.h>

extern void _start(void);
extern uint32_t __stack_top;
void pst_reset(void);
void pst_fault(void);

void pst_reset(void)
{
    *(volatile uint32_t *)0xE000ED88u |= (0xFu << 20); /* CPACR: CP10, CP11 */
    __asm volatile("dsb\n\tisb" ::: "memory");
    _start();
    for (;;) {
    }
}

/* any fault: report through semihosting SYS_EXIT with a failure reason */
void pst_fault(void)
{
    __asm volatile("mov r0, #0x18\n\tldr r1, =0x20024\n\tbkpt 0xab" ::: "r0", "r1", "memory");
    for (;;) {
    }
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&__stack_top, pst_reset, pst_fault, pst_fault,
    pst_fault, pst_fault, pst_fault, 0, 0, 0, 0, pst_fault, pst_fault, 0, pst_fault, pst_fault,
};
