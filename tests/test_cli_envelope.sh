#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tests/test_cli_envelope.sh - contract tests of `pst envelope`, `pst whatif`,
# `pst implant`.   sh tests/test_cli_envelope.sh PATH_TO_PST_BINARY
# Ends with one line "N passed, N failed". Needs POSIX sh and python3.
# No model numbers are hard-coded: formats, consistency and invariants only.
PST=$1
if [ -z "$PST" ] || [ ! -x "$PST" ]; then
    echo "usage: sh tests/test_cli_envelope.sh PATH_TO_PST_BINARY" >&2
    echo "0 passed, 1 failed"
    exit 1
fi
case $PST in /*) ;; *) PST=$(pwd)/$PST ;; esac
T=$(mktemp -d "${TMPDIR:-/tmp}/pst_env.XXXXXX") || { echo "0 passed, 1 failed"; exit 1; }
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
check() { d=$1; shift; if "$@"; then ok; else bad "$d"; fi; }
run() { "$PST" "$@" >"$T/out" 2>"$T/err"; rc=$?; }
run_ok() { d=$1; shift; run "$@"; if [ "$rc" -eq 0 ]; then ok; else bad "$d: exit $rc: $(head -n 2 "$T/err")"; fi; }
expect_fail() {
    want=$1; d=$2; pat=$3; shift 3
    run "$@"
    if [ "$rc" -ne "$want" ]; then bad "$d: exit $rc, want $want ($(head -n 1 "$T/err"))"
    elif [ -s "$T/out" ]; then bad "$d: printed a partial result"
    elif ! head -n 1 "$T/err" | grep -q '^pst: '; then bad "$d: stderr lacks 'pst: '"
    elif ! grep -qF -- "$pat" "$T/err"; then bad "$d: stderr lacks '$pat': $(head -n 1 "$T/err")"
    else ok; fi
}

# --------------------------------------------------------------- implant ----
run_ok "implant prints the defaults" implant
cp "$T/out" "$T/implant.csv"
check "implant file has a header and 16 keys" sh -c '[ "$(head -n 1 "$1")" = name,value ] && [ "$(wc -l < "$1")" -eq 17 ]' sh "$T/implant.csv"
run_ok "implant --implant reads its own output" implant --implant "$T/implant.csv"
check "implant round trip is identical" cmp -s "$T/out" "$T/implant.csv"
printf 'name,value\nliner,standard\nhead_diameter_mm,28\nbogus,1\n' > "$T/bad1.csv"
expect_fail 1 "unknown implant key names file and line" "bad1.csv:4: unknown key \"bogus\"" envelope --implant "$T/bad1.csv"
printf 'cup_inclination_deg,75\n' > "$T/bad2.csv"
expect_fail 1 "out-of-range implant value" "bad2.csv:1: cup_inclination_deg = 75 is outside [20, 70]" envelope --implant "$T/bad2.csv"
printf 'liner,ceramic\n' > "$T/bad3.csv"
expect_fail 1 "bad liner name" "liner: \"ceramic\"" whatif --implant "$T/bad3.csv"
printf 'head_diameter_mm,28\nhead_diameter_mm,32\n' > "$T/bad4.csv"
expect_fail 1 "duplicate implant key" "duplicate key head_diameter_mm" envelope --implant "$T/bad4.csv"
printf 'liner,dual_mobility\nhead_diameter_mm,32\nouter_diameter_mm,38\n' > "$T/bad5.csv"
expect_fail 1 "dual-mobility wall too thin" "implant refused" envelope --implant "$T/bad5.csv"
printf 'cup_anteversion_deg,nan\n' > "$T/bad6.csv"
expect_fail 1 "nan in an implant file" "not a finite number" envelope --implant "$T/bad6.csv"
expect_fail 1 "missing implant file" "cannot open" envelope --implant "$T/none.csv"

# ------------------------------------------------------------ usage ----
expect_fail 2 "envelope --format csv is a usage error" "--format must be text or json" envelope --format csv
expect_fail 2 "envelope --threshold 0" "--threshold must be" envelope --threshold 0
expect_fail 2 "envelope --threshold 51" "--threshold must be" envelope --threshold 51
expect_fail 2 "envelope unknown option" "unknown option --dof" envelope --dof ir
expect_fail 2 "whatif --svg is not an option" "unknown option --svg" whatif --svg x.svg
run_ok "envelope --help" envelope --help
check "help documents the implant file" grep -q 'outer_diameter_mm' "$T/out"

# ------------------------------------------------------------ envelope ----
run_ok "envelope text" envelope
check "text names both manoeuvres" sh -c 'grep -q "^anterior" "$1" && grep -q "^posterior" "$1"' sh "$T/out"
check "text has 16 map rows" sh -c '[ "$(grep -cE "^ +-?[0-9]+ +" "$1")" -eq 16 ]' sh "$T/out"
check "text prints no nan" sh -c '! grep -qi nan "$1"' sh "$T/out"
run_ok "envelope json" envelope --format json
cp "$T/out" "$T/env.json"
check "json: manoeuvre keys, margin = impingement - capsule, 160 map cells, classes" python3 - "$T/env.json" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))
for m in ("anterior", "posterior"):
    o = d[m]
    for k in ("capsule_limit_deg", "impingement_deg", "margin_deg", "torque_at_impingement_Nm"):
        assert k in o, (m, k)
    if o["margin_kind"] == "exact":
        assert abs(o["margin_deg"] - (o["impingement_deg"] - o["capsule_limit_deg"])) < 2e-4, m
    if o["impingement_deg"] is not None:
        assert len(o["sector_forces_at_impingement_N"]) == 6
        t = o["torques_at_impingement_Nm"]
        c = (t["flexion"] ** 2 + t["adduction"] ** 2 + t["internal_rotation"] ** 2) ** 0.5
        assert abs(c - o["torque_at_impingement_Nm"]) < 2e-3, (c, o)
cells = d["map"]["cells"]
assert len(cells) == 160
n_un = 0
for c in cells:
    if c["margin_kind"] == "exact":
        assert abs(c["margin_deg"] - (c["impingement_deg"] - c["capsule_deg"])) < 2e-4
        assert (c["protection"] == "protected") == (c["margin_deg"] > 0), c
    n_un += c["protection"] == "unprotected"
assert n_un == d["map"]["unprotected"]
PYEOF
run_ok "envelope --side left json" envelope --side left --format json
check "left hip: the mirror gives the same manoeuvre results" python3 - "$T/env.json" "$T/out" <<'PYEOF'
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
for m in ("anterior", "posterior"):
    for k in ("capsule_limit_deg", "impingement_deg", "margin_deg", "torque_at_impingement_Nm"):
        x, y = a[m][k], b[m][k]
        assert (x is None) == (y is None) and (x is None or abs(x - y) < 2e-3), (m, k, x, y)
PYEOF
# a larger standard head impinges later on both manoeuvres
printf 'liner,standard\nhead_diameter_mm,28\n' > "$T/h28.csv"
printf 'liner,standard\nhead_diameter_mm,36\n' > "$T/h36.csv"
"$PST" envelope --implant "$T/h28.csv" --format json > "$T/h28.json" 2>/dev/null
"$PST" envelope --implant "$T/h36.csv" --format json > "$T/h36.json" 2>/dev/null
check "36 mm head impinges later than 28 mm on both manoeuvres" python3 - "$T/h28.json" "$T/h36.json" <<'PYEOF'
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
for m in ("anterior", "posterior"):
    assert b[m]["impingement_deg"] > a[m]["impingement_deg"], m
PYEOF
run_ok "envelope --svg" envelope --svg "$T/env.svg"
check "svg is well-formed XML with boundaries, paths and labelled axes" python3 - "$T/env.svg" <<'PYEOF'
import sys, xml.etree.ElementTree as ET
r = ET.parse(sys.argv[1]).getroot()
ns = "{http://www.w3.org/2000/svg}"
assert r.tag == ns + "svg"
assert len(r.findall(".//" + ns + "polyline")) >= 4
texts = " ".join(t.text or "" for t in r.iter(ns + "text"))
assert "flexion (deg" in texts and "rotation (deg" in texts and "anterior" in texts and "posterior" in texts
PYEOF
check "svg: the solid capsule line at the markers' 10 N*m, the 5 N*m threshold dashed" python3 - "$T/env.svg" <<'PYEOF'
import sys, xml.etree.ElementTree as ET
r = ET.parse(sys.argv[1]).getroot()
ns = "{http://www.w3.org/2000/svg}"
texts = [t.text or "" for t in r.iter(ns + "text")]
assert "capsule at 10 N*m (markers)" in texts and "capsule at 5 N*m (map)" in texts, texts
solid = [p for p in r.iter(ns + "polyline") if p.get("stroke") == "#1f5fbf" and p.get("stroke-dasharray") is None]
dashed = [p for p in r.iter(ns + "polyline") if p.get("stroke") == "#1f5fbf" and p.get("stroke-dasharray") == "2 2"]
assert solid and dashed and solid[0].get("points") != dashed[0].get("points")
PYEOF
run_ok "envelope --threshold 10 --svg" envelope --threshold 10 --svg "$T/env10.svg"
check "svg at a 10 N*m threshold: one capsule line" python3 - "$T/env10.svg" <<'PYEOF'
import sys, xml.etree.ElementTree as ET
r = ET.parse(sys.argv[1]).getroot()
ns = "{http://www.w3.org/2000/svg}"
texts = [t.text or "" for t in r.iter(ns + "text")]
assert "capsule at 10 N*m" in texts and not any("(map)" in t for t in texts), texts
assert not [p for p in r.iter(ns + "polyline") if p.get("stroke-dasharray") == "2 2"]
PYEOF
expect_fail 1 "svg to an unwritable path" "cannot write" envelope --svg /nonexistent/dir/x.svg

# --------------------------------------------------------------- whatif ----
run_ok "whatif text" whatif
check "whatif text lists the plan and ranks from 1" sh -c 'grep -q "plan as given" "$1" && grep -qE "^ +1 " "$1"' sh "$T/out"
run_ok "whatif json" whatif --format json
check "whatif json: ranks 1..n, sorted by worst margin, worst = min of the two" python3 - "$T/out" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1]))["alternatives"]
assert len(d) >= 15
assert [a["rank"] for a in d] == list(range(1, len(d) + 1))
ok = [a for a in d if a["status"] == "ok"]
w = [a["worst_margin_deg"] for a in ok]
assert w == sorted(w, reverse=True)
for a in ok:
    assert abs(a["worst_margin_deg"] - min(a["anterior"]["margin_deg"], a["posterior"]["margin_deg"])) < 1e-3
    assert a["reason"]
PYEOF
"$PST" envelope --format json > "$T/e.json" 2>/dev/null
check "whatif 'plan as given' equals envelope's manoeuvres" python3 - "$T/out" "$T/e.json" <<'PYEOF'
import json, sys
w = json.load(open(sys.argv[1]))["alternatives"]; e = json.load(open(sys.argv[2]))
p = [a for a in w if a["alternative"] == "plan as given"][0]
for m in ("anterior", "posterior"):
    assert abs(p[m]["margin_deg"] - e[m]["margin_deg"]) < 1e-4
PYEOF

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
