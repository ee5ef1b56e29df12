"""A layer released on a floor in gravity: mass-shell trajectories.

:func:`shell_figure` runs the solver for a uniform layer of mass L on a
wall in gravity g (``simulate(..., layer=L, gravity=g)``, docs/solver.md,
"Gravity") and draws the height above the floor of several mass shells h
against t, one panel per g, with the top (the vacuum front) and the centre
of mass; the run stops at the model's collapse (the density at the floor
diverging), which the panel marks.  Particles, if given, add their centre
of mass (markers with error bars); at the shipped setting (e = 0.9
smooth, L = 10, the default shells and g) the particles of
:data:`STILL_FLOOR` (``expwave/data/still_floor_particles.npz``, written by
``benchmarks/still_floor_shells.py --ship``: ``dsmc`` to the model's
collapse, no runs here) add every shell, the top and the centre of mass
beside the model.  The style is the report's
(:mod:`expwave.report.style`).  ``python -m expwave.report.gravity
--figure shells.png`` writes it.
"""
from __future__ import annotations

import argparse
import os
import warnings
from typing import Optional, Sequence

import numpy as np

from ..coefficients import coefficients
from ..errors import DensityWarning
from ..solver import simulate
from . import style
from .analyses import read_shipped

__all__ = ["STILL_FLOOR", "shell_heights", "shell_figure", "shipped_shells"]

#: the shipped particles of the still floor (benchmarks/still_floor_shells.py)
STILL_FLOOR = os.path.join(os.path.dirname(os.path.dirname(__file__)), "data",
                           "still_floor_particles.npz")


def shipped_shells(path: str = STILL_FLOOR) -> dict:
    """The arrays of :data:`STILL_FLOOR` and its "meta" (source): per g
    (index i of ``gravity``) the times ``t_i``, the heights ``shell_j_i``
    of the shells ``shells[j]``, ``top_i`` and ``z_cm_i``, each with
    ``*_err_i``, and the model's collapse times ``collapse``."""
    out, meta = read_shipped(path, "expwave.still_floor_particles/1")
    out["meta"] = meta
    return out


def _shipped_for(e, beta, kappa, L, shells) -> Optional[dict]:
    """The shipped particles if they were run at this setting, else None."""
    d = shipped_shells()
    same = (np.allclose(d["closure"], [e, beta, kappa], rtol=0, atol=1e-12)
            and float(d["layer"]) == L and list(d["shells"]) == [float(h) for h in shells])
    return d if same else None


def _draw_shipped(ax, d, g: float, colors) -> bool:
    """The shipped particles' shells, top and centre of mass at g; False if
    the file has no run at g."""
    if g not in list(d["gravity"]):
        return False
    i = list(d["gravity"]).index(g)
    t = d[f"t_{i}"]
    series = [(f"shell_{j}", colors[j]) for j in range(len(d["shells"]))]
    for key, c in series + [("top", "k"), ("z_cm", "0.45")]:
        style.particles(ax, t, d[f"{key}_{i}"], d[f"{key}_err_{i}"], color=c, ms=3)
    return True


def shell_heights(sol, shells: Sequence[float]) -> np.ndarray:
    """Heights above the floor of the mass shells h = shells (interpolated
    between cell centres), array (len(sol.t), len(shells)), and the top and
    the centre of mass come with the Solution (``top``, ``potential``).

    The floor is at x_floor = top + front (the position of h = L at t = 0;
    X grows toward the floor)."""
    out = np.empty((len(sol.t), len(shells)))
    for k in range(len(sol.t)):
        floor = sol.top[k] + sol.front[k]
        out[k] = floor - np.interp(shells, sol.h[k], sol.X[k])
    return out


def _panel(ax, c, g: float, L: float, t_end: float, cells: int, shells, color_of):
    """One panel: the shells, the top and the centre of mass of one g."""
    t = np.linspace(t_end / 400, t_end, 400)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DensityWarning)
        sol = simulate(c, t, layer=L, gravity=g, cells=cells)
    t_c = sol.info.get("collapse", {}).get("t", np.inf)
    live = sol.t <= t_c
    y = shell_heights(sol, shells)
    for j, h in enumerate(shells):
        style.line(ax, sol.t[live], y[live, j], "model", color=color_of[j],
                   label=f"h = {h:g}")
    style.line(ax, sol.t[live], sol.top[live], "model", color="k", label="top")
    style.line(ax, sol.t[live], sol.potential[live] / (g * L), "model",
               color="0.45", label="centre of mass")
    if np.isfinite(t_c):
        ax.axvline(t_c, color="0.6", lw=0.8)
        ax.annotate(f"collapse t = {t_c:.3g}", (t_c, 0.0), xytext=(-4, 4),
                    textcoords="offset points", ha="right", fontsize=8)
    ax.set_xlabel(r"time t (units of $\ell/a_0$, $\ell = 1/(n_0 \sigma^2)$)")
    ax.set_ylabel(r"height above the floor (units of $\ell$)")
    ax.set_title(f"L = {L:g}, g = {g:g}")
    return sol


def shell_figure(path: Optional[str] = None, e: float = 0.9, L: float = 10.0,
                 gravity: Sequence[float] = (0.1, 1.0), cells: int = 100,
                 shells: Sequence[float] = (0.5, 2.0, 5.0, 8.0),
                 t_end: Optional[Sequence[float]] = None, particles=None,
                 beta: float = -1.0, kappa: float = 0.4):
    """The figure of mass-shell trajectories (one panel per g); saved to
    ``path`` if given.  ``particles``: optional dict g -> ParticleSolution
    of ``dsmc(..., layer=L, gravity=g)``, whose centre of mass is drawn as
    markers.  ``beta``, ``kappa``: the rest of the closure (default smooth
    spheres).  The shipped particles are drawn where ``particles`` is None
    and the setting is theirs.  Returns (fig, {g: Solution})."""
    c = coefficients(e, beta, kappa)
    shipped = _shipped_for(e, beta, kappa, L, shells) if particles is None else None
    if t_end is None:
        t_end = [min(1.2 * 3.0 / g + 5.0, 12.0 / g ** 0.5) for g in gravity]
    fig, ax = style.figure(ncols=len(gravity))
    colors = style.times(len(shells))
    sols = {}
    for i, g in enumerate(gravity):
        a = ax[0, i]
        sols[g] = _panel(a, c, g, L, t_end[i], cells, shells, colors)
        drawn = bool(particles) and g in particles
        if drawn:
            p = particles[g]
            style.particles(a, p.t, p.potential / (g * L), p.potential_err / (g * L),
                            color="0.45")
        elif shipped is not None:
            drawn = _draw_shipped(a, shipped, g, colors)
        style.legend(a, colors=dict({f"h = {h:g}": colors[j] for j, h in enumerate(shells)},
                                    top="k", **{"centre of mass": "0.45"}),
                     methods=("model",) + (("particles",) if drawn else ()))
    style.panel_letters(ax)
    if path is not None:
        style.save(fig, path)
    return fig, sols


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figure", default="shells.png")
    ap.add_argument("--cells", type=int, default=100)
    args = ap.parse_args(argv)
    shell_figure(args.figure, cells=args.cells)
    print(args.figure)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
