/* SPDX-License-Identifier: BSD-3-Clause */
/* port.c - semihosting console/exit and the DWT cycle counter (fw.h). */
#include "fw.h"

/* last output, readable with a debugger when semihosting is off */
char pst_fw_log[1024];
static unsigned log_pos;

#define DEMCR (*(volatile uint32_t *)0xE000EDFCu)
#define DWT_CTRL (*(volatile uint32_t *)0xE0001000u)
#define DWT_CYCCNT (*(volatile uint32_t *)0xE0001004u)
#define DWT_LAR (*(volatile uint32_t *)0xE0001FB0u)
#define DEMCR_TRCENA (1u << 24)
#define DWT_CTRL_CYCCNTENA (1u << 0)
#define DWT_CTRL_NOCYCCNT (1u << 25)

#define SYS_WRITE0 0x04
#define SYS_EXIT 0x18
#define ADP_STOPPED_APPLICATION_EXIT 0x20026
#define ADP_STOPPED_RUNTIME_ERROR 0x20023

static int semihost(int op, const void *arg)
{
#if PST_FW_SEMIHOSTING
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
#else
    (void)op;
    (void)arg;
    return 0;
#endif
}

void pst_fw_puts(const char *s)
{
    const char *p;
    for (p = s; *p; p++) pst_fw_log[log_pos++ % sizeof pst_fw_log] = *p;
    (void)semihost(SYS_WRITE0, s);
}

/* "label value unit\n" without printf (no heap, no stdio) */
void pst_fw_put_int(const char *label, long value, const char *unit)
{
    char buf[96];
    char digits[24];
    unsigned long v = value < 0 ? 0ul - (unsigned long)value : (unsigned long)value;
    unsigned i = 0, n = 0;
    const char *p;
    for (p = label; *p && i < 60; p++) buf[i++] = *p;
    buf[i++] = ' ';
    if (value < 0) buf[i++] = '-';
    do {
        digits[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0 && n < sizeof digits);
    while (n > 0) buf[i++] = digits[--n];
    if (unit && *unit) {
        buf[i++] = ' ';
        for (p = unit; *p && i < sizeof buf - 2; p++) buf[i++] = *p;
    }
    buf[i++] = '\n';
    buf[i] = '\0';
    pst_fw_puts(buf);
}

void pst_fw_exit(int code)
{
    (void)semihost(SYS_EXIT, (const void *)(code == 0 ? ADP_STOPPED_APPLICATION_EXIT
                                                      : ADP_STOPPED_RUNTIME_ERROR));
    for (;;) __asm__ volatile("wfi");
}

int pst_fw_cycles_start(void)
{
    uint32_t a, b;
    volatile int spin;
    DEMCR |= DEMCR_TRCENA;
    DWT_LAR = 0xC5ACCE55u; /* unlock (needed on M7, ignored on M4) */
    if (DWT_CTRL & DWT_CTRL_NOCYCCNT) return 0;
    DWT_CYCCNT = 0;
    DWT_CTRL |= DWT_CTRL_CYCCNTENA;
    a = DWT_CYCCNT;
    for (spin = 0; spin < 100; spin++) {
    }
    b = DWT_CYCCNT;
    return b != a;
}

uint32_t pst_fw_cycles(void) { return DWT_CYCCNT; }
