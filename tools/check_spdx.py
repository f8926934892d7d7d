#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""check_spdx.py [--fix] - every tracked source, build and script file of the
repository carries an SPDX-License-Identifier line in its first lines.

Source files: *.c *.h *.py *.sh *.mk *.S *.ld, Makefile, .ci/run. Data (CSV,
STL, JSON), documents and the anchor knee's third-party files are not source
and are not checked (their licence is stated beside them). Generated files
(tables/*.c, the Python binding) get the line from their generators, so `make
tables` keeps it. --fix inserts "SPDX-License-Identifier: BSD-3-Clause" as a
comment in the file's own syntax, after a #! line. Prints "check_spdx: N
passed, N failed"; exit 1 when any file lacks the line (without --fix)."""
import os
import subprocess
import sys

LICENSE = "BSD-3-Clause"
TAG = "SPDX-License-Identifier:"
SOURCE_EXT = (".c", ".h", ".py", ".sh", ".mk", ".S", ".ld", ".in")
SKIP_DIRS = ("tables/knee_anchor/",)


def tracked(root):
    out = subprocess.run(["git", "-C", root, "ls-files"], capture_output=True, text=True, check=True).stdout
    for path in out.splitlines():
        base = os.path.basename(path)
        if any(path.startswith(d) for d in SKIP_DIRS):
            continue
        if path.endswith(SOURCE_EXT) or base in ("Makefile", "run") and (base != "run" or path == ".ci/run"):
            yield path


def comment(path):
    if path.endswith((".c", ".h", ".S", ".ld")):
        return "/* %s %s */\n" % (TAG, LICENSE)
    return "# %s %s\n" % (TAG, LICENSE)


def main():
    fix = "--fix" in sys.argv[1:]
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    passed = failed = 0
    for path in tracked(root):
        full = os.path.join(root, path)
        with open(full, encoding="utf-8", errors="replace") as f:
            lines = f.readlines()
        if any(TAG in line for line in lines[:5]):
            passed += 1
            continue
        if fix:
            at = 1 if lines and lines[0].startswith("#!") else 0
            lines.insert(at, comment(path))
            with open(full, "w", encoding="utf-8") as f:
                f.writelines(lines)
            passed += 1
            print("check_spdx: added to %s" % path)
            continue
        failed += 1
        print("FAIL: %s: no %s line in its first 5 lines" % (path, TAG))
    print("check_spdx: %d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
