#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Static call graph and stack bounds of the pst library (python3 stdlib only).

usage:
  callgraph.py [--no-recursion] [--headers DIR] [--limit BYTES] [--margin BYTES]
               [--objdump TOOL --archive LIB.a ...] [--title T] FILE.ci...

FILE.ci are gcc's -fcallgraph-info=su outputs (one per translation unit; each
node carries the function's own frame from -fstack-usage). The graphs are
merged across translation units (static functions keep their file-qualified
names). Then:
  * any cycle (direct or mutual recursion) is printed and, with
    --no-recursion, fails (exit 1);
  * any frame marked "dynamic" without "bounded" (alloca, VLA) or an indirect
    call fails, since neither has a static bound; gcc's "dynamic,bounded"
    (the frame moves within the function, e.g. arguments pushed for a call
    with more than six of them, by at most the size printed) counts with
    that size;
  * for every public function (a non-static function whose name appears in a
    header under --headers, default include/) the worst call-path stack is
    printed: own frame plus the deepest callee chain, with the path.
Calls that leave the library (libm) have no .ci information. With --objdump
and --archive (e.g. newlib's libm.a and libc.a for the target), their frames
are estimated from the disassembly: push/vpush/stmdb/sub sp per function and
bl/b.w relocations as edges (an estimate: it assumes one frame per function
and no dynamic stack, which holds for newlib's float libm). Without it they
count 0 and are listed as unmeasured.
--limit BYTES fails when a public function's worst path exceeds BYTES;
--margin BYTES also fails when the worst path leaves less than BYTES below
the limit (a gate with required headroom).
"""
import argparse
import os
import re
import subprocess
import sys

NODE = re.compile(r'node:\s*{\s*title:\s*"([^"]+)"\s*label:\s*"([^"]*)"(.*)}')
EDGE = re.compile(r'edge:\s*{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"')
STACK = re.compile(r'\\n(\d+) bytes \(([^)]*)\)')


def read_ci(paths):
    frames, kinds, edges, defined = {}, {}, {}, set()
    for path in paths:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = NODE.search(line)
                if m:
                    title, label = m.group(1), m.group(2)
                    s = STACK.search(label)
                    if s:
                        frames[title] = int(s.group(1))
                        kinds[title] = s.group(2)
                        defined.add(title)
                    edges.setdefault(title, set())
                    continue
                m = EDGE.search(line)
                if m:
                    edges.setdefault(m.group(1), set()).add(m.group(2))
                    edges.setdefault(m.group(2), set())
    return frames, kinds, edges, defined


def objdump_frames(tool, archives):
    """Frame estimate and callees of every function in the archives."""
    frames, edges = {}, {}
    push = re.compile(r'\s(push|stmdb)(?:\.w)?\s+(?:sp!,\s*)?\{([^}]*)\}')
    vpush = re.compile(r'\svpush\s+\{([^}]*)\}')
    subsp = re.compile(r'\ssub(?:\.w|w)?\s+sp,\s*(?:sp,\s*)?#(\d+)')
    reloc = re.compile(r'R_ARM_(?:THM_CALL|THM_JUMP24|CALL|JUMP24)\s+(\S+)')
    func = re.compile(r'^[0-9a-f]+ <([^>]+)>:$')

    def regs(spec):
        n = 0
        for part in spec.split(","):
            part = part.strip()
            r = re.match(r'([a-z]+)(\d+)-[a-z]+(\d+)$', part)
            if r:
                n += int(r.group(3)) - int(r.group(2)) + 1
            elif part:
                n += 1
        return n

    for lib in archives:
        out = subprocess.run([tool, "-dr", lib], capture_output=True, text=True, check=False).stdout
        cur = None
        for line in out.splitlines():
            m = func.match(line.strip())
            if m:
                cur = m.group(1)
                frames.setdefault(cur, 0)
                edges.setdefault(cur, set())
                continue
            if cur is None:
                continue
            m = push.search(line)
            if m:
                frames[cur] += 4 * regs(m.group(2))
            m = vpush.search(line)
            if m:
                spec = m.group(1)
                frames[cur] += (8 if "d" in spec else 4) * regs(spec)
            m = subsp.search(line)
            if m:
                frames[cur] += int(m.group(1))
            m = reloc.search(line)
            if m and m.group(1) != cur:
                edges[cur].add(m.group(1))
    return frames, edges


def find_cycles(edges):
    """Every strongly connected component with a cycle (Tarjan, iterative)."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]
    for root in sorted(edges):
        if root in index:
            continue
        work = [(root, iter(sorted(edges[root])))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(sorted(edges.get(w, ())))))
                    advanced = True
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1 or v in edges.get(v, ()):
                    out.append(sorted(comp))
    return out


def worst_paths(edges, frames):
    """Worst stack from each node (graph known to be acyclic), with the path."""
    memo = {}
    order = []
    seen = set()
    for root in sorted(edges):  # iterative post-order
        if root in seen:
            continue
        work = [(root, False)]
        while work:
            v, done = work.pop()
            if done:
                order.append(v)
                continue
            if v in seen:
                continue
            seen.add(v)
            work.append((v, True))
            for w in sorted(edges.get(v, ())):
                if w not in seen:
                    work.append((w, False))
    for v in order:
        best, path = 0, []
        for w in edges.get(v, ()):
            s, p = memo[w]
            if s > best:
                best, path = s, p
        memo[v] = (frames.get(v, 0) + best, [v] + path)
    return memo


def short(name):
    return name.rsplit(":", 1)[-1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ci", nargs="+")
    ap.add_argument("--no-recursion", action="store_true")
    ap.add_argument("--headers", default="include")
    ap.add_argument("--limit", type=int, default=0)
    ap.add_argument("--margin", type=int, default=0)
    ap.add_argument("--objdump")
    ap.add_argument("--archive", action="append", default=[])
    ap.add_argument("--title", default="")
    a = ap.parse_args()

    frames, kinds, edges, defined = read_ci(a.ci)
    failed = False
    for name, kind in sorted(kinds.items()):
        if "dynamic" in kind and "bounded" not in kind:
            print("FAIL: %s has an unbounded dynamic stack frame (%s)" % (name, kind))
            failed = True
    for v in sorted(edges):
        for w in edges[v]:
            if "indirect" in w:
                print("FAIL: %s makes an indirect call: no static bound" % v)
                failed = True
    cycles = find_cycles(edges)
    for c in cycles:
        print("%s: recursion: %s" % ("FAIL" if a.no_recursion else "note", " -> ".join(c)))
    if cycles and a.no_recursion:
        failed = True
    if a.no_recursion and not cycles and not failed:
        print("callgraph%s: %d functions, %d calls, no recursion" %
              (" (" + a.title + ")" if a.title else "", len(defined),
               sum(len(e) for e in edges.values())))
    if cycles or a.no_recursion:
        return 1 if failed else 0

    external = sorted(v for v in edges if v not in defined)
    if a.objdump and a.archive:
        xf, xe = objdump_frames(a.objdump, a.archive)
        # add the external functions reachable from the library, with their callees
        todo = list(external)
        while todo:
            v = todo.pop()
            if v in defined or v in frames:
                continue
            if v in xf:
                frames[v] = xf[v]
                edges[v] = set(xe.get(v, ()))
                todo.extend(edges[v])
            else:
                edges.setdefault(v, set())
        cycles = find_cycles(edges)
        if cycles:
            print("note: cycles in the external code: %s" % cycles)
            return 0
    unmeasured = sorted(v for v in edges if v not in defined and v not in frames)

    public = set()
    if os.path.isdir(a.headers):
        text = ""
        for h in sorted(os.listdir(a.headers)):
            if h.endswith(".h"):
                with open(os.path.join(a.headers, h), encoding="utf-8") as f:
                    text += f.read()
        public = {v for v in defined if ":" not in v and re.search(r"\b%s\s*\(" % re.escape(v), text)}
    memo = worst_paths(edges, frames)
    print("worst call-path stack per public function%s (bytes; own frame + deepest callee chain)" %
          (" (" + a.title + ")" if a.title else ""))
    worst = 0
    for v in sorted(public, key=lambda n: (-memo[n][0], n)):
        s, p = memo[v]
        worst = max(worst, s)
        print("  %-28s %6d  own %4d  %s" % (v, s, frames.get(v, 0), " > ".join(short(x) for x in p)))
    print("worst: %d bytes%s" % (worst, (" (limit %d, margin %d, required %d)" % (a.limit, a.limit - worst, a.margin))
                                     if a.limit else ""))
    if unmeasured:
        print("unmeasured (outside the library, counted 0): " + ", ".join(unmeasured))
    elif external:
        print("library-external callees estimated from disassembly: " +
              ", ".join(sorted(v for v in external)))
    if a.limit and worst > a.limit - a.margin:
        print("FAIL: worst stack %d > %d bytes (limit %d less the required margin %d)" %
              (worst, a.limit - a.margin, a.limit, a.margin))
        failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
