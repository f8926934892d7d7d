/* metrics_dump.c - prints, at full precision, what the library computes for a
 * fixed set of specimens: the 40 laxity metrics with their statuses, and the
 * capsule load at a few poses. `make determinism` builds it at -O0 and -O2
 * (and in both precisions) and compares the outputs (tools/compare_dump.py).
 * Specimens: the nominal one and 24 from a fixed xorshift sequence inside the
 * Table 4.2-like ranges (no dependence on the CLI or libc's rand). */
#include <stdio.h>

#include "pst.h"

static unsigned state = 88172645u;
static double urand(void)
{
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return (double)(state >> 8) / 16777216.0;
}

static void print_real(const char *tag, int i, pst_real v)
{
    printf("%s %d %.17g\n", tag, i, (double)v);
}

int main(void)
{
    static pst_capsule cap;
    static pst_laxity_metrics m;
    pst_geometry g;
    int spec, i;
    pst_geometry_nominal(&g);
    for (spec = 0; spec < 25; spec++) {
        pst_capsule_params p;
        pst_capsule_params_nominal(&p);
        if (spec > 0) {
            for (i = 0; i < PST_SECTORS; i++) {
                p.stiffness[i] = (pst_real)(20.0 + 80.0 * urand());
                p.prestrain[i] = (pst_real)(0.4 + 0.7 * urand());
            }
            p.twist_deg = (pst_real)(10.0 + 50.0 * urand());
        }
        printf("specimen %d\n", spec);
        if (pst_capsule_init(&cap, &p, &g, spec % 2 ? PST_SIDE_LEFT : PST_SIDE_RIGHT) != PST_OK ||
            pst_laxity_metrics_eval(&cap, &m) != PST_OK) {
            printf("error\n");
            continue;
        }
        for (i = 0; i < PST_METRIC_COUNT; i++) {
            printf("status %d %d\n", i, m.status[i]);
            print_real("angle_deg", i, m.angle_deg[i]);
        }
        for (i = 0; i < 4; i++) {
            pst_pose pose;
            pst_capsule_load load;
            pose.flexion_deg = (pst_real)(-10.0 + 100.0 * urand());
            pose.adduction_deg = (pst_real)(-20.0 + 40.0 * urand());
            pose.internal_rotation_deg = (pst_real)(-40.0 + 80.0 * urand());
            if (pst_capsule_load_at(&cap, &pose, &load) != PST_OK) {
                printf("error\n");
                continue;
            }
            print_real("flexion_Nm", i, load.flexion_Nm);
            print_real("adduction_Nm", i, load.adduction_Nm);
            print_real("internal_rotation_Nm", i, load.internal_rotation_Nm);
            print_real("energy_J", i, load.energy_J);
        }
    }
    return 0;
}
