#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks of the Python binding against a built library (either precision):
    PST_LIB=build/double/libpst-double.so python3 bindings/python/test_binding.py
Prints "N passed, N failed"."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pst  # noqa: E402

passed = failed = 0


def check(cond, what):
    global passed, failed
    if cond:
        passed += 1
    else:
        failed += 1
        print("FAIL:", what)


gen = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gen_binding.py")
check(subprocess.run([sys.executable, gen, "--check"], stdout=subprocess.DEVNULL).returncode == 0,
      "_generated.py is what the headers give")
lib = pst.load()  # raises on any struct-size mismatch
check(lib.cdll.pst_abi_sizeof(len(pst.ABI_KINDS) - 1) > 0, "the library knows every mirrored kind")
check(lib.cdll.pst_abi_sizeof(len(pst.ABI_KINDS)) == 0, "every ABI kind is mirrored")
m = lib.nominal_metrics()
C = pst.CONSTANTS
check(all(m.status[i] == 0 for i in range(C["PST_METRIC_COUNT"])), "nominal metrics all reached")
# metric_index agrees with the library's order: IR < ER ... and 1 N*m < 5 N*m at each pose
for d in range(C["PST_DOF_COUNT"]):
    for f in range(C["PST_METRIC_FLEXIONS"]):
        check(m.angle_deg[pst.metric_index(d, f, 0)] < m.angle_deg[pst.metric_index(d, f, 1)],
              "metric_index(%d, %d, *): 1 N*m below 5 N*m" % (d, f))
pred, chk = lib.predict(1, m)
check(chk.unreliable == 0 and 0 <= chk.rms_deg < 3.0, "nominal prediction consistent")
check(chk.n_compared == 32 and chk.uninformed[1] == 1, "self-check fields read through the mirror")
p = lib.t["pst_capsule_params"]()
lib.cdll.pst_capsule_params_nominal(p)
p.stiffness[0], p.prestrain[4] = 26.0, 0.60
pred, chk = lib.predict(1, lib.metrics(p))
check(chk.unreliable == 1, "the out-of-range patient is flagged through the binding")
print("%d passed, %d failed" % (passed, failed))
sys.exit(1 if failed else 0)
