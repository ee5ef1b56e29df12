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
with its seed and index.

The new paths (``FAMILIES``, below ``draw_new``): ``dsmc(..., gravity=g)``,
the dense closure (``expwave.dense``), ``expwave.transport``,
``expwave.md_homogeneous``, the Enskog box
``dsmc_homogeneous(..., solid_fraction=phi)`` and the dense solver
``simulate(..., solid_fraction=phi)`` (half space and layers; and in gravity on a
wall or a plate, ``dense_gravity``), the plate, Navier-Stokes in gravity
(``ns_gravity``: wall, plate and free layers), the molecular dynamics on
a floor or a plate (``md_gravity``) and the Enskog particles on the plate
(``dense_plate``), each with its invariants
(``NEW_INVARIANTS``; ``EXACT_NEW`` those that hold to rounding) and a check
that repeated calls keep RSS and malloc flat (``memory_new``).  A failure
that matches a known, documented finding (``KNOWN_NEW``) is listed as
such.  docs/hardening.md, "Soak", describes the families.

Not a test (``tests/test_soak.py`` runs a short version): ``python
benchmarks/soak.py [--runs N] [--seed S] [--jobs J] [--new-only |
--scenes-only] [--FAMILY-runs N]`` or ``make soak``.  Writes
``benchmarks/results/soak.md`` (``--out``), one section per part.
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
from expwave.transport import TRANSPORT_E_MODIFIED  # noqa: E402
from expwave.md import _LIMITS as MD_LIMITS  # noqa: E402  (expwave.md is the function)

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


# ------------------------------------------------------------ the new paths
#
# More families, each drawn from its own stream (run i of family f:
# SeedSequence([child_seed(seed, i), code of f])), so that adding them left
# every scene above as it was.  Each run's invariants are relative
# violations (0 when met); EXACT_NEW lists those that hold to rounding.

FAMILIES = ("gravity", "dense", "transport", "md", "enskog", "dense_solver", "plate",
            "dense_gravity", "ns_gravity", "dense_ns", "md_gravity", "dense_plate", "hybrid")
#: runs of each family in a full soak
NEW_RUNS = dict(gravity=1000, dense=5000, transport=10000, md=500, enskog=500,
                dense_solver=1000, plate=1000, dense_gravity=1000, ns_gravity=500,
                dense_ns=500, md_gravity=300, dense_plate=300, hybrid=300)
#: repeated calls of the memory check of each family (after 20 to warm up)
MEMORY_CALLS = dict(gravity=100, dense=500, transport=2000, md=100, enskog=100,
                    dense_solver=100, plate=100, dense_gravity=100, ns_gravity=100,
                    dense_ns=100, md_gravity=100, dense_plate=30, hybrid=30)

#: family -> [(invariant, description)]
NEW_INVARIANTS = {
    "gravity": [
        ("energy", "kinetic_total + potential + dissipated constant"),
        ("momentum", "-(int u dh - initial) = wall impulse - g L t (relative to abs(impulse) + g L t + L)"),
        ("elastic_loss", "e = 1, beta = +-1: nothing dissipated"),
        ("potential_sign", "wall and half space: potential >= 0 (no particle below the floor)"),
    ],
    "dense": [
        ("bounds", "g_0, Z = P/T, K = c^2/T >= 1, sink = g_0 T^(3/2)"),
        ("monotone_phi", "g_0, P, c non-decreasing in phi"),
        ("dilute", "phi = 0: g_0 = Z = K = 1, U_esc = 2/(gamma - 1)"),
        ("isentrope", "T/T_0 in [0, 1], non-decreasing in rho, 1 at rho_0"),
        ("escape_excess", "U_esc <= 2/(gamma - 1) (excess; documented up to 3.3e-4)"),
        ("fan", "rarefaction: rho in [0, 1], -U_esc <= u <= 0, both non-decreasing in xi"),
    ],
    "transport": [
        ("bounds", "eta*, kappa* >= 1, mu*, zeta* >= 0"),
        ("monotone_e", "eta*, kappa*, mu*, zeta* non-increasing in e (first, modified)"),
        ("elastic", "e = 1: eta* = kappa* = 1, mu* = zeta* = a_2 = 0"),
        ("array_scalar", "an array call equals the scalar calls"),
        ("auto_rule", "auto is modified for e <= 0.7, first above"),
    ],
    "md": [
        ("overlap", "no overlap: 1 - smallest pair distance"),
        ("elastic_energy", "e = 1, beta = +-1: energy constant"),
        ("energy_growth", "energy never grows"),
        ("Z", "Z >= 1 (the collisional virial is positive)"),
    ],
    "enskog": [
        ("Z_eos", "Z of the virial against dense_eos (statistical)"),
        ("dilute", "phi = 0: no virial, Z = 1"),
        ("elastic_energy", "e = 1, beta = +-1: T_tr + T_rot constant"),
        ("energy_growth", "T_tr + T_rot never grows"),
    ],
    "dense_solver": [
        ("energy", "residual - vacuum_fix - entropy_fix round-off (relative to swept)"),
        ("momentum", "-int u dh = wall impulse (half space, wall; relative to it)"),
        ("packing", "rho phi0 < 0.64 in every cell, or the run flags close packing"),
    ],
    "plate": [
        ("energy", "residual - vacuum_fix - entropy_fix round-off (relative to the energies "
                   "and the plate's work)"),
        ("momentum", "int u dh - its start = g L t - wall impulse (relative to the impulses, "
                     "g L t and L (1 + A omega))"),
        ("gap", "the face of h = L never passes the plate: -min(gap) relative to 1 + A"),
        ("contact", "Gamma < 1 from a hydrostatic start: no lift-off"),
    ],
    "dense_gravity": [
        ("energy", "residual - vacuum_fix - entropy_fix round-off until the bed packs "
                   "(relative to the energies and the plate's work)"),
        ("momentum", "int u dh - its start = g L t - wall impulse until the bed packs "
                     "(relative to the impulses, g L t and L (1 + A omega))"),
        ("packing", "rho phi0 < 0.64 in every cell, or the run flags close packing"),
    ],
    "ns_gravity": [
        ("energy", "Navier-Stokes in gravity (wall, plate, vacuum): residual - vacuum_fix - "
                   "entropy_fix round-off (relative to the energies and the plate's work)"),
        ("momentum", "wall and plate: int u dh - its start = g L t - wall impulse, the wall "
                     "force with its viscous stress (relative to the impulses, g L t and "
                     "L (1 + A omega))"),
        ("free_fall", "vacuum: X and u the g = 0 run's shifted by g t^2/2 and g t (relative "
                      "to their scale)"),
        ("rest", "e = 1 smooth, isothermal hydrostatic on a wall: max |u| over "
                 "(gamma g L)^(1/2)"),
    ],
    "dense_ns": [
        ("energy", "the dense gas with Navier-Stokes transport (half space, wall, plate, "
                   "vacuum bottom): residual - vacuum_fix - entropy_fix round-off until the "
                   "bed packs (relative to the energies and the plate's work)"),
        ("momentum", "half space: -int u dh = the undisturbed gas's impulse; on a floor: "
                     "int u dh - its start = g L t - wall impulse (relative to the "
                     "impulses, g L t and L (1 + A omega))"),
        ("rest", "e = 1, isothermal hydrostatic on a wall: max |u| over (gamma g L)^(1/2)"),
    ],
    "md_gravity": [
        ("energy", "molecular dynamics on a floor or a plate: kinetic_total + potential + "
                   "dissipated - injected constant (relative to the energies, the plate's "
                   "work and the dissipation)"),
        ("momentum", "-(int u dh - its start) = wall impulse - g L t (relative to the "
                     "impulse, g L t and L)"),
    ],
    "dense_plate": [
        ("energy", "the Enskog particles on the plate: kinetic_total + potential + dissipated "
                   "- injected constant (relative to the energies and the plate's work)"),
        ("momentum", "-(int u dh - initial) = wall impulse - g L t (relative to abs(impulse) "
                     "+ g L t + L)"),
        ("majorant", "Enskog acceptance probabilities above 1 (majorant_over over the "
                     "candidates; the bounds are exact before a step's collisions, which "
                     "may raise a later candidate's above them: not exact)"),
        ("still_wall", "amplitude 0, elastic plate: the wall's run bit for bit (largest "
                       "relative difference of every energy and profile)"),
    ],
    "hybrid": [
        ("budget", "the interface budgets (H6), (H7) of docs/hybrid.md: particles' energy + "
                   "losses + booked energy, the solver's residual with the booked fluxes, "
                   "its momentum against the impulses (largest relative error; rounding "
                   "accumulated over the run's steps, not exact)"),
        ("positive", "density, T_tr and T_rot of every bin and the kinetic energy >= 0 "
                     "(the most negative value; 0 when met)"),
    ],
}
#: the invariants that hold to rounding (tests/test_soak.py: ROUND_OFF)
EXACT_NEW = {
    "gravity": ("energy", "momentum", "elastic_loss", "potential_sign"),
    "dense": ("bounds", "monotone_phi", "dilute", "isentrope", "fan"),
    "transport": ("bounds", "monotone_e", "elastic", "array_scalar", "auto_rule"),
    "md": ("elastic_energy", "energy_growth", "Z"),
    "enskog": ("dilute", "elastic_energy", "energy_growth"),
    "dense_solver": ("energy", "momentum", "packing"),
    "plate": ("energy", "momentum", "gap", "contact"),
    "dense_gravity": ("energy", "momentum", "packing"),
    "ns_gravity": ("energy", "momentum", "free_fall", "rest"),
    "dense_ns": ("energy", "momentum", "rest"),
    "md_gravity": ("energy", "momentum"),
    "dense_plate": ("energy", "momentum", "still_wall"),
    "hybrid": ("positive",),
}


def _family_rng(family, seed, index):
    code = FAMILIES.index(family) + 1
    return np.random.default_rng(np.random.SeedSequence([child_seed(seed, index), code]))


def _loguniform(rng, lo, hi):
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def _valid_rule(rng, e_lo, p_elastic, p_smooth, p_rough=0.1):
    """(e, beta, kappa, coefficients) of a valid closure; e = 1 and
    beta = -1, +1 drawn on purpose."""
    while True:
        e = 1.0 if rng.random() < p_elastic else rng.uniform(e_lo, 1.0)
        u = rng.random()
        beta = -1.0 if u < p_smooth else (1.0 if u < p_smooth + p_rough
                                          else rng.uniform(-1.0, 1.0))
        kappa = 0.1 + (KAPPA_MAX - 0.1) * (1.0 - rng.random())
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            c = ew.coefficients(e, beta, kappa)
        if c.valid:
            return float(e), float(beta), float(kappa), c


def draw_new(family, seed, index):
    """The parameters of run ``index`` of ``family``."""
    rng = _family_rng(family, seed, index)
    p = dict(family=family, index=index)
    if family == "gravity":
        e, beta, kappa, _ = _valid_rule(rng, 0.7, 0.3, 0.4)
        kind = ("wall", "wall", "vacuum", "half")[int(rng.integers(4))]
        mass = _loguniform(rng, 1.0, 20.0)
        p.update(e=e, beta=beta, kappa=kappa, kind=kind, mass=mass,
                 particles=max(100, int(round(mass * _loguniform(rng, 50, 200)))),
                 gravity=_loguniform(rng, 1e-3, 2.0), t_end=float(rng.uniform(0.5, 3.0)))
    elif family == "dense":
        u = rng.random()
        phi = 0.0 if u < 0.05 else (ew.SOLID_FRACTION_MAX - 10 ** rng.uniform(-8, -1)
                                     if u < 0.15 else rng.uniform(0.0, ew.SOLID_FRACTION_MAX))
        p.update(phi=float(phi), T=_loguniform(rng, 1e-8, 1e8),
                 e=1.0 if rng.random() < 0.1 else float(1.0 - rng.random()),
                 gamma=float(1.0 + (2.0 / 3.0) * (1.0 - rng.random())),
                 form=sorted(ew.G0_FORMS)[int(rng.integers(len(ew.G0_FORMS)))],
                 grid=sorted(rng.uniform(0.0, ew.SOLID_FRACTION_MAX, 24).tolist()),
                 r=sorted(rng.random(12).tolist()), xi=sorted(rng.uniform(-1.2, 1.2, 8).tolist()))
    elif family == "transport":
        p.update(e=1.0 if rng.random() < 0.05 else float(1.0 - rng.random()),
                 kappa=float(KAPPA_MAX * (1.0 - rng.random())),
                 variant=("auto", "first", "modified")[int(rng.integers(3))],
                 grid=sorted((1.0 - rng.random(16)).tolist()))
    elif family == "md":
        e, beta, kappa, _ = _valid_rule(rng, 0.8, 0.4, 0.5)
        phi = float(rng.uniform(0.01, MD_LIMITS["solid_fraction_max"]))
        # above random addition the spheres start on an FCC lattice of 4 k^3
        n = (int(round(_loguniform(rng, 100, 400))) if phi <= MD_LIMITS["rsa_max"]
             else (108, 256)[int(rng.integers(2))])
        p.update(e=e, beta=beta, kappa=kappa, particles=n, phi=phi,
                 t_end=float(rng.uniform(0.2, 1.0)), seed=int(rng.integers(2**32)))
    elif family == "enskog":
        e, beta, kappa, _ = _valid_rule(rng, 0.5, 0.2, 0.4)
        p.update(e=e, beta=beta, kappa=kappa,
                 phi=0.0 if index % 10 == 0 else float(rng.uniform(0.0, 0.6)),   # 0: dilute
                 particles=int(round(_loguniform(rng, 5000, 20000))),
                 t_end=float(rng.uniform(1.0, 2.0)), seed=int(rng.integers(2**32)))
    elif family == "dense_solver":
        e, beta, kappa, _ = _valid_rule(rng, 0.6, 0.2, 0.4)
        kind = ("half", "wall", "vacuum")[int(rng.integers(3))]
        p.update(e=e, beta=beta, kappa=kappa, kind=kind,
                 phi=float(rng.uniform(0.005, 0.5)),
                 layer=None if kind == "half" else _loguniform(rng, 0.5, 20.0),
                 cells=int(round(_loguniform(rng, 16, 120))),
                 delta0=rng.random() < 0.2, t_end=_loguniform(rng, 0.05, 1e4))
    elif family == "plate":
        e, beta, kappa, c = _valid_rule(rng, 0.7, 0.2, 1.0)
        p.update(e=e, delta0=rng.random() < 0.3, Gamma=_loguniform(rng, 0.1, 30.0),
                 f=_loguniform(rng, 0.05, 4.0), layer=_loguniform(rng, 0.5, 20.0),
                 gravity=_loguniform(rng, 0.05, 3.0),
                 initial=("uniform", "hydrostatic", "isentropic")[int(rng.integers(3))],
                 cells=int(round(_loguniform(rng, 10, 80))), periods=float(rng.uniform(0.3, 3.0)))
    elif family == "dense_gravity":
        e, beta, kappa, c = _valid_rule(rng, 0.6, 0.2, 1.0)
        plate = rng.random() < 0.4
        p.update(e=e, delta0=rng.random() < 0.3, phi=float(rng.uniform(0.005, 0.5)),
                 g0_form=("carnahan-starling", "torquato")[int(rng.integers(2))],
                 layer=_loguniform(rng, 0.5, 20.0), gravity=_loguniform(rng, 0.05, 3.0),
                 initial=("uniform", "hydrostatic")[int(rng.integers(2))],
                 cells=int(round(_loguniform(rng, 10, 80))), plate=plate,
                 Gamma=_loguniform(rng, 0.1, 30.0) if plate else 0.0,
                 f=_loguniform(rng, 0.05, 4.0) if plate else 0.0,
                 t_end=_loguniform(rng, 0.1, 30.0))
    elif family == "ns_gravity":
        e, beta, kappa, _ = _valid_rule(rng, 0.7, 0.3, 0.6)
        kind = ("wall", "wall", "plate", "vacuum")[int(rng.integers(4))]
        rough = beta != -1.0
        p.update(e=e, beta=beta, kappa=kappa, kind=kind,
                 rotation="relaxing" if rough and kind == "wall" and rng.random() < 0.3
                 else "locked",
                 layer=_loguniform(rng, 0.5, 10.0), gravity=_loguniform(rng, 0.05, 3.0),
                 initial="uniform" if kind == "vacuum"
                 else ("uniform", "hydrostatic", "isentropic")[int(rng.integers(3))],
                 Gamma=_loguniform(rng, 0.1, 10.0), f=_loguniform(rng, 0.05, 2.0),
                 cells=int(round(_loguniform(rng, 10, 50))),
                 t_end=float(rng.uniform(0.5, 5.0)))
        if index % 10 == 0:     # every tenth run: the elastic isothermal rest
            p.update(e=1.0, beta=-1.0, kind="wall", rotation="locked", initial="hydrostatic")
    elif family == "dense_ns":
        kind = ("half", "wall", "wall", "plate", "vacuum")[int(rng.integers(5))]
        p.update(e=1.0 if rng.random() < 0.2 else float(rng.uniform(0.7, 1.0)),
                 phi=float(rng.uniform(0.005, 0.5)), kind=kind,
                 g0_form=("carnahan-starling", "torquato")[int(rng.integers(2))],
                 layer=_loguniform(rng, 0.5, 10.0), gravity=_loguniform(rng, 0.05, 2.0),
                 initial=("uniform", "hydrostatic")[int(rng.integers(2))],
                 Gamma=_loguniform(rng, 0.1, 10.0), f=_loguniform(rng, 0.05, 2.0),
                 cells=int(round(_loguniform(rng, 10, 50))),
                 t_end=float(rng.uniform(0.5, 5.0)))
        if kind in ("half", "vacuum"):
            p.update(initial="uniform")
        if index % 10 == 0:     # every tenth run: the elastic isothermal rest
            p.update(e=1.0, kind="wall", initial="hydrostatic")
    elif family == "md_gravity":
        e, beta, kappa, _ = _valid_rule(rng, 0.6, 0.3, 0.4)
        width = float(rng.uniform(4.0, 6.0))
        rest = 1.0 if rng.random() < 0.6 else float(rng.uniform(0.3, 1.0))
        p.update(e=e, beta=beta, kappa=kappa, kind=("wall", "plate")[int(rng.integers(2))],
                 width=width, layer=_loguniform(rng, 100.0 / width ** 2 + 0.01, 8.0),
                 phi=float(rng.uniform(0.02, MD_LIMITS["rsa_max"])),
                 gravity=_loguniform(rng, 0.1, 3.0), Gamma=_loguniform(rng, 0.5, 30.0),
                 f=_loguniform(rng, 0.2, 3.0), wall_restitution=rest,
                 t_end=float(rng.uniform(0.5, 2.0)), seed=int(rng.integers(2**32)))
    elif family == "dense_plate":
        e, beta, kappa, _ = _valid_rule(rng, 0.6, 0.3, 0.5)
        f = _loguniform(rng, 0.1, 4.0)
        p.update(e=e, beta=beta, kappa=kappa, phi=float(rng.uniform(0.005, 0.4)),
                 layer=_loguniform(rng, 0.5, 8.0), gravity=_loguniform(rng, 0.05, 3.0),
                 # every tenth run: the still elastic plate, against the wall
                 Gamma=0.0 if index % 10 == 0 else _loguniform(rng, 0.1, 30.0), f=f,
                 wall_restitution=1.0 if index % 10 == 0 or rng.random() < 0.4
                 else float(rng.uniform(0.0, 1.0)),
                 particles=int(round(_loguniform(rng, 100, 400))),
                 t_end=min(3.0, float(rng.uniform(0.3, 3.0)) / f), seed=int(rng.integers(2**32)))
    elif family == "hybrid":
        # e from 0.5; below about 0.7 the continuum's first cell may fold
        # (docs/hybrid.md, section 3: KNOWN_NEW).  The Euler continuum is
        # refused: it failed 15 of 112 draws of this family.
        e, beta, kappa, _ = _valid_rule(rng, 0.5, 0.1, 0.3)
        p.update(e=e, beta=beta, kappa=kappa, knudsen=_loguniform(rng, 0.05, 1.0),
                 transport="navier-stokes",
                 rotation=("locked", "relaxing")[int(rng.integers(2))],
                 t_end=float(rng.uniform(0.5, 5.0)), seed=int(rng.integers(2**32)))
    else:
        raise ValueError(f"family must be one of {FAMILIES}, got {family!r}")
    return p


def _finite(*arrays):
    return all(np.all(np.isfinite(np.asarray(a, dtype=float))) for a in arrays)


def _decrease(y):
    """Largest relative decrease of y along its order (0 if none)."""
    y = np.asarray(y, dtype=float)
    d = -np.diff(y) / np.maximum(np.abs(y[1:]), 1e-300)
    return max(0.0, float(np.max(d, initial=0.0)))


def _check_gravity(p, out):
    t = [0.0, p["t_end"] / 3, 2 * p["t_end"] / 3, p["t_end"]]
    kw = dict(particles=p["particles"], seed=p["index"] + 1, gravity=p["gravity"])
    if p["kind"] == "half":
        kw.update(column=p["mass"])
    else:
        kw.update(layer=p["mass"], bottom=p["kind"])
    s = ew.dsmc(p["e"], p["beta"], p["kappa"], t, **kw)
    if not _finite(s.kinetic_total, s.potential, s.dissipated, s.momentum, s.wall_impulse):
        return "non-finite energy or momentum"
    E = s.kinetic_total + s.potential + s.dissipated
    scale = s.kinetic_total[0] + abs(s.potential[0])
    out["energy"] = float(np.max(np.abs(E - E[0]))) / scale
    L, g = s.params["column"], p["gravity"]
    expect = s.wall_impulse - g * L * np.asarray(s.t)
    # relative to the impulses and the column's thermal momentum L a_0, the
    # scale of the rounding of sum w v_x (a free layer at small g has no other)
    ref = np.abs(s.wall_impulse) + g * L * np.asarray(s.t) + L
    out["momentum"] = float(np.max(np.abs(s.momentum - expect) / ref))
    if p["e"] == 1.0 and abs(p["beta"]) == 1.0:
        out["elastic_loss"] = float(np.max(np.abs(s.dissipated))) / scale
    if p["kind"] != "vacuum":
        out["potential_sign"] = max(0.0, float(-np.min(s.potential))) / scale
    return None


def _check_dense(p, out):
    phi, T, e, g, form = p["phi"], p["T"], p["e"], p["gamma"], p["form"]
    d = ew.dense_eos(phi, T, e, g, form)
    g0 = ew.g0(phi, form)
    if not _finite(d.P, d.c, d.sink, g0):
        return "non-finite equation of state"
    Z, K = d.P / T, d.c ** 2 / T
    out["bounds"] = max(0.0, 1.0 - g0, 1.0 - Z, 1.0 - K,
                        abs(d.sink - g0 * T ** 1.5) / (g0 * T ** 1.5))
    grid = np.sort(np.append(p["grid"], phi))
    dg = ew.dense_eos(grid, T, e, g, form)
    out["monotone_phi"] = max(_decrease(ew.g0(grid, form)), _decrease(dg.P), _decrease(dg.c))
    U = ew.dense_escape_speed(phi, e, g, form)
    U0 = 2.0 / (g - 1.0)
    if phi == 0.0:
        out["dilute"] = max(abs(g0 - 1.0), abs(Z - 1.0), abs(K - 1.0), abs(U / U0 - 1.0))
    r = np.concatenate([[0.0], p["r"], [1.0]])
    Ti = ew.dense_isentrope(phi, r, e, g, form)
    if not _finite(Ti, U):
        return "non-finite isentrope or escape speed"
    out["isentrope"] = max(_decrease(Ti), max(0.0, -float(np.min(Ti))),
                           abs(float(Ti[-1]) - 1.0), max(0.0, float(np.max(Ti)) - 1.0))
    out["escape_excess"] = max(0.0, U / U0 - 1.0)
    c0 = float(ew.dense_eos(phi, 1.0, e, g, form).c)
    xi = np.asarray(p["xi"]) * (U + c0) / 2.0 + (c0 - U) / 2.0      # across the fan
    f = ew.dense_rarefaction(xi, phi, e, g, form)
    if not _finite(f.rho, f.u, f.P):
        return "non-finite rarefaction"
    out["fan"] = max(_decrease(f.rho), _decrease(f.u + 2 * U) if U > 0 else 0.0,
                     max(0.0, -float(np.min(f.rho))), max(0.0, float(np.max(f.rho)) - 1.0),
                     max(0.0, float(np.max(f.u))) / U, max(0.0, -float(np.min(f.u)) - U) / U)
    return None


_TRANSPORT = ("eta_star", "kappa_star", "mu_star", "zeta_star")


def _check_transport(p, out):
    e, kappa, v = p["e"], p["kappa"], p["variant"]
    t = ew.transport(e, -1.0, kappa, variant=v)
    vals = [getattr(t, k) for k in _TRANSPORT] + [t.a2]
    if not _finite(*vals):
        return "non-finite coefficient"
    out["bounds"] = max(0.0, 1.0 - t.eta_star, 1.0 - t.kappa_star, -t.mu_star, -t.zeta_star)
    grid = np.asarray(p["grid"] + [e])
    ta = ew.transport(grid, -1.0, kappa, variant=v)
    if v != "auto":             # auto jumps at e = 0.7 (docs/transport.md)
        order = np.argsort(grid)
        # non-increasing in e: non-decreasing along decreasing e
        out["monotone_e"] = max(_decrease(getattr(ta, k)[order][::-1]) for k in _TRANSPORT)
    if e == 1.0:
        out["elastic"] = max(abs(t.eta_star - 1.0), abs(t.kappa_star - 1.0), abs(t.mu_star),
                             abs(t.zeta_star), abs(t.a2))
    out["array_scalar"] = float(any(getattr(ta, k)[-1] != getattr(t, k)
                                    for k in _TRANSPORT + ("a2",)))
    if v == "auto":
        want = "modified" if e <= TRANSPORT_E_MODIFIED else "first"
        out["auto_rule"] = float(t.variant != want)
    return None


def _check_md(p, out):
    r = ew.md_homogeneous(p["e"], p["beta"], p["kappa"],
                          t=np.linspace(p["t_end"] / 3, p["t_end"], 3),
                          solid_fraction=p["phi"], particles=p["particles"], seed=p["seed"],
                          check_overlap=True, max_collisions=10**6)
    if not _finite(r.energy, r.T_tr, r.T_rot, r.Z, r.min_distance):
        return "non-finite output"
    out["overlap"] = max(0.0, 1.0 - float(np.min(r.min_distance)))
    E = np.asarray(r.energy)
    if p["e"] == 1.0 and abs(p["beta"]) == 1.0:
        out["elastic_energy"] = float(np.max(np.abs(E - E[0]) / E[0]))
    out["energy_growth"] = max(0.0, float(np.max(np.diff(E)) / E[0]))
    out["Z"] = max(0.0, 1.0 - float(np.min(r.Z)))
    return None


def _check_enskog(p, out):
    phi = p["phi"]
    g0 = float(ew.g0(phi))
    h = ew.dsmc_homogeneous(p["e"], p["beta"], p["kappa"],
                            t=np.linspace(0.0, p["t_end"] / g0, 5), particles=p["particles"],
                            seed=p["seed"], replicas=2, solid_fraction=phi)
    T = h.samples["T_tr"] + h.samples["T_rot"]
    if not (_finite(T, h.Z[1:], h.pressure[1:]) and np.all(T > 0)):
        return "non-finite or non-positive output"
    Z, _ = h.compressibility()
    gamma = ew.coefficients(p["e"], p["beta"], p["kappa"]).gamma
    Ze = float(ew.dense_eos(phi, 1.0, p["e"], gamma).P)
    out["Z_eos"] = abs(Z / Ze - 1.0)
    if phi == 0.0:
        out["dilute"] = max(float(np.max(np.abs(h.samples["virial_impulse"]))), abs(Z - 1.0))
    if p["e"] == 1.0 and abs(p["beta"]) == 1.0:
        out["elastic_energy"] = float(np.max(np.abs(T - T[:, :1]) / T[:, :1]))
    out["energy_growth"] = max(0.0, float(np.max(np.diff(T, axis=1) / T[:, :1])))
    return None


def _check_dense_solver(p, out):
    """The dense solver (half space or layer): its energy budget and
    momentum balance to round-off, and close packing flagged."""
    c = ew.coefficients(p["e"], p["beta"], p["kappa"])
    gamma, delta = c.gamma, (0.0 if p["delta0"] else c.delta)
    t = list(p["t_end"] * np.array([0.01, 0.1, 1.0]))
    kw = dict(cells=p["cells"], solid_fraction=p["phi"], e=p["e"], progress=False)
    if p["layer"] is not None:
        kw.update(layer=p["layer"], bottom=p["kind"])
    s = ew.simulate(gamma, delta, t, **kw)
    if not _finite(s.kinetic, s.internal, s.residual, s.momentum):
        return "non-finite budget"
    bal = np.abs(np.asarray(s.residual) - s.vacuum_fix - s.entropy_fix)
    out["energy"] = float(np.max(bal / np.maximum(s.swept, 1e-300)))
    if p["kind"] != "vacuum":
        net = np.array([-np.sum(u * dh) for u, dh in zip(s.u, s.dh)])
        out["momentum"] = float(np.max(np.abs(net - s.wall_impulse)
                                       / np.maximum(np.abs(s.wall_impulse), 1e-300)))
    over = max(float(np.max(r)) for r in s.rho) * p["phi"] >= ew.SOLID_FRACTION_MAX
    out["packing"] = float(over and "close_packed" not in s.info)
    return None


def _floor_energy(s, inj, out):
    """The energy budget of a run on a floor up to its collapse (relative to
    the energies, the plate's work ``inj`` and the swept energy) into
    ``out["energy"]``; the outputs before the collapse, or None if the
    budget is not finite."""
    if not _finite(s.kinetic, s.internal, s.potential, s.residual, s.momentum, inj):
        return None
    k = s.t <= s.info.get("collapse", {"t": math.inf})["t"]
    scale = (s.kinetic + s.internal + np.abs(s.potential) + np.abs(inj) + s.swept)[k]
    bal = np.abs(s.residual - s.vacuum_fix - s.entropy_fix)[k]
    out["energy"] = float(np.max(bal / scale)) if np.any(k) else 0.0
    return k


def _floor_momentum(s, k, u0, g, L, out):
    """The momentum balance -int u dh - u0 L = g L t - wall impulse of a run
    on a floor (u0 the plate's initial speed) over the outputs k, relative
    to the impulses, g L t and L (1 + u0), into ``out["momentum"]``."""
    lhs = -s.momentum - u0 * L - (g * L * s.t - s.wall_impulse)
    ref = np.abs(s.wall_impulse) + g * L * s.t + L * (1.0 + u0)
    out["momentum"] = float(np.max(np.abs(lhs[k]) / ref[k])) if np.any(k) else 0.0


def _check_plate(p, out):
    """The solver on a vibrating floor: its energy budget and momentum
    balance to round-off (up to a collapse, whose later outputs carry its
    state), the face never past the plate, and contact below 1 g."""
    c = ew.coefficients(p["e"])
    f, g, L = p["f"], p["gravity"], p["layer"]
    A = p["Gamma"] * g / (2 * math.pi * f) ** 2
    t = np.linspace(0.25, 1.0, 4) * p["periods"] / f
    s = ew.simulate(c.gamma, 0.0 if p["delta0"] else c.delta, t, cells=p["cells"], layer=L,
                    bottom="plate", plate=(A, f), gravity=g, initial=p["initial"],
                    progress=False)
    k = _floor_energy(s, s.injected, out)
    if k is None:
        return "non-finite budget"
    u0 = A * 2 * math.pi * f
    _floor_momentum(s, k, u0, g, L, out)
    out["gap"] = max(0.0, float(-np.min(s.gap))) / (1.0 + A)
    if p["Gamma"] < 1.0 and p["initial"] != "uniform":
        out["contact"] = float(s.separations[-1])
    return None


def _check_dense_gravity(p, out):
    """The dense gas in gravity on a wall or a plate: its energy budget and
    momentum balance to round-off until the bed packs at the floor (the
    run stops; later outputs carry its state), and close packing flagged."""
    c = ew.coefficients(p["e"])
    g, L = p["gravity"], p["layer"]
    kw = dict(cells=p["cells"], layer=L, gravity=g, initial=p["initial"],
              solid_fraction=p["phi"], e=p["e"], g0_form=p["g0_form"], progress=False)
    A = u0 = 0.0
    if p["plate"]:
        A = p["Gamma"] * g / (2 * math.pi * p["f"]) ** 2
        u0 = A * 2 * math.pi * p["f"]
        kw.update(bottom="plate", plate=(A, p["f"]))
    t = np.linspace(0.25, 1.0, 4) * p["t_end"]
    s = ew.simulate(c.gamma, 0.0 if p["delta0"] else c.delta, t, **kw)
    inj = s.injected if p["plate"] else np.zeros(len(s.t))   # (None on a wall)
    k = _floor_energy(s, inj, out)
    if k is None:
        return "non-finite budget"
    _floor_momentum(s, k, u0, g, L, out)
    over = max(float(np.max(r)) for r in s.rho) * p["phi"] >= ew.SOLID_FRACTION_MAX
    out["packing"] = float(over and not s.info.get("close_packed", {}).get("t"))
    return None


def _ns_run(p, c, t, g, **kw):
    return ew.simulate(c, t, cells=p["cells"], layer=p["layer"], gravity=g,
                       initial=p["initial"], transport="navier-stokes",
                       rotation=p["rotation"], progress=False, **kw)


def _check_ns_gravity(p, out):
    """Navier-Stokes in gravity: the energy budget and the momentum balance
    to round-off (up to a collapse), free fall without a floor, rest of the
    isothermal layer at delta = 0."""
    c = ew.coefficients(p["e"], p["beta"], p["kappa"])
    g, L, kind = p["gravity"], p["layer"], p["kind"]
    # (on the plate 0.3-3 periods)
    t = np.linspace(0.25, 1.0, 4) * p["t_end"] * (0.6 / p["f"] if kind == "plate" else 1.0)
    A = p["Gamma"] * g / (2 * math.pi * p["f"]) ** 2 if kind == "plate" else 0.0
    kw = dict(bottom=kind) if kind != "plate" else dict(bottom="plate", plate=(A, p["f"]))
    s = _ns_run(p, c, t, g, **kw)
    inj = s.injected if kind == "plate" else np.zeros_like(s.t)
    k = _floor_energy(s, inj, out)
    if k is None:
        return "non-finite budget"
    if kind == "vacuum":
        # the g = 0 layer solved directly (simulate would use its symmetry)
        from expwave import _core
        z, _ = _core.solve(c.gamma, c.delta, np.asarray(t), cells=p["cells"], layer=L,
                           bottom=_core.SOLVER_BOTTOMS["vacuum"],
                           transport=_core.SOLVER_TRANSPORTS["navier-stokes"],
                           restitution=p["e"], roughness=p["beta"], inertia=p["kappa"])
        out["free_fall"] = max(max(float(np.max(np.abs(x - (f["X"] + 0.5 * g * tt * tt))))
                                   / (float(np.max(np.abs(f["X"]))) + 0.5 * g * tt * tt),
                                   float(np.max(np.abs(u - (f["u"] + g * tt)))) / (3.0 + g * tt))
                               for x, u, f, tt in zip(s.X, s.u, z, s.t))
        return None
    u0 = A * 2 * math.pi * p["f"]
    _floor_momentum(s, k, u0, g, L, out)
    if kind == "wall" and p["initial"] == "hydrostatic" and p["e"] == 1.0 and p["beta"] == -1.0:
        out["rest"] = max(float(np.max(np.abs(u))) for u in s.u) / math.sqrt(c.gamma * g * L)
    return None


def _check_dense_ns(p, out):
    """The dense gas with Navier-Stokes transport: the energy budget and the
    momentum balance to round-off (until the bed packs), the rest of the
    elastic isothermal layer."""
    c = ew.coefficients(p["e"])
    g, L, kind = p["gravity"], p["layer"], p["kind"]
    kw = dict(cells=p["cells"], solid_fraction=p["phi"], e=p["e"], g0_form=p["g0_form"],
              transport="navier-stokes", progress=False)
    A = 0.0
    if kind != "half":
        kw.update(layer=L, gravity=g, initial=p["initial"],
                  bottom="plate" if kind == "plate" else kind)
    if kind == "plate":
        A = p["Gamma"] * g / (2 * math.pi * p["f"]) ** 2
        kw.update(plate=(A, p["f"]))
    scale_t = 0.6 / p["f"] if kind == "plate" else 1.0
    t = np.linspace(0.25, 1.0, 4) * p["t_end"] * scale_t
    s = ew.simulate(c.gamma, c.delta, t, **kw)
    inj = s.injected if kind == "plate" else np.zeros(len(s.t))
    k = _floor_energy(s, inj, out)
    if k is None:
        return "non-finite budget"
    if kind == "half":
        out["momentum"] = float(np.max(np.abs(s.momentum - s.wall_impulse)
                                       / np.abs(s.wall_impulse)))
        return None
    if kind == "vacuum":
        # no floor: sum u dh = g L t (the layer falls freely as a whole)
        su = np.array([np.sum(u * dh) for u, dh in zip(s.u, s.dh)])
        out["momentum"] = float(np.max(np.abs(su - g * L * s.t) / (g * L * s.t + L)))
        return None
    _floor_momentum(s, k, A * 2 * math.pi * p["f"], g, L, out)
    if kind == "wall" and p["initial"] == "hydrostatic" and p["e"] == 1.0:
        out["rest"] = max(float(np.max(np.abs(u))) for u in s.u) / math.sqrt(c.gamma * g * L)
    return None


def _check_md_gravity(p, out):
    """Molecular dynamics on a floor or a plate (TC model on): the energy
    budget and the momentum balance hold to rounding, event by event (a
    kick off the floor, docs/md.md, is booked in ``injected``); an overlap
    is a failure."""
    kw = dict(bottom="plate", plate=(p["Gamma"] * p["gravity"] / (2 * math.pi * p["f"]) ** 2,
                                     p["f"]), wall_restitution=p["wall_restitution"]) \
        if p["kind"] == "plate" else {}
    s = ew.md(p["e"], p["beta"], p["kappa"], t=np.linspace(p["t_end"] / 4, p["t_end"], 4),
              solid_fraction=p["phi"], width=p["width"], layer=p["layer"],
              gravity=p["gravity"], seed=p["seed"], t_c=1e-4, equilibrate=2,
              check_overlap=True, max_collisions=10**6, **kw)
    E = s.kinetic_total + s.potential + s.dissipated - s.injected
    if not _finite(E, s.momentum, s.min_distance):
        return "non-finite output"
    out["kicks"] = s.params["kicks"]
    if np.min(s.min_distance) < 1.0 - 1e-9:
        return f"overlap {1 - np.min(s.min_distance):.3g}"
    scale = s.kinetic_total + np.abs(s.potential) + np.abs(s.injected) + np.abs(s.dissipated)
    out["energy"] = float(np.max(np.abs(E - E[0]) / scale))
    L, g = s.params["column"], p["gravity"]
    ref = np.abs(s.wall_impulse) + g * L * s.t + L
    out["momentum"] = float(np.max(np.abs(s.momentum - (s.wall_impulse - g * L * s.t)) / ref))
    return None


def _check_dense_plate(p, out):
    """The Enskog particles on the vibrating floor: the energy budget with
    the plate's work and the momentum balance to rounding, the majorants,
    and the still elastic plate as the wall bit for bit."""
    g, L, f = p["gravity"], p["layer"], p["f"]
    A = p["Gamma"] * g / (2 * math.pi * f) ** 2
    kw = dict(t=np.linspace(0.0, p["t_end"], 4), layer=L, gravity=g, particles=p["particles"],
              seed=p["seed"], threads=1, solid_fraction=p["phi"], max_collisions=2 * 10 ** 6)
    s = ew.dsmc(p["e"], p["beta"], p["kappa"], bottom="plate", plate=(A, f),
                wall_restitution=p["wall_restitution"], **kw)
    if not _finite(s.kinetic_total, s.potential, s.dissipated, s.injected, s.momentum,
                   s.wall_impulse):
        return "non-finite energy or momentum"
    E = s.kinetic_total + s.potential + s.dissipated - s.injected
    scale = (s.kinetic_total[0] + abs(s.potential[0]) + float(np.max(np.abs(s.injected)))
             + float(np.max(np.abs(s.dissipated))))
    out["energy"] = float(np.max(np.abs(E - E[0]))) / scale
    expect = s.wall_impulse - g * L * np.asarray(s.t)
    ref = np.abs(s.wall_impulse) + g * L * np.asarray(s.t) + L
    out["momentum"] = float(np.max(np.abs(s.momentum - expect) / ref))
    out["majorant"] = s.profile["majorant_over"] / max(1, s.profile["candidates"])
    if A == 0.0 and p["wall_restitution"] == 1.0:
        w = ew.dsmc(p["e"], p["beta"], p["kappa"], bottom="wall", **kw)
        out["still_wall"] = max(
            float(np.nanmax(np.abs(getattr(w, n) - getattr(s, n))
                            / np.maximum(np.abs(getattr(w, n)), 1e-300), initial=0.0))
            for n in ("kinetic_total", "potential", "dissipated", "wall_impulse", "rho", "u",
                      "T_tr"))
    return None


def _check_hybrid(p, out):
    r = ew.hybrid(p["e"], p["beta"], p["kappa"], t=[p["t_end"] / 3, p["t_end"]],
                  knudsen=p["knudsen"], transport=p["transport"], rotation=p["rotation"],
                  replicas=1, seed=p["seed"])
    fields = [np.concatenate([np.ravel(a) for a in getattr(r, n)])
              for n in ("rho", "T_tr", "T_rot")]
    if not _finite(r.kinetic, r.momentum, r.budget, *fields):
        return "non-finite output"
    out["budget"] = float(r.budget)
    out["positive"] = max(0.0, -min(float(np.min(a)) for a in fields + [r.kinetic]))
    return None


_CHECKS = dict(gravity=_check_gravity, dense=_check_dense, transport=_check_transport,
               md=_check_md, enskog=_check_enskog, dense_solver=_check_dense_solver,
               plate=_check_plate, dense_gravity=_check_dense_gravity,
               ns_gravity=_check_ns_gravity, dense_ns=_check_dense_ns,
               md_gravity=_check_md_gravity, dense_plate=_check_dense_plate,
               hybrid=_check_hybrid)

#: Findings of this soak that are not fixed yet: a failure matching one is
#: listed as known (with the rule) instead of counting as a failure.
KNOWN_NEW: list = [
    # (the dense solver's stop next to the vacuum above phi0 of about 0.44
    # is fixed: the Hancock half step of cell 0's face takes the dense
    # fan's own slopes; docs/solver.md, the dense gas)
    # (nor the dense plate's face state predicted beyond close packing
    # next to a packing bed, draw 144 of dense_gravity: the dense
    # reconstruction takes order 1 in such a cell; docs/solver.md 14.2)
    # (the hybrid below e = 0.7: 2 of 300 draws, at e = 0.60 and 0.65, both
    # with the relaxing rotation; none above)
    ("hybrid", lambda p, failure: p["e"] < 0.7 and "non-physical" in failure,
     "the hybrid below e = 0.7: the noise of the impulse booked into the "
     "continuum's first cell can fold it (docs/hybrid.md, section 3)"),
]


def check_new(p: dict) -> dict:
    """Run the draw ``p`` of its family and measure its invariants; never raises."""
    out = dict(p, failure=None, seconds=math.nan)
    for name, _ in NEW_INVARIANTS[p["family"]]:
        out[name] = math.nan
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t0 = time.process_time()
            out["failure"] = _CHECKS[p["family"]](p, out)
            out["seconds"] = time.process_time() - t0
    except BaseException as exc:  # noqa: BLE001 - every exception is a finding
        if isinstance(exc, KeyboardInterrupt):
            raise
        out["failure"] = f"{type(exc).__name__}: {exc}"
        out["traceback"] = traceback.format_exc(limit=3)
    out["known"] = None
    for fam, match, what in KNOWN_NEW:
        if out["failure"] and fam == p["family"] and match(p, out["failure"]):
            out["known"], out["failure"] = what, None
            for name, _ in NEW_INVARIANTS[fam]:     # a partial run checks nothing
                out[name] = math.nan
    return out


def _new_task(args):
    family, seed, index = args
    return check_new(draw_new(family, seed, index))


def soak_new(family: str, runs: int, seed: int, jobs: int = 1):
    """Run ``runs`` draws of ``family``; the records in index order."""
    tasks = [(family, seed, i) for i in range(runs)]
    if jobs > 1:
        import multiprocessing as mp
        with mp.get_context("fork").Pool(jobs) as pool:
            return list(pool.imap(_new_task, tasks, chunksize=8))
    return [_new_task(a) for a in tasks]


# ------------------------------------------------------------ memory over repeats
def _rss_kib():
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def _malloc_kib():
    import ctypes

    class MallInfo2(ctypes.Structure):
        _fields_ = [(n, ctypes.c_size_t) for n in (
            "arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks",
            "uordblks", "fordblks", "keepcost")]
    try:
        f = ctypes.CDLL(None).mallinfo2
    except (OSError, AttributeError):
        return 0
    f.restype = MallInfo2
    m = f()
    return (m.uordblks + m.hblkhd) // 1024


def _memory_call(family):
    """One small call of each family's entry points (the error paths too)."""
    if family == "gravity":
        ew.dsmc(0.9, 0.5, 0.4, [0.0, 0.3], layer=2.0, particles=200, gravity=0.5, seed=1)
    elif family == "dense":
        ew.dense_eos(np.linspace(0, 0.6, 16), 1.0, 0.9, 5 / 3)
        ew.dense_isentrope(0.3, np.linspace(0, 1, 16), 0.9, 5 / 3)
        ew.dense_escape_speed(0.3, 0.9, 5 / 3)
        ew.dense_rarefaction([-1.0, 0.0, 1.0], 0.3, 0.9, 5 / 3, "torquato")
        try:
            ew.dense_escape_speed(0.7, 0.9, 5 / 3)
        except ValueError:
            pass
    elif family == "transport":
        ew.transport(np.linspace(0.1, 1.0, 16))
        try:
            ew.transport(0.9, 0.5)
        except ValueError:
            pass
    elif family == "md":
        ew.md_homogeneous(0.9, 0.5, t=[0.1, 0.2], solid_fraction=0.2, particles=100, seed=1,
                          check_overlap=True)
    elif family == "dense_solver":
        ew.simulate(5 / 3, 0.5, [0.5, 2.0], cells=40, solid_fraction=0.3, e=0.9, layer=3.0,
                    progress=False)
        try:
            ew.simulate(5 / 3, 0.5, [1.0], cells=40, solid_fraction=0.3, e=0.9, gravity=0.1,
                        layer=3.0, initial="isentropic")
        except ValueError:
            pass
    elif family == "dense_plate":
        ew.dsmc(0.9, t=[0.0, 0.5], layer=2.0, particles=200, gravity=1.0, bottom="plate",
                plate=(0.1, 1.0), solid_fraction=0.2, seed=1)
        try:
            ew.dsmc(0.9, t=[0.5], layer=2.0, particles=200, gravity=1.0, bottom="plate",
                    plate=(-0.1, 1.0), solid_fraction=0.2)
        except ValueError:
            pass
    elif family == "dense_gravity":
        ew.simulate(5 / 3, 0.2, [1.0, 2.0], cells=20, layer=2.0, bottom="plate",
                    plate=(0.1, 1.0), gravity=1.0, solid_fraction=0.2, e=0.9,
                    progress=False)
        ew.simulate(5 / 3, 0.2, [1.0, 2.0], cells=20, layer=2.0, gravity=1.0,
                    initial="hydrostatic", solid_fraction=0.2, e=0.9, progress=False)
        try:
            ew.simulate(5 / 3, 0.2, [1.0], cells=20, layer=2.0, gravity=1e4,
                        initial="hydrostatic", solid_fraction=0.2, e=0.9)
        except ValueError:
            pass
    elif family == "plate":
        ew.simulate(5 / 3, 0.2, [1.0, 2.0], cells=20, layer=2.0, bottom="plate",
                    plate=(0.1, 1.0), gravity=1.0, progress=False)
        try:
            ew.simulate(5 / 3, 0.2, [1.0], cells=20, layer=2.0, bottom="plate",
                        plate=(-0.1, 1.0), gravity=1.0)
        except ValueError:
            pass
    elif family == "ns_gravity":
        ew.simulate(ew.coefficients(0.9), [1.0, 2.0], cells=20, layer=2.0, bottom="plate",
                    plate=(0.1, 1.0), gravity=1.0, transport="navier-stokes", progress=False)
        try:
            ew.simulate(ew.coefficients(0.9), [1.0], cells=20, gravity=1.0,
                        transport="navier-stokes")
        except ValueError:
            pass
    elif family == "dense_ns":
        ew.simulate(5 / 3, 0.2, [0.5, 1.0], cells=12, layer=2.0, bottom="plate",
                    plate=(0.1, 1.0), gravity=1.0, solid_fraction=0.2, e=0.9,
                    transport="navier-stokes", progress=False)
        ew.transport(0.9, solid_fraction=np.linspace(0.0, 0.6, 16))
        try:
            ew.simulate(ew.coefficients(0.9, 0.5), [1.0], cells=20, solid_fraction=0.2,
                        transport="navier-stokes")
        except ValueError:
            pass
    elif family == "md_gravity":
        ew.md(0.9, t=[0.2, 0.4], solid_fraction=0.1, width=4, layer=7, gravity=1.0, seed=1,
              bottom="plate", plate=(0.1, 1.0), t_c=1e-4, equilibrate=1)
        try:
            ew.md(0.9, t=[0.2], solid_fraction=0.1, width=4, layer=7, gravity=-1.0)
        except ValueError:
            pass
    elif family == "hybrid":
        ew.hybrid(0.9, 0.5, 0.4, t=[0.2, 0.5], knudsen=0.5, replicas=1, seed=1)
        try:
            ew.hybrid(0.9, t=[0.5], knudsen=10.0)
        except ValueError:
            pass
    elif family == "enskog":
        ew.dsmc_homogeneous(0.9, 0.5, t=[0.0, 0.3], particles=200, seed=1, replicas=2,
                            solid_fraction=0.2)
        try:
            ew.dsmc_homogeneous(0.9, t=[0.3], particles=200, solid_fraction=0.64)
        except ValueError:
            pass


def memory_new(family: str, calls: int, warm: int = 20) -> dict:
    """RSS and malloc growth (KiB) over ``calls`` repeated calls after ``warm``."""
    import gc
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for _ in range(warm):
            _memory_call(family)
        gc.collect()
        rss0, mal0 = _rss_kib(), _malloc_kib()
        t0 = time.process_time()
        for _ in range(calls):
            _memory_call(family)
        gc.collect()
        return dict(family=family, calls=calls, rss_kib=_rss_kib() - rss0,
                    malloc_kib=_malloc_kib() - mal0, seconds=time.process_time() - t0)


def _new_params(r):
    keys = [k for k in r if k not in ("family", "index", "failure", "seconds", "traceback",
                                      "grid", "r", "xi", "known")
            and k not in dict(NEW_INVARIANTS[r["family"]])]
    return ", ".join(f"{k} = {r[k]:.6g}" if isinstance(r[k], float) else f"{k} = {r[k]}"
                     for k in keys)


def table_new(results: dict, memory: dict, seed: int, wall_seconds: float, jobs: int) -> str:
    """The section of soak.md for the new paths: per family, the worst
    violation of each invariant, the failures and the memory check."""
    runs = " ".join(f"--{f}-runs {len(results[f])}" for f in results)
    lines = ["# Soak: the new paths (gravity, dense gas, transport, MD, Enskog box, "
             "dense solver, vibrating floor)", "",
             f"`python benchmarks/soak.py --new-only --seed {seed} --jobs {jobs} {runs}`", "",
             f"Wall time {wall_seconds:.0f} s on {jobs} process(es) (shared machine).", ""]
    for fam, records in results.items():
        secs = [r["seconds"] for r in records if math.isfinite(r["seconds"])]
        fails = [r for r in records if r["failure"]]
        known = [r for r in records if r.get("known")]
        lines += [f"## {fam}", "",
                  f"Runs: {len(records)}; failures: {len(fails)}; known findings: "
                  f"{len(known)}; CPU seconds per run: "
                  f"median {statistics.median(secs) if secs else math.nan:.2g}, "
                  f"max {max(secs, default=math.nan):.2g}.", "",
                  "| invariant | exact | runs checked | worst relative violation | run (index) "
                  "| its parameters |", "| --- | :---: | ---: | ---: | ---: | --- |"]
        for name, desc in NEW_INVARIANTS[fam]:
            vals = [(r[name], r["index"]) for r in records
                    if r["failure"] is None and not math.isnan(r[name])]
            v, idx = max(vals) if vals else (math.nan, None)
            par = _new_params(records[idx]) if idx is not None and v > 0 else ""
            exact = "yes" if name in EXACT_NEW[fam] else ""
            lines.append(f"| {desc} | {exact} | {len(vals)} | {v:.3g} | "
                         f"{idx if par else ''} | {par} |")
        if fam in memory:
            m = memory[fam]
            lines += ["", f"Memory over {m['calls']} repeated calls: RSS {m['rss_kib']:+d} KiB, "
                      f"malloc {m['malloc_kib']:+d} KiB ({m['seconds']:.1f} s of CPU)."]
        if known:
            lines += ["", f"Known finding ({len(known)} runs, first index {known[0]['index']}): "
                      f"{known[0]['known']}."]
        if fails:
            lines += ["", "| index | parameters | failure |", "| ---: | --- | --- |"]
            lines += [f"| {r['index']} | {_new_params(r)} | {r['failure'][:200]} |"
                      for r in fails]
        lines.append("")
    lines += [f"Reproduce run I of family F: `python benchmarks/soak.py --seed {seed} "
              "--family F --index I`.", ""]
    return "\n".join(lines)


def _write_sections(path, sections: dict):
    """Replace the named sections of soak.md (between <!-- soak:NAME -->
    markers), keeping the others as they were."""
    path = pathlib.Path(path)
    old = path.read_text() if path.exists() else ""
    parts = {}
    for name in ("scenes", "new"):
        a, b = f"<!-- soak:{name} -->\n", f"<!-- /soak:{name} -->\n"
        if a in old and b in old:
            parts[name] = old.split(a, 1)[1].split(b, 1)[0]
    if not parts and old:
        parts["scenes"] = old                   # a file from before the markers
    parts.update(sections)
    text = "".join(f"<!-- soak:{n} -->\n{parts[n]}<!-- /soak:{n} -->\n\n"
                   for n in ("scenes", "new") if n in parts)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=10_000, help="solver scenes")
    ap.add_argument("--seed", type=int, default=20261215)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--index", type=int, default=None,
                    help="reproduce this one run (of --family) and print its record")
    ap.add_argument("--family", choices=("scenes",) + FAMILIES, default="scenes",
                    help="the family of --index")
    ap.add_argument("--new-only", action="store_true",
                    help="only the new paths (the scenes' section of --out is kept)")
    ap.add_argument("--scenes-only", action="store_true",
                    help="only the solver scenes (the new paths' section is kept)")
    for f in FAMILIES:
        ap.add_argument(f"--{f}-runs", type=int, default=NEW_RUNS[f])
    ap.add_argument("--out", default=str(HERE / "results" / "soak.md"))
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    if a.runs < 1 or a.jobs < 1:
        ap.error("--runs and --jobs must be positive")
    if a.index is not None:
        r = (check(draw(a.seed, a.index)) if a.family == "scenes"
             else check_new(draw_new(a.family, a.seed, a.index)))
        for k, v in r.items():
            print(f"{k}: {v}")
        return 1 if r["failure"] else 0
    sections, failed = {}, False
    if not a.new_only:
        t0 = time.perf_counter()
        records = soak(a.runs, a.seed, a.jobs, progress=not a.no_progress)
        sections["scenes"] = table(records, a.seed, time.perf_counter() - t0, a.jobs)
        failed |= any(r["failure"] for r in records)
    if not a.scenes_only:
        t0 = time.perf_counter()
        results = {f: soak_new(f, getattr(a, f"{f}_runs"), a.seed, a.jobs) for f in FAMILIES}
        memory = {f: memory_new(f, MEMORY_CALLS[f]) for f in FAMILIES}
        sections["new"] = table_new(results, memory, a.seed, time.perf_counter() - t0, a.jobs)
        failed |= any(r["failure"] for rs in results.values() for r in rs)
    print("\n".join(sections.values()))
    _write_sections(a.out, sections)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
