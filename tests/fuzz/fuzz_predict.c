/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_predict.c - libFuzzer harness: the regression prediction, its
 * self-check and the shape model on arbitrary numbers (fuzz_util.h).
 * Header: set (0 and 10 invalid), mode (bit 0: pst_predict_with on a patched
 * copy of the set's table; bit 1: pst_predict_check, the expensive part),
 * the patched table real (2 bytes, index into its 516 reals) and int (index,
 * value), shape site and node (3 bytes), ellipse-fit node count (2 bytes) and
 * the node moved.
 * Fields: the 40 laxity metrics (start: the nominal capsule's), the 4 PC
 * scores, the wrap diameter, the table real's value, the moved node's offset (3).
 * Calls: pst_predict_set_metrics, pst_predict, pst_predict_with,
 * pst_regression_table_set, pst_predict_check, pst_shape_node,
 * pst_ellipse_fit, pst_shape_geometry, pst_shape_table_info.
 * Seeds: tests/fuzz/corpus/predict/ (tests/fuzz/make_seeds.py). */
#include <stddef.h>

#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The table's reals (intercept .. input_max) and its leading ints (dof_mask .. metric[]). */
#define TABLE_REALS                                                                               \
    ((offsetof(pst_regression_set, input_max) - offsetof(pst_regression_set, intercept)) /         \
         sizeof(pst_real) + PST_PREDICT_MAX_TERMS)
#define TABLE_INTS (4 + PST_PREDICT_MAX_METRICS)
#define NF (PST_METRIC_COUNT + PST_SHAPE_MODES + 1 + 1 + 3)

typedef struct fz_case {
    pst_real laxity[PST_METRIC_COUNT], scores[PST_SHAPE_MODES], wrap, table_value, offset[3];
    int set;
    unsigned mode, table_real, table_int, site, node, n_fit, moved;
    int table_int_value;
} fz_case;

/* The nominal capsule's 40 metrics and the mean shape's nodes (once). */
static pst_laxity_metrics nominal_m;
static pst_real mean_nodes[PST_SHAPE_SITES][PST_SHAPE_NODES][3];
static void init_once(void)
{
    static int done;
    pst_real zero[PST_SHAPE_MODES] = {0, 0, 0, 0};
    int s, i;
    if (done) return;
    done = 1;
    fz_nominal_metrics(&nominal_m);
    for (s = 0; s < PST_SHAPE_SITES; s++)
        for (i = 0; i < PST_SHAPE_NODES; i++)
            if (pst_shape_node(zero, s, i, mean_nodes[s][i]) != PST_OK) abort();
}

static void read_case(fz_in *in, fz_case *c)
{
    pst_real *f[NF];
    unsigned i, nf = 0;
    c->set = (int)(fz_byte(in) % 11);
    c->mode = fz_byte(in);
    c->table_real = fz_byte(in);
    c->table_real = (c->table_real | fz_byte(in) << 8) % (unsigned)TABLE_REALS;
    c->table_int = fz_byte(in) % (TABLE_INTS + 1); /* TABLE_INTS: none */
    c->table_int_value = (int)(signed char)fz_byte(in);
    c->site = fz_byte(in) % 3;
    c->node = fz_byte(in);
    c->node |= fz_byte(in) << 8;
    c->node %= PST_SHAPE_NODES + 2;
    c->n_fit = fz_byte(in);
    c->n_fit = (c->n_fit | fz_byte(in) << 8) % (PST_SHAPE_NODES + 2);
    c->moved = fz_byte(in);
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        c->laxity[i] = nominal_m.angle_deg[i];
        f[nf++] = &c->laxity[i];
    }
    for (i = 0; i < PST_SHAPE_MODES; i++) {
        c->scores[i] = 0;
        f[nf++] = &c->scores[i];
    }
    c->wrap = 44;
    f[nf++] = &c->wrap;
    c->table_value = 0;
    f[nf++] = &c->table_value;
    for (i = 0; i < 3; i++) {
        c->offset[i] = 0;
        f[nf++] = &c->offset[i];
    }
    fz_patch(in, f, nf);
}

/* A successful prediction: finite parameters, flags and their counts agree,
 * out_of_bounds[] is exactly the parameters outside pst_capsule_init's ranges. */
static void check_prediction(const pst_prediction *pr, int n_terms)
{
    int o, ne = 0, nb = 0;
    REQUIRE(fz_finite(pr->params.stiffness, PST_SECTORS) && fz_finite(pr->params.prestrain, PST_SECTORS));
    REQUIRE(pr->params.twist_deg == PST_NOMINAL_TWIST_DEG && pr->params.convention == PST_PRESTRAIN_OFFSET);
    for (o = 0; o < PST_PREDICT_MAX_TERMS; o++) {
        int x = pr->extrapolated[o];
        REQUIRE(fz_is_flag(x) && (o < n_terms || x == 0));
        ne += x;
    }
    for (o = 0; o < PST_SECTORS; o++) {
        pst_real k = pr->params.stiffness[o], p = pr->params.prestrain[o];
        REQUIRE(pr->out_of_bounds[o] == !(k > 0 && k <= PST_STIFFNESS_MAX));
        REQUIRE(pr->out_of_bounds[PST_SECTORS + o] == !(p >= PST_PRESTRAIN_MIN && p <= PST_PRESTRAIN_MAX));
    }
    for (o = 0; o < PST_PREDICT_OUTPUTS; o++) nb += pr->out_of_bounds[o];
    REQUIRE(ne == pr->n_extrapolated && nb == pr->n_out_of_bounds);
}

static void check_self_check(const pst_prediction_check *k)
{
    int i, n = 0, nu = 0;
    REQUIRE(fz_finite(k->resid_deg, PST_METRIC_COUNT) && isfinite(k->rms_deg) && k->rms_deg >= 0);
    REQUIRE(isfinite(k->max_abs_deg) && k->max_abs_deg >= 0 && k->max_abs_deg >= k->rms_deg * (pst_real)0.999);
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        REQUIRE(fz_is_flag(k->compared[i]) && (k->compared[i] || k->resid_deg[i] == 0));
        n += k->compared[i];
    }
    REQUIRE(n == k->n_compared && k->worst_metric >= -1 && k->worst_metric < PST_METRIC_COUNT);
    REQUIRE((n == 0) == (k->worst_metric == -1));
    REQUIRE(fz_is_flag(k->buildable) && fz_is_flag(k->unreliable) && k->n_unreached >= 0);
    REQUIRE(k->buildable || (k->unreliable && k->rms_deg == 0));
    for (i = 0; i < PST_PREDICT_OUTPUTS; i++) {
        REQUIRE(fz_is_flag(k->uninformed[i]));
        nu += k->uninformed[i];
    }
    REQUIRE(nu == k->n_uninformed);
}

static void predict_calls(const fz_case *c)
{
    static pst_regression_set model;
    static pst_capsule scratch;
    const pst_regression_set *table = pst_regression_table_set(c->set);
    pst_prediction pr;
    int metric[PST_PREDICT_MAX_METRICS], ok;
    unsigned n;
    REQUIRE((table != NULL) == (c->set >= 1 && c->set <= PST_TRAINING_SETS));
    fz_fill(metric, sizeof metric);
    fz_fill(&n, sizeof n);
    if (FZ_CALL(pst_predict_set_metrics(c->set, metric, &n), metric, sizeof metric))
        REQUIRE(n >= 1 && n <= PST_PREDICT_MAX_METRICS && (int)n + PST_SHAPE_MODES == table->n_terms);
    fz_fill(&pr, sizeof pr);
    ok = FZ_CALL(pst_predict(c->set, c->laxity, c->scores, &pr), &pr, sizeof pr);
    if (ok) check_prediction(&pr, table->n_terms);
    if (ok && (c->mode & 2u)) {
        pst_prediction_check k;
        fz_fill(&k, sizeof k);
        if (FZ_CALL(pst_predict_check(c->set, c->laxity, c->scores, &pr, &scratch, &k), &k, sizeof k))
            check_self_check(&k);
    }
    if (table != NULL && (c->mode & 1u)) {
        model = *table;
        memcpy((unsigned char *)&model + offsetof(pst_regression_set, intercept) +
                   c->table_real * sizeof(pst_real), &c->table_value, sizeof c->table_value);
        if (c->table_int < TABLE_INTS)
            memcpy((unsigned char *)&model + c->table_int * sizeof(int), &c->table_int_value,
                   sizeof(int));
        fz_fill(&pr, sizeof pr);
        if (FZ_CALL(pst_predict_with(&model, c->laxity, c->scores, &pr), &pr, sizeof pr))
            check_prediction(&pr, model.n_terms);
    }
}

static void check_ellipse(const pst_ellipse *e)
{
    REQUIRE(fz_finite(e->centre, 3));
    REQUIRE(e->inclination_deg > 0 && e->inclination_deg < 180);
    REQUIRE(e->version_deg >= -60 && e->version_deg <= 60);
    REQUIRE(e->semi_ref > 0 && e->semi_ref <= 80 && e->semi_perp > 0 && e->semi_perp <= 80);
}

static void shape_calls(const fz_case *c)
{
    static pst_real nodes[PST_SHAPE_NODES][3];
    pst_real xyz[3];
    pst_ellipse e;
    pst_geometry g;
    unsigned i, site = c->site < PST_SHAPE_SITES ? c->site : 0;
    REQUIRE(pst_shape_table_info() != NULL);
    fz_fill(xyz, sizeof xyz);
    if (FZ_CALL(pst_shape_node(c->scores, (int)c->site, (int)c->node, xyz), xyz, sizeof xyz))
        REQUIRE(fz_finite(xyz, 3));
    memcpy(nodes, mean_nodes[site], sizeof nodes);
    for (i = 0; i < 3; i++) nodes[c->moved % PST_SHAPE_NODES][i] += c->offset[i];
    fz_fill(&e, sizeof e);
    if (FZ_CALL(pst_ellipse_fit((const pst_real(*)[3])nodes, c->n_fit, &e), &e, sizeof e))
        check_ellipse(&e);
    fz_fill(&g, sizeof g);
    if (FZ_CALL(pst_shape_geometry(c->scores, c->wrap, &g), &g, sizeof g)) {
        check_ellipse(&g.rim);
        check_ellipse(&g.femoral);
        REQUIRE(g.wrap_diameter == c->wrap);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_case c;
    fz_in in;
    init_once();
    in.p = data;
    in.n = size;
    read_case(&in, &c);
    predict_calls(&c);
    shape_calls(&c);
    return 0;
}
