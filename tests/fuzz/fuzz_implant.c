/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_implant.c - libFuzzer harness: the implant-file reader
 * (imp_read_stream) on arbitrary bytes. Property: no crash, no sanitizer
 * report; on success pst_implant_check accepts the implant. Seeds:
 * tests/fuzz/corpus/implant/. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "implant_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pst_implant im;
    FILE *in;
    int rc;
    if (size == 0) return 0;
    in = fmemopen((void *)(uintptr_t)data, size, "r");
    if (in == NULL) return 0;
    rc = imp_read_stream(in, "fuzz", &im);
    fclose(in);
    if (rc == 0 && pst_implant_check(&im) != PST_OK) abort();
    return 0;
}
