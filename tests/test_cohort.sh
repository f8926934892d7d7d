#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# test_cohort.sh GEN_SHAPE - the real-cohort path of tools/gen_shape.c: the
# synthetic cohort written as a cohort file and read back gives the same
# modes as the shipped table; malformed cohort files are rejected with the
# file, line and field. Run by .ci/run after `make tables` (double build).
GEN=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

"$GEN" --synthetic --cohort-out "$T/cohort.csv" --out "$T/synthetic.c" 2>/dev/null && ok || bad "synthetic run"
[ "$(grep -c '^S' "$T/cohort.csv")" -eq $((156 * 720)) ] && ok || bad "cohort file has 156 x 720 node rows"
"$GEN" --cohort "$T/cohort.csv" --out "$T/real.c" 2>/dev/null && ok || bad "cohort file read back"
# the numbers (everything after the header comment and the source line) agree
# to the 9 printed digits but for rounding of the re-read coordinates
python3 - "$T/synthetic.c" "$T/real.c" <<'PY' && ok || bad "modes from the cohort file = shipped modes (1e-6 mm)"
import re, sys
num = re.compile(r"PST_R\(([^)]*)\)")
a = [float(x) for x in num.findall(open(sys.argv[1]).read())]
b = [float(x) for x in num.findall(open(sys.argv[2]).read())]
sys.exit(0 if len(a) == len(b) and max(abs(x - y) for x, y in zip(a, b)) < 1e-6 else 1)
PY
cmp -s "$T/synthetic.c" tables/shape_modes.c && ok || bad "synthetic run = committed tables/shape_modes.c"

expect() { # expect DESC PATTERN FILE
    if "$GEN" --cohort "$3" --out "$T/x.c" 2>"$T/err"; then bad "$1: accepted"
    elif grep -qF -- "$2" "$T/err"; then ok
    else bad "$1: message lacks '$2': $(cat "$T/err")"; fi
}
head -n 3 "$T/cohort.csv" | sed 's/^hip,site/hip,place/' >"$T/b1.csv"
expect "bad header" "expected header" "$T/b1.csv"
{ sed -n 1,2p "$T/cohort.csv"; grep '^S001,' "$T/cohort.csv" | sed '5d'; grep '^S002,' "$T/cohort.csv"; } >"$T/b2.csv"
expect "missing node" "lacks rim node" "$T/b2.csv"
{ sed -n 1,2p "$T/cohort.csv"; grep '^S001,' "$T/cohort.csv" | sed '5s/,4,/,3,/'; } >"$T/b3.csv"
expect "duplicate node" "given twice" "$T/b3.csv"
{ sed -n 1,2p "$T/cohort.csv"; grep '^S001,' "$T/cohort.csv" | sed '7s/,[^,]*$/,nan/'; } >"$T/b4.csv"
expect "nan coordinate" "z_mm: 'nan' is not a finite number" "$T/b4.csv"
{ sed -n 1,2p "$T/cohort.csv"; grep '^S001,' "$T/cohort.csv" | sed '7s/,rim,/,cup,/'; } >"$T/b5.csv"
expect "bad site" "field site" "$T/b5.csv"
{ sed -n 1,2p "$T/cohort.csv"; grep '^S001,' "$T/cohort.csv" | sed '9s/^S001,rim,8,/S001,rim,360,/'; } >"$T/b6.csv"
expect "node out of range" "field node" "$T/b6.csv"
{ sed -n 1,2p "$T/cohort.csv"; grep -E '^S00[1-3],' "$T/cohort.csv"; } >"$T/b7.csv"
expect "too few hips" "at least 6 hips" "$T/b7.csv"
expect "no such file" "No such file" "$T/nonexistent.csv"
{ printf 'hip,site,node,x_mm,y_mm,z_mm\n'; head -c 600 /dev/zero | tr '\0' '#'; printf '\n'; } >"$T/b8.csv"
expect "line too long" "line longer than" "$T/b8.csv"
expect "a directory (read error)" "read error" "$T"
{ printf '\357\273\277'; sed 's/$/\r/' "$T/cohort.csv"; } >"$T/bom.csv"
"$GEN" --cohort "$T/bom.csv" --out "$T/bom.c" 2>/dev/null && sed "s|bom.csv|cohort.csv|" "$T/bom.c" | cmp -s - "$T/real.c" && ok ||
    bad "a UTF-8 BOM and CRLF line ends read as the plain file"
echo "test_cohort: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
