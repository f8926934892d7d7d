#!/bin/sh
# port/firmware/test_firmware.sh ELF HOST_FLOAT_PROBE - run the firmware example
# under qemu-system-arm -M mps2-an386 with semihosting and check it: exit status
# 0, "firmware: ok", 40 metrics each within 2 mdeg of the host float build
# (the firmware truncates to mdeg; newlib's libm is not glibc's), the 12
# parameters of pst_predict set 1 printed, no allocator linked in. Without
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
"$PROBE" >"$T/host.out" || bad "host probe"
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
echo "pst tests (firmware, $QEMU -M mps2-an386):"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
