"""Analyses: the paper's formulas held against the model (8).

The composite solution (42)-(47) and the integral quantities (52)-(60) are
evaluated from their closed forms (module :mod:`expwave.analytic`); the true
answer of the model (8) comes from the finite-volume solver
(:func:`expwave.simulate`), the project's reference.

All solver runs here use the scaled variables of (20): delta = 1, so h = x and
t = tau - 1. By scale invariance (docs/verification.md, "3. Scale invariance") a run at delta = 1
gives every delta: fields are functions of (tau, x), and the energy,
momentum and escaping mass scale as 1/delta. Every closure (e, beta) with the
same gamma therefore shares one solver run, and the figures over e and beta
need only a handful of runs on a gamma grid.

A :class:`Study` memoises the runs of one report, so that figures sharing a
run compute it once.
"""
from __future__ import annotations

import json
import math
import time
from typing import Callable, Dict, Optional, Sequence, Tuple

import numpy as np

from .. import analytic as an
from .._validate import GAMMA_MAX
from ..solver import Solution, simulate, terminal_remainder
from ..tables import Terminal, tau_grid, terminal_from_runs

__all__ = ["Study", "Terminal", "terminal_from_series", "field_error",
           "tail_comparison", "GAMMA_SMOOTH"]

#: Smooth spheres: gamma = 5/3 for every e.
GAMMA_SMOOTH = GAMMA_MAX


def terminal_from_series(tau: np.ndarray, ke: np.ndarray, gamma: float) -> Tuple[float, float, float]:
    """Extrapolate a monotone kinetic-energy series KE(tau) to tau = inf.

    The increments d_k of KE between outputs spaced evenly in ln tau decay
    geometrically at late times, d_{k+1}/d_k = r_k -> r. The remainder after
    the last output is then d_last r/(1 - r). Two estimates bracket it: the
    last observed ratio, and the ratio of the exponent gamma - 1 that the
    intermediate expansion (23a) predicts (u = U_0 + U_1 tau^(1-gamma)),
    whichever of the two is larger being used as the upper one. Their mean is
    the estimate and half their difference its error.

    Returns (estimate, error, fitted exponent p of d ~ tau^-p).
    """
    lt = np.log(tau)
    step = np.diff(lt)
    if not np.allclose(step, step[-1], rtol=1e-6):
        raise ValueError("terminal_from_series needs outputs evenly spaced in ln(tau)")
    d = np.diff(ke)
    if np.any(d[-4:] <= 0):
        # converged to the noise of the discretisation: no remainder to add,
        # and the size of the last changes is the error
        return float(np.max(ke[-5:])), float(np.max(np.abs(d[-4:]))), math.nan
    p = -math.log(d[-1] / d[-2]) / step[-1]       # observed ratio e^(-p step)
    rems = [terminal_remainder(d[-1], rate) for rate in (p * step[-1],
                                                         (gamma - 1.0) * step[-1])
            if rate > 0]
    if not rems:
        raise ValueError("kinetic energy increments do not decay")
    lo, hi = min(rems), max(rems)
    return float(ke[-1] + 0.5 * (lo + hi)), float(0.5 * (hi - lo)), float(p)


def field_error(sol: Solution, k: int, model: np.ndarray, name: str) -> float:
    """Relative L1 difference of a model field from the solver's at output k.

    sum |model - solver| dh / sum |solver| dh over the disturbed region
    h < H(t) (the undisturbed cells agree exactly and are left out).
    """
    h, dh = sol.h[k], sol.dh[k]
    H = an.wave_head(sol.t[k], sol.delta)
    inside = h < H
    ref = getattr(sol, name)[k][inside]
    return float(np.sum(np.abs(model[inside] - ref) * dh[inside])
                 / np.sum(np.abs(ref) * dh[inside]))


class Study:
    """Solver runs of one analysis, each computed once.

    Parameters
    ----------
    cells : int
        Resolution of the field runs (profiles, contours, errors, budget).
    terminal_cells : int
        Middle resolution of the terminal-energy runs, which run at half,
        once and twice it (even, >= 4).
    terminal_tau : float
        Last output of the terminal-energy runs, in [1e4, 1e40] (the solver's
        cost grows only like ln tau, so this can be large).
    progress : callable, optional
        ``progress(message)`` after every run, for a report's log.
    """

    # terminal_cells = 800: with the mesh growing with the head (139 cells
    # per unit of ln tau beyond tau = 10) a run to 1e16 has about 5600
    # cells; 3200 would give 22400 cells and 83 s per run
    def __init__(self, cells: int = 800, terminal_cells: int = 800,
                 terminal_tau: float = 1e16, progress: Optional[Callable[[str], None]] = None):
        self.cells = int(cells)
        self.terminal_cells = int(terminal_cells)
        self.terminal_tau = float(terminal_tau)
        if self.terminal_cells < 4 or self.terminal_cells % 2:
            raise ValueError(f"terminal_cells must be an even integer >= 4, got {terminal_cells}")
        if not 1e4 <= self.terminal_tau <= 1e40:
            raise ValueError(f"terminal_tau must be in [1e4, 1e40], got {terminal_tau}")
        self.progress = progress
        self._runs: Dict[tuple, Solution] = {}
        self._terminal: Dict[float, Terminal] = {}
        self.seconds = 0.0
        self.log = []

    # ------------------------------------------------------------ runs
    def run(self, gamma: float, tau: Sequence[float], cells: Optional[int] = None,
            **options) -> Solution:
        """A memoised solver run at delta = 1 with outputs at tau."""
        tau = np.asarray(tau, dtype=float)
        cells = self.cells if cells is None else int(cells)
        key = (float(gamma), tuple(np.round(tau, 12)), cells,
               tuple(sorted(options.items())))
        if key not in self._runs:
            t0 = time.perf_counter()
            sol = simulate(gamma, 1.0, tau - 1.0, cells=cells, **{"progress": False, **options})
            dt = time.perf_counter() - t0
            self.seconds += dt
            msg = (f"solver: gamma={gamma:.6g} cells={cells} tau_max={tau[-1]:.3g} "
                   f"outputs={len(tau)} steps={sol.steps} ({dt:.2f} s)")
            self.log.append(msg)
            if self.progress:
                self.progress(msg)
            self._runs[key] = sol
        return self._runs[key]

    def field_run(self, gamma: float = GAMMA_SMOOTH, cells: Optional[int] = None) -> Solution:
        """Dense outputs for t in [1e-2, 1e4] (tau up to 1e4 + 1): the run
        behind the contours, profiles, error curves and energy budget."""
        tau = 1.0 + np.concatenate([np.linspace(0.01, 30.0, 300), np.logspace(np.log10(31.0), 4.0, 60)])
        return self.run(gamma, tau, cells=cells)

    def terminal_resolutions(self) -> Tuple[int, int, int]:
        """Resolutions of the terminal-energy runs: terminal_cells/2, terminal_cells, 2 terminal_cells."""
        n = self.terminal_cells
        return (n // 2, n, 2 * n)

    def terminal_tau_grid(self) -> np.ndarray:
        """Outputs of the terminal-energy runs: :func:`expwave.tables.tau_grid` up to terminal_tau."""
        return tau_grid(self.terminal_tau)

    def terminal(self, gamma: float) -> Terminal:
        """Terminal kinetic energy of (8) at gamma (delta = 1), with its error.

        The method of :func:`expwave.tables.solve_terminal` (three
        resolutions, :meth:`terminal_resolutions`, outputs to terminal_tau,
        extrapolated in N and in tau; its resolution error compares the
        Richardson values of the two finer and the two coarser pairs), on
        this study's memoised runs, so that a report can be checked at its
        own settings. :func:`expwave.terminal` gives the tabulated value
        (runs at 3200-12800 cells to tau up to 1e40). Returns an
        :class:`expwave.Terminal` at delta = 1 whose ``solver`` dict holds
        M_solver, tau_max, cells and the parts of the error.
        """
        g = float(gamma)
        if g in self._terminal:
            return self._terminal[g]
        tau = self.terminal_tau_grid()
        runs = [self.run(g, tau, cells=n) for n in self.terminal_resolutions()]
        t = terminal_from_runs(g, tau, runs)
        self._terminal[g] = t
        return t

    def terminal_curve(self, gammas: Sequence[float]):
        """Terminal energies on a grid of gamma, and a smooth interpolant.

        Returns (grid Terminal list, callable F(gamma) -> (E_inf, E_err)).
        F interpolates ln E_inf with a cubic through the nodes (monotone
        data); its error adds the nodes' errors to the interpolation error
        estimated by leaving every other node out.
        """
        gs = np.sort(np.asarray(gammas, dtype=float))
        terms = [self.terminal(g) for g in gs]
        lnE = np.log([t.E_inf for t in terms])
        rel = np.array([t.E_err / t.E_inf for t in terms])
        from scipy.interpolate import CubicSpline
        spline = CubicSpline(gs, lnE)
        interp_err = 0.0
        if len(gs) >= 5:
            half = CubicSpline(gs[::2], lnE[::2])
            # leaving out every other node doubles the spacing: the error of
            # the full spline is about 1/16 of that difference (h^4)
            interp_err = float(np.max(np.abs(half(gs[1::2]) - lnE[1::2]))) / 16.0

        def F(gamma):
            g = np.asarray(gamma, dtype=float)
            if np.any(g < gs[0] - 1e-12) or np.any(g > gs[-1] + 1e-12):
                raise ValueError(f"gamma must be in [{gs[0]}, {gs[-1]}] (the grid of the study)")
            E = np.exp(spline(g))
            err = E * (np.interp(g, gs, rel) + interp_err)
            return E, err
        return terms, F

    # ------------------------------------------------------------ composite
    @staticmethod
    def composite_fields(sol: Solution, k: int):
        """Composite u (42), rho (43), rho (45) and P (46)-(47) on the solver's cells."""
        t, h, g, d = sol.t[k], sol.h[k], sol.gamma, sol.delta
        return {"u": an.velocity(t, h, g, d), "rho": an.density(t, h, g, d),
                "rho_simple": an.density_simple(t, h, g, d), "P": an.pressure(t, h, g, d)}

    def composite_errors(self, sol: Solution, ks: Sequence[int]):
        """Relative L1 errors of the composite fields against the solver."""
        out = {"tau": [], "u": [], "rho": [], "rho_simple": [], "P": []}
        for k in ks:
            f = self.composite_fields(sol, k)
            out["tau"].append(sol.tau[k])
            out["u"].append(field_error(sol, k, f["u"], "u"))
            out["rho"].append(field_error(sol, k, f["rho"], "rho"))
            out["rho_simple"].append(field_error(sol, k, f["rho_simple"], "rho"))
            out["P"].append(field_error(sol, k, f["P"], "P"))
        return {k: np.asarray(v) for k, v in out.items()}


def tail_comparison(study: "Study", gamma: float = GAMMA_SMOOTH, times=(0.5, 2.0),
                    h_fraction: float = 0.3):
    """u - u_c near the tail: the solver (two resolutions) against (17b).

    Delta = 1, cells h < h_fraction * H(t). Returns a list of dicts with the
    solver's deviation from the classical velocity (13) and the printed
    tail correction (14b)+(17b) minus u_c, on the solver's cell centres.
    """
    tau = 1.0 + np.asarray(times, dtype=float)
    fine = study.run(gamma, tau, cells=2 * study.cells)
    coarse = study.run(gamma, tau, cells=study.cells)
    rows = []
    for k, t in enumerate(times):
        H = math.log1p(t)
        out = {"t": t}
        for name, sol in (("", fine), ("_coarse", coarse)):
            h = sol.h[k]
            m = h < h_fraction * H
            _, u_c, _ = an.classical(t, h[m], gamma)
            out["h" + name] = h[m]
            out["du_solver" + name] = sol.u[k][m] - u_c
            if name == "":
                _, u_t, _ = an.tail(t, h[m], gamma, 1.0)
                out["du_tail"] = u_t - u_c
        rows.append(out)
    return rows


def read_shipped(path: str, fmt: str) -> Tuple[dict, dict]:
    """The arrays and the "meta" record of a table the package ships as a
    ``.npz`` (the report's dense answer, the MD profiles); ValueError if
    the file is not of the format ``fmt``."""
    with np.load(path, allow_pickle=False) as z:
        meta = json.loads(str(z["meta"]))
        if meta.get("format") != fmt:
            raise ValueError(f"{path}: not an expwave table of format {fmt!r}")
        return {k: z[k].copy() for k in z.files if k != "meta"}, meta
