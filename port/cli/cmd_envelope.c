/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * cmd_envelope.c - the dislocation-envelope commands:
 *   pst envelope [--params FILE] [--implant FILE] [--side right|left]
 *                [--threshold NM] [--format text|json] [--svg FILE]
 *   pst whatif   [--params FILE] [--implant FILE] [--side right|left] [--format text|json]
 *   pst implant  [--implant FILE]        print the implant file (defaults or FILE, checked)
 * Same rules as pst_main.c: "pst: " errors, exit 2 usage / 1 data, nothing on
 * stdout unless the whole result was computed.
 */
#include "cmd_envelope.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "implant_file.h"
#include "params.h"
#include "pst.h"

/* pst_whatif_eval's scratch: two capsules, kept off the stack */

/* the map's grid values of a valid index (the loops below stay inside the grid) */
static double grid_f(int i)
{
    pst_real v = PST_R(0.0);
    return pst_map_flexion_deg(i, &v) == PST_OK ? (double)v : 0.0;
}
static double grid_a(int j)
{
    pst_real v = PST_R(0.0);
    return pst_map_adduction_deg(j, &v) == PST_OK ? (double)v : 0.0;
}
static pst_whatif_work whatif_work;

void envelope_usage(FILE *out)
{
    fprintf(out,
            "  envelope    dislocation envelope: the Chapter-3 anterior (extension 0 -> -30,\n"
            "              1 deg ER per deg) and posterior (flexion 90 -> 120, 0.5 deg adduction\n"
            "              and 1 deg IR per deg) manoeuvres followed to %d deg: where the combined\n"
            "              capsule torque reaches 10 N*m, where the neck impinges, the margin\n"
            "              (positive = capsule taut first); and the map: IR/ER at which the\n"
            "              capsule reaches --threshold (default 5 N*m) and the impingement limits\n"
            "              for flexion -30..120 x adduction -20..20 (10 deg steps)\n"
            "              [--params FILE] [--implant FILE] [--side right|left]\n"
            "              [--threshold NM] [--format text|json] [--svg FILE]\n"
            "  whatif      rank alternatives (cup +-5/+-10 deg, heads, liners, offset, capsule\n"
            "              repair/release) by the worst of the two manoeuvre margins\n"
            "              [--params FILE] [--implant FILE] [--side right|left] [--format text|json]\n"
            "  implant     print the default implant file (with --implant FILE: that file, checked)\n"
            "implant file (--implant FILE): CSV name,value like the params file. Keys:\n"
            "  cup_inclination_deg [20,70] cup_anteversion_deg [-30,60] (radiographic, Murray)\n"
            "  stem_anteversion_deg [-30,60] neck_shaft_deg [110,150] head_diameter_mm [22,48]\n"
            "  neck_diameter_mm [6,20] liner standard|lipped|dual_mobility lip_height_mm [0,8]\n"
            "  lip_position_deg [0,360] (0 sup, 90 post, 180 inf, 270 ant) outer_diameter_mm\n"
            "  [36,70] head_offset_mm [-10,10] bone_limits 0|1 bone_flexion_max_deg [0,180]\n"
            "  bone_extension_max_deg [0,90] bone_ir_max_deg [0,180] bone_er_max_deg [0,180]\n",
            PST_PATH_SPAN_DEG);
}

/* ------------------------------------------------------------- options ---- */

enum { O_PARAMS, O_IMPLANT, O_SIDE, O_FORMAT, O_SVG, O_THRESHOLD, O_COUNT };
static const char *const oname[O_COUNT] = {"params", "implant", "side", "format", "svg", "threshold"};
#define OB(o) (1u << (o))

static int parse(const char *cmd, int argc, char **argv, unsigned allowed, const char *v[O_COUNT])
{
    return cli_parse_options(cmd, argc, argv, oname, O_COUNT, allowed, v, envelope_usage);
}

typedef struct setup {
    prm_set set;
    pst_implant im;
    pst_side side;
    int json;
    pst_capsule cap; /* the calibrated capsule on the implant */
} setup;

/* exit status, or -1 to go on */
static int load(const char *cmd, const char *v[O_COUNT], setup *s)
{
    pst_capsule cal;
    int rc;
    s->side = PST_SIDE_RIGHT;
    s->json = 0;
    if (v[O_SIDE] != NULL && cli_parse_side(v[O_SIDE], &s->side) != 0) {
        cli_error("%s: --side must be right or left, not \"%s\"", cmd, v[O_SIDE]);
        return CLI_EXIT_USAGE;
    }
    if (cli_parse_text_json(cmd, v[O_FORMAT], &s->json) != 0) return CLI_EXIT_USAGE;
    if (v[O_SVG] != NULL && v[O_SVG][0] == '\0') {
        cli_error("%s: --svg needs a file name", cmd);
        return CLI_EXIT_USAGE;
    }
    if (v[O_PARAMS] != NULL) {
        if (prm_read_file(v[O_PARAMS], &s->set) != 0) return CLI_EXIT_DATA;
    } else {
        prm_defaults(&s->set);
    }
    if (v[O_IMPLANT] != NULL) {
        if (imp_read_file(v[O_IMPLANT], &s->im) != 0) return CLI_EXIT_DATA;
    } else {
        pst_implant_nominal(&s->im);
    }
    if ((rc = pst_capsule_init(&cal, &s->set.params, &s->set.geometry, s->side)) != PST_OK) {
        cli_error("capsule: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if ((rc = pst_implant_capsule(&cal, &s->im, &s->cap)) != PST_OK) {
        cli_error("capsule on the implant: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    return -1;
}

/* ------------------------------------------------------------- printing ---- */

static const char *const man_name[2] = {"anterior", "posterior"};
static const char *const feature_name[3] = {"rim", "lip", "bone"};
static const char *const kind_name[4] = {"exact", "at_least", "at_most", "none"};
static const char *const prot_name[3] = {"protected", "unprotected", "clear"};

static const char *status_word(int st)
{
    switch (st) {
    case PST_OK: return "ok";
    case PST_E_UNREACHED: return "unreached";
    case PST_E_PRELOADED: return "preloaded";
    case PST_E_IMPINGED: return "impinged_at_start";
    default: return "error";
    }
}

/* The decision of one manoeuvre (docs/guide.md, section 6; the map's
 * pst_protection rule): 1 protected (the capsule taut first), 0 at risk
 * (impingement first, or the capsule never reaches the dislocation torque),
 * -1 no decision (neither event within the path). */
int envelope_decision(const pst_manoeuvre_result *r)
{
    if (r->margin_kind == PST_MARGIN_NONE) return -1;
    if (r->margin_kind == PST_MARGIN_AT_LEAST) return 1;
    if (r->margin_kind == PST_MARGIN_EXACT && r->margin_deg > PST_R(0.0)) return 1;
    return 0;
}

static const char *decision_word(int d) { return d > 0 ? "protected" : d == 0 ? "at risk" : "no decision"; }

/* Both protected: inside the envelope; any at risk: at risk; else no decision. */
static int overall_decision(const pst_manoeuvre_result r[2])
{
    int a = envelope_decision(&r[0]), p = envelope_decision(&r[1]);
    if (a == 0 || p == 0) return 0;
    return a > 0 && p > 0 ? 1 : -1;
}

static void json_decision(FILE *o, const pst_manoeuvre_result r[2])
{
    int k, n = 0, d = overall_decision(r);
    fprintf(o, ",\n \"decision\": {\"overall\": \"%s\", \"inside_envelope\": %s, \"anterior\": \"%s\", "
               "\"posterior\": \"%s\", \"at_risk\": [",
            d > 0 ? "inside the envelope" : decision_word(d), d > 0 ? "true" : "false",
            decision_word(envelope_decision(&r[0])), decision_word(envelope_decision(&r[1])));
    for (k = 0; k < 2; k++)
        if (envelope_decision(&r[k]) == 0) fprintf(o, "%s\"%s\"", n++ ? ", " : "", k ? "posterior" : "anterior");
    fputs("]}", o);
}

static void text_decision(FILE *o, const pst_manoeuvre_result r[2])
{
    int k, d = overall_decision(r);
    fprintf(o, "decision: %s", d > 0 ? "INSIDE THE ENVELOPE (capsule taut before impingement in both "
                                       "manoeuvres)" : d == 0 ? "AT RISK" : "NO DECISION");
    for (k = 0; k < 2; k++) {
        const char *name = k ? "posterior" : "anterior";
        int m = envelope_decision(&r[k]);
        if (r[k].margin_kind == PST_MARGIN_NONE)
            fprintf(o, "; %s: neither event within %d deg", name, PST_PATH_SPAN_DEG);
        else if (m == 0 && r[k].margin_kind == PST_MARGIN_AT_MOST)
            fprintf(o, "; %s at risk: the capsule never holds 10 N*m before impingement", name);
        else
            fprintf(o, "; %s %s, margin %s%+.1f deg", name, decision_word(m),
                    r[k].margin_kind == PST_MARGIN_AT_LEAST ? ">=" : "", (double)r[k].margin_deg);
    }
    fputc('\n', o);
}

/* a number or JSON null */
static void jnum(FILE *o, int present, double v)
{
    if (present) fprintf(o, "%.4f", v);
    else fputs("null", o);
}

static void json_manoeuvre(FILE *o, const pst_manoeuvre_result *r)
{
    int s, cap = r->capsule_status != PST_E_UNREACHED, imp = r->impingement_status != PST_E_UNREACHED;
    fputs("{\"capsule_limit_deg\": ", o);
    jnum(o, cap, (double)r->capsule_limit_deg);
    fprintf(o, ", \"capsule_status\": \"%s\", \"impingement_deg\": ", status_word(r->capsule_status));
    jnum(o, imp, (double)r->impingement_deg);
    fprintf(o, ", \"impingement_status\": \"%s\", \"margin_deg\": ", status_word(r->impingement_status));
    jnum(o, r->margin_kind != PST_MARGIN_NONE, (double)r->margin_deg);
    fprintf(o, ", \"margin_kind\": \"%s\", \"torque_at_impingement_Nm\": ", kind_name[r->margin_kind]);
    jnum(o, imp, (double)r->torque_at_impingement_Nm);
    fputs(", \"torques_at_impingement_Nm\": ", o);
    if (imp)
        fprintf(o, "{\"flexion\": %.4f, \"adduction\": %.4f, \"internal_rotation\": %.4f}",
                (double)r->torques_at_impingement_Nm[0], (double)r->torques_at_impingement_Nm[1],
                (double)r->torques_at_impingement_Nm[2]);
    else
        fputs("null", o);
    fputs(", \"sector_forces_at_impingement_N\": ", o);
    if (imp) {
        fputc('[', o);
        for (s = 0; s < PST_SECTORS; s++)
            fprintf(o, "%s%.3f", s ? ", " : "", (double)r->sector_forces_N[s]);
        fputc(']', o);
    } else {
        fputs("null", o);
    }
    fprintf(o, ", \"impingement_feature\": ");
    if (imp) fprintf(o, "\"%s\"", feature_name[r->feature]);
    else fputs("null", o);
    fprintf(o, ", \"torque_at_profile_end_Nm\": %.4f}", (double)r->torque_at_profile_end_Nm);
}

/* sectors carrying the load: those above 10% of the total, largest first */
static void text_sectors(FILE *o, const pst_real f[PST_SECTORS])
{
    double total = 0;
    int s, used[PST_SECTORS] = {0}, k, printed = 0;
    for (s = 0; s < PST_SECTORS; s++) total += (double)f[s];
    if (total <= 0) {
        fputs("none", o);
        return;
    }
    for (k = 0; k < PST_SECTORS; k++) {
        int best = -1;
        for (s = 0; s < PST_SECTORS; s++)
            if (!used[s] && (best < 0 || f[s] > f[best])) best = s;
        used[best] = 1;
        if ((double)f[best] < 0.1 * total) break;
        fprintf(o, "%ss%d %.0f N", printed++ ? ", " : "", best + 1, (double)f[best]);
    }
}

static void text_manoeuvre(FILE *o, const char *name, const pst_manoeuvre_result *r)
{
    fprintf(o, "%-9s  capsule 10 N*m at ", name);
    if (r->capsule_status == PST_E_UNREACHED) fprintf(o, "  >%d", PST_PATH_SPAN_DEG);
    else fprintf(o, "%5.1f", (double)r->capsule_limit_deg);
    fputs(" deg   impingement at ", o);
    if (r->impingement_status == PST_E_UNREACHED) fprintf(o, "  >%d", PST_PATH_SPAN_DEG);
    else fprintf(o, "%5.1f", (double)r->impingement_deg);
    fputs(" deg   margin ", o);
    if (r->margin_kind == PST_MARGIN_NONE) fputs("  n/a", o);
    else fprintf(o, "%s%+.1f", r->margin_kind == PST_MARGIN_AT_LEAST ? ">=" :
                 r->margin_kind == PST_MARGIN_AT_MOST ? "<=" : "", (double)r->margin_deg);
    fprintf(o, " deg  (%s)\n", r->margin_kind == PST_MARGIN_NONE ? "neither event"
                               : r->margin_deg > 0 ? "capsule taut first" : "impingement first");
    if (r->impingement_status != PST_E_UNREACHED) {
        fprintf(o, "           at impingement (%s): combined %.2f N*m (F-E %.2f, Ad-Ab %.2f, I-E %.2f); "
                "sectors ", feature_name[r->feature], (double)r->torque_at_impingement_Nm,
                (double)r->torques_at_impingement_Nm[0], (double)r->torques_at_impingement_Nm[1],
                (double)r->torques_at_impingement_Nm[2]);
        text_sectors(o, r->sector_forces_N);
        fputc('\n', o);
    }
    fprintf(o, "           combined torque at the %d deg end of the Chapter-3 profile: %.2f N*m\n",
            PST_PATH_PROFILE_DEG, (double)r->torque_at_profile_end_Nm);
}

static void text_implant(FILE *o, const setup *s)
{
    pst_half_angles h;
    fprintf(o, "implant: %s, head %g mm", imp_liner_name(s->im.liner), (double)s->im.head_diameter_mm);
    if (s->im.liner == PST_LINER_DUAL_MOBILITY) fprintf(o, " in a %g mm liner", (double)s->im.outer_diameter_mm);
    if (s->im.liner == PST_LINER_LIPPED)
        fprintf(o, ", lip %g mm at azimuth %g deg", (double)s->im.lip_height_mm, (double)s->im.lip_position_deg);
    fprintf(o, ", neck %g mm; cup RI %g RA %g deg (radiographic); stem anteversion %g, neck-shaft %g deg; "
            "offset %+g mm; %s hip\n", (double)s->im.neck_diameter_mm,
            (double)s->im.cup_inclination_deg, (double)s->im.cup_anteversion_deg,
            (double)s->im.stem_anteversion_deg, (double)s->im.neck_shaft_deg,
            (double)s->im.head_offset_mm, cli_side_name(s->side));
    if (pst_implant_half_angles(&s->im, &h) == PST_OK) {
        fprintf(o, "oscillation half-angle %.1f deg (arc %.1f)", (double)h.rim_deg, (double)h.arc_deg);
        if (s->im.liner == PST_LINER_LIPPED) fprintf(o, ", %.1f at the lip", (double)h.lip_deg);
        if (s->im.liner == PST_LINER_DUAL_MOBILITY) fprintf(o, ", inner articulation %.1f", (double)h.inner_deg);
        fputc('\n', o);
    }
}

/* ------------------------------------------------------------------ svg ---- */

#define SX0 70.0
#define SX1 690.0
#define SY0 40.0
#define SY1 440.0
#define FMIN (-60.0)
#define FMAX 150.0
#define RMIN (-120.0)
#define RMAX 120.0
static double sx(double f) { return SX0 + (f - FMIN) / (FMAX - FMIN) * (SX1 - SX0); }
static double sy(double r) { return SY1 - (r - RMIN) / (RMAX - RMIN) * (SY1 - SY0); }

/* boundary polyline of one map quantity at adduction index j; dir sign +1 IR, -1 ER */
static void svg_line(FILE *o, const pst_envelope_map *m, int j, int dir, int imp, const char *style)
{
    int i, open = 0;
    for (i = 0; i < PST_MAP_FLEXIONS; i++) {
        const pst_map_dir *d = &m->cell[i][j][dir];
        int ok = imp ? d->impingement_status != PST_E_UNREACHED : d->capsule_status != PST_E_UNREACHED;
        double v = (double)(imp ? d->impingement_deg : d->capsule_deg) * (dir == 0 ? 1.0 : -1.0);
        if (!ok) {
            if (open) fprintf(o, "\"/>\n");
            open = 0;
            continue;
        }
        if (!open) fprintf(o, "<polyline fill=\"none\" %s points=\"", style);
        fprintf(o, "%.1f,%.1f ", sx(grid_f(i)), sy(v));
        open = 1;
    }
    if (open) fprintf(o, "\"/>\n");
}

/* The decision as the picture's caption (the text output's rule). */
static void svg_caption(FILE *o, const pst_manoeuvre_result r[2])
{
    int k, d = overall_decision(r);
    fprintf(o, "<text x=\"450\" y=\"512\" text-anchor=\"middle\" font-size=\"14\" font-weight=\"bold\" "
               "fill=\"%s\">Decision: %s", d > 0 ? "#2e7d32" : d == 0 ? "#c62828" : "black",
            d > 0 ? "inside the envelope" : d == 0 ? "AT RISK" : "no decision");
    for (k = 0; k < 2; k++) {
        if (r[k].margin_kind == PST_MARGIN_NONE) fprintf(o, "; %s: neither event", man_name[k]);
        else fprintf(o, "; %s %s (margin %s%+.1f deg)", man_name[k], decision_word(envelope_decision(&r[k])),
                     r[k].margin_kind == PST_MARGIN_AT_LEAST ? ">=" : r[k].margin_kind == PST_MARGIN_AT_MOST ? "<=" : "",
                     (double)r[k].margin_deg);
    }
    fputs("</text>\n", o);
}

/* m: the map at the threshold (shading, dashed capsule line); m10: the map at
 * the path markers' 10 N*m (the solid capsule line; m itself when the
 * threshold is 10 N*m), so the line the markers sit on is drawn at their torque. */
static int write_svg(const char *path, const setup *s, const pst_manoeuvre_result r[2],
                     const pst_envelope_map *m, const pst_envelope_map *m10)
{
    FILE *o = cli_output_open("envelope", path);
    int i, dir, j0 = (0 - PST_MAP_ADDUCTION_MIN) / PST_MAP_ADDUCTION_STEP, k;
    double f;
    char dashed[160] = "";
    if (m10 != m)
        snprintf(dashed, sizeof dashed, "<line x1=\"0\" y1=\"228\" x2=\"24\" y2=\"228\" stroke=\"#1f5fbf\" "
                 "stroke-dasharray=\"2 2\"/><text x=\"30\" y=\"232\">capsule at %g N*m (map)</text>\n",
                 (double)m->threshold_Nm);
    if (o == NULL) return -1;
    fprintf(o, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"900\" height=\"520\" "
               "viewBox=\"0 0 900 520\" font-family=\"sans-serif\" font-size=\"12\">\n"
               "<rect width=\"900\" height=\"520\" fill=\"white\"/>\n"
               "<text x=\"380\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">Dislocation envelope, "
               "%s hip, %s %g mm, cup %g/%g deg (threshold %g N*m, adduction 0)</text>\n",
            cli_side_name(s->side), imp_liner_name(s->im.liner),
            (double)(s->im.liner == PST_LINER_DUAL_MOBILITY ? s->im.outer_diameter_mm : s->im.head_diameter_mm),
            (double)s->im.cup_inclination_deg, (double)s->im.cup_anteversion_deg, (double)m->threshold_Nm);
    /* unprotected cells shaded between the impingement and the capsule boundaries */
    for (i = 0; i < PST_MAP_FLEXIONS; i++)
        for (dir = 0; dir < 2; dir++) {
            const pst_map_dir *d = &m->cell[i][j0][dir];
            double a, b, sg = dir == 0 ? 1.0 : -1.0;
            if (d->protection != PST_UNPROTECTED) continue;
            a = d->impingement_status == PST_E_UNREACHED ? (double)PST_LAXITY_MAX_DEG : (double)d->impingement_deg;
            b = d->capsule_status == PST_E_UNREACHED ? (double)PST_LAXITY_MAX_DEG : (double)d->capsule_deg;
            if (b > (double)PST_LAXITY_MAX_DEG) b = (double)PST_LAXITY_MAX_DEG;
            f = grid_f(i);
            fprintf(o, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"#f4a6a6\" "
                       "fill-opacity=\"0.6\"/>\n", sx(f - 5), sy(sg > 0 ? b : -a),
                    sx(f + 5) - sx(f - 5), fabs(sy(sg * a) - sy(sg * b)));
        }
    /* axes and grid */
    for (k = -120; k <= 120; k += 30)
        fprintf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                   "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%d</text>\n",
                SX0, sy(k), SX1, sy(k), SX0 - 6, sy(k) + 4, k);
    for (k = -60; k <= 150; k += 30)
        fprintf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                   "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%d</text>\n",
                sx(k), SY0, sx(k), SY1, sx(k), SY1 + 16, k);
    fprintf(o, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n",
            SX0, SY0, SX1 - SX0, SY1 - SY0);
    fprintf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#888\"/>\n", SX0, sy(0), SX1, sy(0));
    fprintf(o, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">flexion (deg; negative = extension)</text>\n",
            (SX0 + SX1) / 2, SY1 + 36);
    fprintf(o, "<text transform=\"translate(22,%.1f) rotate(-90)\" text-anchor=\"middle\">rotation (deg; "
               "+ internal, - external)</text>\n", (SY0 + SY1) / 2);
    /* boundaries */
    for (dir = 0; dir < 2; dir++) {
        svg_line(o, m10, j0, dir, 0, "stroke=\"#1f5fbf\" stroke-width=\"2.5\"");
        if (m10 != m) svg_line(o, m, j0, dir, 0, "stroke=\"#1f5fbf\" stroke-width=\"1\" stroke-dasharray=\"2 2\"");
        svg_line(o, m, j0, dir, 1, "stroke=\"#c62828\" stroke-width=\"2.5\"");
        svg_line(o, m, PST_MAP_ADDUCTIONS - 1, dir, 1, "stroke=\"#c62828\" stroke-width=\"1\" stroke-dasharray=\"4 3\"");
    }
    /* manoeuvre paths (flexion, rotation), solid to the 30 deg profile end, dashed beyond */
    for (k = 0; k < 2; k++) {
        pst_pose p0, p1, p2;
        const char *col = k == 0 ? "#2e7d32" : "#6a1b9a";
        if (pst_manoeuvre_pose((pst_manoeuvre)k, PST_R(0.0), &p0) != PST_OK ||
            pst_manoeuvre_pose((pst_manoeuvre)k, (pst_real)PST_PATH_PROFILE_DEG, &p1) != PST_OK ||
            pst_manoeuvre_pose((pst_manoeuvre)k, (pst_real)PST_PATH_SPAN_DEG, &p2) != PST_OK)
            continue;
        fprintf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"3\"/>\n",
                sx((double)p0.flexion_deg), sy((double)p0.internal_rotation_deg),
                sx((double)p1.flexion_deg), sy((double)p1.internal_rotation_deg), col);
        fprintf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"1.5\" "
                   "stroke-dasharray=\"5 4\"/>\n",
                sx((double)p1.flexion_deg), sy((double)p1.internal_rotation_deg),
                sx((double)p2.flexion_deg), sy((double)p2.internal_rotation_deg), col);
        if (r[k].capsule_status != PST_E_UNREACHED &&
            pst_manoeuvre_pose((pst_manoeuvre)k, r[k].capsule_limit_deg, &p1) == PST_OK)
            fprintf(o, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"6\" fill=\"#1f5fbf\" stroke=\"black\"/>\n",
                    sx((double)p1.flexion_deg), sy((double)p1.internal_rotation_deg));
        if (r[k].impingement_status != PST_E_UNREACHED &&
            pst_manoeuvre_pose((pst_manoeuvre)k, r[k].impingement_deg, &p1) == PST_OK)
            fprintf(o, "<rect x=\"%.1f\" y=\"%.1f\" width=\"11\" height=\"11\" fill=\"#c62828\" stroke=\"black\"/>\n",
                    sx((double)p1.flexion_deg) - 5.5, sy((double)p1.internal_rotation_deg) - 5.5);
        /* the posterior label ends left of its path's end: never over the legend */
        fprintf(o, "<text x=\"%.1f\" y=\"%.1f\" fill=\"%s\" text-anchor=\"%s\">%s: margin %+.1f deg</text>\n",
                sx((double)p2.flexion_deg) + (k == 0 ? 4 : -8), sy((double)p2.internal_rotation_deg) + (k == 0 ? 16 : -8),
                col, k == 0 ? "start" : "end", man_name[k], (double)r[k].margin_deg);
    }
    svg_caption(o, r);
    /* legend */
    fprintf(o,
            "<g transform=\"translate(705,60)\">\n"
            "<line x1=\"0\" y1=\"0\" x2=\"24\" y2=\"0\" stroke=\"#1f5fbf\" stroke-width=\"2.5\"/><text x=\"30\" y=\"4\">capsule at %g N*m%s</text>\n"
            "<line x1=\"0\" y1=\"22\" x2=\"24\" y2=\"22\" stroke=\"#c62828\" stroke-width=\"2.5\"/><text x=\"30\" y=\"26\">impingement</text>\n"
            "<line x1=\"0\" y1=\"44\" x2=\"24\" y2=\"44\" stroke=\"#c62828\" stroke-dasharray=\"4 3\"/><text x=\"30\" y=\"48\">impingement, add. +20</text>\n"
            "<rect x=\"0\" y=\"58\" width=\"24\" height=\"12\" fill=\"#f4a6a6\"/><text x=\"30\" y=\"68\">unprotected</text>\n"
            "<line x1=\"0\" y1=\"88\" x2=\"24\" y2=\"88\" stroke=\"#2e7d32\" stroke-width=\"3\"/><text x=\"30\" y=\"92\">anterior path</text>\n"
            "<line x1=\"0\" y1=\"110\" x2=\"24\" y2=\"110\" stroke=\"#6a1b9a\" stroke-width=\"3\"/><text x=\"30\" y=\"114\">posterior path</text>\n"
            "<text x=\"0\" y=\"132\" font-size=\"10\">(also adducts 0.5 deg/deg)</text>\n"
            "<circle cx=\"12\" cy=\"150\" r=\"6\" fill=\"#1f5fbf\" stroke=\"black\"/><text x=\"30\" y=\"154\">10 N*m on path</text>\n"
            "<rect x=\"6\" y=\"166\" width=\"11\" height=\"11\" fill=\"#c62828\" stroke=\"black\"/><text x=\"30\" y=\"176\">impingement on path</text>\n"
            "<text x=\"0\" y=\"200\" font-size=\"10\">dashed paths: beyond the</text>\n"
            "<text x=\"0\" y=\"212\" font-size=\"10\">Chapter-3 30 deg end</text>\n"
            "%s</g>\n</svg>\n",
            (double)m10->threshold_Nm, m10 != m ? " (markers)" : "", dashed);
    return cli_output_close("envelope", o, path);
}

/* ------------------------------------------------------------- commands ---- */

int cmd_envelope(int argc, char **argv)
{
    const char *v[O_COUNT];
    static setup s;
    static pst_envelope_map map, map10;
    pst_manoeuvre_result r[2];
    pst_real threshold = PST_MAP_THRESHOLD_NM;
    int rc, k, i, j, d, unprot = 0, total = 0;
    if ((rc = parse("envelope", argc, argv,
                    OB(O_PARAMS) | OB(O_IMPLANT) | OB(O_SIDE) | OB(O_FORMAT) | OB(O_SVG) | OB(O_THRESHOLD),
                    v)) >= 0)
        return rc;
    if (v[O_THRESHOLD] != NULL) {
        double t;
        if (cli_parse_double(v[O_THRESHOLD], &t) != CLI_NUM_OK || !(t > 0.0) ||
            !(t <= (double)PST_TORQUE_MAX_NM)) {
            cli_error("envelope: --threshold must be a number in (0, %g] N*m, not \"%s\"",
                      (double)PST_TORQUE_MAX_NM, v[O_THRESHOLD]);
            return CLI_EXIT_USAGE;
        }
        threshold = (pst_real)t;
    }
    if ((rc = load("envelope", v, &s)) >= 0) return rc;
    for (k = 0; k < 2; k++)
        if ((rc = pst_manoeuvre_eval(&s.cap, &s.im, (pst_manoeuvre)k, &r[k])) != PST_OK) {
            cli_error("envelope: %s manoeuvre: %s", man_name[k], pst_strerror(rc));
            return CLI_EXIT_DATA;
        }
    if ((rc = pst_envelope_map_eval(&s.cap, &s.im, threshold, &map)) != PST_OK) {
        cli_error("envelope: map: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if (v[O_SVG] != NULL && threshold != PST_DISLOCATION_TORQUE_NM &&
        (rc = pst_envelope_map_eval(&s.cap, &s.im, PST_DISLOCATION_TORQUE_NM, &map10)) != PST_OK) {
        cli_error("envelope: map at %g N*m: %s", (double)PST_DISLOCATION_TORQUE_NM, pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if (v[O_SVG] != NULL &&
        write_svg(v[O_SVG], &s, r, &map, threshold != PST_DISLOCATION_TORQUE_NM ? &map10 : &map) != 0)
        return CLI_EXIT_DATA;
    for (i = 0; i < PST_MAP_FLEXIONS; i++)
        for (j = 0; j < PST_MAP_ADDUCTIONS; j++)
            for (d = 0; d < 2; d++) {
                total++;
                if (map.cell[i][j][d].protection == PST_UNPROTECTED) unprot++;
            }
    if (s.json) {
        FILE *o = stdout;
        fprintf(o, "{\"side\": \"%s\", \"scalar\": \"%s\", \"implant_liner\": \"%s\", "
                   "\"dislocation_torque_Nm\": %g, \"path_span_deg\": %d,\n",
                cli_side_name(s.side), PST_REAL_NAME, imp_liner_name(s.im.liner),
                (double)PST_DISLOCATION_TORQUE_NM, PST_PATH_SPAN_DEG);
        fputs(" \"anterior\": ", o);
        json_manoeuvre(o, &r[0]);
        fputs(",\n \"posterior\": ", o);
        json_manoeuvre(o, &r[1]);
        json_decision(o, r);
        fprintf(o, ",\n \"map\": {\"threshold_Nm\": %g, \"worst_margin_deg\": %.4f, \"unprotected\": %d, "
                   "\"directions\": %d, \"cells\": [\n", (double)map.threshold_Nm,
                (double)map.worst_margin_deg, unprot, total);
        for (i = 0; i < PST_MAP_FLEXIONS; i++)
            for (j = 0; j < PST_MAP_ADDUCTIONS; j++)
                for (d = 0; d < 2; d++) {
                    const pst_map_dir *c = &map.cell[i][j][d];
                    fprintf(o, "  {\"flexion_deg\": %g, \"adduction_deg\": %g, \"direction\": \"%s\", "
                               "\"capsule_deg\": ", grid_f(i),
                            grid_a(j), d ? "er" : "ir");
                    jnum(o, c->capsule_status != PST_E_UNREACHED, (double)c->capsule_deg);
                    fprintf(o, ", \"capsule_status\": \"%s\", \"impingement_deg\": ", status_word(c->capsule_status));
                    jnum(o, c->impingement_status != PST_E_UNREACHED, (double)c->impingement_deg);
                    fprintf(o, ", \"impingement_status\": \"%s\", \"margin_deg\": ", status_word(c->impingement_status));
                    jnum(o, c->margin_kind != PST_MARGIN_NONE, (double)c->margin_deg);
                    fprintf(o, ", \"margin_kind\": \"%s\", \"protection\": \"%s\"}%s\n", kind_name[c->margin_kind],
                            prot_name[c->protection],
                            (i == PST_MAP_FLEXIONS - 1 && j == PST_MAP_ADDUCTIONS - 1 && d == 1) ? "" : ",");
                }
        fputs(" ]}}\n", o);
    } else {
        FILE *o = stdout;
        int j0 = (0 - PST_MAP_ADDUCTION_MIN) / PST_MAP_ADDUCTION_STEP;
        text_implant(o, &s);
        fprintf(o, "\nmanoeuvres (path degrees from the start; followed to %d deg, the Chapter-3 profiles end at %d):\n",
                PST_PATH_SPAN_DEG, PST_PATH_PROFILE_DEG);
        text_manoeuvre(o, "anterior", &r[0]);
        text_manoeuvre(o, "posterior", &r[1]);
        text_decision(o, r);
        fprintf(o, "\nmap at adduction 0 (deg from neutral rotation; capsule = %g N*m restoring I-E torque):\n"
                   "flexion   IR capsule  IR impinge  IR class     ER capsule  ER impinge  ER class\n",
                (double)map.threshold_Nm);
        for (i = 0; i < PST_MAP_FLEXIONS; i++) {
            fprintf(o, "%6g  ", grid_f(i));
            for (d = 0; d < 2; d++) {
                const pst_map_dir *c = &map.cell[i][j0][d];
                if (c->capsule_status == PST_E_UNREACHED) fprintf(o, "%11s", ">120");
                else fprintf(o, "%11.1f", (double)c->capsule_deg);
                if (c->impingement_status == PST_E_UNREACHED) fprintf(o, " %11s", ">120");
                else fprintf(o, " %11.1f", (double)c->impingement_deg);
                fprintf(o, "  %-12s", prot_name[c->protection]);
            }
            fputc('\n', o);
        }
        fprintf(o, "unprotected directions over the whole grid (adduction -20..20): %d of %d; "
                   "worst map margin %.1f deg\n", unprot, total, (double)map.worst_margin_deg);
    }
    return CLI_EXIT_OK;
}

void envelope_describe_alt(char *buf, size_t n, const pst_alternative *a, const pst_implant *im)
{
    switch (a->kind) {
    case PST_ALT_BASELINE: snprintf(buf, n, "plan as given"); break;
    case PST_ALT_CUP_ANTEVERSION: snprintf(buf, n, "cup anteversion %+g deg", (double)a->value); break;
    case PST_ALT_CUP_INCLINATION: snprintf(buf, n, "cup inclination %+g deg", (double)a->value); break;
    case PST_ALT_STEM_ANTEVERSION: snprintf(buf, n, "stem anteversion %+g deg", (double)a->value); break;
    case PST_ALT_HEAD_DIAMETER:
        snprintf(buf, n, "%s %g mm", im->liner == PST_LINER_DUAL_MOBILITY ? "liner outer" : "head",
                 (double)a->value);
        break;
    case PST_ALT_STANDARD: snprintf(buf, n, "standard liner, same bearing size"); break;
    case PST_ALT_LIPPED: snprintf(buf, n, "lipped liner %g mm at %g deg", (double)a->value, (double)a->value2); break;
    case PST_ALT_DUAL_MOBILITY: snprintf(buf, n, "dual mobility %g/%g mm", (double)a->value2, (double)a->value); break;
    case PST_ALT_OFFSET: snprintf(buf, n, "head offset %+g mm", (double)a->value); break;
    case PST_ALT_REPAIR: snprintf(buf, n, "repair sectors %s", a->sectors == 0x30 ? "5-6 (posterior)" : a->sectors == 0x03 ? "1-2 (anterior)" : "(mask)"); break;
    case PST_ALT_RELEASE: snprintf(buf, n, "release sectors %s to %g%%", a->sectors == 0x30 ? "5-6" : a->sectors == 0x03 ? "1-2" : "(mask)", 100.0 * (double)a->value); break;
    default: snprintf(buf, n, "?"); break;
    }
}

static void reason(char *buf, size_t n, const pst_whatif_result *r)
{
    const pst_manoeuvre_result *m = &r->manoeuvre[r->worst];
    double di = (double)r->d_impingement_deg, dc = (double)r->d_capsule_deg;
    const char *drv;
    if (fabs(di) < 0.05 && fabs(dc) < 0.05) drv = "no change on the limiting manoeuvre";
    else if (fabs(di) >= fabs(dc)) drv = di > 0 ? "impingement later" : "impingement earlier";
    else drv = dc < 0 ? "capsule taut sooner" : "capsule taut later";
    snprintf(buf, n, "%s limits (%s); vs plan: impingement %+.1f deg, capsule %+.1f deg: %s",
             man_name[r->worst], m->margin_deg > 0 ? "capsule first" : "impingement first", di, dc, drv);
}

int cmd_whatif(int argc, char **argv)
{
    const char *v[O_COUNT];
    static setup s;
    pst_alternative alts[PST_WHATIF_DEFAULT_MAX];
    static pst_whatif_result res[PST_WHATIF_DEFAULT_MAX];
    unsigned order[PST_WHATIF_DEFAULT_MAX], n, k;
    char desc[96], why[200];
    int rc;
    if ((rc = parse("whatif", argc, argv, OB(O_PARAMS) | OB(O_IMPLANT) | OB(O_SIDE) | OB(O_FORMAT), v)) >= 0)
        return rc;
    if ((rc = load("whatif", v, &s)) >= 0) return rc;
    if ((rc = pst_whatif_default_set(&s.im, alts, PST_WHATIF_DEFAULT_MAX, &n)) != PST_OK ||
        (rc = pst_whatif_eval(&s.set.params, &s.set.geometry, s.side, &s.im, alts, n, res, order, &whatif_work)) != PST_OK) {
        cli_error("whatif: %s", pst_strerror(rc));
        return CLI_EXIT_DATA;
    }
    if (s.json) printf("{\"side\": \"%s\", \"scalar\": \"%s\", \"alternatives\": [\n", cli_side_name(s.side), PST_REAL_NAME);
    else printf("rank  worst margin  anterior  posterior  alternative  -- reason\n");
    for (k = 0; k < n; k++) {
        const pst_whatif_result *r = &res[order[k]];
        envelope_describe_alt(desc, sizeof desc, &alts[order[k]], &s.im);
        if (r->status == PST_OK) reason(why, sizeof why, r);
        else snprintf(why, sizeof why, "not buildable: %s", pst_strerror(r->status));
        if (s.json) {
            printf("  {\"rank\": %d, \"alternative\": \"%s\", \"status\": \"%s\", \"worst_margin_deg\": ",
                   r->rank, desc, r->status == PST_OK ? "ok" : "error");
            jnum(stdout, r->status == PST_OK, (double)r->worst_margin_deg);
            printf(", \"worst\": \"%s\", \"reason\": \"%s\",\n   \"anterior\": ", man_name[r->worst], why);
            json_manoeuvre(stdout, &r->manoeuvre[0]);
            printf(",\n   \"posterior\": ");
            json_manoeuvre(stdout, &r->manoeuvre[1]);
            printf("}%s\n", k + 1 < n ? "," : "");
        } else if (r->status == PST_OK) {
            printf("%4d  %+11.1f  %+8.1f  %+9.1f  %s  -- %s\n", r->rank, (double)r->worst_margin_deg,
                   (double)r->manoeuvre[0].margin_deg, (double)r->manoeuvre[1].margin_deg, desc, why);
        } else {
            printf("%4d  %11s  %8s  %9s  %s  -- %s\n", r->rank, "-", "-", "-", desc, why);
        }
    }
    if (s.json) printf("]}\n");
    return CLI_EXIT_OK;
}

int cmd_implant(int argc, char **argv)
{
    const char *v[O_COUNT];
    pst_implant im;
    int rc;
    if ((rc = parse("implant", argc, argv, OB(O_IMPLANT), v)) >= 0) return rc;
    if (v[O_IMPLANT] != NULL) {
        if (imp_read_file(v[O_IMPLANT], &im) != 0) return CLI_EXIT_DATA;
    } else {
        pst_implant_nominal(&im);
    }
    imp_write(stdout, &im);
    return CLI_EXIT_OK;
}
