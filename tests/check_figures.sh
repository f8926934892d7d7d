#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# tests/check_figures.sh - the figures the README and docs/ quote, against the
# build rather than against what was typed:
#   (a) struct sizes: every "D / F B", "D B double, F B float", "double D B,
#       float F B" or "D B (double)" statement in README.md, docs/*.md and
#       docs/*.c whose subject is a public struct (in docs/reference.md the
#       struct of the section; elsewhere the last public struct named before it
#       on the line) against pst_abi_sizeof() of the double and the float
#       library (x86-64 host build);
#   (b) "N KiB of flash" against the text + data total of
#       arm-none-eabi-size -t build/cortex-m4/libpst-float.a, within 1 KiB;
#   (c) "`pst_fn` N B" in a paragraph or table row that names `make stack`,
#       against the worst call-path stack make -s stack reports for pst_fn
#       (the host table if the paragraph or row says "host", else Cortex-M4F);
#   (d) "N findings in M rules" (MISRA) against the sum and the number of rows
#       of the Count column of docs/misra-deviations.md, which make cppcheck
#       holds against cppcheck's findings (it fails when a count exceeds its row);
#   (e) "lines X % (a/b), branches Y % (c/d)" against the report make coverage
#       wrote (build/cov-double/coverage.txt; skipped when it is absent).
# (b) and (c) are skipped without arm-none-eabi-gcc. Run from anywhere:
#   sh tests/check_figures.sh
# Ends with "pst tests (figures):" and "N passed, N failed"; exit 0 only if none failed.
cd "$(dirname "$0")/.." || exit 2
command -v python3 >/dev/null 2>&1 || { echo "check_figures: needs python3"; exit 2; }
T=$(mktemp -d "${TMPDIR:-/tmp}/pst_figures.XXXXXX") || exit 2
trap 'rm -rf "$T"' EXIT
CC=${CC:-gcc}

# (a) the sizes the libraries report, kind by kind
cat >"$T/sizes.c" <<'EOF'
#include <stdio.h>
#include <pst.h>
int main(void)
{
    int k;
    for (k = 0; k < PST_ABI_SIZES_COUNT; k++) printf("%d %lu\n", k, pst_abi_sizeof(k));
    return 0;
}
EOF
for r in double float; do
    make -s REAL=$r lib >"$T/make-$r.log" 2>&1 || { cat "$T/make-$r.log"; echo "check_figures: make REAL=$r lib failed"; exit 2; }
    d=; [ $r = float ] && d=-DPST_REAL_FLOAT
    $CC -std=c99 $d -Iinclude "$T/sizes.c" "build/$r/libpst-$r.a" -lm -o "$T/sizes-$r" \
        && "$T/sizes-$r" >"$T/sizes-$r.txt" || { echo "check_figures: size probe ($r) failed"; exit 2; }
done

# (b), (c) the Cortex-M4F library and the stack report
if command -v arm-none-eabi-gcc >/dev/null 2>&1; then
    if make -s cortex-m4 >"$T/m4.log" 2>&1; then
        arm-none-eabi-size -t build/cortex-m4/libpst-float.a >"$T/m4size.txt"
    else
        cat "$T/m4.log"; echo "check_figures: make cortex-m4 failed"; exit 2
    fi
    # make stack exits non-zero above its limit; the figures are still wanted
    make -s stack >"$T/stack.txt" 2>&1 || true
fi

python3 - "$T" <<'EOF'
import glob, os, re, sys

tmp = sys.argv[1]
passed = failed = skipped = 0

def ok(msg):
    global passed
    passed += 1

def bad(msg):
    global failed
    failed += 1
    print("FAIL: " + msg)

# kind -> struct name, from the comments of pst_abi_kind
names = {}
for m in re.finditer(r"PST_ABI_\w+\s*=\s*(\d+),?\s*/\*\s*(pst_\w+)", open("include/pst_abi.h", encoding="utf-8").read()):
    names[int(m.group(1))] = m.group(2)
size = {}
for real in ("double", "float"):
    for line in open(os.path.join(tmp, "sizes-%s.txt" % real)):
        k, s = map(int, line.split())
        if k in names:
            size.setdefault(names[k], {})[real] = s
structs = set(size)

NUM = r"(\d{1,3}(?:,\d{3})+|\d+)"
FORMS = [  # (regex, which reals the groups are)
    (NUM + r" / " + NUM + r" B\b", ("double", "float")),
    (NUM + r" B \(?double\)?,? (?:/ )?" + NUM + r" B \(?float\)?", ("double", "float")),
    (r"double " + NUM + r" B, float " + NUM + r" B", ("double", "float")),
    (NUM + r" B \(?double\)?(?!,? (?:/ )?\d)", ("double",)),
]

def statements(text):
    """(start, end, {real: value}) for each size statement, longest forms first"""
    out, taken = [], []
    for rx, reals in FORMS:
        for m in re.finditer(rx, text):
            if any(a < m.end() and m.start() < b for a, b in taken):
                continue
            taken.append((m.start(), m.end()))
            vals = {r: int(g.replace(",", "")) for r, g in zip(reals, m.groups())}
            out.append((m.start(), m.end(), vals))
    return sorted(out, key=lambda s: s[0])

def compare(where, struct, vals):
    for real, v in vals.items():
        want = size[struct][real]
        if v == want:
            ok("")
        else:
            bad("%s: %s is %d B in %s, the library says %d B" % (where, struct, v, real, want))

files = ["README.md"] + sorted(glob.glob("docs/*.md")) + sorted(glob.glob("docs/*.c"))
n_sizes = 0
for path in files:
    text = open(path, encoding="utf-8").read()
    if os.path.basename(path) == "reference.md":
        # the subject is the struct whose section this is
        heading = None
        for lineno, line in enumerate(text.splitlines(), 1):
            if line.startswith("#"):
                m = re.match(r"#+\s*`(pst_\w+)`", line)
                heading = m.group(1) if m and m.group(1) in structs else None
                continue
            if heading is None:
                continue
            for _, _, vals in statements(line):
                compare("%s:%d" % (path, lineno), heading, vals)
                n_sizes += 1
        continue
    for lineno, line in enumerate(text.splitlines(), 1):
        for start, _, vals in statements(line):
            named = [m for m in re.finditer(r"\b(pst_\w+)\b", line[:start]) if m.group(1) in structs]
            if not named:
                continue
            compare("%s:%d" % (path, lineno), named[-1].group(1), vals)
            n_sizes += 1
print("struct sizes: %d statements in %d files against pst_abi_sizeof (double, float)" % (n_sizes, len(files)))

def units(text):
    """paragraphs, with every table row a unit of its own"""
    out, para = [], []
    for line in text.splitlines() + [""]:
        if line.lstrip().startswith("|"):
            if para:
                out.append(" ".join(para)); para = []
            out.append(line)
        elif line.strip():
            para.append(line)
        elif para:
            out.append(" ".join(para)); para = []
    return out

m4size = os.path.join(tmp, "m4size.txt")
if not os.path.exists(m4size):
    print("skipped: flash and stack figures (no arm-none-eabi-gcc)")
    skipped = 1
else:
    flash = None
    for line in open(m4size):
        if "(TOTALS)" in line:
            f = line.split()
            flash = int(f[0]) + int(f[1])
    stack = {"host": {}, "m4": {}}
    cur = None
    for line in open(os.path.join(tmp, "stack.txt")):
        if line.startswith("worst call-path stack"):
            cur = "host" if "host" in line else "m4"
            continue
        m = re.match(r"\s+(pst_\w+)\s+(\d+)\s+own", line)
        if m and cur:
            stack[cur][m.group(1)] = int(m.group(2))
    n_flash = n_stack = 0
    for path in files:
        text = open(path, encoding="utf-8").read()
        for m in re.finditer(r"(\d+(?:\.\d+)?) KiB of flash", text):
            n_flash += 1
            q = float(m.group(1))
            if flash is not None and abs(q * 1024 - flash) <= 1024:
                ok("")
            else:
                bad("%s: %s KiB of flash, arm-none-eabi-size says %s B (%.1f KiB)" % (path, m.group(1), flash, (flash or 0) / 1024.0))
        for u in units(text):
            if "make stack" not in u:
                continue
            table = stack["host"] if re.search(r"\bhost\b", u) else stack["m4"]
            label = "host" if table is stack["host"] else "Cortex-M4F"
            for m in re.finditer(r"`(pst_\w+)`,? (\d[\d,]*) B\b", u):
                n_stack += 1
                fn, q = m.group(1), int(m.group(2).replace(",", ""))
                if table.get(fn) == q:
                    ok("")
                else:
                    bad("%s: %s stack %d B (%s), make stack says %s" % (path, fn, q, label, table.get(fn)))
    print("flash: %d figures against %s B; stack: %d figures against make stack" % (n_flash, flash, n_stack))

# (d) MISRA totals against the deviation table
mrows = re.findall(r"^\|\s*[0-9]+\.[0-9]+\s*\|\s*([0-9]+)\s*\|", open("docs/misra-deviations.md", encoding="utf-8").read(), re.M)
m_total, m_rules, n_misra = sum(int(c) for c in mrows), len(mrows), 0
for path in files:
    for m in re.finditer(r"(\d[\d,]*) findings in (\d+) rules", open(path, encoding="utf-8").read()):
        n_misra += 1
        if (int(m.group(1).replace(",", "")), int(m.group(2))) == (m_total, m_rules):
            ok("")
        else:
            bad("%s: %s findings in %s rules, docs/misra-deviations.md records %d in %d" %
                (path, m.group(1), m.group(2), m_total, m_rules))
print("misra: %d figures against the deviation table (%d findings in %d rules)" % (n_misra, m_total, m_rules))

# (e) coverage totals against the last make coverage report
cov = "build/cov-double/coverage.txt"
CRX = r"lines (\d+\.\d) % \((\d+)/(\d+)\), branches (\d+\.\d) % \((\d+)/(\d+)\)"
if os.path.exists(cov):
    got = re.search(CRX, open(cov, encoding="utf-8").read())
    n_cov = 0
    for path in files:
        for m in re.finditer(CRX, open(path, encoding="utf-8").read()):
            n_cov += 1
            if got and m.groups() == got.groups():
                ok("")
            else:
                bad("%s: coverage %s, make coverage says %s" % (path, m.group(0), got.group(0) if got else "nothing"))
    print("coverage: %d figures against %s" % (n_cov, cov))
else:
    print("skipped: coverage figures (no %s: run make coverage)" % cov)

print("pst tests (figures):")
print("%d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
EOF
