"""Analyses: the paper's formulas held against the model (8).

The composite solution (42)-(47) and the integral quantities (52)-(60) are
evaluated from their closed forms (module :mod:`expwave.analytic`); the true
answer of the model (8) comes from the finite-volume solver
(:func:`expwave.simulate`), the project's reference.

All solver runs here use the scaled variables of (20): delta = 1, so h = x and
t = tau - 1. By scale invariance (verification.md, item 3) a run at delta = 1
gives every delta: fields are functions of (tau, x), and the energy,
momentum and escaping mass scale as 1/delta. Every closure (e, beta) with the
same gamma therefore shares one solver run, and the figures over e and beta
need only a handful of runs on a gamma grid.

A :class:`Study` memoises the runs of one report, so that figures sharing a
run compute it once.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Dict, Optional, Sequence, Tuple

import numpy as np

from . import analytic as an
from .solver import Solution, simulate

__all__ = ["Study", "Terminal", "terminal_from_series", "field_error",
           "tail_comparison", "GAMMA_SMOOTH"]

GAMMA_SMOOTH = 5.0 / 3.0


@dataclass(frozen=True)
class Terminal:
    """The terminal (tau -> inf) kinetic energy of the model (8), delta = 1.

    E_inf
        Best estimate of lim KE(tau), (1/2) int u^2 dh in units of a_0.
    E_err
        Its estimated error: discretisation (two resolutions) plus the
        spread of the extrapolation in tau.
    E_lower, E_upper
        Bracket from the kinetic energy at tau_max (Richardson-extrapolated
        in the resolution, so exact up to the discretisation error): KE(tau)
        only grows (every cell expands, so the pressure work is positive),
        and it can at most gain the internal energy present at tau_max plus
        what the head still sweeps in, tau_max^-2 / (2 gamma (gamma - 1)).
    M_inf
        The exact terminal momentum 1/gamma of (8) (verification.md).
    M_solver
        The solver's momentum at tau_max divided by (1 - 1/tau_max).
    tau_max, cells
        The last output time and the finest resolution used.
    """

    gamma: float
    E_inf: float
    E_err: float
    E_lower: float
    E_upper: float
    M_inf: float
    M_solver: float
    tau_max: float
    cells: int
    exponent: float
    detail: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def h_m(self) -> float:
        """Effective escaping mass M_inf^2 / (2 E_inf), (56), delta = 1."""
        return self.M_inf ** 2 / (2.0 * self.E_inf)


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
    r_obs = d[-1] / d[-2]
    p = -math.log(r_obs) / step[-1]
    r_theory = math.exp(-(gamma - 1.0) * step[-1])
    rems = [d[-1] * r / (1.0 - r) for r in (r_obs, r_theory) if 0 < r < 1]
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
        Finest resolution of the terminal-energy runs; each is checked
        against a run at half the resolution.
    terminal_tau : float
        Last output of the terminal-energy runs (the solver's cost grows only
        like ln tau, so this can be large).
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
            sol = simulate(gamma, 1.0, tau - 1.0, cells=cells, **options)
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

    def terminal_tau_grid(self) -> np.ndarray:
        """Outputs of the terminal-energy runs: 4 per decade up to terminal_tau."""
        n = int(round(4 * math.log10(self.terminal_tau))) + 1
        return np.logspace(0.25, math.log10(self.terminal_tau), n)

    def terminal(self, gamma: float) -> Terminal:
        """Terminal kinetic energy of (8) at gamma (delta = 1), with its error."""
        g = float(gamma)
        if g in self._terminal:
            return self._terminal[g]
        tau = self.terminal_tau_grid()
        fine = self.run(g, tau, cells=self.terminal_cells)
        coarse = self.run(g, tau, cells=self.terminal_cells // 2)
        E_f, X_f, p = terminal_from_series(tau, fine.kinetic, g)
        E_c, X_c, _ = terminal_from_series(tau, coarse.kinetic, g)
        # order-2 Richardson on the resolution; its correction is the
        # discretisation error estimate
        disc = abs(E_f - E_c) / 3.0
        E = E_f + (E_f - E_c) / 3.0
        err = math.hypot(disc, X_f)
        # bracket of the resolution-extrapolated solution at tau_max; the
        # energy the head still sweeps in after tau_max is exactly
        # tau_max^-2 / (2 gamma (gamma - 1))
        still_swept = tau[-1] ** -2.0 / (2.0 * g * (g - 1.0))
        lower = float(fine.kinetic[-1] + (fine.kinetic[-1] - coarse.kinetic[-1]) / 3.0)
        upper = float(lower + fine.internal[-1] + still_swept)
        M_solver = float(fine.momentum[-1] / (1.0 - 1.0 / tau[-1]))
        t = Terminal(gamma=g, E_inf=E, E_err=err, E_lower=lower, E_upper=upper,
                     M_inf=1.0 / g, M_solver=M_solver, tau_max=float(tau[-1]),
                     cells=self.terminal_cells, exponent=p,
                     detail={"E_fine": E_f, "E_coarse": E_c, "extrap_err": X_f,
                             "KE_last": lower})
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

