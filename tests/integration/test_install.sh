#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tests/integration/test_install.sh REAL - make install into a temporary prefix
# (both precisions), then build tests/integration/probe.c against the installed
# copy with pkg-config only, shared and static, run it and compare its output
# with the same program linked against the build tree. Then uninstall.
# Uses $CC (default cc) and $MAKE (default make). Ends with "N passed, N failed".
REAL=${1:-double}
CC=${CC:-cc}
MAKE=${MAKE:-make}
case $REAL in double) OTHER=float ;; float) OTHER=double ;; *) echo "usage: $0 double|float" >&2; exit 2 ;; esac
T=$(mktemp -d "${TMPDIR:-/tmp}/pst_install.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
check() { d=$1; shift; if "$@"; then ok; else bad "$d"; fi; }
P=$T/prefix
CFLAGS_USER="-std=c99 -Wall -Wextra -Wpedantic -Werror"

mk() { $MAKE --no-print-directory CC="$CC" "$@" >"$T/make.log" 2>&1 || { cat "$T/make.log"; return 1; }; }
check "make install REAL=$REAL" mk install PREFIX="$P" REAL="$REAL"
check "make install REAL=$OTHER" mk install PREFIX="$P" REAL="$OTHER"
cli_name=pst; [ "$REAL" = float ] && cli_name=pst-float
check "make install installs the CLI ($cli_name)" sh -c '"$1" demo | grep -q "Decision: "' sh "$P/bin/$cli_name"
check "the Python binding example runs from the installed library" sh -c \
    'PST_LIB="$1" PYTHONPATH=bindings/python python3 bindings/python/example.py | grep -q "self-check"' sh "$P/lib/libpst-$REAL.so"
export PKG_CONFIG_PATH="$P/lib/pkgconfig"
unset PKG_CONFIG_LIBDIR PKG_CONFIG_SYSROOT_DIR
check "pkg-config finds pst-$REAL" pkg-config --exists "pst-$REAL"
version=$(sed -n 's/^#define PST_VERSION_STRING "\(.*\)"/\1/p' include/pst_version.h)
check "pkg-config --modversion" test "$(pkg-config --modversion "pst-$REAL")" = "$version"
cflags=$(pkg-config --cflags "pst-$REAL"); libs=$(pkg-config --libs "pst-$REAL")
slibs=$(pkg-config --static --libs "pst-$REAL")
if [ "$REAL" = float ]; then
    check "float Cflags carry -DPST_REAL_FLOAT" sh -c "echo '$cflags' | grep -q -- -DPST_REAL_FLOAT"
else
    check "double Cflags carry no -DPST_REAL_FLOAT" sh -c "! echo '$cflags' | grep -q -- -DPST_REAL_FLOAT"
fi
check "headers in include/pst" test -f "$P/include/pst/pst.h"
check "soname link" test -L "$P/lib/libpst-$REAL.so.0"
check "SONAME is libpst-$REAL.so.0" sh -c "readelf -d '$P/lib/libpst-$REAL.so.0' | grep -q 'SONAME.*\[libpst-$REAL.so.0\]'"
# the shared library exports exactly the functions and objects the headers declare
nm -D --defined-only "$P/lib/libpst-$REAL.so.0" | awk '{print $3}' | sort >"$T/exported"
python3 tools/check_docs.py --list-symbols | sort >"$T/declared"
check "exported symbols = header declarations ($(comm -3 "$T/exported" "$T/declared" | tr -s ' \t\n' ' '))" \
    cmp -s "$T/exported" "$T/declared"

# reference: the same program against the build tree's static library
REFDEF=; [ "$REAL" = float ] && REFDEF=-DPST_REAL_FLOAT
check "reference build" $CC $CFLAGS_USER $REFDEF -Iinclude tests/integration/probe.c "build/$REAL/libpst-$REAL.a" -lm -o "$T/ref"
"$T/ref" >"$T/ref.out" 2>&1 || bad "reference run"

# shared, found at run time through the rpath given by pkg-config's libdir
libdir=$(pkg-config --variable=libdir "pst-$REAL")
check "shared build via pkg-config" $CC $CFLAGS_USER tests/integration/probe.c $cflags $libs -Wl,-rpath,"$libdir" -o "$T/shared"
check "shared: NEEDED libpst-$REAL.so.0" sh -c "readelf -d '$T/shared' | grep -q 'NEEDED.*libpst-$REAL.so.0'"
check "shared: resolves into the prefix" sh -c "ldd '$T/shared' | grep -q '$P/lib/libpst-$REAL.so.0'"
"$T/shared" >"$T/shared.out" 2>&1 || bad "shared run"
check "shared output = build tree output" cmp -s "$T/ref.out" "$T/shared.out"

# static: the same flags, --static for the private libs, fully static link
check "static build via pkg-config" $CC $CFLAGS_USER -static tests/integration/probe.c $cflags $slibs -o "$T/static"
check "static: no libpst NEEDED" sh -c "! readelf -d '$T/static' 2>/dev/null | grep -q 'NEEDED.*libpst'"
"$T/static" >"$T/static.out" 2>&1 || bad "static run"
check "static output = build tree output" cmp -s "$T/ref.out" "$T/static.out"
check "probe reports 40 metrics" test "$(grep -c '^metric ' "$T/static.out")" -eq 40

# C++ (tablet apps): pst.h gives C linkage; the same probe compiled as C++
case $CC in *clang*) CXX=${CXX:-clang++} ;; *) CXX=${CXX:-g++} ;; esac
if command -v "$CXX" >/dev/null 2>&1; then
    check "C++ build via pkg-config ($CXX)" $CXX -std=c++11 -Wall -Wextra -Wpedantic -Werror $cflags \
        -x c++ tests/integration/probe.c -x none $libs -Wl,-rpath,"$libdir" -o "$T/cxx"
    "$T/cxx" >"$T/cxx.out" 2>&1 || bad "C++ run"
    check "C++ output = build tree output" cmp -s "$T/ref.out" "$T/cxx.out"
else
    echo "test_install: $CXX not found: C++ check skipped"
fi

# mixing precisions: the other precision's headers against this library builds
# (C cannot see it) but PST_ABI_CHECK refuses it at start-up
ocflags=$(pkg-config --cflags "pst-$OTHER")
check "mixed build links" $CC $CFLAGS_USER tests/integration/probe.c $ocflags $libs -Wl,-rpath,"$libdir" -o "$T/mixed"
abiv=$(sed -n 's/^#define PST_ABI_VERSION \([0-9]*\).*/\1/p' include/pst_abi.h)
check "mixed precision refused at init" sh -c "! '$T/mixed' >'$T/mixed.out' 2>&1 && grep -q '^abi $abiv -10' '$T/mixed.out'"

# staged install (packagers): DESTDIR prefixes every path, the .pc keeps PREFIX
check "make install DESTDIR" mk install DESTDIR="$T/stage" PREFIX=/usr REAL="$REAL"
check "DESTDIR layout" test -f "$T/stage/usr/lib/libpst-$REAL.a" -a -f "$T/stage/usr/include/pst/pst.h"
check "DESTDIR .pc names the final prefix" grep -q '^prefix=/usr$' "$T/stage/usr/lib/pkgconfig/pst-$REAL.pc"

# uninstall one precision: the other keeps its headers; then nothing is left
check "make uninstall REAL=$REAL" mk uninstall PREFIX="$P" REAL="$REAL"
check "$OTHER still usable" test -f "$P/include/pst/pst.h" -a -f "$P/lib/libpst-$OTHER.a"
check "$REAL removed" test ! -e "$P/lib/libpst-$REAL.a" -a ! -e "$P/lib/pkgconfig/pst-$REAL.pc" -a ! -e "$P/lib/libpst-$REAL.so.0"
check "make uninstall REAL=$OTHER" mk uninstall PREFIX="$P" REAL="$OTHER"
left=$(find "$P" -type f -o -type l | wc -l)
check "prefix empty after both uninstalls ($left files left)" test "$left" -eq 0

echo "test_install ($REAL, $CC): $pass passed, $fail failed"
[ "$fail" -eq 0 ]
