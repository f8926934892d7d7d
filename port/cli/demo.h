/* SPDX-License-Identifier: BSD-3-Clause */
/* demo.h - `pst demo`: the main job (measured laxity to a dislocation decision) on a built-in example. */
#ifndef PST_CLI_DEMO_H
#define PST_CLI_DEMO_H

/* Computes everything first, then prints to stdout; returns the exit status. */
int demo_run(void);

#endif /* PST_CLI_DEMO_H */
