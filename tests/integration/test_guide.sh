#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tests/integration/test_guide.sh REAL - docs/guide_example.c (the calls of
# docs/guide.md) compiles with -Werror against the build tree and prints the
# guide's figures. Uses $CC. Ends with "N passed, N failed".
REAL=${1:-double}
CC=${CC:-cc}
T=$(mktemp -d "${TMPDIR:-/tmp}/pst_guide.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
check() { d=$1; shift; if "$@"; then ok; else bad "$d"; fi; }
DEF=; [ "$REAL" = float ] && DEF=-DPST_REAL_FLOAT
check "guide_example compiles" $CC -std=c99 -Wall -Wextra -Wpedantic -Werror $DEF -Iinclude \
    docs/guide_example.c "build/$REAL/libpst-$REAL.a" -lm -o "$T/guide"
"$T/guide" >"$T/out" 2>&1 || bad "guide_example runs"
# the figures quoted in docs/guide.md
check "guide: prediction in bounds" grep -q '^predicted: k1 65.3 N/mm, p1 0.959; 0 terms extrapolated, 0 params out of bounds$' "$T/out"
check "guide: predicted IR 90 at 1 N*m = -0.9" grep -q '^predicted: IR 90 at 1 N\*m: model -0.9 deg' "$T/out"
check "guide: predicted IR 90 at 5 N*m = 23.1" grep -q '^predicted: IR 90 at 5 N\*m: model 23.1 deg' "$T/out"
check "guide: calibration rmse 0.70 -> 0.06" grep -q '^calibrated: rmse 0.70 -> 0.06 deg, 4 of 12 parameters determined$' "$T/out"
check "guide: next measurement" grep -q '^next measurement: curve ab at 105 deg flexion up to 5 N\*m$' "$T/out"
check "guide: calibrated IR 90 at 5 N*m = 23.4" grep -q '^calibrated: IR 90 at 5 N\*m: model 23.4 deg' "$T/out"
check "guide: resisting torque 5.0" grep -q '23.4 deg IR: 5.0 N\*m' "$T/out"
check "guide: decision line" grep -q '^decision: ' "$T/out"
check "guide: anterior margin -12.17, unprotected" grep -q '^anterior: .*margin -12.17 deg: unprotected' "$T/out"
check "guide: posterior margin +10.24, protected" grep -q '^posterior: .*margin +10.24 deg: protected' "$T/out"
check "guide: decision outside on the anterior manoeuvre" grep -q '^decision: outside the envelope on the anterior manoeuvre' "$T/out"
echo "test_guide ($REAL, $CC): $pass passed, $fail failed"
[ "$fail" -eq 0 ]
