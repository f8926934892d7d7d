/* SPDX-License-Identifier: BSD-3-Clause */
/* strnum.c - strict decimal numbers from text. See strnum.h. */
#include "strnum.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int strnum_double(const char *s, double *out)
{
    char *end;
    double v;
    if (s == NULL || *s == '\0' || *s == ' ' || *s == '\t' || *s == '\n' || *s == '\r' ||
        *s == '\f' || *s == '\v')
        return STRNUM_BAD;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0') return STRNUM_BAD;
    if (!isfinite(v)) return STRNUM_NONFINITE; /* nan, inf, infinity, 1e999 */
    /* strtod also reads hexadecimal ("0x1p3"): not a number in a params file */
    if (strspn(s, "0123456789+-.eE") != strlen(s)) return STRNUM_BAD;
    *out = v;
    return STRNUM_OK;
}

int strnum_uint(const char *s, uint64_t max, uint64_t *out)
{
    uint64_t v = 0;
    if (s == NULL || *s == '\0') return -1;
    for (; *s != '\0'; s++) {
        unsigned d;
        if (*s < '0' || *s > '9') return -1;
        d = (unsigned)(*s - '0');
        if (d > max || v > (max - d) / 10) return -1;
        v = v * 10 + d;
    }
    *out = v;
    return 0;
}
