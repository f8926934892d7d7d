/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_rows.h - the knee calibration's protocol rows from simulated laxity,
 * shared by the calibration's test, bench and coverage study: VV at 0/30/60°
 * and AP at 30/60° of the intact knee (pass 0), AP at 0° of the PCL-resected
 * knee (pass 1). */
#ifndef PST_BENCH_KNEE_ROWS_H
#define PST_BENCH_KNEE_ROWS_H

#include "pst.h"

/* Writes one pass's rows from its laxity metrics to obs and returns how many:
 * pass 0 55 (33 VV, 22 AP; with_ap = 0 leaves the AP rows out: 33), pass 1 11. */
static int knee_pass_rows(const pst_knee_laxity *lx, int pass, int with_ap, pst_knee_observation *obs)
{
    int f, j, n = 0;
    for (f = 0; f < 3; f++)
        for (j = 0; j < PST_KNEE_LAXITY_STEPS; j++) {
            pst_knee_observation o;
            o.pcl_resected = pass;
            o.flexion_deg = (pst_real)(30 * f);
            if (pass == 0) {
                o.protocol = PST_KNEE_PROTOCOL_VV;
                o.load = (pst_real)(j - 5);
                o.response = lx->vv_deg[f][j];
                obs[n++] = o;
            }
            if ((pass == 0 && with_ap && f > 0) || (pass == 1 && f == 0)) {
                o.protocol = PST_KNEE_PROTOCOL_AP;
                o.load = (pst_real)(10 * (j - 5));
                o.response = lx->ap_mm[f][j];
                obs[n++] = o;
            }
        }
    return n;
}

#endif
