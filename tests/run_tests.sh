#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Runs every test binary, the CLI contract tests and the examples; prints one
# closing line "N passed, N failed" summed over all of them. Exit status 0
# only if all pass.
#   sh tests/run_tests.sh REAL CLI TEST_BINARY...
# The runs go side by side, PST_TEST_JOBS at a time (default: the number of
# cores); their outputs are printed afterwards in the order given, so the log
# reads the same whatever the schedule. No test shares a file with another:
# the C tests write none, the shell tests each work in their own mktemp -d.
real=$1; cli=$2; shift 2
jobs=${PST_TEST_JOBS:-$(nproc 2>/dev/null || echo 2)}
W=$(mktemp -d "${TMPDIR:-/tmp}/pst_tests.XXXXXX") || { echo "0 passed, 1 failed"; exit 1; }
trap 'rm -rf "$W"' EXIT
trap 'rm -rf "$W"; exit 1' INT TERM HUP

# the job list, one command per line: a binary, "sh SCRIPT CLI", or "example EX"
list=$W/list
: > "$list"
for t in "$@"; do printf '%s\n' "$t" >> "$list"; done
for cs in tests/test_cli.sh tests/test_cli_envelope.sh tests/config/test_config.sh; do
    [ -f "$cs" ] && printf 'sh %s %s\n' "$cs" "$cli" >> "$list"
done
# the examples (make examples, built by make test): each runs and exits 0
exdir=$(dirname "${PST_LIB:-build/$real/x}")/examples
for ex in "$exdir"/firmware_decision "$exdir"/tablet_calibrate; do
    [ -x "$ex" ] && printf 'example %s\n' "$ex" >> "$list"
done

# run job number N (a line of the list) into $W/N.out and $W/N.rc
n=$(wc -l < "$list")
seq 1 "$n" | xargs -P "$jobs" -I{} sh -c '
    cmd=$(sed -n "{}p" "$1")
    case "$cmd" in
        example\ *) ex=${cmd#example }
            if "$ex" --builtin >/dev/null 2>&1; then echo "1 passed, 0 failed"
            else echo "FAIL: example $ex"; echo "0 passed, 1 failed"; fi > "$2/{}.out"
            echo 0 > "$2/{}.rc" ;;
        *) $cmd > "$2/{}.out" 2>&1; echo $? > "$2/{}.rc" ;;
    esac' sh "$list" "$W"

total_p=0; total_f=0; bad=0
i=1
while [ "$i" -le "$n" ]; do
    cmd=$(sed -n "${i}p" "$list")
    out=$(cat "$W/$i.out" 2>/dev/null); rc=$(cat "$W/$i.rc" 2>/dev/null || echo 1)
    case "$cmd" in
        sh\ *) printf '%s\n' "$out" | sed 's/^/  /' ;;                  # the CLI scripts: every line
        example\ *) printf '%s\n' "$out" | grep '^FAIL' | sed 's/^/  /' ;;
        *) printf '%s\n' "$out" | grep -v '^ok ' | sed 's/^/  /' ;;     # binaries: all but the ok lines
    esac
    line=$(printf '%s\n' "$out" | grep -E '[0-9]+ passed, [0-9]+ failed' | tail -n 1)
    p=$(printf '%s' "$line" | sed -E 's/^(.*[^0-9])?([0-9]+) passed.*/\2/'); f=$(printf '%s' "$line" | sed -E 's/^(.*[^0-9])?([0-9]+) failed.*/\2/')
    [ -n "$p" ] || { p=0; f=1; echo "  $cmd: no summary line (crashed?) rc=$rc"; }
    [ "$rc" -eq 0 ] || bad=1
    total_p=$((total_p + p)); total_f=$((total_f + f))
    i=$((i + 1))
done
echo "pst tests ($real):"
echo "$total_p passed, $total_f failed"
[ "$total_f" -eq 0 ] && [ "$bad" -eq 0 ]
