/* SPDX-License-Identifier: BSD-3-Clause */
/* passive.c - passive flexion 0..120 degrees: the secondary kinematics under
 * a small compression, each solve continued from the previous pose. */
#include <string.h>

#include "knee/knee.h"

int pst_knee_passive_eval(const pst_knee *knee, pst_knee_passive *out)
{
    pst_knee_state st;
    pst_knee_coords last;
    const pst_knee_loads l = {PST_KNEE_PASSIVE_COMPRESSION, 0, 0, 0, 0};
    int i, have = 0;
    if (knee == NULL || out == NULL) return PST_E_NULL;
    memset(out, 0, sizeof *out); /* filled in place: the result is 7 kB, too big for a small stack */
    for (i = 0; i < PST_KNEE_PASSIVE_STEPS; i++) { /* bound: 121 */
        int rc = pst_knee_solve_from(knee, (pst_real)i, &l, have ? &last : NULL, &st);
        if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
        out->vv[i] = st.coords.vv;
        out->ie[i] = st.coords.ie;
        out->ap[i] = st.coords.ap;
        out->si[i] = st.coords.si;
        out->ml[i] = st.coords.ml;
        out->low_ap[i][0] = st.low_point[0][0];
        out->low_ap[i][1] = st.low_point[1][0];
        out->ok[i] = st.converged;
        if (st.converged != 0) {
            last = st.coords; /* the next solve starts here; after a failure, from the last balance */
            have = 1;
        } else {
            out->failed++;
        }
    }
    return out->failed == 0 ? PST_OK : PST_E_UNREACHED;
}
