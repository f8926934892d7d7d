/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_laxity.c - libFuzzer harness: the `pst predict --laxity` reader
 * (study_read_laxity_stream) on arbitrary bytes, then pst_predict with every
 * set whose rows are all present. Property: no crash, no sanitizer report;
 * every angle accepted is inside the solver range; pst_predict either rejects
 * the input with a status or returns finite parameters. Seeds:
 * tests/fuzz/corpus/laxity/. */
#include <stdint.h>
#include <stdio.h>
#include <math.h>
#include <stdlib.h>

#include "study.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pst_real angle[PST_METRIC_COUNT], pcs[PST_SHAPE_MODES] = {0, 0, 0, 0};
    int present[PST_METRIC_COUNT], i, set;
    FILE *in;
    if (size == 0) return 0;
    in = fmemopen((void *)(uintptr_t)data, size, "r");
    if (in == NULL) return 0;
    i = study_read_laxity_stream(in, "fuzz", angle, present);
    fclose(in);
    if (i != 0) return 0;
    for (i = 0; i < PST_METRIC_COUNT; i++)
        if (present[i] == 1 && !(angle[i] >= -PST_LAXITY_NEG_DEG && angle[i] <= PST_LAXITY_MAX_DEG)) abort();
    for (set = 1; set <= PST_TRAINING_SETS; set++) {
        int metric[PST_PREDICT_MAX_METRICS], all = 1, o;
        unsigned n, k;
        pst_prediction pr;
        if (pst_predict_set_metrics(set, metric, &n) != PST_OK) abort();
        for (k = 0; k < n; k++) all &= present[metric[k]] == 1;
        if (!all) continue;
        if (pst_predict(set, angle, pcs, &pr) != PST_OK) continue;
        for (o = 0; o < PST_SECTORS; o++)
            if (!isfinite(pr.params.stiffness[o]) || !isfinite(pr.params.prestrain[o])) abort();
    }
    return 0;
}
