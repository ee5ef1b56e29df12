"""Regenerate tests/data/reference_runs.npz: stored solver runs.

    PYTHONPATH=. python tests/data/make_reference_runs.py

Each run stores the fields (h, dh, rho, u, P, X) at its output times, the
scalar diagnostics per output and the integer counters of the run (steps,
fallbacks, repairs, ...).  tests/test_reference_runs.py compares a fresh
run against them.  The archive also records the build it was made with
(compiler, C library, machine); on that build the comparison is bit for
bit, on another one it uses the tolerance documented in the test.

Regenerate only when a change of the scheme is intended, and say in the
commit which quantities changed and by how many ulps.
"""
import json
import os

import numpy as np

import expwave

#: (name, arguments of expwave.simulate).  Small enough to run in a few
#: seconds together; they cover both orders, both meshes, every limiter and
#: Riemann solver, the start from (13), delta = 0, a run to tau = 1e8 and a
#: run without the dual-energy switch that needs the first-order repair.
RUNS = [
    ("default_53", dict(gamma=5 / 3, delta=1.0, t=[1.0, 10.0, 100.0], cells=200)),
    ("long_1e8", dict(gamma=5 / 3, delta=1.0, t=[1e2, 1e4, 1e6, 1e8 - 1.0], cells=200)),
    ("repair_no_switch", dict(gamma=5 / 3, delta=1.0, t=[1e2, 3e3], cells=200,
                              dual_energy=0.0)),
    ("classical_14", dict(gamma=1.4, delta=0.0, t=[0.5, 2.0], cells=80)),
    ("order1_uniform", dict(gamma=4 / 3, delta=0.5, t=[0.5, 5.0], cells=64,
                            order=1, mesh="uniform")),
    ("cfl_minmod_2r", dict(gamma=1.1, delta=2.0, t=[0.3, 3.0], cells=50, cfl=0.45,
                           mesh="uniform", limiter="minmod", riemann="two-rarefaction")),
    ("vanleer_noswitch", dict(gamma=1.25, delta=0.2, t=[2.0, 40.0], cells=70,
                              limiter="vanleer", dual_energy=0.0, grading=2.0)),
    ("start_t0", dict(gamma=5 / 3, delta=0.3, t=[0.1, 1.0, 10.0], cells=60, t0=0.05)),
]

FIELDS = ("h", "dh", "rho", "u", "P", "X")
SCALARS = ("kinetic", "momentum", "internal", "dissipated", "swept", "residual",
           "vacuum_fix", "entropy_fix", "head", "front", "steps_at",
           "cell_updates_at", "n_cells")
COUNTERS = ("steps", "cell_updates", "cells_max", "fallbacks", "repairs",
            "entropy_cells", "vacuum_faces", "dt_min", "dt_max")


def build_id():
    """What the bit-identical comparison depends on."""
    import platform
    return {"compiler": expwave._core.compiler, "flags": expwave._core.build_flags,
            "libc": " ".join(platform.libc_ver()),
            "machine": platform.machine(), "numpy": np.__version__}


def flatten(name, sol):
    """The arrays of one run, keyed name/quantity."""
    out = {}
    for f in FIELDS:
        out[f"{name}/{f}"] = np.concatenate(getattr(sol, f))
    for s in SCALARS:
        out[f"{name}/{s}"] = np.asarray(getattr(sol, s))
    out[f"{name}/info"] = np.array([float(sol.info[c]) for c in COUNTERS])
    return out


def compute():
    data = {}
    for name, kw in RUNS:
        data.update(flatten(name, expwave.simulate(**kw)))
    return data


def main(path=os.path.join(os.path.dirname(__file__), "reference_runs.npz")):
    data = compute()
    meta = {"runs": [[n, kw] for n, kw in RUNS], "build": build_id(),
            "counters": COUNTERS}
    np.savez_compressed(path, meta=np.array(json.dumps(meta)), **data)
    print(f"{path}: {os.path.getsize(path)} bytes, {len(RUNS)} runs")


if __name__ == "__main__":
    main()
