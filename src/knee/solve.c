/* SPDX-License-Identifier: BSD-3-Clause */
/* solve.c - the knee at a pose (pst_knee_eval) and its quasi-static
 * equilibrium (pst_knee_solve): damped Newton on the five free coordinates,
 * analytic Jacobian (jacobian.c), backtracking on the scaled residual. */
#include <string.h>

#include "core/lu.h"
#include "knee/knee.h"

/* rad and mm per Newton step, times the trust factor t (knee_trust; 1 with
 * fixed work) */
#define KNEE_STEP_ROT_MAX PST_R(0.1)
#define KNEE_STEP_TR_MAX PST_R(3.0)
#define KNEE_TRUST_MAX PST_R(2.0)  /* t at most (0.2 rad, 6 mm) */
#define KNEE_TRUST_MIN PST_R(0.25) /* t at least */
#define KNEE_BACKTRACKS 10              /* step halvings per iteration */
#define KNEE_ARM PST_R(25.0)            /* mm: torque / KNEE_ARM is weighed against force in the step control */
#define KNEE_DISLOCATED_ROT PST_R(1.05) /* rad (60 degrees): beyond, no balance is sought */
#define KNEE_DISLOCATED_TR PST_R(50.0)  /* mm */
#define KNEE_TURN PST_R(10.0)          /* line search: how far the load along the step may turn against it */
#define KNEE_START_OVERLAP PST_R(0.1)  /* mm of the first contact in the default start */

/* The loads finite and in range, then the model usable (a set implant, the
 * bundle count in range): the argument checks pst_knee_eval and
 * pst_knee_solve share. */
static int knee_loads_ok(const pst_knee *knee, const pst_knee_loads *l)
{
    const pst_real v[5] = {l->compression, l->ap, l->ml, l->vv, l->ie}; /* forces, then torques */
    int i;
    for (i = 0; i < 5; i++)
        if (!pst_is_finite(v[i])) return PST_E_NONFINITE;
    for (i = 0; i < 5; i++)
        if (PST_M(fabs)(v[i]) > (i < 3 ? PST_KNEE_FORCE_MAX : PST_KNEE_TORQUE_MAX)) return PST_E_RANGE;
    if (!(knee->foundation[0][0] > PST_R(0.0)) || knee->n_bundles > (unsigned)PST_KNEE_MAX_BUNDLES)
        return PST_E_ARG;
    return PST_OK;
}

PST_NOINLINE static void knee_to_internal(int side, const pst_knee_coords *c, const pst_knee_loads *l, pst_real q[5],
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
PST_NOINLINE static void knee_to_public(int side, pst_real phi, const pst_real q[5], const pst_real r[5], pst_knee_state *st)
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
    pst_knee_iload il;
    pst_real q[5], r[5];
    int rc;
    if (knee == NULL || coords == NULL || loads == NULL || out == NULL) return PST_E_NULL;
    if (PST_OVERLAP(out, knee) || PST_OVERLAP(out, coords) || PST_OVERLAP(out, loads)) return PST_E_ARG;
    if ((rc = pst_knee_pose(knee->side, coords, &pose)) != PST_OK) return rc;
    if ((rc = knee_loads_ok(knee, loads)) != PST_OK) return rc;
    memset(out, 0, sizeof *out);
    knee_to_internal(knee->side, coords, loads, q, &il);
    if ((rc = pst_knee_residual(knee, coords->flexion * PST_DEG, q, &il, r, out)) != PST_OK) return rc;
    knee_to_public(knee->side, coords->flexion * PST_DEG, q, r, out);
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
    int i;
    for (i = 0; i < 5; i++)
        if (!(PST_M(fabs)(r[i]) <= (i < 2 ? PST_KNEE_TOL_TORQUE * PST_R(1000.0) : PST_KNEE_TOL_FORCE))) return 0;
    return 1;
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

static void knee_pose_q(pst_real phi, const pst_real q[5], pst_rigid *pose)
{
    int j;
    pst_knee_rotation(phi, q[0], q[1], pose->rotation);
    for (j = 0; j < 3; j++) pose->translation[j] = q[2 + j];
}

/* The contact force is quadratic in the overlap (F = a max(d, 0)^2), the
 * Newton model linear in it: a compartment unloading towards lift-off (the
 * LC design's lateral condyle at VV +4..5 N*m) only halved its overlap per
 * step, and one lifted off was invisible to the model until a step had pushed
 * it back in. So the step keeps each compartment's law exact along its
 * overlap change x_c = g_c . dq (g_c = dd_c/dq, the rest of the model linear):
 * with dq0 = -J^-1 r, u_c = J^-1 g_c (one factorisation, three right-hand
 * sides) and S_cd = g_c . u_d,
 *   x_c = g_c . dq0 + sum_d S_cd N_d(x_d),
 *   N_c(x) = F(d_c + x) - F(d_c) - F'(d_c) x,
 * the force the linear model misses (a loaded compartment that lifts off has
 * its force taken out of the step: an active-set step; one not loaded comes
 * in with its force); then dq = dq0 + sum_c N_c(x_c) u_c. N is C^1 and, J
 * being the negative Hessian of an energy, x - S N(x) is monotonic for one
 * compartment, so KNEE_LIFT_ROUNDS Newton rounds on the 2 x 2 system solve
 * it (to KNEE_LIFT_TOL: a model, not the balance); unsolved, a determinant
 * <= 0, or an overlap change beyond the step's translation limit lim (a
 * compartment predicted to lift off by hundreds of mm when it leaves the last
 * stiffness against a load: the step limit would cut that step, and the
 * quadratic law is not scale-free, so the solution means nothing), the plain
 * step is kept. */
#define KNEE_FOLLOW_MAX PST_R(1.0) /* mm: the curvature correction's (knee_follow_contacts) */
#define KNEE_FOLLOW_MIN PST_R(0.1) /* mm: below, the straight step's error is negligible */
#define KNEE_LIFT_ROUNDS 12
#define KNEE_LIFT_TOL PST_R(1e-5) /* mm of overlap change */
/* N_c(x) = F(d_c + x) - F(d_c) - F'(d_c) x with F(d) = a_c max(d, 0)^2, and dN/dx */
PST_NOINLINE static pst_real knee_contact_rest(pst_real a, pst_real d, pst_real x, pst_real *slope)
{
    pst_real d1 = d + x > PST_R(0.0) ? d + x : PST_R(0.0), d0 = d > PST_R(0.0) ? d : PST_R(0.0);
    *slope = PST_R(2.0) * a * (d1 - d0);
    return a * (d1 * d1 - d0 * d0) - PST_R(2.0) * a * d0 * x;
}

static void knee_quadratic_contacts(const pst_real g[2][5], const pst_real d0[2], const pst_real a[2], pst_real lim,
                                    pst_real u[15])
{
    const pst_real p0 = knee_dot5(g[0], u), p1 = knee_dot5(g[1], u);
    const pst_real s00 = knee_dot5(g[0], u + 5), s01 = knee_dot5(g[0], u + 10);
    const pst_real s10 = knee_dot5(g[1], u + 5), s11 = knee_dot5(g[1], u + 10);
    pst_real x0 = p0, x1 = p1, n0, n1, e0, e1;
    int k, j;
    for (k = 0; k <= KNEE_LIFT_ROUNDS; k++) { /* bound: KNEE_LIFT_ROUNDS + 1 */
        pst_real h0, h1, m0, m1, m2, m3, det;
        n0 = knee_contact_rest(a[0], d0[0], x0, &e0);
        n1 = knee_contact_rest(a[1], d0[1], x1, &e1);
        h0 = x0 - s00 * n0 - s01 * n1 - p0;
        h1 = x1 - s10 * n0 - s11 * n1 - p1;
        if (PST_M(fabs)(h0) + PST_M(fabs)(h1) <= KNEE_LIFT_TOL) break;
        if (k == KNEE_LIFT_ROUNDS) return; /* unsolved: the plain step */
        m0 = PST_R(1.0) - s00 * e0;
        m1 = -s01 * e1;
        m2 = -s10 * e0;
        m3 = PST_R(1.0) - s11 * e1;
        det = m0 * m3 - m1 * m2;
        if (!(det > PST_R(0.0))) return; /* not monotonic here: the plain step */
        x0 -= (h0 * m3 - h1 * m1) / det;
        x1 -= (m0 * h1 - m2 * h0) / det;
    }
    if (PST_M(fabs)(x0) > lim || PST_M(fabs)(x1) > lim) return; /* beyond the step limit: the plain step */
    for (j = 0; j < 5; j++) u[j] += n0 * u[5 + j] + n1 * u[10 + j];
}

/* Scale the step d so no rotation exceeds KNEE_STEP_ROT_MAX and no
 * translation KNEE_STEP_TR_MAX; 0 (d untouched) when it is not finite. */
static pst_real knee_limit_step(pst_real d[5], pst_real t)
{
    const pst_real rot = KNEE_STEP_ROT_MAX * t, tr = KNEE_STEP_TR_MAX * t;
    pst_real scale = PST_R(1.0);
    int j;
    for (j = 0; j < 5; j++) {
        pst_real lim = j < 2 ? rot : tr;
        if (!pst_is_finite(d[j])) return 0;
        if (PST_M(fabs)(d[j]) * scale > lim) scale = lim / PST_M(fabs)(d[j]);
    }
    for (j = 0; j < 5; j++) d[j] *= scale;
    return scale;
}

/* The Newton step from the Jacobian jac at q (destroyed), as above, then
 * scaled so no rotation exceeds t KNEE_STEP_ROT_MAX and no translation
 * t KNEE_STEP_TR_MAX; pred (knee_follow_contacts, knee_trust): [c] the overlap
 * the linear model predicts after the step, d_c + g_c . dq, [3 + c] the
 * overlap d_c at q, [2] the limits' scale, negative when the step moves the
 * contact less than KNEE_FOLLOW_MIN (and with fixed work: not followed).
 * Nonzero when jac is singular. Not inlined: its frame (and the two contact
 * evaluations below it) sits beside pst_knee_jacobian_finish's on the stack.
 * Fixed work: the plain step (no contact evaluation, as budgeted). */
PST_NOINLINE static int knee_step_solve(const pst_knee *knee, pst_real phi, const pst_real q[5],
                                        const pst_real r[5], pst_real jac[25], pst_real dq[5], pst_real pred[5],
                                        int quad, pst_real t)
{
    const pst_real wa[3] = {PST_M(cos)(phi), -PST_M(sin)(phi), PST_R(0.0)};
    pst_knee_contact k;
    pst_rigid pose;
    pst_real b[15], g[2][5], d0[2], a[2];
    int c, j, big;
    knee_pose_q(phi, q, &pose);
    for (j = 0; j < 5; j++) b[j] = -r[j];
    for (c = 0; c < 2 && !PST_KNEE_FIXED_WORK; c++) { /* the contacts at q: the quadratic step's and pred */
        pst_knee_contact_at(knee, c, phi, wa, &pose, &k, NULL);
        d0[c] = k.d;
        a[c] = k.foundation;
        memcpy(g[c], k.grad, sizeof g[c]);
    }
    if (quad) memcpy(b + 5, g, sizeof g);
    if (pst_lu_solve(jac, 5, 5, b, quad ? 3 : 1) != 0) return 1;
    if (quad) knee_quadratic_contacts((const pst_real(*)[5])g, d0, a, KNEE_STEP_TR_MAX * t, b);
    if ((pred[2] = knee_limit_step(b, t)) == PST_R(0.0)) return 1;
    memcpy(dq, b, 5 * sizeof *dq);
    big = PST_M(fabs)(dq[2]) + PST_M(fabs)(dq[3]) + PST_M(fabs)(dq[4]) +
              KNEE_ARM * (PST_M(fabs)(dq[0]) + PST_M(fabs)(dq[1])) >= KNEE_FOLLOW_MIN;
    for (c = 0; c < 2 && !PST_KNEE_FIXED_WORK; c++) {
        pred[c] = d0[c] + knee_dot5(g[c], dq);
        pred[3 + c] = d0[c];
    }
    if (big == 0 || PST_KNEE_FIXED_WORK) pred[2] = -pred[2];
    return 0;
}

/* The Newton step at q (residual r, the bundles' Jacobian sums at q):
 * J dq = -r with the analytic J (jacobian.c), the contacts' quadratic law
 * kept (knee_step_solve); a singular J gets a small diagonal shift once. */
static int knee_newton_step(const pst_knee *knee, pst_real phi, const pst_real q[5], const pst_real r[5],
                            const pst_knee_iload *il, pst_knee_sums *sums, pst_real dq[5], pst_real pred[5],
                            int quad, pst_real t)
{
    pst_real jac[25], big = PST_R(0.0);
    int i;
    pst_knee_jacobian_finish(knee, phi, q, il, sums, jac);
    for (i = 0; i < 5; i++)
        if (PST_M(fabs)(jac[6 * i]) > big) big = PST_M(fabs)(jac[6 * i]);
    if (knee_step_solve(knee, phi, q, r, jac, dq, pred, quad, t) != 0) {
        /* singular (rare): the Jacobian formed again rather than kept in a
         * copy (100 B of Cortex-M4F stack on the solver's deepest path); its
         * sums gathered again, as pst_knee_jacobian_finish adds to them; dq is
         * the residual's scratch */
        if (pst_knee_evaluate(knee, phi, q, il, dq, sums, 1, NULL) != PST_OK) return PST_E_NUMERIC;
        pst_knee_jacobian_finish(knee, phi, q, il, sums, jac);
        for (i = 0; i < 5; i++) jac[6 * i] += PST_R(1e-6) * big + PST_REAL_EPS;
        if (knee_step_solve(knee, phi, q, r, jac, dq, pred, quad, t) != 0) return PST_E_NUMERIC;
    }
    return PST_OK;
}

/* Work units: one bundle summed with its Jacobian terms is 1 (383
 * instructions, x86-64); an evaluation with the Jacobian sums costs
 * knee_work_eval(knee) on top (the slack bundles' lengths, the contacts, the
 * Jacobian's assembly: n_bundles / 2 and KNEE_WORK_TORUS per toroidal
 * compartment), a Newton step's solve KNEE_WORK_STEP (knee_step_solve: two
 * contact evaluations, three right-hand sides), a corrected step
 * KNEE_WORK_FOLLOW (two contact evaluations); fitted to the benchmark box's
 * instruction counts with the floor off (within 0.6 %). */
#define KNEE_WORK_TORUS 36u
#define KNEE_WORK_STEP 10u
#define KNEE_WORK_FOLLOW 11u

/* The Newton step is straight in q; a loaded compartment's contact is curved.
 * A condyle sliding in a conforming dish (the anchor's lateral one: 5.5 mm
 * between the two radii) leaves the dish by s^2 / (2 rho) along a straight
 * step s: the full step overloaded such a compartment by a kilonewton and the
 * next steps crawled back (the slow tail of the box: 12 Newton steps at VV
 * 5 N*m where 7 sufficed at 0). So the full step gets its translation
 * corrected (one Gauss-Newton round, minimal norm) so that each compartment
 * loaded at q and after the linear step has the overlap the linear model
 * predicts, d + grad . dq; at most KNEE_FOLLOW_MAX mm of correction, then the
 * step limits.
 * Before that, a trust region on the overlap the model did not predict: a
 * compartment not followed (unloaded at q, or predicted to lift off) that the
 * straight step drives into its dish deeper than predicted, by err, is a
 * step beyond the linear geometry (an LC condyle swung 0.2 rad in I-E came
 * back 2.7 mm deep, a kilonewton the line search then halved away in five
 * trials). The step (dq itself) is shortened once by sqrt(lim / err), lim the
 * deepest loaded overlap at q (at least KNEE_FOLLOW_MIN): the error of a
 * straight step in a curved contact grows with its length squared.
 * Geometry only (two or four contact evaluations, no bundle; *work counts
 * them); returns 0 when no compartment is followed (no correction). Not
 * inlined: its frame is beside knee_newton_step's on the stack, not added
 * to the solver's. */
PST_NOINLINE static int knee_follow_contacts(const pst_knee *knee, pst_real phi, const pst_real q[5],
                                             pst_real dq[5], pst_real pred[5], pst_real dqc[5], pst_real t,
                                             unsigned long *work)
{
    const pst_real wa[3] = {PST_M(cos)(phi), -PST_M(sin)(phi), PST_R(0.0)};
    pst_knee_contact k;
    pst_rigid pose;
    pst_real n[2][3], e[2], a11, a12, a22, det, y[2], lim = KNEE_FOLLOW_MIN;
    int c, j, on = 0, round;
    if (pred[2] < PST_R(0.0)) return 0;
    for (c = 0; c < 2; c++) {
        if (pred[3 + c] > lim) lim = pred[3 + c];
        if (pred[3 + c] > PST_R(0.0) && pred[c] > PST_R(0.0)) on |= 1 << c;
    }
    for (round = 0; round < 2; round++) { /* bound: 2 (one shortening) */
        pst_real err = PST_R(0.0);
        for (j = 0; j < 5; j++) dqc[j] = q[j] + dq[j];
        knee_pose_q(phi, dqc, &pose);
        *work += KNEE_WORK_FOLLOW;
        for (c = 0; c < 2; c++) { /* a compartment not followed: e = 0, n = 0 (its row of the system the identity's) */
            int f = on >> c & 1;
            pst_knee_contact_at(knee, c, phi, wa, &pose, &k, NULL);
            e[c] = f ? pred[c] - k.d : PST_R(0.0);
            for (j = 0; j < 3; j++) n[c][j] = f ? k.grad[2 + j] : PST_R(0.0);
            if (!f && k.d - PST_M(fmax)(pred[c], PST_R(0.0)) > err) err = k.d - PST_M(fmax)(pred[c], PST_R(0.0));
        }
        if (round == 1 || !(err > lim)) break;
        err = PST_M(sqrt)(lim / err);
        for (j = 0; j < 5; j++) dq[j] *= err;
        for (c = 0; c < 2; c++) pred[c] = pred[3 + c] + err * (pred[c] - pred[3 + c]);
    }
    if (on == 0) return 0;
    a11 = on & 1 ? pst_dot3(n[0], n[0]) : PST_R(1.0);
    a12 = pst_dot3(n[0], n[1]);
    a22 = on & 2 ? pst_dot3(n[1], n[1]) : PST_R(1.0);
    det = a11 * a22 - a12 * a12;
    if (!(det > PST_R(1e-6) * a11 * a22)) return 0;
    y[0] = (e[0] * a22 - e[1] * a12) / det;
    y[1] = (a11 * e[1] - a12 * e[0]) / det;
    for (j = 0; j < 5; j++) dqc[j] = j < 2 ? PST_R(0.0) : y[0] * n[0][j - 2] + y[1] * n[1][j - 2];
    if (knee_limit_step(dqc, KNEE_FOLLOW_MAX / KNEE_STEP_TR_MAX) == PST_R(0.0)) return 0; /* at most KNEE_FOLLOW_MAX */
    for (j = 0; j < 5; j++) dqc[j] += dq[j];
    return knee_limit_step(dqc, t) > PST_R(0.0);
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

/* A default-start solve pays at least the work of KNEE_FLOOR_QUARTERS / 4
 * Newton steps at which every bundle is taut (the default build's floor):
 * 6.25 on spherical compartments, 6.75 on toroidal ones. The rule: the
 * largest whole quarter whose floor costs no more than the median unpadded
 * solve over bench_box.c's wide knee box (37 default-start cases per design,
 * MC and LC pooled; docs/knee.md "Cost"), so that half of that box pays
 * nothing; sized there, checked on the narrower benchmark box. */
#define KNEE_FLOOR_QUARTERS 25u
#define KNEE_FLOOR_QUARTERS_TORUS 27u
#define KNEE_FLOOR_PAD_MAX 16 /* evaluations at most to pay it */
PST_NOINLINE static unsigned long knee_work_eval(const pst_knee *knee, pst_real phi)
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
        int full = need - work > (eval + sums->taut) / 2u; /* else half the work: no Jacobian sums */
        if (pst_knee_evaluate(knee, phi, q, il, r, sums, full, NULL) != PST_OK) return;
        if (full) pst_knee_jacobian_finish(knee, phi, q, il, sums, jac);
        work += full ? eval + sums->taut : (eval + sums->taut) / 2u;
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
                        pst_knee_sums *sums, int have_sums, int *steps, int quad)
{
    pst_real qt[5], rt[5], dq[5], pred[5];
    int p, j;
    for (p = 0; p < KNEE_POLISH; p++) { /* bound: KNEE_POLISH */
        if (PST_KNEE_FIXED_WORK && *steps + 2 > PST_KNEE_WORK_STEPS) return; /* what the budget can pay */
        if (have_sums == 0) {
            if (pst_knee_evaluate(knee, phi, q, il, r, sums, 1, NULL) != PST_OK) return;
            ++*steps;
        }
        ++*steps;
        if (knee_newton_step(knee, phi, q, r, il, sums, dq, pred, quad, PST_R(1.0)) != PST_OK) return;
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
    int j;
    for (j = 0; j < 5; j++)
        if (j < 2 ? PST_M(fabs)(q[j]) > KNEE_DISLOCATED_ROT : PST_M(fabs)(q[j] - q0[j]) > KNEE_DISLOCATED_TR) return 1;
    return 0;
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
    return knee_loads_ok(knee, loads);
}

/* Newton iterations of the quadratic contact pass at most: a pass that has
 * not balanced by then is abandoned for the plain one (bench_box.c's anchor
 * corner at 120 deg, 0 N, VV and I-E +10 N*m slid towards a false valley at
 * 53 degrees of I-E for 80 iterations, 7 M instructions); 12 is above the
 * 10 the slowest protocol-box solve takes. */
#define KNEE_QUAD_ITER 12
/* One pass of damped Newton from q (r its residual, sums its Jacobian sums,
 * *have_sums = 1), quad: the quadratic contact step (knee_step_solve); q, r
 * and the counts updated, *ok = balanced; returns the iterations. Inlined:
 * no frame of its own on the solver's deepest stack path. */
PST_ALWAYS_INLINE int knee_newton_pass(const pst_knee *knee, pst_real phi, const pst_knee_iload *il,
                                       const pst_real q0[5], int quad, pst_real q[5], pst_real r[5],
                                       pst_knee_sums *sums, int *have_sums, int *steps, int *shorter,
                                       unsigned long *work, unsigned long eval, int *ok)
{
    pst_real dq[5], dqc[5], pred[5], t = PST_R(1.0);
    int it;
    for (it = 0; it < (quad ? KNEE_QUAD_ITER : PST_KNEE_NEWTON_ITER); it++) { /* bound: PST_KNEE_NEWTON_ITER */
        pst_real n0;
        int c, sh0;
        if ((*ok = knee_balanced(r)) != 0 || knee_dislocated(q, q0)) break;
        if (PST_KNEE_FIXED_WORK && *steps + 1 + (*have_sums == 0) > PST_KNEE_WORK_STEPS)
            break; /* the budget could not pay another Newton step */
        if (*have_sums == 0) {
            if (pst_knee_evaluate(knee, phi, q, il, r, sums, 1, NULL) != PST_OK) break;
            *work += eval + sums->taut;
            ++*steps; /* a Newton step's worth: evaluation with sums, no line search */
        }
        if (knee_newton_step(knee, phi, q, r, il, sums, dq, pred, quad, t) != PST_OK) break;
        ++*steps;
        *work += KNEE_WORK_STEP;
        c = PST_KNEE_FIXED_WORK ? 0 : knee_follow_contacts(knee, phi, q, dq, pred, dqc, t, work); /* fixed work: as budgeted */
        n0 = knee_scaled_norm2(r);
        sh0 = *shorter;
        if (knee_line_search(knee, phi, il, dq, c != 0 ? dqc : NULL, q, r, sums, have_sums, shorter,
                             PST_KNEE_FIXED_WORK ? PST_KNEE_WORK_SHORTER - *shorter : KNEE_BACKTRACKS - 1, work,
                             eval) != PST_OK)
            break;
        if (PST_KNEE_FIXED_WORK) continue;
        if (*shorter != sh0 || !(knee_scaled_norm2(r) < n0))
            t = t > KNEE_TRUST_MIN * PST_R(2.0) ? t * PST_R(0.5) : KNEE_TRUST_MIN;
        else if (PST_M(fabs)(pred[2]) < PST_R(1.0))
            t = t < KNEE_TRUST_MAX * PST_R(0.5) ? t * PST_R(2.0) : KNEE_TRUST_MAX;
    }
    return it;
}

int pst_knee_solve(const pst_knee *knee, pst_real flexion, const pst_knee_loads *loads,
                   const pst_knee_coords *start, pst_knee_state *out)
{
    pst_knee_coords c0;
    pst_knee_iload il;
    pst_knee_sums sums;
    pst_real q[5], q0[5], r[5], phi;
    /* cppcheck-suppress unreadVariable ; set for every compiler's flow analysis: the pass loop always runs */
    int it = 0, rc, ok = 0, have_sums = 1, steps = 0, shorter = 0, pass, quad = 0;
    unsigned long work = 0, eval, need = 0;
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
    if (start == NULL)
        need = (eval > knee->n_bundles / 2u ? KNEE_FLOOR_QUARTERS_TORUS : KNEE_FLOOR_QUARTERS) *
               (eval + knee->n_bundles + KNEE_WORK_STEP) / 4u;
    /* From the default start, pass 0 with the quadratic contact step; when it
     * finds no balance (its bolder lift-off steps can slide a condyle out of
     * the dish's reach), pass 1 from the same start with the plain step, so
     * no status is lost to it. A continued solve (start given: it begins near
     * its balance, where the step's two contact evaluations cost more than
     * they save) and fixed work: the plain pass only. */
    for (pass = PST_KNEE_FIXED_WORK || start != NULL; pass < 2 && ok == 0; pass++) { /* bound: 2 passes */
        quad = pass == 0;
        memcpy(q, q0, sizeof q);
        if ((rc = pst_knee_evaluate(knee, phi, q, &il, r, &sums, 1, NULL)) != PST_OK) return rc;
        work += eval + sums.taut;
        have_sums = 1;
        it = knee_newton_pass(knee, phi, &il, q0, quad, q, r, &sums, &have_sums, &steps, &shorter, &work, eval, &ok);
        PST_ASSERT(it <= PST_KNEE_NEWTON_ITER);
        if (ok == 0) ok = knee_balanced(r);
    }
#if defined(PST_REAL_FLOAT)
    if (ok != 0) knee_polish(knee, phi, &il, q, r, &sums, have_sums, &steps, quad);
#endif
    knee_pad_work(knee, phi, q, &il, &sums, steps, shorter, work, need, eval);
    /* Into *out directly (no staged copy: 540 B of Cortex-M4F stack less on
     * every caller's path). Every argument was checked above, and the
     * residual at this q has been evaluated without error before (the start
     * or the last line-search point), so this evaluation cannot fail half-way. */
    memset(out, 0, sizeof *out);
    if (pst_knee_evaluate(knee, phi, q, &il, r, &sums, 0, out) != PST_OK) return PST_E_UNREACHED;
    knee_to_public(knee->side, phi, q, r, out);
    out->iterations = it; /* the last pass's */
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
