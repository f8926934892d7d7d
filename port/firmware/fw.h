/* SPDX-License-Identifier: BSD-3-Clause */
/* fw.h - the port layer of the firmware example: console, exit, cycle counter. */
#ifndef PST_FW_H
#define PST_FW_H

#include <stdint.h>

/* Console and exit through Arm semihosting (qemu -semihosting, or a debug
 * probe). PST_FW_SEMIHOSTING=0 for a board without a debugger attached: a
 * semihosting call there is a breakpoint that stops the core; output then goes
 * to the pst_fw_log ring buffer only (read it with the debugger). */
#ifndef PST_FW_SEMIHOSTING
#define PST_FW_SEMIHOSTING 1
#endif

void pst_fw_puts(const char *s);
void pst_fw_put_int(const char *label, long value, const char *unit);
void pst_fw_exit(int code) __attribute__((noreturn));

/* DWT cycle counter. pst_fw_cycles_start() returns 1 when CYCCNT is present and
 * counting (DWT_CTRL.NOCYCCNT clear and the count advancing); qemu does not
 * model the DWT, so the caller must not report cycle figures otherwise. */
int pst_fw_cycles_start(void);
uint32_t pst_fw_cycles(void);

/* Bytes of stack touched since reset (the painted area that was overwritten). */
uint32_t pst_fw_stack_used(void);

#endif /* PST_FW_H */
