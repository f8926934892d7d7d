/* SPDX-License-Identifier: BSD-3-Clause */
/* test_shape.c - the shape model: ellipse fit, node reconstruction, the
 * shipped (synthetic) table against Table 4.1 and the PC meanings. */
#include <string.h>

#include "check.h"
#include "pst.h"

#define PI 3.14159265358979323846
#ifdef PST_REAL_FLOAT
#define ANG_TOL 2e-3
#define MM_TOL 2e-3
#else
#define ANG_TOL 1e-9
#define MM_TOL 1e-9
#endif

static unsigned rng_state = 88172645u;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return (rng_state >> 8) / 16777216.0;
}

/* n nodes of an ellipse, equally spaced in its parameter from t0 */
static void sample(const pst_ellipse *e, unsigned n, double t0, pst_real (*out)[3])
{
    pst_real nrm[3], u[3], v[3];
    unsigned i;
    int k;
    CHECK_RC(pst_ellipse_frame(e, nrm, u, v), PST_OK);
    for (i = 0; i < n; i++) {
        double t = t0 + 2 * PI * i / n;
        for (k = 0; k < 3; k++)
            out[i][k] = (pst_real)((double)e->centre[k] + (double)e->semi_ref * cos(t) * (double)u[k] +
                                   (double)e->semi_perp * sin(t) * (double)v[k]);
    }
}

static void test_fit_recovers_ellipses(void)
{
    static pst_real nodes[PST_SHAPE_NODES][3];
    int trial;
    for (trial = 0; trial < 300; trial++) {
        pst_ellipse e, f;
        pst_real nrm[3], u[3], v[3];
        unsigned n = 3u + (unsigned)(urand() * (PST_SHAPE_NODES - 3));
        double off = 5 + 40 * urand();
        int k;
        if (n < 5) n = 5; /* 3 or 4 equally spaced points do not fix an ellipse's axes */
        do { /* planes facing (nearly) straight lateral have no lateral-most point */
            e.inclination_deg = (pst_real)(20 + 140 * urand());
            e.version_deg = (pst_real)(-50 + 100 * urand());
        } while (pst_ellipse_frame(&e, nrm, u, v) != PST_OK || fabs((double)nrm[2]) > 0.95);
        e.semi_ref = (pst_real)(5 + 40 * urand());
        e.semi_perp = (pst_real)(5 + 40 * urand());
        for (k = 0; k < 3; k++) e.centre[k] = (pst_real)(off * nrm[k] + 10 * (urand() - 0.5));
        sample(&e, n, 2 * PI * urand(), nodes);
        CHECK_RC(pst_ellipse_fit((const pst_real(*)[3])nodes, n, &f), PST_OK);
        CHECK_NEAR(f.inclination_deg, e.inclination_deg, 50 * ANG_TOL);
        CHECK_NEAR(f.version_deg, e.version_deg, 50 * ANG_TOL);
        CHECK_NEAR(f.semi_ref, e.semi_ref, 50 * MM_TOL);
        CHECK_NEAR(f.semi_perp, e.semi_perp, 50 * MM_TOL);
        for (k = 0; k < 3; k++) CHECK_NEAR(f.centre[k], e.centre[k], 50 * MM_TOL);
    }
}

static void test_fit_errors(void)
{
    static pst_real nodes[PST_SHAPE_NODES][3];
    pst_ellipse e, keep;
    pst_geometry g;
    int i;
    pst_geometry_nominal(&g);
    sample(&g.rim, PST_SHAPE_NODES, 0.3, nodes);
    memset(&keep, 0x5a, sizeof keep);
    e = keep;
    CHECK_RC(pst_ellipse_fit(NULL, PST_SHAPE_NODES, &e), PST_E_NULL);
    CHECK_RC(pst_ellipse_fit((const pst_real(*)[3])nodes, PST_SHAPE_NODES, NULL), PST_E_NULL);
    CHECK_RC(pst_ellipse_fit((const pst_real(*)[3])nodes, 2, &e), PST_E_ARG);
    CHECK_RC(pst_ellipse_fit((const pst_real(*)[3])nodes, PST_SHAPE_NODES + 1, &e), PST_E_ARG);
    nodes[17][1] = (pst_real)NAN;
    CHECK_RC(pst_ellipse_fit((const pst_real(*)[3])nodes, PST_SHAPE_NODES, &e), PST_E_NONFINITE);
    nodes[17][1] = (pst_real)INFINITY;
    CHECK_RC(pst_ellipse_fit((const pst_real(*)[3])nodes, PST_SHAPE_NODES, &e), PST_E_NONFINITE);
    for (i = 0; i < PST_SHAPE_NODES; i++) nodes[i][0] = nodes[i][1] = nodes[i][2] = PST_R(7.0);
    CHECK_RC(pst_ellipse_fit((const pst_real(*)[3])nodes, PST_SHAPE_NODES, &e), PST_E_GEOMETRY);
    /* a plane facing straight lateral (+z) has no lateral-most point */
    for (i = 0; i < PST_SHAPE_NODES; i++) {
        nodes[i][0] = (pst_real)(20 * cos(2 * PI * i / PST_SHAPE_NODES));
        nodes[i][1] = (pst_real)(20 * sin(2 * PI * i / PST_SHAPE_NODES));
        nodes[i][2] = PST_R(30.0);
    }
    CHECK_RC(pst_ellipse_fit((const pst_real(*)[3])nodes, PST_SHAPE_NODES, &e), PST_E_GEOMETRY);
    /* too large for pst_ellipse */
    for (i = 0; i < PST_SHAPE_NODES; i++) {
        nodes[i][0] = (pst_real)(100 * cos(2 * PI * i / PST_SHAPE_NODES));
        nodes[i][1] = (pst_real)(100 * sin(2 * PI * i / PST_SHAPE_NODES));
        nodes[i][2] = (pst_real)(10 + 0.5 * nodes[i][1]);
    }
    CHECK_RC(pst_ellipse_fit((const pst_real(*)[3])nodes, PST_SHAPE_NODES, &e), PST_E_RANGE);
    CHECK(memcmp(&e, &keep, sizeof e) == 0);
}

/* Table 4.1 of the dissertation */
static const double table41[9][4] = {
    {137.9, 18.5, 124.1, 0.0}, {138.5, 20.7, 127.2, 0.0}, {137.5, 16.6, 122.5, 0.0},
    {138.0, 17.7, 123.3, 0.0}, {137.8, 19.4, 125.0, 0.0}, {136.6, 14.4, 124.4, 0.0},
    {138.9, 22.7, 123.9, 0.0}, {137.5, 21.7, 124.4, 0.0}, {137.4, 15.6, 124.0, 0.0},
};

static void geometry_at(int pc, double score, pst_geometry *g)
{
    pst_real s[PST_SHAPE_MODES] = {0, 0, 0, 0};
    if (pc >= 0) s[pc] = (pst_real)score;
    CHECK_RC(pst_shape_geometry(s, PST_R(38.0), g), PST_OK);
}

static void test_table(void)
{
    const pst_shape_info *info = pst_shape_table_info();
    static const double frac[4] = {0.368, 0.180, 0.130, 0.091};
    pst_geometry g, n, hi, lo;
    int r, j, k;
    CHECK(info != NULL && info->synthetic == 1 && info->cohort_size == 156);
    CHECK(info->source != NULL && strstr(info->source, "SYNTHETIC") != NULL);
    for (j = 0; j < PST_SHAPE_MODES; j++) CHECK_NEAR(info->variance_fraction[j], frac[j], 0.01);
    /* the mean shape is the nominal specimen */
    geometry_at(-1, 0, &g);
    pst_geometry_nominal(&n);
    CHECK_NEAR(g.rim.inclination_deg, n.rim.inclination_deg, 1e-4);
    CHECK_NEAR(g.rim.version_deg, n.rim.version_deg, 1e-4);
    CHECK_NEAR(g.femoral.inclination_deg, n.femoral.inclination_deg, 1e-4);
    CHECK_NEAR(g.femoral.version_deg, n.femoral.version_deg, 1e-4);
    CHECK_NEAR(g.rim.semi_ref, n.rim.semi_ref, 1e-4);
    CHECK_NEAR(g.femoral.semi_perp, n.femoral.semi_perp, 1e-4);
    for (k = 0; k < 3; k++) {
        CHECK_NEAR(g.rim.centre[k], n.rim.centre[k], 1e-4);
        CHECK_NEAR(g.femoral.centre[k], n.femoral.centre[k], 1e-4);
    }
    /* Table 4.1 within 0.3 degrees */
    for (r = 0; r < 9; r++) {
        geometry_at(r == 0 ? -1 : (r - 1) / 2, (r % 2) ? 2.0 : -2.0, &g);
        CHECK_NEAR(g.rim.inclination_deg, table41[r][0], 0.3);
        CHECK_NEAR(g.rim.version_deg, table41[r][1], 0.3);
        CHECK_NEAR(g.femoral.inclination_deg, table41[r][2], 0.3);
        CHECK_NEAR(g.femoral.version_deg, table41[r][3], 0.3);
    }
    /* the meanings Chapter 4 gives the PCs */
    geometry_at(0, 2, &hi);
    geometry_at(0, -2, &lo);
    CHECK(hi.rim.semi_ref > lo.rim.semi_ref + 5 && hi.femoral.semi_ref > lo.femoral.semi_ref + 5); /* size */
    CHECK(hi.rim.version_deg > lo.rim.version_deg + 2);                                           /* + version */
    geometry_at(1, 2, &hi);
    geometry_at(1, -2, &lo);
    CHECK(fabs((double)(hi.femoral.centre[0] - lo.femoral.centre[0])) > 8);   /* crest A-P */
    CHECK(fabs((double)(hi.femoral.centre[1] - lo.femoral.centre[1])) < 1.5);
    CHECK(fabs((double)(hi.rim.semi_ref - lo.rim.semi_ref)) < 0.5);
    geometry_at(2, 2, &hi);
    geometry_at(2, -2, &lo);
    CHECK(fabs((double)(hi.femoral.centre[1] - lo.femoral.centre[1])) > 6);   /* crest S-I */
    CHECK(fabs((double)(hi.femoral.centre[0] - lo.femoral.centre[0])) < 1.5);
    geometry_at(3, 2, &hi);
    geometry_at(3, -2, &lo);
    CHECK((hi.rim.semi_ref - lo.rim.semi_ref) * (hi.femoral.semi_ref - lo.femoral.semi_ref) < 0); /* rim vs crest scale */
    CHECK(fabs((double)(hi.rim.semi_ref - lo.rim.semi_ref)) > 2);
}

static void test_node_and_errors(void)
{
    pst_real s[PST_SHAPE_MODES] = {1, -1, 0.5, 0}, x[3], keep[3] = {9, 9, 9};
    pst_geometry g, gk;
    int j;
    CHECK_RC(pst_shape_node(s, 0, 0, x), PST_OK);
    /* node 0 is the most superior node of the mean rim */
    {
        pst_real zero[PST_SHAPE_MODES] = {0, 0, 0, 0}, y0[3], y[3];
        int i, best = 1;
        CHECK_RC(pst_shape_node(zero, 0, 0, y0), PST_OK);
        for (i = 1; i < PST_SHAPE_NODES; i++) {
            CHECK_RC(pst_shape_node(zero, 0, i, y), PST_OK);
            if (y[1] > y0[1] + 1e-9) best = 0;
        }
        CHECK(best);
    }
    for (j = 0; j < 3; j++) x[j] = keep[j];
    CHECK_RC(pst_shape_node(NULL, 0, 0, x), PST_E_NULL);
    CHECK_RC(pst_shape_node(s, 0, 0, NULL), PST_E_NULL);
    CHECK_RC(pst_shape_node(s, 2, 0, x), PST_E_RANGE);
    CHECK_RC(pst_shape_node(s, -1, 0, x), PST_E_RANGE);
    CHECK_RC(pst_shape_node(s, 0, PST_SHAPE_NODES, x), PST_E_RANGE);
    CHECK_RC(pst_shape_node(s, 1, -1, x), PST_E_RANGE);
    s[2] = (pst_real)3.01;
    CHECK_RC(pst_shape_node(s, 0, 0, x), PST_E_RANGE);
    s[2] = (pst_real)NAN;
    CHECK_RC(pst_shape_node(s, 0, 0, x), PST_E_NONFINITE);
    s[2] = (pst_real)-INFINITY;
    CHECK_RC(pst_shape_node(s, 0, 0, x), PST_E_NONFINITE);
    CHECK(x[0] == keep[0] && x[1] == keep[1] && x[2] == keep[2]);
    s[2] = PST_R(0.0);
    memset(&gk, 0x33, sizeof gk);
    g = gk;
    CHECK_RC(pst_shape_geometry(s, PST_R(19.9), &g), PST_E_RANGE);
    CHECK_RC(pst_shape_geometry(s, PST_R(70.1), &g), PST_E_RANGE);
    CHECK_RC(pst_shape_geometry(s, (pst_real)NAN, &g), PST_E_NONFINITE);
    CHECK_RC(pst_shape_geometry(NULL, PST_R(38.0), &g), PST_E_NULL);
    CHECK_RC(pst_shape_geometry(s, PST_R(38.0), NULL), PST_E_NULL);
    s[0] = PST_R(-3.5);
    CHECK_RC(pst_shape_geometry(s, PST_R(38.0), &g), PST_E_RANGE);
    CHECK(memcmp(&g, &gk, sizeof g) == 0);
    /* the whole +-3 SD box gives valid ellipses (corners) */
    {
        int c, ok = 1;
        for (c = 0; c < 16; c++) {
            for (j = 0; j < PST_SHAPE_MODES; j++) s[j] = (c >> j & 1) ? PST_R(3.0) : PST_R(-3.0);
            if (pst_shape_geometry(s, PST_R(38.0), &g) != PST_OK) {
                int rc = pst_shape_geometry(s, PST_R(38.0), &g);
                fprintf(stderr, "corner %d: %s\n", c, pst_strerror(rc));
                ok = 0;
            }
        }
        CHECK(ok);
    }
}

int main(void)
{
    test_fit_recovers_ellipses();
    test_fit_errors();
    test_table();
    test_node_and_errors();
    return check_report("test_shape");
}
