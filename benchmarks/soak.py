"""Soak: random valid scenes over the whole domain, checked against invariants.

Each run draws a closure (e, beta, kappa) from the valid region
(``expwave.coefficients(...).valid``; e in [0.3, 1], beta in [-1, 1] with the
smooth point beta = -1 drawn on purpose, kappa in (0, 2/3]; invalid closures
are drawn again), a geometry (the half space, or a finite layer of 1 to 100
monolayers, log-uniform, on a wall or free), an end time t_end in [1e-3, 1e12]
(log-uniform, model units) and a resolution (log-uniform in 16 ... 128 cells),
and solves it with ``expwave.simulate`` at four output times
t_end * (1e-3, 1e-2, 1e-1, 1).  The half space is also looked up in the
terminal table (``expwave.terminal``).

Run ``i`` of a soak seeded with ``seed`` draws everything from
``numpy.random.default_rng(expwave._seeds.child_seed(seed, i))``, so any run
is reproduced on its own with ``--seed SEED --index I``.

Invariants (each holds for every solution of (8), whatever the resolution):

momentum      half space: M = (1 - 1/tau)/(gamma delta) (t/gamma at delta = 0),
              relative error.
wall          wall layers: -sum u dh = wall_impulse (the wall's force balances
              the momentum), relative to the momentum.
free_net      free layers (vacuum bottom): the net momentum sum u dh over the
              whole layer is zero, relative to sum |u| dh.
energy        KE <= swept: (KE - swept)/swept where positive.
ke_monotone   half space: KE non-decreasing between output times; the largest
              relative decrease.
front_speed   the front moves at -U, U = 2/(gamma - 1), between output times
              (t capped at the terminal time where the run stopped): relative
              error of (X_front(t2) - X_front(t1))/(t2 - t1).
front         the front position against -U t, relative: not exact, recorded
              to show it (the front law is applied once the head has passed
              face 1; before that the start leaves an offset that stays).
positive      rho and P positive and finite in every cell of every output
              (a run that breaks it is a failure).
table         half space: E_lower <= E_inf <= E_upper of expwave.terminal,
              relative excess.

Any exception or a non-positive or non-finite rho or P is a failure, listed
with its seed and index.  Not a test (``tests/test_soak.py`` runs a short
version): ``python benchmarks/soak.py [--runs N] [--seed S] [--jobs J]`` or
``make soak``.  Writes ``benchmarks/results/soak.md`` (``--out``).
"""
from __future__ import annotations

import argparse
import math
import os
import pathlib
import statistics
import sys
import time
import traceback
import warnings

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import expwave as ew  # noqa: E402
from expwave._seeds import child_seed  # noqa: E402
from expwave.tables import GAMMA_LO  # noqa: E402

OUTPUT_FRACTIONS = (1e-3, 1e-2, 1e-1, 1.0)
E_RANGE = (0.3, 1.0)
KAPPA_MAX = 2.0 / 3.0
LAYER_RANGE = (1.0, 100.0)
T_RANGE = (1e-3, 1e12)
CELLS_RANGE = (16, 128)
P_SMOOTH = 0.1          # probability of the smooth point beta = -1
P_ELASTIC = 0.05        # probability of e = 1

#: round-off level for identities the scheme satisfies exactly (the table
#: counts the runs above it)
ROUND_OFF = 1e-12
#: the invariants that are identities of the scheme (exact up to rounding)
EXACT = ("momentum", "wall", "free_net", "front_speed")

#: name, description, applies to ("half", "layer" or "all")
INVARIANTS = [
    ("momentum", "M = (1 - 1/tau)/(gamma delta), half space", "half"),
    ("wall", "-sum u dh = wall_impulse, wall layers", "layer"),
    ("free_net", "sum u dh = 0 over a free layer", "layer"),
    ("energy", "KE <= swept", "all"),
    ("ke_monotone", "KE non-decreasing, half space", "half"),
    ("front_speed", "front speed = -U between outputs", "all"),
    ("front", "front position = -U t (start-up offset)", "all"),
    ("table", "E_lower <= E_inf <= E_upper, half space", "half"),
]


def draw(seed: int, index: int) -> dict:
    """The parameters of run ``index`` of the soak seeded with ``seed``."""
    rng = np.random.default_rng(child_seed(seed, index))
    rejected = 0
    while True:
        e = 1.0 if rng.random() < P_ELASTIC else rng.uniform(*E_RANGE)
        beta = -1.0 if rng.random() < P_SMOOTH else rng.uniform(-1.0, 1.0)
        kappa = KAPPA_MAX * (1.0 - rng.random())          # (0, 2/3]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            c = ew.coefficients(e, beta, kappa)
        if c.valid:
            break
        rejected += 1
    kind = ("half", "wall", "vacuum")[int(rng.integers(3))]
    layer = None if kind == "half" else float(math.exp(rng.uniform(*np.log(LAYER_RANGE))))
    t_end = float(math.exp(rng.uniform(*np.log(T_RANGE))))
    cells = int(round(math.exp(rng.uniform(*np.log(CELLS_RANGE)))))
    return dict(index=index, e=float(e), beta=float(beta), kappa=float(kappa),
                gamma=float(c.gamma), delta=float(c.delta), kind=kind, layer=layer,
                t_end=t_end, cells=cells, rejected=rejected)


def _rel(a, b):
    return abs(a - b) / abs(b) if b != 0 else abs(a)


def check(p: dict) -> dict:
    """Solve the scene ``p`` and measure every invariant; never raises."""
    out = dict(p, failure=None, seconds=math.nan, warnings=[])
    for name, _, _ in INVARIANTS:
        out[name] = math.nan
    try:
        t = [p["t_end"] * f for f in OUTPUT_FRACTIONS]
        kw = {} if p["layer"] is None else dict(layer=p["layer"], bottom=p["kind"])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            t0 = time.process_time()
            s = ew.simulate(p["gamma"], p["delta"], t, cells=p["cells"], **kw)
            out["seconds"] = time.process_time() - t0
            term = ew.terminal(p["gamma"], p["delta"]) if p["layer"] is None else None
        out["warnings"] = sorted({f"{w.category.__name__}: {str(w.message)[:80]}"
                                  for w in caught})
        g, d = p["gamma"], p["delta"]
        U = 2.0 / (g - 1.0)
        t_cap = s.info.get("terminal", {}).get("t", math.inf)
        tt = np.minimum(s.t, t_cap)
        bad = []
        for k in range(len(s.t)):
            for name in ("rho", "P"):
                a = getattr(s, name)[k]
                if not (np.all(np.isfinite(a)) and np.all(a > 0)):
                    bad.append(f"{name} at output {k}")
        if bad:
            out["failure"] = "non-positive or non-finite " + ", ".join(bad)
        exact_front = -U * tt
        out["front"] = max(_rel(f, x) for f, x in zip(s.front, exact_front))
        speeds = [_rel((s.front[k + 1] - s.front[k]) / (tt[k + 1] - tt[k]), -U)
                  for k in range(len(tt) - 1) if tt[k + 1] > tt[k]]
        out["front_speed"] = max(speeds, default=math.nan)
        out["energy"] = max(0.0, max((k - w) / w for k, w in zip(s.kinetic, s.swept)))
        if p["layer"] is None:
            # (1 - 1/tau)/(gamma delta) written without the cancellation of
            # 1 - 1/tau at small delta t (it cost 1e-9 at delta t = 6e-8)
            exact_m = tt / (g * (1.0 + d * tt))
            out["momentum"] = max(_rel(m, x) for m, x in zip(s.momentum, exact_m))
            dk = np.diff(s.kinetic)
            out["ke_monotone"] = max(0.0, float(np.max(-dk / s.kinetic[1:])))
            E, lo, hi = float(term.E_inf), float(term.E_lower), float(term.E_upper)
            if math.isfinite(E):
                out["table"] = max(0.0, (lo - E) / E, (E - hi) / E)
        elif p["kind"] == "wall":
            out["wall"] = max((_rel(w, m) for w, m in zip(s.wall_impulse, s.momentum)
                               if m != 0), default=0.0)
        else:
            out["free_net"] = max(abs(float(np.sum(u * dh))) / float(np.sum(np.abs(u) * dh))
                                  for u, dh in zip(s.u, s.dh))
        out["steps"] = s.steps
    except BaseException as exc:  # noqa: BLE001 - every exception is a finding
        if isinstance(exc, KeyboardInterrupt):
            raise
        out["failure"] = f"{type(exc).__name__}: {exc}"
        out["traceback"] = traceback.format_exc(limit=3)
    return out


def _task(args):
    seed, index = args
    return check(draw(seed, index))


def soak(runs: int, seed: int, jobs: int = 1, progress: bool = True):
    """Run the soak; returns the list of per-run records, in index order."""
    tasks = [(seed, i) for i in range(runs)]
    try:
        from tqdm import tqdm
    except ImportError:                                   # pragma: no cover
        tqdm = None
    if jobs > 1:
        import multiprocessing as mp
        with mp.get_context("fork").Pool(jobs) as pool:
            it = pool.imap(_task, tasks, chunksize=16)
            if progress and tqdm:
                it = tqdm(it, total=runs, desc="soak", unit="run")
            return list(it)
    it = map(_task, tasks)
    if progress and tqdm:
        it = tqdm(it, total=runs, desc="soak", unit="run")
    return list(it)


def summary(records, seed: int) -> dict:
    worst = {}
    for name, _, applies in INVARIANTS:
        vals = [(r[name], r["index"]) for r in records
                if r["failure"] is None and not math.isnan(r[name])]
        worst[name] = (max(vals) if vals else (math.nan, None), len(vals))
    return dict(runs=len(records), seed=seed,
                failures=[r for r in records if r["failure"] is not None],
                worst=worst)


def _params(r):
    geo = "half space" if r["layer"] is None else f"L = {r['layer']:.4g} ({r['kind']})"
    return (f"e = {r['e']:.6g}, beta = {r['beta']:.6g}, kappa = {r['kappa']:.6g} "
            f"(gamma = {r['gamma']:.6g}, delta = {r['delta']:.6g}), {geo}, "
            f"t_end = {r['t_end']:.4g}, cells = {r['cells']}")


def table(records, seed: int, wall_seconds: float, jobs: int) -> str:
    s = summary(records, seed)
    by_index = {r["index"]: r for r in records}
    secs = [r["seconds"] for r in records if math.isfinite(r["seconds"])]
    kinds = {k: sum(r["kind"] == k for r in records) for k in ("half", "wall", "vacuum")}
    n_warn = sum(bool(r["warnings"]) for r in records)
    lines = [
        "# Soak: random valid scenes",
        "",
        f"`python benchmarks/soak.py --runs {s['runs']} --seed {seed} --jobs {jobs}`",
        "",
        f"Runs: {s['runs']} (half space {kinds['half']}, wall layers {kinds['wall']}, "
        f"free layers {kinds['vacuum']}); failures: {len(s['failures'])}; "
        f"runs with warnings: {n_warn}.",
        f"CPU seconds per simulate call: median {statistics.median(secs):.2g}, "
        f"max {max(secs):.2g}; wall time of the soak {wall_seconds:.0f} s "
        f"on {jobs} process(es) (shared machine).",
        "",
        f"| invariant | runs checked | runs above {ROUND_OFF:g} | worst relative violation "
        "| run (index) | its parameters |",
        "| --- | ---: | ---: | ---: | ---: | --- |",
    ]
    for name, desc, _ in INVARIANTS:
        (v, idx), n = s["worst"][name]
        if not v > 0:                       # no violation: no run to name
            idx = None
        par = _params(by_index[idx]) if idx is not None else ""
        above = sum(r["failure"] is None and r[name] > ROUND_OFF for r in records)
        lines.append(f"| {desc} | {n} | {above} | {v:.3g} | {idx if idx is not None else ''} | {par} |")
    no_table = sum(r["kind"] == "half" and r["failure"] is None and math.isnan(r["table"])
                   for r in records)
    lines += ["", f"Half-space runs with no table value (gamma below GAMMA_LO = "
              f"{GAMMA_LO}, or delta = 0): {no_table}."]
    lines += ["", "Reproduce run I: `python benchmarks/soak.py --seed "
              f"{seed} --index I`.", ""]
    if s["failures"]:
        lines += ["## Failures", "", "| index | parameters | failure |", "| ---: | --- | --- |"]
        for r in s["failures"]:
            lines.append(f"| {r['index']} | {_params(r)} | {r['failure'][:200]} |")
    else:
        lines.append("No failures.")
    exact = [n for n, _, _ in INVARIANTS if n in EXACT]
    off = [(r[n], n, r) for r in records for n in exact
           if r["failure"] is None and r[n] > ROUND_OFF]
    if off:
        lines += ["", f"## Exact identities above {ROUND_OFF:g}", "",
                  "| invariant | violation | index | parameters |", "| --- | ---: | ---: | --- |"]
        for v, n, r in sorted(off, key=lambda x: (x[1], -x[0])):
            lines.append(f"| {n} | {v:.3g} | {r['index']} | {_params(r)} |")
    warn = {}
    for r in records:
        for w in r["warnings"]:
            warn.setdefault(w, []).append(r["index"])
    if warn:
        lines += ["", "## Warnings", "", "| warning | runs | first index |", "| --- | ---: | ---: |"]
        for w, idx in sorted(warn.items()):
            lines.append(f"| {w} | {len(idx)} | {idx[0]} |")
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=10_000)
    ap.add_argument("--seed", type=int, default=20261215)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--index", type=int, default=None,
                    help="reproduce this one run and print its record")
    ap.add_argument("--out", default=str(HERE / "results" / "soak.md"))
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    if a.runs < 1 or a.jobs < 1:
        ap.error("--runs and --jobs must be positive")
    if a.index is not None:
        r = check(draw(a.seed, a.index))
        for k, v in r.items():
            print(f"{k}: {v}")
        return 1 if r["failure"] else 0
    t0 = time.perf_counter()
    records = soak(a.runs, a.seed, a.jobs, progress=not a.no_progress)
    text = table(records, a.seed, time.perf_counter() - t0, a.jobs)
    print(text)
    pathlib.Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    pathlib.Path(a.out).write_text(text)
    return 1 if any(r["failure"] for r in records) else 0


if __name__ == "__main__":
    sys.exit(main())
