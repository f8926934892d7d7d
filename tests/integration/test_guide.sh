#!/bin/sh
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
check "guide: IR 90 at 1 N*m = -1.20" grep -q 'IR 90 at 1 N\*m: model -1.20 deg' "$T/out"
check "guide: IR 90 at 5 N*m = 20.67" grep -q 'IR 90 at 5 N\*m: model 20.67 deg' "$T/out"
check "guide: resisting torque 5.81" grep -q '24.0 deg IR: 5.81 N\*m' "$T/out"
check "guide: decision line" grep -q '^decision: ' "$T/out"
check "guide: anterior margin -7.19, unprotected" grep -q '^anterior: .*margin -7.19 deg: unprotected' "$T/out"
check "guide: posterior margin +11.44, protected" grep -q '^posterior: .*margin +11.44 deg: protected' "$T/out"
check "guide: decision outside on the anterior manoeuvre" grep -q '^decision: outside the envelope on the anterior manoeuvre' "$T/out"
echo "test_guide ($REAL, $CC): $pass passed, $fail failed"
[ "$fail" -eq 0 ]
