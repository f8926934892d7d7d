#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Runs every test binary and the CLI contract tests; prints one closing line
# "N passed, N failed" summed over all of them. Exit status 0 only if all pass.
real=$1; cli=$2; shift 2
total_p=0; total_f=0; bad=0
for t in "$@"; do
    out=$("$t" 2>&1); rc=$?
    printf '%s\n' "$out" | grep -v '^ok ' | sed 's/^/  /'
    line=$(printf '%s\n' "$out" | grep -E '[0-9]+ passed, [0-9]+ failed' | tail -n 1)
    p=$(printf '%s' "$line" | sed -E 's/^(.*[^0-9])?([0-9]+) passed.*/\2/'); f=$(printf '%s' "$line" | sed -E 's/^(.*[^0-9])?([0-9]+) failed.*/\2/')
    [ -n "$p" ] || { p=0; f=1; echo "  $t: no summary line (crashed?) rc=$rc"; }
    [ "$rc" -eq 0 ] || bad=1
    total_p=$((total_p + p)); total_f=$((total_f + f))
done
for cs in tests/test_cli.sh tests/test_cli_envelope.sh tests/config/test_config.sh; do
[ -f "$cs" ] || continue
    out=$(sh "$cs" "$cli" 2>&1); rc=$?
    printf '%s\n' "$out" | sed 's/^/  /'
    line=$(printf '%s\n' "$out" | grep -E '[0-9]+ passed, [0-9]+ failed' | tail -n 1)
    p=$(printf '%s' "$line" | sed -E 's/^(.*[^0-9])?([0-9]+) passed.*/\2/'); f=$(printf '%s' "$line" | sed -E 's/^(.*[^0-9])?([0-9]+) failed.*/\2/')
    [ -n "$p" ] || { p=0; f=1; }
    [ "$rc" -eq 0 ] || bad=1
    total_p=$((total_p + p)); total_f=$((total_f + f))
done
# the examples (make examples, built by make test): each runs and exits 0
exdir=$(dirname "${PST_LIB:-build/$real/x}")/examples
for ex in "$exdir"/firmware_decision "$exdir"/tablet_calibrate; do
    [ -x "$ex" ] || continue
    if "$ex" --builtin >/dev/null 2>&1; then total_p=$((total_p + 1)); else total_f=$((total_f + 1)); echo "  FAIL: example $ex"; fi
done
echo "pst tests ($real):"
echo "$total_p passed, $total_f failed"
[ "$total_f" -eq 0 ] && [ "$bad" -eq 0 ]
