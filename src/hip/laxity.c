/* laxity.c - rotation balancing an applied torque: fixed scan + fixed Illinois refinement. */
#include "hip/hip.h"

const pst_real pst_metric_flexion_deg[PST_METRIC_FLEXIONS] = {PST_R(0.0), PST_R(30.0), PST_R(45.0),
                                                              PST_R(60.0), PST_R(90.0)};
const pst_real pst_metric_torque_Nm[PST_METRIC_TORQUES] = {PST_R(1.0), PST_R(5.0)};

const char *pst_dof_name(pst_dof dof)
{
    switch (dof) {
    case PST_DOF_IR: return "ir";
    case PST_DOF_ER: return "er";
    case PST_DOF_AD: return "ad";
    case PST_DOF_AB: return "ab";
    default: break;
    }
    return NULL;
}

static int dof_valid(pst_dof dof) { return (unsigned)dof <= (unsigned)PST_DOF_AB; }

/* +1 when the dof's direction is the positive joint coordinate */
static void make_pose(pst_dof dof, pst_real flexion, pst_real angle, pst_pose *pose)
{
    pst_real q = pst_dof_sign((int)dof) * angle;
    pose->flexion_deg = flexion;
    pose->adduction_deg = (dof == PST_DOF_AD || dof == PST_DOF_AB) ? q : PST_R(0.0);
    pose->internal_rotation_deg = (dof == PST_DOF_IR || dof == PST_DOF_ER) ? q : PST_R(0.0);
}

int pst_dof_pose(pst_dof dof, pst_real flexion_deg, pst_real angle_deg, pst_pose *pose)
{
    if (pose == NULL) return PST_E_NULL;
    if (!dof_valid(dof)) return PST_E_ARG;
    if (!pst_is_finite(flexion_deg) || !pst_is_finite(angle_deg)) return PST_E_NONFINITE;
    if (flexion_deg < PST_FLEXION_MIN_DEG || flexion_deg > PST_FLEXION_MAX_DEG ||
        angle_deg < PST_R(-180.0) || angle_deg > PST_R(180.0))
        return PST_E_RANGE;
    make_pose(dof, flexion_deg, angle_deg, pose);
    return PST_OK;
}

/* restoring torque, arguments already validated */
static int restoring(const pst_capsule *cap, pst_dof dof, pst_real flexion, pst_real angle,
                     pst_real *out)
{
    pst_pose pose;
    pst_capsule_load load;
    int rc;
    make_pose(dof, flexion, angle, &pose);
    if ((rc = pst_capsule_load_at(cap, &pose, &load)) != PST_OK) return rc;
    *out = -pst_dof_sign((int)dof) * ((dof == PST_DOF_IR || dof == PST_DOF_ER) ? load.internal_rotation_Nm
                                                                       : load.adduction_Nm);
    return PST_OK;
}

int pst_dof_restoring_torque(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg,
                             pst_real angle_deg, pst_real *torque_Nm)
{
    pst_pose pose;
    int rc;
    if (cap == NULL || torque_Nm == NULL) return PST_E_NULL;
    if ((rc = pst_dof_pose(dof, flexion_deg, angle_deg, &pose)) != PST_OK) return rc;
    return restoring(cap, dof, flexion_deg, angle_deg, torque_Nm);
}

static pst_real scan_angle(int k)
{
    int deg = k * PST_LAXITY_STEP_DEG - PST_LAXITY_NEG_DEG;
    return (pst_real)deg;
}

/* Error exit once results may have been written: every point marked invalid. */
static int curve_fail(unsigned n, pst_real *angles, int *status, int rc)
{
    unsigned i;
    for (i = 0; i < n; i++) {
        angles[i] = PST_R(0.0);
        status[i] = rc;
    }
    return rc;
}

int pst_laxity_curve(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg,
                     const pst_real *torques, unsigned n, pst_real *angles, int *status)
{
    return pst_laxity_curve_matrix(cap, dof, flexion_deg, PST_R(0.0), torques, n, angles, status);
}

/* restoring torque of the capsule plus the linear matrix stiffness km (N*m/deg) */
static int restoring_km(const pst_capsule *cap, pst_dof dof, pst_real flexion, pst_real km,
                        pst_real angle, pst_real *out)
{
    int rc = restoring(cap, dof, flexion, angle, out);
    *out += km * angle;
    return rc;
}

int pst_laxity_curve_matrix(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg, pst_real km,
                            const pst_real *torques, unsigned n, pst_real *angles, int *status)
{
    pst_real h[PST_LAXITY_SCAN_POINTS];
    unsigned i;
    int k, rc;
    if (cap == NULL || torques == NULL || angles == NULL || status == NULL) return PST_E_NULL;
    if (cap->ready != PST_CAPSULE_READY || !dof_valid(dof)) return PST_E_ARG;
    if (n == 0 || n > PST_CURVE_MAX_POINTS) return PST_E_ARG;
    if (!pst_is_finite(flexion_deg)) return PST_E_NONFINITE;
    if (flexion_deg < PST_FLEXION_MIN_DEG || flexion_deg > PST_FLEXION_MAX_DEG) return PST_E_RANGE;
    if (!pst_is_finite(km)) return PST_E_NONFINITE;
    if (km < PST_R(0.0)) return PST_E_RANGE;
    for (i = 0; i < n; i++) {
        if (!pst_is_finite(torques[i])) return PST_E_NONFINITE;
        if (!(torques[i] > PST_R(0.0) && torques[i] <= PST_TORQUE_MAX_NM)) return PST_E_RANGE;
    }
    /* fixed scan of the whole range, shared by all torques (bound: SCAN_POINTS) */
    for (k = 0; k < PST_LAXITY_SCAN_POINTS; k++) {
        rc = restoring_km(cap, dof, flexion_deg, km, scan_angle(k), &h[k]);
        if (rc != PST_OK) return rc;
    }
    for (i = 0; i < n; i++) {
        pst_real tau = torques[i];
        pst_real a, b, fa, fb, x = PST_R(0.0);
        int it, side = 0, first = 0; /* first scan point at or above tau; 0 = none */
        angles[i] = PST_R(0.0);
        if (h[0] >= tau) {
            status[i] = PST_E_PRELOADED;
            continue;
        }
        for (k = 1; k < PST_LAXITY_SCAN_POINTS && first == 0; k++)
            if (h[k] >= tau) first = k;
        if (first == 0) {
            status[i] = PST_E_UNREACHED;
            continue;
        }
        a = scan_angle(first - 1);
        b = scan_angle(first);
        fa = h[first - 1] - tau; /* < 0 */
        fb = h[first] - tau;     /* >= 0 */
        for (it = 0; it < PST_LAXITY_REFINE; it++) {
            pst_real fx;
            pst_real den = fb - fa;
            /* fa < 0 <= fb, but halving fa can underflow it to -0 once fb is an
             * exact 0 (found by fuzz_numeric, float): then b is the root */
            x = den > PST_R(0.0) ? (a * fb - b * fa) / den : b;
            if ((rc = restoring_km(cap, dof, flexion_deg, km, x, &fx)) != PST_OK)
                return curve_fail(n, angles, status, rc);
            fx -= tau;
            pst_illinois_update(x, fx, &a, &fa, &b, &fb, &side);
        }
        if (!pst_is_finite(x)) return curve_fail(n, angles, status, PST_E_NUMERIC);
        angles[i] = x;
        status[i] = PST_OK;
    }
    return PST_OK;
}

int pst_laxity_metrics_eval(const pst_capsule *cap, pst_laxity_metrics *m)
{
    int d, f, rc;
    if (cap == NULL || m == NULL) return PST_E_NULL;
    if (cap->ready != PST_CAPSULE_READY) return PST_E_ARG;
    for (d = 0; d < PST_DOF_COUNT; d++) {
        for (f = 0; f < PST_METRIC_FLEXIONS; f++) {
            int idx = (d * PST_METRIC_FLEXIONS + f) * PST_METRIC_TORQUES;
            rc = pst_laxity_curve(cap, (pst_dof)d, pst_metric_flexion_deg[f], pst_metric_torque_Nm,
                                  PST_METRIC_TORQUES, &m->angle_deg[idx], &m->status[idx]);
            if (rc != PST_OK) return rc;
        }
    }
    return PST_OK;
}

/*
 * For a fibre with tension t and moment arm about the dof's axis e
 * (ae = e . arm = dL/dq), T = sign * 1e-3 * sum t ae and
 * dT/dq = sign * 1e-3 * sum (slope/L_n ae^2 + t d(ae)/dq), with db/dq = e x b.
 * Straight: arm = (a x b)/L, d(ae)/dq = e.(a x (e x b))/L - ae^2/L.
 * Wrapped: arm = r m, m = (a x b)/|a x b|, d(ae)/dq = r (e.c' - (e.m)(m.c'))/|a x b|.
 */
int pst_dof_torque_partials(const pst_capsule *cap, const pst_capsule_params *p, int dof,
                            pst_real flexion, pst_real angle, pst_torque_partials *out)
{
    pst_pose pose;
    pst_real r[9], e[3], st[PST_SECTORS], sp[PST_SECTORS], sq = PST_R(0.0), sgn;
    int rc, i, s;
    if ((rc = pst_dof_pose((pst_dof)dof, flexion, angle, &pose)) != PST_OK) return rc;
    if ((rc = pst_pose_rotation(&pose, (pst_side)cap->side, r)) != PST_OK) return rc;
    pst_dof_axis(cap->side, dof, flexion, r, e);
    for (s = 0; s < PST_SECTORS; s++) st[s] = sp[s] = PST_R(0.0);
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) { /* bound: PST_CAPSULE_FIBRES */
        const pst_fibre *f = &cap->fibre[i];
        pst_real b[3], eb[3], cd[3], ae, dae, strain;
        pst_path_state path;
        pst_fibre_law_out law;
        s = f->group;
        pst_mat_vec(r, f->insertion, b);
        if ((rc = pst_path_eval(f, b, &path)) != PST_OK) return rc;
        pst_cross3(e, b, eb);
        pst_cross3(f->origin, eb, cd); /* d(a x b)/dq */
        if (path.wrapped && path.plane_unique) {
            /* the normal by three divisions, not the kernel's reciprocal: the
             * same vector, rounded as the calibration results were pinned */
            pst_real m[3] = {path.c[0] / path.sc, path.c[1] / path.sc, path.c[2] / path.sc};
            pst_real em = pst_dot3(e, m), mc = pst_dot3(m, cd);
            ae = f->radius * em;
            dae = f->radius * (pst_dot3(e, cd) - em * mc) / path.sc;
        } else if (path.wrapped) {
            /* a, b and the centre collinear: plane not unique, no moment arm
             * about any axis through the centre can be defined smoothly */
            ae = PST_R(0.0);
            dae = PST_R(0.0);
        } else {
            ae = pst_dot3(e, path.c) / path.length;
            dae = pst_dot3(e, cd) / path.length - ae * ae / path.length;
        }
        strain = (path.length - f->slack_length) / f->strain_length;
        pst_law_eval(f->stiffness, strain, &law);
        st[s] += law.tension * ae;
        sp[s] += pst_prestrain_tension_partial(p->convention, p->prestrain[s], path.length,
                                               f->slack_length, &law) * ae;
        sq += law.slope / f->strain_length * ae * ae + law.tension * dae;
    }
    sgn = pst_dof_sign(dof) * PST_R(1e-3);
    out->torque = PST_R(0.0);
    for (s = 0; s < PST_SECTORS; s++) {
        out->torque += sgn * st[s];
        out->d_stiffness[s] = sgn * st[s] / p->stiffness[s];
        out->d_prestrain[s] = sgn * sp[s];
    }
    /* theta = sign * q_deg: dT/dtheta = sign * dT/dq_deg = 1e-3 * DEG * sq */
    out->d_angle = PST_R(1e-3) * PST_DEG * sq;
    if (!pst_is_finite(out->torque) || !pst_is_finite(out->d_angle)) return PST_E_NUMERIC;
    return PST_OK;
}
