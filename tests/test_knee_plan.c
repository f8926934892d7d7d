/* SPDX-License-Identifier: BSD-3-Clause */
/* test_knee_plan.c - the balancing plan: the grid's order and decoding, the
 * component placement against hand-derived condylar displacements, knees
 * unbalanced on purpose (a component realignment) or as it is (medially
 * loose: a lateral release) and the plans that undo it, a balanced knee's plan near no change, the top plan's
 * objective recomputed from pst_knee_balance_eval, the ranking's order and
 * determinism, the ADL figures, the mirror identity and bad inputs. Small
 * grids keep it cheap. */
#include <string.h>

#include "check.h"
#include "pst.h"

#if defined(PST_REAL_FLOAT)
#define TERM_TOL 2e-2  /* mm: float balances to 0.1 N */
#define MIRROR 2e-2
#define PLACE 1e-4
#else
#define TERM_TOL 1e-5
#define MIRROR 1e-6
#define PLACE 1e-9
#endif

static pst_knee knee, adj, left;
static pst_knee_plan_work work;
static pst_knee_plan_result res, res2;

static void small_grid(pst_knee_plan_options *o, int vv, int ie, int ap, int si, int ins)
{
    CHECK_RC(pst_knee_plan_defaults(o), PST_OK);
    o->levels[PST_KNEE_PLAN_VV] = vv;
    o->levels[PST_KNEE_PLAN_IE] = ie;
    o->levels[PST_KNEE_PLAN_AP] = ap;
    o->levels[PST_KNEE_PLAN_SI] = si;
    o->levels[PST_KNEE_PLAN_INSERT] = ins;
    o->n_top = 2;
    o->n_adl = 0;
}

/* The default grid has >= 200 candidates, centred on no change; index order
 * release fastest, vv slowest. */
static void test_grid(void)
{
    pst_knee_plan_options o;
    pst_knee_plan_adjust a;
    CHECK_RC(pst_knee_plan_defaults(&o), PST_OK);
    CHECK(o.levels[0] * o.levels[1] * o.levels[2] * o.levels[3] * o.levels[4] * o.levels[5] >= 200);
    CHECK_RC(pst_knee_plan_candidate_adjust(&o, 0, &a), PST_OK);
    CHECK(a.vv_deg == -2 && a.ie_deg == -2 && a.ap_mm == -1 && a.si_mm == -1 && a.insert_mm == 0 &&
          a.release_grade == 0);
    CHECK_RC(pst_knee_plan_candidate_adjust(&o, 112, &a), PST_OK); /* the centre of 5 x 5 x 3 x 3 */
    CHECK(a.vv_deg == 0 && a.ie_deg == 0 && a.ap_mm == 0 && a.si_mm == 0);
    CHECK_RC(pst_knee_plan_candidate_adjust(&o, 1, &a), PST_OK);
    CHECK(a.si_mm == 0 && a.vv_deg == -2 && a.ap_mm == -1);
    CHECK_RC(pst_knee_plan_candidate_adjust(&o, 224, &a), PST_OK);
    CHECK(a.vv_deg == 2 && a.ie_deg == 2 && a.ap_mm == 1 && a.si_mm == 1);
    CHECK_RC(pst_knee_plan_candidate_adjust(&o, 225, &a), PST_E_ARG);
    o.levels[PST_KNEE_PLAN_RELEASE] = 3;
    CHECK_RC(pst_knee_plan_candidate_adjust(&o, 2, &a), PST_E_ARG); /* 675 candidates: beyond the maximum */
    o.levels[PST_KNEE_PLAN_VV] = 1;
    CHECK_RC(pst_knee_plan_candidate_adjust(&o, 2, &a), PST_OK);
    CHECK(a.release_grade == 2 && a.release_structure == PST_KNEE_MCL_SUPERFICIAL && a.si_mm == -1);
}

/* Distal point (arc 0 at 0 deg) of compartment c, as the component places it. */
static void distal_point(const pst_knee *k, int c, pst_real p[3])
{
    const pst_knee_compartment *m = &k->implant.compartment[c];
    const pst_real q[3] = {m->femur_centre[0], m->femur_centre[1] - m->femur_radius[0], m->femur_centre[2]};
    int i;
    for (i = 0; i < 3; i++)
        p[i] = k->component.rotation[3 * i] * q[0] + k->component.rotation[3 * i + 1] * q[1] +
               k->component.rotation[3 * i + 2] * q[2] + k->component.translation[i];
}

/* Varus 1 deg about the midpoint: the medial distal point moves down and the
 * lateral up by half their separation times sin 1 deg (both sides); si and
 * ap shift the component; the insert raises both dishes. */
static void test_apply(void)
{
    pst_knee_plan_adjust a;
    pst_real m0[3], l0[3], m1[3], l1[3], h;
    int side;
    memset(&a, 0, sizeof a);
    for (side = 0; side < 2; side++) {
        CHECK_RC(pst_knee_anchor(&knee), PST_OK);
        if (side) CHECK_RC(pst_knee_mirror(&knee), PST_OK);
        distal_point(&knee, PST_KNEE_MEDIAL, m0);
        distal_point(&knee, PST_KNEE_LATERAL, l0);
        h = (pst_real)0.5 * (pst_real)fabs((double)(m0[2] - l0[2]));
        a.vv_deg = 1;
        CHECK_RC(pst_knee_plan_apply(&knee, &a, &adj), PST_OK);
        distal_point(&adj, PST_KNEE_MEDIAL, m1);
        distal_point(&adj, PST_KNEE_LATERAL, l1);
        CHECK_NEAR(m1[1] - m0[1], -h * sin(3.14159265358979323846 / 180.0), 1e-3);
        CHECK_NEAR(l1[1] - l0[1], h * sin(3.14159265358979323846 / 180.0), 1e-3);
        CHECK_NEAR(m1[1] + l1[1], m0[1] + l0[1], PLACE);
    }
    a.vv_deg = 0;
    a.si_mm = 1.5;
    a.ap_mm = -0.5;
    a.insert_mm = 1;
    CHECK_RC(pst_knee_plan_apply(&knee, &a, &adj), PST_OK);
    distal_point(&adj, PST_KNEE_MEDIAL, m1);
    CHECK_NEAR(m1[1] - m0[1], 1.5, PLACE);
    CHECK_NEAR(m1[0] - m0[0], -0.5, PLACE);
    CHECK_NEAR(adj.implant.compartment[0].insert_centre[1] - knee.implant.compartment[0].insert_centre[1], 1, PLACE);
    CHECK_NEAR(adj.implant.thickness - knee.implant.thickness, 1, PLACE);
    /* a release: stiffness x 0.8 and the slack length longer for MCL bundles only */
    memset(&a, 0, sizeof a);
    a.release_structure = PST_KNEE_MCL_SUPERFICIAL;
    a.release_grade = 2;
    CHECK_RC(pst_knee_plan_apply(&knee, &a, &adj), PST_OK);
    for (side = 0; side < (int)knee.n_bundles; side++) {
        const pst_knee_bundle *f0 = &knee.bundle[side], *f1 = &adj.bundle[side];
        if (f0->structure == PST_KNEE_MCL_SUPERFICIAL) {
            CHECK_NEAR(f1->stiffness, 0.8 * f0->stiffness, 1e-6 * f0->stiffness);
            CHECK(f1->slack_length > f0->slack_length);
        } else {
            CHECK(f1->stiffness == f0->stiffness && f1->slack_length == f0->slack_length);
        }
    }
}

/* J recomputed here from the plan's full balance, by the header's formula. */
static double objective_here(const pst_knee_plan_options *o, const pst_knee_balance *b, double change)
{
    double g00 = (double)b->gap[0][0], g01 = (double)b->gap[0][1], g10 = (double)b->gap[1][0];
    double g11 = (double)b->gap[1][1], ml0 = g00 - g01, ml90 = g10 - g11;
    double ef = (g00 + g01) / 2 - (g10 + g11) / 2, out[2];
    int f;
    for (f = 0; f < 2; f++) {
        double x = (double)(b->vv_deg[f][10] - b->vv_deg[f][0]);
        double lo = (double)o->vv_window[0], hi = (double)o->vv_window[1];
        out[f] = x > hi ? x - hi : (x < lo ? lo - x : 0);
    }
    return ml0 * ml0 + ml90 * ml90 + ef * ef + (double)o->w_vv * (out[0] * out[0] + out[1] * out[1]) +
           (double)o->w_change * change;
}

/* The ranking: a permutation of the grid, in order; the top plan's objective
 * from an independent balance of the adjusted knee; the fast values equal
 * the full ones. */
static void check_result(const pst_knee *k, const pst_knee_plan_options *o, const pst_knee_plan_result *r)
{
    static pst_knee_balance b;
    static int seen[PST_KNEE_PLAN_MAX_CANDIDATES];
    unsigned i;
    double j;
    memset(seen, 0, sizeof seen);
    for (i = 0; i < r->n_candidates; i++) {
        CHECK(r->rank[i].index >= 0 && r->rank[i].index < (int)r->n_candidates && !seen[r->rank[i].index]);
        seen[r->rank[i].index] = 1;
        if (i > 0 && r->rank[i].converged == r->rank[i - 1].converged)
            CHECK(r->rank[i].terms.objective >= r->rank[i - 1].terms.objective);
    }
    CHECK_RC(pst_knee_plan_apply(k, &r->top[0].adjust, &adj), PST_OK);
    CHECK_RC(pst_knee_balance_eval(&adj, &b), PST_OK);
    j = objective_here(o, &b, (double)r->top[0].terms.change);
    CHECK_NEAR(r->top[0].terms.objective, j, TERM_TOL);
    for (i = 0; i < r->n_candidates; i++)
        if (r->rank[i].index == r->top[0].index) {
            CHECK_NEAR(r->rank[i].terms.objective, j, 10 * TERM_TOL);
            CHECK_NEAR(r->rank[i].gap[0][0], b.gap[0][0], TERM_TOL);
            CHECK_NEAR(r->rank[i].vv_laxity[1], b.vv_deg[1][10] - b.vv_deg[1][0], TERM_TOL);
        }
    CHECK(r->top[0].terms.objective <= r->baseline.terms.objective);
}

/* The femoral component realigned for medial slack (valgus and external
 * rotation, 2 deg each): the top plan turns it back (varus, internal). */
static void test_medial_slack(void)
{
    pst_knee_plan_options o;
    small_grid(&o, 5, 5, 1, 3, 1);
    CHECK_RC(pst_knee_anchor(&knee), PST_OK);
    CHECK_RC(pst_knee_realign(&knee, PST_KNEE_REALIGN_MEDIAL_SLACK, 2), PST_OK);
    CHECK_RC(pst_knee_plan(&knee, &o, &work, &res), PST_OK);
    CHECK(res.n_candidates == 75 && res.n_unconverged == 0);
    CHECK(res.top[0].adjust.vv_deg >= 1 && res.top[0].adjust.ie_deg <= -1);
    CHECK(res.top[0].terms.objective < 0.25 * res.baseline.terms.objective);
    CHECK(res.baseline.terms.ml_0 > 1); /* the medial gap looser: what the plan undoes */
    check_result(&knee, &o, &res);
    /* the mirror image: the same plan, clinically */
    left = knee;
    CHECK_RC(pst_knee_mirror(&left), PST_OK);
    CHECK_RC(pst_knee_plan(&left, &o, &work, &res2), PST_OK);
    CHECK(res2.top[0].index == res.top[0].index && res2.top[1].index == res.top[1].index);
    CHECK_NEAR(res2.top[0].terms.objective, res.top[0].terms.objective, MIRROR);
    CHECK_NEAR(res2.baseline.terms.ml_0, res.baseline.terms.ml_0, MIRROR);
    CHECK_NEAR(res2.rank[7].terms.objective, res.rank[7].terms.objective, MIRROR);
}

/* The anchor knee is medially loose in extension (its lateral side tight
 * against the medial): with graded releases of the LCL in the grid (and the
 * distal resection), the top plan releases the LCL and narrows ml_0. */
static void test_lateral_release(void)
{
    pst_knee_plan_options o;
    small_grid(&o, 1, 1, 1, 3, 1);
    o.levels[PST_KNEE_PLAN_RELEASE] = 9;
    o.release_structure = PST_KNEE_LCL;
    CHECK_RC(pst_knee_anchor(&knee), PST_OK);
    CHECK_RC(pst_knee_plan(&knee, &o, &work, &res), PST_OK);
    CHECK(res.n_candidates == 27);
    CHECK(res.baseline.terms.ml_0 > 0.5);
    CHECK(res.top[0].adjust.release_grade >= 1 && res.top[0].adjust.release_structure == PST_KNEE_LCL);
    CHECK(res.top[0].terms.ml_0 < 0.5 * res.baseline.terms.ml_0);
    check_result(&knee, &o, &res);
}

/* The anchor knee with its own top plan applied: planning it again finds
 * no change or a neighbour of it; the run is deterministic. */
static void test_balanced(void)
{
    pst_knee_plan_options o;
    small_grid(&o, 3, 3, 3, 3, 1);
    o.n_adl = 1;
    CHECK_RC(pst_knee_anchor(&knee), PST_OK);
    CHECK_RC(pst_knee_plan(&knee, &o, &work, &res), PST_OK);
    CHECK(res.top[0].has_adl == 1 && res.top[1].has_adl == 0);
    CHECK(res.top[0].adl_ap_range[0] > 0 && res.top[0].adl_ap_range[1] > 0 && res.top[0].adl_failed == 0);
    {
        static pst_knee_frame fr[PST_KNEE_ADL_FRAMES];
        static pst_knee_adl a;
        CHECK_RC(pst_knee_adl_profile(PST_KNEE_ADL_GAIT, fr), PST_OK);
        CHECK_RC(pst_knee_plan_apply(&knee, &res.top[0].adjust, &adj), PST_OK);
        CHECK_RC(pst_knee_adl_eval(&adj, fr, PST_KNEE_ADL_FRAMES, &a), PST_OK);
        CHECK(a.ap_range[0] == res.top[0].adl_ap_range[0] && a.ap_range[1] == res.top[0].adl_ap_range[1]);
    }
    CHECK_RC(pst_knee_plan_apply(&knee, &res.top[0].adjust, &knee), PST_OK); /* in place */
    o.n_adl = 0;
    CHECK_RC(pst_knee_plan(&knee, &o, &work, &res), PST_OK);
    CHECK(res.top[0].terms.change <= 1);
    CHECK(res.baseline.terms.objective - res.top[0].terms.objective < 0.05);
    CHECK_RC(pst_knee_plan(&knee, &o, &work, &res2), PST_OK);
    CHECK(memcmp(res.rank, res2.rank, res.n_candidates * sizeof res.rank[0]) == 0);
}

static void test_bad(void)
{
    pst_knee_plan_options o, b;
    pst_knee_plan_adjust a;
    pst_knee_plan_terms t;
    pst_knee_balance bal;
    int k;
    CHECK_RC(pst_knee_anchor(&knee), PST_OK);
    small_grid(&o, 1, 1, 1, 1, 1);
    CHECK_RC(pst_knee_plan_defaults(NULL), PST_E_NULL);
    CHECK_RC(pst_knee_plan(NULL, &o, &work, &res), PST_E_NULL);
    CHECK_RC(pst_knee_plan(&knee, NULL, &work, &res), PST_E_NULL);
    CHECK_RC(pst_knee_plan(&knee, &o, NULL, &res), PST_E_NULL);
    CHECK_RC(pst_knee_plan(&knee, &o, &work, NULL), PST_E_NULL);
    CHECK_RC(pst_knee_plan(&work.knee, &o, &work, &res), PST_E_ARG); /* knee inside the work */
    for (k = 0; k < 16; k++) {
        static const int want[16] = {PST_E_ARG, PST_E_ARG, PST_E_ARG, PST_E_ARG, PST_E_ARG, PST_E_ARG,
                                     PST_E_ARG, PST_E_RANGE, PST_E_NONFINITE, PST_E_RANGE, PST_E_RANGE,
                                     PST_E_NONFINITE, PST_E_RANGE, PST_E_RANGE, PST_E_ARG, PST_E_RANGE};
        b = o;
        switch (k) {
        case 0: b.levels[0] = 2; break;                     /* even */
        case 1: b.levels[3] = 0; break;
        case 2: b.levels[0] = b.levels[1] = b.levels[2] = b.levels[3] = 9; break; /* 6561 > max */
        case 3: b.release_structure = PST_KNEE_STRUCTURES; break;
        case 4: b.n_top = 0; break;
        case 5: b.n_adl = 3; break;                         /* > n_top */
        case 6: b.adl_activity = PST_KNEE_ADLS; break;
        case 7: b.step[1] = 0; break;
        case 8: b.step[2] = (pst_real)NAN; break;
        case 9: b.step[0] = 2.5; break;
        case 10: b.vv_window[0] = 3, b.vv_window[1] = 2; break;
        case 11: b.w_vv = (pst_real)INFINITY; break;
        case 12: b.w_change = -1; break;
        case 13: b.levels[4] = 9, b.step[4] = 2; break;     /* an insert 8 mm thinner than the anchor's */
        case 14: b.levels[5] = 10; break;
        default: b.vv_window[1] = 50; break;
        }
        CHECK_RC(pst_knee_plan(&knee, &b, &work, &res), want[k]);
    }
    memset(&a, 0, sizeof a);
    a.vv_deg = (pst_real)NAN;
    CHECK_RC(pst_knee_plan_apply(&knee, &a, &adj), PST_E_NONFINITE);
    a.vv_deg = 11;
    CHECK_RC(pst_knee_plan_apply(&knee, &a, &adj), PST_E_RANGE);
    a.vv_deg = 0;
    a.release_grade = 10;
    CHECK_RC(pst_knee_plan_apply(&knee, &a, &adj), PST_E_ARG);
    a.release_grade = 0;
    a.release_structure = -1;
    CHECK_RC(pst_knee_plan_apply(&knee, &a, &adj), PST_E_ARG);
    CHECK_RC(pst_knee_init(&adj, 1), PST_OK);
    a.release_structure = 0;
    CHECK_RC(pst_knee_plan_apply(&adj, &a, &adj), PST_E_ARG); /* no implant */
    CHECK_RC(pst_knee_plan(&adj, &o, &work, &res), PST_E_ARG);
    CHECK_RC(pst_knee_plan_apply(NULL, &a, &adj), PST_E_NULL);
    CHECK_RC(pst_knee_plan_apply(&knee, &a, (pst_knee *)(void *)&knee.bundle[1]), PST_E_ARG); /* partly overlapping */
    memset(&bal, 0, sizeof bal);
    CHECK_RC(pst_knee_plan_terms_of(&o, &bal, 0, &t), PST_OK);
    CHECK(t.objective == o.w_vv * 2 * o.vv_window[0] * o.vv_window[0]); /* zero laxity: below the window */
    CHECK_RC(pst_knee_plan_terms_of(&o, &bal, -1, &t), PST_E_RANGE);
    bal.gap[1][1] = (pst_real)NAN;
    CHECK_RC(pst_knee_plan_terms_of(&o, &bal, 0, &t), PST_E_NONFINITE);
    CHECK_RC(pst_knee_plan_candidate_adjust(&o, 1, &a), PST_E_ARG);
}

int main(void)
{
    printf("sizeof pst_knee_plan_detail %u, pst_knee_plan_result %u, pst_knee_plan_work %u B\n",
           (unsigned)sizeof(pst_knee_plan_detail), (unsigned)sizeof(pst_knee_plan_result),
           (unsigned)sizeof(pst_knee_plan_work));
    test_grid();
    test_apply();
    test_bad();
    test_medial_slack();
    test_lateral_release();
    test_balanced();
    return check_report("test_knee_plan");
}
