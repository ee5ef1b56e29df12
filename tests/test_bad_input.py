"""Bad input, tried systematically over every public function.

Every parameter of every public function is tried with NaN, +-inf, 0, a
negative value, the values just outside (and just inside) its range, a huge
value, the wrong type (str, None, a plain object, an object array, a ragged
list), complex numbers, an empty array, a 0-d array, non-contiguous and
big-endian arrays, float32, integer and bool dtypes and an array too large
for memory.

Each case has an expected outcome, derived from the parameter's documented
range (``PARAMS``) and the kind of function:

``value``
    The call returns the same numbers as with the argument converted to a
    contiguous float64 array (casting is exact), with a scalar for scalar
    or 0-d input and an empty array for empty input. Unless a case is
    listed in ``DOCUMENTED`` the numbers are finite.
``nan``
    Ufuncs only: an out-of-domain argument gives NaN in every output with
    NumPy's "invalid value" RuntimeWarning.
``nan-quiet``
    Ufuncs only: NaN in gives NaN out without a warning.
``TypeError`` / ``ValueError`` / ``MemoryError``
    The checked (non-ufunc) functions and ``simulate`` raise with a message
    that names the parameter. For ufuncs the TypeError is NumPy's, which
    names the ufunc (a ufunc cannot know its parameter names) and the
    MemoryError is NumPy's allocation failure for the output.

All cases run in one worker process (restarted after a crash), so that a
segfault or an abort fails the case that caused it instead of killing the
test run; a case that takes longer than ``CASE_TIMEOUT`` seconds fails as
a hang. ``python tests/test_bad_input.py`` prints the count of cases by
function and outcome.
"""
from __future__ import annotations

import inspect
import json
import math
import os
import select
import subprocess
import sys
import tempfile
import time
import warnings
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np
import pytest

import expwave as ew
from helpers import child_sys_path

G53 = 5.0 / 3.0
INF = math.inf
#: Guards against a hang, not bounds: a case needs milliseconds of CPU, but
#: the worker may get a few per cent of a core on a loaded machine.
CASE_TIMEOUT = 300.0
START_TIMEOUT = 600.0
HUGE_LEN = 2 ** 42          # 32 TiB as float64: never fits, never allocated

# ---------------------------------------------------------------------------
# The table: every public function, its parameters, valid values and ranges
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Param:
    name: str
    valid: float                  # a typical valid value
    lo: float
    hi: float
    lo_open: bool = False
    hi_open: bool = False
    arr: Tuple[float, ...] = ()   # valid values for the array cases
    integer: Optional[int] = None  # an integer for the integer-dtype case

    def inside(self, v: float) -> bool:
        if math.isnan(v):
            return False
        ok_lo = v > self.lo if self.lo_open else v >= self.lo
        ok_hi = v < self.hi if self.hi_open else v <= self.hi
        return ok_lo and ok_hi


def _P(name, valid, lo, hi, lo_open=False, hi_open=False, arr=(), integer=None):
    return Param(name, valid, lo, hi, lo_open, hi_open, tuple(arr), integer)


T = _P("t", 2.0, 0.0, INF, arr=(0.0, 0.5, 2.0, 7.0, 30.0), integer=3)
T_FIN = _P("t", 2.0, 0.0, INF, hi_open=True, arr=(0.0, 0.5, 2.0, 7.0, 30.0), integer=3)
H = _P("h", 0.5, 0.0, INF, arr=(0.0, 0.1, 0.5, 1.0, 2.5), integer=1)
X = _P("x", 0.5, 0.0, INF, hi_open=True, arr=(0.0, 0.1, 0.5, 1.0, 2.5), integer=1)
GAMMA = _P("gamma", G53, 1.0, G53, lo_open=True, arr=(1.1, 1.2, 4 / 3, 1.5, G53),
           integer=1)
DELTA = _P("delta", 0.3, 0.0, INF, hi_open=True, arr=(0.0, 0.1, 0.3, 1.0, 2.0),
           integer=1)
E = _P("e", 0.9, 0.0, 1.0, lo_open=True, arr=(0.5, 0.7, 0.8, 0.9, 1.0), integer=1)
BETA = _P("beta", 0.5, -1.0, 1.0, arr=(-1.0, 0.3, 0.5, 0.8, 1.0), integer=0)
KAPPA = _P("kappa", 0.4, 0.0, 2 / 3, lo_open=True, arr=(0.1, 0.25, 0.4, 0.5, 0.6),
           integer=0)
RELAX = _P("relax_min", 1.0, 0.0, INF, hi_open=True, arr=(0.0, 0.5, 1.0, 2.0, 3.0),
           integer=1)
C_RHO = _P("C_rho", 0.5, 0.0, 1.0, lo_open=True, arr=(0.1, 0.3, 0.5, 0.8, 1.0),
           integer=1)
C_U_CURVE = _P("C_u", 0.5, 0.0, INF, hi_open=True, arr=(0.0, 0.1, 0.3, 0.5, 0.6),
               integer=0)
X_VC = _P("x", 0.5, 0.0, INF, hi_open=True, arr=(0.0, 0.1, 0.3, 0.5, 0.9), integer=1)
C_U_XMAX = _P("C_u", 0.5, 0.0, 2.0 / (G53 - 1.0), lo_open=True, hi_open=True,
              arr=(0.1, 0.3, 0.5, 1.0, 2.5), integer=1)
ALPHA = _P("alpha_t", 4 / 3, 0.0, 4 / 3, lo_open=True, arr=(0.5, 2 / 3, 0.8, 1.0, 4 / 3),
           integer=1)
PHI = _P("phi", 0.3, 0.0, 0.64, hi_open=True, arr=(0.0, 0.1, 0.3, 0.5, 0.6), integer=0)
PHI0 = _P("phi0", 0.3, 0.0, 0.64, hi_open=True, arr=(0.0, 0.1, 0.3, 0.5, 0.6), integer=0)
TEMP = _P("T", 1.0, 0.0, INF, hi_open=True, arr=(0.0, 0.5, 1.0, 2.0, 5.0), integer=1)
RHO01 = _P("rho", 0.5, 0.0, 1.0, arr=(0.0, 0.1, 0.5, 0.9, 1.0), integer=1)
RELAX_RATE = _P("relax", 1.0, 0.0, 1e100, lo_open=True, arr=(0.1, 0.5, 1.0, 2.0, 10.0),
                integer=1)
#: rough_hcs: beta = -1 (smooth) has NaN spin cumulants by definition, so
#: the array cases use rough values only
BETA_ROUGH = _P("beta", 0.5, -1.0, 1.0, arr=(-0.5, 0.3, 0.5, 0.8, 1.0), integer=0)
XI = _P("xi", 0.5, -INF, INF, arr=(-3.0, -1.0, 0.0, 0.5, 2.0), integer=0)


def _rotation_exchange(e, beta, kappa, relax):
    """relax is keyword-only."""
    return ew.rotation_exchange(e, beta, kappa, relax=relax)


#: name -> (callable, kind, params). kind "ufunc": NaN out of domain;
#: "checked": ValueError/TypeError out of range.
FUNCS: Dict[str, Tuple[Callable, str, Tuple[Param, ...]]] = {
    "velocity": (ew.velocity, "ufunc", (T, H, GAMMA, DELTA)),
    "density": (ew.density, "ufunc", (T, H, GAMMA, DELTA)),
    "density_simple": (ew.density_simple, "ufunc", (T, H, GAMMA, DELTA)),
    "pressure": (ew.pressure, "ufunc", (T, H, GAMMA, DELTA)),
    "head": (ew.head, "ufunc", (T_FIN, H, GAMMA, DELTA)),
    "tail": (ew.tail, "ufunc", (T_FIN, H, GAMMA, DELTA)),
    "classical": (ew.classical, "ufunc", (T, H, GAMMA)),
    "terminal_velocity": (ew.terminal_velocity, "ufunc", (H, GAMMA, DELTA)),
    "wave_head": (ew.wave_head, "ufunc", (T, DELTA)),
    "coefficients": (ew.coefficients, "checked", (E, BETA, KAPPA, RELAX)),
    "beta_min": (ew.beta_min, "checked", (E, KAPPA, RELAX)),
    "density_curve": (ew.density_curve, "checked", (C_RHO, X, GAMMA)),
    "velocity_curve": (ew.velocity_curve, "checked", (C_U_CURVE, X_VC, GAMMA)),
    "x_max": (ew.x_max, "checked", (C_U_XMAX, GAMMA)),
    "escape": (ew.escape, "checked", (GAMMA,)),
    "composite_energy": (ew.composite_energy, "checked", (T_FIN, GAMMA, DELTA)),
    "composite_momentum": (ew.composite_momentum, "checked", (T_FIN, GAMMA, DELTA)),
    "swept_energy": (ew.swept_energy, "checked", (T_FIN, GAMMA, DELTA)),
    "approx_energy": (ew.approx_energy, "checked", (T_FIN, DELTA)),
    "energy_factor": (ew.energy_factor, "checked", (GAMMA, ALPHA)),
    "paper_energy": (ew.paper_energy, "checked", (T_FIN, GAMMA, DELTA, ALPHA)),
    "g0": (ew.g0, "ufunc", (PHI,)),
    "dense_eos": (ew.dense_eos, "ufunc", (PHI, TEMP, E, GAMMA)),
    "dense_isentrope": (ew.dense_isentrope, "ufunc", (PHI0, RHO01, E, GAMMA)),
    "dense_escape_speed": (ew.dense_escape_speed, "checked", (PHI0, E, GAMMA)),
    "dense_rarefaction": (ew.dense_rarefaction, "checked", (XI, PHI0, E, GAMMA)),
    "rotation_exchange": (_rotation_exchange, "checked", (E, BETA, KAPPA, RELAX_RATE)),
    "rough_hcs": (ew.rough_hcs, "checked", (E, BETA_ROUGH, KAPPA)),
}

#: In-range values whose documented result is not finite:
#: (function, parameter, label) -> "nan" (NaN with RuntimeWarning) or
#: "nonfinite" (inf or NaN in the value, no exception).
DOCUMENTED = {
    # velocity_curve: NaN beyond x_max(C_u), where |U(x)| < C_u (docstring)
    ("velocity_curve", "C_u", "huge"): "nan",
    ("velocity_curve", "C_u", "integer"): "value",
    ("velocity_curve", "x", "huge"): "nan",
    # density_curve: inf where tau overflows, e^x or 1/C_rho (docstring)
    ("density_curve", "x", "huge"): "nonfinite",
    ("density_curve", "C_rho", "inside-lo"): "nonfinite",
    # beta_min: NaN where no closure near beta = 1 is valid (docstring);
    # relax_min = 1e300 cannot be met, nor can relax_min = 1 at kappa = 5e-324
    ("beta_min", "relax_min", "huge"): "nan",
    ("beta_min", "kappa", "inside-lo"): "nan",
    # wave_head: H(inf) = inf, the limit
    ("wave_head", "t", "+inf"): "nonfinite",
    # dense_eos: the sink g_0 T^(3/2) overflows at T = 1e300 (P and c do not)
    ("dense_eos", "T", "huge"): "nonfinite",
    # rough_hcs: smooth spheres have no spin cumulants (a02, a11 NaN), and
    # at kappa = 5e-324 no Sonine state (NaN with a ClosureWarning)
    ("rough_hcs", "beta", "negative"): "nonfinite",
    ("rough_hcs", "beta", "at-lo"): "nonfinite",
    ("rough_hcs", "kappa", "inside-lo"): "nonfinite",
}

#: Ufunc parameters for which +inf is inside the domain, and what it gives.
#: t = inf: the composite functions give their late-time limit (u -> U(x),
#: rho, P -> 0), classical its limit zeta -> 0, wave_head inf.
#: h = inf: the undisturbed state.


def _outside_values(p: Param):
    """(label, value) pairs just outside and just inside the range."""
    out = []
    if p.lo_open:
        out += [("at-lo", p.lo), ("inside-lo", np.nextafter(p.lo, INF))]
    else:
        out += [("below-lo", np.nextafter(p.lo, -INF)), ("at-lo", p.lo)]
    if math.isfinite(p.hi):
        if p.hi_open:
            out += [("at-hi", p.hi), ("inside-hi", np.nextafter(p.hi, -INF))]
        else:
            out += [("above-hi", np.nextafter(p.hi, INF)), ("at-hi", p.hi)]
    return out


def _value_cases(p: Param):
    """(label, builder, float64 image or None for non-numeric) for one param.

    builder() makes the argument; the float64 image is the array of values
    the function should see after casting (None: the input is not real)."""
    cases = [
        ("nan", lambda: math.nan, np.array(math.nan)),
        ("+inf", lambda: INF, np.array(INF)),
        ("-inf", lambda: -INF, np.array(-INF)),
        ("zero", lambda: 0.0, np.array(0.0)),
        ("negative", lambda: -1.0, np.array(-1.0)),
        ("tiny-negative", lambda: -5e-324, np.array(-5e-324)),
        ("huge", lambda: 1e300, np.array(1e300)),
    ]
    for label, v in _outside_values(p):
        cases.append((label, (lambda v=v: float(v)), np.array(float(v))))
    arr = np.array(p.arr, dtype=np.float64)
    cases += [
        ("str", lambda: "1.0", None),
        ("None", lambda: None, None),
        ("object", lambda: object(), None),
        ("object-array", lambda: np.array(list(p.arr), dtype=object), None),
        ("ragged-list", lambda: [[p.valid], [p.valid, p.valid]], None),
        ("complex", lambda: complex(p.valid, 0.0), None),
        ("complex-array", lambda: arr.astype(np.complex128), None),
        ("empty", lambda: np.zeros(0), np.zeros(0)),
        ("0-d", lambda: np.array(p.valid), np.array(p.valid)),
        ("list", lambda: list(p.arr), arr),
        ("non-contiguous", lambda: np.repeat(arr, 3)[::3], arr),
        ("reversed", lambda: arr[::-1].copy()[::-1], arr),
        ("2-d-transposed", lambda: np.tile(arr, (2, 1)).T, np.tile(arr, (2, 1)).T),
        ("big-endian", lambda: arr.astype(">f8"), arr),
        ("float32", lambda: np.float32(p.valid), np.array(np.float32(p.valid), np.float64)),
        ("float32-array", lambda: arr.astype(np.float32), arr.astype(np.float32).astype(np.float64)),
        ("integer", lambda: int(p.integer), np.array(float(p.integer))),
        ("int8-array", lambda: np.full(3, p.integer, np.int8), np.full(3, float(p.integer))),
        ("uint64-array", lambda: np.full(3, abs(p.integer), np.uint64), np.full(3, float(abs(p.integer)))),
        ("bool", lambda: True, np.array(1.0)),
        ("huge-array", lambda: np.broadcast_to(np.float64(p.valid), (HUGE_LEN,)), "huge"),
    ]
    return cases


@dataclass
class Case:
    id: str
    func: str
    param: str
    label: str
    run: Callable[[], Tuple[bool, str, str]]   # -> (ok, outcome, detail)
    expect: str


CASES: Dict[str, Case] = {}


def _add(case: Case):
    assert case.id not in CASES, case.id
    CASES[case.id] = case


# ---------------------------------------------------------------------------
# Running one call and comparing outcomes
# ---------------------------------------------------------------------------

def _call(fn, args, kwargs=None):
    """Call fn; return (result, exception, RuntimeWarnings)."""
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        try:
            r = fn(*args, **(kwargs or {}))
            exc = None
        except Exception as e:  # noqa: BLE001 - classified below
            r, exc = None, e
    rw = [str(w.message) for w in rec if issubclass(w.category, RuntimeWarning)]
    return r, exc, rw


def _fields(r) -> List[Any]:
    if hasattr(r, "__dataclass_fields__"):
        return [getattr(r, k) for k in r.__dataclass_fields__]
    if isinstance(r, tuple):
        return list(r)
    return [r]


def _same(a, b) -> bool:
    fa, fb = _fields(a), _fields(b)
    if len(fa) != len(fb):
        return False
    for x, y in zip(fa, fb):
        x, y = np.asarray(x), np.asarray(y)
        if x.shape != y.shape or not np.array_equal(x, y, equal_nan=True):
            return False
    return True


def _numeric_fields(r):
    return [np.asarray(f, dtype=np.float64) for f in _fields(r)
            if np.asarray(f).dtype.kind in "fiu"]


_EXC_CLASSES = (MemoryError, FloatingPointError, FileNotFoundError, TypeError,
                ValueError, OSError, RuntimeError)


def _classify(r, exc, rw) -> str:
    """Outcome class: the standard exception the error is an instance of
    (numpy's UFuncTypeError is a TypeError), or the kind of value."""
    if exc is not None:
        for cls in _EXC_CLASSES:
            if isinstance(exc, cls):
                return cls.__name__
        return type(exc).__name__
    vals = _numeric_fields(r)
    if vals and all(v.size and np.all(np.isnan(v)) for v in vals):
        return "nan" if rw else "nan-quiet"
    if rw:
        return "value+warning"
    return "value"


def _check(fn, kind, args, idx, name, image, expect, fname):
    """Run fn(*args) and compare with the expected outcome. image is the
    float64 array the argument casts to (for value cases)."""
    r, exc, rw = _call(fn, args)
    got = _classify(r, exc, rw)
    msg = f"{type(exc).__name__}: {exc}" if exc is not None else repr(r)[:200]
    detail = f"expected {expect}, got {got} ({msg}; warnings {rw})"
    if expect in ("TypeError", "ValueError", "MemoryError"):
        if got != expect:
            return False, got, detail
        # a ufunc's errors are NumPy's: its casting TypeError names the
        # ufunc; its ValueError (shapes) and MemoryError name neither
        if kind == "ufunc":
            want = fname if expect == "TypeError" and image is None else None
        else:
            want = name
        if want and want not in str(exc):
            return False, got, f"message does not name {want!r}: {exc}"
        return True, got, ""
    if expect in ("nan", "nan-quiet"):
        if got != expect:
            return False, got, detail
        return True, got, ""
    # value cases: compare with the contiguous float64 call
    if exc is not None:
        return False, got, detail
    ref_args = list(args)
    ref_args[idx] = np.array(image, dtype=np.float64, order="C")
    ref, rexc, _ = _call(fn, ref_args)
    if rexc is not None:
        return False, got, f"reference call raised {rexc!r}"
    if not _same(r, ref):
        return False, got, f"differs from the float64 call: {r!r} vs {ref!r}"[:400]
    # shape: scalar in, scalar out; arrays keep the broadcast shape
    for f in _fields(r):
        if isinstance(f, (bool, np.bool_)):
            continue
        if np.ndim(image) == 0 and np.ndim(f) != 0:
            return False, got, f"0-d input gave shape {np.shape(f)}"
        if np.ndim(image) > 0 and np.shape(f) != np.shape(image):
            return False, got, f"shape {np.shape(f)} for input shape {np.shape(image)}"
        if kind == "checked" and np.ndim(image) == 0 and not isinstance(f, (float, int)):
            return False, got, f"scalar input gave {type(f).__name__}, not a Python float"
    if expect == "value":
        if rw:
            return False, got, f"unexpected warning {rw}"
        for v in _numeric_fields(r):
            if not np.all(np.isfinite(v)):
                return False, got, f"non-finite value {r!r}"[:300]
    elif expect == "nan":        # documented NaN for an in-range value
        if not (rw and any(np.any(np.isnan(v)) for v in _numeric_fields(r))):
            return False, got, detail
    # "nonfinite": any value, compared with the reference above
    return True, got, ""


def _expected(func, kind, p: Param, label, image) -> str:
    key = (func, p.name, label)
    if key in DOCUMENTED:
        return DOCUMENTED[key]
    if image is None:
        # NumPy itself refuses a ragged list with ValueError
        return "ValueError" if (kind == "ufunc" and label == "ragged-list") else "TypeError"
    if isinstance(image, str):
        return "MemoryError"
    vals = np.asarray(image, dtype=np.float64).ravel()
    if vals.size == 0:
        return "value"
    if kind == "ufunc":
        if np.all(np.isnan(vals)):
            return "nan-quiet"
        return "value" if all(p.inside(v) for v in vals) else "nan"
    return "value" if all(p.inside(v) for v in vals) else "ValueError"


def _build_function_cases():
    for fname, (fn, kind, params) in FUNCS.items():
        for idx, p in enumerate(params):
            for label, build, image in _value_cases(p):
                expect = _expected(fname, kind, p, label, image)

                def run(fn=fn, kind=kind, params=params, idx=idx, p=p, build=build,
                        image=image, expect=expect, fname=fname):
                    args = [q.valid for q in params]
                    args[idx] = build()
                    return _check(fn, kind, args, idx, p.name, image, expect, fname)

                _add(Case(f"{fname}-{p.name}-{label}", fname, p.name, label, run, expect))


_build_function_cases()


# --- ufunc keywords: out=, where=, dtype= ------------------------------------

def _ufunc_out_cases():
    base = {"t": np.linspace(0.5, 5.0, 6), "h": 0.3, "gamma": G53, "delta": 0.4}
    for fname, (fn, kind, params) in FUNCS.items():
        if kind != "ufunc" or any(p.name not in base for p in params):
            continue       # the dense ufuncs: out=, where= are NumPy's own
        args = [base[p.name] for p in params]
        nout = fn.nout

        def outs(make, nout=nout):
            return tuple(make() for _ in range(nout)) if nout > 1 else make()

        variants = {
            "out-strided": (lambda outs=outs: outs(lambda: np.zeros(12)[::2]), "value"),
            "out-big-endian": (lambda outs=outs: outs(lambda: np.zeros(6, ">f8")), "value"),
            # same_kind casting of the output: float32 is allowed (rounded)
            "out-float32": (lambda outs=outs: outs(lambda: np.zeros(6, np.float32)),
                            "value-float32"),
            "out-int": (lambda outs=outs: outs(lambda: np.zeros(6, np.int64)), "TypeError"),
            "out-wrong-shape": (lambda outs=outs: outs(lambda: np.zeros(5)), "ValueError"),
            "out-readonly": (lambda outs=outs: outs(lambda: np.broadcast_to(0.0, (6,))),
                             "ValueError"),
            "out-is-input": ("inplace", "value"),
            "where-mask": ("where", "value"),
            "dtype-float32": ("dtype32", "TypeError"),
        }
        for label, (make, expect) in variants.items():
            def run(fn=fn, args=args, make=make, expect=expect, fname=fname, nout=nout):
                a = [np.array(x, dtype=np.float64) for x in args]
                a[0] = np.broadcast_to(a[0], (6,)).copy()
                ref = fn(*a)
                kw = {}
                if make == "inplace":
                    kw["out"] = (a[0],) + tuple(np.empty(6) for _ in range(nout - 1))
                elif make == "where":
                    kw["where"] = np.arange(6) % 2 == 0
                    kw["out"] = tuple(np.full(6, -7.0) for _ in range(nout))
                elif make == "dtype32":
                    kw["dtype"] = np.float32
                else:
                    kw["out"] = make()
                r, exc, rw = _call(fn, a, kw)
                got = _classify(r, exc, rw)
                if expect not in ("value", "value-float32"):
                    ok = got == expect
                    return ok, got, "" if ok else f"expected {expect}, got {got} {exc!r}"
                if expect == "value-float32":
                    ok = exc is None and all(
                        x.dtype == np.float32 and np.array_equal(x, np.float32(y))
                        for x, y in zip(_fields(r), _fields(ref)))
                    return ok, got, "" if ok else f"{exc!r} {r!r} vs {ref!r}"
                if exc is not None or rw:
                    return False, got, f"{exc!r} {rw}"
                rs, refs = _fields(r), _fields(ref)
                for x, y in zip(rs, refs):
                    x = np.asarray(x)
                    if make == "where":
                        m = np.arange(6) % 2 == 0
                        if not (np.array_equal(x[m], np.asarray(y)[m])
                                and np.all(x[~m] == -7.0)):
                            return False, got, f"where= result {x} vs {y}"
                    elif not np.array_equal(x, y):
                        return False, got, f"result {x} vs {y}"
                return True, got, ""

            _add(Case(f"{fname}-out-{label}", fname, "out", label, run, expect))


_ufunc_out_cases()


# --- keyword and flag arguments of the checked functions --------------------

def _misc_cases():
    def expect_raise(exc_type, fn, *a, name=None, **k):
        def run():
            r, exc, rw = _call(fn, a, k)
            got = _classify(r, exc, rw)
            if not isinstance(exc, exc_type):
                return False, got, f"expected {exc_type.__name__}, got {got} {exc!r}"
            if name and name not in str(exc):
                return False, got, f"message does not name {name!r}: {exc}"
            return True, got, ""
        return run

    def expect_value(fn, *a, **k):
        def run():
            r, exc, rw = _call(fn, a, k)
            got = _classify(r, exc, rw)
            ok = exc is None and not rw and all(np.all(np.isfinite(v))
                                                for v in _numeric_fields(r))
            return ok, got, "" if ok else f"{exc!r} {rw} {r!r}"
        return run

    _add(Case("density_curve-classical-true", "density_curve", "classical", "True",
              expect_value(ew.density_curve, 0.5, 1.0, G53, classical=True), "value"))
    _add(Case("composite_energy-return_error", "composite_energy", "return_error",
              "True", expect_value(ew.composite_energy, 2.0, G53, 0.3, return_error=True),
              "value"))
    _add(Case("composite_momentum-return_error", "composite_momentum", "return_error",
              "True", expect_value(ew.composite_momentum, 2.0, G53, 0.3,
                                   return_error=True), "value"))
    # arguments that do not broadcast
    for fname, args in [("coefficients", ([0.5, 0.6], [0.1, 0.2, 0.3])),
                        ("composite_energy", ([1.0, 2.0], [1.2, 1.3, 1.4], 0.3)),
                        ("density_curve", ([0.5, 0.6], [1.0, 2.0, 3.0], G53)),
                        ("x_max", ([0.5, 0.6], [1.2, 1.3, 1.4])),
                        ("energy_factor", ([1.2, 1.3], [0.5, 0.6, 0.7]))]:
        fn = FUNCS[fname][0]
        _add(Case(f"{fname}-broadcast-mismatch", fname, "*", "no-broadcast",
                  expect_raise(ValueError, fn, *args, name="broadcast"), "ValueError"))
    for fname in ("velocity", "classical", "wave_head"):
        fn = FUNCS[fname][0]
        args = [np.zeros(2)] + [np.zeros(3)] + [G53] * (fn.nin - 2)
        _add(Case(f"{fname}-broadcast-mismatch", fname, "*", "no-broadcast",
                  expect_raise(ValueError, fn, *args), "ValueError"))
    # wrong number of arguments
    for fname in ("velocity", "coefficients", "escape", "simulate"):
        fn = ew.simulate if fname == "simulate" else FUNCS[fname][0]
        _add(Case(f"{fname}-no-arguments", fname, "*", "no-arguments",
                  expect_raise(TypeError, fn), "TypeError"))


_misc_cases()


# --- simulate ---------------------------------------------------------------

SIM_BASE = dict(gamma=4 / 3, delta=1.0, t=[0.5, 2.0], cells=16)
_HAS_DUAL = "dual_energy" in inspect.signature(ew.simulate).parameters


def _sim_summary(s):
    return np.concatenate([s.t, s.kinetic, s.momentum, s.internal,
                           np.concatenate(s.rho), np.concatenate(s.P)])


def _sim_case(label, expect, name=None, **override):
    """simulate with SIM_BASE updated by override; expect 'value' (finite,
    physical), 'value=<ref override>' (identical to the run with the
    reference arguments) or an exception name naming `name`."""
    param = name or next(iter(override), "*")

    def run():
        kw = dict(SIM_BASE)
        ref_kw = None
        for k, v in override.items():
            if k == "_ref":
                ref_kw = dict(SIM_BASE, **v)
            else:
                kw[k] = v() if callable(v) and k != "callback" else v
        r, exc, rw = _call(ew.simulate, (), kw)
        got = _classify(r, exc, rw) if exc is not None else "value"
        if expect != "value":
            if got != expect:
                return False, got, f"expected {expect}, got {got} {exc!r}"
            if expect == "FloatingPointError":
                if not all(s in str(exc) for s in ("h =", "t =", "cell")):
                    return False, got, f"message lacks cell, h, t: {exc}"
            elif param != "*" and param not in str(exc):
                return False, got, f"message does not name {param!r}: {exc}"
            return True, got, ""
        if exc is not None:
            return False, got, f"raised {exc!r}"
        summ = _sim_summary(r)
        if not np.all(np.isfinite(summ)):
            return False, got, "non-finite output"
        if not all(np.all(x > 0) for x in r.rho + r.P):
            return False, got, "non-positive rho or P"
        if ref_kw is not None:
            ref = ew.simulate(**ref_kw)
            if not np.array_equal(summ, _sim_summary(ref)):
                return False, got, "differs from the reference run"
        return True, got, ""

    _add(Case(f"simulate-{param}-{label}", "simulate", param, label, run, expect))


def _simulate_cases():
    # A table of cases, one line each, grouped by parameter: it reads best
    # in one place, so it is longer than a function usually is.
    num = dict(nan=math.nan, pinf=INF, ninf=-INF, negative=-1.0)
    for k, v in num.items():
        _sim_case(k, "ValueError", gamma=v)
        _sim_case(k, "ValueError", delta=v)
        _sim_case(k, "ValueError", t=v)
        _sim_case(k, "ValueError", cfl=v)
        _sim_case(k, "ValueError", grading=v)
        if _HAS_DUAL:
            _sim_case(k, "ValueError", dual_energy=v)
        _sim_case(k, "ValueError", t0=v)
    for k, v in dict(nan=math.nan, pinf=INF, negative=-1.0).items():
        _sim_case(k, "TypeError" if k != "negative" else "ValueError", cells=v)
        _sim_case(k, "TypeError" if k != "negative" else "ValueError", order=v)
        _sim_case(k, "TypeError" if k != "negative" else "ValueError", buffer=v)
        _sim_case(k, "TypeError" if k != "negative" else "ValueError", max_steps=v)
    # gamma: (1, 5/3]
    _sim_case("at-lo", "ValueError", gamma=1.0)
    _sim_case("inside-lo", "value", gamma=float(np.nextafter(1.0, 2.0)))
    _sim_case("at-hi", "value", gamma=G53)
    _sim_case("above-hi", "ValueError", gamma=float(np.nextafter(G53, 2.0)))
    _sim_case("huge", "ValueError", gamma=1e300)
    _sim_case("zero", "ValueError", gamma=0.0)
    # delta: [0, inf)
    _sim_case("zero", "value", delta=0.0)
    _sim_case("denormal", "value", delta=5e-324)
    _sim_case("tiny-negative", "ValueError", delta=-5e-324)
    # delta = 1e300 (cells of mass 1e-300) and t = 1e300 run since the mesh
    # grows with the head and the run stops at tau = 1e90 (docs/solver.md)
    _sim_case("huge", "value", name="delta", delta=1e300)
    # t
    _sim_case("zero", "ValueError", t=0.0)
    _sim_case("zero-first", "value", t=[0.0, 1.0])
    _sim_case("repeated", "ValueError", t=[1.0, 1.0, 2.0])
    _sim_case("decreasing", "ValueError", t=[2.0, 1.0])
    _sim_case("empty", "ValueError", t=[])
    _sim_case("2-d", "ValueError", t=[[0.5, 2.0]])
    _sim_case("too-many", "ValueError", t=lambda: np.linspace(1, 2, 1_000_001))
    _sim_case("huge-array", "ValueError",
              t=lambda: np.broadcast_to(1.0, (HUGE_LEN,)))
    _sim_case("huge", "value", name="t", t=1e300)
    _sim_case("0-d", "value", t=lambda: np.array(2.0), _ref=dict(t=2.0))
    _sim_case("integer", "value", t=2, _ref=dict(t=2.0))
    _sim_case("int-array", "value", t=lambda: np.array([1, 2], np.int16),
              _ref=dict(t=[1.0, 2.0]))
    _sim_case("float32", "value", t=lambda: np.array([0.5, 2.0], np.float32),
              _ref=dict(t=[0.5, 2.0]))
    _sim_case("big-endian", "value", t=lambda: np.array([0.5, 2.0], ">f8"),
              _ref=dict(t=[0.5, 2.0]))
    _sim_case("non-contiguous", "value", t=lambda: np.array([0.5, 9.0, 2.0])[::2],
              _ref=dict(t=[0.5, 2.0]))
    _sim_case("tuple", "value", t=(0.5, 2.0), _ref=dict(t=[0.5, 2.0]))
    for k, v in dict(str="1.0", None_=None, object=object(), complex=1j,
                     object_array=np.array([0.5, 2.0], dtype=object)).items():
        _sim_case(k, "TypeError", t=v)
        _sim_case(k, "TypeError", gamma=v)
        _sim_case(k, "TypeError", delta=v)
        _sim_case(k, "TypeError", cfl=v) if k != "None_" else None
        _sim_case(k, "TypeError", cells=v) if k != "None_" else None
        _sim_case(k, "TypeError", grading=v) if k != "None_" else None
    _sim_case("None", "value", cfl=None)
    _sim_case("None", "value", grading=None)
    _sim_case("None", "value", cells=None)
    _sim_case("array", "TypeError", gamma=lambda: np.array([G53]))
    _sim_case("array", "TypeError", delta=lambda: np.array([1.0, 2.0]))
    _sim_case("0-d", "value", gamma=lambda: np.array(4 / 3), _ref={})
    _sim_case("float32", "value", delta=np.float32(1.0), _ref={})
    _sim_case("integer", "value", delta=1, _ref={})
    _sim_case("bool", "TypeError", cells=True)
    _sim_case("numpy-int", "value", cells=np.int8(16), _ref={})
    _sim_case("integral-float", "value", cells=16.0, _ref={})
    _sim_case("fraction", "TypeError", cells=2.5)
    # cells: [1, 1e7]
    _sim_case("zero", "ValueError", cells=0)
    _sim_case("one", "value", cells=1)
    _sim_case("above-hi", "ValueError", cells=10_000_001)
    _sim_case("1e13", "MemoryError", name="cells", cells=10 ** 13)
    _sim_case("2**64", "ValueError", cells=2 ** 64)
    _sim_case("memory", "MemoryError", name="cells", cells=10 ** 7,
              t=lambda: np.linspace(1.0, 2.0, 5000))
    # order, mesh, limiter, riemann
    _sim_case("zero", "ValueError", order=0)
    _sim_case("three", "ValueError", order=3)
    _sim_case("one", "value", order=1)
    _sim_case("str", "TypeError", order="2")
    for k, bad in dict(mesh="hex", limiter="superbee", riemann="hll").items():
        _sim_case("unknown", "ValueError", **{k: bad})
        _sim_case("None", "ValueError", **{k: None})
    _sim_case("uniform", "value", mesh="uniform")
    _sim_case("minmod", "value", limiter="minmod")
    _sim_case("vanleer", "value", limiter="vanleer")
    _sim_case("two-rarefaction", "value", riemann="two-rarefaction")
    # cfl: (0, 1]
    _sim_case("zero", "ValueError", cfl=0.0)
    _sim_case("above-hi", "ValueError", cfl=float(np.nextafter(1.0, 2.0)))
    _sim_case("huge", "ValueError", cfl=1e300)
    _sim_case("half", "value", cfl=0.5)
    _sim_case("integer-one", "value", cfl=1, _ref=dict(cfl=1.0))
    # grading [1, 8], buffer [3, 4096], dual_energy [0, 1], t0 [0, t[0]]
    _sim_case("below-lo", "ValueError", grading=float(np.nextafter(1.0, 0.0)))
    _sim_case("at-lo", "value", grading=1.0)
    _sim_case("at-hi", "value", grading=8.0)
    _sim_case("above-hi", "ValueError", grading=float(np.nextafter(8.0, 9.0)))
    _sim_case("below-lo", "ValueError", buffer=2)
    _sim_case("at-lo", "value", buffer=3)
    _sim_case("above-hi", "ValueError", buffer=4097)
    if _HAS_DUAL:
        _sim_case("above-hi", "ValueError", dual_energy=float(np.nextafter(1.0, 2.0)))
        _sim_case("zero", "value", dual_energy=0.0)
    _sim_case("above-first-time", "ValueError", t0=0.6)
    _sim_case("at-first-time", "value", t0=0.5)
    # max_steps: a limit that is reached is a RuntimeError naming max_steps
    _sim_case("reached", "RuntimeError", max_steps=2)
    # callback / progress
    _sim_case("not-callable", "TypeError", callback=3)
    _sim_case("raises", "ZeroDivisionError", name="*", callback=lambda t, n: 1 / 0,
              t=[0.5, 2000.0], cells=20000)
    # unknown keyword
    _sim_case("unknown-keyword", "TypeError", name="*", nonsense=1)


_simulate_cases()


# --- the particle simulation --------------------------------------------------

def _kw_case(fname, fn, base, label, expect, name=None, **override):
    """fn(**base updated by override); expect 'value' (no exception), 'nan'
    (no exception, the results NaN: the ufunc-like tables outside their
    domain) or an exception name whose message names `name`."""
    param = name or next(iter(override), "*")

    def run():
        kw = dict(base, **override)
        r, exc, rw = _call(fn, (), kw)
        got = _classify(r, exc, rw) if exc is not None else "value"
        if expect not in ("value", "nan"):
            if got != expect:
                return False, got, f"expected {expect}, got {got} {exc!r}"
            if param != "*" and param not in str(exc):
                return False, got, f"message does not name {param!r}: {exc}"
            return True, got, ""
        if exc is not None:
            return False, got, f"raised {exc!r}"
        if expect == "nan":
            res = [getattr(r, k) for k in ("E_inf", "M_inf", "kinetic", "momentum")
                   if hasattr(r, k)]
            if not res or not all(np.all(np.isnan(x)) for x in res):
                return False, "value", f"not NaN: {r!r}"[:300]
            return True, "nan", ""
        return True, got, ""

    _add(Case(f"{fname}-{param}-{label}", fname, param, label, run, expect))


DSMC_BASE = dict(e=0.9, beta=0.5, kappa=0.4, t=[0.5], particles=100, seed=1)
HCS_BASE = dict(e=0.9, beta=0.5, kappa=0.4, t=[0.5], particles=100, seed=1)


def _dsmc_cases():
    for fname, fn, base in (("dsmc", ew.dsmc, DSMC_BASE),
                            ("dsmc_homogeneous", ew.dsmc_homogeneous, HCS_BASE)):
        _kw_case(fname, fn, base, "valid", "value", name="*")
        for k, v in dict(nan=math.nan, pinf=INF, ninf=-INF).items():
            for p in ("e", "beta", "kappa", "t"):
                _kw_case(fname, fn, base, k, "ValueError", **{p: v})
        _kw_case(fname, fn, base, "above-1", "ValueError", e=1.5)
        _kw_case(fname, fn, base, "below-minus-1", "ValueError", beta=-1.5)
        _kw_case(fname, fn, base, "zero", "ValueError", kappa=0.0)
        _kw_case(fname, fn, base, "above-2/3", "ValueError", kappa=0.7)
        _kw_case(fname, fn, base, "negative", "ValueError", t=[-1.0])
        _kw_case(fname, fn, base, "decreasing", "ValueError", t=[1.0, 0.5])
        _kw_case(fname, fn, base, "string", "TypeError", particles="100")
        _kw_case(fname, fn, base, "float", "TypeError", particles=100.5)
        _kw_case(fname, fn, base, "one", "ValueError", particles=1)
        _kw_case(fname, fn, base, "negative", "ValueError", particles=-5)
        _kw_case(fname, fn, base, "nan", "ValueError", dt_factor=math.nan)
        _kw_case(fname, fn, base, "zero", "ValueError", dt_factor=0.0)
        _kw_case(fname, fn, base, "above-1", "ValueError", dt_factor=1.5)
        _kw_case(fname, fn, base, "zero", "ValueError", replicas=0)
    _kw_case("dsmc", ew.dsmc, DSMC_BASE, "unknown", "ValueError", bottom="floor")
    _kw_case("dsmc", ew.dsmc, DSMC_BASE, "vacuum-half-space", "ValueError",
             name="bottom", bottom="vacuum")
    _kw_case("dsmc", ew.dsmc, DSMC_BASE, "zero", "ValueError", layer=0.0)
    _kw_case("dsmc", ew.dsmc, DSMC_BASE, "nan", "ValueError", layer=math.nan)
    _kw_case("dsmc", ew.dsmc, DSMC_BASE, "negative", "ValueError", layer=-1.0)
    _kw_case("dsmc", ew.dsmc, DSMC_BASE, "one", "ValueError", bin_particles=1)
    _kw_case("dsmc", ew.dsmc, DSMC_BASE, "odd-count-bins-of-2", "value", name="bin_particles",
             particles=101, bin_particles=2, layer=4.0, bottom="vacuum")
    _kw_case("dsmc", ew.dsmc, DSMC_BASE, "two", "ValueError", cell_particles=2)


_dsmc_cases()


# --- scenes and the terminal table -------------------------------------------

SCENE_BASE = dict(e=0.9, diameter=1e-3, particle_density=2500.0, solid_fraction=0.05,
                  temperature=0.01)


def _scene_cases():
    f, S, B = "Scene", ew.Scene, SCENE_BASE
    _kw_case(f, S, B, "valid", "value", name="*")
    for p in ("diameter", "particle_density", "solid_fraction", "temperature"):
        for k, v in dict(nan=math.nan, pinf=INF, ninf=-INF, zero=0.0, negative=-1.0).items():
            _kw_case(f, S, B, k, "ValueError", **{p: v})
        _kw_case(f, S, B, "string", "TypeError", **{p: "1"})
    _kw_case(f, S, B, "at-0.64", "ValueError", solid_fraction=0.64)
    _kw_case(f, S, B, "above-0.64", "ValueError", solid_fraction=0.7)
    _kw_case(f, S, B, "one", "ValueError", solid_fraction=1.0)
    _kw_case(f, S, B, "both", "ValueError", name="sound_speed", sound_speed=1.0)
    _kw_case(f, S, dict(B, temperature=None), "neither", "ValueError", name="temperature")
    _kw_case(f, S, B, "zero", "ValueError", layer_mass=0.0)
    _kw_case(f, S, B, "zero", "ValueError", monolayers=0.0)
    _kw_case(f, S, B, "zero", "ValueError", thickness=0.0)
    _kw_case(f, S, B, "unknown", "ValueError", bottom="floor")
    _kw_case(f, S, B, "nan", "ValueError", e=math.nan)
    _kw_case(f, S, B, "string", "TypeError", e="0.9")
    _kw_case(f, S, B, "beyond-range", "ValueError", gravity=1e9)
    _kw_case(f, S, B, "nan", "ValueError", gravity=math.nan)
    # a vibrating floor: (amplitude in m, frequency in Hz) under a layer on a floor
    P = dict(B, monolayers=5.0, gravity=9.81)
    _kw_case(f, S, P, "valid-plate", "value", name="*", plate=(1e-4, 30.0))
    _kw_case(f, S, B, "no-layer", "ValueError", name="finite layer", plate=(1e-4, 30.0))
    _kw_case(f, S, dict(P, bottom="vacuum"), "free-layer", "ValueError", name="floor",
             plate=(1e-4, 30.0))
    _kw_case(f, S, dict(P, gravity=0.0), "no-gravity", "ValueError", name="gravity",
             plate=(1e-4, 30.0))
    _kw_case(f, S, P, "negative", "ValueError", name="amplitude", plate=(-1e-4, 30.0))
    _kw_case(f, S, P, "nan", "ValueError", name="amplitude", plate=(math.nan, 30.0))
    _kw_case(f, S, P, "zero", "ValueError", name="frequency", plate=(1e-4, 0.0))
    _kw_case(f, S, P, "negative", "ValueError", name="frequency", plate=(1e-4, -30.0))
    _kw_case(f, S, P, "nan", "ValueError", name="frequency", plate=(1e-4, math.nan))
    _kw_case(f, S, P, "not-a-pair", "TypeError", name="plate", plate=1e-4)
    # the plate's restitution, in (0, 1], with a plate only
    W = dict(P, plate=(1e-4, 30.0))
    _kw_case(f, S, W, "valid", "value", wall_restitution=0.5)
    for k, v in dict(nan=math.nan, zero=0.0, negative=-0.5, above_one=1.5, pinf=INF).items():
        _kw_case(f, S, W, k, "ValueError", wall_restitution=v)
    _kw_case(f, S, W, "string", "TypeError", wall_restitution="0.5")
    _kw_case(f, S, P, "no-plate", "ValueError", name="plate", wall_restitution=0.5)


_scene_cases()


def _scene_solve(**kw):
    return ew.Scene(**SCENE_BASE).solve(**kw)


def _more_cases():
    f, B = "Scene.solve", dict(t=[0.05])
    for k, v in dict(nan=math.nan, pinf=INF, ninf=-INF, negative=-1.0).items():
        _kw_case(f, _scene_solve, B, k, "ValueError", t=v)
        _kw_case(f, _scene_solve, B, k, "ValueError", rtol=v)
    _kw_case(f, _scene_solve, B, "zero", "ValueError", rtol=0.0)
    _kw_case(f, _scene_solve, B, "one", "ValueError", rtol=1.0)
    _kw_case(f, _scene_solve, B, "string", "TypeError", t="0.05")
    _kw_case(f, _scene_solve, B, "unknown", "ValueError", model="nonsense")
    _kw_case(f, _scene_solve, B, "number", "TypeError", model=3)
    for f, fn, b in (("terminal", ew.terminal, dict(gamma=1.4)),
                     ("terminal_history", ew.terminal_history, dict(t=[1.0, 10.0], gamma=1.4))):
        for k, v in dict(nan=math.nan, pinf=INF, one=1.0, above=1.7).items():
            _kw_case(f, fn, b, k, "nan", gamma=v)
        _kw_case(f, fn, b, "string", "TypeError", gamma="1.4")
    _kw_case("terminal_history", ew.terminal_history, dict(t=[1.0, 10.0], gamma=1.4),
             "negative", "ValueError", t=[-1.0])
    sb = dict(SIM_BASE)
    sb.pop("cells")
    for k, v in dict(nan=math.nan, pinf=INF, zero=0.0, negative=-1e-3, one=1.0).items():
        _kw_case("simulate", ew.simulate, sb, "rtol-" + k, "ValueError", rtol=v)
    _kw_case("simulate", ew.simulate, sb, "rtol-with-cells", "ValueError", name="rtol",
             rtol=1e-3, cells=16)
    _kw_case("simulate", ew.simulate, sb, "rtol-string", "TypeError", rtol="1e-3")


_more_cases()


def _scene_method(method):
    def call(model):
        return getattr(ew.Scene(**SCENE_BASE), method)(model=model) if method == "hydro_error" \
            else getattr(ew.Scene(**SCENE_BASE), method)(model)
    call.__name__ = method
    return call


def _scene_models_cases():
    """The solver's transport and rotation models as Scene models
    (docs/scenes.md, "The continuum models of the solver's options")."""
    f = "Scene.solve"
    plate = dict(SCENE_BASE, monolayers=5.0, gravity=9.81, plate=(1e-4, 30.0))
    for m in ("relaxing", "navier-stokes"):
        _kw_case(f, lambda **kw: ew.Scene(**plate).solve(**kw), dict(t=[0.05]),
                 "plate-" + m, "ValueError", name="model", model=m)
    _kw_case(f, _scene_solve, dict(t=[0.05]), "navier_stokes", "ValueError", name="model",
             model="navier_stokes")
    for meth in ("hydro_error", "model_refusal"):
        fn = _scene_method(meth)
        _kw_case("Scene." + meth, fn, {}, "unknown", "ValueError", model="ns")
        _kw_case("Scene." + meth, fn, {}, "number", "TypeError", model=3)
    _kw_case("Scene.model_refusal", _scene_method("model_refusal"), {}, "valid", "value",
             name="*", model="navier-stokes")


_scene_models_cases()


def _sq(x):
    return {"y": x * x}


def _sweep_cases():
    f, B = "sweep", dict(func=_sq, grid={"x": [1.0, 2.0]}, progress=False)
    _kw_case(f, ew.sweep, B, "valid", "value", name="*")
    _kw_case(f, ew.sweep, B, "empty-axis", "ValueError", name="grid", grid={"x": []})
    _kw_case(f, ew.sweep, B, "empty", "ValueError", name="grid", grid={})
    _kw_case(f, ew.sweep, B, "number", "TypeError", name="grid", grid=3)
    _kw_case(f, ew.sweep, B, "reserved-name", "ValueError", name="status",
             grid={"status": [1.0]})
    _kw_case(f, ew.sweep, B, "not-callable", "TypeError", name="func", func=3)
    _kw_case(f, ew.sweep, B, "string", "ValueError", executor="threads")
    _kw_case(f, ew.sweep, B, "unknown", "ValueError", errors="ignore-all")
    _kw_case(f, ew.sweep, B, "number", "TypeError", store=3)
    # the parent directories of store are created: an unwritable place is
    # the operating system's error (it does not name store)
    _kw_case(f, ew.sweep, B, "unwritable-dir", "OSError", name="*",
             store="/nonexistent-dir/x/sweep.nc")
    f, B = "ensemble", dict(func=lambda seed: {"y": 1.0}, replicas=2)
    _kw_case(f, ew.ensemble, B, "zero", "ValueError", replicas=0)
    _kw_case(f, ew.ensemble, B, "negative", "ValueError", replicas=-1)
    _kw_case(f, ew.ensemble, B, "float", "TypeError", replicas=2.5)
    _kw_case(f, ew.ensemble, B, "not-callable", "TypeError", name="func", func=3)
    _kw_case(f, ew.ensemble, B, "string", "ValueError", executor="threads")
    f, B = "ensemble_stats", dict(results=[1.0, 2.0])
    _kw_case(f, ew.ensemble_stats, B, "valid", "value", name="*")
    _kw_case(f, ew.ensemble_stats, B, "empty", "ValueError", results=[])
    _kw_case(f, ew.ensemble_stats, B, "number", "TypeError", results=3.0)
    _kw_case(f, ew.ensemble_stats, B, "string", "TypeError", results="12")
    _kw_case(f, ew.ensemble_stats, B, "None", "TypeError", results=None)
    _kw_case(f, ew.ensemble_stats, B, "of-None", "TypeError", name="result",
             results=[None, None])
    _kw_case(f, ew.ensemble_stats, B, "unlike", "ValueError", name="*",
             results=[1.0, {"y": 2.0}])


_sweep_cases()


# --- the new options: gravity, the dense gas, the plate, MD, the two temperatures

NUM_BAD = dict(nan=math.nan, pinf=INF, ninf=-INF)
WRONG_TYPE = dict(string="1", none=None, complex=1j, array=np.array([1.0, 2.0]))


def _kw_bad(fname, fn, base, params, numeric=NUM_BAD, types=WRONG_TYPE, skip=()):
    """The non-finite values and the wrong types for each parameter."""
    for p in params:
        for k, v in numeric.items():
            _kw_case(fname, fn, base, k, "ValueError", **{p: v})
        for k, v in types.items():
            if (p, k) not in skip:
                _kw_case(fname, fn, base, k, "TypeError", **{p: v})


SIM_NEW = dict(gamma=4 / 3, delta=1.0, t=[0.5], cells=16)


def _simulate_new_cases():
    f, fn = "simulate", ew.simulate
    lay = dict(SIM_NEW, layer=2.0)
    for k, v in dict(NUM_BAD, negative=-1.0).items():
        _kw_case(f, fn, lay, k, "ValueError", gravity=v)
    for k, v in WRONG_TYPE.items():
        _kw_case(f, fn, lay, k, "TypeError", gravity=v)
    _kw_case(f, fn, SIM_NEW, "half-space", "ValueError", name="gravity", gravity=1.0)
    _kw_case(f, fn, lay, "unknown", "ValueError", name="initial", initial="hot")
    # a choice that is not one of the names is a ValueError, as for mesh=
    _kw_case(f, fn, lay, "number", "ValueError", name="initial", initial=3)
    _kw_case(f, fn, lay, "None", "ValueError", name="initial", initial=None)
    dense = dict(SIM_NEW, e=0.9)
    for k, v in dict(NUM_BAD, negative=-0.1, at_max=0.64, one=1.0).items():
        _kw_case(f, fn, dense, k, "ValueError", solid_fraction=v)
    for k, v in WRONG_TYPE.items():
        if k != "none":      # None: the dilute gas (the default)
            _kw_case(f, fn, dense, k, "TypeError",
                     solid_fraction=v)
    dense = dict(SIM_NEW, solid_fraction=0.1, e=0.9)
    _kw_case(f, fn, SIM_NEW, "with-gravity-isentropic", "ValueError",
             name="initial", solid_fraction=0.1, e=0.9, layer=2.0, gravity=0.1,
             initial="isentropic")
    _kw_case(f, fn, SIM_NEW, "layer-with-t0", "ValueError",
             name="t0", solid_fraction=0.1, e=0.9, layer=2.0, t0=0.05)
    # e is then a required argument (as a missing positional argument is)
    _kw_case(f, fn, SIM_NEW, "without-e", "TypeError", name="e", solid_fraction=0.1)
    for k, v in dict(NUM_BAD, zero=0.0, above=1.5, negative=-0.5).items():
        _kw_case(f, fn, dense, k, "ValueError", e=v)
    _kw_case(f, fn, dense, "string", "TypeError", e="0.9")
    _kw_case(f, fn, dense, "unknown", "ValueError", name="g0_form", g0_form="py")
    _kw_case(f, fn, dense, "number", "ValueError", name="g0_form", g0_form=3)


_simulate_new_cases()


def _simulate_rotation_cases():
    f, fn = "simulate", ew.simulate
    rough = dict(gamma=ew.coefficients(0.9, 0.5), t=[0.5], cells=16)
    relax = dict(rough, rotation="relaxing")
    _kw_case(f, fn, relax, "valid", "value", name="*")
    _kw_case(f, fn, rough, "unknown", "ValueError", name="rotation", rotation="spinning")
    _kw_case(f, fn, rough, "number", "ValueError", name="rotation", rotation=1)
    _kw_case(f, fn, rough, "None", "ValueError", name="rotation", rotation=None)
    for k, v in dict(NUM_BAD, zero=0.0, negative=-1.0, above=1e101).items():
        _kw_case(f, fn, relax, k, "ValueError", rotation_relax=v)
    for k, v in WRONG_TYPE.items():
        _kw_case(f, fn, relax, k, "TypeError", rotation_relax=v)
    _kw_case(f, fn, rough, "locked", "ValueError", name="rotation_relax",
             rotation_relax=2.0)
    # the relaxing rotation needs the closure's (e, beta, kappa)
    _kw_case(f, fn, SIM_NEW, "without-coefficients", "TypeError", name="rotation",
             rotation="relaxing")
    _kw_case(f, fn, relax, "with-solid-fraction", "ValueError", name="rotation",
             solid_fraction=0.1)


_simulate_rotation_cases()
def _simulate_transport_cases():
    """transport= and transport_limiter= (docs/solver.md, section 12)."""
    f, fn = "simulate", ew.simulate
    ns = dict(gamma=G53, delta=0.17, t=[0.5], cells=16, e=0.9, transport="navier-stokes")
    for k, v in dict(unknown="ns", number=1, none=None).items():
        _kw_case(f, fn, SIM_NEW, "ns-" + k, "ValueError", name="transport", transport=v)
    for k, v in dict(nan=math.nan, ninf=-INF, zero=0.0, negative=-1.0,
                     below=0.999e-3).items():
        _kw_case(f, fn, ns, "ns-" + k, "ValueError", transport_limiter=v)
    _kw_case(f, fn, ns, "ns-pinf", "value", transport_limiter=INF)   # no limiter
    for k, v in WRONG_TYPE.items():
        if k != "none":      # None: the default limiter
            _kw_case(f, fn, ns, "ns-" + k, "TypeError", transport_limiter=v)
    _kw_case(f, fn, SIM_NEW, "ns-limiter-with-euler", "ValueError",
             name="transport_limiter", transport_limiter=2.0)
    # the collision model: e (smooth spheres) or a Coefficients is required
    _kw_case(f, fn, SIM_NEW, "ns-without-e", "TypeError", name="transport",
             transport="navier-stokes")
    _kw_case(f, fn, dict(ns, gamma=4 / 3), "ns-gamma-not-5/3", "ValueError",
             name="transport")
    for k, v in dict(zero=0.0, above=1.5, nan=math.nan).items():
        _kw_case(f, fn, ns, "ns-" + k, "ValueError", e=v)
    _kw_case(f, fn, ns, "ns-gravity-half-space", "ValueError", name="gravity",
             gravity=0.5)
    _kw_case(f, fn, ns, "ns-dense", "value", solid_fraction=0.1)
    for k, v in dict(negative=-0.1, packed=0.64, nan=math.nan).items():
        _kw_case(f, fn, ns, "ns-dense-" + k, "ValueError", name="solid_fraction",
                 solid_fraction=v)


_simulate_transport_cases()

PLATE_BASE = dict(DSMC_BASE, layer=4.0, gravity=1.0, bottom="plate", plate=(0.1, 1.0))


def _dsmc_new_cases():
    f, fn, lay = "dsmc", ew.dsmc, dict(DSMC_BASE, layer=4.0)
    _kw_case(f, fn, dict(lay, gravity=1.0), "valid-gravity", "value", name="*")
    _kw_case(f, fn, PLATE_BASE, "valid-plate", "value", name="*")
    _kw_bad(f, fn, lay, ("gravity",))
    _kw_case(f, fn, lay, "negative", "ValueError", gravity=-1.0)
    _kw_case(f, fn, lay, "huge", "ValueError", gravity=1e101)
    _kw_case(f, fn, dict(lay, bottom="box"), "in-the-box", "ValueError", gravity=1.0)
    _kw_case(f, fn, PLATE_BASE, "without-layer", "ValueError", name="layer", layer=None)
    _kw_case(f, fn, PLATE_BASE, "without-gravity", "ValueError", name="gravity",
             gravity=0.0)
    _kw_case(f, fn, DSMC_BASE, "on-a-wall", "ValueError", name="plate", plate=(0.1, 1.0))
    _kw_case(f, fn, DSMC_BASE, "on-a-wall", "ValueError", name="wall_restitution",
             wall_restitution=0.5)
    for k, v in dict(none=None, number=0.1, string="0.1", one=(0.1,),
                     three=(0.1, 1.0, 2.0)).items():
        _kw_case(f, fn, PLATE_BASE, k, "TypeError", plate=v)
    for i, what in enumerate(("amplitude", "frequency")):
        for k, v in dict(NUM_BAD, negative=-1.0, huge=1e7).items():
            pl = [0.1, 1.0]
            pl[i] = v
            _kw_case(f, fn, PLATE_BASE, f"{what}-{k}", "ValueError",
                     name=f"plate {what}", plate=tuple(pl))
        pl = [0.1, 1.0]
        pl[i] = "1"
        _kw_case(f, fn, PLATE_BASE, f"{what}-string", "TypeError",
                 name=f"plate {what}", plate=tuple(pl))
    _kw_case(f, fn, PLATE_BASE, "frequency-zero", "ValueError", name="plate frequency",
             plate=(0.1, 0.0))
    # arrays of the wrong shape
    _kw_case(f, fn, PLATE_BASE, "row", "TypeError", plate=np.array([[0.1, 1.0]]))
    _kw_case(f, fn, PLATE_BASE, "2x2", "TypeError", name="plate amplitude",
             plate=np.ones((2, 2)))
    _kw_case(f, fn, PLATE_BASE, "2-d", "ValueError", t=[[0.5, 1.0]])
    _kw_bad(f, fn, PLATE_BASE, ("wall_restitution",), skip={("wall_restitution", "none")})
    for k, v in dict(negative=-0.1, above=1.5).items():
        _kw_case(f, fn, PLATE_BASE, k, "ValueError", wall_restitution=v)
    f, fn = "dsmc_homogeneous", ew.dsmc_homogeneous
    _kw_case(f, fn, dict(HCS_BASE, solid_fraction=0.1), "valid-dense", "value", name="*")
    _kw_bad(f, fn, HCS_BASE, ("solid_fraction",), skip={("solid_fraction", "none")})
    for k, v in dict(negative=-0.1, at_max=0.64, one=1.0).items():
        _kw_case(f, fn, HCS_BASE, k, "ValueError", solid_fraction=v)


_dsmc_new_cases()


def _plate_run():
    return ew.dsmc(**dict(PLATE_BASE, t=np.linspace(0.0, 5.0, 101)))


def _period_averages(solution=_plate_run, **kw):
    return solution().period_averages(**kw)


def _period_cases():
    f, fn, B = "ParticleSolution.period_averages", _period_averages, {}
    _kw_case(f, fn, B, "valid", "value", name="*")
    _kw_case(f, fn, B, "not-a-plate-run", "ValueError", name="bottom",
             solution=lambda: ew.dsmc(**dict(DSMC_BASE, layer=4.0)))
    for k, v in dict(zero=0, negative=-1, float=2.5, string="5", none=None).items():
        _kw_case(f, fn, B, k, "ValueError" if k in ("zero", "negative") else "TypeError",
                 periods=v)
    _kw_case(f, fn, B, "longer-than-the-run", "ValueError", periods=50)
    _kw_bad(f, fn, B, ("height",), skip={("height", "none")})
    _kw_bad(f, fn, B, ("rho_max",), skip={("rho_max", "none")})
    _kw_case(f, fn, B, "negative", "ValueError", rho_max=-1.0)
    _kw_case(f, fn, B, "zero", "ValueError", rho_max=0.0)
    _kw_case(f, fn, B, "valid", "value", name="rho_max", rho_max=1.0)
    _kw_case(f, fn, B, "below-the-plate", "value", name="height", height=-0.5)
    # the phase bins: 1 to the outputs of a period (20 here)
    for k, v in dict(zero=0, negative=-1, beyond=21, float=2.5, string="5", none=None,
                     boolean=True).items():
        _kw_case(f, fn, B, k, "ValueError" if k in ("zero", "negative", "beyond")
                 else "TypeError", phase_bins=v)
    _kw_case(f, fn, B, "valid", "value", name="phase_bins", phase_bins=20, rho_max=1.0)


_period_cases()

MD_BASE = dict(e=0.9, beta=-1.0, t=[0.1], solid_fraction=0.1, particles=200, width=5.0,
               seed=1)
MDH_BASE = dict(e=0.9, t=[0.1], solid_fraction=0.1, particles=108, seed=1)


def _md_cases():
    for f, fn, B in (("md", ew.md, MD_BASE), ("md_homogeneous", ew.md_homogeneous, MDH_BASE)):
        _kw_case(f, fn, B, "valid", "value", name="*")
        _kw_bad(f, fn, B, ("e", "beta", "kappa", "solid_fraction"))
        _kw_case(f, fn, B, "above-1", "ValueError", e=1.5)
        _kw_case(f, fn, B, "below-minus-1", "ValueError", beta=-1.5)
        _kw_case(f, fn, B, "zero", "ValueError", kappa=0.0)
        _kw_case(f, fn, B, "above-2/3", "ValueError", kappa=0.7)
        for k, v in dict(zero=0.0, negative=-0.1, above=0.55, one=1.0).items():
            _kw_case(f, fn, B, k, "ValueError", solid_fraction=v)
        for k, v in dict(nan=[math.nan], negative=[-1.0], decreasing=[0.2, 0.1],
                         empty=[]).items():
            _kw_case(f, fn, B, k, "ValueError", t=v)
        _kw_case(f, fn, B, "string", "TypeError", t="0.1")
        _kw_case(f, fn, B, "2-d", "ValueError", t=[[0.1, 0.2]])
        for k, v in dict(zero=0, below=99, negative=-5).items():
            _kw_case(f, fn, B, k, "ValueError", particles=v)
        for k, v in dict(float=200.5, string="200", bool=True).items():
            _kw_case(f, fn, B, k, "TypeError", particles=v)
        _kw_case(f, fn, B, "negative", "ValueError", equilibrate=-1)
        _kw_case(f, fn, B, "above", "ValueError", equilibrate=10 ** 6)
        _kw_case(f, fn, B, "float", "TypeError", equilibrate=1.5)
        _kw_bad(f, fn, B, ("cluster_cell",))
        _kw_case(f, fn, B, "below-sigma", "ValueError", cluster_cell=0.5)
        _kw_case(f, fn, B, "above", "ValueError", cluster_cell=1e7)
    f, fn, B = "md", ew.md, MD_BASE
    _kw_case(f, fn, B, "above-rsa", "ValueError", solid_fraction=0.35)
    for k, v in dict(NUM_BAD, zero=0.0, below=2.0, above=2000.0).items():
        _kw_case(f, fn, B, k, "ValueError", width=v)
    _kw_case(f, fn, B, "string", "TypeError", width="5")
    _kw_case(f, fn, B, "all-three", "ValueError", name="column", column=8.0)
    _kw_case(f, fn, B, "too-short", "ValueError", name="column", particles=None,
             column=1.0, t=[5.0])
    _kw_case(f, fn, B, "unknown", "ValueError", bottom="floor")
    _kw_case(f, fn, B, "vacuum-half-space", "ValueError", name="bottom", bottom="vacuum")
    for k, v in dict(NUM_BAD, zero=0.0, negative=-1.0).items():
        _kw_case(f, fn, dict(B, particles=None), k, "ValueError", layer=v)
    _kw_case(f, fn, B, "zero", "ValueError", replicas=0)
    _kw_case(f, fn, B, "not-callable", "TypeError", callback=3)
    _kw_case(f, fn, B, "missing", "TypeError", name="solid_fraction", solid_fraction=None)
    # gravity and the plate (docs/md.md, "In gravity and on a plate")
    L = dict(B, particles=None, layer=8.0)
    P = dict(L, bottom="plate", gravity=1.0, plate=(0.1, 1.0))
    for k, v in dict(NUM_BAD, negative=-1.0, above=1e7).items():
        _kw_case(f, fn, L, k, "ValueError", gravity=v)
    _kw_case(f, fn, B, "half-space", "ValueError", gravity=1.0)
    _kw_case(f, fn, L, "vacuum", "ValueError", name="gravity", gravity=1.0, bottom="vacuum")
    _kw_case(f, fn, L, "valid-gravity", "value", name="*", gravity=1.0)
    _kw_case(f, fn, P, "valid-plate", "value", name="*")
    _kw_case(f, fn, P, "no-gravity", "ValueError", name="gravity", gravity=0.0)
    _kw_case(f, fn, P, "negative-amplitude", "ValueError", name="amplitude", plate=(-0.1, 1.0))
    _kw_case(f, fn, P, "zero-frequency", "ValueError", name="frequency", plate=(0.1, 0.0))
    _kw_case(f, fn, P, "scalar", "TypeError", plate=0.1)
    _kw_case(f, fn, P, "without-tc", "ValueError", name="t_c", wall_restitution=0.5)
    _kw_case(f, fn, P, "zero", "ValueError", wall_restitution=0.0, t_c=1e-3)
    _kw_case(f, fn, L, "plate-on-a-wall", "ValueError", name="plate", plate=(0.1, 1.0))
    f, fn, B = "md_homogeneous", ew.md_homogeneous, MDH_BASE
    _kw_bad(f, fn, B, ("t_c", "theta0"), skip={("theta0", "none")})
    _kw_case(f, fn, B, "negative", "ValueError", t_c=-1.0)
    _kw_case(f, fn, B, "negative", "ValueError", theta0=-1.0)
    _kw_case(f, fn, B, "zero", "ValueError", max_collisions=0)
    _kw_case(f, fn, B, "float", "TypeError", max_collisions=1.5)
    _kw_case(f, fn, B, "too-many", "MemoryError", name="particles",
             particles=10 ** 8, solid_fraction=0.1, memory=1e6)


_md_cases()

HYBRID_BASE = dict(e=0.9, beta=0.5, kappa=0.4, t=[0.1], knudsen=1.0, cells=8, replicas=1,
                   seed=1)


def _hybrid_cases():
    f, fn, B = "hybrid", ew.hybrid, HYBRID_BASE
    _kw_case(f, fn, B, "valid", "value", name="*")
    _kw_bad(f, fn, B, ("e", "beta", "kappa", "knudsen", "particles"),
            skip={("knudsen", "none"), ("particles", "none")})
    for p, bad in (("e", (0.0, 1.5)), ("beta", (-1.5, 1.5)), ("kappa", (0.0, 0.7)),
                   ("knudsen", (0.0, 6.0)), ("cells", (0, -3)), ("replicas", (0, -1))):
        for k, v in zip(("below", "above"), bad):
            _kw_case(f, fn, B, k, "ValueError", **{p: v})
    for p in ("transport", "rotation"):
        _kw_case(f, fn, B, "unknown", "ValueError", **{p: "none"})
    # the Euler continuum is refused (docs/hybrid.md, section 3)
    for rot in ("relaxing", "locked"):
        _kw_case(f, fn, B, f"euler, {rot}", "ValueError", name="transport",
                 transport="euler", rotation=rot)
    for k, v in dict(nan=[math.nan], negative=[-1.0], zero=[0.0], decreasing=[0.2, 0.1]).items():
        _kw_case(f, fn, B, k, "ValueError", t=v)
    _kw_case(f, fn, B, "float", "TypeError", cells=16.5)


_hybrid_cases()


def _two_temperature_cases():
    f, fn, B = "two_temperature_cooling", ew.two_temperature_cooling, dict(
        e=0.9, beta=0.5, t=[0.0, 1.0])
    _kw_case(f, fn, B, "valid", "value", name="*")
    _kw_bad(f, fn, B, ("e", "beta", "kappa", "relax", "rho", "theta0"),
            types=dict(string="1", complex=1j), skip=())
    _kw_case(f, fn, B, "none", "ValueError", name="t", t=None)
    for k, v in dict(nan=[math.nan], negative=[-1.0], pinf=[INF]).items():
        _kw_case(f, fn, B, k, "ValueError", t=v)
    _kw_case(f, fn, B, "string", "TypeError", t="1")
    for k, v in dict(zero=0.0, negative=-1.0, huge=1e101).items():
        _kw_case(f, fn, B, k, "ValueError", relax=v)
    _kw_case(f, fn, B, "negative", "ValueError", rho=-1.0)
    _kw_case(f, fn, B, "negative", "ValueError", theta0=-1.0)
    _kw_case(f, fn, B, "array", "ValueError", name="relax", relax=np.array([1.0, 2.0]))
    f, fn, B = "transport", ew.transport, dict(e=0.9)
    _kw_case(f, fn, B, "valid", "value", name="*")
    _kw_bad(f, fn, B, ("e", "beta", "kappa"), types=dict(string="1", none=None, complex=1j))
    _kw_case(f, fn, B, "rough", "value", beta=0.5)
    _kw_case(f, fn, B, "rough-modified", "ValueError", name="beta", beta=0.5, variant="modified")
    _kw_case(f, fn, B, "above-1", "ValueError", e=1.5)
    _kw_case(f, fn, B, "zero", "ValueError", e=0.0)
    _kw_case(f, fn, B, "zero", "ValueError", kappa=0.0)
    _kw_case(f, fn, B, "unknown", "ValueError", variant="third")
    _kw_case(f, fn, B, "number", "TypeError", variant=1)
    _kw_case(f, fn, B, "None", "TypeError", variant=None)
    _kw_case(f, fn, B, "dense", "value", solid_fraction=0.2)
    for k, v in dict(negative=-0.1, packed=0.64, nan=math.nan, inf=INF).items():
        _kw_case(f, fn, B, "dense-" + k, "ValueError", solid_fraction=v)
    _kw_case(f, fn, B, "dense-rough", "ValueError", name="solid_fraction",
             beta=0.5, solid_fraction=0.1)
    _kw_case(f, fn, B, "dense-modified", "ValueError", name="solid_fraction",
             variant="modified", solid_fraction=0.1)
    _kw_case(f, fn, B, "dense-form", "ValueError", name="g0_form",
             solid_fraction=0.1, g0_form="cs")


_two_temperature_cases()

# --- Solution.save and load ---------------------------------------------------

def _io_cases():
    def solution():
        return ew.simulate(4 / 3, 1.0, [0.5, 1.0], cells=8)

    def expect_io(label, make_path, excs, expect, do="load"):
        def run():
            with tempfile.TemporaryDirectory() as d:
                path = make_path(Path(d))
                if do == "load":
                    r, exc, rw = _call(ew.load, (path,))
                else:
                    r, exc, rw = _call(solution().save, (path,))
                got = _classify(r, exc, rw)
                if not isinstance(exc, excs):
                    return False, got, f"expected {expect}, got {got} {exc!r}"
                return True, got, ""
        _add(Case(f"{do}-path-{label}", do, "path", label, run, expect))

    def text_file(d):
        (d / "x.npz").write_text("not a zip file")
        return d / "x.npz"

    def foreign_npz(d):
        np.savez(d / "x.npz", a=np.zeros(3))
        return d / "x.npz"

    def wrong_format(d):
        np.savez(d / "x.npz", meta=np.array(json.dumps({"format": "other"})))
        return d / "x.npz"

    def truncated(d):
        solution().save(d / "x.npz")
        b = (d / "x.npz").read_bytes()
        (d / "x.npz").write_bytes(b[: len(b) // 2])
        return d / "x.npz"

    def pickled(d):
        np.savez(d / "x.npz", meta=np.array([{"format": "expwave.Solution/1"}], dtype=object))
        return d / "x.npz"

    expect_io("missing", lambda d: d / "none.npz", FileNotFoundError, "FileNotFoundError")
    expect_io("directory", lambda d: d, OSError, "OSError")
    expect_io("None", lambda d: None, TypeError, "TypeError")
    expect_io("int", lambda d: 3, (TypeError, OSError, ValueError), "TypeError")
    expect_io("text-file", text_file, (ValueError, OSError), "ValueError")
    expect_io("foreign-npz", foreign_npz, (ValueError, KeyError), "ValueError")
    expect_io("wrong-format", wrong_format, ValueError, "ValueError")
    expect_io("truncated", truncated, (ValueError, OSError, EOFError), "ValueError")
    expect_io("object-array", pickled, ValueError, "ValueError")
    expect_io("missing-dir", lambda d: d / "no" / "x.npz", FileNotFoundError,
              "FileNotFoundError", do="save")
    expect_io("None", lambda d: None, (TypeError, AttributeError, ValueError),
              "TypeError", do="save")

    def roundtrip():
        with tempfile.TemporaryDirectory() as d:
            s = solution()
            s.save(Path(d) / "x.npz")
            r = ew.load(Path(d) / "x.npz")
            ok = np.array_equal(_sim_summary(r), _sim_summary(s)) and r.params == s.params
            return ok, "value", "" if ok else "round trip differs"
    _add(Case("load-path-roundtrip", "load", "path", "roundtrip", roundtrip, "value"))


_io_cases()


# ---------------------------------------------------------------------------
# The worker process
# ---------------------------------------------------------------------------

_WORKER = r"""
import json, resource, sys
sys.path[:] = json.loads(sys.argv[1])
if not sys.argv[2]:
    # no sanitizer: a hard cap on the address space, so that a case that
    # does allocate a huge array fails fast instead of swapping
    resource.setrlimit(resource.RLIMIT_AS, (16 << 30, 16 << 30))
import test_bad_input as m
import expwave
print(json.dumps({"ready": expwave.__file__}), flush=True)
for line in sys.stdin:
    cid = line.strip()
    try:
        ok, got, detail = m.CASES[cid].run()
    except BaseException as e:  # a bug in the case itself
        ok, got, detail = False, type(e).__name__, "case raised " + repr(e)
    print(json.dumps({"id": cid, "ok": bool(ok), "got": got, "detail": detail}),
          flush=True)
"""


class _Worker:
    def __init__(self):
        env = dict(os.environ)
        # the worker imports the same build of expwave as this process (make
        # check-memory runs the suite against a sanitized copy of the package)
        path = child_sys_path()
        self.p = subprocess.Popen(
            [sys.executable, "-c", _WORKER, json.dumps(path),
             os.environ.get("EXPWAVE_SANITIZED", "")],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            text=True, env=env, bufsize=1)
        ready = self._read(START_TIMEOUT)
        if ready is None or "ready" not in ready:
            raise RuntimeError(f"worker did not start: {self._stderr()}")
        self.module = ready["ready"]

    def _read(self, timeout):
        r, _, _ = select.select([self.p.stdout], [], [], timeout)
        if not r:
            return None
        line = self.p.stdout.readline()
        return json.loads(line) if line else None

    def _stderr(self):
        try:
            self.p.kill()
            return self.p.communicate(timeout=10)[1][-3000:]
        except Exception:  # noqa: BLE001
            return ""

    def run(self, cid):
        self.p.stdin.write(cid + "\n")
        self.p.stdin.flush()
        res = self._read(CASE_TIMEOUT)
        if res is None:
            alive = self.p.poll() is None
            err = self._stderr()
            if alive:
                return {"id": cid, "ok": False, "got": "hang",
                        "detail": f"no answer within {CASE_TIMEOUT} s"}, True
            return {"id": cid, "ok": False, "got": "crash",
                    "detail": f"worker died (exit {self.p.returncode}): {err}"}, True
        return res, False

    def close(self):
        if self.p.poll() is None:
            self.p.stdin.close()
            try:
                self.p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.p.kill()
                self.p.wait()
        for f in (self.p.stdout, self.p.stderr):
            f.close()


_RESULTS: Dict[str, dict] = {}


def _results() -> Dict[str, dict]:
    """Run every case once, in a worker process restarted after a crash."""
    if not _RESULTS:
        w = _Worker()
        assert w.module == ew.__file__, (w.module, ew.__file__)
        for cid in CASES:
            res, dead = w.run(cid)
            _RESULTS[cid] = res
            if dead:
                w = _Worker()
        w.close()
    return _RESULTS


#: Cases that expose a bug outside this file's reach (the solver is being
#: changed elsewhere): they must fail until the bug is fixed.
#: Cases that expose a bug outside this file's reach: (reason, strict).
KNOWN_BUGS = {
}


@pytest.mark.parametrize("cid", [
    pytest.param(c, marks=pytest.mark.xfail(strict=KNOWN_BUGS[c][1],
                                            reason=KNOWN_BUGS[c][0]))
    if c in KNOWN_BUGS else c for c in CASES])
def test_bad_input(cid):
    res = _results()[cid]
    assert res["ok"], f"{cid}: {res['got']}: {res['detail']}"
    assert res["got"] not in ("crash", "hang")


def test_every_public_function_is_covered():
    public = set(ew.analytic.__all__) - {"Escape", "ENERGY_FACTOR_SMOOTH"}
    public |= {"coefficients", "beta_min", "simulate", "load"}
    # every function of the package that takes an argument
    public |= {n for n in ew.__all__ if inspect.isfunction(getattr(ew, n))} - {"geterr"}
    public |= {"ParticleSolution.period_averages"}
    covered = {c.func for c in CASES.values()}
    assert public <= covered, sorted(public - covered)
    assert "save" in covered
    assert len(CASES) > 1000


def summary() -> Tuple[int, Counter, Counter]:
    res = _results()
    by_outcome = Counter(r["got"] for r in res.values())
    by_func = Counter(CASES[c].func for c in res)
    return len(res), by_outcome, by_func


if __name__ == "__main__":
    n, outcomes, funcs = summary()
    bad = [r for r in _RESULTS.values() if not r["ok"]]
    print(f"{n} cases, {len(bad)} failing")
    for k, v in outcomes.most_common():
        print(f"  {k:20s} {v}")
    for k, v in funcs.most_common():
        print(f"  {k:20s} {v}")
    for r in bad:
        print("FAIL", r["id"], r["got"], r["detail"][:300])
