/* SPDX-License-Identifier: BSD-3-Clause */
/* icount_m4.c - instructions per call on the emulated Cortex-M4F (qemu
 * mps2-an386 with -icount shift=0: one instruction = 1 ns of virtual time).
 * SysTick on the 25 MHz processor clock then ticks once per 40 instructions;
 * the counts below are ticks * 40 (resolution 40 instructions), calibrated
 * against a loop of known length. Over 16 specimens (nominal + xorshift
 * variations) it prints min / max / max:min per call. */
#include <stdint.h>
#include <stdio.h>

#include "pst.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define INSNS_PER_TICK 40u

static uint32_t now(void) { return SYST_CVR; }
static uint32_t insns_since(uint32_t start)
{
    return ((start - now()) & 0xFFFFFFu) * INSNS_PER_TICK;
}

static unsigned state = 2463534242u;
static float urand(void)
{
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return (float)(state >> 8) / 16777216.0f;
}

typedef struct stat {
    const char *name;
    uint32_t min, max;
    double sum;
    unsigned n;
} stat;

static void add(stat *s, uint32_t v)
{
    if (s->n == 0 || v < s->min) s->min = v;
    if (s->n == 0 || v > s->max) s->max = v;
    s->sum += v;
    s->n++;
}

int main(void)
{
    static pst_capsule cap;
    static pst_laxity_metrics m;
    stat st[5] = {{"capsule_init", 0, 0, 0, 0}, {"capsule_load_at", 0, 0, 0, 0},
                  {"dof_restoring_torque", 0, 0, 0, 0}, {"laxity_curve(2 torques)", 0, 0, 0, 0},
                  {"laxity_metrics_eval", 0, 0, 0, 0}};
    pst_geometry g;
    uint32_t t0, loop;
    int spec, i, bad = 0;
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* enable, processor clock, no interrupt */
    /* calibration: 100000 iterations of subs + bne = 200000 instructions */
    t0 = now();
    __asm volatile("mov r0, %0\n1:\n\tsubs r0, r0, #1\n\tbne 1b" ::"r"(100000) : "r0", "cc");
    loop = insns_since(t0);
    printf("calibration: 200000-instruction loop measured as %lu\n", (unsigned long)loop);
    pst_geometry_nominal(&g);
    for (spec = 0; spec < 16; spec++) {
        pst_capsule_params p;
        pst_pose pose;
        pst_capsule_load load;
        pst_real tq[2] = {1.0f, 5.0f}, a[2], torque;
        int s2[2];
        pst_capsule_params_nominal(&p);
        if (spec > 0) {
            for (i = 0; i < PST_SECTORS; i++) {
                p.stiffness[i] = 20.0f + 80.0f * urand();
                p.prestrain[i] = 0.4f + 0.7f * urand();
            }
            p.twist_deg = 10.0f + 50.0f * urand();
        }
        t0 = now();
        bad |= pst_capsule_init(&cap, &p, &g, PST_SIDE_RIGHT) != PST_OK;
        add(&st[0], insns_since(t0));
        pose.flexion_deg = -10.0f + 100.0f * urand();
        pose.adduction_deg = -20.0f + 40.0f * urand();
        pose.internal_rotation_deg = -40.0f + 80.0f * urand();
        t0 = now();
        bad |= pst_capsule_load_at(&cap, &pose, &load) != PST_OK;
        add(&st[1], insns_since(t0));
        t0 = now();
        bad |= pst_dof_restoring_torque(&cap, PST_DOF_IR, 30.0f, 20.0f, &torque) != PST_OK;
        add(&st[2], insns_since(t0));
        t0 = now();
        bad |= pst_laxity_curve(&cap, PST_DOF_ER, 45.0f, tq, 2, a, s2) != PST_OK;
        add(&st[3], insns_since(t0));
        t0 = now();
        bad |= pst_laxity_metrics_eval(&cap, &m) != PST_OK;
        add(&st[4], insns_since(t0));
    }
    for (i = 0; i < 5; i++)
        printf("m4f %-24s instructions/call over %u specimens: min %lu, mean %.0f, max %lu, max/min %.4f\n",
               st[i].name, st[i].n, (unsigned long)st[i].min, st[i].sum / st[i].n,
               (unsigned long)st[i].max, (double)st[i].max / (double)st[i].min);
    printf("icount_m4: %d passed, %d failed\n", bad ? 0 : 1, bad);
    return bad;
}
