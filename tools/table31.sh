#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# The ten Table 3.1 specimens (with their twist) on the nominal geometry: pst's
# 5 N*m IR/ER at 30 and 90 deg flexion against the Chapter-3 measured means
# (IR 76.0 +- 19.3 / 47.8 +- 19.7 deg, ER 26.3 +- 9.1 / 39.7 +- 15.9 deg).
# usage: sh tools/table31.sh [PST_BINARY]     (default build/pst)
set -e
pst=${1:-build/pst}
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
printf 'id,ir30,ir90,er30,er90\n'
grep -v '^#' tables/seed_table3_1.csv | tail -n +2 | while IFS=, read -r id p1 p2 p3 p4 p5 p6 k1 k2 k3 k4 k5 k6 tw; do
    printf 'name,value\np1,%s\np2,%s\np3,%s\np4,%s\np5,%s\np6,%s\nk1,%s\nk2,%s\nk3,%s\nk4,%s\nk5,%s\nk6,%s\ntwist_deg,%s\n' \
        "$p1" "$p2" "$p3" "$p4" "$p5" "$p6" "$k1" "$k2" "$k3" "$k4" "$k5" "$k6" "$tw" > "$t/p.csv"
    "$pst" laxity --params "$t/p.csv" > "$t/l.csv"
    get() { awk -F, -v d="$1" -v f="$2" '$1 == d && $2 == f && $3 == 5 { print ($5 == "ok" ? $4 : $5) }' "$t/l.csv"; }
    printf '%s,%s,%s,%s,%s\n' "$id" "$(get ir 30)" "$(get ir 90)" "$(get er 30)" "$(get er 90)"
done > "$t/rows.csv"
cat "$t/rows.csv"
awk -F, '{ for (i = 2; i <= 5; i++) { s[i] += $i; q[i] += $i * $i } n++ }
    END { split("76.0 47.8 26.3 39.7", m, " "); split("19.3 19.7 9.1 15.9", sd, " ");
          split("ir30 ir90 er30 er90", nm, " ");
          for (i = 2; i <= 5; i++) { mu = s[i] / n; v = (q[i] - n * mu * mu) / (n - 1);
            printf "mean %s: pst %.1f +- %.1f, measured %.1f +- %.1f, diff %+.1f\n", nm[i-1], mu, sqrt(v), m[i-1], sd[i-1], mu - m[i-1] } }' "$t/rows.csv"
