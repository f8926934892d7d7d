#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes the seeded corpora of the numeric harnesses and the CLI harness:
tests/fuzz/corpus/{metrics,predict,envelope,calibrate,diagnose,knee,cli}/.

Deterministic (random.Random(SEED + harness index)): re-run to regenerate,
byte for byte. Input layout (fuzz_util.h): the harness's header bytes, then
patches of one selector byte and one pst_real, 8 bytes ('d_*' files) or 4
('f_*'; each build reads the patches with its own pst_real, so a 'd_' file
is still a valid, different input in the float build). A patch value is a
special pattern (NaN, +-Inf, subnormal, huge, -0, a range edge), a small
decimal (selector bit 7: int16 / 100) or a random bit pattern.

CLI seeds: a command byte (fuzz_cli.c's table) then a file made from the
committed params / implant / laxity / measured seeds with a few mutations
(a value replaced by a special string, a line dropped, duplicated or cut,
CRLF, a BOM)."""
import math
import os
import random
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "corpus")
SEED = 20261216

# name: (header bytes, number of patchable fields, inputs per precision)
HARNESSES = {
    "metrics": (5, 28 + 3 + 2 + 4 + 3 + 64, 150),
    "predict": (11, 40 + 4 + 1 + 1 + 3, 150),
    "envelope": (7 + 8, 28 + 14 + 3 + 2 + 8, 120),
    "calibrate": (6 + 8, 28 + 1 + 4 + 24, 150),
    "diagnose": (6 + 8, 28 + 1 + 4 + 24, 40),
    "knee": (5, 39, 120),
}

# the expensive modes kept rare, so that make test replays quickly:
# name: (header byte, probability of clearing, mode bits)
EXPENSIVE = {
    "calibrate": (0, 0.9, 0x03),  # n up to 161, any iteration count
    "diagnose": (0, 0.95, 0x03),
    "envelope": (4, 0.85, 0x03),  # the map, up to 65 alternatives
    "predict": (1, 0.5, 0x02),    # the self-check
    "metrics": (3, 0.5, 0x01),    # the 40-metric evaluations
    "knee": (1, 0.85, 0x08),      # the knee laxity protocol
}

SPECIAL = [float("nan"), float("inf"), -float("inf"), 0.0, -0.0, 5e-324, 2.2e-308, 1e-310,
           1.4e-45, 1e-30, 1e30, -1e30, 1e308, -1e308, 3.4e38, -3.4e38, 1.0, -1.0, 0.5,
           1e-6, 180.0, -180.0, 90.0, -90.0, 400.0, 0.2, 1.6, 20.0, 70.0, 135.0, -45.0, 50.0]


def real_bytes(fmt, v):
    if fmt == "f" and math.isfinite(v) and abs(v) > 3.4e38:
        v = math.copysign(float("inf"), v)
    return struct.pack("<" + fmt, v)


def patch(rng, fmt, nfields):
    size = struct.calcsize(fmt)
    idx = rng.randrange(nfields)
    r = rng.random()
    if r < 0.45:  # a small decimal: int16 / 100
        q = rng.choice([rng.randint(-200, 200), rng.randint(-20000, 20000), rng.randint(-32768, 32767)])
        return bytes([0x80 | idx]) + struct.pack("<h", q) + bytes(size - 2)
    if r < 0.85:
        return bytes([idx]) + real_bytes(fmt, rng.choice(SPECIAL))
    return bytes([idx]) + bytes(rng.getrandbits(8) for _ in range(size))


def numeric_inputs(rng, name):
    nheader, nfields, count = HARNESSES[name]
    out = []
    for prefix, fmt in (("d", "d"), ("f", "f")):
        for k in range(count):
            header = bytes(rng.getrandbits(8) for _ in range(nheader))
            if k < count // 4:  # in range first: valid enums, the cheap modes
                header = bytes(b & 0x21 if i < 2 else b % 5 for i, b in enumerate(header))
            header = bytearray(header)
            if name in EXPENSIVE and rng.random() < EXPENSIVE[name][1]:
                header[EXPENSIVE[name][0]] &= 0xFF & ~EXPENSIVE[name][2]
            header = bytes(header)
            npatch = rng.choice([0, 1, 1, 2, 3, 5, 8])
            data = header + b"".join(patch(rng, fmt, nfields) for _ in range(npatch))
            out.append(("%s_%03d.bin" % (prefix, k), data))
    return out


STRINGS = ["nan", "inf", "-inf", "1e999", "-1e999", "0", "-0", "1e-320", "0x10", "", " ", "1,2",
           "abc", "999999", "-999999", "3.4e38", "1e308", "0.0000001", "+5", "5.", ".5", "1e", "--1"]
CLI_BASES = [  # (command indices of fuzz_cli.c's table, seed folder)
    ((0, 2, 3, 4, 9), "params"),
    ((1, 10, 11), "implant"),
    ((5, 6), "laxity"),
    ((7, 8, 5), "measured"),
]


def mutate_text(rng, text):
    lines = text.split(b"\n")
    for _ in range(rng.choice([0, 1, 1, 2, 3])):
        op = rng.random()
        i = rng.randrange(len(lines))
        if op < 0.5 and b"," in lines[i]:
            fields = lines[i].split(b",")
            fields[rng.randrange(len(fields))] = rng.choice(STRINGS).encode()
            lines[i] = b",".join(fields)
        elif op < 0.65:
            del lines[i]
            if not lines:
                lines = [b""]
        elif op < 0.8:
            lines.insert(i, lines[i])
        elif op < 0.9:
            lines[i] = lines[i][: rng.randrange(len(lines[i]) + 1)]
        else:
            lines[i] = lines[i] + b"\r"
    data = b"\n".join(lines)
    if rng.random() < 0.05:
        data = b"\xef\xbb\xbf" + data
    return data


def cli_inputs(rng, count=240):
    bases = []
    for cmds, folder in CLI_BASES:
        d = os.path.join(CORPUS, folder)
        for f in sorted(os.listdir(d)):
            with open(os.path.join(d, f), "rb") as fh:
                bases.append((cmds, fh.read()))
    out = []
    for k in range(count):
        cmds, text = bases[k % len(bases)]
        cmd = rng.choice(cmds)
        if cmd in (7, 8) and rng.random() < 0.7:  # calibrate is slow: mostly on other commands
            cmd = 5
        data = bytes([cmd]) + (text if k < len(bases) else mutate_text(rng, text))
        out.append(("c_%03d.txt" % k, data))
    return out


def write(name, inputs):
    d = os.path.join(CORPUS, name)
    os.makedirs(d, exist_ok=True)
    for f in os.listdir(d):
        os.remove(os.path.join(d, f))
    for fname, data in inputs:
        with open(os.path.join(d, fname), "wb") as fh:
            fh.write(data)


def main():
    for i, name in enumerate(sorted(HARNESSES)):
        write(name, numeric_inputs(random.Random(SEED + i), name))
    write("cli", cli_inputs(random.Random(SEED + 100)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
