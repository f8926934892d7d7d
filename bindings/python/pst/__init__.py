# SPDX-License-Identifier: BSD-3-Clause
"""pst from Python's standard library (ctypes), for bedside-tablet and lab tools.

    import pst
    lib = pst.load()                      # $PST_LIB, else libpst-double.so on the loader path
    m = lib.nominal_metrics()             # the 40 laxity metrics of the nominal specimen
    pred, check = lib.predict(1, m)       # the prediction and its self-check

Struct mirrors and constants are generated from include/*.h (_generated.py,
bindings/python/gen_binding.py); load() compares every mirrored struct's size
with the library's (pst_abi_sizeof) and refuses a library they do not match.
"""
import ctypes as C
import ctypes.util
import os

from . import _generated as G

CONSTANTS = G.CONSTANTS
ABI_KINDS = G.ABI_KINDS
metric_index = G.metric_index
PST_OK = CONSTANTS["PST_OK"]


class Error(Exception):
    """A pst status other than PST_OK."""


class Library:
    def __init__(self, path):
        self.cdll = C.CDLL(path)
        self.cdll.pst_abi_sizeof.restype = C.c_ulong
        self.cdll.pst_abi_sizeof.argtypes = [C.c_int]
        nreal = self.cdll.pst_abi_sizeof(0)
        self.real = {8: C.c_double, 4: C.c_float}.get(nreal)
        if self.real is None:
            raise Error("%s: sizeof(pst_real) = %d" % (path, nreal))
        self.t = G.structs(self.real)
        for kind, name in enumerate(ABI_KINDS):
            mine = C.sizeof(self.real if name is None else self.t[name])
            theirs = self.cdll.pst_abi_sizeof(kind)
            if mine != theirs:
                raise Error("%s: sizeof %s is %d in the library, %d here: rebuild or regenerate"
                            % (path, name or "pst_real", theirs, mine))
        self._prototypes()

    def _prototypes(self):
        t, R, P = self.t, self.real, C.POINTER
        proto = {
            "pst_strerror": (C.c_char_p, [C.c_int]),
            "pst_version_string": (C.c_char_p, []),
            "pst_capsule_params_nominal": (None, [P(t["pst_capsule_params"])]),
            "pst_geometry_nominal": (None, [P(t["pst_geometry"])]),
            "pst_capsule_init": (C.c_int, [P(t["pst_capsule"]), P(t["pst_capsule_params"]),
                                           P(t["pst_geometry"]), C.c_int]),
            "pst_laxity_metrics_eval": (C.c_int, [P(t["pst_capsule"]), P(t["pst_laxity_metrics"])]),
            "pst_predict": (C.c_int, [C.c_int, P(R), P(R), P(t["pst_prediction"])]),
            "pst_predict_check": (C.c_int, [C.c_int, P(R), P(R), P(t["pst_prediction"]),
                                            P(t["pst_capsule"]), P(t["pst_prediction_check"])]),
        }
        for name, (res, args) in proto.items():
            f = getattr(self.cdll, name)
            f.restype, f.argtypes = res, args

    def _ok(self, rc, what):
        if rc != PST_OK:
            raise Error("%s: %s" % (what, self.cdll.pst_strerror(rc).decode()))

    def version(self):
        return self.cdll.pst_version_string().decode()

    def metrics(self, params=None, geometry=None, side=0):
        """The 40 laxity metrics (pst_laxity_metrics) of params on geometry (nominal by default)."""
        t = self.t
        if params is None:
            params = t["pst_capsule_params"]()
            self.cdll.pst_capsule_params_nominal(C.byref(params))
        if geometry is None:
            geometry = t["pst_geometry"]()
            self.cdll.pst_geometry_nominal(C.byref(geometry))
        cap, m = t["pst_capsule"](), t["pst_laxity_metrics"]()
        self._ok(self.cdll.pst_capsule_init(C.byref(cap), C.byref(params), C.byref(geometry), side),
                 "pst_capsule_init")
        self._ok(self.cdll.pst_laxity_metrics_eval(C.byref(cap), C.byref(m)), "pst_laxity_metrics_eval")
        return m

    def nominal_metrics(self):
        return self.metrics()

    def predict(self, set_, metrics, scores=(0, 0, 0, 0)):
        """(pst_prediction, pst_prediction_check) for the angles of metrics."""
        t = self.t
        angles = (self.real * CONSTANTS["PST_METRIC_COUNT"])(*metrics.angle_deg)
        sc = (self.real * CONSTANTS["PST_SHAPE_MODES"])(*scores)
        pred, chk, cap = t["pst_prediction"](), t["pst_prediction_check"](), t["pst_capsule"]()
        self._ok(self.cdll.pst_predict(set_, angles, sc, C.byref(pred)), "pst_predict")
        self._ok(self.cdll.pst_predict_check(set_, angles, sc, C.byref(pred), C.byref(cap),
                                             C.byref(chk)), "pst_predict_check")
        return pred, chk


def load(path=None):
    """The library at path, $PST_LIB, or libpst-double.so (libpst-float.so) on the loader path."""
    path = path or os.environ.get("PST_LIB") or ctypes.util.find_library("pst-double") \
        or ctypes.util.find_library("pst-float")
    if not path:
        raise Error("no pst shared library: set PST_LIB or install it (make install)")
    return Library(path)
