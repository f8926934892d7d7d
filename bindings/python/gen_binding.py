#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Generate bindings/python/pst/_generated.py from include/*.h (stdlib only).

The struct mirrors (ctypes), the integer constants (#define, enums), the ABI
kind order (pst_abi_kind) and the metric-index formula all come from the
headers, so the binding cannot drift from them: `gen_binding.py --check`
fails when the committed file is not what the headers give.

    python3 bindings/python/gen_binding.py            # rewrite _generated.py
    python3 bindings/python/gen_binding.py --check    # exit 1 if out of date
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "bindings", "python", "pst", "_generated.py")
SCALARS = {"pst_real": "real", "int": "C.c_int", "unsigned": "C.c_uint", "double": "C.c_double",
           "float": "C.c_float", "unsigned long": "C.c_ulong", "const char *": "C.c_char_p",
           "char": "C.c_char"}


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def header_text():
    names = sorted(f for f in os.listdir(os.path.join(ROOT, "include")) if f.endswith(".h"))
    return [(n, open(os.path.join(ROOT, "include", n)).read()) for n in names]


def constants(texts):
    """Integer #defines and enum values; passes until nothing new (headers use
    names of headers that sort after them)."""
    env = {}
    for _ in range(8):
        before = len(env)
        constants_pass(texts, env)
        if len(env) == before:
            break
    return env


def constants_pass(texts, env):
    for _, raw in texts:
        text = strip_comments(raw).replace("\\\n", " ")
        for m in re.finditer(r"typedef\s+enum\s+\w*\s*\{(.*?)\}\s*(\w+)\s*;", text, re.S):
            value = -1
            for item in m.group(1).split(","):
                item = item.strip()
                if not item:
                    continue
                name, _, expr = item.partition("=")
                value = evaluate(expr.strip(), env) if expr.strip() else value + 1
                if value is not None:
                    env[name.strip()] = value
        for m in re.finditer(r"^\s*#\s*define\s+(PST_\w+)\s+(.+?)\s*$", text, re.M):
            v = evaluate(m.group(2), env)
            if v is not None and isinstance(v, int):
                env.setdefault(m.group(1), v)


def evaluate(expr, env):
    expr = expr.strip()
    if not re.fullmatch(r"[\w\s()+\-*/%<>|&]+", expr) or re.search(r"\b(sizeof|defined)\b", expr):
        return None
    py = re.sub(r"\b(\d+)[uUlL]+\b", r"\1", expr).replace("/", "//")
    try:
        v = eval(py, {"__builtins__": {}}, dict(env))
    except Exception:
        return None
    return v if isinstance(v, int) else None


def structs(texts, env):
    """[(name, [(field, ctype expression)])] in header order."""
    out = []
    for _, raw in texts:
        text = strip_comments(raw)
        for m in re.finditer(r"typedef\s+struct\s+(\w+)\s*\{(.*?)\}\s*\1\s*;", text, re.S):
            fields = []
            for decl in m.group(2).split(";"):
                decl = " ".join(decl.split())
                if not decl:
                    continue
                dm = re.fullmatch(r"((?:const\s+)?(?:unsigned\s+long|unsigned|\w+)\s*\**)\s*(.+)", decl)
                base = dm.group(1).replace(" *", " *").strip()
                base = "const char *" if base.replace(" ", "") == "constchar*" else base
                for one in dm.group(2).split(","):
                    one = one.strip()
                    name = re.match(r"\w+", one).group(0)
                    dims = re.findall(r"\[([^\]]+)\]", one)
                    ct = SCALARS.get(base)
                    if ct is None:
                        ct = 'C.c_int' if base in ENUM_TYPES else 't["%s"]' % base
                    for d in reversed(dims):
                        n = evaluate(d, env)
                        if n is None:
                            raise SystemExit("gen_binding: %s.%s: dimension %s" % (m.group(1), name, d))
                        ct = "(%s * %d)" % (ct, n)
                    fields.append((name, ct))
            out.append((m.group(1), fields))
    return out


ENUM_TYPES = set()


def ordered(st):
    """Structs after the structs they contain."""
    done, out, todo = set(), [], list(st)
    while todo:
        for i, (name, fields) in enumerate(todo):
            deps = set(re.findall(r't\["(\w+)"\]', " ".join(ct for _, ct in fields)))
            if deps <= done:
                out.append(todo.pop(i))
                done.add(name)
                break
        else:
            raise SystemExit("gen_binding: unresolved struct types in %s" % [n for n, _ in todo])
    return out


def abi_kinds(texts):
    text = dict(texts)["pst_abi.h"]
    body = re.search(r"typedef enum pst_abi_kind \{(.*?)\}", text, re.S).group(1)
    kinds = []
    for m in re.finditer(r"PST_ABI_\w+\s*=\s*(\d+),?\s*/\*\s*(\w+)", body):
        kinds.append((int(m.group(1)), m.group(2)))
    return [None if name == "sizeof" else name for _, name in sorted(kinds)]


def generate():
    texts = header_text()
    for _, raw in texts:
        ENUM_TYPES.update(re.findall(r"typedef\s+enum\s+\w*\s*\{.*?\}\s*(\w+)\s*;", strip_comments(raw), re.S))
    env = constants(texts)
    st = ordered(structs(texts, env))
    kinds = abi_kinds(texts)
    lines = ['# SPDX-License-Identifier: BSD-3-Clause',
             '# GENERATED by bindings/python/gen_binding.py from include/*.h: do not edit.',
             '"""Struct mirrors, constants, ABI kinds and the metric index of pst\'s headers."""',
             'import ctypes as C', '', 'CONSTANTS = {']
    lines += ['    "%s": %d,' % (k, v) for k, v in sorted(env.items())]
    lines += ['}', '', '# pst_abi_kind order (pst_abi.h); None = sizeof(pst_real)',
              'ABI_KINDS = %r' % (kinds,), '', '',
              'def metric_index(dof, flexion_index, torque_index):',
              '    """Index into pst_laxity_metrics (pst_laxity.h): (dof * %d + flexion) * %d + torque."""'
              % (env["PST_METRIC_FLEXIONS"], env["PST_METRIC_TORQUES"]),
              '    return (dof * %d + flexion_index) * %d + torque_index'
              % (env["PST_METRIC_FLEXIONS"], env["PST_METRIC_TORQUES"]), '', '',
              'def structs(real):', '    """ctypes mirrors for pst_real = real (C.c_double or C.c_float)."""',
              '    t = {}']
    for name, fields in st:
        lines.append('    class %s(C.Structure):' % name)
        lines.append('        _fields_ = [')
        for f, ct in fields:
            lines.append('            ("%s", %s),' % (f, ct))
        lines.append('        ]')
        lines.append('    t["%s"] = %s' % (name, name))
    lines += ['    return t', '']
    return "\n".join(lines)


def main():
    text = generate()
    if "--check" in sys.argv:
        same = os.path.exists(OUT) and open(OUT).read() == text
        print("gen_binding: %s" % ("up to date" if same else "OUT OF DATE: run bindings/python/gen_binding.py"))
        sys.exit(0 if same else 1)
    open(OUT, "w").write(text)
    print("gen_binding: wrote %s" % os.path.relpath(OUT, ROOT))


if __name__ == "__main__":
    main()
