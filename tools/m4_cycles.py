#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Cortex-M4F cycle estimate per entry point from a qemu instruction trace.

usage: qemu-system-arm ... -d in_asm,exec,nochain -D TRACE -kernel ELF
       python3 tools/m4_cycles.py TRACE [--caller main] [--prefix pst_] [--exclude pst_fw_]
                                        [--functions N]

The trace holds every translated block's disassembly once ("IN:" blocks) and
one "Trace" line per execution of a block (nochain: no block chaining, so every
execution is logged). Each executed block is costed with the Cortex-M4 timings
below, plus the pipeline refill P of its last instruction when that was a
taken branch (the next block does not start at the fall-through address). The
blocks executed between two blocks of the caller (main) belong to the call made
there, named by the first function entered; the calls whose name starts with
--prefix are reported (instructions, cycles, CPI, ms at 168 MHz).

Timings (Cortex-M4 TRM r0p1, "Processor instruction timings" and the FPU's
"FPU instruction set" table), as assumptions of the estimate:
  ALU, MUL/MLA, IT, VADD/VSUB/VMUL/VNMUL/VABS/VNEG/VCMP/VCVT/VMOV/VMRS  1
  VMLA/VMLS/VNMLA/VNMLS/VFMA/VFMS                                      3
  VDIV, VSQRT                                                          14
  SDIV/UDIV                                                            12 (2..12)
  LDR/STR/VLDR/VSTR                                                    2, 1 when it
      directly follows another load/store (pipelined)
  LDRD/STRD                                                            3
  LDM/STM/PUSH/POP/VLDM/VSTM/VPUSH/VPOP                                1 + registers
  branch: 1 not taken; 1 + P taken (B, BL, BX, CBZ, POP {pc}, ...)     P = 2 (1..3)
Memory: zero wait states for instruction fetch and data (code in zero-wait
memory or the STM32F4 ART accelerator hitting; flash wait states on misses
are not modelled), no interrupts.
"""
import re
import sys

P_TAKEN = 2
CLOCK_MHZ = 168.0

FP1 = {"vadd", "vsub", "vmul", "vnmul", "vabs", "vneg", "vcmp", "vcmpe", "vcvt", "vmov",
       "vmrs", "vmsr", "vcvtr", "vsel", "vmaxnm", "vminnm"}
FP3 = {"vmla", "vmls", "vnmla", "vnmls", "vfma", "vfms", "vfnma", "vfnms"}
FP14 = {"vdiv", "vsqrt"}
LOADS = {"ldr", "ldrb", "ldrh", "ldrsb", "ldrsh", "str", "strb", "strh", "vldr", "vstr",
         "ldrex", "strex", "ldrt", "strt"}
PAIRS = {"ldrd", "strd"}
MULTI = {"ldm", "ldmia", "ldmdb", "ldmfd", "stm", "stmia", "stmdb", "stmfd", "push", "pop",
         "vldm", "vldmia", "vldmdb", "vstm", "vstmia", "vstmdb", "vpush", "vpop"}
DIV = {"sdiv", "udiv"}
BRANCH = {"b", "bl", "blx", "bx", "cbz", "cbnz", "tbb", "tbh"}
CONDS = ("eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt",
         "gt", "le", "al")
KNOWN = FP1 | FP3 | FP14 | LOADS | PAIRS | MULTI | DIV | BRANCH

INSN = re.compile(r"^0x([0-9a-f]+):\s+([0-9a-f]{4})(?: ([0-9a-f]{4}))?\s+(\S+)\s*(.*)$")
TRACE = re.compile(r"^Trace \d+: \S+ \[[0-9a-f]+/([0-9a-f]+)/[0-9a-f]+/[0-9a-f]+\] (\S+)")


ALU = {"mov", "movs", "add", "adds", "sub", "subs", "cmp", "cmn", "and", "ands", "orr", "orrs",
       "eor", "eors", "mvn", "mvns", "lsl", "lsls", "lsr", "lsrs", "asr", "asrs", "neg", "rsb",
       "rsbs", "bic", "bics", "mul", "muls", "mla", "mls", "adc", "sbc", "tst", "teq", "ubfx",
       "sbfx", "uxtb", "uxth", "sxtb", "sxth", "movw", "movt", "it", "ite", "itt", "itte", "ittt",
       "itet", "itee"}


def base_mnemonic(m):
    """ldr.w -> ldr, vmla.f32 -> vmla, addne -> add, bne -> b, beq.w -> b (movs stays movs)"""
    m = m.split(".")[0].lower()
    if m in KNOWN or m in ALU:
        return m
    for c in CONDS:
        if m.endswith(c) and len(m) > len(c):
            stem = m[: -len(c)]
            if stem in KNOWN or stem in ALU:
                return stem
    return m


def nregs(ops):
    inside = ops[ops.find("{") + 1: ops.find("}")] if "{" in ops else ""
    n = 0
    for part in inside.split(","):
        part = part.strip()
        if "-" in part:
            lo, hi = part.split("-")
            n += int(re.sub(r"\D", "", hi)) - int(re.sub(r"\D", "", lo)) + 1
        elif part:
            n += 1
    return max(n, 1)


def is_branch(m, ops):
    if m in BRANCH:
        return True
    if m == "pop" and "pc" in ops:
        return True
    if m in ("ldr", "mov") and ops.startswith("pc"):
        return True
    return False


def block_cost(insns):
    """cycles of a block's instructions (branch refill not included)"""
    cycles = 0
    prev_mem = False
    for _, _, m, ops in insns:
        mem = False
        if m in FP14:
            c = 14
        elif m in FP3:
            c = 3
        elif m in LOADS:
            c = 1 if prev_mem else 2
            mem = True
        elif m in PAIRS:
            c = 3
            mem = True
        elif m in MULTI:
            c = 1 + nregs(ops)
        elif m in DIV:
            c = 12
        else:
            c = 1
        cycles += c
        prev_mem = mem
    return cycles


def finish(blocks, insns):
    """record a translated block (the first translation of a pc is kept)"""
    pc = insns[0][0]
    if pc not in blocks:
        last = insns[-1]
        blocks[pc] = (len(insns), block_cost(insns), is_branch(last[2], last[3]),
                      last[0] + last[1])


def parse(path):
    blocks = {}      # pc -> (insns, cycles, last_is_branch, fallthrough)
    execs = []       # (pc, symbol)
    cur = None
    with open(path, errors="replace") as fh:
        for line in fh:
            if line.startswith("Trace"):
                if cur:
                    finish(blocks, cur)
                mt = TRACE.match(line)
                if mt:
                    execs.append((int(mt.group(1), 16), mt.group(2)))
                cur = None
                continue
            if line.startswith("IN:"):
                cur = []
                continue
            if cur is None:
                continue
            mi = INSN.match(line.strip())
            if mi:
                addr = int(mi.group(1), 16)
                size = 4 if mi.group(3) else 2
                cur.append((addr, size, base_mnemonic(mi.group(4)), mi.group(5)))
            elif not line.strip() and cur:
                finish(blocks, cur)
                cur = None
    return blocks, execs


def segments(blocks, execs, caller, prefix, exclude, per_function=None):
    """per-call totals; per_function (a dict) gets cycles by function when given"""
    out = []  # [name, instructions, cycles]
    seg = None
    for i, (pc, sym) in enumerate(execs):
        b = blocks.get(pc)
        if b is None:
            continue
        n, cyc, br, fall = b
        if br and i + 1 < len(execs) and execs[i + 1][0] != fall:
            cyc += P_TAKEN  # the branch's own cycle is in cyc already
        if sym == caller:
            seg = None
            continue
        if seg is None:
            seg = [sym, 0, 0]
            out.append(seg)
        seg[1] += n
        seg[2] += cyc
        if per_function is not None:
            acc = per_function.setdefault((seg[0], sym), [0, 0])
            acc[0] += n
            acc[1] += cyc
    return [s for s in out if s[0].startswith(prefix) and not (exclude and s[0].startswith(exclude))]


def main(argv):
    caller, prefix, exclude, path, top = "main", "pst_", "", None, 0
    i = 1
    while i < len(argv):
        if argv[i] == "--caller":
            caller = argv[i + 1]
            i += 2
        elif argv[i] == "--functions":
            top = int(argv[i + 1])
            i += 2
        elif argv[i] == "--exclude":
            exclude = argv[i + 1]
            i += 2
        elif argv[i] == "--prefix":
            prefix = argv[i + 1]
            i += 2
        else:
            path = argv[i]
            i += 1
    if path is None:
        print(__doc__)
        return 2
    blocks, execs = parse(path)
    per_function = {} if top else None
    segs = segments(blocks, execs, caller, prefix, exclude, per_function)
    if not segs:
        print("m4_cycles: no calls from %s in %s" % (caller, path))
        return 1
    print("%-34s %12s %12s %6s %10s" % ("call from " + caller, "instructions", "cycles", "CPI",
                                        "ms@168MHz"))
    for name, n, cyc in segs:
        print("%-34s %12d %12d %6.2f %10.2f" % (name, n, cyc, cyc / max(n, 1),
                                                cyc / (CLOCK_MHZ * 1e3)))
    if top:
        print("\nfunctions by cycles (call: function, instructions, cycles, CPI)")
        ranked = sorted(per_function.items(), key=lambda kv: -kv[1][1])[:top]
        for (call, fn), (n, cyc) in ranked:
            print("  %-28s %-28s %10d %10d %5.2f" % (call, fn, n, cyc, cyc / max(n, 1)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
