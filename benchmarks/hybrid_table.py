"""The particle-continuum hybrid against the particles (docs/hybrid.md).

For each row (closures of benchmarks/model_table.py) the particles are that
table's own runs (model_table.row: dsmc with the same replicas and seeds, so
the same numbers to the bit), and beside them the Navier-Stokes solver
alone (locked and relaxing, model_table's columns) and expwave.hybrid
(Navier-Stokes, relaxing rotation) at three thresholds fixed before the
comparison, knudsen = 0.2, 0.1, 0.05 (h_I = 1.13, 2.25, 4.50: 1/Kn_I mean
free paths of gas above the interface), and for rough rows the hybrid with
the locked rotation at knudsen = 0.1.  Reported: the kinetic energy at
tau = 10 and 100 over the particles', h_m(tau = 100) = M^2/(2 KE), the L1
distance of u(h) and of T_rot/T_tr(h) at tau = 100 (model_table's
definitions, over the disturbed mass and over h > 1), and CPU seconds per
replica against the Navier-Stokes solver's run and the DSMC's replica.

Usage: python benchmarks/hybrid_table.py [--rows 0.9,0.5 0.8,-1 ...]
                                         [--replicas R] [--out PATH]
  (default rows: (0.9, 0.5) and (0.8, -1); default R = 8 hybrid replicas
  per threshold; default out: benchmarks/results/hybrid.md).
"""
from __future__ import annotations

import importlib.util
import math
import pathlib
import sys
import time

import numpy as np

import expwave

HERE = pathlib.Path(__file__).resolve().parent
OUT = HERE / "results" / "hybrid.md"
KNUDSEN = (0.2, 0.1, 0.05)
#: the hybrid's columns: (rotation, knudsen); the locked one only for rough rows
COLUMNS = tuple(("relaxing", kn) for kn in KNUDSEN) + (("locked", 0.1),)
REPLICAS = 8
SEED = 20261222
DEFAULT_ROWS = ((0.9, 0.5), (0.8, -1.0))


def _model_table():
    spec = importlib.util.spec_from_file_location("model_table", HERE / "model_table.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


class _Profiles:
    """The hybrid's profiles as model_table's distances read a solution."""

    def __init__(self, h):
        self.h, self.u, self.T_rot, self._Tt = h.h, h.u, h.T_rot, h.T_tr

    def theta(self, k):
        return np.asarray(self.T_rot[k]) / np.asarray(self._Tt[k])


def _theta_median(h, T_tr, T_rot, dh, head, h_min):
    """Mass-weighted median of T_rot/T_tr over h_min < h < head."""
    h, T_tr, T_rot, dh = (np.asarray(a, float) for a in (h, T_tr, T_rot, dh))
    m = (h > h_min) & (h < head) & (T_tr > 0)
    th, w = T_rot[m] / T_tr[m], dh[m]
    o = np.argsort(th)
    c = np.cumsum(w[o])
    return float(th[o][np.searchsorted(c, 0.5 * c[-1])])


def hybrid_row(mt, e, beta, seed_index, replicas):
    """model_table's row (particles and models) and the hybrid's columns."""
    R = {r[0:2]: r[2] for r in mt.ROWS}[(e, beta)]
    c = expwave.coefficients(e, beta)
    times = tuple((tau - 1.0) / float(c.delta) for tau in mt.TAUS)
    got = mt._particles(e, beta, R, mt.SEED + seed_index, times)
    part = got[1]
    run_particles, mt._particles = mt._particles, lambda *a: got   # one DSMC run
    try:
        base = mt.row(e, beta, R, mt.SEED + seed_index)
    finally:
        mt._particles = run_particles
    k = len(times) - 1
    head = float(expwave.wave_head(times[k], float(c.delta)))
    t0 = time.process_time()
    expwave.simulate(c, list(times), cells=mt.CELLS, transport="navier-stokes")
    base["ns_cpu"] = time.process_time() - t0
    base["dsmc_cpu"] = base["cpu"] / R
    base["hybrid"] = {}
    for j, (rot, kn) in enumerate(COLUMNS):
        if rot == "locked" and beta == -1.0:
            continue
        h = expwave.hybrid(e, beta, t=list(times), knudsen=kn, rotation=rot,
                           replicas=replicas, seed=SEED + 10 * seed_index + j)
        ke, kerr = np.asarray(h.kinetic), np.asarray(h.kinetic_err)
        ratio = ke / base["ke"]
        rerr = ratio * np.hypot(kerr / ke, base["ke_err"] / base["ke"])
        prof = _Profiles(h)
        col = dict(h=h, ratio=ratio, ratio_err=rerr, hm=float(h.h_m[k]),
                   hm_err=float(h.h_m_err[k]), l1u=mt.l1_u(prof, part, k, head),
                   cpu=h.seconds / replicas, budget=h.budget)
        if beta > -1.0:
            col["l1theta"] = mt.l1_theta(prof, part, k, head, float(c.theta))
            col["l1theta_in"] = mt.l1_theta(prof, part, k, head, float(c.theta), mt.H_INSIDE)
            dh = np.diff(np.concatenate([[0.0], 0.5 * (h.h[k][1:] + h.h[k][:-1]), [h.h[k][-1]]]))
            col["theta_med"] = _theta_median(h.h[k], h.T_tr[k], h.T_rot[k], dh, head, 1.0)
        base["hybrid"][(rot, kn)] = col
    if beta > -1.0:
        base["theta_med_particles"] = _theta_median(
            part.h, part.T_tr[k], part.T_rot[k], np.broadcast_to(part.dh, np.shape(part.u))[k],
            head, 1.0)
    return base


def _pm(v, err, d=3):
    return f"{v:.{d}f} ± {err:.{d}f}"


def markdown(rows, replicas, seconds):
    lines = ["## The hybrid against the particles and Navier-Stokes alone",
             "",
             "| e | beta | column | KE/particles, tau = 10 | tau = 100 | h_m (particles) | "
             "L1 u(h) | L1 T_rot/T_tr(h) | h > 1 | CPU s per replica |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        e, b = r["e"], r["beta"]
        hmp = f"{r['hm']:.2f} ± {r['hm_err']:.2f}"
        lines.append(f"| {e:g} | {b:g} | particles (dsmc, {r['replicas']} replicas) | 1 | 1 | "
                     f"{hmp} | - | - | - | {r['dsmc_cpu']:.3f} |")
        for key in (("navier-stokes", "locked"), ("navier-stokes", "relaxing")):
            m = r["models"][key]
            cpu = f"{r['ns_cpu']:.3f}" if key[1] == "locked" else "-"
            th = (f"{m['l1theta'][0]:.3f}", f"{m['l1theta_in'][0]:.3f}") if "l1theta" in m \
                else ("-", "-")
            lines.append(f"| {e:g} | {b:g} | {key[0]}/{key[1]} | "
                         f"{_pm(m['ratio'][0], m['ratio_err'][0])} | "
                         f"{_pm(m['ratio'][1], m['ratio_err'][1])} | {m['hm']:.2f} | "
                         f"{m['l1u'][0]:.3f} | {th[0]} | {th[1]} | {cpu} |")
        for (rot, kn), col in r["hybrid"].items():
            th = (_pm(*col["l1theta"]), _pm(*col["l1theta_in"])) if "l1theta" in col \
                else ("-", "-")
            lines.append(f"| {e:g} | {b:g} | hybrid {rot}, Kn_I = {kn:g} (h_I = "
                         f"{col['h'].h_I:.2f}, {col['h'].particles} particles) | "
                         f"{_pm(col['ratio'][0], col['ratio_err'][0])} | "
                         f"{_pm(col['ratio'][1], col['ratio_err'][1])} | "
                         f"{col['hm']:.2f} ± {col['hm_err']:.2f} | {_pm(*col['l1u'])} | "
                         f"{th[0]} | {th[1]} | {col['cpu']:.3f} |")
    lines += ["", "Median of T_rot/T_tr over the disturbed mass h > 1 at tau = 100 "
              "(mass-weighted):", ""]
    for r in rows:
        if "theta_med_particles" in r:
            hy = ", ".join(f"{rot} Kn_I = {kn:g}: {col['theta_med']:.3f}"
                           for (rot, kn), col in r["hybrid"].items())
            lines.append(f"- ({r['e']:g}, {r['beta']:g}): particles "
                         f"{r['theta_med_particles']:.3f}, theta_0 {r['theta0']:.3f}; "
                         f"hybrid {hy}")
    worst = max(col["budget"] for r in rows for col in r["hybrid"].values())
    lines += ["", f"Hybrid: navier-stokes, {replicas} replicas per "
              f"column (seed {SEED} + 10 row + column), default particles "
              f"(2000 per unit of h) and cells (400, uniform). Interface budget "
              f"(H6), (H7): largest relative error {worst:.1e}. Particles and the "
              "Navier-Stokes columns: benchmarks/model_table.py's runs (the same "
              "replicas and seeds). CPU: the hybrid's per replica (its C run), "
              "the solver's run at 400 cells, the DSMC's per replica. "
              f"{seconds:.0f} s of CPU in all.", ""]
    return "\n".join(lines)


def main(argv):
    mt = _model_table()
    rows_arg = DEFAULT_ROWS
    if "--rows" in argv:
        i = argv.index("--rows") + 1
        rows_arg = []
        while i < len(argv) and not argv[i].startswith("--"):
            e, b = argv[i].split(",")
            rows_arg.append((float(e), float(b)))
            i += 1
    replicas = int(argv[argv.index("--replicas") + 1]) if "--replicas" in argv else REPLICAS
    out = pathlib.Path(argv[argv.index("--out") + 1]) if "--out" in argv else OUT
    index = {r[0:2]: i for i, r in enumerate(mt.ROWS)}
    t0 = time.process_time()
    rows = [hybrid_row(mt, e, b, index[(e, b)], replicas) for e, b in rows_arg]
    md = markdown(rows, replicas, time.process_time() - t0)
    print(md)
    out.write_text(md)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
