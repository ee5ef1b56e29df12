"""The report: the paper's figures and numbers, composite formula against the model.

``make report`` (``python -m expwave report``) runs :func:`run_report` on the
default scene (smooth spheres, e = 0.9) and writes into ``report/``:

- ``fig3_characteristics.png`` ... ``fig8_energy.png``: the paper's Figs. 3-8,
  each with the model's answer (the solver) overlaid where it differs;
- ``profiles.png``, ``composite_error.png``, ``energy_budget.png``,
  ``tail_expansion.png``: beyond the paper;
- ``summary.md``: every number the paper states beside the composite
  formula's value and the model's (solver) value with its error, and a
  caption for every figure.

The work is split in three layers: the ``_rows_*`` and ``_fig*_data``
helpers compute, :func:`summary_rows` and :func:`make_figures` collect, and
:func:`summary_table` / :func:`run_report` format and write. Solver runs are
shared between figures (:class:`expwave.report.analyses.Study`) and use delta = 1,
so that one run per gamma serves every closure with that gamma. Units: see
``docs/units.md`` (energies in m a_0^2/sigma^2, h in monolayers).
"""
from __future__ import annotations

import math
import os
import platform
import sys
import time
from typing import NamedTuple, Optional

import numpy as np

from .. import analytic as an
from . import figures as F
from .analyses import GAMMA_SMOOTH, Study, tail_comparison
from ..coefficients import beta_min, coefficients
from ..tables import terminal, terminal_table

__all__ = ["run_report", "coefficient_table", "summary_rows", "summary_table",
           "scene_numbers", "make_figures", "Row", "DEFAULT_SCENE"]

DEFAULT_SCENE = {"e": 0.9, "beta": -1.0, "kappa": 0.4}

#: gamma grid of the curves of Figs. 5-7 in earlier versions (which ran
#: the solver at each node); the report now takes those curves from the
#: shipped table and runs the solver only for the brackets at GAMMA_GRID[0].
GAMMA_GRID = (1.12, 1.16, 1.20, 1.24, 1.28, 1.32, 1.36, 1.42, 1.48, 1.54, 1.60, 5.0 / 3.0)


class Row(NamedTuple):
    """One line of the summary table."""
    quantity: str
    paper: str
    composite: str
    model: str
    meaning: str


class _Log:
    """Progress lines with the elapsed time, per-part timings, and a progress
    bar over the solver runs when the output is a terminal."""

    def __init__(self, stream=sys.stdout):
        self.t0 = time.perf_counter()
        self.stream = stream
        self.parts = []
        self._part = None
        self._bar = None
        try:
            from tqdm import tqdm
            self._bar = tqdm(desc="solver runs", unit=" run", leave=False, disable=None,
                             file=sys.stderr)
        except ImportError:
            pass

    def __call__(self, msg):
        if self._bar is not None and not self._bar.disable:
            self._bar.update(1)
            self._bar.set_postfix_str(msg.split("(")[0].replace("solver: ", ""), refresh=False)

    def part(self, name):
        """End the current part (its time goes into ``parts``) and start
        *name* (None: start none)."""
        now = time.perf_counter()
        if self._part is not None:
            self.parts.append((self._part[0], now - self._part[1]))
        self._part = (name, now) if name else None
        if name:
            print(f"[{now - self.t0:6.1f} s] {name}", file=self.stream, flush=True)

    def close(self):
        """End the current part and the progress bar; the total time."""
        self.part(None)
        if self._bar is not None:
            self._bar.close()
        return time.perf_counter() - self.t0


def coefficient_table(e: float, beta: float, kappa: float) -> str:
    """A Markdown table of the closure at (e, beta, kappa)."""
    c = coefficients(e, beta, kappa)
    rows = [("e", c.e), ("beta", c.beta), ("kappa", c.kappa), ("theta_0", c.theta),
            ("alpha_t", c.alpha_t), ("C_0", c.C0), ("C_1", c.C1), ("gamma", c.gamma),
            ("delta", c.delta), ("U_esc", c.U_esc), ("relax_ratio", c.relax_ratio),
            ("valid", c.valid), ("beta_min(e)", beta_min(e, kappa))]
    lines = ["| quantity | value |", "| --- | --- |"]
    for name, value in rows:
        v = value if isinstance(value, bool) else f"{value:.12g}"
        lines.append(f"| {name} | {v} |")
    return "\n".join(lines)


def table_curve(gamma):
    """(E_1, error bound) of the model at gamma (delta = 1) from the shipped
    table, :func:`expwave.terminal`: the curves of Figs. 5-7."""
    T = terminal(gamma)
    return np.asarray(T.E_inf, dtype=float), np.asarray(T.E_inf_err, dtype=float)


def table_source(meta=None) -> str:
    """Where the model's E_inf of Figs. 5-7 comes from (appended to their
    captions): the resolutions and the last time of the shipped table's
    runs, read from the table's own metadata (``meta``: that of
    :func:`expwave.tables.terminal_table` unless given)."""
    if meta is None:
        meta = terminal_table().meta
    cm = meta["cells"]

    def res(key):
        return "/".join(str(n) for n in cm[key])
    coarse = [f"{res(k)} below gamma = {cm[b]:g}" for k, b in
              (("cells_below", "below"), ("cells_coarsest", "coarsest_below")) if k in cm]
    cells = res("cells") + " cells" + (f" ({', '.join(coarse)})" if coarse else "")
    return ("The model's E_inf on these curves comes from the shipped table "
            f"(expwave.terminal: runs at {cells} to tau = {meta['tau_max_rule']}, "
            "extrapolated in resolution and in tau), not from this report's own runs; the "
            "text above the summary table says which numbers come from fresh runs.")


def _fmt(v, err=None, digits=5):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    if err is None:
        return f"{v:.{digits}g}"
    return f"{v:.{digits}g} ± {err:.1g}"


def _h_m(gamma, E):
    """h_m = M_inf^2 / (2 E_inf) with the exact M_inf = 1/gamma of (8), delta = 1."""
    return (1.0 / np.asarray(gamma)) ** 2 / (2.0 * np.asarray(E))


def _crossing_tau(gamma, alpha_t):
    """tau (delta = 1) where the composite E of (59) crosses E_a of (58)."""
    from scipy.optimize import brentq

    def f(tau):
        return an.paper_energy(tau - 1.0, gamma, 1.0, alpha_t) - an.approx_energy(tau - 1.0, 1.0)
    grid = np.linspace(1.5, 50.0, 200)
    vals = np.array([f(t) for t in grid])
    idx = np.flatnonzero(np.sign(vals[:-1]) != np.sign(vals[1:]))
    if not len(idx):
        return math.nan
    return brentq(f, grid[idx[0]], grid[idx[0] + 1], xtol=1e-12)


# ---------------------------------------------------------------- numbers
def scene_numbers(study: Study, e: float, beta: float, kappa: float) -> dict:
    """E_inf, M_inf and h_m of one closure: the model's (solver) and the
    composite formula's, in the units of (7) at the closure's delta.

    Empty dict when the closure is invalid or delta = 0 (nothing stops the
    expansion then: the three are infinite).
    """
    c = coefficients(e, beta, kappa)
    if not c.valid or not c.delta > 0.0:
        return {}
    T, esc, d = study.terminal(float(c.gamma)), an.escape(c.gamma), c.delta
    return {"gamma": c.gamma, "delta": d,
            "E_model": T.E_inf / d, "E_err": T.E_err / d, "M_model": T.M_inf / d,
            "h_m_model": T.h_m / d, "h_m_err": T.h_m / d * T.E_err / T.E_inf,
            "E_comp": esc.E_inf / d, "M_comp": esc.M_inf / d, "h_m_comp": esc.h_m / d}


def _rows_smooth(study: Study) -> list:
    """The smooth-sphere numbers of section 4: (54), E/E_a, the crossing."""
    T, esc, fac = study.terminal(GAMMA_SMOOTH), an.escape(GAMMA_SMOOTH), an.ENERGY_FACTOR_SMOOTH
    fr = study.field_run(GAMMA_SMOOTH)
    ratio_max = float(np.max(2 * fac * fr.kinetic / np.maximum(an.approx_energy(fr.t, 1.0), 1e-300)))
    return [
        Row("E_inf delta, smooth spheres (54a)", "1.38326", _fmt(esc.E_inf, digits=6),
            _fmt(T.E_inf, T.E_err, digits=7),
            f"The model's terminal energy is {esc.E_inf / T.E_inf:.2f} times smaller: "
            "the composite value is a property of formula (41), not of (8)."),
        Row("M_inf delta, smooth spheres (54b)", "1.87113", _fmt(esc.M_inf, digits=6),
            f"{T.M_solver:.12f} (exact: 1/gamma = 0.6)",
            "Every solution of (8) has M = (1 - 1/tau)/(gamma delta); the composite "
            f"formula gains {esc.M_inf / 0.6:.2f} times the momentum the pressure can supply."),
        Row("E_inf / E_a_inf, smooth (section 4)", "3.07", _fmt(2 * fac * esc.E_inf / 0.5, digits=4),
            _fmt(2 * fac * T.E_inf / 0.5, 2 * fac * T.E_err / 0.5, digits=6),
            "For smooth spheres E_a of (58) equals the energy bound of every solution of (8), "
            "so the model's ratio is below 1; the composite's 3.07 breaks the bound."),
        Row("tau at which E = E_a, smooth (Fig. 8)", "7",
            _fmt(_crossing_tau(GAMMA_SMOOTH, 4.0 / 3.0), digits=5),
            f"none: E/E_a <= {ratio_max:.3f} for tau <= {fr.tau[-1]:.3g}",
            "The composite energy crosses the bound; the model's never can."),
    ]


def _rows_escaping_mass(study: Study, kappa: float) -> list:
    """h_m at e = 0.9 for smooth and rough spheres (Fig. 7) and their ratio."""
    rows, hm = [], {}
    for beta, paper, name in ((-1.0, "about 6", "smooth"), (1.0, "about 12", "rough, beta = 1")):
        n = scene_numbers(study, 0.9, beta, kappa)
        hm[beta] = n
        rows.append(Row(f"h_m at e = 0.9, {name} (Fig. 7)", paper, _fmt(n["h_m_comp"], digits=4),
                        _fmt(n["h_m_model"], n["h_m_err"], digits=6),
                        f"Monolayers that effectively escape, (56): the composite formula gives "
                        f"{n['h_m_comp']:.2f}, the model {n['h_m_model']:.2f}, "
                        f"{100 * (1 - n['h_m_model'] / n['h_m_comp']):.0f} % fewer."))
    rows.append(Row("h_m rough / h_m smooth at e = 0.9", "about 2",
                    _fmt(hm[1.0]["h_m_comp"] / hm[-1.0]["h_m_comp"], digits=3),
                    _fmt(hm[1.0]["h_m_model"] / hm[-1.0]["h_m_model"], digits=3),
                    "Rough particles keep more of their energy (part of it in rotation) and lose "
                    "less; the model confirms the trend with a smaller factor."))
    return rows


def _rows_closure(Fint, kappa: float) -> list:
    """Closure properties (Fig. 4) and the minimum of k_E at e = 1 (Fig. 5)."""
    b = np.linspace(-0.95, 0.95, 381)
    c1 = coefficients(1.0, b, kappa)
    kE_c = np.asarray(an.escape(c1.gamma).k_E) / c1.delta
    kE_s = Fint(c1.gamma)[0] / c1.delta / c1.U_esc ** 2
    b_c, b_s = float(b[np.argmin(kE_c)]), float(b[np.argmin(kE_s)])
    return [
        Row("U_esc, smooth (Fig. 4)", "3", _fmt(coefficients(1.0, -1.0).U_esc, digits=6), "same",
            "A closure property (13e): no solver involved."),
        Row("U_esc, elastic rough (Fig. 4)", "6", _fmt(coefficients(1.0, 1.0).U_esc, digits=6), "same",
            "A closure property (13e): no solver involved."),
        Row("beta of the minimum of k_E at e = 1 (Fig. 5)", "about 0.2", _fmt(b_c, digits=2),
            _fmt(b_s, digits=2),
            ("Where roughness dissipates most. The minimum of the model's k_E lies at larger "
            "beta than the composite's: the composite overestimates E_inf most for small gamma."
            if b_s > b_c + 0.05 else
            "Where roughness dissipates most; model and composite agree on the place.")
        + " Model: E_inf from the shipped table (expwave.terminal)."),
    ]


def _rows_scene(study: Study, scene: dict) -> list:
    """E_inf and M_inf of the report's scene."""
    n = scene_numbers(study, scene["e"], scene["beta"], scene["kappa"])
    if not n:
        return []
    name = f"e = {scene['e']:g}, beta = {scene['beta']:g}"
    return [Row(f"E_inf for the scene ({name})", "-", _fmt(n["E_comp"], digits=5),
                _fmt(n["E_model"], n["E_err"], digits=7),
                "(1/2) int u^2 dh: energy per unit area in units of m a_0^2/sigma^2."),
            Row(f"M_inf for the scene ({name})", "-", _fmt(n["M_comp"], digits=5),
                _fmt(n["M_model"], digits=6),
                "Exact for (8): 1/(gamma delta), momentum per unit area in m a_0/sigma^2."),
            Row(f"h_m for the scene ({name})", "-", _fmt(n["h_m_comp"], digits=5),
                _fmt(n["h_m_model"], n["h_m_err"], digits=7),
                "M_inf^2/(2 E_inf) (56), in monolayers: the mass that, moving at one speed, "
                "carries the terminal momentum and energy.")]


def _rows_tail_and_ratio(tail, Fint) -> list:
    """The tail correction (17b) at one point, and E_inf composite / model."""
    rows = []
    if tail:
        r = tail[0]
        i = int(np.searchsorted(r["h"], 0.01))
        coarse = np.interp(r["h"][i], r["h_coarse"], r["du_solver_coarse"])
        rows.append(Row(f"tail correction (17b) at t = {r['t']:g}, h = {r['h'][i]:.3g}, delta = 1",
                        "small, O(h delta ln t)", f"{r['du_tail'][i]:+.3g} (u_T - u_c)",
                        f"{r['du_solver'][i]:+.3g} (u - u_c); half resolution {coarse:+.3g}",
                        "The printed correction has the opposite sign to the model's deviation and "
                        "is far smaller: near the tail the gas is slower than classical by a "
                        "first-order amount in delta, not O(h)."))
    ratios = "; ".join(f"{an.escape(g).E_inf / float(Fint(g)[0]):.3g} at gamma = {g:.4g}"
                       for g in (1.2, 4.0 / 3.0, 1.5, GAMMA_SMOOTH))
    rows.append(Row("E_inf composite / E_inf model", "-", "-", ratios,
                    "The composite formula overestimates the terminal energy, more so the "
                    "closer gamma is to 1. Model: E_inf from the shipped table (expwave.terminal)."))
    return rows


def summary_rows(study: Study, Fint, scene: dict, kappa: float = 0.4, tail=None) -> list:
    """Every row of the summary table (computed, not formatted)."""
    return (_rows_smooth(study) + _rows_escaping_mass(study, kappa) + _rows_closure(Fint, kappa)
            + _rows_scene(study, scene) + _rows_tail_and_ratio(tail, Fint))


def summary_table(rows) -> str:
    """The rows as a Markdown table."""
    lines = ["| quantity | paper | composite formula (expwave) | model (8), solver | "
             "what the difference means |", "| --- | --- | --- | --- | --- |"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


# ---------------------------------------------------------------- figures
def _curves(Fint, es, kappa):
    """k_E, k_M, h_m against beta for each e (composite and model), and at beta = -1."""
    curves, smooth = {}, {}
    for e in es:
        b = F.beta_grid(e, 120, kappa)
        if e == 1.0:
            b = b[1:-1]                       # delta = 0 at beta = +-1: no finite value
        c = coefficients(e, b, kappa)
        g, d, U = np.asarray(c.gamma), np.asarray(c.delta), np.asarray(c.U_esc)
        esc = an.escape(g)
        E_s, E_err = Fint(g)
        curves[e] = {"beta": b, "kE_c": np.asarray(esc.k_E) / d, "kM_c": np.asarray(esc.k_M) / d,
                     "kE_s": E_s / d / U ** 2, "kE_s_err": E_err / d / U ** 2,
                     "kM_s": 1.0 / g / d / U, "hm_c": np.asarray(esc.h_m) / d,
                     "hm_s": _h_m(g, E_s) / d}
        if e < 1.0:
            cs = coefficients(e, -1.0, kappa)
            es_, Es = an.escape(cs.gamma), float(Fint(cs.gamma)[0])
            smooth[e] = {"kE_c": es_.k_E / cs.delta, "kM_c": es_.k_M / cs.delta,
                         "kE_s": Es / cs.delta / cs.U_esc ** 2,
                         "kM_s": 1.0 / (cs.gamma * cs.delta * cs.U_esc),
                         "hm_c": es_.h_m / cs.delta, "hm_s": float(_h_m(cs.gamma, Es)) / cs.delta}
    return curves, smooth


def _fig6_data(Fint, kappa, n=200):
    """E_inf(e) for beta = -1, +1, and why the composite beta = +1 curve has a minimum.

    E_inf = E(gamma(e)) / delta(e). As e falls, 1/delta falls, but gamma(e)
    falls too and E(gamma) grows as gamma -> 1; the minimum is where the two
    logarithmic slopes cancel. Returns (e grid, curves, analysis dict).
    """
    ee = np.linspace(0.05, 0.995, n)
    curves = {}
    for b in (-1.0, 1.0):
        c = coefficients(ee, b, kappa)
        Es, Eerr = Fint(c.gamma)
        curves[b] = {"E_c": np.asarray(an.escape(c.gamma).E_inf) / c.delta, "E_s": Es / c.delta,
                     "E_s_err": Eerr / c.delta, "gamma": np.asarray(c.gamma),
                     "delta": np.asarray(c.delta)}
    r = curves[1.0]
    i, j = int(np.argmin(r["E_c"])), int(np.argmin(r["E_s"]))
    dg = np.gradient(r["gamma"], ee)[i]
    slope_c = np.gradient(np.log(np.asarray(an.escape(r["gamma"]).E_inf)), r["gamma"])[i]
    slope_s = np.gradient(np.log(r["E_s"] * r["delta"]), r["gamma"])[i]
    info = {"e_min": float(ee[i]), "E_min": float(r["E_c"][i]), "gamma": float(r["gamma"][i]),
            "dgamma_de": float(dg), "dln_inv_delta_de": float(np.gradient(-np.log(r["delta"]), ee)[i]),
            "dlnE_dgamma_comp": float(slope_c), "dlnE_dgamma_model": float(slope_s),
            "interior_min": 0 < i < n - 1, "depth_comp": float(1.0 - r["E_c"][i] / r["E_c"][0]),
            "e_min_model": float(ee[j]), "depth_model": float(1.0 - r["E_s"][j] / r["E_s"][0]),
            "err_model": float(np.max(r["E_s_err"] / r["E_s"]))}
    return ee, curves, info


def _fig8_data(fr):
    """Fig. 8 in one energy unit (m a_0^2/sigma^2): composite, E_a (= the bound), model."""
    to_unit = 1.0 / (2.0 * an.ENERGY_FACTOR_SMOOTH)        # E_0 = m a_0^2 / (2 * 5/9)
    E_comp = an.paper_energy(fr.t, GAMMA_SMOOTH, 1.0, 4.0 / 3.0) * to_unit
    E_a = an.approx_energy(fr.t, 1.0) * to_unit
    return fr.tau, E_comp, E_a, fr.kinetic, _crossing_tau(GAMMA_SMOOTH, 4.0 / 3.0)


def _profile_run(study, sc):
    """The run behind the profiles and errors: the scene's gamma (or 5/3)."""
    g = float(sc.gamma) if (sc.valid and 1.0 < sc.gamma <= GAMMA_SMOOTH) else GAMMA_SMOOTH
    return study.field_run(g), study.run(g, [2.0, 5.0, 20.0, 100.0])


def make_figures(study: Study, Fint, sc, kappa: float = 0.4):
    """Every figure of the report: a list of (file name, Figure, facts for the caption)."""
    fr = study.field_run(GAMMA_SMOOTH)
    curves, smooth = _curves(Fint, F.PAPER_E, kappa)
    ee, c6, info6 = _fig6_data(Fint, kappa)
    run, prof = _profile_run(study, sc)
    ks = list(range(len(prof.t)))
    tail = tail_comparison(study)
    err = study.composite_errors(run, range(1, len(run.t)))
    out = [("fig3_characteristics.png", F.fig3_characteristics(fr), {}),
           ("fig4_escape_velocity.png", F.fig4_escape_velocity(kappa), {}),
           ("fig5_escape_coefficients.png", F.fig5_escape_coefficients(curves, smooth, kappa), {}),
           ("fig6_escape_energy.png", F.fig6_escape_energy(
               ee, {b: c6[b] for b in (-1.0, 1.0)}, kappa,
               (info6["e_min"], info6["E_min"]) if info6["interior_min"] else None), info6),
           ("fig7_escape_mass.png", F.fig7_escape_mass(curves, smooth, kappa=kappa), {}),
           ("fig8_energy.png", F.fig8_energy(*_fig8_data(fr)), {"run": fr}),
           ("profiles.png", F.fig_profiles(prof, ks, [study.composite_fields(prof, k) for k in ks]), {}),
           ("composite_error.png", F.fig_composite_error(err, run.gamma), {"err": err}),
           ("energy_budget.png", F.fig_energy_budget(run), {"run": run}),
           ("tail_expansion.png", F.fig_tail_expansion(tail), {"tail": tail})]
    return out, tail


# ---------------------------------------------------------------- writing
def _captions(facts: dict) -> dict:
    """A caption per figure: what is plotted and what to conclude."""
    from ._captions import captions
    return captions(facts)


def _terminal_summary(n: dict, scene: dict, out: str, nfig: int) -> str:
    """The few lines make report prints at the end."""
    head = (f"expwave report: e = {scene['e']:g}, beta = {scene['beta']:g}, "
            f"kappa = {scene['kappa']:g}")
    if not n:
        return (head + ": the closure is invalid or delta = 0 (E_inf, M_inf, h_m are not finite)\n"
                f"written: {out}/summary.md and {nfig} figures")
    return "\n".join([
        head + f" -> gamma = {n['gamma']:.6g}, delta = {n['delta']:.6g}",
        f"  {'':26s} {'model (8), solver':>22s} {'composite formula':>18s}",
        f"  {'E_inf (m a_0^2/sigma^2)':26s} {_fmt(n['E_model'], n['E_err'], 7):>22s} {n['E_comp']:>18.6g}",
        f"  {'M_inf (m a_0/sigma^2)':26s} {_fmt(n['M_model'], digits=7) + ' (exact)':>22s} {n['M_comp']:>18.6g}",
        f"  {'h_m (monolayers)':26s} {_fmt(n['h_m_model'], n['h_m_err'], 7):>22s} {n['h_m_comp']:>18.6g}",
        f"written: {os.path.join(out, 'summary.md')} and {nfig} figures in {out}/"])


def _summary_markdown(scene, sc, table, summary, captions, study, grid, names) -> str:
    from .._core import version
    brackets = "\n".join(
        f"| {T.gamma:.4g} | {T.solver['KE_last']:.9f} | {T.E_inf:.9f} ± {T.E_err:.1g} | "
        f"{T.solver['U_last']:.9f} |"
        for T in (study.terminal(g) for g in (grid[0], 4.0 / 3.0, GAMMA_SMOOTH)))
    figs = "\n\n".join(f"### {name}\n\n![{name}]({name})\n\n{captions.get(name, '')}" for name in names)
    runs = "\n".join(f"- {m}" for m in study.log)
    res = "/".join(str(n) for n in study.terminal_resolutions())
    tau = study.terminal_tau
    return f"""# expwave report

Scene: e = {scene['e']:g}, beta = {scene['beta']:g}, kappa = {scene['kappa']:g} (gamma = {sc.gamma:.6g}, delta = {sc.delta:.6g}).
expwave {version}, Python {platform.python_version()}, NumPy {np.__version__}.

Units. The variables are those of (7). Energies are per unit area in units
of m a_0^2/sigma^2, which is (1/2) int u^2 dh; momenta per unit area in
units of m a_0/sigma^2, int |u| dh. The mass coordinate h counts
*monolayers*: one unit of h is one particle per sigma^2 of area, as the paper
counts (a close-packed layer holds 2/sqrt(3) = 1.155 of them).

## Closure

{table}

## The paper's numbers, the composite formula and the model (8)

The composite column evaluates the paper's formulas (41)-(60) with expwave's
quadrature (errors below 1e-10). The model column is the finite-volume solver
of (8), the reference. The rows on smooth spheres, on h_m at e = 0.9 and on
the scene come from fresh runs of this report ({res} cells to tau =
{tau:.3g}, extrapolated in resolution and in tau as `expwave.tables.solve_terminal`
does; the error compares two Richardson pairs and adds the extrapolation in
tau; a bracket follows the table). The rows on the minimum of k_E
and on the ratio of E_inf composite / model, like Figs. 5-7, take the
model's E_inf from the shipped table `expwave.terminal`. The ratio
E_inf / E_a_inf is a pure number.

{summary}

Brackets of the terminal energy (delta = 1, m a_0^2/sigma^2; fresh runs).
The kinetic energy at tau_max, extrapolated in the resolution, is a lower
bound (KE only grows: every cell expands); the same plus the internal energy
left and the energy the head still sweeps in is an upper bound (both up to
the resolution error, which the estimate's error includes). The estimate
must lie between them:

| gamma | lower bound | estimate | upper bound |
| --- | --- | --- | --- |
{brackets}

## Figures

{figs}

## Solver runs (delta = 1, shared between figures)

{runs}
"""


def _particle_part(out: str, summary_path: str, log) -> list:
    """The particles' answer (DSMC against the model and the composite
    formula), appended to the summary; returns the files it wrote."""
    from .particles import particle_study
    log.part("particle simulation (DSMC) against the model")
    md, captions = particle_study(out, budget="report", with_captions=True)
    log.part(None)
    with open(summary_path, "a") as f:
        f.write("\n## The particle simulation against the model\n\n"
                "DSMC of the same dilute gas of inelastic rough spheres "
                "(docs/dsmc.md) against the model (8), run with the closure's "
                "delta and with the particles' own cooling rate, and the "
                "composite formula.\n\n" + md)
        for n in captions:
            f.write(f"\n![{n}]({n})\n\n{captions[n]}\n")
    return [os.path.join(out, n) for n in captions]


def _md_part(out: str, summary_path: str, sc, log) -> list:
    """Molecular dynamics against phi0 (expwave.report.md: a small table and
    md_answer.png), appended to the summary; returns the files it wrote."""
    from . import md as RM
    from ._captions import md_caption
    log.part("molecular dynamics against phi0")
    name = "md_answer.png"
    try:
        _, res = RM.md_figure(os.path.join(out, name),
                              e=float(sc.e), beta=float(sc.beta), kappa=float(sc.kappa))
    except (RuntimeError, ValueError) as exc:     # a closure MD refuses, or a collapse
        log.part(None)
        with open(summary_path, "a") as f:
            f.write(f"\n## Molecular dynamics against the solid fraction\n\nNot run: {exc}\n")
        return []
    log.part(None)
    with open(summary_path, "a") as f:
        f.write("\n## Molecular dynamics against the solid fraction\n\n"
                "Event-driven hard spheres (expwave.md, docs/md.md) in small columns, "
                "beside the dense and dilute models and the dilute DSMC; errors are "
                "standard errors over replicas:\n\n" + RM.format_table(res)
                + f"\n\n![{name}]({name})\n\n{md_caption(res)}\n")
    return [os.path.join(out, name)]


def _md_profiles_part(out: str, summary_path: str, log) -> list:
    """MD, the Enskog DSMC and the dense model's profiles at tau = 10
    (md_profiles.png, from the shipped file: no runs); returns the file."""
    from . import md as RM
    log.part("molecular dynamics profiles")
    name = "md_profiles.png"
    _, d = RM.md_profiles_figure(os.path.join(out, name))
    log.part(None)
    with open(summary_path, "a") as f:
        f.write(f"\n![{name}]({name})\n\n{RM.md_profiles_caption(d)}\n")
    return [os.path.join(out, name)]


def _dense_part(out: str, summary_path: str, log) -> list:
    """E_inf and h_m of the dense model against phi0, and the dense
    particles beside it (dense_answer.png, from the shipped numbers: no
    runs), appended to the summary; returns the file."""
    from ._captions import dense_caption
    from .dense import report_figure
    log.part("the dense gas against phi0")
    name = "dense_answer.png"
    _, facts = report_figure(os.path.join(out, name))
    log.part(None)
    with open(summary_path, "a") as f:
        f.write("\n## The dense gas against the solid fraction\n\n"
                f"![{name}]({name})\n\n{dense_caption(facts)}\n")
    return [os.path.join(out, name)]


def _transport_part(out: str, summary_path: str, log) -> list:
    """KE(tau) of the particles and the continuum models (transport.png,
    about 4 s of CPU), appended to the summary; returns the file."""
    from .transport import caption, transport_figure
    log.part("continuum models against the particles")
    path, facts = transport_figure(os.path.join(out, "transport.png"))
    log.part(None)
    with open(summary_path, "a") as f:
        f.write("\n## The continuum models against the particles\n\n"
                f"![transport.png](transport.png)\n\n{caption(facts)}\n")
    return [path]


def _layer_section(path, out, sc, layer, bottom, scene_si, layers, quick) -> list:
    """Append the scene in SI and the finite layers to summary.md; returns
    the figure written (if any)."""
    from . import layers as RL
    written, parts = [], []
    if scene_si is not None:
        parts.append("## The scene in SI units\n\n```\n" + scene_si.describe() + "\n```\n")
    if float(sc.delta) > 0 and (layers or layer is not None):
        cells = 60 if quick else RL.CELLS
        Ls = tuple(RL.TABLE_LAYERS) + (() if layer is None or bottom != "wall"
                                       or float(layer) in RL.TABLE_LAYERS else (float(layer),))
        rows = RL.layer_table(sc, layers=Ls, cells=cells)
        if layer is not None and bottom == "vacuum":
            rows.append(RL.layer_escape(sc, float(layer), "vacuum", cells=cells))
        text = ["## Finite layers: what escapes\n",
                "Terminal escaped momentum M_inf (the wall's impulse), energy E_inf and mass "
                "h_m = M_inf^2/(2 E_inf) of layers on a wall and free layers of this closure, "
                "from the solver of the finite layer (docs/solver.md, \"Finite layers\"; "
                f"runs at {cells} and {2 * cells} cells, the difference plus the kinetic energy "
                "still to come as the error):\n", "```", RL.format_table(rows), "```\n"]
        if layers:
            name = "layers_escape.png"
            RL.figure_escape_vs_layer(sc, os.path.join(out, name),
                                      layers=RL.FIGURE_LAYERS[::4] if quick else RL.FIGURE_LAYERS,
                                      cells=cells if quick else RL.CELLS // 2)
            written.append(os.path.join(out, name))
            text.append(f"![{name}]({name})\n\nEscaped mass and energy against the layer's "
                        "mass L, wall and free bottom, beside the half space's values.\n")
            text += _gravity_text(sc, out, written, quick)
        parts.append("\n".join(text))
    if parts:
        with open(path, "a") as f:
            f.write("\n" + "\n".join(parts))
    return written


def _gravity_text(sc, out: str, written: list, quick: bool) -> list:
    """The figure of a layer of 10 monolayers released on a floor in
    gravity (expwave.report.gravity) and its paragraph."""
    from . import gravity as RG
    name = "gravity_shells.png"
    _, sols = RG.shell_figure(os.path.join(out, name), e=float(sc.e), beta=float(sc.beta),
                              kappa=float(sc.kappa), cells=40 if quick else 100)
    written.append(os.path.join(out, name))
    t_c = {g: s.info.get("collapse", {}).get("t") for g, s in sols.items()}
    collapse = ", ".join(f"t = {t:.3g} at g = {g:g}" for g, t in t_c.items() if t is not None)
    return ["## A layer released in gravity\n",
            f"![{name}]({name})\n\nHeights above the floor of mass shells h, of the top "
            "and of the centre of mass of a uniform layer of 10 monolayers released on a "
            "wall in gravity (solver, docs/solver.md section 9; g in the units of (7)). "
            "The dilute model compacts at the floor without limit: the run stops where "
            "the density exceeds 1e6" + (f" ({collapse})" if collapse else "") + ". "
            "Markers: the particles, to the collapse of the model at 100 cells, where the "
            "scene is theirs (e = 0.9 smooth; " + RG.shipped_shells()["meta"]["source"] + ").\n"
            ] + _vibrated_text(out, written)


def _vibrated_text(out: str, written: list) -> list:
    """The vibrated layer's answer (vibrated_answer.png, from the shipped
    file: no runs) and its paragraph."""
    from . import vibrated as RV
    name = "vibrated_answer.png"
    _, d = RV.vibrated_figure(os.path.join(out, name))
    written.append(os.path.join(out, name))
    return ["## The vibrated layer: model, particles and spheres\n",
            f"![{name}]({name})\n\n{RV.vibrated_caption(d)}\n"]


def run_report(e: float = 0.9, beta: float = -1.0, kappa: float = 0.4,
               out: str = "report", quick: bool = False, verbose: bool = False,
               particles: Optional[bool] = None, layer=None, bottom: str = "wall",
               scene_si=None, layers: bool = True, md: Optional[bool] = None,
               dense: Optional[bool] = None) -> dict:
    """Write the report for one scene into *out*; returns what it wrote.

    Parameters
    ----------
    e, beta, kappa : float
        The scene (validated as in :func:`expwave.coefficients`).
    out : str
        Output folder (created).
    quick : bool
        Coarser solver runs (for tests); the numbers are then less accurate.
    verbose : bool
        Also print the closure table and the whole summary table.
    particles : bool, optional
        Run the particle simulation's part (``particle_study`` of
        :mod:`expwave.report.particles` at its report budget, about a minute
        on 2 cores) and append its table and figures to the summary.
        Default: all but quick reports.
    layer, bottom : float or None, str
        A finite layer of the scene (monolayers) and its bottom: its escape
        rows are added to the section on finite layers.
    scene_si : expwave.Scene, optional
        The scene in SI units (``python -m expwave report --diameter ...``):
        its description goes into the summary.
    layers : bool
        Write the section on finite layers (``expwave.report.layers``: the
        table for 5, 10, 20 monolayers and ``layers_escape.png``).
    md : bool, optional
        Write the section on molecular dynamics (``expwave.report.md``: its
        table and ``md_answer.png``, about 5 s of CPU). Default: all but
        quick reports.
    dense : bool, optional
        Write the section on the dense gas (``expwave.report.dense``:
        ``dense_answer.png`` from the shipped numbers, no runs, under a
        second of CPU). Default: all but quick reports.

    Returns
    -------
    dict with "files" (paths written), "rows" (:class:`Row` list), "study",
    "scene" (:func:`scene_numbers` of the scene) and "captions".
    """
    log = _Log()
    scene = {"e": e, "beta": beta, "kappa": kappa}
    table = coefficient_table(e, beta, kappa)     # validates the scene
    sc = coefficients(e, beta, kappa)
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "summary.md")
    study = (Study(cells=200, terminal_cells=400, terminal_tau=1e8, progress=log) if quick
             else Study(progress=log))
    res = _main_part(study, scene, sc, table, out, path, log, quick)
    written = res["files"]
    if layers or scene_si is not None or layer is not None:
        log.part("finite layers")
        written += _layer_section(path, out, sc, layer, bottom, scene_si, layers, quick)
        log.part(None)
    if particles if particles is not None else not quick:
        written += _particle_part(out, path, log)
        written += _transport_part(out, path, log)
    if md if md is not None else not quick:
        written += _md_part(out, path, sc, log)
        written += _md_profiles_part(out, path, log)
    if dense if dense is not None else not quick:
        written += _dense_part(out, path, log)
    _append_timing(path, log.parts, log.close())
    if verbose:
        print("Closure coefficients\n" + table + "\n\n" + summary_table(res["rows"]), flush=True)
    nfig = sum(1 for w in written if w.endswith(".png"))
    print(_terminal_summary(res["scene"], scene, out, nfig), flush=True)
    res.update(files=written, study=study)
    return res


def _main_part(study, scene, sc, table, out, path, log, quick) -> dict:
    """The figures and summary.md of the half space; returns "files",
    "rows", "scene" (:func:`scene_numbers`) and "captions"."""
    kappa = scene["kappa"]
    grid = GAMMA_GRID[::2] + (GAMMA_GRID[-1],) if quick else GAMMA_GRID
    log.part("solver: field run")
    study.field_run(GAMMA_SMOOTH)
    Fint = table_curve                            # Figs. 5-7: the shipped table
    log.part("figures")
    figs, tail = make_figures(study, Fint, sc, kappa)
    written = [F.save(fig, os.path.join(out, name)) for name, fig, _ in figs]
    log.part("summary")
    rows = summary_rows(study, Fint, scene, kappa, tail)
    facts = {name: f for name, _, f in figs}
    facts.update(study=study, rows={r.quantity: r for r in rows})
    captions = _captions(facts)
    for name in ("fig5_escape_coefficients.png", "fig6_escape_energy.png", "fig7_escape_mass.png"):
        captions[name] = captions.get(name, "") + " " + table_source()
    with open(path, "w") as f:
        f.write(_summary_markdown(scene, sc, table, summary_table(rows), captions, study, grid,
                                  [name for name, _, _ in figs]))
    log.part(None)
    return {"files": written + [path], "rows": rows, "captions": captions,
            "scene": scene_numbers(study, scene["e"], scene["beta"], kappa)}


def _append_timing(path, parts, total):
    """The time of every part, and the total, at the end of summary.md."""
    lines = ["", "## Time per part (s)", "", "| part | seconds |", "| --- | --- |"]
    lines += [f"| {name} | {sec:.2f} |" for name, sec in parts]
    lines.append(f"| total | {total:.2f} |")
    with open(path, "a") as f:
        f.write("\n".join(lines) + "\n")
