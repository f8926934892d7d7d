/* SPDX-License-Identifier: BSD-3-Clause */
/* gen_knee.c - writes tables/knee_anchor.c, the anchor knee's bundles and
 * reduced implant, from the committed copies of its data (make tables):
 *
 *   build/double/tools/gen_knee tables/knee_anchor/ligaments.csv \
 *       tables/knee_anchor/implant.csv > tables/knee_anchor.c
 *
 * ligaments.csv: OpenSim-JAM Grand Challenge subject DM (Apache-2.0,
 * tables/knee_anchor/LICENSE-jam-resources), one row per bundle: name,
 * structure, femoral x y z, tibial x y z (mm, joint frames),
 * linear_stiffness_N_per_strain, slack_length_mm, wrap objects (not used:
 * straight paths). implant.csv: tools/fit_knee_implant.c's sphere fit of the
 * STL surfaces. The insert's elastic foundation (E 46.3 MPa, nu 0.46, 5 mm)
 * is the model's own (tables/knee_anchor/joint.txt). Numbers are copied as
 * the text they are in the CSV files (each checked to be a finite number), so
 * the table holds exactly the source's decimal values. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXF 32
#define LINE 1024

static const struct { const char *csv, *tag; } STRUCTURES[] = {
    {"posterior capsule", "PST_KNEE_PCAP"},
    {"iliotibial band (antero-lateral)", "PST_KNEE_OTHER"},
    {"MCL (deep)", "PST_KNEE_MCL_DEEP"},
    {"MCL (superficial)", "PST_KNEE_MCL_SUPERFICIAL"},
    {"PCL antero-lateral bundle", "PST_KNEE_PCL_AL"},
    {"PCL postero-medial bundle", "PST_KNEE_PCL_PM"},
    {"LCL", "PST_KNEE_LCL"},
    {"postero-medial capsule (posterior oblique ligament region)", "PST_KNEE_POL"},
    {"popliteofibular ligament", "PST_KNEE_PFL"},
};

static int split(char *s, char **f)
{
    int n = 0;
    char *p = s;
    s[strcspn(s, "\r\n")] = '\0';
    f[n++] = p;
    for (; *p != '\0' && n < MAXF; p++)
        if (*p == ',') { *p = '\0'; f[n++] = p + 1; }
    return n;
}

/* The CSV text of a finite number, with ".0" appended to an integer so that
 * PST_R() makes a valid float literal of it (500 -> 500.0f). */
static const char *num(const char *s)
{
    static char buf[MAXF][64];
    static int next;
    char *end, *out = buf[next++ % MAXF];
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v) || strlen(s) > 60) {
        fprintf(stderr, "not a number: '%s'\n", s);
        exit(1);
    }
    strcpy(out, s);
    if (strpbrk(s, ".eE") == NULL) strcat(out, ".0");
    return out;
}

static const char *tag(const char *structure)
{
    size_t i;
    for (i = 0; i < sizeof STRUCTURES / sizeof STRUCTURES[0]; i++)
        if (strcmp(STRUCTURES[i].csv, structure) == 0) return STRUCTURES[i].tag;
    fprintf(stderr, "unknown structure '%s'\n", structure);
    exit(1);
}

/* The message on stderr and exit 1 (a read or write error, or a malformed input). */
static void fail(const char *what)
{
    fprintf(stderr, "gen_knee: %s\n", what);
    exit(1);
}

static void ligaments(FILE *in)
{
    char line[LINE], *f[MAXF];
    int n = 0;
    if (fgets(line, sizeof line, in) == NULL) fail("ligaments: no header line"); /* header */
    printf("const pst_knee_bundle pst_knee_anchor_table[PST_KNEE_ANCHOR_BUNDLES] = {\n");
    while (fgets(line, sizeof line, in) != NULL) {
        if (split(line, f) < 10) { fprintf(stderr, "short row %d\n", n + 1); exit(1); }
        printf("    {%s, {PST_R(%s), PST_R(%s), PST_R(%s)}, {PST_R(%s), PST_R(%s), PST_R(%s)}, PST_R(%s), PST_R(%s)}, /* %s */\n",
               tag(f[1]), num(f[2]), num(f[3]), num(f[4]), num(f[5]), num(f[6]), num(f[7]), num(f[8]), num(f[9]), f[0]);
        n++;
    }
    if (ferror(in)) fail("ligaments: read error");
    printf("};\n");
    if (n != 89) { fprintf(stderr, "%d bundles, want 89\n", n); exit(1); }
}

static void implant(FILE *in)
{
    char line[LINE], *f[MAXF];
    int c;
    if (fgets(line, sizeof line, in) == NULL) fail("implant: no header line");
    printf("\n/* by pst_knee_design_id */\nconst pst_knee_implant pst_knee_design_table[PST_KNEE_DESIGNS] = {\n");
    printf("    /* the anchor's: spheres; per compartment the RMS / largest distance of the STL surface to its sphere */\n");
    printf("    {{\n");
    for (c = 0; c < 2; c++) {
        if (fgets(line, sizeof line, in) == NULL || split(line, f) < 13) fail("implant: short or missing row");
        printf("        {{PST_R(%s), PST_R(%s), PST_R(%s)}, {PST_R(%s)}, {PST_R(0.0)}, PST_R(%s), {PST_R(%s), PST_R(%s), PST_R(%s)},"
               " PST_R(%s), PST_R(%s), 1}, /* %s: femur %s / %s, insert %s / %s mm */\n",
               num(f[1]), num(f[2]), num(f[3]), num(f[4]), num(f[4]), num(f[7]), num(f[8]), num(f[9]), num(f[10]),
               num(f[10]), f[0], num(f[5]), num(f[6]), num(f[11]), num(f[12]));
    }
    printf("     }, PST_R(46.3), PST_R(0.46), PST_R(5.0)},\n");
}

/* designs.csv: per design two rows (medial, lateral): the condyle's distal
 * point (its arc-0 centre is this + radius_1 along y), the arcs, the coronal
 * radius, the dish's dwell point (its sagittal centre is this + the insert's
 * sagittal radius along y) and radii. */
static void designs(FILE *in)
{
    char line[LINE], *f[MAXF];
    int r, k;
    if (fgets(line, sizeof line, in) == NULL) fail("designs: no header line");
    for (r = 0; r < 4; r++) {
        int n;
        if (fgets(line, sizeof line, in) == NULL || split(line, f) < 23) { fprintf(stderr, "designs.csv: short row\n"); exit(1); }
        n = atoi(f[5]);
        if (n < 1 || n > 6) { fprintf(stderr, "designs.csv: n_arcs\n"); exit(1); }
        if (r % 2 == 0) printf("    /* %s (designs.csv) */\n    {{\n", f[0]);
        printf("        {{PST_R(%s), PST_R(%s) + PST_R(%s), PST_R(%s)}, {", num(f[2]), num(f[3]), num(f[6]), num(f[4]));
        for (k = 0; k < 6; k++) printf("%sPST_R(%s)", k ? ", " : "", k < n ? num(f[6 + k]) : "0.0");
        printf("}, {");
        for (k = 0; k < 6; k++) printf("%sPST_R(%s)", k ? ", " : "", k < n - 1 ? num(f[12 + k]) : "0.0");
        printf("}, PST_R(%s), {PST_R(%s), PST_R(%s) + PST_R(%s), PST_R(%s)}, PST_R(%s), PST_R(%s), %d}, /* %s */\n",
               num(f[17]), num(f[18]), num(f[19]), num(f[21]), num(f[20]), num(f[21]), num(f[22]), n, f[1]);
        if (r % 2 == 1) printf("     }, PST_R(46.3), PST_R(0.46), PST_R(5.0)},\n");
    }
    if (ferror(in)) fail("designs: read error");
    printf("};\n");
}

/* tables/knee_adl/<activity>.csv: key points percent, flexion, compression,
 * ap, ie, vv (the loads in pst_knee_loads order: compression, vv, ie, ap, ml). */
static int adl(FILE *in, const char *name)
{
    char line[LINE], *f[MAXF];
    int n = 0;
    if (fgets(line, sizeof line, in) == NULL) fail("activity: no header line");
    printf("    { /* %s */\n", name);
    while (fgets(line, sizeof line, in) != NULL) {
        if (split(line, f) < 6 || n >= 16) { fprintf(stderr, "%s: bad row %d\n", name, n + 1); exit(1); }
        printf("        {PST_R(%s), PST_R(%s), {PST_R(%s), PST_R(%s), PST_R(%s), PST_R(%s), PST_R(0.0)}},\n", num(f[0]),
               num(f[1]), num(f[2]), num(f[5]), num(f[4]), num(f[3]));
        n++;
    }
    if (ferror(in)) fail("activity: read error");
    printf("    },\n");
    return n;
}

int main(int argc, char **argv)
{
    FILE *lig, *imp, *des;
    int a, nk[3];
    if (argc != 7) {
        fprintf(stderr, "usage: %s ligaments.csv implant.csv designs.csv gait.csv stair_descent.csv sit_to_stand.csv\n",
                argv[0]);
        return 2;
    }
    if ((lig = fopen(argv[1], "r")) == NULL || (imp = fopen(argv[2], "r")) == NULL ||
        (des = fopen(argv[3], "r")) == NULL) {
        fail("cannot open the inputs");
    }
    printf("/* SPDX-License-Identifier: BSD-3-Clause */\n"
           "/* knee_anchor.c - GENERATED by tools/gen_knee.c (make tables); do not edit.\n"
           " * From: tables/knee_anchor/ligaments.csv (OpenSim-JAM Grand Challenge subject DM,\n"
           " * Apache-2.0: tables/knee_anchor/LICENSE-jam-resources) and\n"
           " * tables/knee_anchor/implant.csv (tools/fit_knee_implant.c, spheres fitted to the\n"
           " * model's STL contact surfaces) and tables/knee_designs.csv (the moderate- and\n"
           " * low-conformity designs) and tables/knee_adl/ (daily-activity key points). mm, right-knee joint frames; stiffness N per\n"
           " * unit strain; straight paths (the wrap objects are not used). */\n"
           "#include \"pst_tables.h\"\n\n");
    ligaments(lig);
    implant(imp);
    designs(des);
    printf("\n/* by pst_knee_activity: percent, flexion, loads (tables/knee_adl/README.md) */\n"
           "const pst_knee_frame pst_knee_adl_keys[PST_KNEE_ADLS][PST_KNEE_ADL_KEYS] = {\n");
    for (a = 0; a < 3; a++) {
        FILE *in = fopen(argv[4 + a], "r");
        if (in == NULL) fail("cannot open an activity file");
        nk[a] = adl(in, argv[4 + a]);
        fclose(in);
    }
    printf("};\nconst int pst_knee_adl_nkeys[PST_KNEE_ADLS] = {%d, %d, %d};\n", nk[0], nk[1], nk[2]);
    fclose(lig);
    fclose(imp);
    fclose(des);
    if (fflush(stdout) != 0 || ferror(stdout)) fail("write error on standard output");
    return 0;
}
