#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# compare_outputs.sh REF [PST]
# Runs a battery of CLI commands (laxity, curve, recruit, population, predict,
# shape, validate, calibrate, simulate, diagnose, envelope, whatif, demo) with
# the CLI built from git revision REF and with PST (default build/pst, the
# current tree) and reports every output that differs byte for byte.
# Used to show that a refactoring leaves behaviour unchanged:
#   make && sh tools/compare_outputs.sh 8c61b7c
set -eu
ref=${1:?usage: compare_outputs.sh REF [PST]}
new=${2:-build/pst}
root=$(git rev-parse --show-toplevel)
tmp=$(mktemp -d)
trap 'git -C "$root" worktree remove --force "$tmp/ref" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT
git -C "$root" worktree add --detach -q "$tmp/ref" "$ref"
make -C "$tmp/ref" -s -j2 cli >/dev/null
old="$tmp/ref/build/pst"

# inputs: three specimens, measured files made by each CLI's own simulate
printf 'k1,75\np3,0.66\nk5,58\n' >"$tmp/p1.csv"
printf 'k2,40\nk4,90\np1,0.9\np6,0.7\ntwist_deg,12\npc1,1.5\npc3,-1\n' >"$tmp/p2.csv"
printf 'k3,120\np2,0.5\nhead_diameter_mm,44\n' >"$tmp/p3.csv"

pass=0 fail=0
# run NAME ARGS...: the same command with both CLIs, stdout + stderr + exit status
run() {
    name=$1; shift
    (cd "$tmp" && "$old" "$@" >"$tmp/o.out" 2>"$tmp/o.err"; echo "exit $?" >>"$tmp/o.out") || true
    (cd "$tmp" && "$root/$new" "$@" >"$tmp/n.out" 2>"$tmp/n.err"; echo "exit $?" >>"$tmp/n.out") || true
    if cmp -s "$tmp/o.out" "$tmp/n.out" && cmp -s "$tmp/o.err" "$tmp/n.err"; then
        pass=$((pass + 1))
    else
        fail=$((fail + 1))
        echo "DIFFERS: pst $*"
        diff "$tmp/o.out" "$tmp/n.out" | head -9 | cut -c1-160 || true
        diff "$tmp/o.err" "$tmp/n.err" | head -9 | cut -c1-160 || true
    fi
}
for p in p1 p2 p3; do
    run "laxity $p" laxity --params $p.csv
    run "laxity $p json" laxity --params $p.csv --format json --side left
    run "recruit $p" recruit --params $p.csv --dof ab --flexion 45 --torque 3
    run "envelope $p" envelope --params $p.csv
    run "envelope $p json" envelope --params $p.csv --format json --threshold 3
    run "whatif $p" whatif --params $p.csv --format json
    "$old" laxity --params $p.csv >"$tmp/lax_$p.csv" 2>/dev/null || true
    run "predict $p" predict --set 1 --laxity lax_$p.csv
    run "predict $p set 6" predict --set 6 --laxity lax_$p.csv --format json
done
run "laxity" laxity
run "curve" curve --dof er --flexion 30 --torques 0.5:5:0.5
run "population" population --trials 40 --seed 3
run "shape" shape --pcs 1,-1,0.5,2 --format json
run "validate" validate
run "validate json" validate --format json
run "demo" demo
# measured data: effects hidden in the simulation, then calibrate and diagnose
i=0
for spec in "p1.csv --effect neutral_offset=5 --noise 0.3" \
            "p2.csv --effect twist=15 --noise 0.2 --dof ir,er,ad,ab" \
            "p3.csv --effect matrix_stiffness=0.05 --noise 0.4" \
            "p1.csv --effect wrap_radius=2 --noise 0.2 --side left" \
            "p2.csv --noise 0.3 --drop 0.2"; do
    i=$((i + 1))
    # shellcheck disable=SC2086
    (cd "$tmp" && "$old" simulate --params $spec --seed $i >"$tmp/m$i.csv")
    run "calibrate m$i" calibrate --measured m$i.csv
    run "calibrate m$i json" calibrate --measured m$i.csv --format json --twist
    run "calibrate m$i effect" calibrate --measured m$i.csv --effect neutral_offset --format json
    run "calibrate m$i wrap" calibrate --measured m$i.csv --effect wrap_radius --noise 0.3
    run "diagnose m$i" diagnose m$i.csv
    run "diagnose m$i json" diagnose m$i.csv --format json
done
run "simulate" simulate --params p2.csv --effect twist=10 --noise 0.5 --seed 9
echo "compare_outputs: $pass passed, $fail failed (pst of $ref against $new)"
[ "$fail" -eq 0 ]
