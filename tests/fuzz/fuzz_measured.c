/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_measured.c - libFuzzer harness: the pst-measured v1 reader
 * (msr_read_stream) on arbitrary bytes. Property: no crash, no sanitizer
 * report; on success 1..MSR_MAX_ROWS rows, every field inside its documented
 * range. Seeds: tests/fuzz/corpus/measured/. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "measured.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static msr_data d;
    unsigned i;
    FILE *in;
    if (size == 0) return 0;
    in = fmemopen((void *)(uintptr_t)data, size, "r");
    if (in == NULL) return 0;
    i = (unsigned)msr_read_stream(in, "fuzz", &d);
    fclose(in);
    if (i != 0) return 0;
    if (d.n == 0 || d.n > MSR_MAX_ROWS) abort();
    for (i = 0; i < d.n; i++) {
        const msr_row *r = &d.row[i];
        if (r->dof < 0 || r->dof >= PST_DOF_COUNT) abort();
        if (!(r->flexion_deg >= -45 && r->flexion_deg <= 135)) abort();
        if (!(r->torque_Nm > 0 && r->torque_Nm <= 50)) abort();
        if (!(r->angle_deg >= -180 && r->angle_deg <= 180)) abort();
    }
    for (i = 0; i < MSR_PCS; i++)
        if (!(d.pcs[i] >= -MSR_PC_LIMIT && d.pcs[i] <= MSR_PC_LIMIT)) abort();
    return 0;
}
