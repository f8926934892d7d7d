#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The tablet developer's minimum: the nominal laxity, a prediction and its self-check.
    PST_LIB=/usr/local/lib/libpst-double.so PYTHONPATH=bindings/python python3 bindings/python/example.py
"""
import pst

lib = pst.load()
m = lib.nominal_metrics()
pred, chk = lib.predict(1, m)
er0 = pst.metric_index(pst.CONSTANTS["PST_DOF_ER"], 0, 1)
print("pst", lib.version())
print("ER at 0 deg flexion, 5 N*m: %.1f deg" % m.angle_deg[er0])
print("predicted k1 %.1f N/mm; self-check %.2f deg RMS (%s)"
      % (pred.params.stiffness[0], chk.rms_deg, "UNRELIABLE" if chk.unreliable else "consistent"))
print("not informed by the laxity:", [("k%d" if o < 6 else "p%d") % (o % 6 + 1)
                                     for o in range(12) if chk.uninformed[o]])
