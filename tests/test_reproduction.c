/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * test_reproduction.c - the Chapter-4 population response reproduced by the
 * nominal specimen (docs/findings.md "Nominal specimen"): a 500-trial Latin-hypercube
 * population over Table 4.2, twist at the nominal, shape-model scores at 0.
 *
 * Tolerances are what pst claims, not what the dissertation asks for: five of
 * the six 5 N*m means within one reported SD; abduction at 0 deg flexion is a
 * documented shortfall (about 9 deg too lax, 1.5 SD) and is held to 1.7 SD so a
 * regression still fails. The I-E and Ad-Ab ranges must peak in mid flexion
 * (45-60 deg), where the dissertation reports them largest.
 */
#include "check.h"
#include "pst.h"
#include "population.h"

#define TRIALS 500
#define SEED 1

static int idx(pst_dof dof, int flexion_index) { return ((int)dof * 5 + flexion_index) * 2 + 1; }

int main(void)
{
    static pst_capsule_params trials[TRIALS];
    pst_capsule_params mean;
    pst_geometry g;
    pop_metric_summary sum[PST_METRIC_COUNT];
    unsigned failed = 0;
    const char *stage = "";
    int f, peak_ie = 0, peak_adab = 0;
    double best_ie = 0, best_adab = 0;
    struct { pst_dof dof; int fi; double mean, sd, tol_sd; const char *name; } ref[6] = {
        {PST_DOF_ER, 0, 25.2, 11.3, 1.0, "ER 0"},  {PST_DOF_ER, 4, 47.5, 6.1, 1.0, "ER 90"},
        {PST_DOF_IR, 0, 35.7, 6.7, 1.0, "IR 0"},   {PST_DOF_IR, 4, 22.5, 20.0, 1.0, "IR 90"},
        {PST_DOF_AB, 0, 32.5, 5.8, 1.7, "AB 0"},   {PST_DOF_AB, 4, 54.4, 6.1, 1.0, "AB 90"},
    };
    int i;
    pst_capsule_params_nominal(&mean);
    pst_geometry_nominal(&g);
    CHECK(pop_sample(&mean, TRIALS, SEED, trials) == 0);
    CHECK_RC(pop_evaluate(trials, TRIALS, &g, PST_SIDE_RIGHT, sum, &failed, &stage), PST_OK);
    for (i = 0; i < 6; i++) {
        const pop_metric_summary *s = &sum[idx(ref[i].dof, ref[i].fi)];
        printf("%-6s pst %6.2f +- %5.2f (n %u)   dissertation %5.1f +- %4.1f   diff %+6.2f\n",
               ref[i].name, s->mean_deg, s->sd_deg, s->n, ref[i].mean, ref[i].sd,
               s->mean_deg - ref[i].mean);
        CHECK(s->n == TRIALS);
        CHECK_NEAR(s->mean_deg, ref[i].mean, ref[i].tol_sd * ref[i].sd);
    }
    for (f = 0; f < PST_METRIC_FLEXIONS; f++) {
        double ie = sum[idx(PST_DOF_IR, f)].mean_deg + sum[idx(PST_DOF_ER, f)].mean_deg;
        double adab = sum[idx(PST_DOF_AD, f)].mean_deg + sum[idx(PST_DOF_AB, f)].mean_deg;
        printf("flexion %2.0f: I-E range %6.2f, Ad-Ab range %6.2f (5 N*m)\n",
               (double)pst_metric_flexion_deg[f], ie, adab);
        if (ie > best_ie) { best_ie = ie; peak_ie = f; }
        if (adab > best_adab) { best_adab = adab; peak_adab = f; }
    }
    CHECK(peak_ie == 2 || peak_ie == 3);
    CHECK(peak_adab == 2 || peak_adab == 3);
    return check_report("test_reproduction");
}
