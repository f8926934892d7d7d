#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Check the library's layering against docs/architecture.md.

    python3 tools/check_layers.py [--doc docs/architecture.md]

The layer table in docs/architecture.md (the rows between the markers
"<!-- layers begin -->" and "<!-- layers end -->") is the rule: each layer
names its files (folders end in "/"), its public headers and the layers it may
include. Every #include "..." of every library file (src/, include/, tables/)
must name a header of its own layer or of a layer it may include; system
headers must be from the C library. Prints each violation and
"N passed, N failed"; exit status 1 on any violation.
"""
import argparse
import glob
import os
import re
import sys

INCLUDE_RE = re.compile(r'^\s*#\s*include\s+([<"])([^>"]+)[>"]')
LIBC = {"math.h", "string.h", "stddef.h", "stdint.h", "float.h", "limits.h"}


def parse_layers(doc):
    with open(doc, encoding="utf-8") as f:
        text = f.read()
    m = re.search(r"<!-- layers begin -->(.*?)<!-- layers end -->", text, re.S)
    if not m:
        sys.exit("check_layers: no layer table in %s" % doc)
    layers = []
    for line in m.group(1).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 4 or cells[0] in ("layer", "") or set(cells[0]) <= set("-: "):
            continue
        name, files, headers, may = cells
        strip = lambda s: [w.strip("`,") for w in s.split() if w.strip("`,")]
        layers.append({
            "name": name.strip("`*"),
            "files": strip(files),
            "headers": strip(headers),
            "may": [w for w in strip(may)],
        })
    return layers


def layer_of(path, layers):
    """The layer whose file patterns match path (the longest match wins)."""
    best, best_len = None, -1
    for lay in layers:
        for pat in lay["files"]:
            hit = path.startswith(pat) if pat.endswith("/") else (
                glob.fnmatch.fnmatch(path, pat))
            if hit and len(pat) > best_len:
                best, best_len = lay, len(pat)
    return best


def header_layer(name, including_file, layers):
    """Layer of an included header: a public header by name, else a library file."""
    for lay in layers:
        if name in lay["headers"]:
            return lay
    for base in ("src", "tables", "include", os.path.dirname(including_file)):
        cand = os.path.normpath(os.path.join(base, name))
        if os.path.exists(cand):
            return layer_of(cand, layers)
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--doc", default="docs/architecture.md")
    args = ap.parse_args()
    layers = parse_layers(args.doc)
    by_name = {lay["name"]: lay for lay in layers}
    files = sorted(glob.glob("src/**/*.[ch]", recursive=True) + glob.glob("include/*.h") +
                   glob.glob("tables/*.[ch]"))
    passed = failed = 0
    for path in files:
        lay = layer_of(path, layers)
        if path.startswith("include/"):
            lay = header_layer(os.path.basename(path), path, layers)
        if lay is None:
            print("FAIL: %s belongs to no layer of %s" % (path, args.doc))
            failed += 1
            continue
        allowed = set(lay["may"]) | {lay["name"]}
        if "all" in allowed:
            allowed = set(by_name)
        ok = True
        with open(path, encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                m = INCLUDE_RE.match(line)
                if not m:
                    continue
                kind, name = m.groups()
                if kind == "<":
                    if name not in LIBC:
                        print("FAIL: %s:%d: <%s> is not a C library header" % (path, n, name))
                        ok = False
                    continue
                target = header_layer(name, path, layers)
                if target is None:
                    print("FAIL: %s:%d: \"%s\" is in no layer" % (path, n, name))
                    ok = False
                elif target["name"] not in allowed:
                    print("FAIL: %s:%d: %s layer includes \"%s\" (%s layer); it may include %s"
                          % (path, n, lay["name"], name, target["name"], ", ".join(sorted(allowed))))
                    ok = False
        if ok:
            passed += 1
        else:
            failed += 1
    print("check_layers: %d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
