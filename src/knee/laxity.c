/* SPDX-License-Identifier: BSD-3-Clause */
/* laxity.c - the knee's VV and AP laxity protocol: equilibrium solves at
 * fixed torques and forces, continued outwards from the unloaded balance. */
#include <string.h>

#include "knee/knee.h"

/* One row: loads (vv torque when vv_row, else ap force) at step * (i - 5),
 * i = 5, 6..10, then 4..0, each solve from the previous one's pose. */
int pst_knee_laxity_row(const pst_knee *knee, pst_real flexion, int vv_row, pst_real step, pst_real *value,
                      int *ok, int *failed)
{
    pst_knee_state st;
    pst_knee_coords neutral;
    pst_knee_loads l = {PST_KNEE_LAXITY_COMPRESSION, 0, 0, 0, 0};
    int k, rc = pst_knee_solve(knee, flexion, &l, NULL, &st);
    if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
    neutral = st.coords;
    for (k = 0; k < PST_KNEE_LAXITY_STEPS; k++) { /* bound: 11 */
        /* k = 0: unloaded; 1..5: +1..+5 steps; 6..10: -1..-5 steps */
        int i = k == 0 ? 5 : (k <= 5 ? 5 + k : 10 - k);
        pst_real load = step * (pst_real)(i - 5);
        if (k > 0) {
            pst_knee_coords start = (k == 1 || k == 6) ? neutral : st.coords;
            if (vv_row) l.vv = load; else l.ap = load;
            rc = pst_knee_solve(knee, flexion, &l, &start, &st);
            if (rc != PST_OK && rc != PST_E_UNREACHED) return rc;
        }
        value[i] = vv_row ? st.coords.vv : st.coords.ap;
        ok[i] = st.converged;
        if (st.converged == 0) (*failed)++;
    }
    return PST_OK;
}

int pst_knee_laxity_eval(const pst_knee *knee, pst_knee_laxity *out)
{
    pst_knee_laxity lx;
    int f, rc;
    if (knee == NULL || out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, knee)) return PST_E_ARG;
    memset(&lx, 0, sizeof lx);
    for (f = 0; f < PST_KNEE_VV_FLEXIONS; f++)
        if ((rc = pst_knee_laxity_row(knee, PST_R(30.0) * (pst_real)f, 1, PST_R(1.0), lx.vv_deg[f], lx.ok[f],
                             &lx.failed)) != PST_OK)
            return rc;
    for (f = 0; f < PST_KNEE_AP_FLEXIONS; f++)
        if ((rc = pst_knee_laxity_row(knee, PST_R(30.0) * (pst_real)f, 0, PST_R(10.0), lx.ap_mm[f],
                             lx.ok[PST_KNEE_VV_FLEXIONS + f], &lx.failed)) != PST_OK)
            return rc;
    *out = lx;
    return lx.failed == 0 ? PST_OK : PST_E_UNREACHED;
}
