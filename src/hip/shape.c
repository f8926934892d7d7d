/* SPDX-License-Identifier: BSD-3-Clause */
/* shape.c - attachment-site shape model: node reconstruction from PC scores and
 * the plane-ellipse fit that turns nodes into a pst_ellipse. */
#include "hip/hip.h"
#include "shape_tables.h"

const pst_shape_info *pst_shape_table_info(void) { return &pst_shape_table; }

int pst_shape_scores_check(const pst_real s[PST_SHAPE_MODES])
{
    int j;
    for (j = 0; j < PST_SHAPE_MODES; j++)
        if (!pst_is_finite(s[j])) return PST_E_NONFINITE;
    for (j = 0; j < PST_SHAPE_MODES; j++)
        if (!(PST_M(fabs)(s[j]) <= PST_SHAPE_SCORE_MAX)) return PST_E_RANGE;
    return PST_OK;
}

/* No checks: scores valid, site and node in range. */
static void node_at(const pst_real s[PST_SHAPE_MODES], int site, int node, pst_real out[3])
{
    int k, j;
    PST_ASSERT(site >= 0 && site < PST_SHAPE_SITES && node >= 0 && node < PST_SHAPE_NODES);
    for (k = 0; k < 3; k++) {
        pst_real x = pst_shape_mean[site][node][k];
        for (j = 0; j < PST_SHAPE_MODES; j++) x += s[j] * pst_shape_mode[j][site][node][k];
        out[k] = x;
    }
}

int pst_shape_node(const pst_real scores[PST_SHAPE_MODES], int site, int node, pst_real out[3])
{
    int rc;
    if (scores == NULL || out == NULL) return PST_E_NULL;
    if (pst_overlaps(out, 3 * sizeof *out, scores, PST_SHAPE_MODES * sizeof *scores)) return PST_E_ARG;
    if ((rc = pst_shape_scores_check(scores)) != PST_OK) return rc;
    if (site < 0 || site >= PST_SHAPE_SITES || node < 0 || node >= PST_SHAPE_NODES)
        return PST_E_RANGE;
    node_at(scores, site, node, out);
    return PST_OK;
}

/* Eigenvector of the least eigenvalue of a symmetric 3x3 matrix (row-major),
 * cyclic Jacobi. Each sweep annihilates the three off-diagonal entries; the
 * convergence is quadratic, so 12 sweeps take any input to rounding level
 * (the loop stops early only when the matrix is already diagonal). */
#define SHAPE_JACOBI_SWEEPS 12
static void least_eigenvector(const pst_real c[9], pst_real out[3])
{
    pst_real a[9], v[9], eig[3];
    int i, best;
    for (i = 0; i < 9; i++) a[i] = c[i];
    pst_jacobi_eigen(a, 3, 3, SHAPE_JACOBI_SWEEPS, PST_R(0.0), eig, v);
    best = 0;
    for (i = 1; i < 3; i++)
        if (eig[i] < eig[best]) best = i;
    for (i = 0; i < 3; i++) out[i] = v[i * 3 + best];
}

/* Ellipse from centroid and covariance (sums over n nodes about the centroid). */
static int ellipse_from_moments(const pst_real centre[3], const pst_real cov[9], pst_ellipse *out)
{
    pst_real n[3], u[3], v[3], cu[3], cv[3], su, sv, trace;
    pst_ellipse e;
    int k, rc;
    trace = cov[0] + cov[4] + cov[8];
    if (!pst_is_finite(trace) || !(trace > PST_R(0.0))) return PST_E_GEOMETRY;
    least_eigenvector(cov, n);
    if (pst_dot3(n, centre) < PST_R(0.0))
        for (k = 0; k < 3; k++) n[k] = -n[k];
    if ((rc = pst_plane_frame(n, u, v)) != PST_OK) return rc; /* as pst_capsule's ellipse frame */
    pst_mat_vec(cov, u, cu);
    pst_mat_vec(cov, v, cv);
    su = pst_dot3(u, cu);
    sv = pst_dot3(v, cv);
    if (!(su > PST_R(0.0) && sv > PST_R(0.0))) return PST_E_GEOMETRY;
    for (k = 0; k < 3; k++) e.centre[k] = centre[k];
    e.inclination_deg = PST_M(atan2)(n[2], n[1]) / PST_DEG;
    /* |n_x| <= 1 up to rounding */
    e.version_deg = PST_M(asin)(n[0] > PST_R(1.0) ? PST_R(1.0) : n[0] < PST_R(-1.0) ? PST_R(-1.0) : n[0]) / PST_DEG;
    e.semi_ref = PST_M(sqrt)(PST_R(2.0) * su);
    e.semi_perp = PST_M(sqrt)(PST_R(2.0) * sv);
    if ((rc = pst_ellipse_check(&e)) != PST_OK) return rc; /* the box pst_capsule_init accepts */
    *out = e;
    return PST_OK;
}

static void add_outer(pst_real cov[9], const pst_real d[3])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) cov[3 * i + j] += d[i] * d[j];
}

int pst_ellipse_fit(const pst_real (*nodes)[3], unsigned n, pst_ellipse *out)
{
    pst_real c[3] = {0, 0, 0}, cov[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, d[3];
    unsigned i;
    int k;
    if (nodes == NULL || out == NULL) return PST_E_NULL;
    if (n < 3u || n > (unsigned)PST_SHAPE_NODES) return PST_E_ARG;
    if (pst_overlaps(out, sizeof *out, nodes, n * sizeof *nodes)) return PST_E_ARG;
    for (i = 0; i < n; i++)
        if (!pst_finite3(nodes[i])) return PST_E_NONFINITE;
    for (i = 0; i < n; i++)
        for (k = 0; k < 3; k++) c[k] += nodes[i][k];
    for (k = 0; k < 3; k++) c[k] /= (pst_real)n;
    for (i = 0; i < n; i++) {
        for (k = 0; k < 3; k++) d[k] = nodes[i][k] - c[k];
        add_outer(cov, d);
    }
    for (k = 0; k < 9; k++) cov[k] /= (pst_real)n;
    return ellipse_from_moments(c, cov, out);
}

/* The same fit over reconstructed nodes, two passes (centroid, then the
 * covariance about it) so single precision keeps its digits. */
static int fit_site(const pst_real s[PST_SHAPE_MODES], int site, pst_ellipse *out)
{
    pst_real c[3] = {0, 0, 0}, cov[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, x[3];
    int i, k;
    for (i = 0; i < PST_SHAPE_NODES; i++) {
        node_at(s, site, i, x);
        for (k = 0; k < 3; k++) c[k] += x[k];
    }
    for (k = 0; k < 3; k++) c[k] /= (pst_real)PST_SHAPE_NODES;
    for (i = 0; i < PST_SHAPE_NODES; i++) {
        node_at(s, site, i, x);
        for (k = 0; k < 3; k++) x[k] -= c[k];
        add_outer(cov, x);
    }
    for (k = 0; k < 9; k++) cov[k] /= (pst_real)PST_SHAPE_NODES;
    return ellipse_from_moments(c, cov, out);
}

int pst_shape_geometry(const pst_real scores[PST_SHAPE_MODES], pst_real wrap_diameter,
                       pst_geometry *geometry)
{
    pst_geometry g;
    int rc;
    if (scores == NULL || geometry == NULL) return PST_E_NULL;
    if (PST_OVERLAP_N(geometry, scores, PST_SHAPE_MODES)) return PST_E_ARG;
    if ((rc = pst_shape_scores_check(scores)) != PST_OK) return rc;
    if (!pst_is_finite(wrap_diameter)) return PST_E_NONFINITE;
    if (!(wrap_diameter >= PST_WRAP_DIAMETER_MIN && wrap_diameter <= PST_WRAP_DIAMETER_MAX))
        return PST_E_RANGE;
    if ((rc = fit_site(scores, 0, &g.rim)) != PST_OK) return rc;
    if ((rc = fit_site(scores, 1, &g.femoral)) != PST_OK) return rc;
    g.wrap_diameter = wrap_diameter;
    *geometry = g;
    return PST_OK;
}
