"""Fail every allocation of the C core in turn, through the Python API.

Run by tests/test_fault_injection.py in a subprocess, with the package of
an extension built with EW_FAULT_INJECTION=1 first on sys.path (the build
is described in csrc/tests/fault/ew_fault.h). For each public function that
reaches an allocating entry point of the core, allocation n = 1, 2, ... is
failed until a call succeeds without a failure. Every failing call must
raise MemoryError, and the core must have freed every block it took.
Then the whole sweep is repeated, and the growth of the objects tracked by
the garbage collector and of the memory traced by tracemalloc is measured
per failing call, with the reference counts of the arguments (no
reference leaks on the error paths). Prints one JSON object.
"""
import gc
import json
import sys
import tracemalloc
import warnings

import numpy as np

import expwave
from expwave import _core

T = np.array([0.5, 1.0, 2.0])
GAMMAS = np.array([1.4, 5.0 / 3.0])
CALLS = {
    "beta_min": lambda: expwave.beta_min(np.array([0.9, 0.8])),
    "coefficients": lambda: expwave.coefficients(0.9, 0.5),
    "x_max": lambda: expwave.x_max(np.array([1.0, 2.0]), 1.4),
    "escape": lambda: expwave.escape(GAMMAS),
    "composite_energy": lambda: expwave.composite_energy(T, 1.4, 0.5),
    "composite_momentum": lambda: expwave.composite_momentum(T, 1.4, 0.5),
    "simulate": lambda: expwave.simulate(1.4, 0.5, T, cells=40),
    "simulate (t0 > 0)": lambda: expwave.simulate(1.4, 0.5, T, cells=40, t0=0.2)
    if "t0" in expwave.simulate.__code__.co_varnames else expwave.simulate(1.4, 0.5, T, cells=40),
    "dsmc": lambda: expwave.dsmc(0.9, 0.5, 0.4, T[:2], particles=200, seed=1),
    "dsmc (layer, vacuum)": lambda: expwave.dsmc(0.9, 0.5, 0.4, T[:2], particles=200,
                                                 seed=1, layer=4.0, bottom="vacuum"),
    "dsmc_homogeneous": lambda: expwave.dsmc_homogeneous(0.9, 0.5, 0.4, T[:2],
                                                         particles=200, seed=1),
}


def sweep_one(fn, max_n=10000):
    """(allocations of the successful call, problems)."""
    problems = []
    for n in range(1, max_n + 1):
        live0 = _core._fault_state()[2]
        _core._fault_arm(n)
        err = None
        try:
            fn()
        except MemoryError as exc:
            err = exc
        except Exception as exc:  # noqa: BLE001 - reported, not swallowed
            err = exc
        finally:
            calls, fired, live = _core._fault_state()
            _core._fault_arm(0)
        if live != live0:
            problems.append(f"allocation {n} failed: {live - live0} blocks not freed")
        if not fired:
            if err is not None:
                problems.append(f"no failed allocation, but {type(err).__name__}: {err}")
            return calls, problems
        if not isinstance(err, MemoryError):
            problems.append(f"allocation {n} failed: got {type(err).__name__}: {err}"
                            if err is not None else f"allocation {n} failed: no exception")
        del err
    problems.append(f"still failing after {max_n} allocations")
    return -1, problems


def sweep_all():
    out = {}
    for name, fn in CALLS.items():
        calls, problems = sweep_one(fn)
        out[name] = {"allocations": calls, "problems": problems}
    return out


def _traced():
    snap = tracemalloc.take_snapshot().filter_traces(
        [tracemalloc.Filter(False, tracemalloc.__file__)])
    return sum(t.size for t in snap.traces)


def main(repeats=30):
    """Sweep once (the report), twice more to warm caches, then measure the
    growth over `repeats` further sweeps."""
    warnings.simplefilter("ignore")
    args = (T, GAMMAS)
    first = sweep_all()
    sweep_all()
    sweep_all()
    gc.collect()
    tracemalloc.start()
    refs0 = [sys.getrefcount(a) for a in args]
    n_obj = len(gc.get_objects())
    mid = repeats // 3
    for k in range(repeats):
        if k == mid:
            gc.collect()
            traced_mid = _traced()
        sweep_all()
    gc.collect()
    failing = sum(e["allocations"] for e in first.values())
    # traced memory grows a little at first (free lists, dict resizes); a
    # reference leaked on an error path grows it by >= 24 bytes per call
    slope = (_traced() - traced_mid) / ((repeats - mid) * failing)
    out = {"entries": first, "repeats": repeats, "failing_calls_per_sweep": failing,
           "gc_objects_per_failing_call": (len(gc.get_objects()) - n_obj)
           / (repeats * failing),
           "traced_bytes_per_failing_call": slope,
           "arg_refcount_growth": [c - r for c, r in
                                   zip([sys.getrefcount(a) for a in args], refs0)],
           "live_blocks": _core._fault_state()[2]}
    print(json.dumps(out))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 30)
