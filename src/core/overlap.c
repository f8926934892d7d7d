/* SPDX-License-Identifier: BSD-3-Clause */
/* overlap.c - the address-range test behind the entry checks that reject
 * outputs overlapping inputs (core.h). */
#include <stdint.h>

#include "core/core.h"

int pst_overlaps(const void *a, size_t na, const void *b, size_t nb)
{
    uintptr_t x = (uintptr_t)a, y = (uintptr_t)b;
    if (a == NULL || b == NULL || na == 0u || nb == 0u) return 0;
    return x < y + nb && y < x + na;
}

int pst_overlaps_any(const void *const *p, const size_t *len, int nout, int n)
{
    int i, j;
    for (i = 0; i < nout; i++) /* bound: nout <= n, a caller's short list */
        for (j = 0; j < n; j++)
            if (j != i && pst_overlaps(p[i], len[i], p[j], len[j])) return 1;
    return 0;
}
