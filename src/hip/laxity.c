/* SPDX-License-Identifier: BSD-3-Clause */
/* laxity.c - rotation balancing an applied torque: fixed scan + fixed Newton refinement. */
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
    if (PST_OVERLAP(torque_Nm, cap)) return PST_E_ARG;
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

/*
 * Moment arm of a fibre about the dof's axis e through the centre, ae = e . arm
 * = dL/dq, and its derivative d(ae)/dq, with db/dq = e x b, from the path core
 * alone (c = a x b, u = (e . c) / sc, and e . (a x (e x b)) = (e . e)(a . b) -
 * (e . a)(e . b), c . (a x (e x b)) = (e . c)(a . b)):
 * straight (sc = L): ae = u, d(ae)/dq = (e.(a x (e x b)) - u^2) / L;
 * wrapped (sc = |a x b|, arm = r c / sc): ae = r u,
 * d(ae)/dq = r (e.(a x (e x b)) - u^2 (a . b)) / sc;
 * wrapped with a, b and the centre collinear: ae = r e . m (the chosen plane),
 * d(ae)/dq = 0 (the plane, and so the arm, is not a smooth function of q there).
 */
PST_ALWAYS_INLINE void axis_arm(const pst_fibre *f, const pst_real e[3], pst_real ec, pst_real ecd,
                                const pst_path_state *path, pst_real *ae, pst_real *dae)
{
    pst_real u = ec * path->inv;
    *ae = u;
    *dae = path->inv * (ecd - u * u);
    if (PST_UNLIKELY(path->wrapped)) {
        *ae = f->radius * u;
        *dae = f->radius * path->inv * (ecd - u * u * path->ab);
        if (!path->plane_unique) {
            pst_real m[3];
            pst_wrap_fallback_normal(f->origin, m);
            *ae = f->radius * pst_dot3(e, m);
            *dae = PST_R(0.0);
        }
    }
}

/* axis_arm from b and the path core: ec = e . (a x b), ecd = e . (a x (e x b)). */
PST_ALWAYS_INLINE void axis_arm_b(const pst_fibre *f, const pst_real e[3], pst_real ee, const pst_real b[3],
                                  const pst_path_state *path, pst_real *ae, pst_real *dae)
{
    axis_arm(f, e, pst_dot3(e, path->c), ee * path->ab - pst_dot3(e, f->origin) * pst_dot3(e, b), path, ae,
             dae);
}

/* The pose rotation r and the dof's axis e at (flexion, angle), checked. */
static int dof_frame(const pst_capsule *cap, int dof, pst_real flexion, pst_real angle,
                     pst_real r[9], pst_real e[3])
{
    pst_pose pose;
    int rc;
    if ((rc = pst_dof_pose((pst_dof)dof, flexion, angle, &pose)) != PST_OK) return rc;
    if ((rc = pst_pose_rotation(&pose, (pst_side)cap->side, r)) != PST_OK) return rc;
    pst_dof_axis(cap->side, dof, flexion, r, e);
    return PST_OK;
}

/*
 * The neck contact's change to the torque sums, per sector (st: tension x
 * arm; sp: d(tension)/d(pre-strain) x arm when p is given, else not
 * touched and may be NULL) and to the slope
 * sum *sq: each straight fibre the neck lengthens (pst_neck_fibre; a fibre on
 * the sphere never touches it), at its longer path and with the neck's arm
 * added, less what the main loop took for it (the kernel's straight-path
 * expressions). A second pass, out of line, so that the solver's own loop
 * carries no call (a call in it cost the base model 15 % more instructions).
 * The slope leaves out the change of d(ae)/dq (the neck arm's own, and the
 * tension change times the chord's): the roots are bracketed, and
 * tests/test_neck.c checks them.
 */
PST_NOINLINE static void neck_terms(const pst_capsule *cap, const pst_capsule_params *p,
                                    const pst_neck *nk, const pst_real r[9], const pst_real e[3],
                                    pst_real st[PST_SECTORS], pst_real sp[PST_SECTORS], pst_real *sq)
{
    pst_real nd[3];
    int i, k, s;
    for (s = 0; s < PST_SECTORS; s++) {
        st[s] = PST_R(0.0);
        if (p != NULL) sp[s] = PST_R(0.0);
    }
    pst_mat_vec(r, nk->axis, nd);
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) { /* bound: PST_CAPSULE_FIBRES */
        const pst_fibre *f = &cap->fibre[i];
        const pst_real *a = f->origin;
        pst_real b[3], v[3], dl, len, ae, an, inv_ls = PST_R(1.0) / f->strain_length;
        pst_fibre_law_out l0, l1;
        pst_mat_vec(r, f->insertion, b);
        if (f->wraps != 0 && pst_dot3(a, b) < f->cos_wrap * f->origin_norm * f->insertion_norm)
            continue; /* wrapped: pst_path_core's test */
        dl = pst_neck_fibre(nk, nd, f, b, 0, v);
        if (dl == PST_R(0.0)) continue;
        an = pst_dot3(e, v);
        for (k = 0; k < 3; k++) v[k] = b[k] - a[k];
        len = PST_M(sqrt)(pst_dot3(v, v));
        pst_cross3(a, b, v);
        ae = pst_dot3(e, v) * (PST_R(1.0) / len);
        an += ae;
        pst_law_eval(f->stiffness, (len - f->slack_length) * inv_ls, &l0);
        pst_law_eval(f->stiffness, (len + dl - f->slack_length) * inv_ls, &l1);
        s = f->group;
        st[s] += l1.tension * an - l0.tension * ae;
        *sq += (l1.slope * an * an - l0.slope * ae * ae) * inv_ls;
        if (p != NULL)
            sp[s] += pst_prestrain_tension_partial(p->convention, p->prestrain[s], len + dl,
                                                   f->slack_length, &l1) * an -
                     pst_prestrain_tension_partial(p->convention, p->prestrain[s], len,
                                                   f->slack_length, &l0) * ae;
    }
}

/*
 * T = sign * 1e-3 * sum t ae over the fibres (t the tension), and
 * dT/dq = sign * 1e-3 * sum (slope/L_n ae^2 + t d(ae)/dq); with theta = sign *
 * q_deg, dT/dtheta = 1e-3 * DEG * sum (...).
 */
int pst_dof_torque_partials(const pst_capsule *cap, const pst_capsule_params *p, const pst_neck *nk,
                            int dof, pst_real flexion, pst_real angle, pst_torque_partials *out)
{
    pst_real r[9], e[3], ee, st[PST_SECTORS], sp[PST_SECTORS], sq = PST_R(0.0), sgn;
    int rc, i, s;
    if ((rc = dof_frame(cap, dof, flexion, angle, r, e)) != PST_OK) return rc;
    ee = pst_dot3(e, e);
    for (s = 0; s < PST_SECTORS; s++) st[s] = sp[s] = PST_R(0.0);
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) { /* bound: PST_CAPSULE_FIBRES */
        const pst_fibre *f = &cap->fibre[i];
        pst_real b[3], ae, dae, strain;
        pst_path_state path;
        pst_fibre_law_out law;
        s = f->group;
        pst_mat_vec(r, f->insertion, b);
        if ((rc = pst_path_core(f, b, &path)) != PST_OK) return rc;
        axis_arm_b(f, e, ee, b, &path, &ae, &dae);
        strain = (path.length - f->slack_length) / f->strain_length;
        pst_law_eval(f->stiffness, strain, &law);
        st[s] += law.tension * ae;
        sp[s] += pst_prestrain_tension_partial(p->convention, p->prestrain[s], path.length,
                                               f->slack_length, &law) * ae;
        sq += law.slope / f->strain_length * ae * ae + law.tension * dae;
    }
    if (nk != NULL && nk->radius > PST_R(0.0)) {
        pst_real nt[PST_SECTORS], np[PST_SECTORS];
        neck_terms(cap, p, nk, r, e, nt, np, &sq);
        for (s = 0; s < PST_SECTORS; s++) {
            st[s] += nt[s];
            sp[s] += np[s];
        }
    }
    sgn = pst_dof_sign(dof) * PST_R(1e-3);
    out->torque = PST_R(0.0);
    for (s = 0; s < PST_SECTORS; s++) {
        out->torque += sgn * st[s];
        out->d_stiffness[s] = sgn * st[s] / p->stiffness[s];
        out->d_prestrain[s] = sgn * sp[s];
    }
    out->d_angle = PST_R(1e-3) * PST_DEG * sq;
    if (!pst_is_finite(out->torque) || !pst_is_finite(out->d_angle)) return PST_E_NUMERIC;
    return PST_OK;
}

/*
 * Per fibre, what a torque evaluation along one curve needs of the pose (the
 * curve's coefficients, formed once per curve by coef_setup): the pose turns
 * b about the dof's axis e, fixed along the curve, so every entry of the pose
 * rotation, and so a . b and e . (a x b) = (e x a) . b, is affine in
 * (cos q, sin q); e . b is constant, and with it k = (e . a)(e . b); with
 * |b| = |insertion|, |b - a|^2 and |a x b|^2 follow from a . b. No rotated
 * insertion, cross product or 1/L_n division per evaluation.
 */
typedef struct fibre_coef {
    pst_real ab[3]; /* a . b = ab[0] + ab[1] cos q + ab[2] sin q */
    pst_real ec[3]; /* e . (a x b), the same way */
    pst_real k;     /* (e . a)(e . b) */
    pst_real inv_ls; /* 1 / strain_length */
    pst_real cw;    /* a . b below cos(wrap_angle) |a| |b|: wrapped (-infinity: cannot wrap) */
} fibre_coef;

/* A laxity curve's fixed part: the capsule, the dof, the flexion's cosine and
 * sine (computed once per curve, not per evaluation) and km; with coef (not
 * NULL, and no neck contact), the fibres' coefficients, e and e . e. */
typedef struct dof_curve {
    const pst_capsule *cap;
    int dof;
    pst_real cf, sf, sg, km, e[3], ee;
    const fibre_coef *coef;
    pst_neck neck; /* radius 0: no neck contact */
} dof_curve;

static int curve_setup(const pst_capsule *cap, pst_dof dof, pst_real flexion, pst_real km,
                       dof_curve *c)
{
    pst_pose pose;
    int rc;
    if ((rc = pst_dof_pose(dof, flexion, PST_R(0.0), &pose)) != PST_OK) return rc;
    c->cap = cap;
    c->dof = (int)dof;
    c->cf = PST_M(cos)(flexion * PST_DEG);
    c->sf = PST_M(sin)(flexion * PST_DEG);
    c->sg = cap->side == PST_SIDE_RIGHT ? PST_R(1.0) : PST_R(-1.0);
    c->km = km;
    c->coef = NULL;
    c->neck.radius = PST_R(0.0);
    return PST_OK;
}

/* The pose rotation and the dof's axis at (cq, sq) = (cos q, sign sin q):
 * pst_pose_rotation and pst_dof_axis of make_pose's pose. */
static void curve_rotation(const dof_curve *c, pst_real cq, pst_real sq, pst_real r[9], pst_real e[3])
{
    if (c->dof == PST_DOF_IR || c->dof == PST_DOF_ER) {
        pst_rotation_cs(c->cf, c->sf, PST_R(1.0), PST_R(0.0), cq, sq, r);
        e[0] = c->sg * r[1];
        e[1] = c->sg * r[4];
        e[2] = c->sg * r[7];
    } else {
        pst_rotation_cs(c->cf, c->sf, cq, sq, PST_R(1.0), PST_R(0.0), r);
        e[0] = c->sg * c->cf;
        e[1] = c->sg * c->sf;
        e[2] = PST_R(0.0);
    }
}

/* cos q and sign sin q at angle (degrees in the dof's direction), checked:
 * one pst_sincos_deg per evaluation (fixed work; newlib's sinf and cosf cost
 * about 5 cycles per fibre on the Cortex-M4F, and their argument reduction's
 * frames were the deepest part of the solver's stack). */
PST_ALWAYS_INLINE int curve_cs(const dof_curve *c, pst_real angle, pst_real *cq, pst_real *sq)
{
    pst_real sn;
    if (!pst_is_finite(angle)) return PST_E_NONFINITE;
    if (angle < PST_R(-180.0) || angle > PST_R(180.0)) return PST_E_RANGE;
    pst_sincos_deg(pst_dof_sign(c->dof) * angle, &sn, cq);
    *sq = c->sg * sn;
    return PST_OK;
}

/* The fibres' coefficients of the curve c (curve_setup done, no neck):
 * pst_rotation_cs is affine in each (cos, sin) pair, so the rotation at
 * (cq, sq) is r0 + cq (r(1, 0) - r0) + sq (r(0, 1) - r0), r0 = r(0, 0). */
PST_HOT PST_NOINLINE static void coef_setup(dof_curve *c, fibre_coef *coef)
{
    pst_real r[3][9], e[3];
    int i, j, k;
    curve_rotation(c, PST_R(0.0), PST_R(0.0), r[0], e);
    curve_rotation(c, PST_R(1.0), PST_R(0.0), r[1], c->e); /* q = 0: the axis */
    curve_rotation(c, PST_R(0.0), PST_R(1.0), r[2], e);
    for (k = 0; k < 9; k++) {
        r[1][k] -= r[0][k];
        r[2][k] -= r[0][k];
    }
    c->ee = pst_dot3(c->e, c->e);
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) { /* bound: PST_CAPSULE_FIBRES */
        const pst_fibre *f = &c->cap->fibre[i];
        fibre_coef *w = &coef[i];
        pst_real b[3], ea[3];
        pst_cross3(c->e, f->origin, ea);
        for (j = 0; j < 3; j++) { /* bound: 3, the constant, cos q and sin q parts */
            pst_mat_vec(r[j], f->insertion, b);
            w->ab[j] = pst_dot3(f->origin, b);
            w->ec[j] = pst_dot3(ea, b);
            if (j == 0) w->k = pst_dot3(c->e, f->origin) * pst_dot3(c->e, b);
        }
        w->inv_ls = PST_R(1.0) / f->strain_length;
        w->cw = f->wraps != 0 ? f->cos_wrap * f->origin_norm * f->insertion_norm : -(pst_real)INFINITY;
    }
    c->coef = coef;
}

/* A point of a laxity curve: rotation, torque (plus km * angle) and its slope. */
typedef struct curve_point {
    pst_real x, t, slope;
} curve_point;

/* The point's torque and slope per degree from the sums t = sum tension ae and
 * sq = sum (slope / L_n ae^2 + tension d(ae)/dq), checked. */
static int curve_point_set(const dof_curve *c, pst_real angle, pst_real t, pst_real sq, curve_point *p)
{
    p->x = angle;
    p->t = pst_dof_sign(c->dof) * PST_R(1e-3) * t + c->km * angle;
    p->slope = PST_R(1e-3) * PST_DEG * sq + c->km;
    if (!pst_is_finite(p->t) || !pst_is_finite(p->slope)) return PST_E_NUMERIC;
    return PST_OK;
}

/* The restoring torque of the capsule plus km * angle and its slope per
 * degree: what the laxity solver needs, nothing more (no force, energy or
 * tensions); from the pose rotation (any curve, the neck contact too). */
PST_NOINLINE static int torque_rotated(const dof_curve *c, pst_real angle, curve_point *p)
{
    pst_real r[9], e[3], ee, cq, sn, t = PST_R(0.0), sq = PST_R(0.0);
    int rc, i;
    if ((rc = curve_cs(c, angle, &cq, &sn)) != PST_OK) return rc;
    curve_rotation(c, cq, sn, r, e);
    ee = pst_dot3(e, e);
    for (i = 0; i < PST_CAPSULE_FIBRES; i++) { /* bound: PST_CAPSULE_FIBRES */
        const pst_fibre *f = &c->cap->fibre[i];
        pst_real b[3], ae, dae, tension, law_slope, inv_ls = PST_R(1.0) / f->strain_length;
        pst_path_state path;
        pst_mat_vec(r, f->insertion, b);
        if ((rc = pst_path_core(f, b, &path)) != PST_OK) return rc;
        pst_law_tension_slope(f->stiffness, (path.length - f->slack_length) * inv_ls, &tension,
                              &law_slope);
        axis_arm_b(f, e, ee, b, &path, &ae, &dae);
        sq += law_slope * inv_ls * ae * ae + tension * dae;
        t += tension * ae;
    }
    if (c->neck.radius > PST_R(0.0)) {
        pst_real st[PST_SECTORS];
        neck_terms(c->cap, NULL, &c->neck, r, e, st, NULL, &sq);
        for (i = 0; i < PST_SECTORS; i++) t += st[i];
    }
    return curve_point_set(c, angle, t, sq, p);
}

/* torque_rotated's torque and slope from the curve's coefficients (no neck):
 * the same path and arm expressions on a . b, |b - a|^2 = |a|^2 + |b|^2 - 2 a . b
 * and |a x b|^2 = |a|^2 |b|^2 - (a . b)^2 (pst_path_scalars takes it as 0 below 0). */
PST_HOT PST_NOINLINE static int torque_coef(const dof_curve *c, pst_real angle, curve_point *p)
{
    const pst_fibre *f = c->cap->fibre;
    const fibre_coef *w = c->coef;
    pst_real cq, sn, t = PST_R(0.0), sq = PST_R(0.0), ee = c->ee;
    int rc, i;
    if ((rc = curve_cs(c, angle, &cq, &sn)) != PST_OK) return rc;
    for (i = 0; i < PST_CAPSULE_FIBRES; i++, f++, w++) { /* bound: PST_CAPSULE_FIBRES */
        pst_real ae, dae, tension, g, na = f->origin_norm, nb = f->insertion_norm, nn = na * nb;
        pst_path_state path;
        path.ab = w->ab[0] + cq * w->ab[1] + sn * w->ab[2];
        if ((rc = pst_path_scalars(f, 1, nn, w->cw, na * na + nb * nb - PST_R(2.0) * path.ab,
                                   nn * nn - path.ab * path.ab, &path)) != PST_OK)
            return rc;
        axis_arm(f, c->e, w->ec[0] + cq * w->ec[1] + sn * w->ec[2], ee * path.ab - w->k, &path, &ae, &dae);
        tension = g = PST_R(0.0); /* slack: the law's first case, laid out inline */
        if (PST_UNLIKELY(!(path.length <= f->slack_length))) {
            pst_law_tension_slope(f->stiffness, (path.length - f->slack_length) * w->inv_ls, &tension, &g);
            g *= w->inv_ls; /* d(tension)/dL */
        }
        sq += g * ae * ae + tension * dae;
        t += tension * ae;
    }
    return curve_point_set(c, angle, t, sq, p);
}

/* the kernels out of line: their locals off the solver's frames (make stack) */
static int torque_at(const dof_curve *c, pst_real angle, curve_point *p)
{
    return c->coef != NULL ? torque_coef(c, angle, p) : torque_rotated(c, angle, p);
}

/* Newton steps on the cubic interpolant of a refinement step (overridable
 * for measurement: 5 or 8 instead of 6 already leave a curve of the test's
 * box unconverged, docs/findings.md "Benchmarks"). */
#ifndef HERMITE_STEPS
#define HERMITE_STEPS 6
#endif

/* The root next to x1 of the cubic Hermite interpolant through (x0, f0, d0)
 * and (x1, f1, d1) (x1 the newer point; they need not bracket): Newton on the
 * cubic from x1's Newton point, HERMITE_STEPS steps (a few multiply-adds each,
 * no torque evaluation). In t = (x - x1) / (x0 - x1): f1 + c1 t + c2 t^2 + c3 t^3. */
static pst_real hermite_next(const curve_point *p0, const curve_point *p1, pst_real tau)
{
    pst_real w = p0->x - p1->x, f0 = p0->t - tau, f1 = p1->t - tau, c1 = w * p1->slope, c2, c3, t;
    int it;
    c2 = PST_R(3.0) * (f0 - f1) - PST_R(2.0) * c1 - w * p0->slope;
    c3 = PST_R(2.0) * (f1 - f0) + c1 + w * p0->slope;
    t = c1 != PST_R(0.0) ? -f1 / c1 : PST_R(0.5);
    for (it = 0; it < HERMITE_STEPS; it++) { /* bound: HERMITE_STEPS */
        pst_real q = f1 + t * (c1 + t * (c2 + t * c3));
        pst_real dq = c1 + t * (PST_R(2.0) * c2 + t * PST_R(3.0) * c3);
        if (dq != PST_R(0.0)) t -= q / dq;
    }
    return p1->x + w * t;
}

/*
 * The root of T(x) = tau in the bracket [br[0].x, br[1].x] (br[0].t < tau <=
 * br[1].t, both with their slopes; updated in place), from x: exactly steps
 * evaluations of the torque and its analytic slope (no early exit: fixed
 * work). Each step takes the root of the cubic Hermite interpolant through the
 * last two points (br[from], then the evaluations) when it lies inside the
 * bracket and within half Newton's step of Newton's point (it then refines
 * Newton: order about 2.7 against 2); else Newton's point. A Newton point
 * outside the bracket, or a slope that is not positive (a kink), becomes
 * Newton's point from the bracket's other end (on a flat-then-steep curve, the
 * steep end's tangent lands between the root and that end), and if that is
 * outside too, the bracket's midpoint. *last: the last point evaluated (the
 * next torque's warm start).
 */
static int refine_root(const dof_curve *c, pst_real tau, curve_point br[2], pst_real x, int from, int steps,
                       pst_real *root, curve_point *last)
{
    curve_point prev = br[from];
    int it;
    for (it = 0; it < steps; it++) { /* bound: steps <= PST_LAXITY_REFINE */
        curve_point *o;
        pst_real f, next, xn;
        int rc = torque_at(c, x, last);
        if (rc != PST_OK) return rc;
        f = last->t - tau;
        br[f < PST_R(0.0) ? 0 : 1] = *last;
        o = &br[f < PST_R(0.0) ? 1 : 0];
        xn = last->slope > PST_R(0.0) ? x - f / last->slope : br[0].x - PST_R(1.0);
        next = hermite_next(&prev, last, tau);
        if (!(next > br[0].x && next < br[1].x && PST_M(fabs)(next - xn) <= PST_R(0.5) * PST_M(fabs)(xn - x)))
            next = xn;
        if (!(next >= br[0].x && next <= br[1].x) && o->slope > PST_R(0.0)) next = o->x - (o->t - tau) / o->slope;
        if (!(next >= br[0].x && next <= br[1].x)) next = PST_R(0.5) * (br[0].x + br[1].x);
        prev = *last;
        x = next;
    }
    *root = x; /* inside the bracket: every candidate outside it (or NaN) was replaced */
    return PST_OK;
}

/*
 * One torque of a curve from the scan s (torques, slopes): its status, and
 * its angle refined in the first scan interval rising through tau (the same
 * work on the first interval, result discarded, when there is none: fixed
 * work). The previous torque's last refinement point *warm narrows the bracket
 * when it lies inside it (a warm start across torque levels); on return it is
 * this torque's last point. The first step is the root of the cubic Hermite
 * interpolant of the bracket's ends (the midpoint if that is not inside).
 */
static int solve_torque(const dof_curve *c, const curve_point *s, pst_real tau, int steps,
                        curve_point *warm, pst_real *angle, int *status)
{
    curve_point br[2];
    pst_real x;
    int k, first = 0; /* first scan point at or above tau; 0 = none */
    for (k = 1; k < PST_LAXITY_SCAN_POINTS && first == 0; k++)
        if (s[k].t >= tau) first = k;
    *status = s[0].t >= tau ? PST_E_PRELOADED : (first == 0 ? PST_E_UNREACHED : PST_OK);
    k = first > 0 ? first : 1;
    br[0] = s[k - 1];
    br[1] = s[k];
    if (warm->x > br[0].x && warm->x < br[1].x) br[warm->t >= tau ? 1 : 0] = *warm; /* (a dummy's too) */
    x = hermite_next(&br[0], &br[1], tau);
    if (!(x > br[0].x && x < br[1].x)) x = PST_R(0.5) * (br[0].x + br[1].x);
    k = refine_root(c, tau, br, x, x - br[0].x < br[1].x - x ? 0 : 1, steps, angle, warm);
    if (*status != PST_OK) *angle = PST_R(0.0);
    return k;
}

int pst_laxity_curve_args(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg, const pst_real *torques,
                          unsigned n, const pst_real *angles, const int *status)
{
    unsigned i;
    if (cap == NULL || torques == NULL || angles == NULL || status == NULL) return PST_E_NULL;
    if (cap->ready != PST_CAPSULE_READY || !dof_valid(dof)) return PST_E_ARG;
    if (n == 0 || n > PST_CURVE_MAX_POINTS) return PST_E_ARG;
    PST_ASSERT(n >= 1u && n <= PST_CURVE_MAX_POINTS);
    if (pst_overlaps(angles, n * sizeof *angles, cap, sizeof *cap) ||
        pst_overlaps(angles, n * sizeof *angles, torques, n * sizeof *torques) ||
        pst_overlaps(status, n * sizeof *status, cap, sizeof *cap) ||
        pst_overlaps(status, n * sizeof *status, torques, n * sizeof *torques) ||
        pst_overlaps(status, n * sizeof *status, angles, n * sizeof *angles))
        return PST_E_ARG;
    if (!pst_is_finite(flexion_deg)) return PST_E_NONFINITE;
    if (flexion_deg < PST_FLEXION_MIN_DEG || flexion_deg > PST_FLEXION_MAX_DEG) return PST_E_RANGE;
    for (i = 0; i < n; i++) { /* bound: n <= PST_CURVE_MAX_POINTS */
        if (!pst_is_finite(torques[i])) return PST_E_NONFINITE;
        if (!(torques[i] > PST_R(0.0) && torques[i] <= PST_TORQUE_MAX_NM)) return PST_E_RANGE;
    }
    return PST_OK;
}

int pst_laxity_curve_matrix(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg, pst_real km,
                            const pst_real *torques, unsigned n, pst_real *angles, int *status)
{
    return pst_laxity_curve_neck(cap, dof, flexion_deg, km, PST_R(0.0), torques, n, angles, status);
}

/* The refinements of a set-up curve c on its scan s (arguments checked): the
 * first torque PST_LAXITY_REFINE steps, each later one warm_steps (its bracket
 * narrowed by the previous torque's last point when that lies inside). */
static int curve_torques(const dof_curve *c, const curve_point *s, const pst_real *torques, unsigned n,
                         int warm_steps, pst_real *angles, int *status)
{
    curve_point warm = s[0]; /* inside no bracket: no warm start for the first torque */
    unsigned i;
    for (i = 0; i < n; i++) {
        int rc = solve_torque(c, s, torques[i], i == 0 ? PST_LAXITY_REFINE : warm_steps, &warm, &angles[i],
                              &status[i]);
        if (rc != PST_OK) return curve_fail(n, angles, status, rc);
    }
    return PST_OK;
}

/* The scan of a pair of opposite dofs (pst_laxity_metrics_eval): q = -R..R, R = PST_PAIR_SCAN_DEG. */
#define PAIR_POINTS (((2 * PST_PAIR_SCAN_DEG) / PST_LAXITY_STEP_DEG) + 1)

/* n scan points from first degrees in PST_LAXITY_STEP_DEG steps (n <= PAIR_POINTS). */
static int curve_scan(const dof_curve *c, int first, int n, curve_point *s)
{
    int k;
    for (k = 0; k < n; k++) { /* bound: n <= PAIR_POINTS */
        int rc;
        if ((rc = torque_at(c, (pst_real)(first + (k * PST_LAXITY_STEP_DEG)), &s[k])) != PST_OK) return rc;
    }
    return PST_OK;
}

/* The fixed scan of the whole range, shared by all torques, then the refinements. */
static int curve_solve(const dof_curve *c, const pst_real *torques, unsigned n, int warm_steps, pst_real *angles,
                       int *status)
{
    curve_point s[PST_LAXITY_SCAN_POINTS];
    int rc = curve_scan(c, -PST_LAXITY_NEG_DEG, PST_LAXITY_SCAN_POINTS, s);
    if (rc != PST_OK) return rc;
    return curve_torques(c, s, torques, n, warm_steps, angles, status);
}

int pst_laxity_curve_neck(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg, pst_real km,
                          pst_real neck_mm, const pst_real *torques, unsigned n, pst_real *angles,
                          int *status)
{
    dof_curve c;
    int rc;
    if ((rc = pst_laxity_curve_args(cap, dof, flexion_deg, torques, n, angles, status)) != PST_OK) return rc;
    /* km: the matrix stiffness, 0 or a checked pst_effects value */
    if (!pst_is_finite(km)) return PST_E_NONFINITE;
    if (km < PST_R(0.0)) return PST_E_RANGE;
    if ((rc = curve_setup(cap, dof, flexion_deg, km, &c)) != PST_OK) return rc;
    if (neck_mm != PST_R(0.0) && (rc = pst_neck_of(cap, neck_mm, &c.neck)) != PST_OK) return rc;
    return curve_solve(&c, torques, n, PST_LAXITY_REFINE, angles, status);
}

/*
 * A dof and its opposite (IR and ER, AD and AB) share the joint coordinate q
 * = sign * angle: at a flexion their curves share the fibres' coefficients
 * (coef_setup's rotation and axis depend on the axis alone) and one scan of
 * the union of their ranges, q = -R..R (R = PST_PAIR_SCAN_DEG) in the positive dof's
 * direction (PAIR_POINTS torque evaluations instead of 2 x SCAN_POINTS). Its
 * points are the opposite dof's own evaluations: sign * angle is the same q
 * bit for bit (at q = 0 the sine's zero differs in sign, which changes no sum
 * but one that is itself zero), the torque is negated exactly (also with a km
 * term: -(t + km q) = -t + km (-q)) and the slope is the same
 * (curve_point_set). pair_mirror turns the scan, in place, into the opposite
 * dof's PST_LAXITY_SCAN_POINTS points from s[(PST_PAIR_SCAN_DEG - PST_LAXITY_MAX_DEG) /
 * STEP] on: their order reversed, each at its own scan_angle (0 stays +0), its
 * torque negated.
 */
static curve_point *pair_mirror(curve_point s[PAIR_POINTS])
{
    curve_point *o = &s[(PST_PAIR_SCAN_DEG - PST_LAXITY_MAX_DEG) / PST_LAXITY_STEP_DEG];
    int k, n = PST_LAXITY_SCAN_POINTS;
    for (k = 0; k < n / 2; k++) { /* bound: SCAN_POINTS / 2 */
        curve_point p = o[k];
        o[k] = o[n - 1 - k];
        o[n - 1 - k] = p;
    }
    for (k = 0; k < n; k++) { /* bound: SCAN_POINTS */
        o[k].x = scan_angle(k);
        o[k].t = -o[k].t;
    }
    return o;
}

/* The 40 metrics on the curves' coefficients (coef: this frame's 36 x 9
 * reals, 1296 B in float; the curve entry points, which the calibration
 * reaches deep in its call tree, keep the rotated kernel): per axis and
 * flexion one coef_setup and one pair scan for the two dofs' curves. */
int pst_laxity_metrics_eval(const pst_capsule *cap, pst_laxity_metrics *m)
{
    fibre_coef coef[PST_CAPSULE_FIBRES];
    curve_point s[PAIR_POINTS];
    dof_curve c;
    int d, f, h, rc;
    if (cap == NULL || m == NULL) return PST_E_NULL;
    if (cap->ready != PST_CAPSULE_READY || PST_OVERLAP(m, cap)) return PST_E_ARG;
    for (d = PST_DOF_IR; d < PST_DOF_COUNT; d += 2) { /* IR, AD (sign +1), each with the next dof, ER, AB */
        for (f = 0; f < PST_METRIC_FLEXIONS; f++) {
            const curve_point *o = &s[(PST_PAIR_SCAN_DEG - PST_LAXITY_NEG_DEG) / PST_LAXITY_STEP_DEG];
            if ((rc = curve_setup(cap, (pst_dof)d, pst_metric_flexion_deg[f], PST_R(0.0), &c)) != PST_OK) return rc;
            coef_setup(&c, coef);
            if ((rc = curve_scan(&c, -PST_PAIR_SCAN_DEG, PAIR_POINTS, s)) != PST_OK) return rc;
            for (h = 0; h < 2; h++) { /* bound: the pair's two dofs */
                int idx = (((d + h) * PST_METRIC_FLEXIONS) + f) * PST_METRIC_TORQUES;
                if (h == 1) {
                    c.dof = d + 1; /* the same curve but for the sign */
                    o = pair_mirror(s);
                }
                rc = curve_torques(&c, o, pst_metric_torque_Nm, PST_METRIC_TORQUES, PST_LAXITY_REFINE_WARM,
                                   &m->angle_deg[idx], &m->status[idx]);
                if (rc != PST_OK) return rc;
            }
        }
    }
    return PST_OK;
}

int pst_laxity_point(const pst_capsule *cap, pst_dof dof, pst_real flexion_deg, pst_real km, pst_real angle,
                     pst_real *torque, pst_real *slope)
{
    curve_point p;
    dof_curve c;
    int rc;
    if ((rc = curve_setup(cap, dof, flexion_deg, km, &c)) != PST_OK) return rc;
    if ((rc = torque_at(&c, angle, &p)) != PST_OK) return rc;
    *torque = p.t;
    *slope = p.slope;
    return PST_OK;
}
