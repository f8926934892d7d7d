/* demo.c - `pst demo`: version, nominal specimen, 5 N*m laxity table, sector
 * recruitment, and a 100-trial population beside the Chapter-4 reference means. */
#include "demo.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "output.h"
#include "params.h"
#include "population.h"
#include "pst.h"

#define DEMO_TRIALS 100u
#define DEMO_SEED 1u
#define DEMO_TORQUE_INDEX 1 /* pst_metric_torque_Nm[1] = 5 N*m */

static int metric_index(pst_dof dof, int flexion_index, int torque_index)
{
    return ((int)dof * PST_METRIC_FLEXIONS + flexion_index) * PST_METRIC_TORQUES + torque_index;
}

/* Chapter 4 reference laxities at 5 N*m (dissertation): mean +- SD, degrees. */
typedef struct reference {
    pst_dof dof;
    int flexion_index; /* into pst_metric_flexion_deg */
    double mean, sd;
} reference;
static const reference refs[6] = {
    {PST_DOF_ER, 0, 25.2, 11.3}, {PST_DOF_ER, 4, 47.5, 6.1}, {PST_DOF_IR, 0, 35.7, 6.7},
    {PST_DOF_IR, 4, 22.5, 20.0}, {PST_DOF_AB, 0, 32.5, 5.8}, {PST_DOF_AB, 4, 54.4, 6.1},
};

typedef struct recruitment {
    pst_dof dof;
    pst_real flexion, torque;
    pst_real angle;
    int status;
    pst_real forces[PST_SECTORS];
} recruitment;

static int recruit(const pst_capsule *cap, recruitment *r)
{
    pst_pose pose;
    int rc, s;
    for (s = 0; s < PST_SECTORS; s++) r->forces[s] = PST_R(0.0);
    rc = pst_laxity_curve(cap, r->dof, r->flexion, &r->torque, 1, &r->angle, &r->status);
    if (rc != PST_OK || r->status != PST_OK) return rc;
    if ((rc = pst_dof_pose(r->dof, r->flexion, r->angle, &pose)) != PST_OK) return rc;
    return pst_capsule_sector_forces(cap, &pose, r->forces);
}

static const char *dof_label(pst_dof dof)
{
    static const char *const label[PST_DOF_COUNT] = {"IR", "ER", "Ad", "Ab"};
    return label[dof];
}

static void print_ellipse(const char *name, const pst_ellipse *e)
{
    printf("  %-9s ellipse, semi-axes %4.1f x %4.1f mm, inclination %5.1f deg, version %5.1f deg,\n"
           "            centre (%.2f, %.2f, %.2f) mm\n",
           name, (double)e->semi_ref, (double)e->semi_perp,
           (double)e->inclination_deg, (double)e->version_deg, (double)e->centre[0],
           (double)e->centre[1], (double)e->centre[2]);
}

int demo_run(void)
{
    prm_set set;
    pst_capsule cap;
    pst_laxity_metrics m;
    recruitment rec[2];
    pst_capsule_params *sample;
    pop_metric_summary summary[PST_METRIC_COUNT];
    unsigned failed = 0;
    const char *stage = "";
    int rc, s, d, f, i;

    /* ---- compute everything ---- */
    prm_defaults(&set);
    if ((rc = pst_capsule_init(&cap, &set.params, &set.geometry, PST_SIDE_RIGHT)) != PST_OK) {
        cli_error("capsule: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if ((rc = pst_laxity_metrics_eval(&cap, &m)) != PST_OK) {
        cli_error("laxity: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    rec[0].dof = PST_DOF_ER;
    rec[0].flexion = PST_R(0.0);
    rec[1].dof = PST_DOF_IR;
    rec[1].flexion = PST_R(90.0);
    for (i = 0; i < 2; i++) {
        rec[i].torque = PST_R(5.0);
        if ((rc = recruit(&cap, &rec[i])) != PST_OK) {
            cli_error("recruit: %s", pst_strerror(rc));
            return CLI_EXIT_DATA;
        }
    }
    sample = malloc(DEMO_TRIALS * sizeof *sample);
    if (sample == NULL || pop_sample(&set.params, DEMO_TRIALS, DEMO_SEED, sample) != 0) {
        free(sample);
        cli_error("population: out of memory");
        return CLI_EXIT_DATA;
    }
    rc = pop_evaluate(sample, DEMO_TRIALS, &set.geometry, PST_SIDE_RIGHT, summary, &failed, &stage);
    free(sample);
    if (rc != PST_OK) {
        cli_error("%s: trial %u: %s", stage, failed + 1, pst_strerror(rc));
        return CLI_EXIT_DATA;
    }

    /* ---- print ---- */
    printf("pst %s - the implanted hip capsule as six sectors of tension-only fibres\n",
           pst_version_string());
    printf("library version %s, scalar type %s, %d fibres per sector (%d in all)\n\n",
           PST_VERSION_STRING, PST_REAL_NAME, PST_FIBRES_PER_SECTOR, PST_CAPSULE_FIBRES);

    printf("Nominal specimen (right hip; `pst params` prints it as a params file)\n");
    printf("  sector            ");
    for (s = 0; s < PST_SECTORS; s++) printf("%8d", s + 1);
    printf("\n  stiffness N/mm    ");
    for (s = 0; s < PST_SECTORS; s++) printf("%8.1f", (double)set.params.stiffness[s]);
    printf("\n  pre-strain        ");
    for (s = 0; s < PST_SECTORS; s++) printf("%8.2f", (double)set.params.prestrain[s]);
    printf("\n  twist %g deg; shape-model scores pc1..pc4 = 0 (the mean shape)\n",
           (double)set.params.twist_deg);
    if (set.params.convention == PST_PRESTRAIN_RATIO)
        printf("  pre-strain convention: ratio, p = L_ref / L0 (slack length L_ref / p)\n");
    else
        printf("  pre-strain convention: offset, p - 1 = strain at neutral on L_ref\n"
               "                         (slack length (2 - p) L_ref, L_ref = neutral path)\n");
    printf("  wrap sphere (head) diameter %g mm\n", (double)set.geometry.wrap_diameter);
    print_ellipse("rim", &set.geometry.rim);
    print_ellipse("femoral", &set.geometry.femoral);

    printf("\nLaxity at %g N*m, degrees from neutral (- = not reached by %d deg, pre = exceeded\n"
           "already at %d deg)\n  flexion deg ",
           (double)pst_metric_torque_Nm[DEMO_TORQUE_INDEX], PST_LAXITY_MAX_DEG, CLI_LAXITY_MIN_DEG);
    for (f = 0; f < PST_METRIC_FLEXIONS; f++) printf("%9g", (double)pst_metric_flexion_deg[f]);
    printf("\n");
    for (d = 0; d < PST_DOF_COUNT; d++) {
        printf("  %-11s ", dof_label((pst_dof)d));
        for (f = 0; f < PST_METRIC_FLEXIONS; f++) {
            int k = metric_index((pst_dof)d, f, DEMO_TORQUE_INDEX);
            if (m.status[k] == PST_OK) printf("%9.1f", (double)m.angle_deg[k]);
            else printf("%9s", m.status[k] == PST_E_PRELOADED ? "pre" : "-");
        }
        printf("\n");
    }

    printf("\nRecruitment: force per sector, N\n  sector                     ");
    for (s = 0; s < PST_SECTORS; s++) printf("%8d", s + 1);
    printf("\n");
    for (i = 0; i < 2; i++) {
        char label[64];
        snprintf(label, sizeof label, "%s %g N*m, %g deg flexion", dof_label(rec[i].dof),
                 (double)rec[i].torque, (double)rec[i].flexion);
        if (rec[i].status != PST_OK) {
            printf("  %-26s not solved: %s\n", label, pst_strerror(rec[i].status));
            continue;
        }
        printf("  %-26s ", label);
        {
            int best = 0;
            for (s = 0; s < PST_SECTORS; s++) {
                printf("%8.1f", (double)rec[i].forces[s]);
                if (rec[i].forces[s] > rec[i].forces[best]) best = s;
            }
            printf("\n  %-26s at %.1f deg; largest: sector %d\n", "", (double)rec[i].angle,
                   best + 1);
        }
    }

    printf("\nPopulation: %u Latin-hypercube trials (seed %u) over Table 4.2: k SD %g N/mm,\n"
           "p SD %g, normal truncated to the central 95%%; twist %g deg; pc1..pc4 fixed at 0\n",
           DEMO_TRIALS, DEMO_SEED, POP_STIFFNESS_SD, POP_PRESTRAIN_SD,
           (double)set.params.twist_deg);
    printf("  %-18s %-24s %-15s %10s  %s\n", "5 N*m laxity", "model mean +- SD (n)",
           "dissertation", "difference", "within 1 SD");
    for (i = 0; i < 6; i++) {
        const reference *r = &refs[i];
        const pop_metric_summary *p =
            &summary[metric_index(r->dof, r->flexion_index, DEMO_TORQUE_INDEX)];
        char label[32], model[40], diss[32];
        snprintf(label, sizeof label, "%s %g deg flexion", dof_label(r->dof),
                 (double)pst_metric_flexion_deg[r->flexion_index]);
        snprintf(diss, sizeof diss, "%.1f +- %.1f", r->mean, r->sd);
        if (p->n == 0) {
            printf("  %-18s %-24s %-15s %10s  %s\n", label, "not reached", diss, "-", "no");
            continue;
        }
        snprintf(model, sizeof model, "%.1f +- %.1f (%u)", p->mean_deg, p->sd_deg, p->n);
        printf("  %-18s %-24s %-15s %+10.1f  %s\n", label, model, diss, p->mean_deg - r->mean,
               fabs(p->mean_deg - r->mean) <= r->sd ? "yes" : "no");
    }
    printf("  (within 1 SD: |model mean - dissertation mean| <= dissertation SD; trials whose\n"
           "   torque was not reached are left out of the model statistics)\n");
    return CLI_EXIT_OK;
}
