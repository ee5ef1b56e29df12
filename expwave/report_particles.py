"""The particles' answer: DSMC against the model (8) and the composite formula.

:func:`particle_study` runs the DSMC of the expansion for a set of scenes,
the model (8) with the closure's delta and with the DSMC's own cooling rate
delta' (measured in the homogeneous cooling state), and the paper's composite
formula, and returns a markdown table of KE(tau), E_inf and h_m with error
bars against the Knudsen number, plus figures.  ``budget="report"`` keeps
the DSMC share of ``make report`` near a minute; ``budget="verify"`` adds
scenes and replicas (``make verify``) and writes its table to
``benchmarks/results/particles_verify.md``.

Estimates (docs/dsmc.md):

- KE(tau): replica mean of the bias-free binned kinetic energy, standard
  error over replicas.
- E_inf (DSMC): KE at the last output tau_max plus the part the model still
  gains after tau_max (its E_inf - KE(tau_max), run at delta'); half of that
  remainder is added to the error in quadrature, since the particles need
  not follow the model's late approach.
- M_inf (DSMC): the measured momentum at tau_max divided by (1 - 1/tau'),
  tau' = 1 + delta' t: the hydrodynamic identity M = (1 - 1/tau')/(gamma delta')
  with the DSMC's own rate, whose check is a column of the table.
- h_m = M_inf^2 / (2 E_inf), (56), in monolayers; Kn = 0.225 / h_m(model).
"""
from __future__ import annotations

import math
import pathlib
import time
from typing import Callable, Optional

import numpy as np

from . import analytic as an
from .analyses import Study
from .coefficients import coefficients
from .dsmc import MEAN_FREE_PATH, a2_sonine, dsmc, dsmc_homogeneous
from .solver import simulate

__all__ = ["particle_study", "SCENES_REPORT", "SCENES_VERIFY"]

#: (e, beta, tau outputs, replicas) of make report
SCENES_REPORT = [
    (0.5, -1.0, (2.0, 10.0, 100.0), 8),
    (0.7, -1.0, (2.0, 10.0, 100.0), 8),
    (0.9, -1.0, (2.0, 10.0, 100.0), 8),
    (0.9, 0.5, (2.0, 10.0, 100.0), 8),
    (0.9, 1.0, (2.0, 10.0, 100.0), 4),
]
#: the long study of make verify: more scenes and replicas, tau up to 100.
#: Beyond, the undisturbed gas of some replicas clusters: at e = 0.5 by tau of
#: a few hundred, and one of 16 replicas at e = 0.9 before tau = 1000; the
#: clusters of point particles collapse, their collision frequency sets the
#: step, and the run would stall (docs/dsmc.md; max_collisions stops it).
SCENES_VERIFY = [
    (0.5, -1.0, (2.0, 10.0, 100.0), 32),
    (0.7, -1.0, (2.0, 10.0, 100.0), 32),
    (0.8, -1.0, (2.0, 10.0, 100.0), 24),
    (0.9, -1.0, (2.0, 10.0, 100.0), 24),
    (0.95, -1.0, (2.0, 10.0, 100.0), 8),
    (0.99, -1.0, (2.0, 10.0, 100.0), 2),
    (0.9, 0.5, (2.0, 10.0, 100.0), 24),
    (0.9, 1.0, (2.0, 10.0, 100.0), 8),
]


def _own_rate(e, beta, seed, particles=50_000, replicas=2):
    """delta' and a_2 of the homogeneous cooling state (DSMC)."""
    c = coefficients(e, beta)
    if c.delta == 0:
        return 0.0, 0.0, math.nan, math.nan
    # to tau = 6 with the closure's delta; fit after tau = 2
    t_end = 5.0 / c.delta
    h = dsmc_homogeneous(e, beta, t=np.linspace(0.0, t_end, 26), particles=particles,
                         seed=seed, replicas=replicas)
    rate, err = h.cooling_rate(t_min=1.0 / c.delta)
    late = h.t >= 1.0 / c.delta
    a2 = float(np.mean(h.a2[late]))
    ratio = h.samples["T_rot"][:, late] / h.samples["T_tr"][:, late]
    return rate, err, a2, float(np.mean(ratio))


def _fmt(v, e=None, digits=3):
    if v is None or not np.isfinite(v):
        return "-"
    if e is None or not np.isfinite(e):
        return f"{v:.{digits}g}"
    return f"{v:.{digits}g} ± {e:.1g}"


def particle_study(out_dir, budget: str = "report", seed: int = 20261215,
                   progress: Optional[Callable[[str], None]] = None,
                   scenes=None) -> str:
    """Run the DSMC study, write its figures into ``out_dir``, return markdown.

    Parameters
    ----------
    out_dir : path
        Where ``particles_energy.png``, ``particles_terminal.png``,
        ``particles_velocity.png`` and ``particles_rotation.png`` go
        (created if missing).
    budget : {"report", "verify"}
        The scenes and replicas (:data:`SCENES_REPORT`, about a minute on 2
        cores, or :data:`SCENES_VERIFY`, tens of minutes).
    seed : int
        Seed of every DSMC run (scene i uses seed + i).
    progress : callable, optional
        ``progress(message)`` after each run.
    scenes : list, optional
        (e, beta, taus, replicas) tuples replacing the budget's scenes.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if budget not in ("report", "verify"):
        raise ValueError(f"budget must be 'report' or 'verify', got {budget!r}")
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if scenes is None:
        scenes = SCENES_REPORT if budget == "report" else SCENES_VERIFY
    say = progress or (lambda msg: None)
    study = Study(cells=400, terminal_cells=1600, terminal_tau=1e12)
    results = []
    t_start = time.perf_counter()
    for i, (e, beta, taus, replicas) in enumerate(scenes):
        c = coefficients(e, beta)
        g, d = float(c.gamma), float(c.delta)
        taus = np.asarray(taus, dtype=float)
        t = (taus - 1.0) / d
        t0 = time.perf_counter()
        rate, rate_err, a2, theta_hcs = _own_rate(e, beta, seed + 1000 + i)
        dprime = rate if np.isfinite(rate) else d
        s = dsmc(e, beta, t=t, seed=seed + i, replicas=replicas)
        dt_dsmc = time.perf_counter() - t0
        # the model (8): closure delta, and the DSMC's own rate delta'
        model = simulate(g, d, t)
        model_p = simulate(g, dprime, t)
        term = study.terminal(g)                    # delta = 1 units
        E_model = term.E_inf / d
        E_model_p = term.E_inf / dprime
        M_model = 1.0 / (g * d)
        hm_model = M_model ** 2 / (2 * E_model)
        esc = an.escape(g)
        E_comp, M_comp = esc.E_inf / d, esc.M_inf / d
        hm_comp = M_comp ** 2 / (2 * E_comp)
        KE_comp = np.asarray(an.composite_energy(t, g, d), dtype=float)
        # DSMC terminal estimates
        tau_p = 1.0 + dprime * t
        remainder = E_model_p - model_p.kinetic[-1]
        E_dsmc = s.kinetic[-1] + remainder
        E_dsmc_err = math.hypot(s.kinetic_err[-1], 0.5 * remainder)
        M_dsmc = s.momentum[-1] / (1.0 - 1.0 / tau_p[-1])
        M_dsmc_err = s.momentum_err[-1] / (1.0 - 1.0 / tau_p[-1])
        hm_dsmc = M_dsmc ** 2 / (2 * E_dsmc)
        hm_dsmc_err = hm_dsmc * math.hypot(2 * M_dsmc_err / M_dsmc, E_dsmc_err / E_dsmc)
        m_identity = s.momentum / ((1.0 - 1.0 / tau_p) / (g * dprime))
        m_identity_err = s.momentum_err / ((1.0 - 1.0 / tau_p) / (g * dprime))
        res = dict(e=e, beta=beta, gamma=g, delta=d, dprime=dprime, rate_err=rate_err,
                   a2=a2, a2_theory=a2_sonine(e) if beta == -1.0 else math.nan,
                   theta0=float(c.theta), theta_hcs=theta_hcs, taus=taus, replicas=replicas,
                   particles=s.params["particles"], KE=s.kinetic, KE_err=s.kinetic_err,
                   KE_model=model.kinetic, KE_model_p=model_p.kinetic, KE_comp=KE_comp,
                   E_dsmc=E_dsmc, E_dsmc_err=E_dsmc_err, E_model=E_model, E_comp=E_comp,
                   hm_dsmc=hm_dsmc, hm_dsmc_err=hm_dsmc_err, hm_model=hm_model, hm_comp=hm_comp,
                   kn=MEAN_FREE_PATH / hm_model, m_identity=m_identity,
                   m_identity_err=m_identity_err, clustering=s.clustering,
                   clustering_err=s.clustering_err, sol=s, model_sol=model,
                   seconds=dt_dsmc, collisions=int(np.sum(s.collisions)))
        results.append(res)
        say(f"dsmc: e={e} beta={beta} tau_max={taus[-1]:g} replicas={replicas} "
            f"particles={s.params['particles']} collisions={res['collisions']:.3g} ({dt_dsmc:.1f} s)")

    _figures(results, out, plt)
    md = _table(results, time.perf_counter() - t_start, budget)
    if budget == "verify":
        here = pathlib.Path(__file__).resolve().parent.parent / "benchmarks" / "results"
        if here.is_dir():
            (here / "particles_verify.md").write_text(md)
    return md


def main(argv=None):
    """``python -m expwave.report_particles [--budget report|verify] [--out DIR]``"""
    import argparse
    p = argparse.ArgumentParser(prog="python -m expwave.report_particles",
                                description="DSMC against the model (8) and the composite formula")
    p.add_argument("--budget", choices=("report", "verify"), default="report")
    p.add_argument("--out", default="report")
    p.add_argument("--seed", type=int, default=20261215)
    a = p.parse_args(argv)
    print(particle_study(a.out, budget=a.budget, seed=a.seed,
                         progress=lambda msg: print(msg, flush=True)))
    return 0



def _table(results, seconds, budget) -> str:
    lines = []
    lines.append("| e | beta | Kn | tau | KE DSMC | KE model (8) | KE model at delta' | KE composite |")
    lines.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in results:
        for k, tau in enumerate(r["taus"]):
            lines.append(f"| {r['e']:g} | {r['beta']:g} | {r['kn']:.3f} | {tau:g} | "
                         f"{_fmt(r['KE'][k], r['KE_err'][k], 4)} | {r['KE_model'][k]:.4g} | "
                         f"{r['KE_model_p'][k]:.4g} | {r['KE_comp'][k]:.4g} |")
    lines.append("")
    lines.append("| e | beta | Kn | delta | delta' / delta (DSMC) | a_2 DSMC / Sonine | "
                 "E_inf DSMC | E_inf model | E_inf composite | h_m DSMC | h_m model | "
                 "h_m composite | M / M(delta') at tau_max | clustering at tau_max |")
    lines.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in results:
        lines.append(
            f"| {r['e']:g} | {r['beta']:g} | {r['kn']:.3f} | {r['delta']:.4g} | "
            f"{_fmt(r['dprime'] / r['delta'], r['rate_err'] / r['delta'], 4)} | "
            f"{_fmt(r['a2'], None, 3)} / {_fmt(r['a2_theory'], None, 3)} | "
            f"{_fmt(r['E_dsmc'], r['E_dsmc_err'], 3)} | {r['E_model']:.4g} | {r['E_comp']:.4g} | "
            f"{_fmt(r['hm_dsmc'], r['hm_dsmc_err'], 3)} | {r['hm_model']:.3g} | {r['hm_comp']:.3g} | "
            f"{_fmt(r['m_identity'][-1], r['m_identity_err'][-1], 3)} | "
            f"{_fmt(r['clustering'][-1], r['clustering_err'][-1], 2)} |")
    lines.append("")
    rough = [r for r in results if r["beta"] != -1.0]
    if rough:
        lines.append("| e | beta | theta_0 (closure) | T_rot/T_tr, homogeneous DSMC | "
                     "T_rot/T_tr in the wave at tau_max (mass-weighted, h < H) |")
        lines.append("| --- | --- | --- | --- | --- |")
        for r in rough:
            s, k = r["sol"], -1
            H = math.log(r["taus"][-1]) / r["delta"]
            inside = s.h < H
            w = s.dh[inside] * s.T_tr[k][inside]
            ratio = np.sum(w * s.T_rot[k][inside] / s.T_tr[k][inside]) / np.sum(w)
            lines.append(f"| {r['e']:g} | {r['beta']:g} | {r['theta0']:.4f} | {r['theta_hcs']:.4f} | "
                         f"{ratio:.4f} |")
        lines.append("")
    lines.append("Findings (computed from the numbers above):")
    lines.append("")
    for r in results:
        k = len(r["taus"]) - 1
        dev = r["KE"][k] / r["KE_model"][k] - 1.0
        dev_err = r["KE_err"][k] / r["KE_model"][k]
        shift = r["KE_model_p"][k] / r["KE_model"][k] - 1.0
        lines.append(
            f"- e = {r['e']:g}, beta = {r['beta']:g} (Kn = {r['kn']:.3f}): at tau = {r['taus'][k]:g} "
            f"the particles' KE differs from the model (8) by {100 * dev:+.1f} ± {100 * dev_err:.1f} %; "
            f"the model at the DSMC's own cooling rate moves by {100 * shift:+.2f} %. "
            f"h_m = {_fmt(r['hm_dsmc'], r['hm_dsmc_err'], 3)} monolayers (model {r['hm_model']:.3g}, "
            f"composite {r['hm_comp']:.3g}).")
    lines.append("")
    cost = sum(r["seconds"] for r in results)
    coll = sum(r["collisions"] for r in results)
    lines.append(f"DSMC ({budget} budget): {len(results)} scenes, {coll:.3g} collisions, "
                 f"{cost:.0f} s wall for the particle runs, {seconds:.0f} s in all. Errors "
                 "are standard errors over replicas; E_inf (DSMC) adds half the model's "
                 "remaining gain after tau_max. Kn = 0.225/h_m(model).")
    return "\n".join(lines) + "\n"


def _figures(results, out, plt):
    # energy against tau
    n = len(results)
    cols = min(3, n)
    rows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    for ax, r in zip(axes.flat, results):
        taus = r["taus"]
        ax.errorbar(taus, r["KE"], yerr=r["KE_err"], fmt="o", color="k", label="DSMC", capsize=3)
        ax.plot(taus, r["KE_model"], "s-", color="C0", label="model (8)")
        ax.plot(taus, r["KE_model_p"], "^--", color="C2", label="model at delta'")
        ax.plot(taus, r["KE_comp"], "x:", color="C3", label="composite")
        ax.axhline(r["E_model"], color="C0", lw=0.6)
        ax.set_xscale("log")
        ax.set_xlabel("tau = 1 + delta t")
        ax.set_ylabel("KE  [m a_0^2 / sigma^2]")
        ax.set_title(f"e = {r['e']:g}, beta = {r['beta']:g}, Kn = {r['kn']:.3f}", fontsize=9)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "particles_energy.png", dpi=110)
    plt.close(fig)

    # terminal quantities against the Knudsen number
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.6, 3.8))
    for r in results:
        mk = "o" if r["beta"] == -1.0 else "s"
        lab = f"e = {r['e']:g}" + ("" if r["beta"] == -1.0 else f", beta = {r['beta']:g}")
        a1.errorbar(r["kn"], r["E_dsmc"] / r["E_model"], yerr=r["E_dsmc_err"] / r["E_model"],
                    fmt=mk, capsize=3, label=lab)
        a2.errorbar(r["kn"], r["hm_dsmc"], yerr=r["hm_dsmc_err"], fmt=mk, capsize=3, color="k")
        a2.plot(r["kn"], r["hm_model"], mk, mfc="none", color="C0")
        a2.plot(r["kn"], r["hm_comp"], "x", color="C3")
    a1.axhline(1.0, color="grey", lw=0.8)
    a1.set_xscale("log")
    a1.set_xlabel("Kn = 0.225 / h_m (model)")
    a1.set_ylabel("E_inf DSMC / E_inf model (8)")
    a1.legend(fontsize=7)
    a2.set_xscale("log")
    a2.set_yscale("log")
    a2.set_xlabel("Kn = 0.225 / h_m (model)")
    a2.set_ylabel("h_m  [monolayers]")
    a2.set_title("DSMC (filled), model (open), composite (x)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "particles_terminal.png", dpi=110)
    plt.close(fig)

    # velocity profiles at the last output, against x = delta h
    smooth = [r for r in results if r["beta"] == -1.0]
    if smooth:
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for j, r in enumerate(smooth):
            s, m, k = r["sol"], r["model_sol"], -1
            x = r["delta"] * s.h
            keep = x < 2.0
            ax.plot(x[keep], s.u[k][keep], ".", ms=3, color=f"C{j}",
                    label=f"DSMC e = {r['e']:g}")
            ax.plot(r["delta"] * m.h[k], m.u[k], "-", color=f"C{j}", lw=1)
            uc = an.velocity(s.t[k], s.h[keep], r["gamma"], r["delta"])
            ax.plot(x[keep], uc, ":", color=f"C{j}", lw=1)
        ax.set_xlim(0, 2.0)
        ax.set_xlabel("x = delta h  (h in monolayers)")
        ax.set_ylabel("u  [a_0]")
        ax.set_title(f"tau = {smooth[0]['taus'][-1]:g}: DSMC (dots), model (8) (lines), "
                     "composite (dotted)", fontsize=9)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "particles_velocity.png", dpi=110)
        plt.close(fig)

    rough = [r for r in results if r["beta"] != -1.0]
    if rough:
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for j, r in enumerate(rough):
            s = r["sol"]
            for k, ls in zip(range(1, len(s.t)), ("-", "--", "-.", ":")):
                # energy ratio over coarse bins of 8 fine bins (at least 0.05 in x)
                x = r["delta"] * s.h
                width = max(0.05, 8 * float(s.dh[0]) * r["delta"])
                edges = np.arange(0.0, 1.3 * math.log(r["taus"][k]) + 0.5, width)
                idx = np.digitize(x, edges)
                xc, ratio = [], []
                for b in np.unique(idx):
                    sel = idx == b
                    if b == 0 or b >= len(edges) or np.count_nonzero(sel) < 4:
                        continue
                    xc.append(float(np.mean(x[sel])))
                    ratio.append(float(np.sum((s.T_rot[k] * s.dh)[sel]) / np.sum((s.T_tr[k] * s.dh)[sel])))
                ax.plot(xc, ratio, ls, color=f"C{j}", lw=1,
                        label=f"beta = {r['beta']:g}, tau = {r['taus'][k]:g}")
            ax.axhline(r["theta0"], color=f"C{j}", lw=2, alpha=0.4)
        ax.set_xlabel("x = delta h")
        ax.set_ylabel("T_rot / T_tr  (sum over 8 bins)")
        ax.set_title("e = 0.9 rough spheres: DSMC across the wave; thick: closure theta_0",
                     fontsize=9)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "particles_rotation.png", dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
