/* SPDX-License-Identifier: BSD-3-Clause */
/* strnum.h - strict decimal numbers from text, shared by the pst command-line
 * tool (port/cli: params, measured data, options) and the offline tools
 * (cohort files, seeds), so both accept exactly the same spellings. */
#ifndef PST_STUDY_STRNUM_H
#define PST_STUDY_STRNUM_H

#include <stdint.h>

/* A decimal number: the whole string is consumed by strtod, no leading or
 * trailing blanks, no hexadecimal. Returns STRNUM_OK, STRNUM_BAD (not a
 * number) or STRNUM_NONFINITE (nan, inf, or overflows a double); *out is set
 * only for STRNUM_OK. */
#define STRNUM_OK 0
#define STRNUM_BAD 1
#define STRNUM_NONFINITE 2
int strnum_double(const char *s, double *out);

/* Unsigned decimal integer, digits only, <= max. Returns 0, or -1 (*out unchanged). */
int strnum_uint(const char *s, uint64_t max, uint64_t *out);

#endif /* PST_STUDY_STRNUM_H */
