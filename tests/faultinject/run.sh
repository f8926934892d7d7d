#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# run.sh - fault injection over representative pst commands (make faultinject).
#   sh tests/faultinject/run.sh PST SHIM.so WORKDIR [quick|full] [a|b]
# For each command: a clean run records stdout, the output file and the number
# of failure points (fi_shim.c: every allocation and stdio call); then, for
# each point N, the run with FI_FAIL=N must either
#   - exit 0 with stdout and the output file byte-identical to the clean run, or
#   - exit 1 or 2 (no crash) with "pst: " on stderr, no output file left
#     behind and nothing on stdout (a prefix of the clean stdout when the
#     injected failure is a write to stdout itself, which cannot be recalled).
# Never exit 0 with a different result. "quick" skips the slow commands
# (calibrate, diagnose, whatif, population; with FI_GEN_KNEE=path the host
# tool gen_knee too), as make test runs it. A lane, a or b, runs only that
# half of the commands (make faultinject runs the two halves side by side,
# each in its own WORKDIR); without one, all of them.
# Prints per command: points, runs that recovered, runs that failed cleanly,
# then "faultinject: N passed, M failed" (N good runs, M bad ones); exits 1
# on any bad run (its files are kept in WORKDIR). Skipped (0 passed, 0
# failed) where LD_PRELOAD interposition cannot work: not Linux, or a
# sanitizer build (its runtime must come first).
set -u
abs() { (cd "$(dirname "$1")" && echo "$(pwd)/$(basename "$1")"); }
PST=$(abs "$1")
SHIM=$(abs "$2")
GEN_KNEE=${FI_GEN_KNEE:+$(abs "$FI_GEN_KNEE")}
W=$3
MODE=${4:-full}
LANE=${5:-}
in_lane() { [ -z "$LANE" ] || [ "$LANE" = "$1" ]; }
C=$(pwd)/tests/fuzz/corpus
if [ "$(uname -s)" != Linux ] || nm "$PST" 2>/dev/null | grep -q -E '__(asan|tsan|msan)_init|__gcov_'; then
    echo "faultinject: skipped (needs Linux/glibc and a build without sanitizers or coverage)"
    echo "faultinject: 0 passed, 0 failed"
    exit 0
fi
mkdir -p "$W"
rm -f "$W"/*
cd "$W" || exit 1
cp $C/measured/nominal.csv "measured.csv"
"$PST" params > params.csv || exit 1  # the default params file
cp $C/implant/lipped.csv "implant.csv"
cp $C/laxity/nominal.csv "laxity.csv"
total=0
bad=0
BIN=$PST      # the program check runs
MSG='^pst: '  # what its error messages start with
STREAM=0      # 1: a generator that streams to stdout (a failed run may leave part of it)

# check NAME OUTFILE ARGS...: OUTFILE is "-" when the command writes none.
check() {
    name=$1
    ofile=$2
    shift 2
    rm -f "clean.out" "$ofile"
    FI_LOG="log" LD_PRELOAD="$SHIM" "$BIN" "$@" > "clean.out" 2> "clean.err"
    rc=$?
    if [ $rc -ne 0 ]; then
        echo "faultinject: $name: the clean run failed (exit $rc)"; cat "clean.err"; bad=$((bad + 1)); return
    fi
    [ "$ofile" = "-" ] || cp "$ofile" "clean.file"
    n=$(sed -n 's/^points //p' "log")
    i=1; ok=0; failed=0
    while [ "$i" -le "$n" ]; do
        rm -f "$ofile"
        FI_FAIL=$i FI_LOG="log" LD_PRELOAD="$SHIM" "$BIN" "$@" > "run.out" 2> "run.err"
        rc=$?
        why=""
        if [ $rc -eq 0 ]; then
            cmp -s "run.out" "clean.out" || why="exit 0 with a different stdout"
            if [ "$ofile" != "-" ] && ! cmp -s "$ofile" "clean.file"; then
                why="exit 0 with a different $ofile"
            fi
            [ -n "$why" ] || ok=$((ok + 1))
        elif [ $rc -gt 2 ]; then
            why="exit $rc (crash or unexpected status)"
        else
            grep -q "$MSG" "run.err" || why="exit $rc without a message on stderr"
            if [ "$ofile" != "-" ] && [ -e "$ofile" ]; then why="exit $rc left $ofile behind"; fi
            if [ -s "run.out" ] && [ "$STREAM" -eq 0 ]; then
                if grep -q '^failed .* fd 1$' "log"; then
                    s=$(wc -c < "run.out")
                    head -c "$s" "clean.out" | cmp -s - "run.out" || why="exit $rc, stdout not a prefix of the result"
                else
                    why="exit $rc with a partial result on stdout"
                fi
            fi
            [ -n "$why" ] || failed=$((failed + 1))
        fi
        if [ -n "$why" ]; then
            echo "faultinject: $name: point $i ($(sed -n 's/^failed [0-9]* //p' "log")): $why"
            sed 's/^/    stderr: /' "run.err" | head -n 5
            bad=$((bad + 1))
        fi
        i=$((i + 1))
    done
    total=$((total + n))
    printf 'faultinject: %-58s %4d points: %4d exit 0 identical, %4d clean failures\n' "$name" "$n" "$ok" "$failed"
}

in_lane a && check "pst params --params" - params --params params.csv
in_lane a && check "pst implant --implant" - implant --implant implant.csv
in_lane a && check "pst laxity --params --format json" - laxity --params params.csv --format json
in_lane a && check "pst curve --params" - curve --params params.csv --dof er --flexion 30 --torques 1:5:1
in_lane a && check "pst recruit" - recruit --dof ir --flexion 90 --torque 5
in_lane a && check "pst predict --set 1 --laxity" - predict --set 1 --laxity laxity.csv
in_lane a && check "pst simulate --params" - simulate --params params.csv --noise 0.3 --seed 4
in_lane a && check "pst envelope --implant --svg" env.svg envelope --params params.csv --implant implant.csv --svg env.svg
in_lane a && check "pst knee laxity --format json" - knee laxity --format json
if [ "$MODE" != quick ]; then
    in_lane a && check "pst population --trials 20 --dump" dump.csv population --trials 20 --dump dump.csv
    in_lane a && check "pst calibrate --measured -o" fit.csv calibrate --measured measured.csv -o fit.csv
    in_lane b && check "pst calibrate --format json" - calibrate --measured measured.csv --format json
    in_lane a && check "pst whatif --implant" - whatif --params params.csv --implant implant.csv
    in_lane b && check "pst diagnose --svg" diag.svg diagnose measured.csv --svg diag.svg
    # a host tool: tools/gen_knee (make tables), which streams C to stdout
    if [ -n "$GEN_KNEE" ]; then
        BIN=$GEN_KNEE; MSG='^gen_knee: \|^cannot open\|^short row\|^not a number\|^unknown structure\|bundles, want'; STREAM=1
        cp "$C/../../../tables/knee_anchor/ligaments.csv" "$C/../../../tables/knee_anchor/implant.csv" \
            "$C/../../../tables/knee_designs.csv" "$C/../../../tables/knee_adl/gait.csv" \
            "$C/../../../tables/knee_adl/stair_descent.csv" "$C/../../../tables/knee_adl/sit_to_stand.csv" .
        in_lane b && check "tools/gen_knee (make tables)" - ligaments.csv implant.csv knee_designs.csv gait.csv \
            stair_descent.csv sit_to_stand.csv
        BIN=$PST; MSG='^pst: '; STREAM=0
    fi
fi
echo "faultinject: $total failure points injected, $bad bad runs (exit 0 with a changed result, crash, partial output or no message)"
echo "faultinject: $((total - bad)) passed, $bad failed"
[ $bad -eq 0 ]
