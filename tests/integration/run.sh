#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tests/integration/run.sh REAL SHLIB PROBE - the user-side checks (make
# integration): install + pkg-config, single-file build, ctypes, reference docs.
# Prints each check's output and one closing "N passed, N failed" summed over
# all of them, under a "pst tests (integration ...)" line that .ci/run sums.
real=$1; shlib=$2; probe=$3
total_p=0; total_f=0; bad=0
run() {
    out=$("$@" 2>&1); rc=$?
    printf '%s\n' "$out" | sed 's/^/  /'
    line=$(printf '%s\n' "$out" | grep -E '[0-9]+ passed, [0-9]+ failed' | tail -n 1)
    p=$(printf '%s' "$line" | sed -E 's/^(.*[^0-9])?([0-9]+) passed.*/\2/'); f=$(printf '%s' "$line" | sed -E 's/^(.*[^0-9])?([0-9]+) failed.*/\2/')
    [ -n "$p" ] || { p=0; f=1; echo "  $*: no summary line rc=$rc"; }
    [ "$rc" -eq 0 ] || bad=1
    total_p=$((total_p + p)); total_f=$((total_f + f))
}
run sh tests/integration/test_install.sh "$real"
run sh tests/integration/test_single.sh "$real"
run python3 tests/ctypes/test_ctypes.py "$shlib" "$probe"
run env PST_LIB="$shlib" python3 bindings/python/test_binding.py
run sh tests/integration/test_guide.sh "$real"
[ -f tools/check_docs.py ] && run python3 tools/check_docs.py
echo "pst tests (integration, $real, ${CC:-cc}):"
echo "$total_p passed, $total_f failed"
[ "$total_f" -eq 0 ] && [ "$bad" -eq 0 ]
