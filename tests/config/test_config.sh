#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tests/config/test_config.sh - the build configuration (include/pst_config.h):
#  (a) PST_USER_CONFIG_FILE: a library and a program built with
#      tests/config/user_config.h see its smaller limits, and the library
#      enforces them (a count the default build accepts is refused);
#  (b) inconsistent settings stop the compile with their #error text (each
#      case is also compiled with the setting removed, which must succeed);
#  (c) every public header compiles alone, as C and as C++ (g++; skipped with a
#      message when there is none), and its functions have C linkage (nm shows
#      the unmangled names as undefined references).
#   sh tests/config/test_config.sh        (from the top of the source tree; make test runs it)
# Environment (make test sets them): CC, REAL (double|float), PST_LIB (the
# default library, e.g. build/double/libpst-double.a), PST_CFLAGS, PST_LDLIBS;
# CXX (default g++); VERBOSE=1 prints a line per passed check too.
# Prints a line per failure and ends with one line "N passed, N failed";
# exits 0 only when nothing failed.

CC=${CC:-cc}
CXX=${CXX:-g++}
REAL=${REAL:-double}
PST_LIB=${PST_LIB:-build/$REAL/libpst-$REAL.a}
PST_LDLIBS=${PST_LDLIBS:--lm}
REALDEF=
[ "$REAL" = float ] && REALDEF=-DPST_REAL_FLOAT
# the library's own warning discipline, so that a configuration the sources
# do not handle cleanly is a failure too
WARN="-std=c99 -Wall -Wextra -Wpedantic -Werror -Wshadow -Wvla"
USER_CFG="-DPST_USER_CONFIG_FILE=\"tests/config/user_config.h\" -I."

T=$(mktemp -d "${TMPDIR:-/tmp}/pst_config.XXXXXX") || { echo "0 passed, 1 failed"; exit 1; }
trap 'rm -rf "$T"' EXIT
trap 'rm -rf "$T"; exit 1' INT TERM HUP

pass=0
fail=0
ok() { pass=$((pass + 1)); [ -z "$VERBOSE" ] || echo "ok $*"; }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
check() {
    d=$1
    shift
    if "$@"; then ok "$d"; else bad "$d"; fi
}
# line KEY FILE: the line of FILE starting with "KEY "
line() { grep "^$1 " "$2" | head -n 1; }

if [ ! -f include/pst_config.h ]; then
    echo "run from the top of the source tree"
    echo "0 passed, 1 failed"
    exit 1
fi

# ---- (a) the user configuration file --------------------------------------

# reference: default configuration, default library
if [ -f "$PST_LIB" ] &&
    $CC $WARN $REALDEF $PST_CFLAGS -Iinclude tests/config/probe.c "$PST_LIB" $PST_LDLIBS \
        -o "$T/probe_default" 2>"$T/err_default"; then
    ok "probe builds with the default configuration"
    "$T/probe_default" >"$T/default.out" 2>&1 || bad "probe (default) runs"
else
    if [ -f "$PST_LIB" ]; then
        bad "probe builds with the default configuration: $(grep error "$T/err_default" | head -n 3)"
    else
        bad "probe builds with the default configuration: no library $PST_LIB (make lib)"
    fi
fi

# the library and the probe with the user file
mkdir -p "$T/obj"
built=1
for src in src/*.c src/*/*.c tables/shape_modes.c tables/regression.c; do # in parallel
    b=$(echo "${src%.c}" | tr / _)
    ($CC $WARN $REALDEF $PST_CFLAGS $USER_CFG -Iinclude -Isrc -Itables -c "$src" -o "$T/obj/$b.o" \
        2>"$T/obj/$b.err" || echo "$src" >"$T/obj/$b.failed") &
done
wait
for src in src/*.c src/*/*.c tables/shape_modes.c tables/regression.c; do
    b=$(echo "${src%.c}" | tr / _)
    if [ -f "$T/obj/$b.failed" ] || [ ! -f "$T/obj/$b.o" ]; then
        built=0
        bad "library source $src builds with tests/config/user_config.h: $(head -n 3 "$T/obj/$b.err")"
    fi
done
if [ "$built" = 1 ]; then
    ok "library builds with tests/config/user_config.h"
    ar rcs "$T/libpst-user.a" "$T"/obj/*.o
fi
if [ "$built" = 1 ] &&
    $CC $WARN $REALDEF $PST_CFLAGS $USER_CFG -Iinclude tests/config/probe.c "$T/libpst-user.a" \
        $PST_LDLIBS -o "$T/probe_user" 2>"$T/err_user"; then
    ok "probe builds with tests/config/user_config.h"
    "$T/probe_user" >"$T/user.out" 2>&1 || bad "probe (user configuration) runs"
else
    bad "probe builds with tests/config/user_config.h: $(grep error "$T/err_user" 2>/dev/null | head -n 3)"
fi
touch "$T/default.out" "$T/user.out"

D=$T/default.out
U=$T/user.out
check "the user file was read" test "$(line user_config "$U")" = "user_config 1"
check "the default build does not read it" test "$(line user_config "$D")" = "user_config 0"
check "its limits took effect ($(line limits "$U"))" \
    test "$(line limits "$U")" = "limits obs=120 curve=16 whatif=24 folds=2 metrics=40 map=4x3 from 0,-10"
check "default limits ($(line limits "$D"))" \
    test "$(line limits "$D")" = "limits obs=160 curve=64 whatif=64 folds=8 metrics=32 map=16x5 from -30,-20"
# struct sizes follow the options: smaller work and map, larger regression set
sz() { v=$(line sizeof "$1" | sed -n "s/.* $2=\([0-9]*\).*/\1/p"); echo "${v:-0}"; }
check "pst_calibrate_work is smaller ($(sz "$U" calibrate_work) < $(sz "$D" calibrate_work))" \
    test "$(sz "$U" calibrate_work)" -lt "$(sz "$D" calibrate_work)"
check "pst_envelope_map is smaller ($(sz "$U" envelope_map) < $(sz "$D" envelope_map))" \
    test "$(sz "$U" envelope_map)" -lt "$(sz "$D" envelope_map)"
check "pst_regression_set is larger ($(sz "$U" regression_set) > $(sz "$D" regression_set))" \
    test "$(sz "$U" regression_set)" -gt "$(sz "$D" regression_set)"
check "ABI check passes, default build" test "$(line abi_check "$D")" = "abi_check 0"
check "ABI check passes, library and program with the user file" test "$(line abi_check "$U")" = "abi_check 0"
# the library enforces the configured limits
check "user: a curve at the limit is solved" test "$(line curve_at_limit "$U")" = "curve_at_limit 0"
check "user: one point more is refused (PST_E_ARG)" test "$(line curve_beyond "$U")" = "curve_beyond -4"
check "user: 17 points are refused" test "$(line curve_17 "$U")" = "curve_17 -4"
check "default: 17 points are solved" test "$(line curve_17 "$D")" = "curve_17 0"
check "default: PST_CURVE_MAX_POINTS + 1 refused" test "$(line curve_beyond "$D")" = "curve_beyond -4"
check "user: PST_CALIB_MAX_OBS + 1 observations refused" test "$(line calibrate_beyond "$U")" = "calibrate_beyond -4"
check "user: PST_WHATIF_MAX + 1 alternatives refused" test "$(line whatif_beyond "$U")" = "whatif_beyond -4"
check "user: 25 alternatives refused" test "$(line whatif_25 "$U")" = "whatif_25 -4"
check "default: 25 alternatives evaluated" test "$(line whatif_25 "$D")" = "whatif_25 0"
check "user: the map covers its grid ($(line map "$U"))" test "$(line map "$U")" = "map 0 last cell flexion 90 adduction 10"
check "default: the map covers its grid ($(line map "$D"))" test "$(line map "$D")" = "map 0 last cell flexion 120 adduction 20"
check "a cell both grids share has the same result" \
    sh -c "test -n \"\$1\" && test \"\$1\" = \"\$2\"" - "$(line cell "$D")" "$(line cell "$U")"
check "the shipped regression predicts the same in the larger capacity" \
    sh -c "test -n \"\$1\" && test \"\$1\" = \"\$2\"" - "$(line predict "$D")" "$(line predict "$U")"
# a program built with the user file refuses the default library
if [ -f "$PST_LIB" ] &&
    $CC $WARN $REALDEF $PST_CFLAGS $USER_CFG -Iinclude tests/config/probe.c "$PST_LIB" $PST_LDLIBS \
        -o "$T/probe_mixed" 2>/dev/null; then
    "$T/probe_mixed" abi >"$T/mixed.out" 2>&1
    check "ABI check refuses a library built with other options (PST_E_UNSUPPORTED)" \
        test "$(line abi_check "$T/mixed.out")" = "abi_check -10"
else
    bad "probe with the user file links against the default library"
fi

# ---- (b) inconsistent settings stop the build --------------------------------

printf '#include "pst.h"\nint main(void) { return (int)sizeof(pst_diagnose_work) > 0 ? 0 : 1; }\n' >"$T/tu.c"
# refused FLAGS TEXT: the compile with FLAGS fails with TEXT in an #error line
refused() {
    if $CC $WARN $REALDEF -Iinclude -I. $1 -c "$T/tu.c" -o "$T/tu.o" >"$T/err" 2>&1; then
        bad "compiles although inconsistent: $1"
    elif grep 'error' "$T/err" | grep -F -q "$2"; then
        ok "refused with #error: $1"
    else
        bad "$1: fails, but not with \"$2\": $(grep error "$T/err" | head -n 2)"
    fi
}
check "control: the program compiles with the defaults" \
    $CC $WARN $REALDEF -Iinclude -c "$T/tu.c" -o "$T/tu.o"
check "control: and with tests/config/user_config.h" \
    $CC $WARN $REALDEF -Iinclude $USER_CFG -c "$T/tu.c" -o "$T/tu.o"
# through the user file: the checks run after it
refused "-DPST_USER_CONFIG_FILE=\"tests/config/bad_config.h\"" "PST_CALIB_MAX_OBS must hold the candidate points"
refused "-DPST_CALIB_MAX_OBS=119" "PST_CALIB_MAX_OBS must hold the candidate points"
refused "-DPST_CALIB_MAX_OBS=0" "PST_CALIB_MAX_OBS, PST_CALIB_MAX_ITER and PST_CALIB_MAX_TRIES must be positive"
refused "-DPST_CALIB_MAX_OBS=2000000000" "overflows int"
refused "-DPST_CALIB_MAX_ITER=0" "must be positive"
refused "-DPST_CALIB_MAX_TRIES=0" "must be positive"
refused "-DPST_CALIB_MAX_EVALS=1" "PST_CALIB_MAX_EVALS must be at least 2"
refused "-DPST_CURVE_MAX_POINTS=15" "PST_CURVE_MAX_POINTS must be at least 16"
refused "-DPST_WHATIF_MAX=23" "PST_WHATIF_MAX must be at least PST_WHATIF_DEFAULT_MAX"
refused "-DPST_WHATIF_MAX=0" "PST_WHATIF_MAX must be in 1..INT_MAX"
refused "-DPST_DIAG_MAX_FOLDS=0" "PST_DIAG_MAX_FOLDS must be positive"
refused "-DPST_PREDICT_MAX_METRICS=31" "PST_PREDICT_MAX_METRICS must be at least 32"
refused "-DPST_PREDICT_MAX_METRICS=41" "PST_PREDICT_MAX_METRICS must not exceed PST_METRIC_COUNT"
refused "-DPST_MAP_FLEXIONS=0" "the flexion grid inside -180..180"
refused "-DPST_MAP_FLEXION_STEP=20" "the flexion grid inside -180..180"
refused "-DPST_MAP_ADDUCTION_MIN=-15" "contain 0"
refused "-DPST_MAP_ADDUCTION_MIN=10" "contain 0"
refused "-DPST_MAP_IMP_STEP=7" "PST_LAXITY_MAX_DEG must be a multiple of PST_MAP_IMP_STEP"
refused "-DPST_PATH_SPAN_DEG=20" "PST_PATH_SPAN_DEG must be at least PST_PATH_PROFILE_DEG"
refused "-DPST_PATH_STEP_DEG=7" "PST_PATH_SPAN_DEG must be a multiple of PST_PATH_STEP_DEG"
refused "-DPST_PATH_TORQUE_STEP_DEG=7" "PST_PATH_SPAN_DEG must be a multiple of PST_PATH_TORQUE_STEP_DEG"
refused "-DPST_PATH_TORQUE_STEP_DEG=4" "PST_PATH_TORQUE_STEP_DEG must divide PST_PATH_PROFILE_DEG"
refused "-DPST_PATH_IMP_SCAN_DEG=7" "PST_PATH_IMP_SCAN_DEG must be a multiple of PST_PATH_STEP_DEG that divides PST_PATH_SPAN_DEG"
refused "-DPST_PATH_TORQUE_SCAN_DEG=8" "PST_PATH_TORQUE_SCAN_DEG must be a multiple of PST_PATH_TORQUE_STEP_DEG"
refused "-DPST_PATH_TORQUE_SCAN_DEG=20" "PST_PATH_TORQUE_SCAN_DEG must divide PST_PATH_PROFILE_DEG"
refused "-DPST_PATH_REFINE=0" "PST_PATH_REFINE and PST_PATH_IMP_REFINE must be in 1..60"
refused "-DPST_FIBRES_PER_SECTOR=0" "PST_FIBRES_PER_SECTOR must be in 1..64"
refused "-DPST_LAXITY_STEP_DEG=7" "PST_LAXITY_MAX_DEG must be a positive multiple of PST_LAXITY_STEP_DEG"
refused "-DPST_LAXITY_REFINE=0" "PST_LAXITY_REFINE must be in 1..60"
refused "-DPST_LAXITY_REFINE_WARM=7" "PST_LAXITY_REFINE_WARM must be in 1..PST_LAXITY_REFINE"
refused "-DPST_WRAP_FIXED_WORK=2" "PST_WRAP_FIXED_WORK must be 0 or 1"
# the largest values the checks accept still compile
check "accepted: -DPST_PREDICT_MAX_METRICS=40 -DPST_CALIB_MAX_OBS=120 -DPST_CURVE_MAX_POINTS=16" \
    $CC $WARN $REALDEF -Iinclude -DPST_PREDICT_MAX_METRICS=40 -DPST_CALIB_MAX_OBS=120 \
    -DPST_CURVE_MAX_POINTS=16 -c "$T/tu.c" -o "$T/tu.o"

# ---- (c) every public header alone, as C and as C++ ----------------------------

# fns HEADER: the functions HEADER declares (a declaration starts at column 0
# and is not static; names ending in '_' are implementation details)
fns() {
    sed -e 's|/\*.*\*/||g' "$1" | grep -E '^[A-Za-z]' | grep -v -E '^(static|typedef|extern)' |
        sed -n -E 's/^[^(]*[^A-Za-z0-9_](pst_[a-z0-9_]*[a-z0-9]) *\(.*/\1/p' | sort -u
}
if command -v "$CXX" >/dev/null 2>&1; then have_cxx=1; else have_cxx=0; echo "skip: no $CXX, the C++ header checks do not run"; fi
for h in include/*.h; do
    b=$(basename "$h")
    printf '#include "%s"\nint pst_config_test_tu_;\n' "$b" >"$T/alone.c"
    if $CC $WARN $REALDEF -Iinclude -c "$T/alone.c" -o "$T/alone_c.o" 2>"$T/err_c"; then
        ok "$b compiles alone as C"
    else
        bad "$b compiles alone as C: $(grep error "$T/err_c" | head -n 3)"
    fi
    [ "$have_cxx" = 1 ] || continue
    list=$(fns "$h")
    [ "$b" = pst.h ] && list=$(for x in include/pst_*.h; do fns "$x"; done | sort -u)
    {
        printf '#include "%s"\n' "$b"
        printf 'typedef void (*pst_test_fn)(void);\n'
        printf 'extern const pst_test_fn pst_test_fns[];\n'
        printf 'const pst_test_fn pst_test_fns[] = {\n'
        for f in $list; do printf '    reinterpret_cast<pst_test_fn>(&%s),\n' "$f"; done
        printf '    0};\n'
    } >"$T/alone.cc"
    if "$CXX" -std=c++11 -Wall -Wextra -Wpedantic -Werror $REALDEF -Iinclude -c "$T/alone.cc" \
        -o "$T/alone_cc.o" 2>"$T/err_cc"; then
        ok "$b compiles alone as C++"
    else
        bad "$b compiles alone as C++: $(grep error "$T/err_cc" | head -n 3)"
        continue
    fi
    case $b in
    pst_config.h) continue ;; # declares no function (a typedef and macros)
    esac
    if [ -z "$list" ]; then
        bad "$b: no function declaration found to check"
        continue
    fi
    nm "$T/alone_cc.o" >"$T/nm" 2>&1
    missing=
    for f in $list; do
        grep -q -E "^ +U _?$f\$" "$T/nm" || missing="$missing $f"
    done
    mangled=$(grep -E ' _Z' "$T/nm" | grep -v pst_test_fns | awk '{print $NF}' | tr '\n' ' ')
    check "$b: C linkage of its $(echo "$list" | wc -w | tr -d ' ') functions${missing:+ (not unmangled:$missing)}${mangled:+ (mangled: $mangled)}" \
        test -z "$missing$mangled"
done

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
