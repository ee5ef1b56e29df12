"""The vibrated layer's answer: model beside particles beside molecular
dynamics, drawn from the shipped file (no runs).

:data:`ANSWER` (``expwave/data/vibrated_answer.npz``, written by
``benchmarks/vibrated_answer.py --ship`` from the tables of
benchmarks/results/) holds, at e = 0.9 smooth, a layer of 10 monolayers,
g = 1 and Gamma = 2, 5, 10, 20 at f = 0.5 and 1, the fluidized mass and the
centre of mass of the periodic (or steady) state of each method, the
collapse or packing time of the models that do not reach one, and the
fluidized mass of the Enskog particles' layers of 10, 20 and 40
monolayers (docs/solver.md, 14.6).  :func:`vibrated_figure` draws it,
:func:`vibrated_caption` words the answer as measured.
``python -m expwave.report.vibrated --figure vibrated_answer.png``.
"""
from __future__ import annotations

import argparse
import os
from typing import Optional

import numpy as np

from .analyses import read_shipped
from . import style

__all__ = ["ANSWER", "shipped_answer", "vibrated_figure", "vibrated_caption"]

#: the shipped table of the vibrated layer's answer
ANSWER = os.path.join(os.path.dirname(os.path.dirname(__file__)), "data", "vibrated_answer.npz")

#: the methods with a periodic state: (key, legend, marker, colour index, model)
_STATES = (
    ("dsmc", "dilute DSMC (1 seed)", "s", 0, False),
    ("enskog", "Enskog DSMC, 400 (5 seeds)", "o", 1, False),
    ("enskog_1600", "Enskog DSMC, 1600 (3 seeds)", "o", 5, False),
    ("md", "MD, 1000 spheres (3 seeds)", "D", 2, False),
    ("dense_ns", "dense NS, Carnahan-Starling", "^", 3, True),
    ("dense_ns_torquato", "dense NS, Torquato", "v", 4, True),
)
#: the models' ends (collapse or packing): (key, legend, marker, colour index)
_ENDS = (
    ("euler", "dilute Euler collapses", "x", 6),
    ("dense_euler", "dense Euler packs", "+", 3),
    ("dense_ns", "dense NS (C-S) packs", "1", 3),
    ("dense_ns_torquato", "dense NS (Torquato) packs", "2", 4),
)
#: the methods with a phase-resolved count: (key, colour index)
_PHASE = (("enskog", 1), ("enskog_1600", 5), ("md", 2))
BAND = (6.0, 12.0)


def shipped_answer(path: str = ANSWER) -> dict:
    """The arrays of :data:`ANSWER` and its "meta" (source, sections)."""
    out, meta = read_shipped(path, "expwave.vibrated_answer/1")
    out["meta"] = meta
    return out


def _state_panel(a, d, q: str, i: int, ends: bool):
    """One panel: quantity q (fluid or z_cm) against Gamma at freq[i]."""
    G = d["gamma"]
    for k, (key, lab, mk, c, model) in enumerate(_STATES):
        y = d.get(f"{key}_{q}")
        if y is None:
            continue
        dx = 1.0 + 0.025 * (k - 2.5)
        err = d[f"{key}_{q}_err"][i]
        err = None if np.all(np.isnan(err)) else err
        kw = dict(mfc="none") if model else {}
        style.particles(a, G * dx, y[i], err, color=style.series(c), marker=mk, label=lab, **kw)
    if q == "fluid":
        for key, c in (("enskog", 1), ("enskog_1600", 5)):
            a.plot(G, d[f"{key}_fluid_mean"][i], ls="none", marker="o", ms=7, mfc="none",
                   color=style.series(c), alpha=0.5,
                   label="Enskog DSMC, period mean" if key == "enskog" else None)
        for k, (key, c) in enumerate(_PHASE):
            a.plot(G * (1.0 + 0.025 * (k - 1)), d[f"{key}_fluid_phase"][i], ls="none",
                   marker="*", ms=8, color=style.series(c),
                   label="phase-resolved count" if k == 0 else None)
        a.axhspan(*BAND, color="0.92", zorder=0, lw=0, label="6-12 monolayers")
    if ends:
        _mark_ends(a, d, i)
    _log_ticks(a, G)
    a.set_xlabel(r"$\Gamma = A\omega^2/g$")
    a.set_title(f"f = {d['freq'][i]:g}", fontsize=9)


def _log_ticks(a, x):
    """A log x axis with ticks at x only."""
    from matplotlib.ticker import NullLocator
    a.set_xscale("log")
    a.set_xticks(x, [f"{v:g}" for v in x])
    a.xaxis.set_minor_locator(NullLocator())


def _mark_ends(a, d, i: int):
    """The models that collapse or pack, in a strip below the panel's zero,
    labelled with the time in periods (not drawn as a value)."""
    a.set_ylim(-3.9, 13.0)
    a.set_yticks(np.arange(0, 13, 2))
    a.axhline(0.0, color="0.5", lw=0.6)
    tr = a.get_xaxis_transform()
    for k, (key, lab, mk, c) in enumerate(_ENDS):
        t = d[f"{key}_end"][i]
        ok = np.isfinite(t)
        y = 0.03 + 0.05 * k
        a.plot(d["gamma"][ok], np.full(ok.sum(), y), ls="none", marker=mk, ms=7,
               color=style.series(c), transform=tr, label=lab)
        for g, tt in zip(d["gamma"][ok], t[ok]):
            a.text(g * 1.06, y, f"{tt * d['freq'][i]:.2g}", transform=tr, fontsize=6,
                   va="center", color=style.series(c))


def _layers_panel(a, d):
    """Fluidized mass of the Enskog particles against the layer's mass."""
    L = d["layers"]
    for k, g in enumerate(d["layer_gamma"]):
        c = style.series(k)
        style.particles(a, L * (0.955 + 0.03 * k), d["layer_fluid"][:, k],
                        d["layer_fluid_err"][:, k], color=c, label=f"every output, Gamma = {g:g}")
        style.particles(a, L * (1.015 + 0.03 * k), d["layer_fluid_mean"][:, k],
                        d["layer_fluid_mean_err"][:, k], color=c, mfc="none",
                        label=f"period mean, Gamma = {g:g}")
    a.axhspan(*BAND, color="0.92", zorder=0, lw=0)
    _log_ticks(a, L)
    a.set_ylim(0.0, 13.0)
    a.set_xlabel("layer's mass L (monolayers)")
    a.set_ylabel("fluidized mass (monolayers)")
    a.set_title("Enskog DSMC, f = 0.5", fontsize=9)
    a.legend(fontsize=6, loc="upper right")


def _nseries_panel(a, d):
    """The Enskog DSMC's three counts against the particle number (f = 0.5)."""
    N = d["nseries_particles"]
    for k, g in enumerate(d["nseries_gamma"]):
        c = style.series(k)
        for j, (q, mk, lab) in enumerate((("fluid", "o", "every output"),
                                          ("fluid_phase", "*", "phase-resolved"),
                                          ("fluid_mean", "s", "period mean"))):
            y, e = d[f"nseries_{q}"][:, k], d[f"nseries_{q}_err"][:, k]
            ok = np.isfinite(y)
            kw = {"mfc": "none"} if q == "fluid_mean" else ({"ms": 8} if mk == "*" else {})
            style.particles(a, N[ok] * (1.0 + 0.04 * (j - 1)), y[ok], e[ok], color=c,
                            marker=mk, label=f"{lab}, Gamma = {g:g}", **kw)
    a.axhspan(*BAND, color="0.92", zorder=0, lw=0)
    _log_ticks(a, N)
    a.set_ylim(0.0, 13.0)
    a.set_xlabel("particles (16 shells)")
    a.set_ylabel("fluidized mass (monolayers)")
    a.set_title("Enskog DSMC, L = 10, f = 0.5", fontsize=9)
    a.legend(fontsize=6, loc="lower right", ncols=2)


def vibrated_figure(path: Optional[str] = None, data: Optional[dict] = None):
    """Fluidized mass and centre of mass against Gamma (f = 0.5, 1), the
    fluidized mass against the layer's mass and against the particle
    number; saved to ``path`` if given.  Returns (fig, data)."""
    d = shipped_answer() if data is None else data
    fig, ax = style.figure(ncols=3, nrows=2, width=4.2, height=3.4)
    for i in range(len(d["freq"])):
        _state_panel(ax[0, i], d, "fluid", i, True)
        _state_panel(ax[1, i], d, "z_cm", i, False)
        ax[1, i].set_yscale("log")
    ax[0, 0].set_ylabel("fluidized mass (monolayers)")
    ax[1, 0].set_ylabel(r"centre of mass $z_{cm}$ (units of $\ell$)")
    _layers_panel(ax[0, 2], d)
    _nseries_panel(ax[1, 2], d)
    h, lab = ax[0, 1].get_legend_handles_labels()
    fig.legend(h, lab, fontsize=7, loc="outside lower center", ncols=5)
    style.panel_letters([ax[0, 0], ax[0, 1], ax[0, 2], ax[1, 0], ax[1, 1], ax[1, 2]])
    if path is not None:
        style.save(fig, path)
    return fig, d


def _best(d, key: str, q: str = "fluid"):
    """(value, error, Gamma, f) of the largest value of a method."""
    y = d[f"{key}_{q}"]
    if np.all(np.isnan(y)):
        return None
    i, j = np.unravel_index(np.nanargmax(y), y.shape)
    return y[i, j], d[f"{key}_{q}_err"][i, j], d["gamma"][j], d["freq"][i]


def _pm(v, e) -> str:
    return f"{v:.3g}" if not np.isfinite(e) else f"{v:.3g} +- {e:.2g}"


def _ends_text(d) -> str:
    """The models that end before a periodic state, in periods."""
    per = d["freq"][:, None]
    eu, de = d["euler_end"] * per, d["dense_euler_end"] * per
    parts = [f"the dilute Euler solver collapses at the floor in every row, within "
             f"{np.nanmax(eu):.2g} periods, and the dense Euler solver (phi0 = 0.1) packs "
             f"in every row, within {np.nanmax(de):.2g} periods"]
    for key, name in (("dense_ns", "Carnahan-Starling"), ("dense_ns_torquato", "Torquato")):
        n = int(np.sum(d[f"{key}_state"] == "period 1"))
        parts.append(f"the dense Navier-Stokes solver ({name}) reaches period 1 in {n} of "
                     f"{d[f'{key}_state'].size} rows and packs in the others")
    return "; ".join(parts)


def _phase_text(d) -> str:
    """The phase-resolved counts: the particle methods at f = 0.5 and the
    Enskog DSMC against the particle number."""
    i = list(d["freq"]).index(0.5)
    rows = []
    for key, lab in (("enskog", "Enskog DSMC, 400"), ("enskog_1600", "Enskog DSMC, 1600"),
                     ("md", "MD")):
        v, e = d[f"{key}_fluid_phase"][i], d[f"{key}_fluid_phase_err"][i]
        rows.append(f"{lab}: " + ", ".join(f"{_pm(v[j], e[j])} (Gamma = {g:g})"
                                           for j, g in enumerate(d["gamma"])
                                           if g >= 10 and np.isfinite(v[j])))
    N = d["nseries_particles"]
    series = []
    for k, g in enumerate(d["nseries_gamma"]):
        for q, lab in (("fluid", "every output"), ("fluid_phase", "phase-resolved")):
            v, e = d[f"nseries_{q}"][:, k], d[f"nseries_{q}_err"][:, k]
            ok = np.isfinite(v)
            series.append(f"Gamma = {g:g}, {lab}: " + ", ".join(
                f"{_pm(a, b)} ({n:g})" for a, b, n in zip(v[ok], e[ok], N[ok])))
    return ("The phase-resolved count (stars; the shells' solid fraction averaged over "
            "periods and seeds at each of 10 drive phases, below 0.32 at every phase) at "
            f"f = 0.5: {'; '.join(rows)}. Against the particle number (f; 16 shells): "
            f"{'; '.join(series)}")


def _phase_verdict(d) -> str:
    """Where the particle methods' phase-resolved count reaches the band,
    and the largest count elsewhere."""
    names = {k: lab for k, lab, *_ in _STATES}
    inside, where, rest = [], set(), (-np.inf, "")
    for key in ("enskog", "enskog_1600", "md"):
        y, e = d[f"{key}_fluid_phase"], d[f"{key}_fluid_phase_err"]
        for i, j in zip(*np.nonzero(np.isfinite(y))):
            at = f"Gamma = {d['gamma'][j]:g}, f = {d['freq'][i]:g}"
            if y[i, j] >= BAND[0]:
                inside.append(f"{names[key]} {_pm(y[i, j], e[i, j])}")
                where.add(at)
            elif y[i, j] > rest[0]:
                rest = (y[i, j], f"{names[key]} {_pm(y[i, j], e[i, j])} at {at}")
    if not inside:
        return "no particle method reaches 6 monolayers by the phase-resolved count"
    return (f"by the phase-resolved count the particles reach 6-12 monolayers only at "
            f"{' and '.join(sorted(where))} ({'; '.join(inside)}), and elsewhere at most "
            f"{rest[1]}")


def vibrated_caption(d: dict) -> str:
    """The paragraph under vibrated_answer.png: the answer as measured."""
    names = {k: lab for k, lab, *_ in _STATES}
    best, reached = [], []
    for key, *_ in _STATES:
        b = _best(d, key)
        if b is not None:
            where = f"Gamma = {b[2]:g}, f = {b[3]:g}"
            best.append(f"{names[key]} {_pm(b[0], b[1])} ({where})")
            if b[0] >= BAND[0]:
                reached.append(f"{names[key]} ({where})")
    k20 = list(d["layer_gamma"]).index(20.0)
    layers = ", ".join(f"L = {L:g}: {_pm(d['layer_fluid'][i, k20], d['layer_fluid_err'][i, k20])}"
                       f" (period mean {_pm(d['layer_fluid_mean'][i, k20], d['layer_fluid_mean_err'][i, k20])})"
                       for i, L in enumerate(d["layers"]))
    strict = ("by the stricter count 6 monolayers is reached only by " + " and ".join(reached)
              if reached else "no method reaches 6 monolayers by the stricter count")
    verdict = _phase_verdict(d)
    ends = _ends_text(d)
    return (
        "The vibrated layer (e = 0.9 smooth, 10 monolayers, g = 1, an elastic plate, "
        "Gamma = 2-20 at f = 0.5 and 1 in the units of (7)): (a, b) the fluidized mass, "
        "(d, e) the centre of mass of the periodic or steady state, each method its marker "
        "(hollow triangles: the dense Navier-Stokes solver, 64 periods), errors the standard "
        "errors over seeds (the dilute DSMC's, one seed, over its period means); the models that collapse "
        "or pack are marked in a strip at the foot of (a, b) with the time in periods, not as "
        "a value; (c) the Enskog particles' fluidized mass against the layer's mass at f = 0.5 "
        "(25 particles a shell) and (f) against the particle number, the 6-12 band shaded. "
        "Fluidized: the mass (monolayers) of the shells whose local solid fraction stays "
        "below 0.32 (half of close packing), counted three ways (docs/solver.md, 14.1): at "
        "every output of the averaged window (the stricter count, filled markers), in the "
        "period mean (large circles) and phase-resolved (stars); rho < 3.2 at phi0 = 0.1 in "
        "the Enskog DSMC, MD and the dense solver, rho < 6.4 at the dilute DSMC's nominal "
        "nu_0 = 0.05; the particles count in shells of 0.625 monolayers, MD in shells of "
        "0.25, the solver per cell (0.1 monolayers on average). "
        f"Largest stricter count: {'; '.join(best)}. {ends[0].upper()}{ends[1:]}. "
        f"At Gamma = 20, f = 0.5, the Enskog layers: {layers}. "
        "The stricter count is biased low by the shells' noise (a shell counts out at the "
        "first output where its noise lifts it above 0.32) and rises with the particle "
        f"number. {_phase_text(d)}. Verdict, as measured: {strict}; {verdict} (with 10 "
        "phase bins; finer bins resolve more of each impact's compression and count less, "
        "docs/solver.md, 14.6). "
        f"Source: {d['meta']['source']}; docs/solver.md, 14.6.")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figure", default="vibrated_answer.png")
    args = ap.parse_args(argv)
    _, d = vibrated_figure(args.figure)
    print(args.figure)
    print(vibrated_caption(d))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
