/* SPDX-License-Identifier: BSD-3-Clause */
/* output.c - CSV / JSON writers of the pst CLI. See output.h. */
#include "output.h"

#include <stdlib.h>
#include <string.h>

void out_shortest(char buf[OUT_REAL_CHARS], pst_real v)
{
    int prec;
    for (prec = 1; prec <= 17; prec++) { /* 17 digits always read back */
        snprintf(buf, OUT_REAL_CHARS, "%.*g", prec, (double)v);
        if ((pst_real)strtod(buf, NULL) == v) break;
    }
    {
        /* "%.1g" of 30 is "3e+01": below 1e6 print all the integer digits instead */
        const char *e = strchr(buf, 'e');
        if (e != NULL) {
            long exp10 = strtol(e + 1, NULL, 10);
            if (exp10 >= prec && exp10 < 6)
                snprintf(buf, OUT_REAL_CHARS, "%.*g", (int)exp10 + 1, (double)v);
        }
    }
}

const char *out_status_name(int status)
{
    switch (status) {
    case PST_OK: return "ok";
    case PST_E_UNREACHED: return "unreached";
    case PST_E_PRELOADED: return "preloaded";
    default: return "error";
    }
}

/* "%.4f"; values that would print as -0.0000 print as 0.0000 */
static void put_angle(FILE *out, double a)
{
    if (a < 0.0 && a > -0.00005) a = 0.0;
    fprintf(out, "%.4f", a);
}

static void metric_keys(int i, pst_dof *dof, double *flexion, double *torque)
{
    *dof = (pst_dof)(i / (PST_METRIC_FLEXIONS * PST_METRIC_TORQUES));
    *flexion = (double)pst_metric_flexion_deg[(i / PST_METRIC_TORQUES) % PST_METRIC_FLEXIONS];
    *torque = (double)pst_metric_torque_Nm[i % PST_METRIC_TORQUES];
}

void out_laxity(FILE *out, cli_format format, pst_side side, const pst_laxity_metrics *m)
{
    int i;
    if (format == CLI_CSV) fputs("dof,flexion_deg,torque_Nm,angle_deg,status\n", out);
    else fprintf(out, "{\"side\":\"%s\",\"metrics\":[", cli_side_name(side));
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        pst_dof dof;
        double flexion, torque;
        int ok = m->status[i] == PST_OK;
        metric_keys(i, &dof, &flexion, &torque);
        if (format == CLI_CSV) {
            fprintf(out, "%s,%g,%g,", pst_dof_name(dof), flexion, torque);
            if (ok) put_angle(out, (double)m->angle_deg[i]);
            fprintf(out, ",%s\n", out_status_name(m->status[i]));
        } else {
            fprintf(out, "%s{\"dof\":\"%s\",\"flexion_deg\":%g,\"torque_Nm\":%g,\"angle_deg\":",
                    i > 0 ? "," : "", pst_dof_name(dof), flexion, torque);
            if (ok) put_angle(out, (double)m->angle_deg[i]);
            else fputs("null", out);
            fprintf(out, ",\"status\":\"%s\"}", out_status_name(m->status[i]));
        }
    }
    if (format == CLI_JSON) fputs("]}\n", out);
}

void out_curve(FILE *out, cli_format format, pst_side side, pst_dof dof, double flexion_deg,
               unsigned n, const pst_real *torques, const pst_real *angles, const int *status)
{
    unsigned i;
    if (format == CLI_CSV) fputs("torque_Nm,angle_deg\n", out);
    else
        fprintf(out, "{\"side\":\"%s\",\"dof\":\"%s\",\"flexion_deg\":%g,\"points\":[",
                cli_side_name(side), pst_dof_name(dof), flexion_deg);
    for (i = 0; i < n; i++) {
        int ok = status[i] == PST_OK;
        if (format == CLI_CSV) {
            fprintf(out, "%g,", (double)torques[i]);
            if (ok) put_angle(out, (double)angles[i]);
            fputc('\n', out);
        } else {
            fprintf(out, "%s{\"torque_Nm\":%g,\"angle_deg\":", i > 0 ? "," : "",
                    (double)torques[i]);
            if (ok) put_angle(out, (double)angles[i]);
            else fputs("null", out);
            fprintf(out, ",\"status\":\"%s\"}", out_status_name(status[i]));
        }
    }
    if (format == CLI_JSON) fputs("]}\n", out);
}

void out_recruit(FILE *out, cli_format format, pst_side side, pst_dof dof, double flexion_deg,
                 double torque_Nm, double angle_deg, const pst_real forces[PST_SECTORS])
{
    int s;
    if (format == CLI_CSV) {
        fputs("sector,force_N\n", out);
        for (s = 0; s < PST_SECTORS; s++) fprintf(out, "%d,%.3f\n", s + 1, (double)forces[s]);
        return;
    }
    fprintf(out, "{\"side\":\"%s\",\"dof\":\"%s\",\"flexion_deg\":%g,\"torque_Nm\":%g,\"angle_deg\":",
            cli_side_name(side), pst_dof_name(dof), flexion_deg, torque_Nm);
    put_angle(out, angle_deg);
    fputs(",\"sectors\":[", out);
    for (s = 0; s < PST_SECTORS; s++)
        fprintf(out, "%s{\"sector\":%d,\"force_N\":%.3f}", s > 0 ? "," : "", s + 1,
                (double)forces[s]);
    fputs("]}\n", out);
}

void out_population(FILE *out, cli_format format, pst_side side, unsigned trials, uint64_t seed,
                    const pst_capsule_params *nominal,
                    const pop_metric_summary summary[PST_METRIC_COUNT])
{
    int i;
    if (format == CLI_CSV) {
        fputs("dof,flexion_deg,torque_Nm,mean_deg,sd_deg,n\n", out);
    } else {
        fprintf(out,
                "{\"trials\":%u,\"seed\":%llu,\"side\":\"%s\",\"sampling\":\"latin hypercube, "
                "normal truncated to the central 95%%\",\"stiffness_sd_Nmm\":%g,"
                "\"prestrain_sd\":%g,\"twist_deg\":%g,\"pcs\":\"0 (Table 4.2 population; shape variation: pst validate)\","
                "\"metrics\":[",
                trials, (unsigned long long)seed, cli_side_name(side), POP_STIFFNESS_SD,
                POP_PRESTRAIN_SD, (double)nominal->twist_deg);
    }
    for (i = 0; i < PST_METRIC_COUNT; i++) {
        const pop_metric_summary *s = &summary[i];
        pst_dof dof;
        double flexion, torque;
        metric_keys(i, &dof, &flexion, &torque);
        if (format == CLI_CSV) {
            fprintf(out, "%s,%g,%g,", pst_dof_name(dof), flexion, torque);
            if (s->n > 0) put_angle(out, s->mean_deg);
            fputc(',', out);
            if (s->n > 1) put_angle(out, s->sd_deg);
            fprintf(out, ",%u\n", s->n);
        } else {
            fprintf(out, "%s{\"dof\":\"%s\",\"flexion_deg\":%g,\"torque_Nm\":%g,\"mean_deg\":",
                    i > 0 ? "," : "", pst_dof_name(dof), flexion, torque);
            if (s->n > 0) put_angle(out, s->mean_deg);
            else fputs("null", out);
            fputs(",\"sd_deg\":", out);
            if (s->n > 1) put_angle(out, s->sd_deg);
            else fputs("null", out);
            fprintf(out, ",\"n\":%u,\"unreached\":%u,\"preloaded\":%u}", s->n, s->unreached,
                    s->preloaded);
        }
    }
    if (format == CLI_JSON) fputs("]}\n", out);
}

void out_trials(FILE *out, const pst_capsule_params *trials, unsigned n)
{
    char buf[OUT_REAL_CHARS];
    unsigned t;
    int s;
    fputs("trial", out);
    for (s = 0; s < PST_SECTORS; s++) fprintf(out, ",k%d", s + 1);
    for (s = 0; s < PST_SECTORS; s++) fprintf(out, ",p%d", s + 1);
    fputc('\n', out);
    for (t = 0; t < n; t++) {
        fprintf(out, "%u", t + 1);
        for (s = 0; s < PST_SECTORS; s++) {
            out_shortest(buf, trials[t].stiffness[s]);
            fprintf(out, ",%s", buf);
        }
        for (s = 0; s < PST_SECTORS; s++) {
            out_shortest(buf, trials[t].prestrain[s]);
            fprintf(out, ",%s", buf);
        }
        fputc('\n', out);
    }
}
