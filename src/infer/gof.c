/* SPDX-License-Identifier: BSD-3-Clause */
/* gof.c - goodness of fit against the measurement noise (gof.h). */
#include "infer/gof.h"

#define GOF_MAX_ITER 300          /* series and continued fractions */
#define GOF_EPS PST_R(1e-12)
#define GOF_TINY PST_R(1e-30)
#define GOF_SD_EFFICIENCY PST_R(1.944) /* 1 + 2 (rho1^2 + rho2^2) of (1,-2,1)/sqrt(6) */

/* ln Gamma(x), x > 0: Lanczos (g = 5, 6 terms; relative error < 2e-10). */
static pst_real log_gamma(pst_real x)
{
    static const pst_real c[6] = {PST_R(76.18009172947146), PST_R(-86.50532032941677),
                                  PST_R(24.01409824083091), PST_R(-1.231739572450155),
                                  PST_R(0.1208650973866179e-2), PST_R(-0.5395239384953e-5)};
    pst_real y = x, t = x + PST_R(5.5), s = PST_R(1.000000000190015);
    int j;
    t -= (x + PST_R(0.5)) * PST_M(log)(t);
    for (j = 0; j < 6; j++) s += c[j] / ++y;
    return -t + PST_M(log)(PST_R(2.5066282746310005) * s / x);
}

/* Regularised upper incomplete gamma Q(a, x), a > 0, x > 0. */
static pst_real gamma_q(pst_real a, pst_real x)
{
    pst_real lead = -x + a * PST_M(log)(x) - log_gamma(a);
    int k;
    if (x < a + PST_R(1.0)) { /* series for P */
        pst_real ap = a, del = PST_R(1.0) / a, sum = del;
        for (k = 0; k < GOF_MAX_ITER; k++) {
            ap += PST_R(1.0);
            del *= x / ap;
            sum += del;
            if (PST_M(fabs)(del) < PST_M(fabs)(sum) * GOF_EPS) break;
        }
        return PST_R(1.0) - sum * PST_M(exp)(lead);
    } else { /* continued fraction for Q (modified Lentz) */
        pst_real b = x + PST_R(1.0) - a, c = PST_R(1.0) / GOF_TINY, d = PST_R(1.0) / b, h = d;
        for (k = 1; k <= GOF_MAX_ITER; k++) {
            pst_real an = -(pst_real)k * ((pst_real)k - a), del;
            b += PST_R(2.0);
            d = an * d + b;
            if (PST_M(fabs)(d) < GOF_TINY) d = GOF_TINY;
            c = b + an / c;
            if (PST_M(fabs)(c) < GOF_TINY) c = GOF_TINY;
            d = PST_R(1.0) / d;
            del = d * c;
            h *= del;
            if (PST_M(fabs)(del - PST_R(1.0)) < GOF_EPS) break;
        }
        return PST_M(exp)(lead) * h;
    }
}

pst_real pst_gof_chi2_p(pst_real chi2, pst_real nu)
{
    pst_real q;
    if (!(chi2 > PST_R(0.0)) || !(nu > PST_R(0.0))) return PST_R(1.0);
    q = gamma_q(PST_R(0.5) * nu, PST_R(0.5) * chi2);
    return q < PST_R(0.0) ? PST_R(0.0) : (q > PST_R(1.0) ? PST_R(1.0) : q);
}

/* Continued fraction of the incomplete beta (modified Lentz). */
static pst_real beta_cf(pst_real a, pst_real b, pst_real x)
{
    pst_real qab = a + b, qap = a + PST_R(1.0), qam = a - PST_R(1.0);
    /* cppcheck-suppress variableScope ; c carries from one iteration to the next */
    pst_real c = PST_R(1.0);
    pst_real d = PST_R(1.0) - qab * x / qap, h;
    int m;
    if (PST_M(fabs)(d) < GOF_TINY) d = GOF_TINY;
    d = PST_R(1.0) / d;
    h = d;
    for (m = 1; m <= GOF_MAX_ITER; m++) {
        pst_real rm = (pst_real)m, m2 = PST_R(2.0) * rm, aa, del;
        aa = rm * (b - rm) * x / ((qam + m2) * (a + m2));
        d = PST_R(1.0) + aa * d;
        if (PST_M(fabs)(d) < GOF_TINY) d = GOF_TINY;
        c = PST_R(1.0) + aa / c;
        if (PST_M(fabs)(c) < GOF_TINY) c = GOF_TINY;
        d = PST_R(1.0) / d;
        h *= d * c;
        aa = -(a + rm) * (qab + rm) * x / ((a + m2) * (qap + m2));
        d = PST_R(1.0) + aa * d;
        if (PST_M(fabs)(d) < GOF_TINY) d = GOF_TINY;
        c = PST_R(1.0) + aa / c;
        if (PST_M(fabs)(c) < GOF_TINY) c = GOF_TINY;
        d = PST_R(1.0) / d;
        del = d * c;
        h *= del;
        if (PST_M(fabs)(del - PST_R(1.0)) < GOF_EPS) break;
    }
    return h;
}

/* Regularised incomplete beta I_x(a, b), 0 <= x <= 1. */
static pst_real beta_i(pst_real a, pst_real b, pst_real x)
{
    pst_real lb;
    if (x <= PST_R(0.0)) return PST_R(0.0);
    if (x >= PST_R(1.0)) return PST_R(1.0);
    lb = log_gamma(a + b) - log_gamma(a) - log_gamma(b) + a * PST_M(log)(x) +
         b * PST_M(log)(PST_R(1.0) - x);
    if (x < (a + PST_R(1.0)) / (a + b + PST_R(2.0))) return PST_M(exp)(lb) * beta_cf(a, b, x) / a;
    return PST_R(1.0) - PST_M(exp)(lb) * beta_cf(b, a, PST_R(1.0) - x) / b;
}

pst_real pst_gof_f_p(pst_real f, pst_real nu1, pst_real nu2)
{
    pst_real p;
    if (!(f > PST_R(0.0)) || !(nu1 > PST_R(0.0)) || !(nu2 > PST_R(0.0))) return PST_R(1.0);
    p = beta_i(PST_R(0.5) * nu2, PST_R(0.5) * nu1, nu2 / (nu2 + nu1 * f));
    return p < PST_R(0.0) ? PST_R(0.0) : (p > PST_R(1.0) ? PST_R(1.0) : p);
}

static int same_curve(const pst_observation *a, const pst_observation *b)
{
    return a->dof == b->dof && a->flexion_deg == b->flexion_deg;
}

/* The nearest other rows of i's curve below (*lo) and above (*hi) in torque,
 * and the second nearest on each side (*lo2, *hi2); -1 where none. */
static void neighbours(const pst_observation *obs, unsigned n, const int *skip, unsigned i,
                       int nb[4])
{
    pst_real t = obs[i].torque_Nm;
    unsigned j;
    int k;
    for (k = 0; k < 4; k++) nb[k] = -1; /* lo, lo2, hi, hi2 */
    for (j = 0; j < n; j++) {
        pst_real tj = obs[j].torque_Nm;
        int side;
        if (j == i || (skip != NULL && skip[j]) || !same_curve(&obs[i], &obs[j])) continue;
        side = (tj < t || (tj == t && j < i)) ? 0 : 2;
        if (nb[side] < 0 || PST_M(fabs)(tj - t) < PST_M(fabs)(obs[nb[side]].torque_Nm - t)) {
            nb[side + 1] = nb[side];
            nb[side] = (int)j;
        } else if (nb[side + 1] < 0 ||
                   PST_M(fabs)(tj - t) < PST_M(fabs)(obs[nb[side + 1]].torque_Nm - t)) {
            nb[side + 1] = (int)j;
        }
    }
}

int pst_gof_roughness(const pst_observation *obs, unsigned n, const pst_real *r, const int *skip,
                      unsigned i, pst_real *e, int *interior)
{
    int nb[4], a, b;
    pst_real ta, tb, t = obs[i].torque_Nm, wa, wb;
    PST_ASSERT(i < n && n <= PST_CALIB_MAX_OBS);
    *e = PST_R(0.0);
    *interior = 0;
    neighbours(obs, n, skip, i, nb);
    PST_ASSERT(nb[0] < (int)n && nb[1] < (int)n && nb[2] < (int)n && nb[3] < (int)n);
    if (nb[0] >= 0 && nb[2] >= 0) {
        a = nb[0];
        b = nb[2];
        *interior = 1;
    } else if (nb[0] >= 0 && nb[1] >= 0) {
        a = nb[1];
        b = nb[0];
    } else if (nb[2] >= 0 && nb[3] >= 0) {
        a = nb[2];
        b = nb[3];
    } else {
        return 0;
    }
    ta = obs[a].torque_Nm;
    tb = obs[b].torque_Nm;
    if (tb == ta) { /* replicates: the difference of two */
        wa = PST_R(1.0);
        wb = PST_R(0.0);
    } else {
        wa = (tb - t) / (tb - ta);
        wb = (t - ta) / (tb - ta);
    }
    *e = (r[i] - wa * r[a] - wb * r[b]) /
         PST_M(sqrt)(PST_R(1.0) + wa * wa + wb * wb);
    return 1;
}

unsigned pst_gof_noise(const pst_observation *obs, unsigned n, const pst_real *r, const int *skip,
                       pst_real *sd, pst_real *dof)
{
    pst_real s = PST_R(0.0), e;
    unsigned i, m = 0;
    int in;
    for (i = 0; i < n; i++) {
        if (skip != NULL && skip[i]) continue;
        if (pst_gof_roughness(obs, n, r, skip, i, &e, &in) && in) {
            s += e * e;
            m++;
        }
    }
    *sd = m ? PST_M(sqrt)(s / (pst_real)m) : PST_R(0.0);
    *dof = (pst_real)m / GOF_SD_EFFICIENCY;
    return m;
}

/* Median of v[0..m) (sorted in place; insertion sort, m <= PST_CALIB_MAX_OBS). */
static pst_real median_of(pst_real *v, unsigned m)
{
    unsigned a, b;
    for (a = 1; a < m; a++)
        for (b = a; b > 0 && v[b - 1] > v[b]; b--) {
            pst_real t = v[b];
            v[b] = v[b - 1];
            v[b - 1] = t;
        }
    if (m == 0) return PST_R(0.0);
    return m % 2u ? v[m / 2u] : PST_R(0.5) * (v[m / 2u - 1u] + v[m / 2u]);
}

#define POLY_MAX 4 /* coefficients of the curve's local polynomial (cubic) */

/* Least-squares polynomial (np coefficients) of r on x over the m rows idx[]
 * except those with out[k] set; returns the residual sum of squares, or -1
 * when the normal equations are singular. */
static pst_real poly_ss(const pst_real *x, const pst_real *r, const unsigned *idx, unsigned m,
                        int np, const int *out)
{
    pst_real a[POLY_MAX][POLY_MAX + 1], c[POLY_MAX], ss = PST_R(0.0);
    unsigned k;
    int i, j, q;
    for (i = 0; i < np; i++)
        for (j = 0; j <= np; j++) a[i][j] = PST_R(0.0);
    for (k = 0; k < m; k++) {
        pst_real p[POLY_MAX], xk = x[idx[k]];
        if (out[k]) continue;
        p[0] = PST_R(1.0);
        for (i = 1; i < np; i++) p[i] = p[i - 1] * xk;
        for (i = 0; i < np; i++) {
            for (j = 0; j < np; j++) a[i][j] += p[i] * p[j];
            a[i][np] += p[i] * r[idx[k]];
        }
    }
    for (q = 0; q < np; q++) { /* Gauss-Jordan on the SPD normal equations */
        if (!(a[q][q] > PST_R(1e-9))) return PST_R(-1.0);
        for (i = 0; i < np; i++) {
            pst_real f = a[i][q] / a[q][q];
            if (i == q) continue;
            for (j = q; j <= np; j++) a[i][j] -= f * a[q][j];
        }
    }
    for (i = 0; i < np; i++) c[i] = a[i][np] / a[i][i];
    for (k = 0; k < m; k++) {
        pst_real xk = x[idx[k]], fit = PST_R(0.0), d;
        if (out[k]) continue;
        for (i = np - 1; i >= 0; i--) fit = fit * xk + c[i];
        d = r[idx[k]] - fit;
        ss += d * d;
    }
    return ss;
}

#define CURVE_MAX_OUT 3

/* Whether the next subset of at most CURVE_MAX_OUT of m rows (as sorted
 * indices sel[0..*k)) exists; advances sel in lexicographic order by size. */
static int next_subset(int *sel, int *k, int m, int max_k)
{
    int j = *k - 1;
    while (j >= 0 && sel[j] == m - *k + j) j--; /* bound: *k <= CURVE_MAX_OUT */
    if (j >= 0) {
        sel[j]++;
        for (j = j + 1; j < *k; j++) sel[j] = sel[j - 1] + 1;
        return 1;
    }
    if (*k >= max_k || *k + 1 > m) return 0;
    (*k)++;
    for (j = 0; j < *k; j++) sel[j] = j;
    return 1;
}

/* One curve's outliers (rows idx[0..m), torques scaled in x[]): the set of at
 * most CURVE_MAX_OUT rows whose removal lowers the residual sum of squares of
 * the curve's polynomial by more than penalty per row removed. out: m ints. */
static unsigned curve_outliers(const pst_real *x, const pst_real *r, const unsigned *idx,
                               unsigned m, pst_real penalty, int *out, int *flag)
{
    int np = m >= 9u ? 4 : (m >= 7u ? 3 : 2), max_out = m >= 9u ? 3 : (m >= 7u ? 2 : 1);
    int sel[CURVE_MAX_OUT], best_sel[CURVE_MAX_OUT], k = 0, best_k = 0, j;
    unsigned i;
    pst_real best;
    if (m < 5u) return 0;
    for (i = 0; i < m; i++) out[i] = 0;
    if ((best = poly_ss(x, r, idx, m, np, out)) < PST_R(0.0)) return 0;
    while (next_subset(sel, &k, (int)m, max_out)) { /* bound: sum C(m, <= 3) subsets */
        pst_real ss;
        for (j = 0; j < k; j++) out[sel[j]] = 1;
        ss = poly_ss(x, r, idx, m, np, out);
        for (j = 0; j < k; j++) out[sel[j]] = 0;
        if (ss >= PST_R(0.0) && ss + (pst_real)k * penalty < best) {
            best = ss + (pst_real)k * penalty;
            best_k = k;
            for (j = 0; j < k; j++) best_sel[j] = sel[j];
        }
    }
    for (j = 0; j < best_k; j++) flag[idx[best_sel[j]]] = 1;
    return (unsigned)best_k;
}

unsigned pst_gof_outliers(const pst_observation *obs, unsigned n, const pst_real *r,
                          pst_real z_limit, unsigned max_flags, pst_real *scratch, unsigned *idx,
                          int *out, int *flag)
{
    pst_real scale, e, lo, hi;
    unsigned i, j, m = 0, count = 0;
    int in;
    for (i = 0; i < n; i++) {
        flag[i] = 0;
        if (pst_gof_roughness(obs, n, r, NULL, i, &e, &in)) scratch[m++] = PST_M(fabs)(e);
    }
    scale = PST_R(1.4826) * median_of(scratch, m);
    if (!(scale > PST_R(0.0))) return 0;
    for (i = 0; i < n; i++) scratch[i] = PST_R(-1.0); /* the scaled torque, once per curve */
    for (i = 0; i < n; i++) { /* each curve once, from its first row */
        if (scratch[i] >= PST_R(0.0)) continue;
        m = 0;
        lo = hi = obs[i].torque_Nm;
        for (j = i; j < n; j++)
            if (same_curve(&obs[i], &obs[j])) {
                idx[m++] = j;
                if (obs[j].torque_Nm < lo) lo = obs[j].torque_Nm;
                if (obs[j].torque_Nm > hi) hi = obs[j].torque_Nm;
            }
        for (j = 0; j < m; j++)
            scratch[idx[j]] = hi > lo ? (obs[idx[j]].torque_Nm - lo) / (hi - lo) : PST_R(0.0);
        if (hi > lo)
            count += curve_outliers(scratch, r, idx, m, z_limit * z_limit * scale * scale,
                                    out, flag);
    }
    if (count > max_flags) { /* too many for gross errors: flag none */
        for (i = 0; i < n; i++) flag[i] = 0;
        count = 0;
    }
    return count;
}
