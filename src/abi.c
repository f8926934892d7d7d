/* SPDX-License-Identifier: BSD-3-Clause */
/* abi.c - struct sizes and ABI version of the built library (pst_abi.h). */
#include "core/core.h"
#include "pst.h"

/* the library's own PST_ABI_SIZES; its length must be PST_ABI_SIZES_COUNT */
static const unsigned long abi_sizes[] = PST_ABI_SIZES;
typedef char pst_abi_count_matches[(sizeof abi_sizes / sizeof abi_sizes[0] == PST_ABI_SIZES_COUNT) ? 1 : -1];
/* the last pst_abi_kind is the last entry: a kind added without its size (or
 * the reverse) fails here */
typedef char pst_abi_last_kind_matches[(PST_ABI_KNEE_DIAG_WORK + 1 == PST_ABI_SIZES_COUNT) ? 1 : -1];

unsigned long pst_abi_sizeof(int kind)
{
    if (kind < 0 || kind >= PST_ABI_SIZES_COUNT) return 0;
    return abi_sizes[kind];
}

int pst_abi_version(void) { return PST_ABI_VERSION; }

int pst_abi_check(int abi_version, const unsigned long *sizes, unsigned n)
{
    unsigned i;
    if (sizes == NULL && n > 0) return PST_E_NULL;
    if (abi_version != PST_ABI_VERSION || n > PST_ABI_SIZES_COUNT) return PST_E_UNSUPPORTED;
    for (i = 0; i < n; i++)
        if (sizes[i] != abi_sizes[i]) return PST_E_UNSUPPORTED;
    return PST_OK;
}
