#!/bin/sh
# Instruction counts per call under callgrind (counts, not seconds: repeatable).
# usage: sh benchmarks/instructions.sh BENCH_BINARY [ARGS...]
# Runs the benchmark once under callgrind; every call dumps its own profile;
# prints min / max / max:min per labelled call (the CALLGRIND_DUMP_STATS_AT labels).
set -e
bin=$1
shift
dir=$(mktemp -d)
valgrind --tool=callgrind --callgrind-out-file="$dir/cg.out" --dump-instr=no \
    --collect-systime=no "$bin" "$@" > /dev/null 2> "$dir/log" || { cat "$dir/log"; exit 1; }
kinds=$(sed -n 's/^desc: Trigger: Client Request: //p' "$dir"/cg.out.* | sort -u)
for kind in $kinds; do
    grep -l "^desc: Trigger: Client Request: $kind" "$dir"/cg.out.* | while read -r f; do
        sed -n 's/^summary: //p' "$f"
    done | sort -n | awk -v k="$kind" '
        NR == 1 { min = $1 } { max = $1; n++ ; s += $1 }
        END { printf "%-8s instructions/call over %d cases: min %d, mean %.0f, max %d, max/min %.4f\n", k, n, min, s / n, max, max / min }'
done
rm -rf "$dir"
