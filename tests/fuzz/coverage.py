#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Lines of src/ each fuzz harness reaches (make fuzz-coverage).

  python3 tests/fuzz/coverage.py BUILD_DIR NAME... [--extra DIR]

BUILD_DIR is a gcc --coverage build tree (make B=BUILD_DIR CC=gcc
CFLAGS="-O0 -g --coverage" ...); for each harness NAME its replay driver
BUILD_DIR/fuzz/replay_NAME runs over tests/fuzz/corpus/NAME (and
DIR/corpus-NAME when --extra names a libFuzzer output tree, e.g.
build/fuzz-double), with the counters cleared before, and gcov reports the
library's lines executed. Prints one line per harness and the union."""
import glob
import os
import re
import subprocess
import sys


def gcov_lines(obj_dir):
    """{(source, line): executed} over every object below obj_dir (.gcno; an
    object with no .gcda counts as not executed)."""
    seen = {}
    for gcno in sorted(glob.glob(os.path.join(obj_dir, "**", "*.gcno"), recursive=True)):
        out = subprocess.run(["gcov", "-t", "-o", os.path.dirname(gcno), gcno],
                             capture_output=True, text=True, check=False).stdout
        src = None
        for line in out.splitlines():
            m = re.match(r"\s*-:\s*0:Source:(.*)", line)
            if m:
                src = m.group(1)
                continue
            m = re.match(r"\s*([0-9]+\*?|#####|=====):\s*([0-9]+):", line)
            if m and src is not None:
                key = (os.path.normpath(src), int(m.group(2)))
                hit = m.group(1)[0].isdigit()
                seen[key] = seen.get(key, False) or hit
    return {k: v for k, v in seen.items() if k[0].startswith("src/")}


def main(argv):
    extra = None
    if "--extra" in argv:
        i = argv.index("--extra")
        extra = argv[i + 1]
        del argv[i:i + 2]
    build, names = argv[1], argv[2:]
    obj = os.path.join(build, "obj")
    union = {}
    for name in names:
        for f in glob.glob(os.path.join(obj, "**", "*.gcda"), recursive=True):
            os.remove(f)
        dirs = [os.path.join("tests", "fuzz", "corpus", name)]
        if extra and os.path.isdir(os.path.join(extra, "corpus-" + name)):
            dirs.append(os.path.join(extra, "corpus-" + name))
        run = subprocess.run([os.path.join(build, "fuzz", "replay_" + name)] + dirs,
                             capture_output=True, text=True, check=False)
        lines = gcov_lines(obj)
        hit = sum(1 for v in lines.values() if v)
        for k, v in lines.items():
            union[k] = union.get(k, False) or v
        files = len({k[0] for k, v in lines.items() if v})
        print("fuzz coverage %-10s %5d of %5d src lines (%.1f %%), %2d files; %s" %
              (name, hit, len(lines), 100.0 * hit / max(len(lines), 1), files,
               run.stdout.strip().splitlines()[-1] if run.stdout.strip() else "no summary"))
    hit = sum(1 for v in union.values() if v)
    print("fuzz coverage %-10s %5d of %5d src lines (%.1f %%)" %
          ("union", hit, len(union), 100.0 * hit / max(len(union), 1)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
