#!/bin/sh
# Instruction counts per call of the envelope calls under callgrind (repeatable).
# usage: sh benchmarks/instructions_envelope.sh BENCH_ENVELOPE_BINARY [fixed-bearing]
# (fixed-bearing: the wrap sphere held at 38 mm, only cup, stem, rim and tissue vary)
set -e
bin=$1
mode=$2
dir=$(mktemp -d)
valgrind --tool=callgrind --callgrind-out-file="$dir/cg.out" --dump-instr=no \
    --collect-systime=no "$bin" $mode > /dev/null 2> "$dir/log" || { cat "$dir/log"; exit 1; }
for kind in manoeuvres map whatif; do
    grep -l "^desc: Trigger: Client Request: $kind" "$dir"/cg.out.* | while read -r f; do
        sed -n 's/^summary: //p' "$f"
    done | sort -n | awk -v k="$kind" '
        NR == 1 { min = $1 } { max = $1; n++ ; s += $1 }
        END { printf "%-10s instructions/call over %d cases: min %d, mean %.0f, max %d, max/min %.4f\n", k, n, min, s / n, max, max / min }'
done
rm -rf "$dir"
