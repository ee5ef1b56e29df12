"""The continuum models against the particles (docs/solver.md, section 13).

For every row (the eight closures of the make verify particle study and the
elastic gas e = 1) and every model column (transport, rotation) =
(euler, locked), (euler, relaxing), (navier-stokes, locked),
(navier-stokes, relaxing): the kinetic energy at tau = 10 and 100 over the
particles', h_m(tau = 100) = M^2/(2 KE) (the escaping mass (56) at the
finite time, for the models and the particles alike), and the L1 distances
at tau = 100 of u(h), relative to int |u| dh of the particles, and of
T_rot/T_tr(h) (rough spheres), the mean of |theta_model - theta_particles|
over the disturbed mass (and over h > 1, H_INSIDE). The elastic gas gives KE/(0.3 t) at
t = 1, 5, 10, 20. A combination the solver refuses is printed "refused".

The particles are dsmc(e, beta, t, replicas=R, seed=SEED + i) runs made
here (R of ROWS, the default density); every particle number has its
standard error (over replicas), and the L1 distances the error that the
particles' bin errors give them (bins taken as independent). The models run
at CELLS cells. Their own error in KE at tau = 10 and 100 (400 against 3200
cells) is below 1.2e-4 in every row but the Navier-Stokes columns at
e = 0.5, where it is 2.9e-3 (0.3 points of KE/particles, within that row's
2 % error; docs/solver.md, section 13).

Usage: python benchmarks/model_table.py [--quick] [--out PATH]
  (default out: benchmarks/results/model_table.md; --quick: 2 replicas,
  the first three rows, no file). The full table is about 150 s of CPU.
"""
from __future__ import annotations

import math
import pathlib
import sys
import time

import numpy as np

import expwave

#: (e, beta, replicas): the rows of issue 23's table, then the elastic gas.
#: replicas 0: the particle values are the stored make verify study's
#: (benchmarks/results/particles_verify.md: KE at tau = 10 and 100, the
#: terminal h_m), without profiles: e = 0.99 costs about 100 s of CPU per
#: replica to tau = 100 (its column and its time are 5 times those of
#: e = 0.95).
ROWS = [(0.99, -1.0, 0), (0.95, -1.0, 8), (0.9, -1.0, 16), (0.8, -1.0, 16), (0.7, -1.0, 12),
        (0.5, -1.0, 24), (0.9, 1.0, 8), (0.9, 0.5, 24)]
ELASTIC = (1.0, -1.0, 16)
STORED = pathlib.Path(__file__).resolve().parent / "results" / "particles_verify.md"
ELASTIC_T = (1.0, 5.0, 10.0, 20.0)
TAUS = (10.0, 100.0)
MODELS = (("euler", "locked"), ("euler", "relaxing"), ("navier-stokes", "locked"),
          ("navier-stokes", "relaxing"))
CELLS = 400
SEED = 20261221
OUT = pathlib.Path(__file__).resolve().parent / "results" / "model_table.md"


def model_run(c, t, transport, rotation, cells=CELLS):
    """simulate(...) of one model column, or None where the solver refuses it."""
    try:
        return expwave.simulate(c, list(t), cells=cells, transport=transport,
                                rotation=rotation)
    except ValueError as exc:
        if str(exc).startswith(("transport", "rotation")):
            return None
        raise


def _disturbed(part, k, head):
    """Bins of output k inside the disturbed mass h < H(t)."""
    h = np.asarray(part.h, dtype=float)
    h = h[k] if h.ndim == 2 else h
    return h, np.broadcast_to(np.asarray(part.dh, dtype=float), np.shape(part.u))[k], h < head


def l1_u(sol, part, k, head):
    """(int |u_model - u_particles| dh / int |u_particles| dh, its error)."""
    h, dh, m = _disturbed(part, k, head)
    up = np.asarray(part.u[k], dtype=float)
    ue = np.nan_to_num(np.asarray(part.errors["u"][k], dtype=float), nan=0.0)
    um = np.interp(h, sol.h[k], sol.u[k], right=0.0)
    norm = float(np.sum(np.abs(up[m]) * dh[m]))
    return (float(np.sum(np.abs(um[m] - up[m]) * dh[m])) / norm,
            float(np.sqrt(np.sum((ue[m] * dh[m]) ** 2))) / norm)


#: "Inside the wave" for T_rot/T_tr: h above one monolayer (4.4 mean free
#: paths from the vacuum). Nearer the vacuum the relaxing model's T_tr falls
#: to zero while its T_rot freezes, so its ratio grows without bound (1.5 at
#: h = 2.6, 10 at h = 0.17, 1e4 at the first cell, tau = 100, (0.9, 0.5)),
#: where the particles' stays near 1.5.
H_INSIDE = 1.0


def l1_theta(sol, part, k, head, theta0, h_min=0.0):
    """(mean over the disturbed mass h_min < h < H of |theta_model -
    theta_particles|, its error); theta_model = theta_0 for the locked
    models."""
    h, dh, m = _disturbed(part, k, head)
    Tt, Tr = (np.asarray(getattr(part, n)[k], dtype=float) for n in ("T_tr", "T_rot"))
    Tte, Tre = (np.nan_to_num(np.asarray(part.errors[n][k], dtype=float), nan=0.0)
                for n in ("T_tr", "T_rot"))
    m = m & (Tt > 0) & (h > h_min)
    tp = Tr[m] / Tt[m]
    te = tp * np.hypot(Tre[m] / Tr[m], Tte[m] / Tt[m])
    if sol.T_rot is None:
        tm = np.full_like(tp, theta0)
    else:
        tm = np.interp(h[m], sol.h[k], sol.theta(k))
    w = dh[m] / np.sum(dh[m])
    return float(np.sum(np.abs(tm - tp) * w)), float(np.sqrt(np.sum((te * w) ** 2)))


def particle_row(e, beta, replicas, seed, times):
    c = expwave.coefficients(e, beta)
    t0 = time.process_time()
    part = expwave.dsmc(c, t=list(times), replicas=replicas, seed=seed)
    return c, part, time.process_time() - t0


def stored(e, beta, path=STORED):
    """(KE at TAUS, their standard errors, terminal h_m, its error) of the
    stored make verify particle study."""
    ke, se, hm = {}, {}, None
    for line in pathlib.Path(path).read_text().splitlines():
        f = [x.strip() for x in line.strip().strip("|").split("|")]
        if len(f) < 5 or f[0] != f"{e:g}" or f[1] != f"{beta:g}":
            continue
        if len(f) == 8 and float(f[3]) in TAUS:
            v, err = f[4].split(" ± ")
            ke[float(f[3])], se[float(f[3])] = float(v), float(err)
        elif len(f) == 14:
            hm = tuple(float(x) for x in f[9].split(" ± "))
    return (np.array([ke[t] for t in TAUS]), np.array([se[t] for t in TAUS])) + hm


def _particles(e, beta, replicas, seed, times):
    """The particles' numbers of a row and, for a run made here, the run."""
    c = expwave.coefficients(e, beta)
    if replicas == 0:
        ke_p, ke_e, hm_p, hm_e = stored(e, beta)
        return c, None, dict(ke=ke_p, ke_err=ke_e, hm=hm_p, hm_err=hm_e, cpu=0.0,
                             collisions=0, source="stored study (terminal h_m)")
    c, part, cpu = particle_row(e, beta, replicas, seed, times)
    k = len(times) - 1
    ke_p, ke_e = np.asarray(part.kinetic, float), np.asarray(part.kinetic_err, float)
    M, Me = float(part.momentum[k]), float(part.momentum_err[k])
    hm_p = M ** 2 / (2.0 * ke_p[k])
    hm_e = hm_p * math.hypot(2.0 * Me / M, ke_e[k] / ke_p[k])
    return c, part, dict(ke=ke_p, ke_err=ke_e, hm=hm_p, hm_err=hm_e, cpu=cpu,
                         collisions=int(np.sum(part.collisions)), source="dsmc here")


def row(e, beta, replicas, seed):
    """One closure: the particles and every model column (a dict)."""
    c0 = expwave.coefficients(e, beta)
    elastic = float(c0.delta) == 0.0
    times = ELASTIC_T if elastic else tuple((tau - 1.0) / float(c0.delta) for tau in TAUS)
    c, part, pv = _particles(e, beta, replicas, seed, times)
    k = len(times) - 1
    head = float(expwave.wave_head(times[k], float(c.delta)))
    ke_p, ke_e = pv["ke"], pv["ke_err"]
    out = dict(pv, e=e, beta=beta, replicas=replicas, times=times, elastic=elastic,
               theta0=float(c.theta), models={})
    for tr, rot in MODELS:
        sol = model_run(c, times, tr, rot)
        if sol is None:
            out["models"][(tr, rot)] = None
            continue
        ke = np.asarray(sol.kinetic, float)
        mo = dict(ke=ke, ratio=ke / ke_p, ratio_err=ke / ke_p * ke_e / ke_p,
                  hm=float(np.asarray(sol.escaped_mass)[k]),
                  l1u=None if part is None else l1_u(sol, part, k, head))
        if beta > -1.0 and not elastic and part is not None:
            mo["l1theta"] = l1_theta(sol, part, k, head, float(c.theta))
            mo["l1theta_in"] = l1_theta(sol, part, k, head, float(c.theta), H_INSIDE)
        out["models"][(tr, rot)] = mo
    return out


def _pm(v, e=None, d=3):
    if v is None:
        return "-"
    if isinstance(v, tuple):
        v, e = v
    return f"{v:.{d}f} ± {e:.{d}f}"


def markdown(rows, seconds) -> str:
    cols = [f"{tr}/{rot}" for tr, rot in MODELS]
    lines = ["## KE model/particles at tau = 10 and 100, h_m(tau = 100), L1 distances at "
             "tau = 100\n",
             "| e | beta | KE particles, tau = 10 / 100 | h_m particles | model | KE/particles, "
             "tau = 10 | tau = 100 | h_m | L1 u(h) | L1 T_rot/T_tr(h) | L1 T_rot/T_tr(h), h > 1 |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in (r for r in rows if not r["elastic"]):
        head = (f"| {r['e']:g} | {r['beta']:g} | {r['ke'][0]:.4g} ± {r['ke_err'][0]:.1g} / "
                f"{r['ke'][1]:.4g} ± {r['ke_err'][1]:.1g} | {r['hm']:.3g} ± {r['hm_err']:.1g} |")
        for (key, mo), name in zip(r["models"].items(), cols):
            if mo is None:
                lines.append(f"{head} {name} |" + " refused |" * 6)
                continue
            lines.append(f"{head} {name} | {_pm(mo['ratio'][0], mo['ratio_err'][0])} | "
                         f"{_pm(mo['ratio'][1], mo['ratio_err'][1])} | {mo['hm']:.3g} | "
                         f"{_pm(mo['l1u'])} | {_pm(mo.get('l1theta'))} | "
                         f"{_pm(mo.get('l1theta_in'))} |")
    for r in (r for r in rows if r["elastic"]):
        lines += ["", "## The elastic gas, KE/(0.3 t)\n",
                  "| column | " + " | ".join(f"t = {t:g}" for t in r["times"]) + " |",
                  "| --- |" + " --- |" * len(r["times"])]
        t = np.asarray(r["times"])
        lines.append("| particles | " + " | ".join(
            _pm(v, s) for v, s in zip(r["ke"] / (0.3 * t), r["ke_err"] / (0.3 * t))) + " |")
        for (key, mo), name in zip(r["models"].items(), cols):
            vals = ["refused"] * len(t) if mo is None else [f"{v:.3f}" for v in mo["ke"] / (0.3 * t)]
            lines.append(f"| {name} | " + " | ".join(vals) + " |")
    cost = "; ".join(f"e = {r['e']:g}, beta = {r['beta']:g}: " + (
        f"{r['replicas']} replicas, {r['collisions']:.3g} collisions, {r['cpu']:.0f} s"
        if r["replicas"] else r["source"]) for r in rows)
    lines += ["", f"Particles: dsmc(e, beta, t, replicas=R, seed={SEED} + row), default density "
              f"({cost}). Models at {CELLS} cells. {seconds:.0f} s of CPU in all. Errors: "
              "standard errors over replicas (L1: from the bins' standard errors, bins taken "
              "as independent; the particles' noise also raises an L1 distance by about "
              "its error)."]
    return "\n".join(lines) + "\n"


def table(rows_spec=None, quick=False):
    spec = ROWS + [ELASTIC] if rows_spec is None else rows_spec
    if quick:
        spec = [spec[0]] + [(e, b, 2) for e, b, _ in spec[2:4]] + [(ELASTIC[0], ELASTIC[1], 2)]
    t0 = time.process_time()
    rows = [row(e, b, R, SEED + i) for i, (e, b, R) in enumerate(spec)]
    return rows, time.process_time() - t0


def main(argv):
    quick = "--quick" in argv
    out = pathlib.Path(argv[argv.index("--out") + 1]) if "--out" in argv else OUT
    rows, seconds = table(quick=quick)
    md = markdown(rows, seconds)
    print(md)
    if not quick:
        out.write_text(md)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
