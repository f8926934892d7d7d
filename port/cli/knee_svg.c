/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_svg.c - line charts for `pst knee` (VV / AP laxity curves, ligament
 * recruitment): one panel per call, fixed-size buffers, no allocation. */
#include <math.h>
#include <stdio.h>

#include "knee_svg.h"

static const char *const kcolour[] = {"#1f5fbf", "#c62828", "#2e7d32", "#6a1b9a", "#ef6c00",
                                      "#00838f", "#5d4037", "#ad1457", "#455a64", "#9e9d24"};

/* A "nice" tick step for the span (1, 2 or 5 times a power of ten, about 5 ticks). */
static double ksvg_step(double span)
{
    double p = pow(10.0, floor(log10(span / 5.0))), r = span / 5.0 / p;
    return p * (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0);
}

static void ksvg_range(const ksvg_panel *p, double *lo, double *hi)
{
    int s, i;
    *lo = 1e300;
    *hi = -1e300;
    for (s = 0; s < p->nseries; s++)
        for (i = 0; i < p->n; i++) {
            double v = p->y[s][i];
            if (!isfinite(v)) continue;
            if (v < *lo) *lo = v;
            if (v > *hi) *hi = v;
        }
    if (*lo > *hi) { *lo = 0; *hi = 1; }
    if (*hi - *lo < 1e-9) { *lo -= 0.5; *hi += 0.5; }
}

void ksvg_panel_draw(FILE *o, const ksvg_panel *p, double left, double top, double w, double h)
{
    double ylo, yhi, xlo = p->x[0], xhi = p->x[p->n - 1], st, t;
    int s, i;
    ksvg_range(p, &ylo, &yhi);
    st = ksvg_step(yhi - ylo);
    ylo = floor(ylo / st) * st;
    yhi = ceil(yhi / st) * st;
#define KX(v) (left + ((v) - xlo) / (xhi - xlo) * w)
#define KY(v) (top + h - ((v) - ylo) / (yhi - ylo) * h)
    fprintf(o, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"15\" font-weight=\"bold\">%s</text>\n", left, top - 12, p->title);
    fprintf(o, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#333\"/>\n", left, top, w, h);
    for (t = ylo; t <= yhi + st * 1e-6; t += st)
        fprintf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                   "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"end\">%g</text>\n",
                left, KY(t), left + w, KY(t), left - 5, KY(t) + 4, fabs(t) < st * 1e-6 ? 0.0 : t);
    st = ksvg_step(xhi - xlo);
    for (t = ceil(xlo / st) * st; t <= xhi + st * 1e-6; t += st)
        fprintf(o, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"middle\">%g</text>\n", KX(t),
                top + h + 15, fabs(t) < st * 1e-6 ? 0.0 : t);
    fprintf(o, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"12\" text-anchor=\"middle\">%s</text>\n", left + w / 2,
            top + h + 33, p->xlabel);
    fprintf(o, "<text transform=\"translate(%.1f %.1f) rotate(-90)\" font-size=\"12\" text-anchor=\"middle\">%s</text>\n",
            left - 42, top + h / 2, p->ylabel);
    for (s = 0; s < p->nseries; s++) {
        fprintf(o, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\" points=\"", kcolour[s % 10]);
        for (i = 0; i < p->n; i++)
            if (isfinite(p->y[s][i])) fprintf(o, "%.1f,%.1f ", KX(p->x[i]), KY(p->y[s][i]));
        fprintf(o, "\"/>\n<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" fill=\"%s\">%s</text>\n", left + w + 8,
                top + 14 + 15 * s, kcolour[s % 10], p->names[s]);
    }
#undef KX
#undef KY
}

FILE *ksvg_open(const char *path, int width, int height, const char *caption)
{
    FILE *o = fopen(path, "w");
    if (o == NULL) return NULL;
    fprintf(o, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" font-family=\"sans-serif\">\n"
               "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
               "<text x=\"20\" y=\"%d\" font-size=\"11\" fill=\"#555\">%s</text>\n",
            width, height, height - 10, caption);
    return o;
}

int ksvg_close(FILE *o)
{
    fputs("</svg>\n", o);
    return fclose(o) == 0 ? 0 : -1;
}
