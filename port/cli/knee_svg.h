/* SPDX-License-Identifier: BSD-3-Clause */
/* knee_svg.h - line-chart panels for `pst knee ... --svg`. */
#ifndef PST_CLI_KNEE_SVG_H
#define PST_CLI_KNEE_SVG_H

#include <stdio.h>

#define KSVG_SERIES 10
#define KSVG_POINTS 16

/* One panel: n points (<= KSVG_POINTS) at x, nseries (<= KSVG_SERIES) curves. */
typedef struct ksvg_panel {
    const char *title, *xlabel, *ylabel;
    double x[KSVG_POINTS];
    double y[KSVG_SERIES][KSVG_POINTS];
    const char *names[KSVG_SERIES];
    int n, nseries;
} ksvg_panel;

FILE *ksvg_open(const char *path, int width, int height, const char *caption);
void ksvg_panel_draw(FILE *o, const ksvg_panel *p, double left, double top, double w, double h);
int ksvg_close(FILE *o);

#endif /* PST_CLI_KNEE_SVG_H */
