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

from .. import analytic as an
from . import style
from ..coefficients import coefficients
from ..tables import terminal
from ..dsmc import MEAN_FREE_PATH, a2_sonine, dsmc, dsmc_homogeneous
from ..solver import simulate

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
                   scenes=None, with_captions: bool = False):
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
    with_captions : bool
        Return ``(markdown, captions)``, captions a {file name: caption}
        dict of the figures written, instead of the markdown alone.
    """
    if budget not in ("report", "verify"):
        raise ValueError(f"budget must be 'report' or 'verify', got {budget!r}")
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if scenes is None:
        scenes = SCENES_REPORT if budget == "report" else SCENES_VERIFY
    t_start = time.perf_counter()
    results = _run(scenes, seed, progress)
    captions = {}
    for name, fig, caption in _figures(results):
        style.save(fig, str(out / name), dpi=110)
        captions[name] = caption
    md = _table(results, time.perf_counter() - t_start, budget)
    if budget == "verify":
        here = pathlib.Path(__file__).resolve().parents[2] / "benchmarks" / "results"
        if here.is_dir():
            (here / "particles_verify.md").write_text(md)
    return (md, captions) if with_captions else md


def _run(scenes, seed, progress=None) -> list:
    """The DSMC, model and composite numbers of every scene (a list of dicts)."""
    say = progress or (lambda msg: None)
    results = []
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
        # the stated-error table of E_inf (docs/terminal.md), delta = 1 units
        E_1 = float(terminal(g).E_inf)
        E_model = E_1 / d
        E_model_p = E_1 / dprime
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
        res.update(_dense_curves(g, d, dprime, taus))
        results.append(res)
        say(f"dsmc: e={e} beta={beta} tau_max={taus[-1]:g} replicas={replicas} "
            f"particles={s.params['particles']} collisions={res['collisions']:.3g} ({dt_dsmc:.1f} s)")
    return results


#: points of the dense model and composite curves of particles_energy.png
DENSE_POINTS = 48


def _dense_curves(g, d, dprime, taus) -> dict:
    """The model (8) at delta and at delta' and the composite KE on a dense
    grid of tau (closure delta) from 1.1 to the last DSMC time, so that the
    figure draws curves, not straight joins of the DSMC's output times."""
    tau = np.unique(np.concatenate([np.geomspace(1.1, taus[-1], DENSE_POINTS), taus]))
    t = (tau - 1.0) / d
    return {"tau_dense": tau, "KE_model_dense": simulate(g, d, t).kinetic,
            "KE_model_p_dense": simulate(g, dprime, t).kinetic,
            "KE_comp_dense": np.asarray(an.composite_energy(t, g, d), dtype=float)}


def main(argv=None):
    """``python -m expwave.report.particles [--budget report|verify] [--out DIR]``"""
    import argparse
    p = argparse.ArgumentParser(prog="python -m expwave.report.particles",
                                description="DSMC against the model (8) and the composite formula")
    p.add_argument("--budget", choices=("report", "verify"), default="report")
    p.add_argument("--out", default="report")
    p.add_argument("--seed", type=int, default=20261215)
    a = p.parse_args(argv)
    print(particle_study(a.out, budget=a.budget, seed=a.seed,
                         progress=lambda msg: print(msg, flush=True)))
    return 0



def _rotation_ratios(r):
    """T_rot/T_tr inside the wave (h < H) at the last output: the ratio of
    the two energies, sum T_rot dh / sum T_tr dh (weighted by the
    translational energy, so dominated by the hot free-molecular front),
    and the median over the mass of the bins' local ratio."""
    s = r["sol"]
    inside = s.h < math.log(r["taus"][-1]) / r["delta"]
    dh, T_tr, T_rot = s.dh[inside], s.T_tr[-1][inside], s.T_rot[-1][inside]
    energy = float(np.sum(T_rot * dh) / np.sum(T_tr * dh))
    ratio = T_rot / T_tr
    order = np.argsort(ratio)
    mass = np.cumsum(dh[order]) / np.sum(dh)
    return energy, float(ratio[order][np.searchsorted(mass, 0.5)])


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
                     "sum T_rot dh / sum T_tr dh in the wave (h < H, tau_max) | "
                     "median of T_rot/T_tr over the mass in the wave |")
        lines.append("| --- | --- | --- | --- | --- | --- |")
        for r in rough:
            energy, median = _rotation_ratios(r)
            lines.append(f"| {r['e']:g} | {r['beta']:g} | {r['theta0']:.4f} | {r['theta_hcs']:.4f} | "
                         f"{energy:.4f} | {median:.4f} |")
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


def _scene_label(r) -> str:
    return f"e = {r['e']:g}, beta = {r['beta']:g}"


def _delta_prime_handle():
    from matplotlib.lines import Line2D
    st = style.method_style("model")
    return Line2D([], [], color="0.35", ls=DPRIME_LS, lw=st["lw"])


#: line style of the model (8) run at the DSMC's own cooling rate delta'
DPRIME_LS = "--"
DPRIME_NAME = "model (8) at the DSMC's delta'"
TAU_LABEL = r"$\tau = 1 + \delta t$ (dimensionless)"
TAU_MARKERS = ("o", "s", "^", "D", "v")


def _segment(ax, x, y, method, color, ls=None):
    """A short horizontal segment at y around x (log x axis): a single value."""
    kw = {} if ls is None else {"ls": ls}
    style.line(ax, [x / 1.15, x * 1.15], [y, y], method, color=color, **kw)


def _figures(results) -> list:
    """The four figures as (file name, Figure, caption); colour per scene."""
    for i, r in enumerate(results):
        r["color"] = style.series(i)
    colors = {_scene_label(r): r["color"] for r in results}
    figs = [("particles_energy.png",) + _fig_energy(results, colors),
            ("particles_terminal.png",) + _fig_terminal(results, colors)]
    smooth = [r for r in results if r["beta"] == -1.0]
    if smooth:
        figs.append(("particles_velocity.png",) + _fig_velocity(smooth))
    rough = [r for r in results if r["beta"] != -1.0]
    if rough:
        figs.append(("particles_rotation.png",) + _fig_rotation(rough))
    return figs


def _energy_panels(a, b, r):
    """KE against tau (a) and the deviation from the model (8) in % (b) of
    one scene: dense model and composite curves, DSMC markers with error
    bars (visible in (b), where one standard error is a few per cent)."""
    tau, col = r["tau_dense"], r["color"]
    style.line(a, tau, r["KE_model_dense"], "model", color=col)
    style.line(a, tau, r["KE_model_p_dense"], "model", color=col, ls=DPRIME_LS)
    style.line(a, tau, r["KE_comp_dense"], "composite", color=col)
    a.axhline(r["E_model"], color=col, **dict(style.method_style("bound"), lw=0.8))
    style.particles(a, r["taus"], r["KE"], r["KE_err"], color=col, zorder=3)
    a.set_ylabel("KE " + style.ENERGY_LABEL)
    a.set_title(_scene_label(r) + f", Kn = {r['kn']:.3f}", fontsize=9)
    ref = np.interp(np.log(r["taus"]), np.log(tau), r["KE_model_dense"])
    b.axhline(0.0, color=col, **style.method_style("model"))
    style.line(b, tau, 100 * (r["KE_model_p_dense"] / r["KE_model_dense"] - 1.0), "model",
               color=col, ls=DPRIME_LS)
    style.particles(b, r["taus"], 100 * (r["KE"] / ref - 1.0), 100 * r["KE_err"] / ref,
                    color=col, zorder=3)
    b.set_ylabel("KE / KE of (8) - 1 (%)")
    for p in (a, b):
        p.set_xscale("log")
        p.set_xlim(tau[0], tau[-1] * 1.2)
        p.set_xlabel(TAU_LABEL)


def _fig_energy(results, colors):
    from matplotlib.lines import Line2D
    n = len(results)
    cols = min(3, n)
    groups = int(math.ceil(n / cols))
    fig, axes = style.figure(ncols=cols, nrows=2 * groups, width=4.2, height=2.9)
    top = [axes[2 * (i // cols), i % cols] for i in range(n)]
    low = [axes[2 * (i // cols) + 1, i % cols] for i in range(n)]
    for a, b, r in zip(top, low, results):
        _energy_panels(a, b, r)
    for k in range(n, groups * cols):
        axes[2 * (k // cols), k % cols].axis("off")
        axes[2 * (k // cols) + 1, k % cols].axis("off")
    style.panel_letters([p for pair in zip(top, low) for p in pair])
    style.legend(fig, colors=colors, methods=("particles", "model"),
                 extra=[(_delta_prime_handle(), DPRIME_NAME),
                        (Line2D([], [], color="0.35", ls=":", lw=2.0), "composite formula"),
                        (Line2D([], [], color="0.35", ls="-.", lw=0.8),
                         "E_inf of the model (8)")],
                 loc="outside lower center", ncol=4)
    worst = max(results, key=lambda r: abs(r["KE"][-1] / r["KE_model"][-1] - 1.0))
    dev = [100 * (r["KE"][-1] / r["KE_model"][-1] - 1.0) for r in results]
    dev_err = [100 * r["KE_err"][-1] / r["KE_model"][-1] for r in results]
    within = sum(abs(d) <= 2 * e for d, e in zip(dev, dev_err))
    shift = [100 * (r["KE_model_p"][-1] / r["KE_model"][-1] - 1.0) for r in results]
    comp = [100 * (r["KE_comp"][-1] / r["KE_model"][-1] - 1.0) for r in results]
    cap = (
        "Kinetic energy of the bulk motion per unit area, KE = (1/2) int u^2 dh in "
        "m a_0^2/sigma^2, against tau = 1 + delta t, one pair of panels per scene (e, beta). Markers with "
        "error bars: DSMC (replica mean, one standard error); solid: the model (8) with the "
        "closure's delta; dashed: the model (8) with the cooling rate delta' measured in the "
        "DSMC's homogeneous cooling state; dotted: the composite formula; dash-dot: E_inf of the "
        "model; the curves are dense in tau, the DSMC markers are at its output times "
        f"({', '.join(f'{t:g}' for t in results[0]['taus'])}). The panel below each scene "
        "shows the deviation from the model (8) at delta in per cent, where the error bars "
        f"are visible. At tau = {results[-1]['taus'][-1]:g} "
        f"the DSMC differs from the model (8) by {min(dev):+.1f} % to {max(dev):+.1f} % "
        f"(largest at e = {worst['e']:g}, beta = {worst['beta']:g}); {within} of {len(results)} "
        "scenes agree within two standard errors. Running the model at delta' moves it by "
        f"{min(shift):+.2f} % to {max(shift):+.2f} %, and the composite formula lies "
        f"{min(comp):+.1f} % to {max(comp):+.1f} % from the model.")
    return fig, cap


def _fig_terminal(results, colors):
    fig, axes = style.figure(ncols=2, width=4.8, height=3.8)
    a1, a2 = axes[0, 0], axes[0, 1]
    kn = np.array([r["kn"] for r in results])
    span = np.array([kn.min() / 1.6, kn.max() * 1.6])
    style.line(a1, span, [1.0, 1.0], "model", color="0.35", lw=1.0)
    style.line(a2, span, MEAN_FREE_PATH / span, "model", color="0.35", lw=1.0)
    for r in results:
        col = r["color"]
        _segment(a1, r["kn"], r["E_comp"] / r["E_model"], "composite", col)
        _segment(a1, r["kn"], r["delta"] / r["dprime"], "model", col, ls=DPRIME_LS)
        style.particles(a1, r["kn"], r["E_dsmc"] / r["E_model"],
                        r["E_dsmc_err"] / r["E_model"], color=col, zorder=3)
        _segment(a2, r["kn"], r["hm_comp"], "composite", col)
        style.particles(a2, r["kn"], r["hm_dsmc"], r["hm_dsmc_err"], color=col, zorder=3)
    ticks = [v for v in (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0)
             if span[0] <= v <= span[1]]
    for a in (a1, a2):
        a.set_xscale("log")
        a.set_xticks(ticks, [f"{v:g}" for v in ticks])
        a.set_xticks([], minor=True)
        a.set_xlabel(r"Knudsen number Kn = 0.225 / $h_m$(model) (dimensionless)")
    a1.set_yscale("log")
    a2.set_yscale("log")
    a1.set_ylabel(r"$E_\infty$ / $E_\infty$ of the model (8) (dimensionless)")
    a2.set_ylabel(r"$h_m = M_\infty^2/(2E_\infty)$ (monolayers)")
    style.panel_letters(axes)
    style.legend(fig, colors=colors, methods=("particles", "model"),
                 extra=[(_delta_prime_handle(), DPRIME_NAME + " (a)"),
                        (style.line(a1, [], [], "composite", color="0.35"),
                         "composite formula")],
                 loc="outside lower center", ncol=4)
    ratio = [r["E_dsmc"] / r["E_model"] for r in results]
    pull = [(r["E_dsmc"] - r["E_model"]) / r["E_dsmc_err"] for r in results]
    hm = [(r["hm_dsmc"] / r["hm_model"] - 1.0) * 100 for r in results]
    cap = (
        "Terminal quantities against the Knudsen number Kn = 0.225/h_m(model), one colour per "
        "scene. (a) The terminal kinetic energy E_inf of the DSMC (markers, one standard error; "
        "the DSMC's KE at the last output plus the model's remaining gain, half of that gain "
        "added to the error) over that of the model (8) (solid line at 1); short dashed segments: "
        "the model run at the DSMC's delta' (ratio delta/delta'); dotted segments: the composite "
        f"formula. The DSMC ratio runs from {min(ratio):.3f} to {max(ratio):.3f}, "
        f"{min(pull):+.1f} to {max(pull):+.1f} standard errors from the model. (b) h_m = "
        "M_inf^2/(2 E_inf), (56), in monolayers; the solid line is the model's h_m = 0.225/Kn "
        f"(the definition of Kn). The DSMC's h_m is {min(hm):+.1f} % to {max(hm):+.1f} % off "
        "the model's.")
    return fig, cap


def _fig_velocity(smooth):
    fig, axes = style.figure(width=6.4, height=4.2)
    a = axes[0, 0]
    colors, dev = {}, []
    for r in smooth:
        s, m, k, col = r["sol"], r["model_sol"], -1, r["color"]
        x = r["delta"] * s.h
        keep = x < 2.0
        style.line(a, r["delta"] * m.h[k], m.u[k], "model", color=col, lw=1.2)
        uc = an.velocity(s.t[k], s.h[keep], r["gamma"], r["delta"])
        style.line(a, x[keep], uc, "composite", color=col, lw=1.4)
        uerr = s.u_err[k][keep]
        style.particles(a, x[keep], s.u[k][keep],
                        uerr if np.all(np.isfinite(uerr)) else None, color=col,
                        ms=2.5, elinewidth=0.5, capsize=0, zorder=3)
        colors[_scene_label(r)] = col
        um = np.interp(s.h[keep], m.h[k], m.u[k])
        gap = np.abs(s.u[k][keep] - um)
        j = int(np.argmax(gap))
        dev.append((float(gap[j]), float(x[keep][j])))
    a.set_xlim(0, 2.0)
    a.set_xlabel(r"$x = \delta h$ (dimensionless; h in monolayers)")
    a.set_ylabel(r"velocity u (units of $a_0$)")
    a.set_title(f"tau = {smooth[0]['taus'][-1]:g}", fontsize=9)
    style.legend(a, colors=colors, methods=("particles", "model", "composite"))
    cap = (
        f"Velocity profiles u (in a_0) at tau = {smooth[0]['taus'][-1]:g} against x = delta h for "
        "the smooth-sphere scenes, one colour per scene: DSMC bins (markers, one standard error "
        "over replicas), the model (8) (solid) and the composite formula (dotted), for x < 2. "
        "The largest gap between the DSMC bins and the model over x < 2 is "
        + ", ".join(f"{d:.3f} a_0 at x = {xd:.2f} for e = {r['e']:g}"
                    for (d, xd), r in zip(dev, smooth)) + " (x = 0 is the vacuum side). In x and "
        "tau the model and the composite formula depend on gamma alone, so their curves for "
        "scenes of the same gamma lie on top of each other.")
    return fig, cap


def _fig_rotation(rough):
    from matplotlib.lines import Line2D
    fig, axes = style.figure(width=6.4, height=4.2)
    a = axes[0, 0]
    colors, extra, means = {}, [], []
    nt = max(len(r["sol"].t) for r in rough)
    for r in rough:
        s, col = r["sol"], r["color"]
        x = r["delta"] * s.h
        width = max(0.05, 8 * float(s.dh[0]) * r["delta"])
        for k in range(1, len(s.t)):
            # energy ratio over coarse bins of 8 fine bins (at least 0.05 in x)
            edges = np.arange(0.0, 1.3 * math.log(r["taus"][k]) + 0.5, width)
            idx = np.digitize(x, edges)
            xc, ratio = [], []
            for b in np.unique(idx):
                sel = idx == b
                if b == 0 or b >= len(edges) or np.count_nonzero(sel) < 4:
                    continue
                xc.append(float(np.mean(x[sel])))
                ratio.append(float(np.sum((s.T_rot[k] * s.dh)[sel]) / np.sum((s.T_tr[k] * s.dh)[sel])))
            style.particles(a, xc, ratio, None, color=col, ms=3.0,
                            marker=TAU_MARKERS[(k - 1) % len(TAU_MARKERS)], mfc="none")
            if k == len(s.t) - 1 and ratio:
                means.append((r, float(np.median(ratio))))
        style.line(a, [0.0, x.max() if x.size else 1.0], [r["theta0"]] * 2, "model", color=col,
                   lw=1.2)
        colors[_scene_label(r)] = col
    taus = rough[0]["taus"]
    for k in range(1, nt):
        extra.append((Line2D([], [], color="0.35", ls="none", mfc="none",
                             marker=TAU_MARKERS[(k - 1) % len(TAU_MARKERS)], ms=4),
                      f"DSMC at tau = {taus[k]:g}" if k < len(taus) else f"DSMC, output {k}"))
    xmax = max(1.3 * math.log(r["taus"][-1]) + 0.5 for r in rough)
    a.set_xlim(0.0, xmax)
    a.set_xlabel(r"$x = \delta h$ (dimensionless; h in monolayers)")
    a.set_ylabel(r"$T_{rot}/T_{tr}$, ratio of bin sums (dimensionless)")
    a.set_title("rough spheres across the wave", fontsize=9)
    style.legend(a, colors=colors, extra=[(Line2D([], [], color="0.35", lw=1.2),
                                          "closure theta_0 (assumed by the model (8))")] + extra)
    cap = (
        "Ratio of rotational to translational temperature T_rot/T_tr across the wave for the "
        "rough-sphere scenes (one colour per scene), summed over groups of 8 DSMC bins (at least "
        "0.05 in x = delta h), at the output times (marker shape); no error bars (ratio of "
        "replica means). The solid line is the closure's theta_0, which the model (8) takes as "
        "fixed. Median of the ratio at the last output against theta_0: "
        + "; ".join(f"beta = {r['beta']:g}: {m:.4f} against {r['theta0']:.4f} "
                    f"({100 * (m / r['theta0'] - 1):+.1f} %)" for r, m in means) + ".")
    return fig, cap


if __name__ == "__main__":
    raise SystemExit(main())
