"""Molecular dynamics in the report: KE, h_m and the clustering against phi0.

:func:`md_answer` runs the event-driven molecular dynamics of the column
(:func:`expwave.md`, docs/md.md) at initial solid fractions ``PHIS`` for one
closure, beside the dilute DSMC (:func:`expwave.dsmc`, which in the units of
(7) does not depend on phi0), the dilute model (8) and the dense one
(``simulate(..., solid_fraction=phi0, e=e)``, the Enskog half space of
docs/solver.md): the kinetic energy KE and the escaping mass h_m = M^2/(2 E)
at ``TAU``, the colliding pairs' ``pair_normal`` (1 under molecular chaos)
over the last output interval and the clustering index (each slab of mass
cut into 2 x 2 columns of the cross-section) at tau/2 and tau.  The report's version is small, to
stay within about 5 s of CPU: columns of width ``WIDTH`` sigma (36 spheres
per unit of h), ``REPLICAS`` replicas per phi0, tau = ``TAU``; errors are
standard errors over replicas and are stated with every number.  The long
version (width 10, 8 replicas, tau = 10) is ``benchmarks/bench_md.py
--answer`` (docs/md.md, "The answer").  ``python -m expwave.report.md``
prints the table.
"""
from __future__ import annotations

import argparse
import os
import time
from typing import Optional, Sequence

import numpy as np

from ..coefficients import coefficients
from ..dense import g0
from ..dsmc import dsmc
from ..md import _h_m, md
from ..solver import simulate
from . import style
from .analyses import read_shipped

__all__ = ["md_answer", "format_table", "md_figure", "PHIS", "WIDTH", "REPLICAS", "TAU",
           "SEED", "PROFILES", "shipped_profiles", "md_profiles_figure", "md_profiles_caption"]

#: Initial solid fractions, column width (sigma), replicas, tau and seed of
#: the report's runs.
PHIS = (0.01, 0.05, 0.1, 0.2, 0.3)
WIDTH = 6.0
REPLICAS = 4
TAU = 5.0
SEED = 26


def _md_row(c, phi, t, width, replicas, seed):
    """KE, h_m, M, pair_normal and the clustering index of one phi0 at the
    last of the times t (with errors), and the CPU seconds."""
    t0 = time.process_time()
    r = md(c.e, c.beta, c.kappa, t=t, solid_fraction=phi, width=width, seed=seed,
           replicas=replicas, equilibrate=2, threads=1, cluster_cell=0.5 * width)
    h, he = r.h_m()
    den = simulate(c.gamma, c.delta, t[-1:], solid_fraction=phi, e=float(c.e))
    return dict(phi=phi, g0=float(g0(phi)), KE=float(r.kinetic[-1]),
                KE_err=float(r.kinetic_err[-1]), h_m=float(h[-1]), h_m_err=float(he[-1]),
                M=float(r.momentum[-1]), M_err=float(r.momentum_err[-1]),
                pair_normal=r.pair_normal.copy(), pair_normal_err=r.pair_normal_err.copy(),
                cluster=r.cluster_index.copy(), cluster_err=r.cluster_index_err.copy(),
                KE_dense=float(den.kinetic[0]), h_m_dense=float(den.escaped_mass[0]),
                particles=int(r.params["particles"]), seconds=time.process_time() - t0)


def md_answer(e: float = 0.9, beta: float = -1.0, kappa: float = 0.4,
              phis: Sequence[float] = PHIS, width: float = WIDTH, replicas: int = REPLICAS,
              tau: float = TAU, seed: int = SEED) -> dict:
    """The runs of the table and figure: dict with "rows" (one per phi0:
    KE, h_m, M with errors, the dense model's KE and h_m, pair_normal and
    the clustering index at the output times with errors, spheres, CPU
    seconds), "dsmc" (KE, h_m and errors of the dilute DSMC), "model" (the
    dilute model's KE and h_m), the output times "t" and "tau" (tau/2 and
    tau), and the settings."""
    c = coefficients(e, beta, kappa)
    tau_k = np.array([0.5 * (1.0 + tau), tau])       # the clustering's two times
    t = list((tau_k - 1.0) / float(c.delta))
    t0 = time.process_time()
    d = dsmc(c.e, c.beta, c.kappa, t=t[-1:], seed=seed, replicas=replicas, threads=1)
    hd, hde = _h_m(d.samples)
    dil = simulate(c.gamma, c.delta, t[-1:])
    dsmc_s = time.process_time() - t0
    rows = [_md_row(c, phi, t, width, replicas, seed) for phi in phis]
    return dict(rows=rows, t=np.array(t), tau=tau_k, e=e, beta=beta, kappa=kappa, width=width,
                replicas=replicas,
                dsmc=dict(KE=float(d.kinetic[0]), KE_err=float(d.kinetic_err[0]),
                          h_m=float(hd[0]), h_m_err=float(hde[0]), seconds=dsmc_s),
                model=dict(KE=float(dil.kinetic[0]), h_m=float(dil.escaped_mass[0])))


def format_table(res: dict) -> str:
    """The Markdown table of :func:`md_answer`'s rows."""
    d, m, tau = res["dsmc"], res["model"], res["tau"]
    out = [f"| phi0 | g_0 | KE MD | KE dense model | h_m MD | h_m dense model "
           f"| pair_normal to tau = {tau[-1]:g} | clustering at tau = {tau[0]:g} "
           f"| at tau = {tau[-1]:g} | spheres | CPU s |",
           "| ---: | ---: | --- | ---: | --- | ---: | --- | --- | --- | ---: | ---: |"]
    for r in res["rows"]:
        out.append(f"| {r['phi']:g} | {r['g0']:.3f} | {r['KE']:.3f} +- {r['KE_err']:.3f} "
                   f"| {r['KE_dense']:.3f} | {r['h_m']:.2f} +- {r['h_m_err']:.2f} "
                   f"| {r['h_m_dense']:.2f} "
                   f"| {r['pair_normal'][-1]:.3f} +- {r['pair_normal_err'][-1]:.3f} "
                   f"| {r['cluster'][0]:.3f} +- {r['cluster_err'][0]:.3f} "
                   f"| {r['cluster'][-1]:.3f} +- {r['cluster_err'][-1]:.3f} "
                   f"| {r['particles']} | {r['seconds']:.1f} |")
    out.append(f"\nDilute DSMC: KE {d['KE']:.3f} +- {d['KE_err']:.3f}, h_m {d['h_m']:.2f} +- "
               f"{d['h_m_err']:.2f}; dilute model (8): KE {m['KE']:.3f}, h_m {m['h_m']:.2f}.")
    return "\n".join(out)


def md_figure(path: Optional[str] = None, res: Optional[dict] = None, **kw):
    """(a) KE and (b) h_m at tau against phi0: MD with error bars, the
    dense model (solid), the dilute DSMC (grey band, one error either
    side) and the dilute model (dashed); (c) the clustering index at tau/2
    and tau and pair_normal over the last interval.  ``res``: that of
    :func:`md_answer` (run with ``kw`` if None).  Returns (fig, res)."""
    res = md_answer(**kw) if res is None else res
    rows = res["rows"]
    phi = np.array([r["phi"] for r in rows])
    fig, ax = style.figure(ncols=3, width=4.2, height=3.6)
    labels = (r"kinetic energy at $\tau$ " + style.ENERGY_LABEL, r"escaping mass $h_m$ (monolayers)")
    for i, (q, label) in enumerate(zip(("KE", "h_m"), labels)):
        a = ax[0, i]
        style.particles(a, phi, [r[q] for r in rows], [r[q + "_err"] for r in rows],
                        color=style.series(0))
        style.line(a, phi, [r[q + "_dense"] for r in rows], "model", color=style.series(0))
        dv, de = res["dsmc"][q], res["dsmc"][q + "_err"]
        a.axhspan(dv - de, dv + de, color="0.8", lw=0)
        a.axhline(res["model"][q], color="0.35", **style.method_style("classical"))
        a.set_xlabel(r"initial solid fraction $\phi_0$")
        a.set_ylabel(label)
    a = ax[0, 2]
    for k, tau in enumerate(res["tau"]):
        style.particles(a, phi + 0.003 * k, [r["cluster"][k] for r in rows],
                        [r["cluster_err"][k] for r in rows], color=style.series(1 + k),
                        label=rf"clustering index, $\tau$ = {tau:g}")
    style.particles(a, phi, [r["pair_normal"][-1] for r in rows],
                    [r["pair_normal_err"][-1] for r in rows], color=style.series(3),
                    marker="s", label=r"pair_normal (chaos: 1)")
    a.axhline(1.0, color="0.35", **style.method_style("bound"))
    a.set_xlabel(r"initial solid fraction $\phi_0$")
    a.set_ylabel("index, ratio")
    a.legend(fontsize=7)
    from matplotlib.patches import Patch
    style.legend(ax[0, 0], colors={"MD (markers), dense model (line)": style.series(0)},
                 methods=("particles", "model"),
                 extra=[(Patch(color="0.8"), "dilute DSMC (+- 1 error)"),
                        (_dashed(), "dilute model (8)")])
    style.panel_letters(ax)
    if path is not None:
        style.save(fig, path)
    return fig, res


def _dashed():
    from matplotlib.lines import Line2D
    return Line2D([], [], color="0.35", **style.method_style("classical"))


# ------------------------------------------------ the shipped profiles
#: The profiles at tau = 10 of md_profiles.png: MD and the Enskog DSMC at
#: equal replica counts and the dense solver, phi0 = 0.1 and 0.3, e = 0.9
#: smooth and rough, written by ``benchmarks/bench_md.py --profiles N
#: --ship`` (docs/md.md, "Profiles against the Enskog DSMC").
PROFILES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                        "data", "md_profiles.npz")
_CLOSURES = (("smooth", "e = 0.9, smooth"), ("rough", "e = 0.9, beta = 0.5"))
_PANELS = (("u", r"velocity u (units of $a_0$)"), ("rho", r"density $\rho/\rho_0$"),
           ("T_tr", r"$T_{tr}$ (units of $a_0^2$)"))


def shipped_profiles(path: str = PROFILES) -> dict:
    """The arrays of :data:`PROFILES` and its "meta" (replicas, tau, source)."""
    out, meta = read_shipped(path, "expwave.md_profiles/1")
    out["meta"] = meta
    return out


def _phis(d, closure):
    return sorted({float(k.split("_")[1]) for k in d if k.startswith(closure + "_")
                   and k.endswith("_hmax")})


def _profile_panel(a, d, key, field, color):
    """MD (markers, one error), the Enskog DSMC (band of one error either
    side) and the dense model (solid) of one field at one case."""
    h, v, e = (d[f"{key}_enskog_{x}"] for x in ("h", field, field + "_err"))
    a.fill_between(h, v - e, v + e, color=color, alpha=0.3, lw=0)
    if f"{key}_model_{field}" in d:
        style.line(a, d[f"{key}_model_h"], d[f"{key}_model_{field}"], "model", color=color,
                   lw=1.2)
    style.particles(a, d[f"{key}_md_h"], d[f"{key}_md_{field}"], d[f"{key}_md_{field}_err"],
                    color=color, ms=2.5, elinewidth=0.6, capsize=0, zorder=3)


def md_profiles_figure(path: Optional[str] = None, data: Optional[dict] = None):
    """u(h), rho(h) and T_tr(h) at tau = 10 (smooth, top) and u, rho and
    T_rot/T_tr (rough, bottom): MD, the Enskog DSMC and the dense solver
    from :data:`PROFILES` (no runs).  Returns (fig, data)."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    d = shipped_profiles() if data is None else data
    fig, ax = style.figure(ncols=3, nrows=2, width=3.6, height=2.9)
    colors = {}
    for row, (closure, title) in enumerate(_CLOSURES):
        panels = _PANELS if closure == "smooth" else _PANELS[:2] + (
            ("theta", r"$T_{rot}/T_{tr}$"),)
        for i, phi in enumerate(_phis(d, closure)):
            col = style.series(i)
            colors[rf"$\phi_0$ = {phi:g}"] = col
            for j, (field, _) in enumerate(panels):
                _profile_panel(ax[row, j], d, f"{closure}_{phi:g}", field, col)
        for j, (field, label) in enumerate(panels):
            a = ax[row, j]
            a.set_xlabel("mass coordinate h (monolayers)")
            a.set_ylabel(label)
            a.set_title(f"{title}, tau = {d['meta']['tau']:g}", fontsize=8)
            if field == "T_tr":
                a.set_yscale("log")
    style.legend(ax[0, 0], colors=colors, extra=[
        (Line2D([], [], color="0.35", ls="none", marker="o", ms=3), "MD (one standard error)"),
        (Patch(color="0.35", alpha=0.3), "Enskog DSMC (+- one error)"),
        (Line2D([], [], color="0.35", **style.method_style("model")), "dense model (solver)")])
    style.panel_letters(ax)
    if path is not None:
        style.save(fig, path)
    return fig, d


def md_profiles_caption(d: dict) -> str:
    """The caption of md_profiles.png from the shipped data it drew."""
    m = d["meta"]
    parts = []
    for closure, title in _CLOSURES:
        for phi in _phis(d, closure):
            key = f"{closure}_{phi:g}"
            u, ue, un = d[f"{key}_l1_u_enskog"]
            um, ume = d[f"{key}_l1_u_model"]
            parts.append(f"{title}, phi0 = {phi:g}: {u:.3f} +- {ue:.3f} (noise {un:.3f}) "
                         f"against the Enskog DSMC, {um:.3f} +- {ume:.3f} against the model")
    return (
        f"Profiles at tau = {m['tau']:g} against the mass coordinate h: molecular dynamics "
        "(markers, one standard error over replicas), the Enskog DSMC (band, one error either "
        "side) and the dense model (solid: the solver's Enskog half space, simulate(..., "
        "solid_fraction=phi0, e=0.9)); top smooth spheres (u, rho, T_tr on a log scale), "
        "bottom rough ones (beta = 0.5, kappa = 0.4: u, rho, T_rot/T_tr). Drawn from the "
        f"shipped file expwave/data/md_profiles.npz ({m['source']}). L1 distance of u, "
        "sum |u_MD - u| dh over h < 1.2 H(t) with its bootstrap error and the noise floor "
        "of equal expectations: " + "; ".join(parts) + ".")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--beta", type=float, default=-1.0)
    ap.add_argument("--replicas", type=int, default=REPLICAS)
    ap.add_argument("--figure", default=None, help="also write the figure here")
    args = ap.parse_args(argv)
    res = md_answer(beta=args.beta, replicas=args.replicas)
    print(format_table(res))
    if args.figure:
        md_figure(args.figure, res)
        print(args.figure)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
