#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tests/integration/test_single.sh REAL - the single-file build: generate
# pst_single.c with tools/amalgamate.py, compile it with the library's warning
# flags against a copy of the public headers only (no src/ on the include
# path), link tests/integration/probe.c with it and compare the output, byte
# for byte, with the probe linked against the normal library. Also checks that
# every src/*.c is in the file and that a name clash between modules is refused.
# Uses $CC (default cc) and python3. Ends with "N passed, N failed".
REAL=${1:-double}
CC=${CC:-cc}
T=$(mktemp -d "${TMPDIR:-/tmp}/pst_single.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
check() { d=$1; shift; if "$@"; then ok; else bad "$d"; fi; }
DEF=; [ "$REAL" = float ] && DEF="-DPST_REAL_FLOAT -Wdouble-promotion"
# the library's own warning set (Makefile WARN)
WARN="-std=c99 -Wall -Wextra -Wpedantic -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wvla -Wconversion -Wno-sign-conversion"

check "amalgamate" sh -c "python3 tools/amalgamate.py -o '$T/pst_single.c' >/dev/null"
for f in src/*.c src/*/*.c; do
    check "$f in pst_single.c" grep -q "^/\* ==== $f ==== \*/" "$T/pst_single.c"
done
check "no src-local include left" sh -c "! grep -Eq '^[[:space:]]*#[[:space:]]*include \"(core|hip|infer)/' '$T/pst_single.c'"
mkdir -p "$T/inc" && cp include/*.h "$T/inc/"
check "pst_single.c compiles with the public headers alone" \
    $CC $WARN $DEF -O2 -ffp-contract=off -I"$T/inc" -c "$T/pst_single.c" -o "$T/single.o"
check "probe against pst_single.o" $CC -std=c99 -O2 ${DEF%% *} -I"$T/inc" tests/integration/probe.c "$T/single.o" -lm -o "$T/probe_single"
check "probe against libpst-$REAL.a" $CC -std=c99 -O2 ${DEF%% *} -Iinclude tests/integration/probe.c "build/$REAL/libpst-$REAL.a" -lm -o "$T/probe_lib"
"$T/probe_single" >"$T/single.out" 2>&1 || bad "single-file probe run"
"$T/probe_lib" >"$T/lib.out" 2>&1 || bad "library probe run"
check "single-file results = library results (exact)" cmp -s "$T/single.out" "$T/lib.out"
check "probe printed 40 metrics" test "$(grep -c '^metric ' "$T/single.out")" -eq 40
check "single object references no allocator" sh -c "! nm -u '$T/single.o' | grep -Eq '\\b(malloc|calloc|realloc|free)\\b'"

# two modules with the same file-scope static: refused with both names
mkdir -p "$T/clash"
printf '#include "pst.h"\nstatic int helper(void) { return 1; }\nint pst_a(void);\nint pst_a(void) { return helper(); }\n' >"$T/clash/a.c"
printf '#include "pst.h"\nstatic int helper(void) { return 2; }\nint pst_b(void);\nint pst_b(void) { return helper(); }\n' >"$T/clash/b.c"
python3 tools/amalgamate.py --src "$T/clash" -o "$T/clash.c" 2>"$T/clash.err"
check "clash refused" test $? -ne 0
check "clash message names both files" grep -q "b.c: file-scope name 'helper' also defined in a.c" "$T/clash.err"

echo "test_single ($REAL, $CC): $pass passed, $fail failed"
[ "$fail" -eq 0 ]
