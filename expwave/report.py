"""The report: the paper's figures and numbers, composite formula against the model.

``make report`` (``python -m expwave report``) runs :func:`run_report` on the
default scene (smooth spheres, e = 0.9) and writes into ``report/``:

- ``fig3_characteristics.png`` ... ``fig8_energy.png``: the paper's Figs. 3-8,
  each with the model's true answer (the solver) overlaid where it differs;
- ``profiles.png``, ``composite_error.png``, ``energy_budget.png``: beyond
  the paper;
- ``summary.md``: every number the paper states beside the composite
  formula's value and the model's (solver) value with its error.

Solver runs are shared between figures (:class:`expwave.analyses.Study`) and
use the scaled variables delta = 1, so that one run per gamma serves every
closure with that gamma.
"""
from __future__ import annotations

import math
import os
import platform
import sys
import time

import numpy as np

from . import analytic as an
from . import figures as F
from .analyses import GAMMA_SMOOTH, Study, tail_comparison
from .coefficients import beta_min, coefficients

__all__ = ["run_report", "coefficient_table", "summary_table", "DEFAULT_SCENE"]

DEFAULT_SCENE = {"e": 0.9, "beta": -1.0, "kappa": 0.4}

#: gamma grid of the terminal-energy runs (Figs. 5-7 interpolate between
#: them); it spans every valid closure of e in [0.05, 1] plotted here.
GAMMA_GRID = (1.12, 1.16, 1.20, 1.24, 1.28, 1.32, 1.36, 1.42, 1.48, 1.54, 1.60, 5.0 / 3.0)


class _Log:
    """Progress lines with the elapsed time, and per-part timings."""

    def __init__(self, stream=sys.stdout):
        self.t0 = time.perf_counter()
        self.stream = stream
        self.parts = []
        self._part = None

    def __call__(self, msg):
        print(f"[{time.perf_counter() - self.t0:7.1f} s] {msg}", file=self.stream, flush=True)

    def part(self, name):
        now = time.perf_counter()
        if self._part is not None:
            self.parts.append((self._part[0], now - self._part[1]))
        self._part = (name, now) if name else None
        if name:
            self(name)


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


def _fmt(v, err=None, digits=5):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    if err is None:
        return f"{v:.{digits}g}"
    return f"{v:.{digits}g} ± {err:.1g}"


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


def _curves(study, Fint, es, kappa):
    """k_E, k_M, h_m against beta for each e: composite and solver."""
    curves, smooth = {}, {}
    for e in es:
        b = F.beta_grid(e, 120, kappa)
        if e == 1.0:
            b = b[1:-1]                       # delta = 0 at beta = +-1: no finite value
        c = coefficients(e, b, kappa)
        g, d, U = np.asarray(c.gamma), np.asarray(c.delta), np.asarray(c.U_esc)
        esc = an.escape(g)
        E_s, E_err = Fint(g)
        M_s = 1.0 / g                         # exact for (8)
        curves[e] = {"beta": b,
                     "kE_c": np.asarray(esc.k_E) / d, "kM_c": np.asarray(esc.k_M) / d,
                     "kE_s": E_s / d / U ** 2, "kE_s_err": E_err / d / U ** 2,
                     "kM_s": M_s / d / U,
                     "hm_c": np.asarray(esc.h_m) / d, "hm_s": M_s ** 2 / (2 * E_s) / d,
                     "hm_s_err": M_s ** 2 / (2 * E_s) / d * E_err / E_s}
        if e < 1.0:
            cs = coefficients(e, -1.0, kappa)
            es_ = an.escape(cs.gamma)
            Es, Es_err = Fint(cs.gamma)
            smooth[e] = {"kE_c": es_.k_E / cs.delta, "kM_c": es_.k_M / cs.delta,
                         "kE_s": float(Es) / cs.delta / cs.U_esc ** 2,
                         "kM_s": 1.0 / (cs.gamma * cs.delta * cs.U_esc),
                         "hm_c": es_.h_m / cs.delta,
                         "hm_s": (1 / cs.gamma) ** 2 / (2 * float(Es)) / cs.delta}
    return curves, smooth


def summary_table(study, Fint, scene, kappa=0.4, tail=None):
    """Rows: the paper's numbers, the composite formula's, the model's."""
    rows = []
    Ts = study.terminal(GAMMA_SMOOTH)
    esc = an.escape(GAMMA_SMOOTH)
    fac = an.ENERGY_FACTOR_SMOOTH
    rows.append(("E_inf delta, smooth spheres (54a)", "1.38326", _fmt(esc.E_inf, digits=6),
                 _fmt(Ts.E_inf, Ts.E_err, digits=7),
                 f"The model's terminal energy is {esc.E_inf / Ts.E_inf:.2f} times smaller: "
                 f"the composite value is a property of formula (41), not of (8)."))
    rows.append(("M_inf delta, smooth spheres (54b)", "1.87113", _fmt(esc.M_inf, digits=6),
                 f"{Ts.M_solver:.12f} (exact: 1/gamma = 0.6)",
                 "Every solution of (8) has M = (1 - 1/tau)/(gamma delta); the composite "
                 f"formula gains {esc.M_inf / 0.6:.2f} times the momentum the pressure can supply."))
    ratio_c = 2 * fac * esc.E_inf / 0.5
    ratio_s, ratio_err = 2 * fac * Ts.E_inf / 0.5, 2 * fac * Ts.E_err / 0.5
    rows.append(("E_inf / E_a_inf, smooth (section 4)", "3.07", _fmt(ratio_c, digits=4),
                 _fmt(ratio_s, ratio_err, digits=6),
                 "For smooth spheres E_a of (58) equals the energy bound of every solution of (8), "
                 "so the model's ratio is below 1; the composite's 3.07 breaks the bound."))
    cross = _crossing_tau(GAMMA_SMOOTH, 4.0 / 3.0)
    fr = study.field_run(GAMMA_SMOOTH)
    ratio_max = float(np.max(2 * fac * fr.kinetic / np.maximum(an.approx_energy(fr.t, 1.0), 1e-300)))
    rows.append(("tau at which E = E_a, smooth (Fig. 8)", "7", _fmt(cross, digits=5),
                 f"none: E/E_a <= {ratio_max:.3f} for tau <= {fr.tau[-1]:.3g}",
                 "The composite energy crosses the bound; the model's never can."))
    def direct(gamma):
        """The terminal energy from its own runs (no interpolation)."""
        T = study.terminal(float(gamma))
        return T.E_inf, T.E_err

    for beta, paper, name in ((-1.0, "about 6", "smooth"), (1.0, "about 12", "rough, beta = 1")):
        c = coefficients(0.9, beta, kappa)
        e_c = an.escape(c.gamma)
        E_s, E_err = direct(c.gamma)
        hm_s = (1 / c.gamma) ** 2 / (2 * float(E_s)) / c.delta
        hm_c = e_c.h_m / c.delta
        rows.append((f"h_m at e = 0.9, {name} (Fig. 7)", paper, _fmt(hm_c, digits=4),
                     _fmt(hm_s, hm_s * float(E_err) / float(E_s), digits=6),
                     f"Monolayers that effectively escape, (56): the composite formula gives "
                     f"{hm_c:.2f}, the model {hm_s:.2f}, {100 * (1 - hm_s / hm_c):.0f} % fewer."))
    c_s, c_r = coefficients(0.9, -1.0, kappa), coefficients(0.9, 1.0, kappa)
    Es_s, _ = direct(c_s.gamma)
    Es_r, _ = direct(c_r.gamma)
    comp_ratio = (an.escape(c_r.gamma).h_m / c_r.delta) / (an.escape(c_s.gamma).h_m / c_s.delta)
    mod_ratio = ((1 / c_r.gamma) ** 2 / (2 * float(Es_r)) / c_r.delta) / \
                ((1 / c_s.gamma) ** 2 / (2 * float(Es_s)) / c_s.delta)
    rows.append(("h_m rough / h_m smooth at e = 0.9", "about 2", _fmt(comp_ratio, digits=3),
                 _fmt(mod_ratio, digits=3),
                 "Rough particles keep more of their energy (part of it in rotation) and lose less; "
                 "the model confirms the trend with a smaller factor."))
    rows.append(("U_esc, smooth (Fig. 4)", "3", _fmt(coefficients(1.0, -1.0).U_esc, digits=6), "same",
                 "A closure property (13e): no solver involved."))
    rows.append(("U_esc, elastic rough (Fig. 4)", "6", _fmt(coefficients(1.0, 1.0).U_esc, digits=6), "same",
                 "A closure property (13e): no solver involved."))
    b = np.linspace(-0.95, 0.95, 381)
    c1 = coefficients(1.0, b, kappa)
    kE_c = np.asarray(an.escape(c1.gamma).k_E) / c1.delta
    E1, _ = Fint(c1.gamma)
    kE_s = E1 / c1.delta / c1.U_esc ** 2
    rows.append(("beta of the minimum of k_E at e = 1 (Fig. 5)", "about 0.2",
                 _fmt(float(b[np.argmin(kE_c)]), digits=2), _fmt(float(b[np.argmin(kE_s)]), digits=2),
                 "Where roughness dissipates most. The minimum of the model's k_E lies at larger "
                 "beta than the composite's: the composite overestimates E_inf most for small gamma."
                 if b[np.argmin(kE_s)] > b[np.argmin(kE_c)] + 0.05 else
                 "Where roughness dissipates most; model and composite agree on the place."))
    # the scene itself
    sc = coefficients(scene["e"], scene["beta"], kappa)
    if sc.valid and sc.delta > 0 and 1.12 <= sc.gamma <= GAMMA_SMOOTH:
        e_c = an.escape(sc.gamma)
        E_s, E_err = direct(sc.gamma)
        name = f"e = {scene['e']:g}, beta = {scene['beta']:g}"
        rows.append((f"E_inf for the scene ({name})", "-", _fmt(e_c.E_inf / sc.delta, digits=5),
                     _fmt(float(E_s) / sc.delta, float(E_err) / sc.delta, digits=7),
                     "(1/2) int u^2 dh, units of a_0^2 per unit h."))
        rows.append((f"M_inf for the scene ({name})", "-", _fmt(e_c.M_inf / sc.delta, digits=5),
                     _fmt(1 / (sc.gamma * sc.delta), digits=6), "Exact for (8): 1/(gamma delta)."))
    if tail:
        r = tail[0]
        i = int(np.searchsorted(r["h"], 0.01))
        rows.append((f"tail correction (17b) at t = {r['t']:g}, h = {r['h'][i]:.3g}, delta = 1",
                     "small, O(h delta ln t)", f"{r['du_tail'][i]:+.3g} (u_T - u_c)",
                     f"{r['du_solver'][i]:+.3g} (u - u_c); half resolution {np.interp(r['h'][i], r['h_coarse'], r['du_solver_coarse']):+.3g}",
                     "The printed correction has the opposite sign to the model's deviation and is far "
                     "smaller: near the tail the gas is slower than classical by a first-order amount in "
                     "delta, not O(h)."))
    ratios = []
    for g in (1.2, 4.0 / 3.0, 1.5, GAMMA_SMOOTH):
        E_s, E_err = Fint(g)
        ratios.append(f"{an.escape(g).E_inf / float(E_s):.3g} at gamma = {g:.4g}")
    rows.append(("E_inf composite / E_inf model", "-", "-", "; ".join(ratios),
                 "The composite formula overestimates the terminal energy, more so the "
                 "closer gamma is to 1."))
    lines = ["| quantity | paper | composite formula (expwave) | model (8), solver | what the difference means |",
             "| --- | --- | --- | --- | --- |"]
    for r in rows:
        lines.append("| " + " | ".join(r) + " |")
    return "\n".join(lines), rows


def run_report(e: float = 0.9, beta: float = -1.0, kappa: float = 0.4,
               out: str = "report", quick: bool = False) -> dict:
    """Write the report for one scene into *out*; returns what it wrote.

    Parameters
    ----------
    e, beta, kappa : float
        The scene (validated as in :func:`expwave.coefficients`).
    out : str
        Output folder (created).
    quick : bool
        Coarser solver runs (for tests); the numbers are then less accurate.
    """
    import expwave
    log = _Log()
    scene = {"e": e, "beta": beta, "kappa": kappa}
    log.part("closure")
    table = coefficient_table(e, beta, kappa)     # validates the scene
    sc = coefficients(e, beta, kappa)
    os.makedirs(out, exist_ok=True)
    print("Closure coefficients\n" + table, flush=True)
    if quick:
        study = Study(cells=200, terminal_cells=400, terminal_tau=1e8, progress=log)
        grid = GAMMA_GRID[::2] + (GAMMA_GRID[-1],)
    else:
        study = Study(progress=log)
        grid = GAMMA_GRID
    written = []

    log.part("solver: smooth-sphere field run")
    fr = study.field_run(GAMMA_SMOOTH)
    log.part("solver: terminal energies on the gamma grid")
    _, Fint = study.terminal_curve(grid)

    log.part("figures 3-8")
    written.append(F.save(F.fig3_characteristics(fr), os.path.join(out, "fig3_characteristics.png")))
    written.append(F.save(F.fig4_escape_velocity(kappa), os.path.join(out, "fig4_escape_velocity.png")))
    curves, smooth = _curves(study, Fint, F.PAPER_E, kappa)
    written.append(F.save(F.fig5_escape_coefficients(curves, smooth), os.path.join(out, "fig5_escape_coefficients.png")))
    ee = np.linspace(0.05, 0.995, 80)
    c6 = {}
    for b6 in (-1.0, 1.0):
        c = coefficients(ee, b6, kappa)
        Es, Eerr = Fint(c.gamma)
        c6[b6] = {"E_c": np.asarray(an.escape(c.gamma).E_inf) / c.delta, "E_s": Es / c.delta,
                  "E_s_err": Eerr / c.delta}
    written.append(F.save(F.fig6_escape_energy(ee, c6), os.path.join(out, "fig6_escape_energy.png")))
    written.append(F.save(F.fig7_escape_mass(curves, smooth), os.path.join(out, "fig7_escape_mass.png")))
    tau8 = fr.tau
    E_comp = an.paper_energy(fr.t, GAMMA_SMOOTH, 1.0, 4.0 / 3.0)
    E_a = an.approx_energy(fr.t, 1.0)
    E_sol = 2 * an.ENERGY_FACTOR_SMOOTH * fr.kinetic
    cross = _crossing_tau(GAMMA_SMOOTH, 4.0 / 3.0)
    written.append(F.save(F.fig8_energy(tau8, E_comp, E_a, E_sol, cross), os.path.join(out, "fig8_energy.png")))

    log.part("beyond the paper: profiles, composite error, energy budget")
    run = study.field_run(float(sc.gamma)) if (sc.valid and sc.gamma <= GAMMA_SMOOTH) else fr
    ks = [int(np.argmin(np.abs(run.tau - t))) for t in (2.0, 5.0, 20.0, 100.0)]
    fields = [study.composite_fields(run, k) for k in ks]
    written.append(F.save(F.fig_profiles(run, ks, fields), os.path.join(out, "profiles.png")))
    err_ks = list(range(1, len(run.t)))
    err = study.composite_errors(run, err_ks)
    written.append(F.save(F.fig_composite_error(err), os.path.join(out, "composite_error.png")))
    written.append(F.save(F.fig_energy_budget(run), os.path.join(out, "energy_budget.png")))
    tail = tail_comparison(study)
    written.append(F.save(F.fig_tail_expansion(tail), os.path.join(out, "tail_expansion.png")))

    log.part("summary")
    summary, rows = summary_table(study, Fint, scene, kappa, tail)
    log.part(None)
    timing = "\n".join(f"| {name} | {sec:.2f} |" for name, sec in log.parts)
    brackets = "\n".join(
        f"| {T.gamma:.4g} | {T.E_lower:.9f} | {T.E_inf:.9f} ± {T.E_err:.1g} | {T.E_upper:.9f} |"
        for T in (study.terminal(g) for g in (grid[0], 4.0 / 3.0, GAMMA_SMOOTH)))
    runs = "\n".join(f"- {m}" for m in study.log)
    text = f"""# expwave report

Scene: e = {e:g}, beta = {beta:g}, kappa = {kappa:g} (gamma = {sc.gamma:.6g}, delta = {sc.delta:.6g}).
expwave {expwave.__version__}, Python {platform.python_version()}, NumPy {np.__version__}.

## Closure

{table}

## The paper's numbers, the composite formula and the model (8)

The composite column evaluates the paper's formulas (41)-(60) with expwave's
quadrature (errors below 1e-10). The model column is the finite-volume solver
of (8), the reference; its error estimate combines two resolutions and the
extrapolation to tau = infinity (a rigorous bracket for the smooth-sphere value
follows the table). Energies are (1/2) int u^2 dh in units of a_0^2, except the ratio to E_a,
which uses the paper's unit (59).

{summary}

Brackets of the terminal energy (delta = 1). The kinetic energy at tau_max,
extrapolated in the resolution, is a lower bound (KE only grows: every cell
expands); the same plus the internal energy left and the energy the head still
sweeps in is an upper bound. The estimate must lie between them:

| gamma | lower bound | estimate | upper bound |
| --- | --- | --- | --- |
{brackets}

## Solver runs (delta = 1, shared between figures)

{runs}

## Time per part (s)

| part | seconds |
| --- | --- |
{timing}

Figures: {", ".join(os.path.basename(p) for p in written)}.
"""
    path = os.path.join(out, "summary.md")
    with open(path, "w") as f:
        f.write(text)
    written.append(path)
    log(f"written: {path}")
    print("\n" + summary, flush=True)
    return {"files": written, "rows": rows, "study": study}
