#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tests/test_cli.sh - contract tests of the pst command-line tool.
#   sh tests/test_cli.sh PATH_TO_PST_BINARY
# Prints a line per failure and ends with exactly one line "N passed, N failed";
# exits 0 only when nothing failed. Needs POSIX sh, awk, and python3 (for JSON
# and the independent re-implementation of the population sampling).
# No expected model numbers are hard-coded: the geometry may change; the tests
# check formats, counts, consistency between commands, and invariants.

PST=$1
if [ -z "$PST" ] || [ ! -x "$PST" ]; then
    echo "usage: sh tests/test_cli.sh PATH_TO_PST_BINARY" >&2
    echo "0 passed, 1 failed"
    exit 1
fi
case $PST in /*) ;; *) PST=$(pwd)/$PST ;; esac

T=$(mktemp -d "${TMPDIR:-/tmp}/pst_cli.XXXXXX") || { echo "0 passed, 1 failed"; exit 1; }
trap 'rm -rf "$T"' EXIT
trap 'rm -rf "$T"; exit 1' INT TERM HUP

pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
# check DESC COMMAND...: one test, passes when COMMAND succeeds
check() {
    d=$1
    shift
    if "$@"; then ok; else bad "$d"; fi
}
# run ARGS...: run pst; stdout in $T/out, stderr in $T/err, status in $rc
run() {
    "$PST" "$@" >"$T/out" 2>"$T/err"
    rc=$?
}
# run_ok DESC ARGS...: run and count a test that the exit status is 0
run_ok() {
    d=$1
    shift
    run "$@"
    if [ "$rc" -eq 0 ]; then ok; else bad "$d: exit $rc: $(head -n 3 "$T/err")"; fi
}
# expect_fail CODE DESC PATTERN ARGS...: exit CODE, nothing on stdout, stderr
# starts with "pst: " and contains the fixed string PATTERN
expect_fail() {
    want=$1
    d=$2
    pat=$3
    shift 3
    run "$@"
    if [ "$rc" -ne "$want" ]; then
        bad "$d: exit $rc, want $want ($(head -n 1 "$T/err"))"
    elif [ -s "$T/out" ]; then
        bad "$d: printed a partial result on stdout"
    elif ! head -n 1 "$T/err" | grep -q '^pst: '; then
        bad "$d: stderr does not start with 'pst: ': $(head -n 1 "$T/err")"
    elif ! grep -qF -- "$pat" "$T/err"; then
        bad "$d: stderr lacks '$pat': $(head -n 1 "$T/err")"
    else
        ok
    fi
}
same() { cmp -s "$1" "$2"; }
differ() { ! cmp -s "$1" "$2"; }
has_python() { command -v python3 >/dev/null 2>&1; }
# json_check FILE PYTHON_EXPR: the file parses as JSON (as d) and EXPR is true
json_check() {
    has_python || return 1
    python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
sys.exit(0 if eval("(" + sys.argv[2] + "\n)") else 1)
' "$1" "$2"
}

# expected keys of the 40 metrics in the library's order
keys40() {
    for d in ir er ad ab; do
        for f in 0 30 45 60 90; do
            for t in 1 5; do echo "$d,$f,$t"; done
        done
    done
}
keys40 >"$T/keys40"

# ---------------------------------------------------------------- basics ----
run_ok "--version" --version
check "--version prints 'MAJOR.MINOR.PATCH double|float'" \
    grep -qxE '[0-9]+\.[0-9]+\.[0-9]+ (double|float)' "$T/out"
VERSION=$(cat "$T/out")
case $VERSION in *float) FLOAT=1 ;; *) FLOAT=0 ;; esac
run_ok "--help" --help
cp "$T/out" "$T/help"
check "--help prints usage" grep -q '^usage: pst COMMAND' "$T/help"
# the rotation range the solver searches, as the build documents it
range=$(sed -n 's/.*searched from \(-*[0-9][0-9]*\) to \([0-9][0-9]*\) deg.*/\1 \2/p' "$T/help")
ANG_LO=${range% *}
ANG_HI=${range#* }
check "--help gives the searched rotation range ($ANG_LO to $ANG_HI deg)" \
    sh -c '[ -n "$1" ] && [ "$2" -le 0 ] && [ "$3" -gt 0 ]' sh "$range" "$ANG_LO" "$ANG_HI"
check "--help says the population's pc scores are 0" grep -q 'scores 0 (the 16-input dataset with shape variation: pst validate)' "$T/help"
run_ok "help" help
check "pst help = pst --help" same "$T/out" "$T/help"
run_ok "laxity --help" laxity --help
check "laxity --help prints usage" same "$T/out" "$T/help"
expect_fail 2 "no command" "missing command"
expect_fail 2 "unknown command" "frobnicate" frobnicate
expect_fail 2 "--version with an argument" "" --version extra

# ---------------------------------------------------------- usage errors ----
expect_fail 2 "unknown option" "--bogus" laxity --bogus
expect_fail 2 "unknown option =form" "--bogus" laxity --bogus=1
expect_fail 2 "option of another command" "--trials" laxity --trials 5
expect_fail 2 "positional argument" "extra" laxity extra
expect_fail 2 "option without value" "--side" laxity --side
expect_fail 2 "option given twice" "twice" laxity --side left --side right
expect_fail 2 "bad --side" "up" laxity --side up
expect_fail 2 "bad --format" "xml" laxity --format xml
expect_fail 2 "curve without --dof" "--dof" curve --flexion 0
expect_fail 2 "curve without --flexion" "--flexion" curve --dof ir
expect_fail 2 "curve bad --dof" "flex" curve --dof flex --flexion 0
expect_fail 2 "curve --flexion not a number" "abc" curve --dof ir --flexion abc
expect_fail 2 "curve --flexion trailing junk" "10x" curve --dof ir --flexion 10x
expect_fail 2 "curve --flexion empty" "--flexion" curve --dof ir --flexion ""
expect_fail 2 "curve --flexion nan" "nan" curve --dof ir --flexion nan
expect_fail 2 "curve --flexion inf" "inf" curve --dof ir --flexion inf
expect_fail 2 "curve --flexion 1e999" "1e999" curve --dof ir --flexion 1e999
expect_fail 2 "curve --flexion above range" "200" curve --dof ir --flexion 200
expect_fail 2 "curve --flexion below range" "-46" curve --dof ir --flexion -46
expect_fail 2 "curve --torques start 0" "--torques" curve --dof ir --flexion 0 --torques 0:5:1
expect_fail 2 "curve --torques two fields" "--torques" curve --dof ir --flexion 0 --torques 1:5
expect_fail 2 "curve --torques four fields" "--torques" curve --dof ir --flexion 0 --torques 1:5:1:1
expect_fail 2 "curve --torques not numbers" "--torques" curve --dof ir --flexion 0 --torques a:5:1
expect_fail 2 "curve --torques step 0" "--torques" curve --dof ir --flexion 0 --torques 1:5:0
expect_fail 2 "curve --torques stop < start" "--torques" curve --dof ir --flexion 0 --torques 5:1:1
expect_fail 2 "curve --torques above max torque" "--torques" curve --dof ir --flexion 0 --torques 1:60:1
expect_fail 2 "curve --torques too many points" "points" curve --dof ir --flexion 0 --torques 0.1:50:0.1
expect_fail 2 "recruit without --torque" "--torque" recruit --dof er --flexion 0
expect_fail 2 "recruit --torque 0" "--torque" recruit --dof er --flexion 0 --torque 0
expect_fail 2 "recruit --torque negative" "--torque" recruit --dof er --flexion 0 --torque -1
expect_fail 2 "recruit --torque above max" "--torque" recruit --dof er --flexion 0 --torque 51
expect_fail 2 "recruit --torque junk" "5x" recruit --dof er --flexion 0 --torque 5x
expect_fail 2 "population --trials 1" "--trials" population --trials 1
expect_fail 2 "population --trials 100001" "--trials" population --trials 100001
expect_fail 2 "population --trials 2.5" "--trials" population --trials 2.5
expect_fail 2 "population --trials -5" "--trials" population --trials -5
expect_fail 2 "population --seed -1" "--seed" population --seed -1
expect_fail 2 "population --seed abc" "--seed" population --seed abc
expect_fail 2 "population --params (not an option)" "--params" population --params x
expect_fail 2 "demo takes no options" "--side" demo --side left
expect_fail 2 "params --side (not an option)" "--side" params --side left

# ---------------------------------------------------------------- laxity ----
# csv_laxity_ok FILE: header, the 40 keys in order, status words, ok angles
# "%.4f" inside the searched range (>= 0 unless the build searches below
# neutral, see --help), empty angle otherwise, no nan
csv_laxity_ok() {
    awk -F, -v keys="$T/keys40" -v lo="$ANG_LO" -v hi="$ANG_HI" '
    NR == 1 { if ($0 != "dof,flexion_deg,torque_Nm,angle_deg,status") { print "header: " $0; bad = 1 }; next }
    {
        if ((getline k < keys) <= 0) { print "extra row " NR; bad = 1; next }
        if (NF != 5) { print "row " NR ": " NF " fields"; bad = 1 }
        if ($1 "," $2 "," $3 != k) { print "row " NR ": key " $1 "," $2 "," $3 " want " k; bad = 1 }
        if ($5 == "ok") {
            if ($4 !~ /^-?[0-9]+\.[0-9][0-9][0-9][0-9]$/ || $4 + 0 < lo || $4 + 0 > hi) { print "row " NR ": angle " $4; bad = 1 }
            nok++
        } else if ($5 == "unreached" || $5 == "preloaded") {
            if ($4 != "") { print "row " NR ": angle not empty for " $5; bad = 1 }
        } else { print "row " NR ": status " $5; bad = 1 }
    }
    END { if (NR != 41) { print "rows " NR - 1; bad = 1 }; if (nok < 1) { print "no ok row"; bad = 1 }; exit bad }' "$1" >&2
}
run_ok "laxity" laxity
cp "$T/out" "$T/lax_right.csv"
check "laxity CSV: header, 40 rows in metric order, valid angles/statuses" csv_laxity_ok "$T/lax_right.csv"
check "laxity CSV has no nan" sh -c '! grep -qi nan "$1"' sh "$T/lax_right.csv"
run_ok "laxity --side left" laxity --side left
cp "$T/out" "$T/lax_left.csv"
check "laxity left = right (mirror symmetry)" same "$T/lax_left.csv" "$T/lax_right.csv"
run_ok "laxity --side=right --format=csv" laxity --side=right --format=csv
check "laxity explicit defaults = defaults" same "$T/out" "$T/lax_right.csv"
run_ok "laxity --format json" laxity --format json
cp "$T/out" "$T/lax.json"
check "laxity JSON parses with side right and 40 metrics" \
    json_check "$T/lax.json" 'd["side"] == "right" and len(d["metrics"]) == 40'
check "laxity JSON null angle exactly when status is not ok" json_check "$T/lax.json" \
    'all((m["angle_deg"] is None) == (m["status"] != "ok") for m in d["metrics"])'
check "laxity JSON = CSV (keys, angles, statuses)" json_check "$T/lax.json" '
[(m["dof"], m["flexion_deg"], m["torque_Nm"], m["angle_deg"], m["status"]) for m in d["metrics"]] ==
[(r[0], float(r[1]), float(r[2]), float(r[3]) if r[3] else None, r[4])
 for r in (l.rstrip("\n").split(",") for l in open(sys.argv[1].replace("lax.json", "lax_right.csv")).readlines()[1:])]'
run_ok "laxity left JSON" laxity --side left --format json
check "laxity left JSON says left" json_check "$T/out" 'd["side"] == "left"'

# ----------------------------------------------------------------- curve ----
# curve_ok FILE COUNT: header, COUNT rows, angles "%.4f" in the searched range
# or empty, reached angles non-decreasing (1e-4 slack for the printed
# rounding), empty ones only before (preloaded) or after (unreached) them
curve_ok() {
    awk -F, -v n="$2" -v lo="$ANG_LO" -v hi="$ANG_HI" '
    NR == 1 { if ($0 != "torque_Nm,angle_deg") { print "header: " $0; bad = 1 }; next }
    {
        if (NF != 2) { print "row " NR ": " NF " fields"; bad = 1 }
        if ($1 !~ /^[0-9.e+-]+$/ || $1 + 0 <= 0) { print "row " NR ": torque " $1; bad = 1 }
        if (NR > 2 && !($1 + 0 > prev_t)) { print "row " NR ": torque not increasing"; bad = 1 }
        prev_t = $1 + 0
        if ($2 == "") { if (seen) empty = 1; next }
        if (empty) { print "row " NR ": reached after an unreached torque"; bad = 1 }
        if ($2 !~ /^-?[0-9]+\.[0-9][0-9][0-9][0-9]$/ || $2 + 0 < lo || $2 + 0 > hi) { print "row " NR ": angle " $2; bad = 1 }
        if (seen && $2 + 0 < prev - 1e-4) { print "row " NR ": angle decreases " prev " -> " $2; bad = 1 }
        prev = $2 + 0; seen = 1
    }
    END { if (NR - 1 != n) { print "rows " NR - 1 " want " n; bad = 1 }; exit bad }' "$1" >&2
}
run_ok "curve ir 0" curve --dof ir --flexion 0
cp "$T/out" "$T/curve.csv"
check "curve default: header, 20 rows, monotone angles" curve_ok "$T/curve.csv" 20
awk 'BEGIN { print "torque_Nm"; for (i = 1; i <= 20; i++) printf "%g\n", 0.25 * i }' >"$T/want_t"
cut -d, -f1 "$T/curve.csv" >"$T/got_t"
check "curve default torques are 0.25, 0.5, ..., 5" same "$T/got_t" "$T/want_t"
check "curve default: at least one torque reached" sh -c 'awk -F, "NR > 1 && \$2 != \"\"" "$1" | grep -q .' sh "$T/curve.csv"
run_ok "curve ir 0 left" curve --dof ir --flexion 0 --side left
check "curve left = right" same "$T/out" "$T/curve.csv"
for dof in ir er ad ab; do
    for f in 0 90; do
        run_ok "curve $dof $f 1:50:1" curve --dof "$dof" --flexion "$f" --torques 1:50:1
        check "curve $dof $f 1:50:1: 50 rows, monotone" curve_ok "$T/out" 50
        empty=$(awk -F, 'NR > 1 && $2 == ""' "$T/out" | wc -l | tr -d ' ')
        noted=$(sed -n 's/^pst: \([0-9][0-9]*\) of 50 torques.*/\1/p' "$T/err" | awk '{ s += $1 } END { print s + 0 }')
        check "curve $dof $f: stderr notes count the $empty empty angles" [ "$empty" = "$noted" ]
        # the solver per torque is independent: curve at 1 and 5 N*m = laxity metrics
        run_ok "curve $dof $f 1:5:4" curve --dof "$dof" --flexion "$f" --torques 1:5:4
        tail -n +2 "$T/out" | cut -d, -f2 >"$T/c15"
        grep "^$dof,$f," "$T/lax_right.csv" | cut -d, -f4 >"$T/l15"
        check "curve $dof $f at 1 and 5 N*m = laxity metrics" same "$T/c15" "$T/l15"
    done
done
run_ok "curve 0.1:1:0.1" curve --dof er --flexion 30 --torques 0.1:1:0.1
check "curve 0.1:1:0.1 gives 10 points" curve_ok "$T/out" 10
check "curve 0.1:1:0.1 ends at 1" [ "$(tail -n 1 "$T/out" | cut -d, -f1)" = 1 ]
run_ok "curve 2:2:1" curve --dof er --flexion 30 --torques 2:2:1
check "curve 2:2:1 gives 1 point" curve_ok "$T/out" 1
run_ok "curve 1:5:1.5" curve --dof er --flexion 30 --torques 1:5:1.5
check "curve 1:5:1.5 gives 1, 2.5, 4" [ "$(tail -n +2 "$T/out" | cut -d, -f1 | tr '\n' ' ')" = "1 2.5 4 " ]
run_ok "curve --flexion -45 (range end)" curve --dof ab --flexion -45
run_ok "curve --flexion 135 (range end)" curve --dof ab --flexion 135
run_ok "curve --flexion 1e1" curve --dof er --flexion 1e1 --torques 5:5:1
run_ok "curve JSON" curve --dof ir --flexion 0 --format json
check "curve JSON parses with 20 points and the CSV's angles" json_check "$T/out" '
len(d["points"]) == 20 and d["dof"] == "ir" and d["flexion_deg"] == 0 and
[("%.4f" % p["angle_deg"]) if p["angle_deg"] is not None else "" for p in d["points"]] ==
[l.rstrip("\n").split(",")[1] for l in open(sys.argv[1].rsplit("/", 1)[0] + "/curve.csv").readlines()[1:]]'

# --------------------------------------------------------------- recruit ----
# recruit_ok FILE: header, sectors 1..6, forces "%.3f" >= 0, some force > 0
recruit_ok() {
    awk -F, '
    NR == 1 { if ($0 != "sector,force_N") { print "header: " $0; bad = 1 }; next }
    {
        if (NF != 2 || $1 != NR - 1) { print "row " NR ": " $0; bad = 1 }
        if ($2 !~ /^[0-9]+\.[0-9][0-9][0-9]$/) { print "row " NR ": force " $2; bad = 1 }
        if ($2 + 0 > 0) pos = 1
    }
    END { if (NR != 7) { print "rows " NR - 1; bad = 1 }; if (!pos) { print "no force"; bad = 1 }; exit bad }' "$1" >&2
}
largest_sector() { awk -F, 'NR > 1 && (best == "" || $2 + 0 > max) { max = $2 + 0; best = $1 } END { print best }' "$1"; }
run_ok "recruit er 0 5" recruit --dof er --flexion 0 --torque 5
cp "$T/out" "$T/rec.csv"
check "recruit CSV: header and 6 sector rows" recruit_ok "$T/rec.csv"
s=$(largest_sector "$T/rec.csv")
check "recruit ER 5 N*m 0 deg: sector 1 carries the largest force (got sector $s)" [ "$s" = 1 ]
run_ok "recruit ir 90 5" recruit --dof ir --flexion 90 --torque 5
check "recruit IR 5 N*m 90 deg: 6 rows" recruit_ok "$T/out"
run_ok "recruit left" recruit --dof er --flexion 0 --torque 5 --side left
check "recruit left = right" same "$T/out" "$T/rec.csv"
run_ok "recruit JSON" recruit --dof er --flexion 0 --torque 5 --format json
cp "$T/out" "$T/rec.json"
check "recruit JSON parses: 6 sectors equal to the CSV" json_check "$T/rec.json" '
d["dof"] == "er" and d["flexion_deg"] == 0 and d["torque_Nm"] == 5 and
[(s["sector"], "%.3f" % s["force_N"]) for s in d["sectors"]] ==
[tuple([int(l.split(",")[0]), l.split(",")[1].strip()]) for l in open(sys.argv[1].replace(".json", ".csv")).readlines()[1:]]'
run_ok "curve er 0 at 5" curve --dof er --flexion 0 --torques 5:5:1
a=$(tail -n 1 "$T/out" | cut -d, -f2)
check "recruit JSON angle = curve angle at that torque ($a)" json_check "$T/rec.json" "'%.4f' % d['angle_deg'] == '$a'"

# -------------------------------------------------------------- params ----
run_ok "params" params
cp "$T/out" "$T/default_params.csv"
check "params: header then 18 name,value rows with numeric values" awk -F, '
    NR == 1 { if ($0 != "name,value") bad = 1; next }
    { if (NF != 2 || $2 !~ /^-?[0-9.]+(e[+-]?[0-9]+)?$/) bad = 1; n++ }
    END { exit bad || n != 18 }' "$T/default_params.csv"
check "params: all keys, in order" [ "$(tail -n +2 "$T/default_params.csv" | cut -d, -f1 | tr '\n' ' ')" = \
    "k1 k2 k3 k4 k5 k6 p1 p2 p3 p4 p5 p6 twist_deg pc1 pc2 pc3 pc4 head_diameter_mm " ]
run_ok "laxity --params (pst params output)" laxity --params "$T/default_params.csv"
check "pst params fed back reproduces the default laxity exactly" same "$T/out" "$T/lax_right.csv"
run_ok "params --params (round trip)" params --params "$T/default_params.csv"
check "params --params of the defaults prints the defaults" same "$T/out" "$T/default_params.csv"
run_ok "recruit --params defaults" recruit --dof er --flexion 0 --torque 5 --params "$T/default_params.csv"
check "recruit with the default params file = without" same "$T/out" "$T/rec.csv"
run_ok "curve --params defaults" curve --dof ir --flexion 0 --params "$T/default_params.csv"
check "curve with the default params file = without" same "$T/out" "$T/curve.csv"

# the defaults again, with comments, blank lines, CRLF, blanks and no header
{
    printf '# a specimen\r\n\r\n'
    tail -n +2 "$T/default_params.csv" | awk -F, '{ printf "  %s ,\t%s  \r\n", $1, $2 } NR == 5 { printf "   # indented comment\r\n\r\n" }'
} >"$T/crlf.csv"
run_ok "params file with comments, blank lines, CRLF, blanks" laxity --params "$T/crlf.csv"
check "that file reproduces the default laxity" same "$T/out" "$T/lax_right.csv"
# one value changed: the output changes
sed 's/^k1,.*/k1,150/' "$T/default_params.csv" >"$T/k1.csv"
run_ok "params file with k1 changed" laxity --params "$T/k1.csv"
check "changing k1 changes the laxity output" differ "$T/out" "$T/lax_right.csv"
check "changed output is still a valid laxity table" csv_laxity_ok "$T/out"
printf 'name,value\np5,1.2\n' >"$T/p5.csv"
run_ok "params file with only p5" laxity --params "$T/p5.csv"
check "changing p5 changes the laxity output" differ "$T/out" "$T/lax_right.csv"
run_ok "params with only p5 echoes" params --params "$T/p5.csv"
sed 's/^p5,.*/p5,1.2/' "$T/default_params.csv" >"$T/want_p5"
check "params --params: p5 set, the rest default" same "$T/out" "$T/want_p5"
printf 'head_diameter_mm,40\n' >"$T/head.csv"
run_ok "params file with head_diameter_mm 40" laxity --params "$T/head.csv"
check "changing head_diameter_mm changes the laxity output" differ "$T/out" "$T/lax_right.csv"
printf 'twist_deg,0\npc1,0\npc2,-0\npc3,0.0\npc4,0e0\n' >"$T/pc0.csv"
run_ok "params file with pc scores 0 and twist 0" laxity --params "$T/pc0.csv"
check "changing twist_deg changes the laxity output" differ "$T/out" "$T/lax_right.csv"
printf '' >"$T/empty.csv"
# a file that sets no key is an error (a failed export must not become the nominal patient)
expect_fail 1 "empty params file refused" "sets no key" laxity --params "$T/empty.csv"
expect_fail 1 "params /dev/null refused" "sets no key" laxity --params /dev/null
printf 'name,value' >"$T/hdr.csv"
expect_fail 1 "header-only params file refused" "sets no key" laxity --params "$T/hdr.csv"

# perr LINE KEY PATTERN CONTENT...: a params file (lines given as arguments)
# whose error is on LINE: exit 1, nothing on stdout, "FILE:LINE:", the key
perr() {
    line=$1
    key=$2
    what=$3
    shift 3
    f=$T/bad.csv
    : >"$f"
    for l in "$@"; do printf '%s\n' "$l" >>"$f"; done
    expect_fail 1 "params $what (line $line)" "$f:$line: " laxity --params "$f"
    check "params $what: message names the key $key" grep -qF -- "$key" "$T/err"
}
perr 3 foo "unknown key" "name,value" "k1,60" "foo,1"
perr 4 k1 "duplicate key" "k1,60" "k2,60" "# c" "k1,61"
perr 2 k2 "non-number" "k1,60" "k2,abc"
perr 2 k2 "number with junk" "k1,60" "k2,5 N"
perr 1 k3 "hexadecimal" "k3,0x10"
perr 2 p1 "nan" "" "p1,nan"
check "nan message says 'not a finite number'" grep -qF 'p1: "nan" is not a finite number' "$T/err"
perr 2 p2 "inf" "# c" "p2,inf"
perr 1 p2 "1e999" "p2,1e999"
perr 4 p3 "out of range" "name,value" "k1,60" "" "p3,2.5"
check "out-of-range message is exactly 'FILE:4: p3 = 2.5 is outside [0.2, 1.6]'" \
    [ "$(cat "$T/err")" = "pst: $T/bad.csv:4: p3 = 2.5 is outside [0.2, 1.6]" ]
perr 1 k1 "k1 = 0 (outside (0, 400])" "k1,0"
perr 1 k6 "k6 above 400" "k6,400.5"
perr 1 twist_deg "twist out of range" "twist_deg,91"
perr 1 head_diameter_mm "head diameter out of range" "head_diameter_mm,10"
perr 1 pc2 "pc out of range" "pc2,4"
perr 2 k4 "missing value (comma)" "k1,60" "k4,"
perr 2 k4 "missing value (no comma)" "k1,60" "k4"
perr 2 k5 "extra field" "k1,60" "k5,1,2"
perr 7 pc1 "pc not a number" "name,value" "k1,60" "k2,60" "k3,60" "k4,60" "k5,60" "pc1,0.5x"
check "bad pc message is exactly as specified" [ "$(cat "$T/err")" = \
    "pst: $T/bad.csv:7: pc1: \"0.5x\" is not a number" ]
expect_fail 1 "params error via curve" "$T/bad.csv:7:" curve --dof ir --flexion 0 --params "$T/bad.csv"
expect_fail 1 "params error via recruit" "$T/bad.csv:7:" recruit --dof ir --flexion 0 --torque 1 --params "$T/bad.csv"
expect_fail 1 "params error via params" "$T/bad.csv:7:" params --params "$T/bad.csv"
perr 2 "name" "header not on the first line" "k1,60" "name,value"
printf 'name,value\r\nk1,60\r\n\r\np3,9\r\n' >"$T/crlf_bad.csv"
expect_fail 1 "CRLF params file error" "$T/crlf_bad.csv:4: p3 = 9 is outside" laxity --params "$T/crlf_bad.csv"
expect_fail 1 "missing params file" "$T/nonexistent.csv" laxity --params "$T/nonexistent.csv"
# a 70 mm sphere swallows the nominal attachments: pst_capsule_init fails
printf 'head_diameter_mm,70\n' >"$T/big.csv"
expect_fail 1 "capsule error (70 mm head)" "pst: capsule: " laxity --params "$T/big.csv"
# usage errors are found before the params file is read
expect_fail 2 "usage error wins over a bad params file" "--side" laxity --params "$T/bad.csv" --side up

# a very soft, slack capsule: nothing is reached
printf 'k1,0.01\nk2,0.01\nk3,0.01\nk4,0.01\nk5,0.01\nk6,0.01\np1,0.2\np2,0.2\np3,0.2\np4,0.2\np5,0.2\np6,0.2\n' >"$T/soft.csv"
expect_fail 1 "recruit at an unreached torque" "unreached" recruit --dof er --flexion 0 --torque 50 --params "$T/soft.csv"
run_ok "curve on a soft capsule" curve --dof er --flexion 0 --torques 40:50:5 --params "$T/soft.csv"
check "unreached curve points have empty angles" [ "$(tail -n +2 "$T/out" | tr '\n' ' ')" = "40, 45, 50, " ]
check "curve notes 'pst: 3 of 3 torques not reached within N deg'" \
    grep -qE '^pst: 3 of 3 torques not reached within [0-9]+ deg$' "$T/err"
run_ok "laxity on a soft capsule" laxity --params "$T/soft.csv" --format json
check "unreached metrics: status unreached and angle null" json_check "$T/out" \
    'any(m["status"] == "unreached" and m["angle_deg"] is None for m in d["metrics"])'

# ------------------------------------------------------------ population ----
# pop_ok FILE TRIALS: header, the 40 keys, numbers, 0 <= n <= TRIALS, sd >= 0
pop_ok() {
    awk -F, -v keys="$T/keys40" -v trials="$2" '
    NR == 1 { if ($0 != "dof,flexion_deg,torque_Nm,mean_deg,sd_deg,n") { print "header: " $0; bad = 1 }; next }
    {
        if ((getline k < keys) <= 0) { print "extra row"; bad = 1; next }
        if (NF != 6) { print "row " NR ": " NF " fields"; bad = 1 }
        if ($1 "," $2 "," $3 != k) { print "row " NR ": key"; bad = 1 }
        if ($6 !~ /^[0-9]+$/ || $6 + 0 > trials) { print "row " NR ": n " $6; bad = 1 }
        if ($6 + 0 > 0 && ($4 !~ /^-?[0-9]+\.[0-9][0-9][0-9][0-9]$/)) { print "row " NR ": mean " $4; bad = 1 }
        if ($6 + 0 == 0 && $4 != "") { print "row " NR ": mean without trials"; bad = 1 }
        if ($6 + 0 > 1 && ($5 !~ /^[0-9]+\.[0-9][0-9][0-9][0-9]$/)) { print "row " NR ": sd " $5; bad = 1 }
        if ($6 + 0 > 0) nok++
    }
    END { if (NR != 41) { print "rows " NR - 1; bad = 1 }; if (nok < 1) { print "no metric with trials"; bad = 1 }; exit bad }' "$1" >&2
}
run_ok "population --trials 40" population --trials 40
cp "$T/out" "$T/pop_a.csv"
check "population CSV: header, 40 rows, n <= trials" pop_ok "$T/pop_a.csv" 40
run_ok "population --trials 40 --seed 1" population --trials 40 --seed 1
check "population default seed is 1" same "$T/out" "$T/pop_a.csv"
run_ok "population again" population --trials 40
check "same seed -> identical output" same "$T/out" "$T/pop_a.csv"
run_ok "population --seed 2" population --trials 40 --seed 2
check "different seed -> different output" differ "$T/out" "$T/pop_a.csv"
check "seed 2 output valid" pop_ok "$T/out" 40
run_ok "population left" population --trials 40 --side left
check "population left = right" same "$T/out" "$T/pop_a.csv"
run_ok "population --trials 2" population --trials 2 --seed 9
check "population of 2 trials valid" pop_ok "$T/out" 2
run_ok "population default (500 trials)" population --format json
check "population JSON: trials 500, seed 1, 40 metrics, pcs note" json_check "$T/out" '
d["trials"] == 500 and d["seed"] == 1 and len(d["metrics"]) == 40 and
d["pcs"] == "0 (Table 4.2 population; shape variation: pst validate)" and
all(0 <= m["n"] <= 500 and isinstance(m["n"], int) for m in d["metrics"])'
check "population JSON: mean/sd null exactly when n is too small" json_check "$T/out" '
all((m["mean_deg"] is None) == (m["n"] == 0) and (m["sd_deg"] is None) == (m["n"] < 2) for m in d["metrics"])'
run_ok "population JSON --trials 40" population --trials 40 --format json
check "population JSON = CSV" json_check "$T/out" '
[(m["dof"], m["flexion_deg"], m["torque_Nm"], m["mean_deg"], m["sd_deg"], m["n"]) for m in d["metrics"]] ==
[(r[0], float(r[1]), float(r[2]), float(r[3]) if r[3] else None, float(r[4]) if r[4] else None, int(r[5]))
 for r in (l.rstrip("\n").split(",") for l in open(sys.argv[1].rsplit("/", 1)[0] + "/pop_a.csv").readlines()[1:])]'
run_ok "population --seed 2^53-1" population --trials 2 --seed 9007199254740991 --format json
check "population JSON carries a large seed exactly" json_check "$T/out" 'd["seed"] == 9007199254740991'
expect_fail 2 "population --seed 2^53" "--seed" population --seed 9007199254740992

# --dump: the sampled trials; checked against an independent Python
# implementation of the documented algorithm (SplitMix64 -> xoshiro256**,
# Fisher-Yates per input, one draw per stratum, statistics.NormalDist quantile)
run_ok "population --dump" population --trials 50 --seed 7 --dump "$T/dump.csv"
cp "$T/out" "$T/pop_dump_out.csv"
run_ok "population without --dump" population --trials 50 --seed 7
check "--dump does not change the summary" same "$T/out" "$T/pop_dump_out.csv"
check "dump: header and 50 numbered rows of 13 numeric fields" awk -F, '
    NR == 1 { if ($0 != "trial,k1,k2,k3,k4,k5,k6,p1,p2,p3,p4,p5,p6") bad = 1; next }
    { if (NF != 13 || $1 != NR - 1) bad = 1
      for (i = 2; i <= 13; i++) if ($i !~ /^[0-9.]+(e[+-]?[0-9]+)?$/) bad = 1 }
    END { exit bad || NR != 51 }' "$T/dump.csv"
lhs_check() {
    has_python || return 1
    python3 - "$T/dump.csv" "$T/default_params.csv" "$FLOAT" <<'PYEOF'
import sys
from statistics import NormalDist
dump, params, is_float = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
rows = [l.strip().split(",") for l in open(dump)][1:]
n = len(rows)
nominal = dict(l.strip().split(",") for l in open(params) if not l.startswith("name,"))
mean = [float(nominal["k%d" % (i + 1)]) for i in range(6)] + [float(nominal["p%d" % (i + 1)]) for i in range(6)]
sd = [15.0] * 6 + [0.05] * 6          # Table 4.2
M = (1 << 64) - 1
def rotl(x, k): return ((x << k) | (x >> (64 - k))) & M
state = 7
def splitmix():
    global state
    state = (state + 0x9E3779B97F4A7C15) & M
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M
    return z ^ (z >> 31)
s = [splitmix() for _ in range(4)]
def nxt():
    r = (rotl((s[1] * 5) & M, 7) * 9) & M
    t = (s[1] << 17) & M
    s[2] ^= s[0]; s[3] ^= s[1]; s[1] ^= s[2]; s[0] ^= s[3]; s[2] ^= t; s[3] = rotl(s[3], 45)
    return r
def below(b):
    th = ((1 << 64) - b) % b
    while True:
        r = nxt()
        if r >= th: return r % b
nd = NormalDist()
tol = 1e-6 if is_float else 1e-12
bad = 0
for j in range(12):
    perm = list(range(n))
    for i in range(n - 1, 0, -1):
        r = below(i + 1)
        perm[i], perm[r] = perm[r], perm[i]
    strata = []
    for t in range(n):
        u = 0.025 + (0.975 - 0.025) * (perm[t] + (nxt() >> 11) * 2.0 ** -53) / n
        want = mean[j] + sd[j] * nd.inv_cdf(u)
        got = float(rows[t][j + 1])
        if abs(got - want) > tol * abs(want):
            bad += 1
            if bad < 5: print("trial %d input %d: got %r want %r" % (t + 1, j, got, want), file=sys.stderr)
        # Latin hypercube: one value per stratum of the 95 % truncated normal
        strata.append((nd.cdf((got - mean[j]) / sd[j]) - 0.025) / 0.95 * n)
    strata.sort()
    if any(not (i - 1e-3 <= k < i + 1 + 1e-3) for i, k in enumerate(strata)):
        bad += 1
        print("input %d: not one value per stratum" % j, file=sys.stderr)
sys.exit(1 if bad else 0)
PYEOF
}
check "dump = independent Python LHS (RNG, permutation, quantile) and one value per stratum" lhs_check
expect_fail 1 "--dump to an unwritable path" "$T/no/such/dir.csv" population --trials 2 --dump "$T/no/such/dir.csv"

# the summary recomputed from the dumped trials: each trial as a params file
# through `pst laxity`, then mean, sample SD (n - 1) and n over the ok trials
run_ok "population --trials 6 --seed 3 --dump" population --trials 6 --seed 3 --dump "$T/dump6.csv"
cp "$T/out" "$T/pop6.csv"
allok=1
: >"$T/trial_lax"
for t in 1 2 3 4 5 6; do
    awk -F, -v t="$t" 'NR == 1 { for (i = 2; i <= NF; i++) name[i] = $i } NR == t + 1 { for (i = 2; i <= NF; i++) print name[i] "," $i }' \
        "$T/dump6.csv" >"$T/trial.csv"
    "$PST" laxity --params "$T/trial.csv" >"$T/trial_out" 2>"$T/err" || allok=0
    tail -n +2 "$T/trial_out" >>"$T/trial_lax"
done
check "each dumped trial runs through laxity --params" [ "$allok" = 1 ]
pop_recompute() {
    has_python || return 1
    python3 - "$T/trial_lax" "$T/pop6.csv" <<'PYEOF'
import sys, statistics
rows = [l.rstrip("\n").split(",") for l in open(sys.argv[1])]
pop = [l.rstrip("\n").split(",") for l in open(sys.argv[2])][1:]
bad = 0
for i, p in enumerate(pop):
    vals = [float(r[3]) for r in rows[i::40] if r[4] == "ok"]
    if int(p[5]) != len(vals) or len(rows[i::40]) != 6:
        bad += 1; print("metric %d: n %s want %d" % (i, p[5], len(vals)), file=sys.stderr); continue
    if vals and abs(float(p[3]) - statistics.mean(vals)) > 2e-4:
        bad += 1; print("metric %d: mean %s want %.5f" % (i, p[3], statistics.mean(vals)), file=sys.stderr)
    if len(vals) > 1 and abs(float(p[4]) - statistics.stdev(vals)) > 2e-4:
        bad += 1; print("metric %d: sd %s want %.5f" % (i, p[4], statistics.stdev(vals)), file=sys.stderr)
sys.exit(1 if bad else 0)
PYEOF
}
check "population mean / sample SD / n = those of the dumped trials' laxity" pop_recompute

# ------------------------------------------------------- demo, selftest ----
run_ok "demo" demo
check "demo prints the version" grep -qF "$VERSION" "$T/out"
check "demo prints the measured laxity rows IR/ER/Ad/Ab" sh -c 'for r in IR ER Ad Ab; do grep -qE "^  $r +[0-9-]" "$1" || exit 1; done' sh "$T/out"
check "demo: the predicted capsule with its self-check" sh -c 'grep -q "^2. Predicted capsule" "$1" && grep -q "self-check:" "$1" && grep -q "deg RMS over [0-9]* metrics" "$1" && grep -q "not informed by this laxity" "$1"' sh "$T/out"
check "demo: the calibrated capsule with its uncertainty" sh -c 'grep -q "^3. Calibrated capsule" "$1" && grep -qE "^   k1 +[0-9.]+ N/mm +\+- " "$1"' sh "$T/out"
check "demo: the envelope decision with both margins" sh -c 'grep -qE "^   anterior .*margin [-+]" "$1" && grep -qE "^   posterior .*margin [-+]" "$1" && grep -qE "^   Decision: (INSIDE|AT RISK|NO DECISION)" "$1"' sh "$T/out"
check "demo: what would change it (the best what-if)" grep -qE "^   (best: |no single change)" "$T/out"
check "demo: decision support, not dissertation terms" sh -c '! grep -qE "Table 4|L_ref|Chapter" "$1"' sh "$T/out"
check "demo prints no nan" sh -c '! grep -qi nan "$1"' sh "$T/out"
run_ok "selftest" selftest
check "selftest: 0 failed" grep -qx 'selftest: 0 failed' "$T/out"

# ------------------------------------------- Chapter 4: shape, predict, validate ----
run_ok "shape" shape
check "shape: header + mean + 8 Table 4.1 rows" sh -c '[ "$(wc -l <"$1")" -eq 10 ]' sh "$T/out"
check "shape: mean row is the nominal orientation" grep -q '^mean,137.90,18.50,124.10,0.00,' "$T/out"
check "shape: every Table 4.1 entry within 0.3 deg" has_python
python3 -c '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
worst = max(abs(float(r[a]) - float(r["text_" + a])) for r in rows
            for a in ("rim_inclination_deg", "rim_version_deg", "femoral_inclination_deg", "femoral_version_deg"))
sys.exit(0 if worst <= 0.3 else 1)' "$T/out" && ok || bad "shape: Table 4.1 within 0.3 deg"
run_ok "shape json" shape --format json
check "shape JSON: synthetic, 156 hips, fractions within 1 point, max diff <= 0.3" json_check "$T/out" '
d["synthetic"] is True and d["cohort_size"] == 156 and d["max_abs_diff_deg"] <= 0.3 and
all(abs(a - b) <= 0.01 for a, b in zip(d["variance_fraction"], (0.368, 0.180, 0.130, 0.091))) and len(d["rows"]) == 9'
run_ok "shape --pcs 1,0,0,0" shape --pcs 1,0,0,0
check "shape --pcs: one row" sh -c '[ "$(wc -l <"$1")" -eq 2 ] && grep -q "^pcs," "$1"' sh "$T/out"
expect_fail 2 "shape --pcs out of range" "outside [-3, 3]" shape --pcs 3.5,0,0,0
expect_fail 2 "shape --pcs too few" "exactly 4" shape --pcs 1,2
expect_fail 2 "shape --pcs nan" "finite number" shape --pcs nan,0,0,0
expect_fail 2 "shape --pcs empty score" "not a number" shape --pcs 1,,0,0

# a specimen away from the mean, with shape variation
printf 'k1,75\nk3,45\np2,0.76\np5,0.45\npc1,1\npc3,-0.5\n' >"$T/spec.csv"
run_ok "laxity of a specimen with pc scores" laxity --params "$T/spec.csv"
cp "$T/out" "$T/spec_lax.csv"
run_ok "laxity of the default" laxity
cp "$T/out" "$T/def_lax.csv"
check "pc scores change the laxity" differ "$T/spec_lax.csv" "$T/def_lax.csv"
run_ok "predict set 1 (specimen)" predict --set 1 --laxity "$T/spec_lax.csv" --pcs 1,0,-0.5,0
cp "$T/out" "$T/pred.csv"
check "predict CSV: name,value + k1..k6, p1..p6, pc1..pc4" sh -c '
[ "$(grep -v "^#" "$1" | cut -d, -f1 | tr "\n" " ")" = "name k1 k2 k3 k4 k5 k6 p1 p2 p3 p4 p5 p6 pc1 pc2 pc3 pc4 " ]' sh "$T/pred.csv"
run_ok "predicted params feed back into laxity" laxity --params "$T/pred.csv"
check "re-simulated set-1 laxity within 2 deg RMS of the input" has_python
python3 -c '
import csv, sys, math
a = {(r["dof"], r["flexion_deg"], r["torque_Nm"]): r["angle_deg"] for r in csv.DictReader(open(sys.argv[1]))}
b = {(r["dof"], r["flexion_deg"], r["torque_Nm"]): r["angle_deg"] for r in csv.DictReader(open(sys.argv[2]))}
keys = [k for k in a if k[1] != "45"]
e = [(float(a[k]) - float(b[k])) ** 2 for k in keys]
sys.exit(0 if len(e) == 32 and math.sqrt(sum(e) / len(e)) < 2.0 else 1)' "$T/spec_lax.csv" "$T/out" && ok || bad "predict round trip within 2 deg"
run_ok "predict json" predict --set 1 --laxity "$T/spec_lax.csv" --pcs 1,0,-0.5,0 --format json
check "predict JSON: 12 params equal to the CSV" json_check "$T/out" '
d["set"] == 1 and list(d["params"]) == ["k%d" % i for i in range(1, 7)] + ["p%d" % i for i in range(1, 7)] and
all(abs(d["params"][r[0]] - float(r[1])) <= 1e-12 * max(1, abs(float(r[1])))
    for r in (l.strip().split(",") for l in open(sys.argv[1].rsplit("/", 1)[0] + "/pred.csv").readlines()[1:13])) and
d["extrapolated"] == [] and d["out_of_bounds"] == []'
grep -v '^ir,30,5,' "$T/spec_lax.csv" >"$T/miss.csv"
expect_fail 1 "predict: a row the set needs is missing" "ir_30_5" predict --set 1 --laxity "$T/miss.csv"
run_ok "predict: set 3 ignores the missing I-E row" predict --set 3 --laxity "$T/miss.csv"
grep -v '^a[db],' "$T/spec_lax.csv" >"$T/ie_only.csv"
run_ok "predict: set 8 needs only I-E at 0 and 90" predict --set 8 --laxity "$T/ie_only.csv"
expect_fail 1 "predict: set 7 needs Ad-Ab" "missing" predict --set 7 --laxity "$T/ie_only.csv"
expect_fail 2 "predict --set 0" "--set must be 1..9" predict --set 0 --laxity "$T/spec_lax.csv"
expect_fail 2 "predict --set 10" "--set must be 1..9" predict --set 10 --laxity "$T/spec_lax.csv"
expect_fail 2 "predict without --laxity" "--laxity is required" predict --set 1
expect_fail 2 "predict --pcs out of range" "outside" predict --set 1 --laxity "$T/spec_lax.csv" --pcs 0,0,0,-3.01
expect_fail 1 "predict: no such file" "cannot open" predict --set 1 --laxity "$T/nonexistent.csv"
printf 'dof,flexion,torque,angle,status\n' >"$T/badlax.csv"
expect_fail 1 "predict: wrong header" "$T/badlax.csv:1: expected the column header" predict --set 1 --laxity "$T/badlax.csv"
sed 's/^ir,30,1,/ir,31,1,/' "$T/spec_lax.csv" >"$T/badlax.csv"
expect_fail 1 "predict: a row off the metric flexions leaves its metric missing" "needs ir_30_1, which is missing" predict --set 1 --laxity "$T/badlax.csv"
sed 's/^ir,30,1,\([^,]*\),/ir,30,1,nan,/' "$T/spec_lax.csv" >"$T/badlax.csv"
expect_fail 1 "predict: nan angle" "angle_deg: \"nan\" is not a finite number" predict --set 1 --laxity "$T/badlax.csv"
sed 's/^ir,30,1,\([^,]*\),/ir,30,1,200,/' "$T/spec_lax.csv" >"$T/badlax.csv"
expect_fail 1 "predict: angle outside the solver range" "outside" predict --set 1 --laxity "$T/badlax.csv"
sed 's/^ir,30,5,\([^,]*\),/ir,30,5,-30,/' "$T/spec_lax.csv" >"$T/badlax.csv"
expect_fail 1 "predict: 5 N*m angle below the 1 N*m angle" "predict:" predict --set 1 --laxity "$T/badlax.csv"
{ cat "$T/spec_lax.csv"; grep '^er,0,1,' "$T/spec_lax.csv"; } >"$T/badlax.csv"
expect_fail 1 "predict: duplicate row" "given twice" predict --set 1 --laxity "$T/badlax.csv"
sed 's/,ok$/,maybe/' "$T/spec_lax.csv" >"$T/badlax.csv"
expect_fail 1 "predict: bad status" "status" predict --set 1 --laxity "$T/badlax.csv"
# every angle 25 deg larger: a hip far outside the training population
awk -F, 'NR == 1 { print; next } { printf "%s,%s,%s,%.4f,%s\n", $1, $2, $3, $4 + 25, $5 }' "$T/def_lax.csv" >"$T/lax25.csv"
run_ok "predict: extrapolated inputs still predict" predict --set 1 --laxity "$T/lax25.csv" --format json
check "predict: extrapolation flagged in JSON and on stderr" sh -c '
grep -q "outside the training range" "$2" && python3 -c "
import json, sys; d = json.load(open(sys.argv[1])); sys.exit(0 if len(d[\"extrapolated\"]) > 10 else 1)" "$1"' sh "$T/out" "$T/err"

run_ok "validate json" validate --format json
check "validate JSON: 9 sets, convergence 100..450, set 1 <= 1.8 deg, tables reproduced" json_check "$T/out" '
[s["set"] for s in d["sets"]] == list(range(1, 10)) and
[c["trials"] for c in d["convergence"]] == [100, 200, 300, 400, 450] and
d["sets"][0]["rmse_deg"] <= 1.8 and all(s["rmse_deg"] > 0 and s["sd_deg"] >= 0 for s in d["sets"]) and
d["tables_reproduced"] in (True, None) and d["dataset"]["trials"] == 500 and len(d["per_metric_set1"]) == 32'
check "validate JSON: equivalence to set 1 by TOST, margin 0.5 deg, sets 4 and 7 equivalent" json_check "$T/out" '
(lambda e, s: e["margin_deg"] == 0.5 and sorted(s) == list(range(2, 10)) and
 all(s[k]["equivalent"] == (s[k]["p"] < 0.05) and s[k]["ci90_deg"][0] <= s[k]["diff_deg"] <= s[k]["ci90_deg"][1] for k in s) and
 s[4]["equivalent"] and s[7]["equivalent"] and s[4]["ci90_deg"][1] < 0.5 and s[7]["ci90_deg"][1] < 0.5)(
 d["equivalence_vs_set1"], {x["set"]: x for x in d["equivalence_vs_set1"]["sets"]})'
expect_fail 2 "validate --format csv" "text or json" validate --format csv
# ==================================================== calibrate begin ====
# measured file from a params file: the ok rows of `pst laxity`, optional header lines
to_measured() { # PARAMS_FILE SIDE HEADER_LINES... > measured
    p=$1; s=$2; shift 2
    for h in "$@"; do echo "$h"; done
    "$PST" laxity --params "$p" --side "$s" |
        awk -F, 'NR==1{print "dof,flexion_deg,torque_Nm,angle_deg"} NR>1 && $5=="ok"{print $1","$2","$3","$4}'
}
printf 'k1,75\np3,0.66\nk5,58\n' >"$T/cal.csv"
to_measured "$T/cal.csv" right "# pst-measured v1" "# side=right" "# pcs=0,0,0,0" >"$T/m.csv"
check "measured file has 40 rows" sh -c '[ "$(grep -c "^[a-z][a-z]," "$1")" -eq 40 ]' sh "$T/m.csv"
run_ok "calibrate json" calibrate --measured "$T/m.csv" --format json
cp "$T/out" "$T/cal.json"
check "calibrate json: documented keys" json_check "$T/cal.json" \
    'all(k in d for k in ("params","stderr","rmse_deg","iterations","undetermined","next_measurement"))'
check "calibrate json: params k1..k6 p1..p6 twist" json_check "$T/cal.json" \
    'sorted(d["params"]) == sorted(["k%d" % i for i in range(1,7)] + ["p%d" % i for i in range(1,7)] + ["twist_deg"])'
check "calibrate json: stderr of the 12 fitted, finite, >= 0" json_check "$T/cal.json" \
    'len(d["stderr"]) == 12 and "twist_deg" not in d["stderr"] and all(v >= 0 and v < 1e6 for v in d["stderr"].values())'
check "calibrate json: noise-free fit, rmse <= 0.2 deg" json_check "$T/cal.json" 'd["rmse_deg"] <= 0.2'
check "calibrate json: recovers k1 = 75 and p3 = 0.66 (determined ones)" json_check "$T/cal.json" \
    'abs(d["params"]["k1"] - 75) < 0.5 and abs(d["params"]["p3"] - 0.66) < 0.005'
check "calibrate json: next_measurement fields" json_check "$T/cal.json" \
    'd["next_measurement"]["dof"] in ("ir","er","ad","ab") and 0 <= d["next_measurement"]["gain"] < 1 and d["next_measurement"]["torque_Nm"] > 0 and -45 <= d["next_measurement"]["flexion_deg"] <= 135'
check "calibrate json: undetermined are parameter names" json_check "$T/cal.json" \
    'all(u in d["params"] for u in d["undetermined"])'
check "calibrate json: 40 metrics with bands" json_check "$T/cal.json" \
    'len(d["metrics"]) == 40 and all(m["status"] != "ok" or m["band_deg"] >= 0 for m in d["metrics"])'
check "calibrate json: fitted metrics = pst laxity of the measured rows (<= 0.2 deg)" json_check "$T/cal.json" '
(lambda rows: all(abs(m["angle_deg"] - rows[(m["dof"], m["flexion_deg"], m["torque_Nm"])]) <= 0.2
   for m in d["metrics"] if m["status"] == "ok" and (m["dof"], m["flexion_deg"], m["torque_Nm"]) in rows))(
 {(l.split(",")[0], float(l.split(",")[1]), float(l.split(",")[2])): float(l.split(",")[3])
   for l in open(sys.argv[1].replace("cal.json", "m.csv")) if l[:2] in ("ir","er","ad","ab")})'
run_ok "calibrate json again" calibrate --measured "$T/m.csv" --format json
check "calibrate is deterministic" same "$T/out" "$T/cal.json"
run_ok "calibrate text" calibrate --measured "$T/m.csv"
check "calibrate text: next measurement line" grep -q '^next measurement: ' "$T/out"
check "calibrate text: the rank statement" grep -q 'independent parameter combinations' "$T/out"
check "calibrate text: no nan" sh -c '! grep -qi nan "$1"' sh "$T/out"
run_ok "calibrate --twist --noise 0.5" calibrate --measured "$T/m.csv" --twist --noise=0.5 --format json
check "calibrate --twist: 13 parameters, twist has a standard error" json_check "$T/out" \
    'd["n_params"] == 13 and "twist_deg" in d["stderr"] and d["noise_source"] == "given" and d["noise_deg"] == 0.5'
to_measured "$T/cal.csv" left "# side=left" "# head_diameter_mm=38" >"$T/ml.csv"
run_ok "calibrate a left hip" calibrate --measured "$T/ml.csv" --format json
check "calibrate left: rmse <= 0.2 deg" json_check "$T/out" 'd["rmse_deg"] <= 0.2'
run_ok "calibrate left text" calibrate --measured "$T/ml.csv"
check "calibrate left text says left hip" grep -q 'left hip' "$T/out"
# a subset: IE at 0 and 90 deg (Table 4.3 set 8)
grep -E '^(dof|(ir|er),(0|90),)' "$T/m.csv" >"$T/m8.csv"
run_ok "calibrate 8 measurements" calibrate --measured "$T/m8.csv" --format json
check "calibrate 8: noise assumed, several undetermined" json_check "$T/out" \
    'd["noise_source"] == "assumed" and len(d["undetermined"]) >= 4 and d["rank"] <= 8'
# usage errors
expect_fail 2 "calibrate without --measured" "--measured" calibrate
expect_fail 2 "calibrate unknown option" "--bogus" calibrate --measured "$T/m.csv" --bogus
expect_fail 2 "calibrate --format csv" "text, json or params" calibrate --measured "$T/m.csv" --format csv
expect_fail 2 "calibrate --noise 0" "--noise" calibrate --measured "$T/m.csv" --noise 0
expect_fail 2 "calibrate --noise nan" "--noise" calibrate --measured "$T/m.csv" --noise nan
expect_fail 2 "calibrate --noise without value" "--noise" calibrate --measured "$T/m.csv" --noise
expect_fail 2 "calibrate --twist=1" "no value" calibrate --measured "$T/m.csv" --twist=1
expect_fail 2 "calibrate --measured twice" "twice" calibrate --measured "$T/m.csv" --measured "$T/m.csv"
# data errors: file, line, field
expect_fail 1 "calibrate missing file" "cannot open" calibrate --measured "$T/nonexistent.csv"
mk() { f=$T/bad.csv; printf "$1" >"$f"; }
mk 'dof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30\nxx,0,5,30\n'
expect_fail 1 "measured: bad dof names line and field" "bad.csv:3: dof" calibrate --measured "$T/bad.csv"
mk 'dof,flexion,torque_Nm,angle_deg\nir,0,5,30\n'
expect_fail 1 "measured: wrong column header" "bad.csv:1: expected the column header" calibrate --measured "$T/bad.csv"
mk 'ir,0,5,30\n'
expect_fail 1 "measured: no column header" "column header" calibrate --measured "$T/bad.csv"
mk 'dof,flexion_deg,torque_Nm,angle_deg\nir,0,5,nan\n'
expect_fail 1 "measured: nan angle" "bad.csv:2: angle_deg" calibrate --measured "$T/bad.csv"
mk 'dof,flexion_deg,torque_Nm,angle_deg\nir,0,0,30\n'
expect_fail 1 "measured: torque 0" "bad.csv:2: torque_Nm" calibrate --measured "$T/bad.csv"
mk 'dof,flexion_deg,torque_Nm,angle_deg\nir,150,5,30\n'
expect_fail 1 "measured: flexion out of range" "bad.csv:2: flexion_deg" calibrate --measured "$T/bad.csv"
mk 'dof,flexion_deg,torque_Nm,angle_deg\nir,0,5\n'
expect_fail 1 "measured: 3 fields" "bad.csv:2: expected 4 fields" calibrate --measured "$T/bad.csv"
mk 'dof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30,1\n'
expect_fail 1 "measured: 5 fields" "bad.csv:2: expected 4 fields" calibrate --measured "$T/bad.csv"
mk 'dof,flexion_deg,torque_Nm,angle_deg\n'
expect_fail 1 "measured: no rows" "no measurements" calibrate --measured "$T/bad.csv"
mk '# pcs=0.5,0,0,0\ndof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30\n'
run_ok "measured: non-zero pcs build the shape-model geometry" calibrate --measured "$T/bad.csv"
mk '# pcs=0,0,0\ndof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30\n'
expect_fail 1 "measured: 3 pcs" "bad.csv:1: pcs" calibrate --measured "$T/bad.csv"
mk '# pcs=0,4,0,0\ndof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30\n'
expect_fail 1 "measured: pc2 out of range" "bad.csv:1: pc2" calibrate --measured "$T/bad.csv"
mk '# pcs=0,inf,0,0\ndof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30\n'
expect_fail 1 "measured: pc2 inf" "bad.csv:1: pc2" calibrate --measured "$T/bad.csv"
mk '# side=up\ndof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30\n'
expect_fail 1 "measured: bad side" "bad.csv:1: side" calibrate --measured "$T/bad.csv"
mk '# side=left\n# side=left\ndof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30\n'
expect_fail 1 "measured: duplicate side" "bad.csv:2: duplicate" calibrate --measured "$T/bad.csv"
mk '# head_diameter_mm=90\ndof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30\n'
expect_fail 1 "measured: head diameter out of range" "bad.csv:1: head_diameter_mm" calibrate --measured "$T/bad.csv"
mk '# colour=blue\ndof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30\n'
expect_fail 1 "measured: unknown header key" "bad.csv:1: unknown header key" calibrate --measured "$T/bad.csv"
mk 'dof,flexion_deg,torque_Nm,angle_deg\n# side=left\nir,0,5,30\n'
expect_fail 1 "measured: header key after the column header" "bad.csv:2: side" calibrate --measured "$T/bad.csv"
mk 'dof,flexion_deg,torque_Nm,angle_deg\nab,0,50,30\n'
run calibrate --measured "$T/bad.csv"
check "measured: a torque the start cannot reach fails with the line, or fits" sh -c \
    '[ "$1" -eq 0 ] || { [ "$1" -eq 1 ] && grep -q "bad.csv:2: calibrate" "$2" && [ ! -s "$3" ]; }' sh "$rc" "$T/err" "$T/out"
printf '\357\273\277# a remark = with an equals sign\r\ndof , flexion_deg , torque_Nm , angle_deg\r\n\r\n ir , 0 , 5 , 37\r\n# comment\r\ner,0,5,30\r\n' >"$T/crlf.csv"
run_ok "measured: BOM, CRLF, blanks, comments" calibrate --measured "$T/crlf.csv" --format json
check "measured: 2 rows read" json_check "$T/out" 'd["n_measurements"] == 2'
check "--help lists calibrate" grep -q '^  calibrate ' "$T/help"
# fuzz the reader: 100 deterministic mutations of a valid file; every run exits 0 or 1,
# an error names the file, and no output contains nan
calib_fuzz() {
    has_python || return 1
    python3 - "$T" <<'PYEOF' || return 1
import random, sys
T = sys.argv[1]
base = open(T + "/m.csv", "rb").read()
random.seed(5)
alphabet = b"0123456789.,-+eE# =\r\n\t\x00abirdfx"
for i in range(100):
    b = bytearray(base)
    for _ in range(random.randint(1, 4)):
        op = random.randint(0, 2)
        pos = random.randrange(len(b))
        if op == 0: b[pos] = random.choice(alphabet)
        elif op == 1: del b[pos:pos + random.randint(1, 20)]
        else: b[pos:pos] = bytes(random.choice(alphabet) for _ in range(random.randint(1, 5)))
    open("%s/fz%03d.csv" % (T, i), "wb").write(bytes(b))
PYEOF
    i=0
    while [ $i -lt 100 ]; do
        f=$(printf '%s/fz%03d.csv' "$T" $i)
        "$PST" calibrate --measured "$f" --format json >"$T/fz.out" 2>"$T/fz.err"
        r=$?
        case $r in
        0) grep -qi nan "$T/fz.out" && { echo "fuzz $i: nan in output"; return 1; } ;;
        1) grep -q "^pst: $f" "$T/fz.err" || { echo "fuzz $i: error without the file name: $(head -n 1 "$T/fz.err")"; return 1; }
           [ -s "$T/fz.out" ] && { echo "fuzz $i: partial output"; return 1; } ;;
        *) echo "fuzz $i: exit $r"; return 1 ;;
        esac
        i=$((i + 1))
    done
}
check "calibrate: 100 fuzzed measured files exit 0 or 1 cleanly" calib_fuzz
# ====================================================== calibrate end ====

# ========================================== simulate / diagnose begin ====
run_ok "simulate defaults" simulate
check "simulate: pst-measured v1 header, 80 rows ir/er" sh -c \
    'head -n 1 "$1" | grep -qx "# pst-measured v1" && grep -qx "dof,flexion_deg,torque_Nm,angle_deg" "$1" &&
     [ "$(grep -c "^[ie]r," "$1")" -eq 80 ]' sh "$T/out"
cp "$T/out" "$T/sim0.csv"
run_ok "simulate with an effect, noise, seed, drop" simulate --effect neutral_offset=6 --noise 0.3 --seed 7 --drop 0.1 --dof ir,er,ad,ab
cp "$T/out" "$T/sim1.csv"
check "simulate: 10 % of 160 rows dropped" sh -c '[ "$(grep -c "^[a-z][a-z]," "$1")" -eq 144 ]' sh "$T/sim1.csv"
check "simulate: no trace of the effect" sh -c '! grep -qi "offset\|effect\|noise\|seed" "$1"' sh "$T/sim1.csv"
check "simulate: rows shuffled (not in generation order)" sh -c \
    '! grep "^[a-z]" "$1" | sed 1d | sort -c -t, -k1,1 -k2,2n -k3,3n 2>/dev/null' sh "$T/sim1.csv"
run_ok "simulate again, same seed" simulate --effect neutral_offset=6 --noise 0.3 --seed 7 --drop 0.1 --dof ir,er,ad,ab
check "simulate: deterministic for a seed" cmp -s "$T/out" "$T/sim1.csv"
run_ok "simulate: effect-free, noise-free equals pst curve" simulate --dof ab --flexion 30 --torques 1:5:1
check "simulate: matches pst curve" sh -c '
    "$1" curve --dof ab --flexion 30 --torques 1:5:1 | sed 1d | sort >"$2/c1"
    grep "^ab," "$3" | awk -F, "{print \$3\",\"\$4}" | sort >"$2/c2"
    awk -F, "NR==FNR{a[\$1]=\$2;next} {d=a[\$1]-\$2; if (d<0) d=-d; if (d>1e-3) bad=1} END{exit bad}" "$2/c1" "$2/c2"' \
    sh "$PST" "$T" "$T/out"
expect_fail 2 "simulate: unknown effect" "unknown effect" simulate --effect shear=1
expect_fail 2 "simulate: effect out of range" "out of range" simulate --effect matrix_stiffness=-1
expect_fail 2 "simulate: effect given twice" "twice" simulate --effect twist=1 --effect twist=2
# the neck contact at the implant's 6 mm neck touches no loaded fibre of the nominal specimen
# (docs/findings.md); a cylinder past the insertions (8.04 mm from the axis) is an error
run_ok "simulate: neck contact at 6 mm" simulate --effect neck_contact=6 --dof ir,er,ad,ab --seed 5
cp "$T/out" "$T/neck6.csv"
run_ok "simulate: the same without it" simulate --dof ir,er,ad,ab --seed 5
check "simulate: neck contact at 6 mm changes nothing here" cmp -s "$T/out" "$T/neck6.csv"
expect_fail 1 "simulate: neck cylinder swallowing an insertion" "inside" simulate --effect neck_contact=9 --dof ab
expect_fail 2 "calibrate: neck contact is not fitted" "not \"neck_contact\"" calibrate --measured "$T/neck6.csv" --effect neck_contact
# a mis-registered attachment geometry: the header states the mean shape, the specimen another
run_ok "simulate: header pcs other than the specimen's" simulate --pcs 1.5,0,-1.2,0 --header-pcs 0,0,0,0 --dof ir,er,ad,ab --noise 0.3 --seed 5
check "simulate: the header states the given pcs" grep -qx "# pcs=0,0,0,0" "$T/out"
cp "$T/out" "$T/geo.csv"
run_ok "diagnose: the mis-registered geometry" diagnose "$T/geo.csv" --format json -o "$T/geo_params.csv"
check "diagnose: names geometry, the scores near the specimen's" json_check "$T/out" \
    'd["cause"] == "geometry" and d["effect_unit"] == "SD" and all(abs(s["value"] - t) < 0.25 for s, t in zip(d["geometry_scores"], (1.5, 0, -1.2, 0)))'
check "diagnose: the params file carries the fitted pcs" grep -q "^pc1,1\.[45]" "$T/geo_params.csv"
expect_fail 2 "simulate: header pcs out of range" "header-pcs" simulate --header-pcs 0,4,0,0
expect_fail 2 "simulate: bad dof list" "--dof" simulate --dof ir,xx
expect_fail 2 "simulate: bad torques" "--torques" simulate --torques 5:1:1
expect_fail 2 "simulate: bad drop" "--drop" simulate --drop 1
expect_fail 2 "simulate: bad noise" "--noise" simulate --noise -1
expect_fail 2 "simulate: unknown option" "unexpected argument" simulate --bogus
run_ok "diagnose json" diagnose "$T/sim1.csv" --format json --svg "$T/d.svg"
check "diagnose: names neutral_offset" json_check "$T/out" 'd["cause"] == "neutral_offset"'
check "diagnose: JSON fields" json_check "$T/out" \
    'all(k in d for k in ("cause", "effect_estimate", "baseline_rmse_deg", "extended_rmse_deg", "heldout_baseline_rmse_deg", "heldout_extended_rmse_deg", "candidates")) and set(d["effect_estimate"]) >= {"value", "stderr"} and all(set(c) >= {"name", "criterion", "heldout_rmse_deg"} for c in d["candidates"])'
check "diagnose: estimate near the hidden 6 deg" json_check "$T/out" 'abs(d["effect_estimate"]["value"] - 6) < 0.5'
check "diagnose: held-out gain" json_check "$T/out" 'd["heldout_extended_rmse_deg"] < 0.6 * d["heldout_baseline_rmse_deg"]'
check "diagnose: the seven candidates" json_check "$T/out" \
    '[c["name"] for c in d["candidates"]] == ["twist", "neutral_offset", "wrap_radius", "matrix_stiffness", "torque_offset", "pubofemoral", "geometry"] and len(d["geometry_scores"]) == 4'
check "diagnose: each candidate says whether it was screened out (then never predicted held out)" json_check "$T/out" \
    'all(isinstance(c["screened"], bool) and (not c["screened"] or c["heldout_rmse_deg"] == 0) for c in d["candidates"]) and not [c for c in d["candidates"] if c["name"] == d["cause"]][0]["screened"]'
check "diagnose: each candidate lists the tests of the rule it fails (none for the cause)" json_check "$T/out" \
    'all((c["fails"] == []) == (c["name"] == d["cause"]) for c in d["candidates"] if c["ok"]) and set(x for c in d["candidates"] for x in c["fails"]) <= {"bic", "noise", "heldout_gain", "not_predicted"} and "fails" in d["closest"]'
check "diagnose: svg written" sh -c 'head -c 4 "$1" | grep -q "<svg" && grep -q "</svg>" "$1" && grep -q "<circle" "$1"' sh "$T/d.svg"
check "diagnose: svg with tick labels, gridlines and a residual panel per dof" python3 - "$T/d.svg" <<'PYEOF'
import sys, xml.etree.ElementTree as ET
r = ET.parse(sys.argv[1]).getroot()
ns = "{http://www.w3.org/2000/svg}"
W, H = float(r.get("width")), float(r.get("height"))
texts = [t.text or "" for t in r.iter(ns + "text")]
assert texts.count("residual: measured - fit") == 4 and texts.count("torque (N*m)") == 8, texts
ticks = [t for t in r.iter(ns + "text") if t.get("text-anchor") in ("end", "middle") and (t.text or "").lstrip("-").replace(".", "").isdigit()]
assert len(ticks) >= 8 * 5, len(ticks)
assert len([l for l in r.iter(ns + "line") if l.get("stroke") == "#e4e4e4"]) >= 8 * 6
for e in r.iter():
    for a in ("x", "cx", "x1", "x2"):
        if e.get(a) is not None: assert 0 <= float(e.get(a)) <= W, (a, e.get(a))
    for a in ("y", "cy", "y1", "y2"):
        if e.get(a) is not None: assert 0 <= float(e.get(a)) <= H, (a, e.get(a))
PYEOF
run_ok "diagnose --format params (a cause the params file cannot carry)" diagnose "$T/sim1.csv" --format params
check "diagnose params: read back by laxity, the uncarried cause said in the file and on stderr" sh -c \
    '"$1" laxity --params "$2" >/dev/null && grep -q "^# the cause neutral_offset = .* is not carried by a params file" "$2" &&
     grep -q "warning: the cause neutral_offset" "$3"' sh "$PST" "$T/out" "$T/err"
run simulate --effect twist=8 --noise 0.3 --seed 3 --dof ir,er,ad,ab
cp "$T/out" "$T/simt.csv"
run_ok "diagnose -o with a twist cause" diagnose "$T/simt.csv" --format json -o "$T/dp.csv"
check "diagnose -o: the twist cause folded into twist_deg, no remark" sh -c \
    'tw=$(grep "^twist_deg," "$1" | cut -d, -f2); ! grep -q "^#" "$1" &&
     python3 -c "import json,sys; d=json.load(open(sys.argv[1])); sys.exit(not (d[\"cause\"] == \"twist\" and abs(float(sys.argv[2]) - 33.5 - 8) < 1.0))" "$2" "$tw"' \
    sh "$T/dp.csv" "$T/out"
expect_fail 2 "diagnose: -o without a file" "-o needs a file name" diagnose "$T/simt.csv" -o
expect_fail 1 "diagnose: -o to an unwritable path" "cannot write" diagnose "$T/simt.csv" -o /nonexistent/dir/p.csv
awk 'NR==2{print "# noise_deg=0.3"} {print}' "$T/simt.csv" >"$T/simtn.csv"
check "diagnose: the noise_deg header read from standard input" sh -c \
    '"$1" diagnose - --format json <"$2" | python3 -c "import json,sys; d=json.load(sys.stdin); sys.exit(not (d[\"noise\"][\"source\"] == \"given\" and d[\"noise\"][\"deg\"] == 0.3))"' \
    sh "$PST" "$T/simtn.csv"
check "calibrate: the file's noise_deg is the given noise" sh -c \
    '"$1" calibrate --measured "$2" --format json | python3 -c "import json,sys; d=json.load(sys.stdin); sys.exit(not (d[\"noise_source\"] == \"given\" and d[\"noise_deg\"] == 0.3))"' \
    sh "$PST" "$T/simtn.csv"
run_ok "diagnose effect-free data" diagnose "$T/sim0.csv" --format json
check "diagnose: effect-free gives none" json_check "$T/out" 'd["cause"] == "none" and d["effect_estimate"]["value"] == 0'
run_ok "diagnose text" diagnose "$T/sim1.csv"
check "diagnose text: residuals, reading, cause" sh -c \
    'grep -q "by flexion" "$1" && grep -q "^Reading:" "$1" && grep -q "^cause: neutral_offset" "$1"' sh "$T/out"
check "diagnose: verdicts" sh -c '"$1" diagnose "$2" --format json | python3 -c "import json,sys; d=json.load(sys.stdin); sys.exit(not (d[\"verdict\"] == \"cause\" and d[\"extended_p\"] >= d[\"alpha\"] and d[\"baseline_p\"] < d[\"alpha\"] and d[\"noise\"][\"source\"] == \"estimated\"))"' sh "$PST" "$T/sim1.csv"
run_ok "simulate a pubofemoral engagement" simulate --effect pubofemoral=0.12 --noise 0.3 --seed 3 --dof ir,er,ad,ab
cp "$T/out" "$T/simpf.csv"
run_ok "simulate the same specimen without it" simulate --noise 0.3 --seed 3 --dof ir,er,ad,ab
check "simulate: the engagement tightens abduction at 0 deg only" python3 -c '
import sys
def rows(p):
    return {tuple(l.split(",")[:3]): float(l.split(",")[3]) for l in open(p) if l[0] in "iea" and not l.startswith("dof")}
a, b = rows(sys.argv[1]), rows(sys.argv[2])
k0, k90 = ("ab", "0", "5"), ("ab", "90", "5")
sys.exit(not (a[k0] < b[k0] - 2 and abs(a[k90] - b[k90]) < 1e-9))' "$T/simpf.csv" "$T/out"
run_ok "diagnose the pubofemoral engagement" diagnose "$T/simpf.csv" --format json
check "diagnose: names pubofemoral" json_check "$T/out" 'd["cause"] == "pubofemoral" and abs(d["effect_estimate"]["value"] - 0.12) < 0.03'
run_ok "simulate a torque offset" simulate --effect torque_offset=0.3 --noise 0.3 --seed 4 --dof ir,er,ad,ab
cp "$T/out" "$T/simto.csv"
run_ok "diagnose the torque offset" diagnose "$T/simto.csv" --format json
check "diagnose: names torque_offset" json_check "$T/out" 'd["cause"] == "torque_offset" and abs(d["effect_estimate"]["value"] - 0.3) < 0.1'
run_ok "simulate noisy effect-free data" simulate --noise 0.3 --seed 5 --dof ir,er,ad,ab
awk -F, 'BEGIN{OFS=","} /^ab,30,2.5,/{$4=$4+10} {print}' "$T/out" >"$T/out1.csv"
awk 'NR==2{print "# noise_deg = 0.3"} {print}' "$T/out1.csv" >"$T/noise.csv"
grep -n "^ab,30,2.5," "$T/noise.csv" | cut -d: -f1 >"$T/lines"
run_ok "diagnose: a file stating its noise, one gross error" diagnose "$T/noise.csv" --format json
check "diagnose: noise_deg read, the gross error flagged by its line, adequate" json_check "$T/out" \
    'd["noise"]["source"] == "given" and d["noise"]["deg"] == 0.3 and d["verdict"] == "adequate" and [o["line"] for o in d["outliers"]] == [int(l) for l in open("'"$T"'/lines")]'
run_ok "diagnose --noise overrides the file" diagnose "$T/noise.csv" --noise 0.6
check "diagnose text: given noise, outlier line, verdict" sh -c \
    'grep -q "^noise: 0.600 deg (given)" "$1" && grep -q "^outliers: 1 rows flagged" "$1" && grep -q "^verdict: adequate" "$1"' sh "$T/out"
awk 'NR==2{print "# noise_deg=-1"} {print}' "$T/out1.csv" >"$T/badnoise.csv"
expect_fail 1 "diagnose: bad noise_deg" "noise_deg" diagnose "$T/badnoise.csv"
expect_fail 2 "diagnose: bad --noise" "--noise" diagnose "$T/sim1.csv" --noise 0
expect_fail 2 "diagnose: no file" "FILE is required" diagnose
expect_fail 2 "diagnose: bad format" "--format" diagnose "$T/sim1.csv" --format csv
expect_fail 2 "diagnose: --noise below the calibration floor" "--noise must be" diagnose "$T/sim1.csv" --noise 1e-100
expect_fail 1 "diagnose: missing file" "cannot open" diagnose "$T/nonexistent.csv"
printf 'dof,flexion_deg,torque_Nm,angle_deg\nir,0,5,30\n' >"$T/few.csv"
expect_fail 1 "diagnose: too few rows" "diagnose takes" diagnose "$T/few.csv"
run simulate --flexion 45
cp "$T/out" "$T/one.csv"
expect_fail 1 "diagnose: folds too small to train" "too few measurements outside a held-out fold" diagnose "$T/one.csv"
"$PST" laxity | awk -F, 'NR==1{print "dof,flexion_deg,torque_Nm,angle_deg"} NR>1 && $5=="ok"{print $1","$2","$3","$4}' >"$T/lx40.csv"
run_ok "calibrate the 40 metrics" calibrate --measured "$T/lx40.csv"
check "calibrate: starts from the regression (set 1)" grep -q "^start: regression, training set 1" "$T/out"
run_ok "calibrate --effect neutral_offset" calibrate --measured "$T/sim1.csv" --effect neutral_offset --format json
check "calibrate --effect: the effect in the JSON, no twist" json_check "$T/out" \
    'd["effect"]["name"] == "neutral_offset" and abs(d["effect"]["value"] - 6) < 0.5 and "twist" not in d["stderr"] and d["n_params"] == 13'
expect_fail 2 "calibrate --effect: unknown" "--effect must be" calibrate --measured "$T/sim1.csv" --effect shear
check "--help lists simulate and diagnose" sh -c 'grep -q "^  simulate " "$1" && grep -q "^  diagnose " "$1"' sh "$T/help"
# ============================================ simulate / diagnose end ====

# ----------------------------------------------------------------- knee ----
run_ok "knee laxity" knee laxity
cp "$T/out" "$T/knee.csv"
check "knee laxity: header and 77 rows, all ok" sh -c \
    'head -n 1 "$1" | grep -qx "test,flexion_deg,load,value,status" && [ "$(tail -n +2 "$1" | grep -c ",ok$")" -eq 77 ]' sh "$T/knee.csv"
check "knee laxity: each VV and AP curve rises with its load" awk -F, \
    'NR > 1 { k = $1 "," $2; if ((k in last) && $4 + 0 <= last[k]) bad = 1; last[k] = $4 + 0 } END { exit bad }' "$T/knee.csv"
run_ok "knee laxity --side left" knee laxity --side left
check "knee laxity: the left knee (mirror image) gives the same clinical values" awk -F, \
    'NR == FNR { v[FNR] = $4; next } { d = $4 - v[FNR]; if (d < 0) d = -d; if (FNR > 1 && d > 1e-6) bad = 1 } END { exit bad }' "$T/knee.csv" "$T/out"
run_ok "knee laxity --format json" knee laxity --format json
check "knee laxity JSON: 77 metrics, none failed" json_check "$T/out" 'len(d["metrics"]) == 77 and d["failed"] == 0'
expect_fail 2 "knee: no subcommand" "expected a subcommand" knee
expect_fail 2 "knee laxity --side up" "--side must be" knee laxity --side up
run_ok "knee calibrate on pst knee laxity output" knee calibrate --measured "$T/knee.csv" --format json
check "knee calibrate: the anchor's own laxity fits at the nominal, PCAP not fitted (no resected rows)" json_check "$T/out" \
    'd["rows"] == 77 and d["steps"][0]["rows"] == 44 and d["steps"][1]["rows"] == 0 and d["steps"][2]["rows"] == 33 and d["steps"][0]["rmse"] < 0.01 and "PCAP" not in [s["name"] for s in d["structures"]] and all(abs(s["prestrain_shift"]) < 0.01 for s in d["structures"]) and (d["next"] is None or d["next"]["se_after"] <= d["next"]["se_before"])'
{ printf '# pst-knee-measured v1\n# side=left\n# noise_vv_deg=0.4\n# noise_ap_mm=0.8\ntest,flexion_deg,load,response,pcl\n'
  "$PST" knee laxity --side left | awk -F, 'NR > 1 && $1 == "vv" { print $1","$2","$3","$4",intact" }'
  "$PST" knee laxity --side left | awk -F, 'NR > 1 && $1 == "ap" && $2 == 0 { print $1","$2","$3","$4 - 0.5",resected" }'; } >"$T/kneem.csv"
run_ok "knee calibrate a pst-knee-measured file (left knee, given noise, resected rows)" knee calibrate --measured - <"$T/kneem.csv"
check "knee calibrate text: steps, given noise, PCAP fitted in step 2, PCL not fitted, next measurement" sh -c \
    'grep -q "^step 1 (collaterals.*noise 0.400 deg (given)" "$1" && grep -q "^PCAP  *2 " "$1" && grep -q "^not fitted: PCL-AL (no rows for its step)" "$1" && grep -q "^next measurement: " "$1"' sh "$T/out"
printf 'test,flexion_deg,load,response,pcl\nvv,0,5,1,intact\n' >"$T/k1.csv"
expect_fail 2 "knee calibrate: --measured required" "--measured FILE is required" knee calibrate
printf 'test,flexion_deg,load,response,pcl\nxx,0,5,1,intact\n' >"$T/kb.csv"
expect_fail 1 "knee calibrate: bad test" "test: must be vv or ap" knee calibrate --measured "$T/kb.csv"
printf 'test,flexion_deg,load,response,pcl\nvv,0,5,1,torn\n' >"$T/kb.csv"
expect_fail 1 "knee calibrate: bad pcl" "pcl: must be intact or resected" knee calibrate --measured "$T/kb.csv"
printf 'test,flexion_deg,load,response,pcl\nvv,130,5,1,intact\n' >"$T/kb.csv"
expect_fail 1 "knee calibrate: flexion out of range" "flexion_deg" knee calibrate --measured "$T/kb.csv"
printf 'test,flexion_deg,load,response,pcl\nap,0,500,1,intact\n' >"$T/kb.csv"
expect_fail 1 "knee calibrate: AP load out of range" "load" knee calibrate --measured "$T/kb.csv"
printf '# noise=1\ntest,flexion_deg,load,response,pcl\nvv,0,5,1,intact\n' >"$T/kb.csv"
expect_fail 1 "knee calibrate: unknown header key" "unknown header key" knee calibrate --measured "$T/kb.csv"
printf '# side=left\n# side=right\ntest,flexion_deg,load,response,pcl\nvv,0,5,1,intact\n' >"$T/kb.csv"
expect_fail 1 "knee calibrate: duplicate key" "given twice" knee calibrate --measured "$T/kb.csv"
printf 'test,flexion_deg,load,response,pcl\n' >"$T/kb.csv"
expect_fail 1 "knee calibrate: no rows" "no measurements" knee calibrate --measured "$T/kb.csv"
printf '# pst-measured v1\ntest,flexion_deg,load,response,pcl\nvv,0,5,1,intact\n' >"$T/kb.csv"
expect_fail 1 "knee calibrate: a hip file's tag" "pst-measured" knee calibrate --measured "$T/kb.csv"
expect_fail 2 "knee calibrate: bad format" "--format" knee calibrate --measured "$T/k1.csv" --format csv
run_ok "knee predict on pst knee laxity output" knee predict --measured "$T/knee.csv" --format json
check "knee predict: the full set, the anchor's own laxity predicted near the nominal, self-check within the targets" json_check "$T/out" \
    'd["set"] == 1 and d["skipped_rows"] == 0 and len(d["structures"]) == 8 and all(abs(s["prestrain_shift"]) < 0.05 for s in d["structures"]) and d["check"]["buildable"] and not d["check"]["unreliable"] and d["check"]["vv_rmse_deg"] < 0.75 and d["check"]["ap_rmse_mm"] < 1.5 and d["check"]["vv_values"] == 44 and d["check"]["ap_values"] == 33'
run_ok "knee predict a left knee's file without intact AP rows" knee predict --measured - <"$T/kneem.csv"
check "knee predict text: VV-only set 3, the resected rows skipped, a self-check line" sh -c \
    'grep -q "^knee predict: -, set 3 (left knee, .*11 rows skipped)" "$1" && grep -q "^self-check (re-simulated - measured over the set.s curves): VV RMSE" "$1"' sh "$T/out"
run_ok "knee predict --set 5" knee predict --measured "$T/knee.csv" --set 5 --format json
check "knee predict --set 5: that set, 33 values compared (VV 0/90, AP 30)" json_check "$T/out" \
    'd["set"] == 5 and d["check"]["vv_values"] == 22 and d["check"]["ap_values"] == 11'
expect_fail 2 "knee predict: --set out of range" "--set must be 1..6" knee predict --measured "$T/knee.csv" --set 7
expect_fail 2 "knee predict: --measured required" "--measured FILE is required" knee predict
expect_fail 1 "knee predict: no complete subset" "no protocol subset complete" knee predict --measured "$T/k1.csv"
printf 'test,flexion_deg,load,response,pcl\nvv,0,5,1,intact\nvv,0,5,1.1,intact\n' >"$T/kb.csv"
expect_fail 1 "knee predict: a duplicate row" "a second row for the same test" knee predict --measured "$T/kb.csv"
run_ok "knee plan: medial slack, small grid, CSV" knee plan --realign medial --amount 2 --levels 5,5,1,3,1 --adl 1 --format csv
cp "$T/out" "$T/kplan.csv"
check "knee plan CSV: as is + 5 plans; plan 1 turns the component back (varus, internal), lowers J, has the ADL range" awk -F, \
    'NR == 1 { ok = $3 == "vv_deg" && $10 == "objective" && $23 == "adl_ap_medial_mm"; next }
     NR == 2 { j0 = $10 } NR == 3 { ok = ok && $3 >= 1 && $4 <= -1 && $10 < j0 / 4 && $23 > 0 && $35 == "ok" }
     END { exit !(ok && NR == 7) }' "$T/kplan.csv"
run_ok "knee plan --side left" knee plan --realign medial --amount 2 --levels 5,5,1,3,1 --adl 1 --format csv --side left
check "knee plan: the left knee (mirror image) gets the same plans" awk -F, \
    'NR == FNR { for (i = 2; i <= 24; i++) v[FNR, i] = $i; next }
     FNR > 1 { for (i = 2; i <= 24; i++) { if (i == 8) continue; d = $i - v[FNR, i]; if (d < 0) d = -d; if (d > 1e-6) bad = 1 } }
     END { exit bad }' "$T/kplan.csv" "$T/out"
run_ok "knee plan text and --svg" knee plan --levels 3,3,1,3,1 --release lcl:3 --adl 0 --svg "$T/kplan.svg"
check "knee plan text: as is, 5 plans, the objective stated; SVG with 8 curves" sh -c \
    'grep -q "^as is: no change" "$1" && grep -q "^plan 5 (candidate" "$1" && grep -q "ml_0^2 + ml_90^2 + ef^2" "$1" &&
     [ "$(grep -c "<polyline" "$2")" -eq 8 ]' sh "$T/out" "$T/kplan.svg"
run_ok "knee plan --format json" knee plan --levels 3,3,1,1,3 --adl 0 --format json --vv-window 1,4
check "knee plan JSON: 6 rows, objectives not below plan 1's" json_check "$T/out" \
    'len(d["rows"]) == 6 and all(r["objective"] >= d["rows"][1]["objective"] for r in d["rows"][1:])'
run_ok "knee plan --measured (calibrated to pst knee laxity output)" knee plan --measured "$T/knee.csv" --levels 3,3,1,3,1 --adl 0
check "knee plan --measured: plans of the calibrated knee" grep -q "^plan 1 (candidate" "$T/out"
expect_fail 2 "knee plan: even levels" "--levels: each count odd" knee plan --levels 4,5,3,3,1
expect_fail 2 "knee plan: four levels" "--levels must be five counts" knee plan --levels 5,5,3,3
expect_fail 2 "knee plan: unknown release" "--release must be" knee plan --release acl:3
expect_fail 2 "knee plan: --adl 6" "--adl must be" knee plan --adl 6
expect_fail 2 "knee plan: --side with --measured" "--side comes from" knee plan --measured "$T/knee.csv" --side left
expect_fail 2 "knee plan: bad format" "--format must be text, csv or json" knee plan --format xml
expect_fail 1 "knee plan: reversed VV window" "outside its documented range" knee plan --vv-window 5,1 --adl 0
expect_fail 1 "knee plan: a grid beyond 512" "plan:" knee plan --levels 9,9,3,3,1
run_ok "knee simulate: no effect, no noise" knee simulate
cp "$T/out" "$T/ksim.csv"
check "knee simulate: 88 rows, tagged; without effects the VV and intact AP rows are pst knee laxity's" awk -F, \
    'NR == FNR { if (FNR > 1) v[$1 "," $2 "," $3] = $4; next }
     /^# pst-knee-measured v1$/ { tag = 1 } /^(vv|ap),/ { n++; if ($5 == "intact") { d = $4 - v[$1 "," $2 "," $3]; if (d < 0) d = -d; if (d > 1e-6) bad = 1; m++ } }
     END { exit bad || !tag || n != 88 || m != 77 }' "$T/knee.csv" "$T/ksim.csv"
run_ok "knee simulate: a hidden slope, seeded noise" knee simulate --slope 3 --noise-vv 0.3 --noise-ap 0.3 --seed 9
cp "$T/out" "$T/ksim2.csv"
run_ok "knee simulate: the same seed again" knee simulate --slope 3 --noise-vv 0.3 --noise-ap 0.3 --seed 9
check "knee simulate: a seed gives the same file; the noise is stated in the header" sh -c \
    'cmp -s "$1" "$2" && grep -qx "# noise_vv_deg=0.3" "$1" && grep -qx "# noise_ap_mm=0.3" "$1"' sh "$T/out" "$T/ksim2.csv"
expect_fail 2 "knee simulate: slope out of range" "--slope must be a number" knee simulate --slope 20
expect_fail 2 "knee simulate: bad seed" "--seed must be" knee simulate --seed -1
expect_fail 2 "knee diagnose: --measured required" "--measured FILE is required" knee diagnose
grep -E '^(#|test)|^(vv|ap),0,' "$T/ksim2.csv" >"$T/ksim0.csv"
run_ok "knee diagnose --format json (the 0-degree rows of a simulated knee)" knee diagnose --measured "$T/ksim0.csv" --format json
check "knee diagnose JSON: verdict, four candidates, cells, the file's noise" json_check "$T/out" \
    'd["rows"] == 33 and d["verdict"] in ("adequate", "cause", "unexplained") and [c["effect"] for c in d["candidates"]] == ["slope", "joint_line", "pcl_flexion", "vv_offset"] and len(d["cells"]) == 3 and d["noise"]["source"] == "given" and (d["cause"] is None) == (d["verdict"] != "cause")'
run_ok "knee diagnose text" knee diagnose --measured "$T/ksim0.csv"
check "knee diagnose text: the verdict line and the baseline row" sh -c 'grep -q "^verdict: " "$1" && grep -q "^baseline  " "$1"' sh "$T/out"
run_ok "knee conformity --design mc" knee conformity --design mc
cp "$T/out" "$T/kmc.csv"
run_ok "knee conformity --design lc" knee conformity --design lc
check "knee conformity: MC above LC by 133.2/256.6/199.0/206.5 % sagittal and 83.2 % coronal at 0/30/60/90" awk -F, \
    'NR == FNR { s[FNR] = $3; c[FNR] = $4; next } FNR > 1 && $1 % 30 == 0 && $1 <= 90 {
       want = $1 == 0 ? 133.2 : $1 == 30 ? 256.6 : $1 == 60 ? 199.0 : 206.5
       ds = 100 * (s[FNR] / $3 - 1) - want; dc = 100 * (c[FNR] / $4 - 1) - 83.2
       if (ds < -0.05 || ds > 0.05 || dc < -0.05 || dc > 0.05) bad = 1; n++ } END { exit bad || n != 8 }' "$T/kmc.csv" "$T/out"
run_ok "knee passive --design lc" knee passive --design lc
check "knee passive: 121 rows 0..120 deg, all ok" sh -c \
    '[ "$(tail -n +2 "$1" | grep -c ",ok$")" -eq 121 ] && tail -n 1 "$1" | grep -q "^120,"' sh "$T/out"
run_ok "knee passive --side left --format json" knee passive --side left --format json
check "knee passive JSON: 121 rows" json_check "$T/out" 'len(d["rows"]) == 121 and d["side"] == "left"'
run_ok "knee recruitment --svg" knee recruitment --svg "$T/krec.svg"
check "knee recruitment: 13 rows and an SVG with a curve per recruited structure" sh -c \
    '[ "$(tail -n +2 "$1" | wc -l)" -eq 13 ] && grep -q "<svg" "$2" && [ "$(grep -c "<polyline" "$2")" -ge 3 ]' sh "$T/out" "$T/krec.svg"
run_ok "knee laxity --design mc --svg" knee laxity --design mc --svg "$T/klax.svg"
check "knee laxity --svg: VV (4) and AP (3) curves" sh -c '[ "$(grep -c "<polyline" "$1")" -eq 7 ]' sh "$T/klax.svg"
run_ok "knee gaps" knee gaps
cp "$T/out" "$T/kgap.csv"
run_ok "knee gaps --realign medial --amount 4" knee gaps --realign medial --amount 4
check "knee gaps: medial slack opens the medial extension gap by > 1 mm" awk -F, \
    'NR == FNR { if (FNR == 2) g = $4; next } FNR == 2 { exit !($4 > g + 1) }' "$T/kgap.csv" "$T/out"
run_ok "knee whatif --format json" knee whatif --format json
check "knee whatif JSON: baseline and three realignments at 0 and 90 deg, amounts in 0.5..4" json_check "$T/out" \
    'len(d["rows"]) == 8 and all(0.5 <= r["amount"] <= 4 for r in d["rows"][2:]) and d["rows"][0]["case"] == "none"'
run_ok "knee adl --design mc --activity stair_descent" knee adl --design mc --activity stair_descent
check "knee adl: one activity row, AP ranges > 0" awk -F, \
    'NR == 2 { ok = $1 == "stair_descent" && $2 > 0 && $3 > 0 } END { exit !(ok && NR == 2) }' "$T/out"
expect_fail 2 "knee gaps --realign without --amount" "go together" knee gaps --realign medial
expect_fail 2 "knee passive --design xx" "--design must be" knee passive --design xx
expect_fail 2 "knee adl --activity run" "--activity must be" knee adl --activity run
expect_fail 2 "knee gaps --amount 20" "--amount must be" knee gaps --realign lateral --amount 20
# ================================================= readers (inputs) ====
# Every reader: bounded line and file size, read errors are errors, "-" is
# standard input, BOM and CRLF alike, the format tag checked, nothing set is an
# error, a bad value echoed clipped.
# AddressSanitizer reserves terabytes of address space, so a sanitizer build
# runs these without the ulimit -v bound (the error and the empty output are
# still checked; the memory bound is checked by the plain builds).
vlimit() { if nm "$PST" 2>/dev/null | grep -q __asan_init; then :; else ulimit -v "$1"; fi; }
if command -v timeout >/dev/null 2>&1; then
    (vlimit 200000; timeout 10 "$PST" laxity --params /dev/zero >"$T/out" 2>"$T/err")
    rc=$?
    check "laxity --params /dev/zero: an error, bounded memory, no hang" sh -c \
        '[ "$1" -eq 1 ] && [ ! -s "$2" ] && grep -q "^pst: /dev/zero:1: line contains a NUL byte" "$3"' sh "$rc" "$T/out" "$T/err"
fi
{ printf '# '; head -c 50000000 /dev/zero | tr '\0' 'x'; printf '\nk1,70\n'; } >"$T/longline.csv"
(vlimit 60000; "$PST" laxity --params "$T/longline.csv" >"$T/out" 2>"$T/err")
rc=$?
check "a 50 MB comment line under ulimit -v: an error, no nominal metrics" sh -c \
    '[ "$1" -eq 1 ] && [ ! -s "$2" ] && grep -q "longline.csv:1: line longer than 4096 bytes" "$3"' sh "$rc" "$T/out" "$T/err"
rm -f "$T/longline.csv"
awk 'BEGIN { for (i = 0; i < 70000; i++) print "# a comment line of sixty-odd characters, repeated to pass 4 MiB"; print "k1,70" }' >"$T/big.csv"
expect_fail 1 "a params file over 4 MiB refused" "larger than 4194304 bytes" laxity --params "$T/big.csv"
"$PST" simulate >"$T/m40.csv"
n40=$(grep -c '^[a-z][a-z],' "$T/m40.csv")
awk -v n="$n40" '/^[a-z][a-z],/ { k++ } { print } k == int(n / 2) && !done { done = 1; printf "# "; for (i = 0; i < 5000; i++) printf "y"; print "" }' \
    "$T/m40.csv" >"$T/m40long.csv"
expect_fail 1 "measured file with a long line mid-file: not fitted on the first half" "line longer than" calibrate --measured "$T/m40long.csv"
printf '' >"$T/empty_implant.csv"
expect_fail 1 "empty implant file refused" "sets no key" envelope --implant "$T/empty_implant.csv"
printf 'name,value\n# nothing\n' >"$T/hdr_implant.csv"
expect_fail 1 "header-only implant file refused" "sets no key" envelope --implant "$T/hdr_implant.csv"
"$PST" laxity --params "$T/p5.csv" >"$T/lax_p5"
"$PST" laxity --params - <"$T/p5.csv" >"$T/out" 2>"$T/err"
check "--params - reads standard input" same "$T/out" "$T/lax_p5"
printf '\357\273\277name,value\r\np5,1.2\r\n' >"$T/p5bom.csv"
run_ok "params with BOM and CRLF" laxity --params "$T/p5bom.csv"
check "params with BOM and CRLF = plain" same "$T/out" "$T/lax_p5"
"$PST" implant | sed 's/^cup_inclination_deg,.*/cup_inclination_deg,50/' >"$T/imp50.csv"
"$PST" implant --implant "$T/imp50.csv" >"$T/imp50.out"
{ printf '\357\273\277'; sed 's/$/\r/' "$T/imp50.csv"; } >"$T/imp50bom.csv"
run_ok "implant with BOM and CRLF" implant --implant "$T/imp50bom.csv"
check "implant with BOM and CRLF = plain" same "$T/out" "$T/imp50.out"
"$PST" implant --implant - <"$T/imp50.csv" >"$T/out"
check "--implant - reads standard input" same "$T/out" "$T/imp50.out"
{ printf '\357\273\277'; sed 's/$/\r/' "$T/m40.csv"; } >"$T/m40bom.csv"
run_ok "calibrate: measured with BOM and CRLF" calibrate --measured "$T/m40bom.csv" --format json
cp "$T/out" "$T/cal_bom.json"
"$PST" calibrate --measured - --format json <"$T/m40.csv" >"$T/out" 2>"$T/err"
cp "$T/out" "$T/cal_stdin.json"
check "calibrate --measured - = the file with BOM and CRLF" python3 -c '
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
sys.exit(0 if a["params"] == b["params"] and a["n_measurements"] == b["n_measurements"] and b["measured"] == "-" else 1)
' "$T/cal_bom.json" "$T/cal_stdin.json"
{ echo '# pst-measured v2'; grep -v '^# pst-measured' "$T/m40.csv"; } >"$T/v2.csv"
expect_fail 1 "measured file tagged v2 refused" "pst-measured version v2 is not supported" calibrate --measured "$T/v2.csv"
{ echo '# pst-measured v1'; cat "$T/p5.csv"; } >"$T/wrongtag.csv"
expect_fail 1 "params reader refuses a pst-measured file" "a \"pst-measured\" file, not one this command reads (pst-params v1)" laxity --params "$T/wrongtag.csv"
{ echo '# pst-params v1'; cat "$T/p5.csv"; } >"$T/p5tag.csv"
run_ok "params tagged pst-params v1" laxity --params "$T/p5tag.csv"
check "params tagged pst-params v1 = untagged" same "$T/out" "$T/lax_p5"
long=$(awk 'BEGIN { for (i = 0; i < 500; i++) printf "9"; }')
printf 'k1,%s\n' "$long" >"$T/longval.csv"
expect_fail 1 "a long bad value is refused" "k1: " laxity --params "$T/longval.csv"
check "a long bad value is echoed at most ~60 characters" sh -c '[ "$(head -n 1 "$1" | wc -c)" -lt 160 ] && grep -q "\.\.\." "$1"' sh "$T/err"
printf 'dof,flexion_deg,torque_Nm,angle_deg\nir,0,5,%s\n' "$long" >"$T/longval.csv"
expect_fail 1 "measured: a long bad value is refused" "angle_deg" calibrate --measured "$T/longval.csv"
check "measured: a long bad value is echoed at most ~60 characters" sh -c '[ "$(head -n 1 "$1" | wc -c)" -lt 160 ]' sh "$T/err"
# data the model cannot produce: refused or flagged before fitting
"$PST" laxity | awk -F, 'NR==1{print "dof,flexion_deg,torque_Nm,angle_deg"} NR>1 && $5=="ok"{print $1","$2","$3","$4}' >"$T/lx.csv"
awk -F, 'NR == 2 { print $1","$2","$3",-180"; next } { print }' "$T/lx.csv" >"$T/m180.csv"
expect_fail 1 "calibrate: an angle of -180 deg refused (outside the model)" "m180.csv:2: angle_deg = -180 is outside [-40, 120]" calibrate --measured "$T/m180.csv"
awk -F, 'NR == 3 { $4 = $4 - 20 } { OFS = ","; print }' "$T/lx.csv" >"$T/mswap.csv"
expect_fail 1 "calibrate: a 5 N*m angle below the 1 N*m angle refused" "laxity cannot fall as the torque rises" calibrate --measured "$T/mswap.csv"
awk -F, 'NR == 1 { print; next } { printf "%s,%s,%s,%.5f\n", $1, $2, $3, $4 / 57.29578 }' "$T/lx.csv" >"$T/mrad.csv"
run_ok "calibrate on angles in radians runs" calibrate --measured "$T/mrad.csv" --format json
check "calibrate on radians: warned, degrees expected" grep -q "mrad.csv:2: warning: every angle is below pi.*degrees expected" "$T/err"
check "calibrate on radians: parameters at a bound flagged in JSON" json_check "$T/out" 'len(d["at_bound"]) > 0 and all(b["bound"] in ("lower", "upper") for b in d["at_bound"])'
run_ok "calibrate text on radians" calibrate --measured "$T/mrad.csv"
check "calibrate text on radians: AT BOUND flagged" sh -c 'grep -q "AT BOUND" "$1" && grep -q "on a bound of the fit" "$2"' sh "$T/out" "$T/err"
run_ok "calibrate on the nominal metrics" calibrate --measured "$T/lx.csv" --format json
check "calibrate on good data: nothing at a bound" json_check "$T/out" 'd["at_bound"] == []'
printf 'name,value\nk1,0.06\n' >"$T/kn.csv"
run_ok "params with k1 = 0.06 (kN/mm) still read" laxity --params "$T/kn.csv"
check "params with k1 = 0.06: warned, N/mm expected" grep -q "kn.csv:2: warning: k1 = 0.06 is below 1 N/mm: N/mm expected" "$T/err"
expect_fail 2 "calibrate --noise 1e-100: refused with the documented range" "[1e-06, 45]" calibrate --measured "$T/lx.csv" --noise 1e-100
run_ok "calibrate --noise 1e-6 (the smallest allowed) works" calibrate --measured "$T/lx.csv" --noise 1e-6 --format json
check "calibrate --noise 1e-6: finite standard errors" json_check "$T/out" 'd["noise_deg"] == 1e-06 and all(v == v for v in d["stderr"].values())'
# calibrate writes a params file that the other commands read back
run_ok "calibrate --format params" calibrate --measured "$T/lx.csv" --format params
cp "$T/out" "$T/calp.csv"
run_ok "laxity reads calibrate's params file" laxity --params "$T/calp.csv"
check "calibrate's params reproduce the measured laxity (0.05 deg)" python3 -c '
import sys
a = [l.split(",") for l in open(sys.argv[1]).read().split("\n")[1:] if l]
b = [l.split(",") for l in open(sys.argv[2]).read().split("\n")[1:] if l]
m = {tuple(r[:3]): float(r[3]) for r in a}
sys.exit(0 if len(b) == 40 and all(r[4] != "ok" or abs(float(r[3]) - m[tuple(r[:3])]) < 0.05 for r in b) else 1)
' "$T/lx.csv" "$T/out"
run_ok "calibrate -o FILE with the text report" calibrate --measured "$T/lx.csv" -o "$T/calo.csv"
check "calibrate -o: the same params file, the report on stdout" sh -c 'cmp -s "$1" "$2" && grep -q "^pst calibrate:" "$3"' sh "$T/calo.csv" "$T/calp.csv" "$T/out"
run_ok "envelope reads calibrate's params file" envelope --params "$T/calp.csv"
run_ok "whatif reads calibrate's params file" whatif --params "$T/calp.csv"
"$PST" laxity >"$T/laxout.csv"
run_ok "calibrate reads pst laxity output as measured data" calibrate --measured "$T/laxout.csv" --format json
check "calibrate on laxity output: the ok rows" json_check "$T/out" 'd["n_measurements"] == 40'
# the prediction checks itself (pst_predict_check): by default, text and JSON
"$PST" laxity >"$T/nomlax.csv"
run_ok "predict the nominal specimen" predict --set 1 --laxity "$T/nomlax.csv" --format json
check "predict JSON: self-check consistent for a central specimen" json_check "$T/out" \
    'd["self_check"]["unreliable"] is False and d["self_check"]["rms_deg"] < d["self_check"]["threshold_deg"] and d["self_check"]["n_compared"] == 32'
check "predict JSON: k2 is reported as not informed by the laxity" json_check "$T/out" '"k2" in d["self_check"]["uninformed"] and "k1" not in d["self_check"]["uninformed"]'
printf 'name,value\nk1,26\np5,0.60\n' >"$T/outlier.csv"
"$PST" laxity --params "$T/outlier.csv" >"$T/outlier_lax.csv"
check "the outlier's laxity is all in range (nothing to warn about there)" sh -c '! grep -v ",ok$" "$1" | grep -q "^[a-z][a-z],"' sh "$T/outlier_lax.csv"
run_ok "predict the outlier (k1 26 N/mm, p5 0.60)" predict --set 1 --laxity "$T/outlier_lax.csv" --format json
cp "$T/out" "$T/outlier_pred.json"
check "predict the outlier: flagged unreliable in JSON" json_check "$T/outlier_pred.json" \
    'd["self_check"]["unreliable"] is True and d["self_check"]["rms_deg"] > d["self_check"]["threshold_deg"]'
check "predict the outlier: a warning that says to calibrate" grep -q "UNRELIABLE prediction.*calibrate instead: pst calibrate --measured" "$T/err"
run_ok "predict the outlier, CSV" predict --set 1 --laxity "$T/outlier_lax.csv"
cp "$T/out" "$T/outlier_pred.csv"
check "predict CSV: the self-check is a comment of the params file" grep -q "^# self-check: .*UNRELIABLE" "$T/outlier_pred.csv"
run_ok "the flagged prediction still reads back as a params file" laxity --params "$T/outlier_pred.csv"
check "the self-check residual is the re-simulation's (0.05 deg)" python3 -c '
import json, sys, math
inp = {tuple(l.split(",")[:3]): float(l.split(",")[3]) for l in open(sys.argv[1]).read().split("\n")[1:] if l}
sim = {tuple(l.split(",")[:3]): l.split(",") for l in open(sys.argv[2]).read().split("\n")[1:] if l}
d = json.load(open(sys.argv[3]))
keys = [k for k in inp if k[1] != "45"]
r = [float(sim[k][3]) - inp[k] for k in keys if sim[k][4] == "ok"]
rms = math.sqrt(sum(x * x for x in r) / len(r))
sys.exit(0 if len(keys) == 32 and abs(rms - d["self_check"]["rms_deg"]) < 0.05 else 1)
' "$T/outlier_lax.csv" "$T/out" "$T/outlier_pred.json"
# one measured format: predict reads pst-measured v1 (4 columns) and its # pcs=
awk -F, 'NR == 1 { print "# pst-measured v1"; print "# pcs=1,0,-0.5,0"; print "dof,flexion_deg,torque_Nm,angle_deg"; next } $5 == "ok" { print $1","$2","$3","$4 }' "$T/spec_lax.csv" >"$T/spec_msr.csv"
run_ok "predict reads a pst-measured v1 file" predict --set 1 --laxity "$T/spec_msr.csv"
check "predict: pst-measured v1 with # pcs = pst laxity output with --pcs" same "$T/out" "$T/pred.csv"
# the envelope carries its decision (text and JSON)
run_ok "envelope JSON" envelope --format json
check "envelope JSON: a decision per manoeuvre that follows the margins" json_check "$T/out" '
all(d["decision"][m] == ("protected" if (d[m]["margin_kind"] == "at_least" or (d[m]["margin_kind"] == "exact" and d[m]["margin_deg"] > 0)) else "at risk") for m in ("anterior", "posterior"))
and d["decision"]["inside_envelope"] == all(d["decision"][m] == "protected" for m in ("anterior", "posterior"))
and sorted(d["decision"]["at_risk"]) == sorted(m for m in ("anterior", "posterior") if d["decision"][m] == "at risk")'
run_ok "envelope text" envelope
check "envelope text: one decision line with both margins" sh -c '[ "$(grep -c "^decision: " "$1")" -eq 1 ] && grep "^decision: " "$1" | grep -q "anterior .*posterior "' sh "$T/out"
printf 'name,value\nk1,0.06\nk2,0.06\nk3,0.06\nk4,0.06\nk5,0.06\nk6,0.06\n' >"$T/kn6.csv"
run_ok "envelope with stiffness typed in kN/mm" envelope --params "$T/kn6.csv" --format json
check "envelope kN/mm: warned, and the decision is at risk, not protected" sh -c \
    'grep -q "N/mm expected" "$1" && python3 -c "import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d[\"decision\"][\"overall\"] == \"at risk\" else 1)" "$2"' sh "$T/err" "$T/out"
run_ok "envelope --svg" envelope --svg "$T/env.svg"
check "envelope SVG: the decision is its caption" grep -q ">Decision: .*anterior .*margin .*posterior .*margin" "$T/env.svg"
check "envelope SVG: no margin label runs into the legend (x >= 705)" python3 -c '
import re, sys
ok = True
for m in re.finditer(r"<text x=\"([0-9.]+)\"[^>]*?(?:text-anchor=\"(\w+)\")?>(\w+): margin [^<]*</text>", open(sys.argv[1]).read()):
    x, anchor, text = float(m.group(1)), m.group(2) or "start", m.group(0)
    width = 7.0 * len(re.sub("<[^>]*>", "", text))
    right = x if anchor == "end" else x + width
    ok = ok and right < 705
sys.exit(0 if ok else 1)
' "$T/env.svg"
# ========================================================= readers end ====

# ---------------------------------------------------------- write error ----
if [ -w /dev/full ]; then
    "$PST" laxity >/dev/full 2>"$T/err"
    rc=$?
    check "write error on stdout exits 1 with a message" sh -c '[ "$1" -eq 1 ] && grep -q "^pst: write error" "$2"' sh "$rc" "$T/err"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
