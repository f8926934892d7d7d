#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# port/firmware/test_firmware.sh ELF HOST_FLOAT_PROBE - run the firmware example
# under qemu-system-arm -M mps2-an386 with semihosting and check it: exit status
# 0, "firmware: ok", 40 metrics each within 2 mdeg of the host float build
# (the firmware truncates to mdeg; newlib's libm is not glibc's), the 12
# parameters of pst_predict set 1 printed, the envelope of the predicted capsule
# (both manoeuvres: capsule limit, impingement and margin within 2 mdeg of the
# host float probe's "envelope predicted" lines, statuses, margin kind and
# feature equal, the decision line), no allocator linked in. Without
# qemu the run is reported as skipped (counted as a failure when
# PST_REQUIRE_QEMU=1, as CI sets it). Ends with "N passed, N failed".
ELF=$1; PROBE=$2
QEMU=${QEMU_ARM:-qemu-system-arm}
T=$(mktemp -d "${TMPDIR:-/tmp}/pst_fw.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
check() { d=$1; shift; if "$@"; then ok; else bad "$d"; fi; }

check "firmware image exists" test -f "$ELF"
check "no allocator in the image" sh -c "! arm-none-eabi-nm '$ELF' | grep -Eq ' (malloc|_malloc_r|calloc|realloc|free|_sbrk)\$'"
if ! command -v "$QEMU" >/dev/null 2>&1; then
    echo "firmware: $QEMU not installed: not run"
    [ "${PST_REQUIRE_QEMU:-0}" = 1 ] && bad "qemu required"
    echo "pst tests (firmware, not run):"; echo "$pass passed, $fail failed"
    [ "$fail" -eq 0 ]; exit
fi
timeout 120 "$QEMU" -M mps2-an386 -display none -monitor none -serial none \
    -chardev file,id=sh,path="$T/fw.out" -semihosting-config enable=on,target=native,chardev=sh \
    -kernel "$ELF" </dev/null
rc=$?
check "qemu exit status 0 (got $rc)" test "$rc" -eq 0
check "firmware: ok" grep -q '^firmware: ok$' "$T/fw.out"
check "40 metrics" test "$(grep -c '^metric ' "$T/fw.out")" -eq 40
check "12 predicted parameters (pst_predict set 1)" test "$(grep -Ec '^predict [kp][1-6] ' "$T/fw.out")" -eq 12
check "envelope: 7 lines per manoeuvre and the decision" \
    test "$(grep -Ec '^envelope (anterior|posterior) ' "$T/fw.out")" -eq 14 -a \
         "$(grep -Ec '^envelope decision [01] ' "$T/fw.out")" -eq 1
"$PROBE" >"$T/host.out" || bad "host probe"
# firmware "envelope anterior margin -6828 mdeg" against the host's
# "envelope predicted M capsule impingement margin ... cs is kind feature"
env_worst=$(awk '
    FNR == NR { if ($1 == "envelope" && $2 == "predicted") {
                    m = $3 == 0 ? "anterior" : "posterior"
                    h[m " capsule"] = $4; h[m " impingement"] = $5; h[m " margin"] = $6
                    h[m " capsule status"] = $18; h[m " impingement status"] = $19
                    h[m " margin kind"] = $20; h[m " feature"] = $21; n++ }
                next }
    $1 == "envelope" && ($2 == "anterior" || $2 == "posterior") {
        key = $2; for (i = 3; i < NF; i++) { if ($i ~ /^-?[0-9]+$/) break; key = key " " $i }
        if (!(key in h)) { bad = 1; next }
        if ($NF == "mdeg") { d = $(NF - 1) / 1000 - h[key]; if (d < 0) d = -d; if (d > w) w = d }
        else if ($NF != h[key]) bad = 1
        seen++ }
    END { if (bad || n != 2 || seen != 14) print "mismatch"; else printf "%.4f\n", w }' "$T/host.out" "$T/fw.out")
check "firmware envelope = host float envelope (predicted capsule) within 0.002 deg (worst $env_worst)" \
    awk -v w="$env_worst" 'BEGIN { exit !(w != "mismatch" && w + 0 <= 0.002) }'
# firmware "metric ir 0 1 37140 mdeg" (dof, flexion index, torque index) against
# the host's "metric i angle status", in the same order
worst=$(grep '^metric ' "$T/fw.out" | awk '{print $5, $6}' >"$T/fw.m"; grep '^metric ' "$T/host.out" | awk '{print $3, $4}' >"$T/host.m"
        paste -d' ' "$T/fw.m" "$T/host.m" | awk '
            { if ($2 == "mdeg") { d = $1 / 1000 - $3; if (d < 0) d = -d; if (d > w) w = d; if ($4 != 0) bad = 1 }
              else if ($1 != $4) bad = 1 }
            END { if (bad) print "status-mismatch"; else printf "%.4f\n", w }')
check "firmware metrics = host float metrics within 0.002 deg (worst $worst)" \
    awk -v w="$worst" 'BEGIN { exit !(w != "status-mismatch" && w + 0 <= 0.002) }'
if grep -q '^dwt: CYCCNT absent' "$T/fw.out"; then
    echo "firmware: DWT CYCCNT not modelled by $QEMU: no cycle figures (run on hardware for them)"
else
    grep 'cycles$' "$T/fw.out"
fi
grep -E '^(stack used|sizeof)' "$T/fw.out"
echo "worst metric difference firmware - host float: $worst deg"
echo "worst envelope difference firmware - host float: $env_worst deg"
grep -E '^envelope (anterior|posterior) margin |^envelope decision' "$T/fw.out"
echo "pst tests (firmware, $QEMU -M mps2-an386):"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
