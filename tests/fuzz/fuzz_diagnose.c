/* SPDX-License-Identifier: BSD-3-Clause */
/* fuzz_diagnose.c - libFuzzer harness: pst_diagnose on arbitrary numbers,
 * the input and checks of fuzz_calibrate.c (which see), the diagnosis n
 * 14..24 and 1-3 LM iterations per fit in the cheap mode.
 * Seeds: tests/fuzz/corpus/diagnose/ (tests/fuzz/make_seeds.py). */
#define FZ_DIAGNOSE 1
#include "fuzz_calibrate.c"
