#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tools/knee_study.sh [PST] - the knee's balance and daily-activity study
# (docs/knee.md "Balance" and "Daily activities"): the what-if amounts found
# on the MC design, then the AP range of the condylar low points (mean of the
# two condyles) for gait, stair descent and sit-to-stand on MC and LC,
# balanced and with each realignment; LC over MC in percent per activity
# (averaged over the balance states, as the dissertation does).
set -e
pst=${1:-build/pst}
w=$("$pst" knee whatif --design mc | awk -F, '$3 == 0 && $1 != "none" { printf "%s=%s ", $1, $2 }')
echo "what-if amounts (MC design, degrees / mm): $w"
printf '%-6s %-11s %8s %8s %8s\n' design balance gait stair sit
for d in mc lc; do
    for c in none $w; do
        name=${c%%=*}
        if [ "$name" = none ]; then opt=""; else opt="--realign $name --amount ${c#*=}"; fi
        # shellcheck disable=SC2086
        "$pst" knee adl --design "$d" $opt | awk -F, -v d="$d" -v n="$name" \
            'NR > 1 { v[NR - 1] = $4 } END { printf "%-6s %-11s %8.2f %8.2f %8.2f\n", d, n, v[1], v[2], v[3] }'
    done
done | tee /tmp/knee_study.$$
awk '{ s[$1, 3] += $3; s[$1, 4] += $4; s[$1, 5] += $5 }
     END { printf "LC over MC, %% (mean over balance states): gait %.0f, stair descent %.0f, sit-to-stand %.0f\n",
           100 * (s["lc", 3] / s["mc", 3] - 1), 100 * (s["lc", 4] / s["mc", 4] - 1), 100 * (s["lc", 5] / s["mc", 5] - 1) }' /tmp/knee_study.$$
rm -f /tmp/knee_study.$$
