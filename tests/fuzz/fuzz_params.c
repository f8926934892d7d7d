/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_params.c - libFuzzer harness: the CLI params-file parser on arbitrary
 * bytes, read from memory through fmemopen (the parser itself is unchanged).
 * Property: no crash, no hang, no sanitizer report; on success every value is
 * in the documented range, so pst_capsule_init accepts the set or rejects it
 * only for geometry. Seeds: tests/fuzz/corpus/params/. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static pst_capsule cap;
    prm_set set;
    FILE *in;
    int rc;
    if (size == 0) return 0; /* fmemopen needs a non-empty buffer */
    in = fmemopen((void *)(uintptr_t)data, size, "r");
    if (in == NULL) return 0;
    rc = prm_read_stream(in, "fuzz", &set);
    fclose(in);
    if (rc == 0) {
        int s = pst_capsule_init(&cap, &set.params, &set.geometry, PST_SIDE_RIGHT);
        /* every key was range-checked: the parameters themselves are never the problem */
        if (s == PST_E_NONFINITE || s == PST_E_ARG || s == PST_E_NULL) abort();
        if (s == PST_E_RANGE) abort();
    }
    return 0;
}
