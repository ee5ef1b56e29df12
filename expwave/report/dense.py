"""The dense gas's answer to the paper's "upper bound" claim.

The paper's section 5 claims that the dilute values of the escaping energy,
momentum and mass "serve as upper bounds" for denser gases.
:func:`dense_terminal` asks :func:`expwave.terminal` for E_inf, M_inf and
h_m at ``solid_fraction=phi0`` (the dense model, ``simulate(c, t,
solid_fraction=phi0)``, docs/solver.md, "The dense gas"; three resolutions
extrapolated in N and in tau' = 1 + delta g_0(phi0) t with a stated error,
docs/terminal.md, "Dense gas"), and phi0 = 0 from the dilute table. h_m =
M_inf^2/(2 E_inf), in monolayers (units of h). The units are those of (7)
with the dilute a_0, at the same initial density and temperature.

Errors: E_err is the stated error of :func:`expwave.terminal`; M_inf is
exact (Z(phi0)/(gamma delta g_0(phi0))), so M_err is 0 and h_m_err =
h_m E_err/E_inf. :func:`upper_bound_figure` draws the three against phi0
for each closure, with the dilute values as horizontal lines. ``python -m
expwave.report.dense`` prints the table (``benchmarks/dense_table.py``
times it).

The report draws :func:`report_figure` instead, which runs nothing: it
reads the shipped numbers :data:`SHIPPED` (``expwave/data/dense_answer.npz``,
written by ``python -m expwave.report.dense --ship`` from the stored tables
``benchmarks/results/dense_table.md`` and ``dense_particles.md``: the
dense particles' KE at tau = 10 and, from the section "At tau = 100", their
own E_inf, M_inf and h_m, the tau = 100 value plus the remainder; a test
checks the two agree), and its caption names them.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import warnings
from typing import Optional, Sequence

import numpy as np

from ..coefficients import coefficients
from ..errors import DensityWarning
from ..tables import DENSE_CELLS, terminal
from . import style
from .analyses import read_shipped

__all__ = ["dense_terminal", "dense_table", "format_table", "upper_bound_figure",
           "PHIS", "CLOSURES", "CELLS", "SHIPPED", "parse_results", "ship", "shipped",
           "report_figure", "report_facts"]

#: The solid fractions and closures (e, beta) of the table.
PHIS = (0.0, 0.05, 0.1, 0.2, 0.3, 0.4)
CLOSURES = ((0.9, -1.0), (0.9, 0.5))
#: Coarsest of the three resolutions (N, 2N, 4N) of the dense runs.
CELLS = DENSE_CELLS[0]


def dense_terminal(e: float = 0.9, beta: float = -1.0, solid_fraction: float = 0.0,
                   cells: int = CELLS, kappa: float = 0.4) -> dict:
    """E_inf, M_inf and h_m of the dense model at phi0 = solid_fraction, with
    their errors (module docstring), from :func:`expwave.terminal` with runs
    at ``cells``, 2 ``cells`` and 4 ``cells``: dict with phi, e, beta, E_inf,
    E_err, M_inf, M_err, h_m, h_m_err (units of (7), h_m in monolayers)."""
    c = coefficients(e, beta, kappa)
    kw = dict(e=e, cells=(cells, 2 * cells, 4 * cells)) if solid_fraction > 0 else {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DensityWarning)
        t = terminal(c.gamma, c.delta, solid_fraction=solid_fraction, **kw)
    E, E_err, M, h = t.E_inf, t.E_inf_err, t.M_inf, t.h_m
    return dict(phi=solid_fraction, e=e, beta=beta, E_inf=E, E_err=E_err, M_inf=M,
                M_err=0.0, h_m=h, h_m_err=h * E_err / E)


def dense_table(phis: Sequence[float] = PHIS, closures=CLOSURES, cells: int = CELLS) -> list:
    """Rows of :func:`dense_terminal` for every closure (e, beta) and phi0."""
    return [dense_terminal(e, beta, phi, cells) for e, beta in closures for phi in phis]


def format_table(rows) -> str:
    """The rows as the Markdown table of docs/solver.md."""
    out = ["| e, beta | phi0 | E_inf (err) | M_inf (err) | h_m (err) | E_inf / dilute |",
           "| --- | ---: | --- | --- | --- | ---: |"]
    dilute = {(r["e"], r["beta"]): r["E_inf"] for r in rows if r["phi"] == 0.0}
    for r in rows:
        base = dilute.get((r["e"], r["beta"]), math.nan)
        out.append(f"| {r['e']:g}, {r['beta']:g} | {r['phi']:g} | {r['E_inf']:.6f} "
                   f"({r['E_err']:.1e}) | {r['M_inf']:.6f} ({r['M_err']:.1e}) | "
                   f"{r['h_m']:.4f} ({r['h_m_err']:.1e}) | {r['E_inf'] / base:.4f} |")
    return "\n".join(out)


_PANELS = (("E_inf", "E_err", r"escaped energy $E_\infty$ (units of $\rho_0 a_0^2 \ell$)"),
           ("M_inf", "M_err", r"escaped momentum $M_\infty$ (units of $\rho_0 a_0 \ell$)"),
           ("h_m", "h_m_err", r"escaped mass $h_m$ (monolayers)"))


def _name(e, beta):
    return f"e = {e:g}, " + ("smooth" if beta == -1.0 else f"beta = {beta:g}")


def upper_bound_figure(path: Optional[str] = None, rows=None, cells: int = CELLS):
    """E_inf, M_inf and h_m against phi0 (one panel each), one line per
    closure with error bars, the dilute value as a dashed line; saved to
    ``path`` if given. ``rows``: those of :func:`dense_table` (computed
    if None). Returns (fig, rows)."""
    rows = dense_table(cells=cells) if rows is None else rows
    from matplotlib.lines import Line2D
    fig, ax = style.figure(ncols=3, width=4.2, height=3.6)
    keys = sorted({(r["e"], r["beta"]) for r in rows})
    for j, (e, beta) in enumerate(keys):
        rs = sorted((r for r in rows if (r["e"], r["beta"]) == (e, beta)),
                    key=lambda r: r["phi"])
        phi = np.array([r["phi"] for r in rs])
        for i, (q, qe, label) in enumerate(_PANELS):
            a = ax[0, i]
            y = np.array([r[q] for r in rs])
            style.line(a, phi, y, "model", color=style.series(j), marker="o", ms=3.5)
            a.errorbar(phi, y, yerr=[r[qe] for r in rs], fmt="none", ecolor=style.series(j))
            if phi[0] == 0.0:        # the dilute value, the paper's "upper bound"
                a.axhline(y[0], color=style.series(j), ls="--", lw=1.0)
            a.set_xlabel(r"initial solid fraction $\phi_0$")
            a.set_ylabel(label)
    style.legend(ax[0, 0], colors={_name(e, b): style.series(j) for j, (e, b) in enumerate(keys)},
                 methods=("model",),
                 extra=[(Line2D([], [], color="0.35", ls="--", lw=1.0),
                         r"dilute value ($\phi_0 = 0$)")])
    style.panel_letters(ax)
    if path is not None:
        style.save(fig, path)
    return fig, rows


# ------------------------------------------------- the shipped numbers
#: The shipped numbers of the report's figure: the dense model's terminal
#: quantities of benchmarks/results/dense_table.md, and the dense particles
#: against the model at tau = 10 and the particles' terminal values
#: (section "At tau = 100") of benchmarks/results/dense_particles.md,
#: written by ``python -m expwave.report.dense --ship`` from those tables.
SHIPPED = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                       "data", "dense_answer.npz")
_BENCH = os.path.join("benchmarks", "results")
_NUM = r"([-+]?[\d.]+(?:e[-+]?\d+)?)"


#: The headers of the stored tables the figure reads: the model's terminal
#: values (dense_table.md), the particles against the model at tau = 10 and
#: the particles' terminal values (dense_particles.md, "At tau = 100").  A
#: table is found by its header, so tables added to those files elsewhere
#: cannot be read in their place.
_MODEL_HEADER = "| e, beta | phi0 | E_inf (err) | M_inf (err) | h_m (err) |"
_PARTICLES_HEADER = "| e, beta | phi0 | g_0 | KE particles | KE model |"
_TERMINAL_HEADER = "| e, beta | phi0 | E_inf particles +- stat +- rem |"


def _table_rows(path, header):
    """The data rows (lists of cells, a closure "e, beta" first) of every
    Markdown table in ``path`` whose header line starts with ``header``
    (none if there is no such table)."""
    rows, inside = [], False
    with open(path) as f:
        for line in f:
            if line.startswith(header):
                inside = True
            elif inside and not line.startswith("|"):
                inside = False
            elif inside and re.match(r"\| [\d.]+, [-\d.]+ \|", line):
                rows.append([x.strip() for x in line.strip().strip("|").split("|")])
    return rows


def _terminal_arrays(rows) -> dict:
    """The particles' E_inf, M_inf and h_m with their errors (stat + rem;
    h_m's as printed) from the rows of the terminal table."""
    def nums(cell):
        return [float(x) for x in re.findall(_NUM, cell)]
    E, M, h = ([nums(c[k]) for c in rows] for k in (2, 4, 6))
    return {"terminal_e_beta": np.array([[float(v) for v in c[0].split(",")] for c in rows]),
            "terminal_phi": np.array([float(c[1]) for c in rows]),
            "E_inf_particles": np.array([x[0] for x in E]),
            "E_inf_particles_err": np.array([x[1] + x[2] for x in E]),
            "M_inf_particles": np.array([x[0] for x in M]),
            "M_inf_particles_err": np.array([x[1] + x[2] for x in M]),
            "h_m_particles": np.array([x[0] for x in h]),
            "h_m_particles_err": np.array([x[1] for x in h])}


def parse_results(root: str = ".") -> dict:
    """The arrays of :data:`SHIPPED` from the stored Markdown tables under
    ``root``/benchmarks/results (the benchmarks' own output): the model's
    terminal values, the particles at tau = 10 and the particles' terminal
    values (dense_particles.md, "At tau = 100")."""
    model = _table_rows(os.path.join(root, _BENCH, "dense_table.md"), _MODEL_HEADER)
    part = _table_rows(os.path.join(root, _BENCH, "dense_particles.md"), _PARTICLES_HEADER)
    term = _table_rows(os.path.join(root, _BENCH, "dense_particles.md"), _TERMINAL_HEADER)

    def closure(c):
        e, b = (float(v) for v in c.split(","))
        return e, b

    def pm(cell):
        v, err = (float(x) for x in cell.split("+-"))
        return v, err
    d = {"model_e_beta": np.array([closure(c[0]) for c in model]),
         "model_phi": np.array([float(c[1]) for c in model]),
         "E_inf": np.array([float(re.match(_NUM, c[2]).group(1)) for c in model]),
         "E_err": np.array([float(re.search(r"\(" + _NUM, c[2]).group(1)) for c in model]),
         "M_inf": np.array([float(re.match(_NUM, c[3]).group(1)) for c in model]),
         "h_m": np.array([float(re.match(_NUM, c[4]).group(1)) for c in model]),
         "h_m_err": np.array([float(re.search(r"\(" + _NUM, c[4]).group(1)) for c in model]),
         "particles_e_beta": np.array([closure(c[0]) for c in part]),
         "particles_phi": np.array([float(c[1]) for c in part]),
         "KE_particles": np.array([pm(c[3])[0] for c in part]),
         "KE_particles_err": np.array([pm(c[3])[1] for c in part]),
         "KE_model": np.array([float(c[4]) for c in part])}
    d.update(_terminal_arrays(term))
    return d


def ship(root: str = ".", path: str = SHIPPED) -> str:
    """Write :data:`SHIPPED` from the stored tables (:func:`parse_results`)."""
    d = parse_results(root)
    meta = {"format": "expwave.dense_answer/1",
            "source": "benchmarks/results/dense_table.md (benchmarks/dense_table.py: "
                      "expwave.terminal(..., solid_fraction=phi0, e=), 100/200/400 cells) and "
                      "benchmarks/results/dense_particles.md (benchmarks/dense_particles.py: "
                      "dsmc(..., solid_fraction=phi0), 8 replicas, KE at tau = 10; "
                      "E_inf, M_inf and h_m of the particles from their runs to tau = 100, 4-12 "
                      "replicas, section "
                      "\"At tau = 100\")"}
    np.savez(path, meta=json.dumps(meta), **d)
    return path


def shipped(path: str = SHIPPED) -> dict:
    """The shipped numbers (arrays of :func:`parse_results`, and "source")."""
    out, meta = read_shipped(path, "expwave.dense_answer/1")
    out["source"] = meta["source"]
    return out


def report_figure(path: Optional[str] = None, data: Optional[dict] = None):
    """The report's figure from the shipped numbers (no runs: well under
    a second): E_inf and h_m of the dense model against phi0, per closure,
    with their stated errors and the dilute value dashed, beside the dense
    particles' (tau = 100 plus the remainder, squares), and the kinetic
    energy at tau = 10 of the dense particles beside the model's. Returns
    (fig, facts) with the numbers the caption states."""
    d = shipped() if data is None else data
    from matplotlib.lines import Line2D
    fig, ax = style.figure(ncols=3, width=4.2, height=3.6)
    keys = sorted({tuple(k) for k in d["model_e_beta"]})
    for j, key in enumerate(keys):
        col, m = style.series(j), np.all(d["model_e_beta"] == key, axis=1)
        phi = d["model_phi"][m]
        t = np.all(d["terminal_e_beta"] == key, axis=1) if len(d["terminal_phi"]) else []
        for i, (q, qe) in enumerate((("E_inf", "E_err"), ("h_m", "h_m_err"))):
            y = d[q][m]
            ax[0, i].errorbar(phi, y, yerr=d[qe][m], fmt="o-", ms=3.5, color=col)
            ax[0, i].axhline(y[phi == 0.0][0], color=col, ls="--", lw=1.0)
            if np.any(t):        # the particles' terminal values (tau = 100 + remainder)
                ax[0, i].errorbar(d["terminal_phi"][t], d[q + "_particles"][t],
                                  yerr=d[q + "_particles_err"][t], fmt="s", mfc="none",
                                  color=col)
        p = np.all(d["particles_e_beta"] == key, axis=1)
        ax[0, 2].plot(d["particles_phi"][p], d["KE_model"][p], "o-", ms=3.5, color=col)
        ax[0, 2].errorbar(d["particles_phi"][p], d["KE_particles"][p],
                          yerr=d["KE_particles_err"][p], fmt="s", mfc="none", color=col)
    for a, label in zip(ax[0], (r"escaped energy $E_\infty$", r"escaped mass $h_m$ (monolayers)",
                                r"kinetic energy at $\tau = 10$")):
        a.set_xlabel(r"initial solid fraction $\phi_0$")
        a.set_ylabel(label)
    style.legend(ax[0, 0], colors={_name(*k): style.series(j) for j, k in enumerate(keys)},
                 methods=("model",),
                 extra=[(Line2D([], [], color="0.35", ls="--", lw=1.0), r"dilute ($\phi_0 = 0$)"),
                        (Line2D([], [], color="0.35", marker="s", mfc="none", ls="none"),
                         "dense particles")])
    style.panel_letters(ax)
    if path is not None:
        style.save(fig, path)
    return fig, report_facts(d)


def report_facts(data: Optional[dict] = None) -> dict:
    """The numbers the caption of :func:`report_figure` states, per closure:
    E_inf's gain from phi0 = 0 to the largest phi0, and the range of the
    particles' KE over the model's at tau = 10; and, with the particles'
    terminal values, their E_inf's gain (with its error, both rows'
    combined) from phi0 = 0 to their largest phi0."""
    d = shipped() if data is None else data
    facts = {"source": d["source"], "closures": []}
    for key in sorted({tuple(k) for k in d["model_e_beta"]}):
        m = np.all(d["model_e_beta"] == key, axis=1)
        p = np.all(d["particles_e_beta"] == key, axis=1)
        E = d["E_inf"][m][np.argsort(d["model_phi"][m])]
        r = d["KE_particles"][p] / d["KE_model"][p]
        f = dict(e=key[0], beta=key[1], phi_max=float(d["model_phi"][m].max()),
                 E_gain=float(E[-1] / E[0] - 1), ratio_lo=float(r.min()),
                 ratio_hi=float(r.max()), phi_particles=float(d["particles_phi"][p].max()))
        f.update(_terminal_gain(d, key))
        facts["closures"].append(f)
    return facts


def _terminal_gain(d, key) -> dict:
    """The particles' E_inf at their largest phi0 over their dilute one,
    minus 1, and its error (relative errors of both rows in quadrature);
    empty without the particles' dilute row of closure `key`."""
    t = np.all(d["terminal_e_beta"] == key, axis=1) if len(d["terminal_phi"]) else []
    if not np.any(t) or 0.0 not in d["terminal_phi"][t]:
        return {}
    phi, E, dE = (d[k][t] for k in ("terminal_phi", "E_inf_particles", "E_inf_particles_err"))
    i0, i1 = int(np.argmin(phi)), int(np.argmax(phi))
    q = E[i1] / E[i0]
    return dict(phi_terminal=float(phi[i1]), E_gain_particles=float(q - 1.0),
                E_gain_particles_err=float(q * math.hypot(dE[i1] / E[i1], dE[i0] / E[i0])))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=CELLS)
    ap.add_argument("--figure", default=None, help="also write the figure here")
    ap.add_argument("--ship", action="store_true",
                    help="write expwave/data/dense_answer.npz from benchmarks/results/")
    args = ap.parse_args(argv)
    if args.ship:
        print(ship())
        return 0
    rows = dense_table(cells=args.cells)
    print(format_table(rows))
    if args.figure:
        upper_bound_figure(args.figure, rows)
        print(args.figure)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
