/* SPDX-License-Identifier: BSD-3-Clause */
/* test_knee_balance.c - passive flexion, the condylar low points, gaps,
 * the femoral-component realignments (hand-derived displacement, mirror
 * identity) and the what-if search; the medial / lateral / bicondylar slack
 * patterns on the anchor knee. */
#include <string.h>

#include "check.h"
#include "pst.h"

#if defined(PST_REAL_FLOAT)
#define BAL_F 0.1
#define BAL_M 0.01
#define MIRROR 5e-3
#define SAME 5e-3
#else
#define BAL_F 1e-6
#define BAL_M 1e-6
#define MIRROR 1e-6
#define SAME 1e-7
#endif

static pst_knee knee_a, knee_b, work;

static void set_design(pst_knee *k, int design)
{
    pst_knee_implant m;
    CHECK_RC(pst_knee_anchor(k), PST_OK);
    CHECK_RC(pst_knee_design(design, &m), PST_OK);
    CHECK_RC(pst_knee_set_implant(k, &m), PST_OK);
}

/* Every passive-flexion solve converges; its rows are the equilibria (each
 * balances, and equals an independent solve from the default start), and
 * low_ap is the state's low point. */
static void test_passive(void)
{
    static pst_knee_passive p;
    int d, i;
    for (d = 0; d < PST_KNEE_DESIGNS; d++) {
        set_design(&knee_a, d);
        CHECK_RC(pst_knee_passive_eval(&knee_a, &p), PST_OK);
        CHECK(p.failed == 0);
        for (i = 0; i < PST_KNEE_PASSIVE_STEPS; i += 30) {
            pst_knee_loads l = {PST_KNEE_PASSIVE_COMPRESSION, 0, 0, 0, 0};
            pst_knee_state st, ev;
            pst_knee_coords q = {0, 0, 0, 0, 0, 0};
            int j;
            q.flexion = (pst_real)i;
            q.vv = p.vv[i]; q.ie = p.ie[i]; q.ap = p.ap[i]; q.si = p.si[i]; q.ml = p.ml[i];
            CHECK(p.ok[i] == 1);
            CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &ev), PST_OK);
            for (j = 0; j < 2; j++) CHECK_NEAR(ev.residual[j], 0, BAL_M);
            for (j = 2; j < 5; j++) CHECK_NEAR(ev.residual[j], 0, BAL_F);
            CHECK_NEAR(ev.low_point[0][0], p.low_ap[i][0], SAME);
            CHECK_NEAR(ev.low_point[1][0], p.low_ap[i][1], SAME);
            CHECK_RC(pst_knee_solve(&knee_a, (pst_real)i, &l, NULL, &st), PST_OK);
            CHECK_NEAR(st.coords.ap, p.ap[i], 1e3 * SAME);
            CHECK_NEAR(st.coords.ie, p.ie[i], 1e3 * SAME);
        }
        /* the femur rolls back on the tibia: the tibia's anterior position grows 0 -> 90 */
        CHECK(p.ap[90] > p.ap[0] + 5);
    }
}

/* Bicondylar slack moves the component by (a, a, 0): a sphere in a dish
 * centred above it by g + delta gets overlap sqrt(a^2 + (g + delta - a)^2) - g. */
static void test_realign_translation(void)
{
    pst_knee_loads l = {0, 0, 0, 0, 0};
    pst_knee_coords q = {0, 0, 0, 0, 0, 0};
    pst_knee_state st;
    const double a = 1.5, g = 56.564 - 28.381, delta = 2.0;
    pst_knee_implant m;
    pst_real x;
    CHECK_RC(pst_knee_anchor(&knee_a), PST_OK);
    m = knee_a.implant;
    x = m.compartment[0].insert_centre[0] - m.compartment[0].femur_centre[0];
    q.ap = -x; /* the medial dish centre straight above its condyle by g + delta */
    q.si = (pst_real)(m.compartment[0].femur_centre[1] + g + delta - m.compartment[0].insert_centre[1]);
    q.ml = m.compartment[0].femur_centre[2] - m.compartment[0].insert_centre[2];
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
    CHECK_NEAR(st.overlap[0], delta, 1e-4);
    CHECK_RC(pst_knee_realign(&knee_a, PST_KNEE_REALIGN_BICONDYLAR_SLACK, (pst_real)a), PST_OK);
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
    CHECK_NEAR(st.overlap[0], sqrt(a * a + (g + delta - a) * (g + delta - a)) - g, 1e-4);
    CHECK_RC(pst_knee_realign(&knee_a, PST_KNEE_REALIGN_NONE, 0), PST_OK); /* replaces, not adds */
    CHECK_RC(pst_knee_eval(&knee_a, &q, &l, &st), PST_OK);
    CHECK_NEAR(st.overlap[0], delta, 1e-4);
    CHECK_RC(pst_knee_realign(&knee_a, 4, 1), PST_E_ARG);
    CHECK_RC(pst_knee_realign(&knee_a, 1, 11), PST_E_RANGE);
    CHECK_RC(pst_knee_realign(&knee_a, 1, (pst_real)NAN), PST_E_NONFINITE);
    CHECK_RC(pst_knee_realign(NULL, 1, 1), PST_E_NULL);
}

/* A realigned right knee and its mirror image (realigned as a left knee)
 * give the same clinical pose under the same clinical loads. */
static void test_realign_mirror(void)
{
    int kind, f;
    for (kind = 1; kind < PST_KNEE_REALIGNMENTS; kind++) {
        set_design(&knee_a, PST_KNEE_DESIGN_MC);
        knee_b = knee_a;
        CHECK_RC(pst_knee_mirror(&knee_b), PST_OK);
        CHECK_RC(pst_knee_realign(&knee_a, kind, 2), PST_OK);
        CHECK_RC(pst_knee_realign(&knee_b, kind, 2), PST_OK);
        for (f = 0; f <= 90; f += 90) {
            pst_knee_loads l = {200, 2, 1, 10, 0};
            pst_knee_state sa, sb;
            CHECK_RC(pst_knee_solve(&knee_a, (pst_real)f, &l, NULL, &sa), PST_OK);
            CHECK_RC(pst_knee_solve(&knee_b, (pst_real)f, &l, NULL, &sb), PST_OK);
            CHECK_NEAR(sa.coords.vv, sb.coords.vv, MIRROR);
            CHECK_NEAR(sa.coords.ie, sb.coords.ie, MIRROR);
            CHECK_NEAR(sa.coords.ap, sb.coords.ap, MIRROR);
            CHECK_NEAR(sa.coords.ml, sb.coords.ml, MIRROR);
            CHECK_NEAR(sa.contact_force[0], sb.contact_force[0], 1e3 * MIRROR);
        }
    }
    /* mirroring after realigning keeps the placement's effect too */
    set_design(&knee_a, PST_KNEE_DESIGN_LC);
    CHECK_RC(pst_knee_realign(&knee_a, PST_KNEE_REALIGN_MEDIAL_SLACK, 3), PST_OK);
    knee_b = knee_a;
    CHECK_RC(pst_knee_mirror(&knee_b), PST_OK);
    {
        pst_knee_loads l = {200, -3, 0, 0, 0};
        pst_knee_state sa, sb;
        CHECK_RC(pst_knee_solve(&knee_a, 30, &l, NULL, &sa), PST_OK);
        CHECK_RC(pst_knee_solve(&knee_b, 30, &l, NULL, &sb), PST_OK);
        CHECK_NEAR(sa.coords.vv, sb.coords.vv, MIRROR);
        CHECK_NEAR(sa.coords.ap, sb.coords.ap, MIRROR);
    }
}

static double vv_range(const pst_knee_balance *b, int f)
{
    return b->vv_deg[f][PST_KNEE_LAXITY_STEPS - 1] - b->vv_deg[f][0];
}

/* The slack patterns on the anchor knee: medial slack opens the medial gap
 * in extension and raises VV laxity; lateral slack raises VV laxity and
 * unloads the LCL; bicondylar slack opens the medial extension gap and
 * raises VV laxity in flexion. The what-if's balance is the balance of the
 * knee realigned by its amount. */
static void test_whatif(void)
{
    static pst_knee_whatif w[PST_KNEE_REALIGNMENTS];
    static pst_knee_balance base, check;
    int kind;
    CHECK_RC(pst_knee_anchor(&knee_a), PST_OK);
    CHECK_RC(pst_knee_balance_eval(&knee_a, &base), PST_OK);
    for (kind = 1; kind < PST_KNEE_REALIGNMENTS; kind++) {
        CHECK_RC(pst_knee_whatif_eval(&knee_a, kind, &work, &w[kind]), PST_OK);
        CHECK(w[kind].amount >= 0.5 && w[kind].amount <= 4.0 && w[kind].balance.failed == 0);
        CHECK(w[kind].tried == (int)((4.0 - w[kind].amount) / 0.5 + 1.5));
        work = knee_a;
        CHECK_RC(pst_knee_realign(&work, kind, w[kind].amount), PST_OK);
        CHECK_RC(pst_knee_balance_eval(&work, &check), PST_OK);
        CHECK_NEAR(check.gap[1][0], w[kind].balance.gap[1][0], SAME);
        CHECK_NEAR(check.vv_deg[0][0], w[kind].balance.vv_deg[0][0], SAME);
    }
    CHECK(w[1].balance.gap[0][0] > base.gap[0][0] + 1);
    CHECK(vv_range(&w[1].balance, 0) > vv_range(&base, 0) + 0.5);
    CHECK(vv_range(&w[2].balance, 0) > vv_range(&base, 0) + 0.5);
    CHECK(w[2].balance.structure_force[0][PST_KNEE_LCL] < 0.5 * base.structure_force[0][PST_KNEE_LCL]);
    CHECK(w[3].balance.gap[0][0] > base.gap[0][0] + 0.5);
    CHECK(vv_range(&w[3].balance, 1) > vv_range(&base, 1) + 0.5);
    CHECK_RC(pst_knee_whatif_eval(&knee_a, PST_KNEE_REALIGN_NONE, &work, &w[0]), PST_E_ARG);
    CHECK_RC(pst_knee_whatif_eval(&knee_a, 1, &knee_a, &w[0]), PST_E_ARG);
    CHECK_RC(pst_knee_balance_eval(NULL, &base), PST_E_NULL);
    CHECK_RC(pst_knee_passive_eval(&knee_a, NULL), PST_E_NULL);
}

/* The bundled profiles pass through their key points (the cited values,
 * e.g. ISO 14243-1's 2600 N at 13 % and 168 N in swing) and are linear in
 * between; a constant cycle has no AP range; every converged frame balances
 * and its low point is the solve's. */
static void test_adl(void)
{
    static pst_knee_frame fr[PST_KNEE_ADL_FRAMES];
    static pst_knee_adl a;
    pst_knee_state st;
    int i, act;
    CHECK_RC(pst_knee_adl_profile(PST_KNEE_ADL_GAIT, fr), PST_OK);
    CHECK_NEAR(fr[13].loads.compression, 2600, 1e-3);
    CHECK_NEAR(fr[80].loads.compression, 168, 1e-3);
    CHECK_NEAR(fr[73].flexion, 58, 1e-4);
    CHECK_NEAR(fr[14].loads.compression, 0.5 * (2600 + 2450), 1e-3);
    CHECK_NEAR(fr[7].loads.ap, -265.0 * 7 / 13, 1e-3);
    CHECK_RC(pst_knee_adl_profile(PST_KNEE_ADL_STAIR_DESCENT, fr), PST_OK);
    CHECK_NEAR(fr[55].loads.compression, 2595, 1e-3);
    CHECK_RC(pst_knee_adl_profile(3, fr), PST_E_ARG);
    CHECK_RC(pst_knee_adl_profile(0, NULL), PST_E_NULL);
    set_design(&knee_a, PST_KNEE_DESIGN_MC);
    for (i = 0; i < 10; i++) {
        fr[i].flexion = 30;
        fr[i].loads.compression = 500;
        fr[i].loads.vv = fr[i].loads.ie = fr[i].loads.ap = fr[i].loads.ml = 0;
    }
    CHECK_RC(pst_knee_adl_eval(&knee_a, fr, 10, &a), PST_OK);
    CHECK(a.failed == 0);
    CHECK_NEAR(a.ap_range[0], 0, 1e3 * SAME);
    CHECK_NEAR(a.ap_range[1], 0, 1e3 * SAME);
    CHECK_RC(pst_knee_adl_eval(&knee_a, fr, 0, &a), PST_E_ARG);
    CHECK_RC(pst_knee_adl_eval(&knee_a, fr, PST_KNEE_ADL_FRAMES + 1, &a), PST_E_ARG);
    for (act = 0; act < PST_KNEE_ADLS; act++) {
        double lo = 1e9, hi = -1e9;
        CHECK_RC(pst_knee_adl_profile(act, fr), PST_OK);
        CHECK_RC(pst_knee_adl_eval(&knee_a, fr, PST_KNEE_ADL_FRAMES, &a), a.failed == 0 ? PST_OK : PST_E_UNREACHED);
        CHECK(a.failed <= 4);
        for (i = 0; i < PST_KNEE_ADL_FRAMES; i += 11) {
            CHECK_RC(pst_knee_solve(&knee_a, fr[i].flexion, &fr[i].loads, NULL, &st),
                     st.converged ? PST_OK : PST_E_UNREACHED);
            if (st.converged) CHECK_NEAR(st.low_point[0][0], a.low_ap[i][0], 1e4 * SAME);
        }
        for (i = 0; i < PST_KNEE_ADL_FRAMES; i++) {
            if (a.low_ap[i][1] < lo) lo = a.low_ap[i][1];
            if (a.low_ap[i][1] > hi) hi = a.low_ap[i][1];
        }
        CHECK(a.ap_range[1] > 0 && a.ap_range[1] <= hi - lo + 1e-4);
    }
}

int main(void)
{
    test_adl();
    test_passive();
    test_realign_translation();
    test_realign_mirror();
    test_whatif();
    return check_report("test_knee_balance");
}
