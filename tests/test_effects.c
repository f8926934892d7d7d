/* SPDX-License-Identifier: BSD-3-Clause */
/* test_effects.c - the effect extensions as forward-model features
 * (pst_effects.h): what each effect does to the 40 metrics, the torque
 * balance behind the matrix stiffness, the name/unit/get/set tables, and
 * rejected inputs leaving the outputs untouched. */
#include <string.h>

#include "check.h"
#include "pst.h"

#define IDX(d, f, t) (((d) * PST_METRIC_FLEXIONS + (f)) * PST_METRIC_TORQUES + (t))

static void nominal_capsule(pst_capsule *cap)
{
    pst_capsule_params p;
    pst_geometry g;
    pst_capsule_params_nominal(&p);
    pst_geometry_nominal(&g);
    CHECK_RC(pst_capsule_init(cap, &p, &g, PST_SIDE_RIGHT), PST_OK);
}

/* no effects (NULL or all zero) is the base model: bit for bit on the curve
 * entry points, to rounding (KERNEL_TOL_DEG) on pst_laxity_metrics_eval's kernel */
static void test_base_model(const pst_capsule *cap, const pst_laxity_metrics *base)
{
    pst_laxity_metrics m, m0;
    pst_effects fx;
    int i;
    CHECK_RC(pst_effects_metrics_eval(cap, NULL, &m0), PST_OK);
    CHECK(memcmp(m0.status, base->status, sizeof m0.status) == 0);
    for (i = 0; i < PST_METRIC_COUNT; i++) CHECK_NEAR(m0.angle_deg[i], base->angle_deg[i], KERNEL_TOL_DEG);
    pst_effects_zero(&fx);
    CHECK_RC(pst_effects_metrics_eval(cap, &fx, &m), PST_OK);
    CHECK(memcmp(&m, &m0, sizeof m) == 0);
}

/* the offset moves IR up and ER down by exactly its value; Ad/Ab untouched */
static void test_neutral_offset(const pst_capsule *cap, const pst_laxity_metrics *base)
{
    pst_laxity_metrics m;
    pst_effects fx;
    int d, f, t, n = 0;
    pst_effects_zero(&fx);
    CHECK_RC(pst_effects_set(&fx, PST_EFFECT_NEUTRAL_OFFSET, PST_R(12.5)), PST_OK);
    CHECK_RC(pst_effects_metrics_eval(cap, &fx, &m), PST_OK);
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < PST_METRIC_FLEXIONS; f++)
            for (t = 0; t < PST_METRIC_TORQUES; t++) {
                int i = IDX(d, f, t);
                double want = (double)base->angle_deg[i] +
                              12.5 * (double)pst_effects_offset_sign(d);
                CHECK(m.status[i] == base->status[i]);
                if (m.status[i] != PST_OK) continue;
                /* the curve entry points' kernel against the metrics': KERNEL_TOL_DEG
                 * (in float the torque's rounding over the slope reaches 4e-5 deg) */
                CHECK_NEAR(m.angle_deg[i], want, 1e-9 * (1.0 + fabs(want)) + KERNEL_TOL_DEG);
                n++;
            }
    CHECK(n == PST_METRIC_COUNT);
    CHECK(pst_effects_offset_sign(PST_DOF_IR) == PST_R(1.0));
    CHECK(pst_effects_offset_sign(PST_DOF_ER) == PST_R(-1.0));
    CHECK(pst_effects_offset_sign(PST_DOF_AD) == PST_R(0.0));
    CHECK(pst_effects_offset_sign(PST_DOF_AB) == PST_R(0.0));
}

/* the matrix stiffness pulls every metric towards neutral (the nominal holds
 * IR at 90 deg, 1 N*m, on the external side of neutral: that one moves up),
 * and the reported angle balances capsule + k * angle against the torque */
static void test_matrix_stiffness(const pst_capsule *cap, const pst_laxity_metrics *base)
{
    pst_laxity_metrics m;
    pst_effects fx;
    const pst_real k = PST_R(0.05);
    int d, f, t, smaller = 0;
    pst_effects_zero(&fx);
    CHECK_RC(pst_effects_set(&fx, PST_EFFECT_MATRIX_STIFFNESS, k), PST_OK);
    {
        pst_real v = PST_R(0.0);
        CHECK_RC(pst_effects_get(&fx, PST_EFFECT_MATRIX_STIFFNESS, &v), PST_OK);
        CHECK(v == k);
    }
    CHECK_RC(pst_effects_metrics_eval(cap, &fx, &m), PST_OK);
    for (d = 0; d < PST_DOF_COUNT; d++)
        for (f = 0; f < PST_METRIC_FLEXIONS; f++)
            for (t = 0; t < PST_METRIC_TORQUES; t++) {
                int i = IDX(d, f, t);
                pst_real capsule_torque;
                double applied = (double)pst_metric_torque_Nm[t], total;
                if (m.status[i] != PST_OK || base->status[i] != PST_OK) {
                    CHECK(0); /* every nominal metric is reached, with or without the matrix */
                    continue;
                }
                CHECK((m.angle_deg[i] >= PST_R(0.0)) == (base->angle_deg[i] >= PST_R(0.0)));
                CHECK(PST_M(fabs)(m.angle_deg[i]) <= PST_M(fabs)(base->angle_deg[i]));
                if (PST_M(fabs)(m.angle_deg[i]) < PST_M(fabs)(base->angle_deg[i]) - PST_R(0.01))
                    smaller++;
                CHECK_RC(pst_dof_restoring_torque(cap, (pst_dof)d, pst_metric_flexion_deg[f],
                                                  m.angle_deg[i], &capsule_torque),
                         PST_OK);
                total = (double)capsule_torque + (double)k * (double)m.angle_deg[i];
                CHECK_NEAR(total, applied, sizeof(pst_real) == 8 ? 1e-5 : 2e-3);
            }
    CHECK(smaller == PST_METRIC_COUNT);
}

/* rejected calls: status, and the metrics left as they were */
static void test_errors(const pst_capsule *cap)
{
    pst_laxity_metrics m, before;
    pst_effects fx;
    pst_capsule_params p, po;
    pst_geometry g, go;
    memset(&m, 0x5a, sizeof m);
    before = m;
    pst_effects_zero(&fx);
    CHECK_RC(pst_effects_metrics_eval(NULL, &fx, &m), PST_E_NULL);
    CHECK_RC(pst_effects_metrics_eval(cap, &fx, NULL), PST_E_NULL);
    fx.matrix_stiffness_Nm_deg = (pst_real)NAN;
    CHECK_RC(pst_effects_metrics_eval(cap, &fx, &m), PST_E_NONFINITE);
    pst_effects_zero(&fx);
    fx.neutral_offset_deg = PST_EFFECT_OFFSET_MAX + PST_R(1.0);
    CHECK_RC(pst_effects_metrics_eval(cap, &fx, &m), PST_E_RANGE);
    pst_effects_zero(&fx);
    fx.matrix_stiffness_Nm_deg = PST_R(-0.01); /* a softening matrix is out of range, not clamped */
    CHECK_RC(pst_effects_metrics_eval(cap, &fx, &m), PST_E_RANGE);
    CHECK(memcmp(&m, &before, sizeof m) == 0);

    /* pst_effects_apply: twist added, wrap diameter grows by twice the radius */
    pst_capsule_params_nominal(&p);
    pst_geometry_nominal(&g);
    pst_effects_zero(&fx);
    fx.twist_deg = PST_R(-10.0);
    fx.wrap_radius_mm = PST_R(2.5);
    CHECK_RC(pst_effects_apply(&p, &g, &fx, &po, &go), PST_OK);
    CHECK_NEAR(po.twist_deg, p.twist_deg - PST_R(10.0), 1e-5);
    CHECK_NEAR(go.wrap_diameter, g.wrap_diameter + PST_R(5.0), 1e-5);
    CHECK(memcmp(po.stiffness, p.stiffness, sizeof p.stiffness) == 0);
    CHECK(memcmp(&go.rim, &g.rim, sizeof g.rim) == 0);
    /* in place */
    po = p;
    go = g;
    CHECK_RC(pst_effects_apply(&po, &go, &fx, &po, &go), PST_OK);
    CHECK_NEAR(po.twist_deg, p.twist_deg - PST_R(10.0), 1e-5);
    CHECK_NEAR(go.wrap_diameter, g.wrap_diameter + PST_R(5.0), 1e-5);
    /* a total twist or sphere outside the model's ranges is refused, outputs untouched */
    po = p;
    go = g;
    fx.twist_deg = PST_TWIST_MAX_DEG; /* nominal 33.5 + 90 > 90 */
    CHECK_RC(pst_effects_apply(&p, &g, &fx, &po, &go), PST_E_RANGE);
    CHECK(po.twist_deg == p.twist_deg && go.wrap_diameter == g.wrap_diameter);
    pst_effects_zero(&fx);
    fx.wrap_radius_mm = PST_EFFECT_WRAP_MIN;
    g.wrap_diameter = PST_WRAP_DIAMETER_MIN; /* 20 mm - 16 mm: below the smallest sphere */
    CHECK_RC(pst_effects_apply(&p, &g, &fx, &po, &go), PST_E_RANGE);
    CHECK_RC(pst_effects_apply(NULL, &g, &fx, &po, &go), PST_E_NULL);
    CHECK_RC(pst_effects_apply(&p, &g, NULL, &po, &go), PST_E_NULL);
    g.wrap_diameter = (pst_real)INFINITY;
    pst_effects_zero(&fx);
    CHECK_RC(pst_effects_apply(&p, &g, &fx, &po, &go), PST_E_NONFINITE);
}

/* pst_effects_predict: arbitrary points, in any order, get the angles of the
 * matching metrics (same curves, same solver); the offset shows on IR/ER */
static void test_predict(const pst_laxity_metrics *base)
{
    pst_capsule_params p;
    pst_geometry g;
    pst_capsule scratch;
    pst_observation pts[PST_METRIC_COUNT];
    pst_real angles[PST_METRIC_COUNT];
    int status[PST_METRIC_COUNT], which[PST_METRIC_COUNT];
    pst_effects fx;
    int i, k;
    pst_capsule_params_nominal(&p);
    pst_geometry_nominal(&g);
    /* metric i goes to slot (7 i) mod 40: a shuffled order */
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        int d = i / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES);
        int f = (i / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS, t = i % PST_METRIC_TORQUES;
        k = (7 * i) % PST_METRIC_COUNT;
        which[k] = i;
        pts[k].dof = d;
        pts[k].flexion_deg = pst_metric_flexion_deg[f];
        pts[k].torque_Nm = pst_metric_torque_Nm[t];
        pts[k].angle_deg = PST_R(0.0);
    }
    CHECK_RC(pst_effects_predict(&p, &g, NULL, PST_SIDE_RIGHT, pts, PST_METRIC_COUNT, &scratch,
                                 angles, status), PST_OK);
    for (k = 0; k < PST_METRIC_COUNT; k++) {
        CHECK(status[k] == base->status[which[k]]);
        CHECK_NEAR(angles[k], base->angle_deg[which[k]], KERNEL_TOL_DEG);
    }
    pst_effects_zero(&fx);
    fx.neutral_offset_deg = PST_R(-4.0);
    CHECK_RC(pst_effects_predict(&p, &g, &fx, PST_SIDE_RIGHT, pts, PST_METRIC_COUNT, &scratch,
                                 angles, status), PST_OK);
    for (k = 0; k < PST_METRIC_COUNT; k++)
        CHECK_NEAR(angles[k], (double)base->angle_deg[which[k]] -
                                  4.0 * (double)pst_effects_offset_sign(pts[k].dof),
                   1e-9 * (1.0 + fabs((double)angles[k])) + KERNEL_TOL_DEG);
    CHECK_RC(pst_effects_predict(NULL, &g, NULL, 0, pts, 1, &scratch, angles, status), PST_E_NULL);
    CHECK_RC(pst_effects_predict(&p, NULL, NULL, 0, pts, 1, &scratch, angles, status), PST_E_NULL);
    CHECK_RC(pst_effects_predict(&p, &g, NULL, 0, NULL, 1, &scratch, angles, status), PST_E_NULL);
    CHECK_RC(pst_effects_predict(&p, &g, NULL, 0, pts, 1, NULL, angles, status), PST_E_NULL);
    CHECK_RC(pst_effects_predict(&p, &g, NULL, 0, pts, 1, &scratch, NULL, status), PST_E_NULL);
    CHECK_RC(pst_effects_predict(&p, &g, NULL, 0, pts, 1, &scratch, angles, NULL), PST_E_NULL);
    fx.neutral_offset_deg = (pst_real)NAN;
    CHECK_RC(pst_effects_predict(&p, &g, &fx, 0, pts, 1, &scratch, angles, status), PST_E_NONFINITE);
    CHECK(pst_effects_predict(&p, &g, NULL, 5, pts, 1, &scratch, angles, status) != PST_OK);
}

/* names, units, ids */
static void test_tables(void)
{
    pst_effects fx;
    pst_real v;
    int e;
    for (e = 0; e < PST_EFFECT_COUNT; e++) {
        CHECK(pst_effect_name(e) != NULL);
        CHECK(pst_effect_unit(e) != NULL);
        CHECK(pst_effect_from_name(pst_effect_name(e)) == e);
    }
    CHECK(strcmp(pst_effect_name(PST_EFFECT_WRAP_RADIUS), "wrap_radius") == 0);
    CHECK(strcmp(pst_effect_unit(PST_EFFECT_MATRIX_STIFFNESS), "N*m/deg") == 0);
    CHECK(pst_effect_name(-1) == NULL && pst_effect_name(PST_EFFECT_COUNT) == NULL);
    CHECK(pst_effect_unit(PST_EFFECT_COUNT) == NULL);
    CHECK(pst_effect_from_name("membrane") == -1 && pst_effect_from_name(NULL) == -1);
    pst_effects_zero(&fx);
    for (e = PST_EFFECT_TWIST; e < PST_EFFECT_COUNT; e++) {
        CHECK_RC(pst_effects_set(&fx, e, PST_R(0.25) * (pst_real)e), PST_OK);
        v = PST_R(-1.0);
        CHECK_RC(pst_effects_get(&fx, e, &v), PST_OK);
        CHECK(v == PST_R(0.25) * (pst_real)e);
    }
    CHECK_RC(pst_effects_set(&fx, PST_EFFECT_NONE, PST_R(1.0)), PST_E_ARG);
    CHECK_RC(pst_effects_set(&fx, PST_EFFECT_COUNT, PST_R(1.0)), PST_E_ARG);
    CHECK_RC(pst_effects_set(NULL, PST_EFFECT_TWIST, PST_R(1.0)), PST_E_NULL);
    v = PST_R(-1.0);
    CHECK_RC(pst_effects_get(&fx, PST_EFFECT_NONE, &v), PST_E_ARG);
    CHECK_RC(pst_effects_get(&fx, PST_EFFECT_COUNT, &v), PST_E_ARG);
    CHECK_RC(pst_effects_get(&fx, -1, &v), PST_E_ARG);
    CHECK(v == PST_R(-1.0));
    CHECK_RC(pst_effects_get(NULL, PST_EFFECT_TWIST, &v), PST_E_NULL);
    CHECK_RC(pst_effects_get(&fx, PST_EFFECT_TWIST, NULL), PST_E_NULL);
    CHECK_RC(pst_effects_check(NULL), PST_E_NULL);
}

int main(void)
{
    pst_capsule cap;
    pst_laxity_metrics base;
    nominal_capsule(&cap);
    CHECK_RC(pst_laxity_metrics_eval(&cap, &base), PST_OK);
    test_base_model(&cap, &base);
    test_neutral_offset(&cap, &base);
    test_matrix_stiffness(&cap, &base);
    test_errors(&cap);
    test_predict(&base);
    test_tables();
    return check_report("test_effects");
}
