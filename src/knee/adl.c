/* SPDX-License-Identifier: BSD-3-Clause */
/* adl.c - stability in daily activities: the bundled load profiles
 * (resampled key points) and the AP range of the condylar low points over a
 * quasi-statically solved cycle. */
#include <string.h>

#include "knee/knee.h"
#include "knee_tables.h"

static pst_real knee_lerp(pst_real a, pst_real b, pst_real t) { return a + (b - a) * t; }

int pst_knee_adl_profile(int activity, pst_knee_frame frames[PST_KNEE_ADL_FRAMES])
{
    const pst_knee_frame *k;
    int n, i, j = 0;
    if (frames == NULL) return PST_E_NULL;
    if (activity < 0 || activity >= PST_KNEE_ADLS) return PST_E_ARG;
    k = pst_knee_adl_keys[activity];
    n = pst_knee_adl_nkeys[activity];
    for (i = 0; i < PST_KNEE_ADL_FRAMES; i++) { /* bound: 100 */
        pst_real p = (pst_real)i, t;
        pst_knee_frame *f = &frames[i];
        while (j + 2 < n && j + 2 < PST_KNEE_ADL_KEYS && !(p < k[j + 1].percent)) j++; /* bound: the keys */
        t = (p - k[j].percent) / (k[j + 1].percent - k[j].percent);
        f->percent = p;
        f->flexion = knee_lerp(k[j].flexion, k[j + 1].flexion, t);
        f->loads.compression = knee_lerp(k[j].loads.compression, k[j + 1].loads.compression, t);
        f->loads.vv = knee_lerp(k[j].loads.vv, k[j + 1].loads.vv, t);
        f->loads.ie = knee_lerp(k[j].loads.ie, k[j + 1].loads.ie, t);
        f->loads.ap = knee_lerp(k[j].loads.ap, k[j + 1].loads.ap, t);
        f->loads.ml = knee_lerp(k[j].loads.ml, k[j + 1].loads.ml, t);
    }
    return PST_OK;
}

int pst_knee_adl_eval(const pst_knee *knee, const pst_knee_frame *frames, unsigned n, pst_knee_adl *out)
{
    pst_knee_state st;
    pst_knee_coords last;
    pst_real lo[2], hi[2];
    unsigned i;
    int c, have = 0;
    if (knee == NULL || frames == NULL || out == NULL) return PST_E_NULL;
    if (n < 1 || n > (unsigned)PST_KNEE_ADL_FRAMES) return PST_E_ARG;
    memset(out, 0, sizeof *out); /* filled in place (not on the stack) */
    for (i = 0; i < n; i++) { /* bound: PST_KNEE_ADL_FRAMES */
        int rc = pst_knee_solve_from(knee, frames[i].flexion, &frames[i].loads, have ? &last : NULL, &st);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
        for (c = 0; c < 2; c++) out->low_ap[i][c] = st.low_point[c][0];
        if (st.converged == 0) { out->failed++; continue; }
        for (c = 0; c < 2; c++) {
            if (have == 0 || st.low_point[c][0] < lo[c]) lo[c] = st.low_point[c][0];
            if (have == 0 || st.low_point[c][0] > hi[c]) hi[c] = st.low_point[c][0];
        }
        for (c = 0; c < PST_KNEE_STRUCTURES; c++)
            if (st.structure_force[c] > out->peak_structure_force[c]) out->peak_structure_force[c] = st.structure_force[c];
        last = st.coords;
        have = 1;
    }
    for (c = 0; c < 2 && have != 0; c++) out->ap_range[c] = hi[c] - lo[c];
    return out->failed == 0 ? PST_OK : PST_E_UNREACHED;
}
