/* SPDX-License-Identifier: BSD-3-Clause */
/* lm.c - bounded Levenberg-Marquardt by reverse communication: the solver
 * never calls the model; it tells the caller what it needs next (a Jacobian
 * at x, residuals at the trial point xt, or the residuals at an accepted
 * point) and the caller answers with the model's numbers. One solver serves
 * every joint model without function pointers (core.h, docs/architecture.md). */
#include "core/core.h"

static int lm_frozen(const pst_lm *s, int j)
{
    return (int)((s->freeze >> (unsigned)j) & 1u);
}

/* LM step on the free parameters: (A + lambda I) d = -g, d = 0 for frozen
 * ones. The frozen rows and columns are the identity with a zero right-hand
 * side, so the free block's factor and solution are those of the compacted
 * system and no stack array scales with np (the knee fits 40 parameters). */
static int lm_step(pst_lm *s)
{
    int i, j, ld = s->ld;
    PST_ASSERT(s->np >= 1 && s->np <= PST_LM_MAX_PARAMS && s->np <= ld);
    PST_ASSERT(s->lambda >= PST_R(0.0)); /* set by lm_propose before any step */
    for (i = 0; i < s->np; i++) {
        int fi = lm_frozen(s, i);
        for (j = 0; j < s->np; j++)
            s->m[i * ld + j] = fi || lm_frozen(s, j) ? PST_R(0.0) : s->a[i * ld + j];
        s->m[i * ld + i] = fi ? PST_R(1.0) : s->m[i * ld + i] + s->lambda;
        s->step[i] = fi ? PST_R(0.0) : -s->g[i];
    }
    return pst_cholesky_solve(s->m, s->np, ld, s->step, s->step) != 0 ? -1 : 0; /* x may alias b */
}

/* The normal equations at x (the caller has filled jac and r there), the
 * first damping, and the active set: on a bound with the descent direction
 * pointing out. */
static void lm_linearise(pst_lm *s)
{
    int j;
    pst_normal_equations(s->jac, s->r, s->n, s->np, s->ld, s->a, s->g);
    if (s->lambda < PST_R(0.0)) {
        pst_real dmax = PST_R(0.0);
        for (j = 0; j < s->np; j++)
            if (s->a[j * s->ld + j] > dmax) dmax = s->a[j * s->ld + j];
        s->lambda = PST_LM_LAMBDA_START * (dmax > PST_R(0.0) ? dmax : PST_R(1.0));
    }
    s->freeze = 0u;
    for (j = 0; j < s->np; j++) {
        pst_real sc = s->scale[j];
        if ((s->x[j] <= s->lo[j] + PST_LM_BOUND_TOL * sc && s->g[j] > PST_R(0.0)) ||
            (s->x[j] >= s->hi[j] - PST_LM_BOUND_TOL * sc && s->g[j] < PST_R(0.0)))
            s->freeze |= (uint64_t)1u << (unsigned)j;
    }
    s->tries = 0;
}

/* Next trial point in xt, or DONE when the iteration cannot improve (tries or
 * evaluations spent, or no move left: stationary). */
static int lm_propose(pst_lm *s)
{
    int j;
    for (; s->tries < s->max_tries && s->evaluations < s->max_evals; s->tries++) {
        pst_real smax = PST_R(0.0);
        if (lm_step(s) != 0) {
            s->lambda *= PST_LM_LAMBDA_UP;
            continue;
        }
        for (j = 0; j < s->ld; j++) s->xt[j] = s->x[j];
        for (j = 0; j < s->np; j++) {
            pst_real sc = s->scale[j], v = s->x[j] + s->step[j] * sc;
            if (v < s->lo[j]) v = s->lo[j];
            if (v > s->hi[j]) v = s->hi[j];
            if (PST_M(fabs)(v - s->x[j]) / sc > smax) smax = PST_M(fabs)(v - s->x[j]) / sc;
            s->xt[j] = v;
        }
        if (!(smax > PST_LM_MIN_STEP)) break;
        return PST_LM_TRIAL;
    }
    s->converged = s->evaluations < s->max_evals;
    return PST_LM_DONE;
}

int pst_lm_start(pst_lm *s, pst_real cost)
{
    s->cost = cost;
    s->new_cost = cost;
    s->lambda = PST_R(-1.0);
    s->evaluations = 1;
    s->iterations = 0;
    s->converged = 0;
    s->it = 0;
    s->tries = 0;
    s->phase = PST_LM_JACOBIAN;
    if (s->max_iter <= 0) s->phase = PST_LM_DONE;
    return s->phase;
}

int pst_lm_next(pst_lm *s, int ok, pst_real cost)
{
    switch (s->phase) {
    case PST_LM_JACOBIAN:
        lm_linearise(s);
        s->phase = lm_propose(s);
        break;
    case PST_LM_TRIAL:
        s->evaluations++;
        if (ok && cost < s->cost) {
            int j;
            s->new_cost = cost;
            for (j = 0; j < s->ld; j++) s->x[j] = s->xt[j];
            s->iterations++;
            s->lambda = s->lambda / PST_LM_LAMBDA_DOWN;
            if (s->lambda < PST_LM_LAMBDA_MIN) s->lambda = PST_LM_LAMBDA_MIN;
            s->phase = PST_LM_ACCEPT;
            break;
        }
        s->lambda *= PST_LM_LAMBDA_UP;
        s->tries++;
        s->phase = lm_propose(s);
        break;
    case PST_LM_ACCEPT: {
        /* cost: the residuals at the accepted x, recomputed by the caller */
        pst_real drop = s->cost - s->new_cost;
        s->cost = cost;
        if (drop <= s->rel_drop * cost || cost <= PST_LM_COST_FLOOR * (pst_real)s->n) {
            s->converged = 1;
            s->phase = PST_LM_DONE;
        } else {
            s->it++;
            s->phase = s->it < s->max_iter ? PST_LM_JACOBIAN : PST_LM_DONE;
        }
        break;
    }
    default:
        s->phase = PST_LM_DONE;
        break;
    }
    return s->phase;
}
