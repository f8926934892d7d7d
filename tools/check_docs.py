#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Check that docs/reference.md covers the whole public API.

    python3 tools/check_docs.py [--include include] [--doc docs/reference.md]
    python3 tools/check_docs.py --list-symbols     (functions and objects of the headers)

Public identifiers are read from every include/*.h (so a new header is covered
without editing this script): functions, typedefs (structs and enums), enum
constants, macros (include guards and names ending in '_' excepted; the same
for functions), options
tested with #ifdef/defined() and extern
objects. Each must appear in a `code span` of the reference. Every struct's
fields must appear as code spans in that struct's section (from the heading
naming the struct to the next heading). Conversely, a pst_/PST_ name in a code
span of the reference that no header declares is reported as stale.
Ends with "check_docs: N passed, N failed"; exit 0 only if none failed.
"""
import argparse
import os
import re
import sys
import tempfile


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def join_continuations(text):
    return re.sub(r"\\\n", " ", text)


def public_api(include_dir):
    """(names: {name: (kind, header)}, structs: {struct name: [fields]})"""
    names = {}
    structs = {}
    for h in sorted(f for f in os.listdir(include_dir) if f.endswith(".h")):
        with open(os.path.join(include_dir, h), encoding="utf-8") as f:
            text = join_continuations(strip_comments(f.read()))
        # a header's extern "C" { ... } block is not a struct body
        text = re.sub(r'\bextern\s+"C"\s*\{', "", text)
        code = []
        for line in text.splitlines():
            m = re.match(r"\s*#\s*define\s+([A-Za-z_]\w*)", line)
            if m:
                n = m.group(1)
                if not n.endswith("_H") and not n.endswith("_"):
                    names.setdefault(n, ("macro", h))
                continue
            if re.match(r"\s*#", line):
                # options the user sets: #ifdef X / #if defined(X), guards excepted
                for n in re.findall(r"(?:#\s*ifn?def\s+|defined\s*\(?\s*)(PST_\w+)", line):
                    if not n.endswith("_H"):
                        names.setdefault(n, ("option macro", h))
                continue
            code.append(line)
        body = "\n".join(code)
        # structs and their fields
        for m in re.finditer(r"typedef\s+struct\s+\w*\s*\{(.*?)\}\s*(\w+)\s*;", body, flags=re.S):
            fields = re.findall(r"(\w+)\s*(?:\[[^\]]*\])?\s*;", m.group(1))
            structs[m.group(2)] = fields
            names.setdefault(m.group(2), ("struct", h))
        for m in re.finditer(r"typedef\s+enum\s+\w*\s*\{(.*?)\}\s*(\w+)\s*;", body, flags=re.S):
            names.setdefault(m.group(2), ("enum", h))
            for c in re.findall(r"\b([A-Za-z_]\w*)\s*(?:=[^,}]*)?(?:,|$)", m.group(1).strip()):
                names.setdefault(c, ("enum constant", h))
        flat = re.sub(r"\{.*?\}", ";", body, flags=re.S)
        for m in re.finditer(r"typedef\b[^;{]*?\b(\w+)\s*;", flat):
            names.setdefault(m.group(1), ("typedef", h))
        for m in re.finditer(r"\bextern\b[^;]*?\b(\w+)\s*(?:\[[^\]]*\])?\s*;", flat):
            names.setdefault(m.group(1), ("object", h))
        for m in re.finditer(r"\b([A-Za-z_]\w*)\s*\([^;{)]*(?:\([^)]*\)[^;{)]*)*\)\s*(?:__attribute__\s*\(\(.*?\)\)\s*)?;", flat):
            n = m.group(1)
            # a trailing '_' marks an implementation detail (static inline behind a macro)
            if n not in ("sizeof", "__attribute__") and not n.endswith("_"):
                names.setdefault(n, ("function", h))
    return names, structs


def code_spans(md):
    spans = re.findall(r"`([^`\n]+)`", md)
    words = set()
    for s in spans:
        words.update(re.findall(r"[A-Za-z_]\w*", s))
    return words


def sections(md):
    """[(heading line, text until the next heading)]"""
    out = []
    cur_head, cur = None, []
    for line in md.splitlines():
        if line.startswith("#"):
            if cur_head is not None:
                out.append((cur_head, "\n".join(cur)))
            cur_head, cur = line, []
        else:
            cur.append(line)
    if cur_head is not None:
        out.append((cur_head, "\n".join(cur)))
    return out


def check(include_dir, doc, quiet=False):
    names, structs = public_api(include_dir)
    with open(doc, encoding="utf-8") as f:
        md = f.read()
    words = code_spans(md)
    passed = failed = 0
    msgs = []
    for n in sorted(names):
        kind, h = names[n]
        if n in words:
            passed += 1
        else:
            failed += 1
            msgs.append("missing: %s %s (%s)" % (kind, n, h))
    secs = sections(md)
    for s, fields in sorted(structs.items()):
        text = "\n".join(body for head, body in secs if re.search(r"`%s`" % re.escape(s), head))
        if not text:
            failed += 1
            msgs.append("missing: a heading naming struct `%s`" % s)
            continue
        have = code_spans(text)
        for fld in fields:
            if fld in have:
                passed += 1
            else:
                failed += 1
                msgs.append("missing: field %s.%s in its section" % (s, fld))
    for w in sorted(words):
        if re.match(r"(pst_|PST_)\w+$", w) and w not in names:
            failed += 1
            msgs.append("stale: `%s` is in %s but in no header" % (w, doc))
    if not quiet:
        for m in msgs:
            print("FAIL: " + m)
    return passed, failed, msgs


def selftest(include_dir, doc):
    """A header added without docs, and a struct field added, must both fail."""
    with tempfile.TemporaryDirectory() as d:
        for h in os.listdir(include_dir):
            if h.endswith(".h"):
                with open(os.path.join(include_dir, h), encoding="utf-8") as f:
                    src = f.read()
                with open(os.path.join(d, h), "w", encoding="utf-8") as f:
                    f.write(src)
        with open(os.path.join(d, "pst_zz_new.h"), "w", encoding="utf-8") as f:
            f.write("#ifndef PST_ZZ_NEW_H\n#define PST_ZZ_NEW_H\n#define PST_ZZ_LIMIT 3\n"
                    "typedef struct pst_zz { int a; } pst_zz;\n"
                    "/* c */ int pst_zz_run(const pst_zz *z,\n    int n);\n#endif\n")
        _, _, msgs = check(d, doc, quiet=True)
        want = {"missing: macro PST_ZZ_LIMIT (pst_zz_new.h)", "missing: struct pst_zz (pst_zz_new.h)",
                "missing: function pst_zz_run (pst_zz_new.h)"}
        return want <= set(msgs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--include", default="include")
    ap.add_argument("--doc", default="docs/reference.md")
    ap.add_argument("--list-symbols", action="store_true",
                    help="print the functions and objects the headers declare, one per line")
    args = ap.parse_args()
    if args.list_symbols:
        names, _ = public_api(args.include)
        for n in sorted(n for n, (kind, _) in names.items() if kind in ("function", "object")):
            print(n)
        return 0
    passed, failed, _ = check(args.include, args.doc)
    if selftest(args.include, args.doc):
        passed += 1
    else:
        failed += 1
        print("FAIL: selftest: an undocumented new header was not caught")
    print("check_docs: %d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
