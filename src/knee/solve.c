/* SPDX-License-Identifier: BSD-3-Clause */
/* solve.c - the knee at a pose (pst_knee_eval) and its quasi-static
 * equilibrium (pst_knee_solve): damped Newton on the five free coordinates,
 * analytic Jacobian (jacobian.c), backtracking on the scaled residual. */
#include <string.h>

#include "core/lu.h"
#include "knee/knee.h"

#define KNEE_STEP_ROT_MAX PST_R(0.1)    /* rad per Newton step */
#define KNEE_STEP_TR_MAX PST_R(3.0)     /* mm per Newton step */
#define KNEE_BACKTRACKS 10              /* step halvings per iteration */
#define KNEE_ARM PST_R(25.0)            /* mm: torque / KNEE_ARM is weighed against force in the step control */
#define KNEE_DISLOCATED_ROT PST_R(1.05) /* rad (60 degrees): beyond, no balance is sought */
#define KNEE_DISLOCATED_TR PST_R(50.0)  /* mm */
#define KNEE_TURN PST_R(10.0)          /* line search: how far the load along the step may turn against it */
#define KNEE_START_OVERLAP PST_R(0.1)  /* mm of the first contact in the default start */

static int knee_loads_ok(const pst_knee_loads *l)
{
    if (!pst_is_finite(l->compression) || !pst_is_finite(l->vv) || !pst_is_finite(l->ie) ||
        !pst_is_finite(l->ap) || !pst_is_finite(l->ml))
        return PST_E_NONFINITE;
    if (PST_M(fabs)(l->compression) > PST_KNEE_FORCE_MAX || PST_M(fabs)(l->ap) > PST_KNEE_FORCE_MAX ||
        PST_M(fabs)(l->ml) > PST_KNEE_FORCE_MAX || PST_M(fabs)(l->vv) > PST_KNEE_TORQUE_MAX ||
        PST_M(fabs)(l->ie) > PST_KNEE_TORQUE_MAX)
        return PST_E_RANGE;
    return PST_OK;
}

static void knee_to_internal(int side, const pst_knee_coords *c, const pst_knee_loads *l, pst_real q[5],
                        pst_knee_iload *il)
{
    pst_real s = (pst_real)side;
    if (c != NULL) {
        q[0] = s * c->vv * PST_DEG;
        q[1] = s * c->ie * PST_DEG;
        q[2] = c->ap;
        q[3] = c->si;
        q[4] = s * c->ml;
    }
    il->compression = l->compression;
    il->vv = s * l->vv * PST_R(1000.0);
    il->ie = s * l->ie * PST_R(1000.0);
    il->ap = l->ap;
    il->ml = s * l->ml;
}

/* q and the internal residual into the caller's coordinates and units. */
static void knee_to_public(int side, pst_real phi, const pst_real q[5], const pst_real r[5], pst_knee_state *st)
{
    pst_real s = (pst_real)side;
    st->coords.flexion = phi / PST_DEG;
    st->coords.vv = s * q[0] / PST_DEG;
    st->coords.ie = s * q[1] / PST_DEG;
    st->coords.ap = q[2];
    st->coords.si = q[3];
    st->coords.ml = s * q[4];
    st->residual[0] = s * r[0] / PST_R(1000.0);
    st->residual[1] = s * r[1] / PST_R(1000.0);
    st->residual[2] = r[2];
    st->residual[3] = r[3];
    st->residual[4] = s * r[4];
}

int pst_knee_eval(const pst_knee *knee, const pst_knee_coords *coords, const pst_knee_loads *loads,
                  pst_knee_state *out)
{
    pst_rigid pose;
    pst_knee_state st;
    pst_knee_iload il;
    pst_real q[5], r[5];
    int rc;
    if (knee == NULL || coords == NULL || loads == NULL || out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, knee) || PST_OVERLAP(out, coords) || PST_OVERLAP(out, loads)) return PST_E_ARG;
    if ((rc = pst_knee_pose(knee->side, coords, &pose)) != PST_OK) return rc;
    if ((rc = knee_loads_ok(loads)) != PST_OK) return rc;
    if (!(knee->foundation[0][0] > PST_R(0.0)) || knee->n_bundles > (unsigned)PST_KNEE_MAX_BUNDLES)
        return PST_E_ARG;
    memset(&st, 0, sizeof st);
    knee_to_internal(knee->side, coords, loads, q, &il);
    if ((rc = pst_knee_residual(knee, coords->flexion * PST_DEG, q, &il, r, &st)) != PST_OK) return rc;
    knee_to_public(knee->side, coords->flexion * PST_DEG, q, r, &st);
    *out = st;
    return PST_OK;
}

static pst_real knee_dot5(const pst_real a[5], const pst_real b[5])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4];
}

static pst_real knee_scaled_norm2(const pst_real r[5])
{
    pst_real a = r[0] / KNEE_ARM, b = r[1] / KNEE_ARM;
    return a * a + b * b + r[2] * r[2] + r[3] * r[3] + r[4] * r[4];
}

static int knee_balanced(const pst_real r[5])
{
    return PST_M(fabs)(r[0]) <= PST_KNEE_TOL_TORQUE * PST_R(1000.0) &&
           PST_M(fabs)(r[1]) <= PST_KNEE_TOL_TORQUE * PST_R(1000.0) &&
           PST_M(fabs)(r[2]) <= PST_KNEE_TOL_FORCE && PST_M(fabs)(r[3]) <= PST_KNEE_TOL_FORCE &&
           PST_M(fabs)(r[4]) <= PST_KNEE_TOL_FORCE;
}

/* Default start: the pose that puts each dish centre g + KNEE_START_OVERLAP
 * (g = insert minus condyle radius) above its condyle's centre along the
 * tibial axis, both condyles KNEE_START_OVERLAP into their dishes, so that
 * both carry load and the Jacobian is regular. The two compartments want
 * the same tibial translation t_c = centre_c + g_c y - R x_c only at the
 * right vv and ie: KNEE_START_ROUNDS Gauss-Newton rounds on vv and ie for
 * t_0 = t_1 in the least-squares sense (geometry only, no bundle), then t the
 * mean of the two. (At vv = ie = 0 one condyle sat a millimetre deep and the
 * other a millimetre off: kilonewtons of contact and the first Newton steps
 * spent undoing them.) */
#define KNEE_START_ROUNDS 3
static void knee_default_start(const pst_knee *knee, pst_real phi, pst_real q[5])
{
    pst_real rot[9], t[2][3], dx[3] = {PST_R(0.0), PST_R(0.0), PST_R(0.0)}, dg = PST_R(0.0);
    int c, j, k;
    q[0] = q[1] = q[2] = q[3] = q[4] = PST_R(0.0);
    for (k = 0; k <= KNEE_START_ROUNDS; k++) { /* bound: KNEE_START_ROUNDS + 1 */
        pst_real y[3], e[3], m[2][3], wa[3], a11, a12, a22, b1, b2, det;
        pst_knee_rotation(phi, q[0], q[1], rot);
        for (c = 0; c < 2; c++) {
            pst_knee_surface sf;
            pst_real w[3], g;
            pst_knee_surface_at(knee, c, phi, &sf);
            g = sf.ri - sf.rs + KNEE_START_OVERLAP;
            dg = c == 0 ? g : dg - g;
            pst_mat_vec(rot, knee->implant.compartment[c].insert_centre, w);
            for (j = 0; j < 3; j++) {
                t[c][j] = sf.centre[j] + g * rot[3 * j + 1] - w[j];
                dx[j] = c == 0 ? w[j] : dx[j] - w[j];
            }
        }
        if (k == KNEE_START_ROUNDS) break;
        /* d(t_0 - t_1)/dvv and /die: omega x (dg y - R dx) for omega = the
         * floating and the tibial axes (omega_r x y = 0) */
        wa[0] = PST_M(cos)(phi);
        wa[1] = -PST_M(sin)(phi);
        wa[2] = PST_R(0.0);
        for (j = 0; j < 3; j++) {
            y[j] = rot[3 * j + 1];
            e[j] = dg * y[j] - dx[j];
        }
        pst_cross3(wa, e, m[0]);
        for (j = 0; j < 3; j++) e[j] = -dx[j];
        pst_cross3(y, e, m[1]);
        for (j = 0; j < 3; j++) e[j] = t[0][j] - t[1][j];
        a11 = pst_dot3(m[0], m[0]);
        a12 = pst_dot3(m[0], m[1]);
        a22 = pst_dot3(m[1], m[1]);
        b1 = -pst_dot3(m[0], e);
        b2 = -pst_dot3(m[1], e);
        det = a11 * a22 - a12 * a12;
        if (!(det > PST_R(1e-6) * a11 * a22)) break; /* degenerate (coincident dishes) */
        q[0] += (b1 * a22 - b2 * a12) / det;
        q[1] += (a11 * b2 - a12 * b1) / det;
    }
    for (j = 0; j < 3; j++) q[2 + j] = PST_R(0.5) * (t[0][j] + t[1][j]);
}

/* The Newton step at q (residual r, the bundles' Jacobian sums at q):
 * solve J dq = -r with the analytic J (jacobian.c); a singular J gets a
 * small diagonal shift once. Then scaled so no rotation exceeds
 * KNEE_STEP_ROT_MAX and no translation KNEE_STEP_TR_MAX. */
static int knee_newton_step(const pst_knee *knee, pst_real phi, const pst_real q[5], const pst_real r[5],
                            const pst_knee_iload *il, pst_knee_sums *sums, pst_real dq[5])
{
    pst_real jac[25], rhs[5], big = PST_R(0.0), scale = PST_R(1.0);
    int i, j;
    pst_knee_jacobian_finish(knee, phi, q, il, sums, jac);
    for (i = 0; i < 5; i++) {
        rhs[i] = -r[i];
        if (PST_M(fabs)(jac[6 * i]) > big) big = PST_M(fabs)(jac[6 * i]);
    }
    if (pst_lu_solve(jac, 5, 5, rhs, dq) != 0) {
        /* singular (rare): the Jacobian formed again rather than kept in a
         * copy (100 B of Cortex-M4F stack on the solver's deepest path); its
         * sums gathered again, as pst_knee_jacobian_finish adds to them; dq is
         * the residual's scratch (untouched by the failed solve) */
        if (pst_knee_evaluate(knee, phi, q, il, dq, sums, 1, NULL) != PST_OK) return PST_E_NUMERIC;
        pst_knee_jacobian_finish(knee, phi, q, il, sums, jac);
        for (i = 0; i < 5; i++) jac[6 * i] += PST_R(1e-6) * big + PST_REAL_EPS;
        if (pst_lu_solve(jac, 5, 5, rhs, dq) != 0) return PST_E_NUMERIC;
    }
    for (j = 0; j < 5; j++) {
        pst_real lim = j < 2 ? KNEE_STEP_ROT_MAX : KNEE_STEP_TR_MAX;
        if (!pst_is_finite(dq[j])) return PST_E_NUMERIC;
        if (PST_M(fabs)(dq[j]) * scale > lim) scale = lim / PST_M(fabs)(dq[j]);
    }
    for (j = 0; j < 5; j++) dq[j] *= scale;
    return PST_OK;
}

/* The Newton step is straight in q; a loaded compartment's contact is curved.
 * A condyle sliding in a conforming dish (the anchor's lateral one: 5.5 mm
 * between the two radii) leaves the dish by s^2 / (2 rho) along a straight
 * step s: the full step overloaded such a compartment by a kilonewton and the
 * next steps crawled back (the slow tail of the box: 12 Newton steps at VV
 * 5 N*m where 7 sufficed at 0). So the full step gets its translation
 * corrected (one Gauss-Newton round, minimal norm) so that each compartment
 * loaded at q and after the linear step has the overlap the linear model
 * predicts, d + grad . dq; at most KNEE_FOLLOW_MAX mm of correction, then the
 * step limits. Geometry only (four contact evaluations, no bundle); returns
 * 0 when no compartment is loaded (no correction). Not inlined: its frame is
 * beside knee_newton_step's on the stack, not added to the solver's. */
#define KNEE_FOLLOW_MAX PST_R(1.0) /* mm */
#define KNEE_FOLLOW_MIN PST_R(0.1) /* mm: below, the straight step's error is negligible */
static void knee_pose_q(pst_real phi, const pst_real q[5], pst_rigid *pose)
{
    int j;
    pst_knee_rotation(phi, q[0], q[1], pose->rotation);
    for (j = 0; j < 3; j++) pose->translation[j] = q[2 + j];
}

PST_NOINLINE static int knee_follow_contacts(const pst_knee *knee, pst_real phi, const pst_real q[5],
                                             const pst_real dq[5], pst_real dqc[5])
{
    const pst_real wa[3] = {PST_M(cos)(phi), -PST_M(sin)(phi), PST_R(0.0)};
    pst_knee_contact k;
    pst_rigid pose;
    pst_real pred[2], n[2][3], e[2], a11, a12, a22, det, y[2] = {PST_R(0.0), PST_R(0.0)}, len = PST_R(0.0),
                                                           scale = PST_R(1.0);
    int c, j, on = 0;
    if (PST_M(fabs)(dq[2]) + PST_M(fabs)(dq[3]) + PST_M(fabs)(dq[4]) +
            KNEE_ARM * (PST_M(fabs)(dq[0]) + PST_M(fabs)(dq[1])) < KNEE_FOLLOW_MIN)
        return 0;
    knee_pose_q(phi, q, &pose);
    for (c = 0; c < 2; c++) {
        pst_knee_contact_at(knee, c, phi, wa, &pose, &k, NULL);
        pred[c] = k.d + knee_dot5(k.grad, dq);
        if (k.d > PST_R(0.0) && pred[c] > PST_R(0.0)) on |= 1 << c;
    }
    if (on == 0) return 0;
    for (j = 0; j < 5; j++) dqc[j] = q[j] + dq[j];
    knee_pose_q(phi, dqc, &pose);
    for (c = 0; c < 2; c++) {
        pst_knee_contact_at(knee, c, phi, wa, &pose, &k, NULL);
        e[c] = pred[c] - k.d;
        for (j = 0; j < 3; j++) n[c][j] = k.grad[2 + j];
    }
    a11 = pst_dot3(n[0], n[0]);
    a12 = pst_dot3(n[0], n[1]);
    a22 = pst_dot3(n[1], n[1]);
    det = a11 * a22 - a12 * a12;
    if (on == 3 && det > PST_R(1e-6) * a11 * a22) {
        y[0] = (e[0] * a22 - e[1] * a12) / det;
        y[1] = (a11 * e[1] - a12 * e[0]) / det;
    } else if (on != 3) {
        c = on - 1;
        if (pst_dot3(n[c], n[c]) > PST_R(0.0)) y[c] = e[c] / pst_dot3(n[c], n[c]);
    } else {
        return 0;
    }
    for (j = 0; j < 3; j++) {
        pst_real t = y[0] * n[0][j] + y[1] * n[1][j];
        len += t * t;
    }
    len = PST_M(sqrt)(len);
    if (len > KNEE_FOLLOW_MAX) {
        y[0] *= KNEE_FOLLOW_MAX / len;
        y[1] *= KNEE_FOLLOW_MAX / len;
    }
    for (j = 0; j < 5; j++) {
        pst_real lim = j < 2 ? KNEE_STEP_ROT_MAX : KNEE_STEP_TR_MAX;
        dqc[j] = dq[j] + (j < 2 ? PST_R(0.0) : y[0] * n[0][j - 2] + y[1] * n[1][j - 2]);
        if (!pst_is_finite(dqc[j])) return 0;
        if (PST_M(fabs)(dqc[j]) * scale > lim) scale = lim / PST_M(fabs)(dqc[j]);
    }
    for (j = 0; j < 5; j++) dqc[j] *= scale;
    return 1;
}

/* Backtracking: dqc (may be NULL) first, the full step corrected for the
 * contacts' curvature (knee_follow_contacts); then the first of 1, 1/2,
 * 1/4, ... of dq that lowers the scaled
 * residual, or along which the load has not turned against the step by more
 * than KNEE_TURN times its start (dq . r(q + lam dq) >= -KNEE_TURN dq . r(q),
 * dq . r(q) > 0: the residual is the negative gradient of the ligaments' and
 * contacts' energy, up to the loads turning with the tibia, so this is an
 * energy test, not a residual one: a path through a valley of the residual
 * norm is taken at full length instead of crawled along in cut-back steps);
 * the last one tried when none passes.
 * At most 1 + max_shorter trials, and dqc (fixed work: what is left of the budget).
 * q and r updated, *shorter counts the evaluations of shorter steps. The full
 * step is evaluated with the bundles' Jacobian sums (the next iteration's
 * Jacobian when it is taken: *have_sums = 1), the shorter ones without;
 * *work gets the work units of the evaluations (knee_pad_work). */
static int knee_line_search(const pst_knee *knee, pst_real phi, const pst_knee_iload *il, const pst_real dq[5],
                            const pst_real *dqc, pst_real q[5], pst_real r[5], pst_knee_sums *sums, int *have_sums,
                            int *shorter, int max_shorter, unsigned long *work, unsigned long eval)
{
    pst_real qt[5], rt[5], lam = PST_R(1.0), n0 = knee_scaled_norm2(r);
    int k, j, c = dqc != NULL;
    int n = (max_shorter + 1 < KNEE_BACKTRACKS ? max_shorter + 1 : KNEE_BACKTRACKS) + c;
    memcpy(qt, q, sizeof qt); /* defined before the trials (there is at least one: n >= 1) */
    memcpy(rt, r, sizeof rt);
    for (k = 0; k < n; k++) { /* bound: KNEE_BACKTRACKS + 1 */
        const pst_real *d = k < c ? dqc : dq;
        pst_real g0 = knee_dot5(d, r);
        int rc;
        for (j = 0; j < 5; j++) qt[j] = q[j] + lam * d[j];
        if ((rc = pst_knee_evaluate(knee, phi, qt, il, rt, sums, k <= c, NULL)) != PST_OK) return rc;
        *work += k <= c ? eval + sums->taut : (eval + sums->taut) / 2u;
        if (knee_scaled_norm2(rt) < n0 || (g0 > PST_R(0.0) && knee_dot5(d, rt) >= -KNEE_TURN * g0)) break;
        if (k >= c) lam *= PST_R(0.5);
    }
    if (k == n) k = n - 1; /* none passed: the last one tried */
    *have_sums = k <= c;   /* the step taken was a full one */
    *shorter += k;
    memcpy(q, qt, sizeof qt);
    memcpy(r, rt, sizeof rt);
    return PST_OK;
}

/* Work units: one bundle summed with its Jacobian terms is 1 (383
 * instructions, x86-64); an evaluation with the Jacobian sums costs
 * knee_work_eval(knee) on top (the slack bundles' lengths, the contacts, the
 * Jacobian's assembly and its solve: n_bundles / 2 and KNEE_WORK_TORUS per
 * toroidal compartment, fitted to the benchmark box's instruction counts to
 * 1 %), a corrected step KNEE_WORK_FOLLOW. */
#define KNEE_WORK_TORUS 36u
#define KNEE_WORK_FOLLOW 24u
/* A default-start solve pays at least the work of KNEE_FLOOR_HALF_STEPS / 2
 * Newton steps at which every bundle is taut (the default build's floor). */
#define KNEE_FLOOR_HALF_STEPS 13u
#define KNEE_FLOOR_PAD_MAX 16 /* evaluations at most to pay it */
static unsigned long knee_work_eval(const pst_knee *knee, pst_real phi)
{
    unsigned long w = knee->n_bundles / 2u;
    int c;
    for (c = 0; c < 2; c++) {
        pst_knee_surface s;
        pst_knee_surface_at(knee, c, phi, &s);
        if (s.rs != s.rc || s.ri != s.ric) w += KNEE_WORK_TORUS;
    }
    return w;
}

/* The rest of the solve's work budget, paid at the final q (the same
 * evaluations and Jacobians a Newton step does, results unchanged).
 * PST_KNEE_FIXED_WORK: the documented budget of Newton steps and shorter
 * line-search steps (same instructions for every solve that fits it).
 * Default build, from the default start (need != 0): evaluations with the
 * Jacobian until the work reaches the floor `need` (a solve that took fewer or
 * cheaper steps pays about what the slower ones do: worst/best bounded over
 * the benchmark box). sums: the solver's, as scratch. */
PST_NOINLINE static void knee_pad_work(const pst_knee *knee, pst_real phi, const pst_real q[5],
                                       const pst_knee_iload *il, pst_knee_sums *sums, int steps, int shorter,
                                       unsigned long work, unsigned long need, unsigned long eval)
{
    pst_real r[5], jac[25];
    int k;
#if PST_KNEE_FIXED_WORK
    (void)work; (void)need; (void)eval; (void)k;
    for (; steps < PST_KNEE_WORK_STEPS; steps++) { /* bound: PST_KNEE_WORK_STEPS */
        if (pst_knee_evaluate(knee, phi, q, il, r, sums, 1, NULL) != PST_OK) return;
        pst_knee_jacobian_finish(knee, phi, q, il, sums, jac);
    }
    for (; shorter < PST_KNEE_WORK_SHORTER; shorter++) /* bound: PST_KNEE_WORK_SHORTER */
        if (pst_knee_evaluate(knee, phi, q, il, r, sums, 0, NULL) != PST_OK) return;
#else
    (void)steps; (void)shorter;
    for (k = 0; k < KNEE_FLOOR_PAD_MAX && work < need; k++) { /* bound: KNEE_FLOOR_PAD_MAX */
        if (pst_knee_evaluate(knee, phi, q, il, r, sums, 1, NULL) != PST_OK) return;
        pst_knee_jacobian_finish(knee, phi, q, il, sums, jac);
        work += eval + sums->taut;
    }
#endif
}

/* Float: the balance test (PST_KNEE_TOL_FORCE 0.1 N) stops well above
 * what float's rounding allows (~0.01 N), and on a flat dish under a small
 * load 0.1 N of AP force is several hundredths of a mm. So a balanced float
 * solve takes up to KNEE_POLISH further full Newton steps, each kept only
 * when it lowers the scaled residual (iterative refinement of the pose). */
#if defined(PST_REAL_FLOAT)
#define KNEE_POLISH 4
static void knee_polish(const pst_knee *knee, pst_real phi, const pst_knee_iload *il, pst_real q[5], pst_real r[5],
                        pst_knee_sums *sums, int have_sums, int *steps)
{
    pst_real qt[5], rt[5], dq[5];
    int p, j;
    for (p = 0; p < KNEE_POLISH; p++) { /* bound: KNEE_POLISH */
        if (PST_KNEE_FIXED_WORK && *steps + 2 > PST_KNEE_WORK_STEPS) return; /* what the budget can pay */
        if (have_sums == 0) {
            if (pst_knee_evaluate(knee, phi, q, il, r, sums, 1, NULL) != PST_OK) return;
            ++*steps;
        }
        ++*steps;
        if (knee_newton_step(knee, phi, q, r, il, sums, dq) != PST_OK) return;
        for (j = 0; j < 5; j++) qt[j] = q[j] + dq[j];
        if (pst_knee_evaluate(knee, phi, qt, il, rt, sums, 1, NULL) != PST_OK ||
            !(knee_scaled_norm2(rt) < knee_scaled_norm2(r)) || !knee_balanced(rt))
            return;
        memcpy(q, qt, sizeof qt);
        memcpy(r, rt, sizeof rt);
        have_sums = 1;
    }
}
#endif

static int knee_dislocated(const pst_real q[5], const pst_real q0[5])
{
    return PST_M(fabs)(q[0]) > KNEE_DISLOCATED_ROT || PST_M(fabs)(q[1]) > KNEE_DISLOCATED_ROT ||
           PST_M(fabs)(q[2] - q0[2]) > KNEE_DISLOCATED_TR || PST_M(fabs)(q[3] - q0[3]) > KNEE_DISLOCATED_TR ||
           PST_M(fabs)(q[4] - q0[4]) > KNEE_DISLOCATED_TR;
}

static int knee_solve_args(const pst_knee *knee, pst_real flexion, const pst_knee_loads *loads,
                           const pst_knee_coords *start, const pst_knee_state *out)
{
    if (knee == NULL || loads == NULL || out == NULL) return PST_E_NULL;
    /* start may be &out->coords: it is copied before out is written */
    if (PST_OVERLAP(out, knee) || PST_OVERLAP(out, loads) ||
        (start != &out->coords && PST_OVERLAP(out, start)))
        return PST_E_ARG;
    if (!pst_is_finite(flexion)) return PST_E_NONFINITE;
    if (flexion < PST_KNEE_FLEXION_MIN || flexion > PST_KNEE_FLEXION_MAX) return PST_E_RANGE;
    if (knee_loads_ok(loads) != PST_OK) return knee_loads_ok(loads);
    if (!(knee->foundation[0][0] > PST_R(0.0)) || knee->n_bundles > (unsigned)PST_KNEE_MAX_BUNDLES)
        return PST_E_ARG;
    return PST_OK;
}

int pst_knee_solve(const pst_knee *knee, pst_real flexion, const pst_knee_loads *loads,
                   const pst_knee_coords *start, pst_knee_state *out)
{
    pst_knee_coords c0;
    pst_knee_iload il;
    pst_knee_sums sums;
    pst_real q[5], q0[5], r[5], dq[5], dqc[5], phi;
    int it, rc, c, ok = 0, have_sums = 1, steps = 0, shorter = 0;
    unsigned long work, eval, need = 0;
    if ((rc = knee_solve_args(knee, flexion, loads, start, out)) != PST_OK) return rc;
    phi = flexion * PST_DEG;
    if (start != NULL) {
        pst_rigid pose;
        c0 = *start;
        c0.flexion = flexion;
        if ((rc = pst_knee_pose(knee->side, &c0, &pose)) != PST_OK) return rc;
    }
    knee_to_internal(knee->side, start != NULL ? &c0 : NULL, loads, q, &il);
    if (start == NULL) knee_default_start(knee, phi, q);
    memcpy(q0, q, sizeof q0);
    eval = knee_work_eval(knee, phi);
    if (start == NULL) need = KNEE_FLOOR_HALF_STEPS * (eval + knee->n_bundles) / 2u;
    if ((rc = pst_knee_evaluate(knee, phi, q, &il, r, &sums, 1, NULL)) != PST_OK) return rc;
    work = eval + sums.taut;
    for (it = 0; it < PST_KNEE_NEWTON_ITER; it++) { /* bound: PST_KNEE_NEWTON_ITER */
        if ((ok = knee_balanced(r)) != 0 || knee_dislocated(q, q0)) break;
        if (PST_KNEE_FIXED_WORK && steps + 1 + (have_sums == 0) > PST_KNEE_WORK_STEPS)
            break; /* the budget could not pay another Newton step */
        if (have_sums == 0) {
            if (pst_knee_evaluate(knee, phi, q, &il, r, &sums, 1, NULL) != PST_OK) break;
            work += eval + sums.taut;
            steps++; /* a Newton step's worth: evaluation with sums, no line search */
        }
        if (knee_newton_step(knee, phi, q, r, &il, &sums, dq) != PST_OK) break;
        steps++;
        c = PST_KNEE_FIXED_WORK ? 0 : knee_follow_contacts(knee, phi, q, dq, dqc); /* fixed work: as budgeted */
        work += c != 0 ? KNEE_WORK_FOLLOW : 0u;
        if (knee_line_search(knee, phi, &il, dq, c != 0 ? dqc : NULL, q, r, &sums, &have_sums, &shorter,
                             PST_KNEE_FIXED_WORK ? PST_KNEE_WORK_SHORTER - shorter : KNEE_BACKTRACKS - 1, &work,
                             eval) != PST_OK)
            break;
    }
    PST_ASSERT(it <= PST_KNEE_NEWTON_ITER);
    if (ok == 0) ok = knee_balanced(r);
#if defined(PST_REAL_FLOAT)
    if (ok != 0) knee_polish(knee, phi, &il, q, r, &sums, have_sums, &steps);
#endif
    knee_pad_work(knee, phi, q, &il, &sums, steps, shorter, work, need, eval);
    /* Into *out directly (no staged copy: 540 B of Cortex-M4F stack less on
     * every caller's path). Every argument was checked above, and the
     * residual at this q has been evaluated without error before (the start
     * or the last line-search point), so this evaluation cannot fail half-way. */
    memset(out, 0, sizeof *out);
    if (pst_knee_evaluate(knee, phi, q, &il, r, &sums, 0, out) != PST_OK) return PST_E_UNREACHED;
    knee_to_public(knee->side, phi, q, r, out);
    out->iterations = it;
    out->converged = ok;
    return ok != 0 ? PST_OK : PST_E_UNREACHED;
}

int pst_knee_solve_from(const pst_knee *knee, pst_real flexion, const pst_knee_loads *loads,
                        const pst_knee_coords *start, pst_knee_state *out)
{
    int rc = pst_knee_solve(knee, flexion, loads, start, out);
    if (rc == PST_E_UNREACHED && start != NULL) rc = pst_knee_solve(knee, flexion, loads, NULL, out);
    return rc;
}
