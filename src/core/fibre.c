/* SPDX-License-Identifier: BSD-3-Clause */
/* fibre.c - Blankevoort-Huiskes force law and fibre bundles (the paths: path.c). */
#include "core/core.h"

#define TOE PST_FIBRE_TOE_STRAIN

void pst_law_eval(pst_real k, pst_real e, pst_fibre_law_out *out)
{
    pst_law_tension_slope(k, e, &out->tension, &out->slope);
    if (e <= PST_R(0.0)) {
        out->energy = PST_R(0.0);
    } else if (e <= PST_R(2.0) * TOE) {
        out->energy = out->tension * e * (PST_R(1.0) / PST_R(3.0));
    } else {
        pst_real d = e - TOE;
        /* energy at 2*e1 is (2/3) k e1^2; the linear part adds k((e-e1)^2 - e1^2)/2 */
        out->energy = k * (TOE * TOE / PST_R(6.0) + PST_R(0.5) * d * d);
    }
}

int pst_fibre_law(pst_real stiffness, pst_real strain, pst_fibre_law_out *out)
{
    if (out == NULL) return PST_E_NULL;
    if (!pst_is_finite(stiffness) || !pst_is_finite(strain)) return PST_E_NONFINITE;
    if (!(stiffness >= PST_R(0.0) && stiffness <= PST_FIBRE_STIFFNESS_MAX)) return PST_E_RANGE;
    if (PST_M(fabs)(strain) > PST_FIBRE_STRAIN_MAX) return PST_E_RANGE;
    pst_law_eval(stiffness, strain, out);
    return PST_OK;
}

/* Error exit of pst_bundle_eval once tensions may have been written: clear them
 * so a caller never reads a partial or non-finite set (load stays untouched). */
static int bundle_fail(pst_real *tensions, unsigned n, int rc)
{
    if (tensions != NULL) {
        unsigned i;
        for (i = 0; i < n; i++) tensions[i] = PST_R(0.0);
    }
    return rc;
}

int pst_bundle_eval(const pst_fibre *fibres, unsigned n, const pst_rigid *pose,
                    pst_bundle_load *load, pst_real *tensions)
{
    unsigned i;
    int translated;
    pst_bundle_load acc = {{0, 0, 0}, {0, 0, 0}, 0};
    if (fibres == NULL || pose == NULL || load == NULL) return PST_E_NULL;
    if (n == 0 || n > 4096u) return PST_E_ARG;
    PST_ASSERT(fibres != NULL && n >= 1u && n <= 4096u);
    if (pst_overlaps(load, sizeof *load, fibres, n * sizeof *fibres) || PST_OVERLAP(load, pose) ||
        pst_overlaps(tensions, n * sizeof *tensions, fibres, n * sizeof *fibres) ||
        pst_overlaps(tensions, n * sizeof *tensions, pose, sizeof *pose) ||
        pst_overlaps(tensions, n * sizeof *tensions, load, sizeof *load))
        return PST_E_ARG;
    for (i = 0; i < 9; i++)
        if (!pst_is_finite(pose->rotation[i])) return PST_E_NONFINITE;
    if (!pst_finite3(pose->translation)) return PST_E_NONFINITE;
    translated = (pose->translation[0] != PST_R(0.0) || pose->translation[1] != PST_R(0.0) ||
                  pose->translation[2] != PST_R(0.0)) ? 1 : 0;
    for (i = 0; i < n; i++) { /* bound: n <= 4096 */
        const pst_fibre *f = &fibres[i];
        pst_real b[3], strain;
        pst_path_state path;
        pst_fibre_law_out law;
        int rc;
        if (f->wraps != 0 && translated != 0) return bundle_fail(tensions, n, PST_E_ARG);
        /* the strain divides by it: never divide by zero (also catches NaN) */
        if (!(f->strain_length > PST_R(0.0))) return bundle_fail(tensions, n, PST_E_ARG);
        pst_mat_vec(pose->rotation, f->insertion, b);
        b[0] += pose->translation[0];
        b[1] += pose->translation[1];
        b[2] += pose->translation[2];
        if ((rc = pst_path_eval(f, b, &path)) != PST_OK) return bundle_fail(tensions, n, rc);
        strain = (path.length - f->slack_length) / f->strain_length;
        pst_law_eval(f->stiffness, strain, &law);
        /* fibre pulls B back along its path: force T dL/da on B, moment -T b x dL/db */
        acc.force[0] += law.tension * path.grad_a[0];
        acc.force[1] += law.tension * path.grad_a[1];
        acc.force[2] += law.tension * path.grad_a[2];
        acc.moment[0] -= law.tension * path.arm[0];
        acc.moment[1] -= law.tension * path.arm[1];
        acc.moment[2] -= law.tension * path.arm[2];
        acc.energy += law.energy * f->strain_length;
        if (tensions != NULL) tensions[i] = law.tension;
    }
    if (!pst_finite3(acc.force) || !pst_finite3(acc.moment) || !pst_is_finite(acc.energy))
        return bundle_fail(tensions, n, PST_E_NUMERIC);
    *load = acc;
    return PST_OK;
}
