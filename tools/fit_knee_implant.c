/* SPDX-License-Identifier: BSD-3-Clause */
/* fit_knee_implant.c - offline fit of the reduced implant (two spherical
 * condyles on two spherical dishes) to the anchor knee's articular STL
 * surfaces. Host tool, not part of the library.
 *
 *   build/double/tools/fit_knee_implant FEMUR.stl INSERT.stl > tables/knee_anchor/implant.csv
 *
 * Input: binary STL in metres, in the contact-mesh frames of frames.csv
 * (femur_implant in the femoral joint frame, tibia_implant in the tibial one;
 * body-fixed XYZ rotations), the values below copied from that file.
 * Each compartment's surface: the triangle centroids (area-weighted) in a
 * medio-lateral band, the femoral ones facing the insert over 0-90 degrees of
 * flexion (x < 15 mm, y < 5 mm: distal and posterior condyle, no trochlea).
 * Fit: algebraic least-squares sphere |p|^2 = 2 c.p + e, r^2 = e + |c|^2;
 * reported: the RMS and largest |distance to the sphere| in mm. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct { double pos[3], rot[3]; } frame;
static const frame FEMUR = {{14.3313, 8.6630, -2.6634}, {-3.12413977, -0.00000988, -3.05956442}};
static const frame TIBIA = {{10.0010, -40.0074, 3.9995}, {-3.08936249, 0.00362600, -3.07187223}};

/* compartment bands, mm (medial z < 0 for the right knee) */
static const double ZBAND[2][2] = {{-36.0, -14.0}, {9.0, 33.0}};

static void xyz_matrix(const double a[3], double m[9])
{
    double cx = cos(a[0]), sx = sin(a[0]), cy = cos(a[1]), sy = sin(a[1]), cz = cos(a[2]), sz = sin(a[2]);
    /* Rx Ry Rz */
    m[0] = cy * cz; m[1] = -cy * sz; m[2] = sy;
    m[3] = sx * sy * cz + cx * sz; m[4] = -sx * sy * sz + cx * cz; m[5] = -sx * cy;
    m[6] = -cx * sy * cz + sx * sz; m[7] = cx * sy * sz + sx * cz; m[8] = cx * cy;
}

typedef struct { double s[4][5]; double n, w; } acc; /* normal equations [A | b] */

static int use_point(int femur, int c, const double p[3])
{
    if (p[2] < ZBAND[c][0] || p[2] > ZBAND[c][1]) return 0;
    if (femur) return p[0] < 15.0 && p[1] < 5.0;
    return p[0] > -2.0 && p[0] < 30.0;
}

static long read_stl(const char *path, const frame *fr, double **pts, double **wts)
{
    FILE *f = fopen(path, "rb");
    unsigned char hdr[84], rec[50];
    unsigned long n, i;
    double m[9];
    if (f == NULL || fread(hdr, 1, 84, f) != 84) { fprintf(stderr, "cannot read %s\n", path); exit(1); }
    n = (unsigned long)hdr[80] | (unsigned long)hdr[81] << 8 | (unsigned long)hdr[82] << 16 | (unsigned long)hdr[83] << 24;
    *pts = malloc(n * 3 * sizeof(double));
    *wts = malloc(n * sizeof(double));
    if (*pts == NULL || *wts == NULL) exit(1);
    xyz_matrix(fr->rot, m);
    for (i = 0; i < n; i++) {
        float v[12];
        double q[3][3], e1[3], e2[3], cr[3];
        int k, j;
        if (fread(rec, 1, 50, f) != 50) { fprintf(stderr, "short %s\n", path); exit(1); }
        memcpy(v, rec, sizeof v); /* little-endian host assumed */
        for (k = 0; k < 3; k++)
            for (j = 0; j < 3; j++)
                q[k][j] = 1000.0 * (m[3 * j] * v[3 + 3 * k] + m[3 * j + 1] * v[4 + 3 * k] + m[3 * j + 2] * v[5 + 3 * k]) + fr->pos[j];
        for (j = 0; j < 3; j++) {
            (*pts)[3 * i + j] = (q[0][j] + q[1][j] + q[2][j]) / 3.0;
            e1[j] = q[1][j] - q[0][j];
            e2[j] = q[2][j] - q[0][j];
        }
        cr[0] = e1[1] * e2[2] - e1[2] * e2[1];
        cr[1] = e1[2] * e2[0] - e1[0] * e2[2];
        cr[2] = e1[0] * e2[1] - e1[1] * e2[0];
        (*wts)[i] = 0.5 * sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    }
    fclose(f);
    return (long)n;
}

static void solve4(double a[4][5], double x[4])
{
    int i, j, k;
    for (k = 0; k < 4; k++) {
        int p = k;
        for (i = k + 1; i < 4; i++) if (fabs(a[i][k]) > fabs(a[p][k])) p = i;
        for (j = 0; j < 5; j++) { double t = a[k][j]; a[k][j] = a[p][j]; a[p][j] = t; }
        for (i = k + 1; i < 4; i++) {
            double l = a[i][k] / a[k][k];
            for (j = k; j < 5; j++) a[i][j] -= l * a[k][j];
        }
    }
    for (i = 3; i >= 0; i--) {
        double s = a[i][4];
        for (j = i + 1; j < 4; j++) s -= a[i][j] * x[j];
        x[i] = s / a[i][i];
    }
}

static void fit(const double *p, const double *w, long n, int femur, int c, double out[6])
{
    double a[4][5], x[4], r, se = 0, sw = 0, emax = 0;
    long i;
    int j, k;
    memset(a, 0, sizeof a);
    for (i = 0; i < n; i++) {
        const double *q = p + 3 * i;
        double row[5] = {2 * q[0], 2 * q[1], 2 * q[2], 1.0, q[0] * q[0] + q[1] * q[1] + q[2] * q[2]};
        if (!use_point(femur, c, q)) continue;
        for (j = 0; j < 4; j++)
            for (k = 0; k < 5; k++) a[j][k] += w[i] * row[j] * row[k];
    }
    solve4(a, x);
    r = sqrt(x[3] + x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (i = 0; i < n; i++) {
        const double *q = p + 3 * i;
        double d;
        if (!use_point(femur, c, q)) continue;
        d = fabs(sqrt((q[0] - x[0]) * (q[0] - x[0]) + (q[1] - x[1]) * (q[1] - x[1]) + (q[2] - x[2]) * (q[2] - x[2])) - r);
        se += w[i] * d * d;
        sw += w[i];
        if (d > emax) emax = d;
    }
    out[0] = x[0]; out[1] = x[1]; out[2] = x[2]; out[3] = r;
    out[4] = sqrt(se / sw); out[5] = emax;
}

int main(int argc, char **argv)
{
    double *fp, *fw, *tp, *tw, rf[6], ri[6];
    long nf, nt;
    int c;
    if (argc != 3) { fprintf(stderr, "usage: %s FEMUR.stl INSERT.stl\n", argv[0]); return 2; }
    nf = read_stl(argv[1], &FEMUR, &fp, &fw);
    nt = read_stl(argv[2], &TIBIA, &tp, &tw);
    printf("compartment,femur_x_mm,femur_y_mm,femur_z_mm,femur_radius_mm,femur_rms_mm,femur_max_mm,"
           "insert_x_mm,insert_y_mm,insert_z_mm,insert_radius_mm,insert_rms_mm,insert_max_mm\n");
    for (c = 0; c < 2; c++) {
        fit(fp, fw, nf, 1, c, rf);
        fit(tp, tw, nt, 0, c, ri);
        printf("%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", c == 0 ? "medial" : "lateral",
               rf[0], rf[1], rf[2], rf[3], rf[4], rf[5], ri[0], ri[1], ri[2], ri[3], ri[4], ri[5]);
    }
    free(fp); free(fw); free(tp); free(tw);
    return 0;
}
