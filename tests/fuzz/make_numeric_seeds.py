#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes the seed corpus of fuzz_numeric.c (tests/fuzz/corpus/numeric/).

Input layout (see fuzz_numeric.c): side, dof, torque-count bytes, then patches
of one selector byte and one pst_real (8 bytes double 'd_*', 4 bytes float
'f_*'), then an optional convention byte. Field indices follow the order in
fuzz_numeric.c: 0-5 stiffness, 6-11 prestrain, 12 twist, 13-19 rim, 20-26
femoral, 27 wrap diameter, 28-30 pose, 31 flexion, 32-35 torques, 36 angle,
37-42 path ends a, b, 43 radius. Re-run to regenerate (byte for byte)."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus", "numeric")

def patch(fmt, idx, value):
    return bytes([idx & 0x7F]) + struct.pack("<" + fmt, value)

def small(fmt, idx, hundredths):
    size = struct.calcsize(fmt)
    return bytes([0x80 | idx]) + struct.pack("<h", hundredths) + b"\0" * (size - 2)

CASES = {
    "nominal": (0, 0, 1, []),
    "left_er": (1, 1, 2, [(31, 90.0)]),
    "adduction": (0, 2, 4, [(31, 0.0), (32, 1.0), (33, 5.0)]),
    "abduction_flexed": (1, 3, 3, [(31, 120.0), (36, -30.0)]),
    "nan_stiffness": (0, 0, 1, [(0, float("nan"))]),
    "inf_pose": (0, 0, 1, [(28, float("inf"))]),
    "huge_radius": (0, 0, 1, [(43, 1e30)]),
    "tiny_sphere": (0, 0, 1, [(27, 20.0), (43, 0.0)]),
    "big_sphere": (0, 1, 2, [(27, 70.0)]),
    "twist_edges": (0, 0, 1, [(12, 90.0)]),
    "prestrain_low": (0, 2, 1, [(6, 0.2), (7, 0.2), (8, 0.2)]),
    "prestrain_high": (0, 2, 1, [(6, 1.6), (9, 1.6)]),
    "subnormal": (0, 0, 1, [(0, 5e-324), (32, 5e-324)]),
    "bad_dof": (0, 4, 1, []),
    "torque_max": (0, 0, 1, [(32, 50.0)]),
}

def main():
    os.makedirs(OUT, exist_ok=True)
    for prefix, fmt in (("d", "d"), ("f", "f")):
        for name, (side, dof, ntq, patches) in sorted(CASES.items()):
            data = bytes([side, dof, ntq - 1])
            for idx, value in patches:
                data += patch(fmt, idx, value)
            with open(os.path.join(OUT, "%s_%s.bin" % (prefix, name)), "wb") as f:
                f.write(data)
        # a small-value patch and the ratio convention
        data = bytes([0, 0, 0]) + small(fmt, 12, -4500) + bytes([1])
        with open(os.path.join(OUT, "%s_ratio_small.bin" % prefix), "wb") as f:
            f.write(data)

if __name__ == "__main__":
    main()
