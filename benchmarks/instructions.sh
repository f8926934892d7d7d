#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Instruction counts per call under callgrind (counts, not seconds: repeatable).
# usage: sh benchmarks/instructions.sh BENCH_BINARY [ARGS...]
# Runs the benchmark once under callgrind; every call dumps its own profile;
# prints min / mean / max / max:min per labelled call (the
# CALLGRIND_DUMP_STATS_AT labels) and, for labels of the form ENTRY.GROUP
# (benchmarks/bench_box.c: nominal, oat, corner, uniform), per ENTRY over all
# its groups. Counts are printed with %.0f: awk's %d saturates at 2^31 - 1 in
# mawk.
set -e
bin=$1
shift
dir=$(mktemp -d)
valgrind --tool=callgrind --callgrind-out-file="$dir/cg.out" --dump-instr=no \
    --collect-systime=no "$bin" "$@" > "$dir/stdout" 2> "$dir/log" || { cat "$dir/log"; exit 1; }
grep -h '^bench_box:' "$dir/stdout" || true
# one line per dump: label count
for f in "$dir"/cg.out.*; do
    k=$(sed -n 's/^desc: Trigger: Client Request: //p' "$f")
    [ -n "$k" ] && printf '%s %s\n' "$k" "$(sed -n 's/^summary: //p' "$f")"
done > "$dir/counts"
report() { # stdin: counts of one label; $1: the label
    sort -n | awk -v k="$1" '
        NR == 1 { min = $1 } { max = $1; n++; s += $1 }
        END { printf "%-24s instructions/call over %4d cases: min %.0f, mean %.0f, max %.0f, max/min %.4f\n",
                     k, n, min, s / n, max, max / min }'
}
for kind in $(cut -d' ' -f1 "$dir/counts" | sort -u); do
    awk -v k="$kind" '$1 == k { print $2 }' "$dir/counts" | report "$kind"
done
for entry in $(cut -d' ' -f1 "$dir/counts" | grep '\.' | cut -d. -f1 | sort -u); do
    awk -v e="$entry" 'index($1, e ".") == 1 { print $2 }' "$dir/counts" | report "$entry (all)"
done
rm -rf "$dir"
