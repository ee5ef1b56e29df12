"""What leaves a finite layer: escaped momentum, energy and mass against L.

A layer of mass L (monolayers, units of h) with vacuum at h = 0 and a wall
or vacuum at h = L is run by the solver to the largest time it integrates,
tau = :data:`expwave.solver.TAU_TERMINAL_LAYER` (1e16; the half space to
:data:`TAU_HALF_SPACE`, 1e40), with outputs one and two decades
of tau before it.  The kinetic energy still to come is estimated from those
decades as the solver's own terminal mode does (the ratio of the last two
changes, measured): for gamma below about 1.36 it exceeds the 1e-6 that
``simulate(..., t=1e300)`` accepts, so the report asks for the end time
itself and carries the remainder in the error instead.  What escapes
is defined as in ``docs/scenes.md`` (section 4) and ``docs/solver.md``
("Finite layers"): the terminal momentum M toward the vacuum (the wall's
impulse; for a free layer twice the impulse its midplane gives each half),
the terminal kinetic energy E, and the escaped mass h_m = M^2/(2 E), which
is at most L.

Error estimates: each quantity at 2N cells, with the difference from the
run at N cells (which bounds the error of the 2N run wherever the error
falls at least like 1/N; the terminal h_m converges at order 1.7-1.9, and
the difference is 2.4-3.8 times the true error of the finer run, measured
against 1600 cells in docs/solver.md) plus,
for E, the kinetic energy still to come after the cap.  The error of h_m
follows from those of M and E to first order.
"""
from __future__ import annotations

import math

import numpy as np

from ..solver import TAU_TERMINAL, TAU_TERMINAL_LAYER, simulate
from ..tables import TAU_MAX

#: Last time of the half-space runs: the solver's cap, but no later than
#: the terminal table's last time, the limit of the solver's reach near
#: gamma = 1 (expwave.tables.tau_max_for; measured here: at gamma = 1.00004
#: a run breaks at tau = 6e40).
TAU_HALF_SPACE = min(TAU_TERMINAL, TAU_MAX)

#: Cells per half-space design region of the two runs behind each value.
CELLS = 200
#: The layers of the figure: 1 to 100 monolayers.
FIGURE_LAYERS = tuple(float(x) for x in np.round(np.geomspace(1.0, 100.0, 21), 4))
#: The layers of the summary table.
TABLE_LAYERS = (5.0, 10.0, 20.0)


def _end_times(delta, cap):
    """t at tau = cap/100, cap/10 and cap (the last one the largest double
    with 1 + delta t <= cap, so that no output lies beyond the cap)."""
    t = (cap * np.array([1e-2, 1e-1, 1.0]) - 1.0) / delta
    while 1.0 + delta * t[-1] > cap:
        t[-1] = np.nextafter(t[-1], 0.0)
    return t


def _to_come(K, gamma):
    """Kinetic energy still to come after the last of three outputs a decade
    of tau apart: the last change times r/(1 - r), r the ratio of the last
    two changes (as the solver's terminal check); where rounding makes that
    ratio meaningless (r >= 1), the half space's 10^-(gamma - 1) per decade."""
    d1, d0 = abs(K[2] - K[1]), abs(K[1] - K[0])
    r = d1 / d0 if d0 > 0.0 else 0.0
    if r >= 1.0:
        r = 10.0 ** (-(gamma - 1.0))
    return d1 * r / (1.0 - r)


def _terminal(c, layer, bottom, cells):
    """(M, E, E still to come, seconds) of one run to the solver's cap."""
    kw = {} if layer is None else {"layer": layer, "bottom": bottom}
    cap = TAU_HALF_SPACE if layer is None else TAU_TERMINAL_LAYER
    s = simulate(c, _end_times(float(c.delta), cap), cells=cells, progress=False, **kw)
    return (float(s.escaped_momentum[-1]), float(s.kinetic[-1]),
            float(_to_come(s.kinetic, float(c.gamma))), float(s.seconds))


def layer_escape(c, layer=None, bottom="wall", cells=CELLS) -> dict:
    """Terminal escaped momentum, energy and mass of one layer (None: the
    half space) of the closure ``c`` (a scalar :class:`Coefficients`), with
    error estimates (``*_err``, absolute) and the fractions of the layer.

    Returns a dict with ``L``, ``bottom``, ``M``, ``E``, ``h_m`` and their
    ``_err``, ``mass_fraction`` = h_m/L, ``energy_fraction`` = E over the
    layer's initial internal energy L/(gamma (gamma-1)), ``momentum_per_mass``
    = M/L, and ``seconds`` (both runs)."""
    M2, E2, tail2, s2 = _terminal(c, layer, bottom, 2 * cells)
    M1, E1, _, s1 = _terminal(c, layer, bottom, cells)
    M_err = abs(M2 - M1)
    E_err = abs(E2 - E1) + tail2
    h = M2 * M2 / (2.0 * E2)
    h_err = h * (2.0 * M_err / M2 + E_err / E2)
    g = float(c.gamma)
    out = {"L": layer, "bottom": None if layer is None else bottom,
           "M": M2, "M_err": M_err, "E": E2, "E_err": E_err, "h_m": h, "h_m_err": h_err,
           "seconds": s1 + s2}
    if layer is not None:
        e0 = layer / (g * (g - 1.0))
        out.update(mass_fraction=h / layer, mass_fraction_err=h_err / layer,
                   energy_fraction=E2 / e0, energy_fraction_err=E_err / e0,
                   momentum_per_mass=M2 / layer, momentum_per_mass_err=M_err / layer)
    return out


def layer_table(c, layers=TABLE_LAYERS, bottoms=("wall", "vacuum"), cells=CELLS):
    """layer_escape for every (L, bottom) and the half space (first row)."""
    rows = [layer_escape(c, None, cells=cells)]
    for b in bottoms:
        for L in layers:
            rows.append(layer_escape(c, float(L), b, cells=cells))
    return rows


def format_table(rows) -> str:
    """A plain-text table of layer_table's rows."""
    head = (f"{'layer':>10} {'bottom':>7} {'M_inf':>22} {'E_inf':>22} {'h_m':>22} "
            f"{'h_m/L':>10} {'E/E_0':>10}")
    lines = [head]
    for r in rows:
        L = "half space" if r["L"] is None else f"{r['L']:g}"
        fr = "" if r["L"] is None else f"{r['mass_fraction']:10.6f} {r['energy_fraction']:10.6f}"
        lines.append(f"{L:>10} {str(r['bottom'] or '-'):>7} "
                     f"{r['M']:.8f} +- {r['M_err']:.1e} {r['E']:.8f} +- {r['E_err']:.1e} "
                     f"{r['h_m']:.8f} +- {r['h_m_err']:.1e} {fr}")
    return "\n".join(lines)


def summary_rows(c, layer=None, bottom="wall", cells=CELLS) -> list:
    """Rows (quantity, paper, composite formula, model, meaning) for the
    report's summary table: the scene's h_m in the half space, and for a
    finite layer its escaped momentum, energy, mass and fractions.  The
    tuples have the field order of ``expwave.report.Row``."""
    from .. import analytic as an
    half = layer_escape(c, None, cells=cells)
    g, d = float(c.gamma), float(c.delta)
    rows = [("h_m for the scene (half space, (56))", "-",
             f"{float(an.escape(g).h_m) / d:.5g}",
             f"{half['h_m']:.7g} +- {half['h_m_err']:.1g}",
             "M_inf^2/(2 E_inf) in monolayers: the mass that, moving at one speed, "
             "carries the terminal momentum and energy.")]
    if layer is None:
        return rows
    r = layer_escape(c, float(layer), bottom, cells=cells)
    name = f"{layer:g}-monolayer layer, bottom {bottom}"
    rows += [
        (f"escaped momentum M_inf, {name}", "-", "-",
         f"{r['M']:.7g} +- {r['M_err']:.1g}",
         "The wall's impulse (a free layer: twice its midplane's), m a_0/sigma^2; "
         f"half space {half['M']:.7g}."),
        (f"escaped energy E_inf, {name}", "-", "-",
         f"{r['E']:.7g} +- {r['E_err']:.1g}",
         f"Terminal kinetic energy, m a_0^2/sigma^2: {100 * r['energy_fraction']:.2f} % of "
         f"the layer's initial energy; half space {half['E']:.7g}."),
        (f"escaped mass h_m, {name}", "-", "-",
         f"{r['h_m']:.7g} +- {r['h_m_err']:.1g}",
         f"M^2/(2E): {100 * r['mass_fraction']:.2f} % of the layer escapes "
         f"(half space: h_m = {half['h_m']:.5g}); docs/solver.md, Finite layers."),
    ]
    return rows


def _draw_escape(ax, Ls, rows, half, g):
    """Panels (a) h_m and (b) E against L: one colour per bottom (model
    runs: solid with markers), the half space dashed-grey (its value and
    twice it), the whole layer dash-dot (the bound h_m <= L, E <= E_0)."""
    from . import style as S
    bottoms = {"wall": (S.series(0), "o", "wall at $h = L$"),
               "vacuum": (S.series(1), "s", "free layer (vacuum at $h = L$)")}
    refs = (("h_m", Ls, r"whole layer, $h_m = L$"),
            ("E", Ls / (g * (g - 1.0)), r"initial internal energy $L/(\gamma(\gamma-1))$"))
    for a, (key, bound, blab) in zip(ax, refs):
        for b, (col, mk, _) in bottoms.items():
            y = [r[key] for r in rows if r["bottom"] == b]
            S.line(a, Ls, y, "model", color=col, marker=mk, ms=3.5)
        a.axhline(half[key], color="0.3", ls="--", lw=1.0)
        a.axhline(2.0 * half[key], color="0.3", ls=(0, (9, 3)), lw=1.0)
        S.line(a, Ls, bound, "bound", color="0.55")
        a.set_xscale("log")
        a.set_yscale("log")
        a.set_xlabel(r"layer mass $L$ (monolayers, units of $m/\sigma^2$)")
        a.grid(True, which="both", alpha=0.3)
        from matplotlib.lines import Line2D
        name = r"$h_m$" if key == "h_m" else r"$E_\infty$"
        extra = [(Line2D([], [], color="0.3", ls="--", lw=1.0),
                  f"half space, {name} = {half[key]:.4g}"),
                 (Line2D([], [], color="0.3", ls=(0, (9, 3)), lw=1.0), "twice the half space"),
                 (Line2D([], [], color="0.55", **S.method_style("bound")), blab)]
        S.legend(a, colors={lab: col for col, _, lab in bottoms.values()},
                 methods=("model",), extra=extra, fontsize=7.5)
    ax[0].set_ylabel(r"escaped mass $h_m = M_\infty^2/(2E_\infty)$ (monolayers)")
    ax[1].set_ylabel(r"escaped energy $E_\infty$ " + S.ENERGY_LABEL)


def figure_escape_vs_layer(c, path, layers=FIGURE_LAYERS, cells=CELLS // 2,
                           progress=False):
    """Escaped mass h_m (a) and energy E (b) against the layer's mass L, for
    a wall and a free (vacuum) bottom, next to the half-space values; saved
    as a PNG at ``path`` in the report's style.  Returns the rows
    (layer_escape dicts) it plotted, the half space last."""
    from . import style as S
    items = [(b, L) for b in ("wall", "vacuum") for L in layers]
    if progress:
        from tqdm.auto import tqdm
        items = tqdm(items, desc="layers", unit="run")
    rows = [layer_escape(c, L, b, cells=cells) for b, L in items]
    half = layer_escape(c, None, cells=cells)
    g = float(c.gamma)
    fig, ax = S.figure(ncols=2, width=5.25, height=4.2)
    _draw_escape(ax[0], np.asarray(layers, dtype=float), rows, half, g)
    fig.suptitle(rf"What escapes from a finite layer: $\gamma$ = {g:.4g}, "
                 rf"$\delta$ = {float(c.delta):.4g}", fontsize=10)
    S.panel_letters(ax)
    S.save(fig, str(path), dpi=120)
    return rows + [half]


def _main(argv=None):    # pragma: no cover - a command for the numbers in docs
    import argparse
    import time
    from ..coefficients import coefficients
    ap = argparse.ArgumentParser(description="escaped fractions of finite layers")
    ap.add_argument("--e", type=float, default=0.9)
    ap.add_argument("--beta", type=float, default=-1.0)
    ap.add_argument("--kappa", type=float, default=0.4)
    ap.add_argument("--cells", type=int, default=CELLS)
    ap.add_argument("--figure", default=None)
    a = ap.parse_args(argv)
    c = coefficients(e=a.e, beta=a.beta, kappa=a.kappa)
    t0 = time.perf_counter()
    print(format_table(layer_table(c, cells=a.cells)))
    print(f"({time.perf_counter() - t0:.2f} s)")
    if a.figure:
        t0 = time.perf_counter()
        figure_escape_vs_layer(c, a.figure)
        print(f"figure {a.figure} ({time.perf_counter() - t0:.2f} s)")


if __name__ == "__main__":    # pragma: no cover
    _main()
