"""Tables of the model (8): terminal quantities and energy history for any (gamma, delta).

In the scaled variables x = delta h, tau = 1 + delta t of (20) the model (8)
contains no delta, so one solution per gamma serves every delta: the
terminal kinetic energy is E_inf(gamma, delta) = E_1(gamma)/delta, the
momentum M_inf = 1/(gamma delta) exactly (verification.md, item 5), and
everything derived from them scales accordingly. E_1(gamma) = E_inf at
delta = 1 is tabulated over gamma in [GAMMA_LO, 5/3] from solver runs far
into the terminal regime, extrapolated in resolution and in tau
(``docs/terminal.md``); :func:`terminal` evaluates the table, and
:func:`solve_terminal` recomputes one value from fresh solver runs.
``terminal(..., solid_fraction=phi0, e=e)`` gives the dense gas's values,
from runs by :func:`solve_dense_terminal` (the same extrapolations in the
dense gas's time tau' = 1 + delta g_0(phi0) t; docs/terminal.md, "Dense gas").

The extrapolation in tau
------------------------
Two series bracket E_1 at every output time (exactly, up to the
discretisation error):

    L(tau) = KE(tau)                        (increases: every cell expands)
    U(tau) = KE + IE + tau^-2/(2 gamma (gamma - 1)) = E_tot - D(tau)

U is the energy that could still become kinetic: KE plus the internal energy
plus what the head will sweep in after tau (exact, (58) with the factor of
(8)); it decreases because the sink only removes energy, D being the energy
dissipated so far and E_tot = 1/(2 gamma (gamma - 1)) all that is ever swept
in. Late in the expansion every fluid element streams freely, so its
specific volume grows like tau and, with P ~ rho^gamma, its internal energy
decays like tau^-(gamma-1) and the sink (rate ~ rho^(-1/2) P^(3/2) per unit
mass) like tau^-(3 gamma - 1)/2. Hence, with sigma = gamma - 1,

    E_1 - L(tau) ~ A tau^-sigma,       U(tau) - E_1 ~ B tau^-(3/2) sigma,

which the runs confirm: the local exponents of the increments of L and U
fall toward sigma and 1.5 sigma from above (at gamma = 1.05, tau = 1e40:
1.03 sigma and 1.62 sigma). If the local exponent of a series' increments
keeps falling toward its asymptotic value, the remainder after the last
output lies between the geometric sums with the current exponent and with
the asymptotic one. The two series give two such intervals; E_1 lies in
their intersection, also clipped to [L, U] at the last output. The midpoint
is the estimate and the half-width the extrapolation error.
"""
from __future__ import annotations

import json
import math
import os
import warnings
from dataclasses import dataclass, field
from typing import Callable, Optional, Sequence

import numpy as np

from ._validate import GAMMA_MAX, as_real_array, check_range, scalar_or_array

__all__ = ["Terminal", "terminal", "History", "terminal_history",
           "solve_terminal", "terminal_from_runs", "extrapolate_terminal",
           "terminal_table", "terminal_cells", "solve_dense_terminal",
           "TAU_MAX", "TERMINAL_CELLS", "DENSE_CELLS", "GAMMA_LO", "GAMMA_HI"]

#: Last output of the runs behind the table (delta = 1).
TAU_MAX = 1e40
#: Resolutions of the runs behind the table (Richardson in N from the three)
#: from gamma = COARSE_BELOW up. The mesh follows the head (about 0.17 N
#: cells per unit of ln tau), so a run to 1e40 holds about 15 N cells and
#: its cost grows like N^2: 3200 cells to 1e40 take about 2 min of CPU.
TERMINAL_CELLS = (800, 1600, 3200)
#: Below COARSE_BELOW the extrapolation in tau leaves a larger error than
#: the resolution error of (400, 800, 1600), and the runs use those
#: (TERMINAL_CELLS_COARSE, a quarter of the cost); below COARSEST_BELOW,
#: where that error is 1e-2 and more, (200, 400, 800).
COARSE_BELOW = 1.06
TERMINAL_CELLS_COARSE = (400, 800, 1600)
COARSEST_BELOW = 1.02
TERMINAL_CELLS_COARSEST = (200, 400, 800)
#: Resolutions of the dense gas's runs (:func:`solve_dense_terminal`): at
#: gamma = 5/3 about 1.7 s of CPU per point, relative error 2e-5 to 5e-5.
DENSE_CELLS = (100, 200, 400)
#: Outputs of the dense runs: the last DENSE_OUTPUTS, DENSE_PER_DECADE per
#: decade of tau', up to tau_max_for(gamma).
DENSE_OUTPUTS = 6
DENSE_PER_DECADE = 1
#: Outputs per decade of tau.
PER_DECADE = 4
#: Smallest gamma of the table: below it the runs to TAU_MAX leave E_1
#: undetermined to more than a few percent (docs/terminal.md).
GAMMA_LO = 1.005
GAMMA_HI = GAMMA_MAX

_DATA = os.path.join(os.path.dirname(__file__), "data", "terminal.npz")


@dataclass(frozen=True)
class Terminal:
    """Terminal (tau -> inf) quantities of the model (8).

    Arrays of the broadcast shape of (gamma, delta), floats for scalar input.

    gamma, delta
        The inputs.
    E_inf
        lim (1/2) int u^2 dh, (52a), of the model (8), in units of the
        initial energy scale of (7) (velocities in a_0): E_1(gamma)/delta.
    E_inf_err
        Its stated error bound: the fit of the table plus the extrapolation in
        tau and in resolution of the runs behind it (absolute).
    M_inf
        lim int |u| dh, (52b): exactly 1/(gamma delta) for (8).
    h_m
        Effective escaping mass M_inf^2/(2 E_inf), (56), in units of h.
    k_E, k_M
        E_inf/U_esc^2 and M_inf/U_esc, (53), with U_esc = 2/(gamma - 1).
    E_lower, E_upper
        A bracket of E_inf: for a table value the bracket of the runs at the
        neighbouring nodes widened by the fit error; for a solver estimate
        [KE, KE + IE + still swept] at the last output.
    solver
        None for table values; for an estimate from solver runs a dict of
        diagnostics (tau_max, cells, exponents, the parts of the error,
        ``M_solver``: the solver's momentum at tau_max over 1 - 1/tau_max).

    For delta = 0 E_inf, M_inf, h_m, k_E, k_M are inf (the classical wave
    gains energy without end).

    For the dense gas (``terminal(..., solid_fraction=phi0, e=e)``) the same
    attributes: M_inf = Z(phi0)/(gamma delta g_0(phi0)) (exact), U_esc the
    dense escape speed (:func:`expwave.dense_escape_speed`), E_lower and
    E_upper the runs' bracket widened by the resolution error; ``solver``
    the diagnostics of the runs (a scalar point) or ``{"points": [...]}``,
    one dict per distinct (gamma, e, phi0).
    """

    gamma: object
    delta: object
    E_inf: object
    E_inf_err: object
    M_inf: object
    h_m: object
    k_E: object
    k_M: object
    E_lower: object
    E_upper: object
    solver: Optional[dict] = field(default=None, compare=False, repr=False)

    @property
    def E_err(self):
        """The same as ``E_inf_err`` (the name used by :mod:`expwave.report.analyses`)."""
        return self.E_inf_err

    @property
    def M_solver(self):
        """The solver's terminal momentum (solver estimates only)."""
        if self.solver is None:
            raise AttributeError("M_solver: this Terminal comes from the table, not from runs")
        return self.solver["M_solver"]


def _derived(g, d, E1, err1, lo1, hi1, solver=None, scalar=False, M1=None,
             U_esc=None) -> Terminal:
    """Terminal from delta = 1 values by the scaling of (20). M1 (delta M_inf)
    and U_esc default to the dilute gas's 1/gamma and 2/(gamma - 1)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        E = E1 / d
        M = 1.0 / (g * d) if M1 is None else M1 / d
        U = 2.0 / (g - 1.0) if U_esc is None else U_esc
        zero = (d == 0) & np.isfinite(E1)
        out = dict(gamma=g, delta=d, E_inf=E, E_inf_err=np.where(zero, 0.0, err1 / d),
                   M_inf=np.where(np.isnan(E1), np.nan, M), h_m=M * M / (2.0 * E),
                   k_E=E / U ** 2, k_M=np.where(np.isnan(E1), np.nan, M / U),
                   E_lower=lo1 / d, E_upper=hi1 / d)
        # delta = 0: E, M infinite; h_m = inf/inf is inf (M^2/E = 1/(2 gamma^2 E_1 delta))
        out["h_m"] = np.where(zero, np.inf, out["h_m"])
    if scalar:
        out = {k: scalar_or_array(np.asarray(v, dtype=float)) for k, v in out.items()}
    return Terminal(**out, solver=solver)


# ---------------------------------------------------------------- runs
def tau_max_for(gamma: float) -> float:
    """Last output of the runs at gamma: 10^(8/(gamma - 1)), clipped to [1e12, 1e40].

    The internal energy left at tau_max, the width of the bracket, falls
    like tau_max^-(gamma-1): 1e-8 of its start at 10^(8/(gamma-1)). 1e40 is
    the limit of the solver's reach (runs at gamma near 1 past t of about
    1e44 end in a non-physical state).
    """
    return 10.0 ** float(np.clip(round(8.0 / (float(gamma) - 1.0)), 12, 40))


def tau_grid(tau_max: float = TAU_MAX, per_decade: int = PER_DECADE) -> np.ndarray:
    """Outputs of the terminal runs.

    8 per decade of tau - 1 from 1e-3 to 1e3 (for the time history, which
    changes fastest early), then ``per_decade`` per decade of tau, evenly
    spaced in ln tau, from 10^(3 + 1/per_decade) to tau_max (for the
    extrapolation, which needs even spacing).
    """
    early = 1.0 + 10.0 ** (np.arange(-24, 25) / 8.0)
    n = int(round(per_decade * (math.log10(tau_max) - 3.0)))
    late = 10.0 ** (3.0 + np.arange(1, n + 1) / per_decade)
    return np.concatenate([early, late])


def _local_exponent(tau, inc, n_fit=4):
    """Decay exponent p of positive increments inc ~ tau^-p over the last n_fit."""
    x, y = np.log(tau[-n_fit:]), inc[-n_fit:]
    if np.any(y <= 0):
        return math.nan
    return -float(np.polyfit(x, np.log(y), 1)[0])


def extrapolate_terminal(tau, L, U, gamma, noise=0.0):
    """E_1 from the bracketing series L(tau) = KE and U(tau) = E_tot - D.

    ``tau`` evenly spaced in ln tau; ``noise`` the discretisation error of
    the series (absolute), below which an increment is not trusted.
    Returns (estimate, half-width, lower, upper, info).
    """
    from .solver import terminal_remainder
    tau, L, U = (np.asarray(a, dtype=float) for a in (tau, L, U))
    s = gamma - 1.0
    step = math.log(tau[-1] / tau[-2])
    lo, hi = float(L[-1]), float(U[-1])
    info = {"bracket": (lo, hi), "p_L": math.nan, "p_U": math.nan}
    if hi < lo:                      # crossed within the discretisation error
        lo, hi = hi, lo
    dL = np.diff(L)[-4:]
    dU = -np.diff(U)[-4:]
    trust = 3.0 * noise
    if hi - lo > trust:
        # KE: remainder between the geometric sums with exponent p_L (now)
        # and sigma (asymptotic)
        if np.all(dL > trust):
            p = _local_exponent(tau[-5:][1:], dL)
            info["p_L"] = p
            if np.isfinite(p):
                pa = max(p, s)
                lo = max(lo, float(L[-1] + terminal_remainder(dL[-1], pa * step)))
                hi = min(hi, float(L[-1] + terminal_remainder(dL[-1], s * step)))
        if np.all(dU > trust):
            q = _local_exponent(tau[-5:][1:], dU)
            info["p_U"] = q
            if np.isfinite(q):
                qa = max(q, 1.5 * s)
                lo = max(lo, float(U[-1] - terminal_remainder(dU[-1], 1.5 * s * step)))
                hi = min(hi, float(U[-1] - terminal_remainder(dU[-1], qa * step)))
        if hi < lo:                  # the two laws disagree: keep the exact bracket
            info["inconsistent"] = (lo, hi)
            lo, hi = sorted((float(L[-1]), float(U[-1])))
    return 0.5 * (lo + hi), 0.5 * (hi - lo), lo, hi, info


def terminal_cells(gamma: float) -> tuple:
    """The resolutions of the table's runs at gamma: TERMINAL_CELLS, below
    COARSE_BELOW TERMINAL_CELLS_COARSE, below COARSEST_BELOW
    TERMINAL_CELLS_COARSEST."""
    g = float(gamma)
    if g < COARSEST_BELOW:
        return TERMINAL_CELLS_COARSEST
    return TERMINAL_CELLS_COARSE if g < COARSE_BELOW else TERMINAL_CELLS


def solve_terminal(gamma: float, cells: Optional[Sequence[int]] = None,
                   tau_max: Optional[float] = None, per_decade: int = PER_DECADE,
                   progress: Optional[Callable[[str], None]] = None) -> Terminal:
    """E_1(gamma) (delta = 1) from fresh solver runs, with its error.

    Three runs at resolutions ``cells`` (each twice the previous; default
    :func:`terminal_cells`, those of the table) with outputs
    :func:`tau_grid` up to ``tau_max`` (default :func:`tau_max_for`); the series L = KE and U = KE + IE + still swept are
    Richardson-extrapolated in N (order 2, from the two finest) and then in
    tau by :func:`extrapolate_terminal`. The error is the tau extrapolation's
    half-width plus the resolution error, estimated as the difference of the
    Richardson values of the two finer and the two coarser pairs.

    The result is a :class:`Terminal` at delta = 1 with ``solver`` holding
    the diagnostics.
    """
    from .solver import simulate
    g = float(gamma)
    cells = _check_cells(terminal_cells(g) if cells is None else cells)
    tau = tau_grid(tau_max_for(g) if tau_max is None else float(tau_max), per_decade)
    runs = []
    for n in cells:
        sol = simulate(g, 1.0, tau - 1.0, cells=n)
        runs.append(sol)
        if progress:
            progress(f"gamma = {g:.6g}, cells = {n}: {sol.steps} steps, {sol.seconds:.2f} s")
    return terminal_from_runs(g, tau, runs)


def _check_cells(cells) -> tuple:
    cells = tuple(int(n) for n in cells)
    if len(cells) != 3 or any(b != 2 * a for a, b in zip(cells, cells[1:])):
        raise ValueError(f"cells must be three resolutions, each twice the previous, got {cells}")
    return cells


def terminal_from_runs(gamma: float, tau, runs) -> Terminal:
    """E_1(gamma) (delta = 1) from three solver runs, as :func:`solve_terminal`.

    ``runs`` are three :class:`~expwave.Solution` at delta = 1, resolutions
    N, 2N, 4N, all with outputs at ``tau`` (evenly spaced in ln tau at the
    end, as :func:`tau_grid`). For callers that hold the runs already
    (:meth:`expwave.report.analyses.Study.terminal` memoises them).
    """
    g = float(gamma)
    tau = np.asarray(tau, dtype=float)
    cells = _check_cells([r.cells for r in runs])
    for r in runs:
        if r.gamma != g or r.delta != 1.0 or not np.allclose(r.tau, tau, rtol=1e-12):
            raise ValueError("runs must be at this gamma, delta = 1 and outputs tau")
    rem = tau ** -2.0 / (2.0 * g * (g - 1.0))
    E, err, lo, hi, diag = _extrapolate_runs(g, tau, runs, rem, cells)
    return _derived(np.float64(g), np.float64(1.0), E, err, lo, hi,
                    solver=diag, scalar=True)


def _extrapolate_runs(g, tau, runs, rem, cells):
    """Richardson in N, then :func:`extrapolate_terminal` in tau, of the
    series L = KE and U = KE + IE + rem (rem: the energy still to be swept
    in after each output). Returns (E, err, lower, upper, diagnostics)."""
    L = [r.kinetic for r in runs]
    U = [r.kinetic + r.internal + rem for r in runs]
    M = float(runs[-1].momentum[-1] / (1.0 - 1.0 / tau[-1]))

    def rich(X):
        a = X[1] + (X[1] - X[0]) / 3.0
        b = X[2] + (X[2] - X[1]) / 3.0
        return b, np.abs(b - a)
    Lr, Le = rich(L)
    Ur, Ue = rich(U)
    noise = float(max(Le[-1], Ue[-1]))
    E, half, lo, hi, info = extrapolate_terminal(tau, Lr, Ur, g, noise=noise)
    err = half + noise
    diag = {"tau_max": float(tau[-1]), "cells": cells, "M_solver": M,
            "tau_err": half, "resolution_err": noise,
            "KE_last": float(Lr[-1]), "U_last": float(Ur[-1]),
            "tau": tau, "KE": Lr, "IE": Ur - rem - Lr, "KE_err": Le, **info}
    return E, err, lo - noise, hi + noise, diag


# ---------------------------------------------------------------- the dense gas
def _dense_constants(g, e, phi, g0_form):
    """(g_0, Z, c_0, U_esc) of the dense gas at (phi0, T_0), from the C core."""
    from .dense import dense_eos, dense_escape_speed, g0
    q = dense_eos(phi, 1.0, e, g, g0_form)
    return (float(g0(phi, g0_form)), float(q.P), float(q.c),
            float(dense_escape_speed(phi, e, g, g0_form)))


def solve_dense_terminal(gamma: float, e: float, solid_fraction: float,
                         g0_form: str = "carnahan-starling",
                         cells: Optional[Sequence[int]] = None,
                         tau_max: Optional[float] = None,
                         per_decade: int = DENSE_PER_DECADE) -> Terminal:
    """E_1 = delta E_inf of the dense gas at phi0 = solid_fraction (delta = 1),
    from fresh solver runs, with its error (docs/terminal.md, "Dense gas").

    The method of :func:`solve_terminal` in the dense gas's time
    tau' = 1 + g_0(phi0) t: three runs ``simulate(gamma, 1, t,
    solid_fraction=phi0, e=e)`` at ``cells`` (default :data:`DENSE_CELLS`)
    with :data:`DENSE_OUTPUTS` outputs ``per_decade`` per decade of tau' up
    to ``tau_max`` (default :func:`tau_max_for`), Richardson in N and :func:`extrapolate_terminal`
    in tau' of L = KE and U = KE + IE + E_tot tau'^-2. The gas ahead of the
    head cools as T = tau'^-2 and the head moves at c_0 T^(1/2), so the
    energy still to be swept in is E_tot tau'^-2 with E_tot =
    c_0/(2 gamma (gamma - 1) g_0), and the momentum is exact:
    M_1 = Z(phi0)/(gamma g_0(phi0)). Returns a scalar :class:`Terminal` at
    delta = 1 (k_E, k_M with the dense escape speed); ``solver`` holds the
    diagnostics, with ``M_solver`` the runs' momentum at tau_max over
    1 - 1/tau_max.
    """
    from .solver import simulate
    g, ee, phi = float(gamma), float(e), float(solid_fraction)
    cells = _check_cells(DENSE_CELLS if cells is None else cells)
    top = tau_max_for(g) if tau_max is None else float(tau_max)
    # only the outputs the extrapolation reads: each output clips a step, and
    # the 136 of tau_grid left a resolution error that did not fall with N
    tau = top * 10.0 ** (-np.arange(DENSE_OUTPUTS - 1, -1, -1) / per_decade)
    gz, Z, c0, U = _dense_constants(g, ee, phi, g0_form)
    runs = [simulate(g, 1.0, (tau - 1.0) / gz, cells=n, solid_fraction=phi, e=ee,
                     g0_form=g0_form, progress=False) for n in cells]
    rem = c0 * tau ** -2.0 / (2.0 * g * (g - 1.0) * gz)
    E, err, lo, hi, diag = _extrapolate_runs(g, tau, runs, rem, cells)
    diag.update(solid_fraction=phi, e=ee, g0_form=g0_form, g0=gz, Z=Z, sound_speed=c0,
                escape_speed=U)
    return _derived(np.float64(g), np.float64(1.0), E, err, lo, hi, solver=diag,
                    scalar=True, M1=Z / (g * gz), U_esc=U)


def _dense_inputs(gamma, solid_fraction, e):
    """(gamma or the Coefficients' gamma, phi0, e): a DenseCoefficients gives
    its solid fraction, a Coefficients its e, unless they are given."""
    from .coefficients import Coefficients
    if isinstance(gamma, Coefficients):
        if e is not None:
            raise TypeError("terminal: e comes from the Coefficients object; do not give it too")
        e = gamma.e
        if solid_fraction is None:
            solid_fraction = getattr(gamma, "solid_fraction", None)
    return solid_fraction, e


def _terminal_dense(g, d, phi, e, g0_form, cells, scalar) -> Terminal:
    """terminal() at phi0 > 0 somewhere: solver runs per distinct (gamma, e,
    phi0), the table where phi0 = 0; g, d, phi, e broadcast float arrays."""
    tab = terminal_table()
    flat = [a.ravel() for a in (g, d, phi, e)]
    n = flat[0].size
    E1, err, lo, hi, M1, U = (np.full(n, np.nan) for _ in range(6))
    ok = _gamma_ok(flat[0], tab, stacklevel=4)
    done, diags = {}, []
    for i in np.flatnonzero(ok):
        gi, di, pi, ei = (float(a[i]) for a in flat)
        if pi == 0.0:
            E1[i], err[i] = (float(v[0]) for v in tab.evaluate(np.array([gi])))
            lo[i], hi[i], M1[i], U[i] = E1[i] - err[i], E1[i] + err[i], 1.0 / gi, 2.0 / (gi - 1.0)
            continue
        if di == 0.0:            # inf without runs (the classical wave)
            E1[i] = err[i] = lo[i] = hi[i] = M1[i] = U[i] = 1.0
            continue
        key = (gi, ei, pi)
        if key not in done:
            done[key] = solve_dense_terminal(gi, ei, pi, g0_form, cells)
            diags.append(done[key].solver)
        t = done[key]
        E1[i], err[i], lo[i], hi[i] = t.E_inf, t.E_inf_err, t.E_lower, t.E_upper
        M1[i], U[i] = t.M_inf, t.solver["escape_speed"]
    shape = g.shape
    solver = diags[0] if scalar and diags else {"points": diags}
    return _derived(g, d, *(a.reshape(shape) for a in (E1, err, lo, hi)), solver=solver,
                    scalar=scalar, M1=M1.reshape(shape), U_esc=U.reshape(shape))


# ---------------------------------------------------------------- the table
class _Table:
    """The shipped table of E_1(gamma): piecewise Chebyshev in ln(gamma - 1)."""

    def __init__(self, path):
        with np.load(path, allow_pickle=False) as z:
            self.meta = json.loads(str(z["meta"]))
            if self.meta.get("format") != "expwave.terminal/1":
                raise ValueError(f"{path}: not an expwave terminal table")
            self.panels = z["panels"].copy()
            self.coef = z["coef"].copy()
            self.err_s = z["err_s"].copy()
            self.err_rel = z["err_rel"].copy()
            self.arrays = {k: z[k].copy() for k in z.files
                           if k not in ("meta", "panels", "coef", "err_s", "err_rel")}
        self.path = path
        self.lo = float(self.panels[0, 0])
        self.hi = float(self.panels[-1, 1])
        self._ya = np.log(self.panels[:, 0] - 1.0)
        self._yb = np.log(self.panels[:, 1] - 1.0)

    def evaluate(self, gamma):
        """(E_1, absolute error bound) at gamma in [lo, hi] (1-d array)."""
        g = np.asarray(gamma, dtype=float)
        y = np.log(g - 1.0)
        k = np.clip(np.searchsorted(self.panels[:, 1], g, side="left"), 0, len(self.panels) - 1)
        s = np.clip(2.0 * (y - self._ya[k]) / (self._yb[k] - self._ya[k]) - 1.0, -1.0, 1.0)
        E = np.empty_like(g)
        rel = np.empty_like(g)
        for p in range(len(self.panels)):
            m = k == p
            if np.any(m):
                E[m] = np.exp(np.polynomial.chebyshev.chebval(s[m], self.coef[p]))
                rel[m] = np.interp(s[m], self.err_s[p], self.err_rel[p])
        # ln E carries the relative error; back to an absolute bound
        return E, E * np.expm1(rel)


def terminal_table(path: Optional[str] = None, reload: bool = False) -> _Table:
    """The table behind :func:`terminal` (loaded once; ``path`` for another file)."""
    p = _DATA if path is None else path
    if reload or p not in _TABLE_CACHE:
        _TABLE_CACHE[p] = _Table(p)
    return _TABLE_CACHE[p]


_TABLE_CACHE: dict = {}


def _gamma_delta(gamma, delta):
    from .coefficients import Coefficients
    if isinstance(gamma, Coefficients):
        if delta is not None:
            raise TypeError("terminal: give a Coefficients object alone, or gamma and delta")
        return gamma.gamma, gamma.delta
    return gamma, 1.0 if delta is None else delta


def _gamma_ok(flat, tab, stacklevel):
    """Where gamma lies in the table's range; a RuntimeWarning for the rest
    (NaN in gives NaN out quietly)."""
    ok = (flat >= tab.lo) & (flat <= tab.hi)
    if not np.all(ok | np.isnan(flat)):
        bad = flat[~ok & ~np.isnan(flat)]
        inside = bad[(bad > 1.0) & (bad <= GAMMA_HI)]
        if inside.size:
            warnings.warn(f"terminal: gamma = {inside.min():.6g} is below the table "
                          f"({tab.lo:g}): runs to tau = 1e40 leave E_inf undetermined "
                          f"there; NaN returned", RuntimeWarning, stacklevel=stacklevel)
        if inside.size < bad.size:
            warnings.warn("terminal: gamma outside (1, 5/3]; NaN returned",
                          RuntimeWarning, stacklevel=stacklevel)
    return ok


def _dense_arguments(solid_fraction, e, g0_form, cells):
    """None for the dilute gas (solid_fraction None or all 0), else the
    validated (phi0, e) arrays; ``cells`` only with phi0 > 0."""
    from .dense import G0_FORMS, SOLID_FRACTION_MAX
    if not isinstance(g0_form, str) or g0_form not in G0_FORMS:
        raise ValueError(f"g0_form must be one of {sorted(G0_FORMS)}, got {g0_form!r}")
    if solid_fraction is None:
        phi = None
    else:
        phi = as_real_array(solid_fraction, "solid_fraction")
        check_range(phi, "solid_fraction", 0.0, SOLID_FRACTION_MAX, hi_open=True)
    if phi is None or not np.any(phi > 0):
        if cells is not None:
            raise TypeError("terminal: cells is for the dense gas (solid_fraction > 0) only")
        return None
    if e is None:
        raise TypeError("terminal: the dense gas (solid_fraction > 0) needs e, the normal "
                        "restitution in (0, 1] (its pressure depends on it)")
    ea = as_real_array(e, "e")
    check_range(ea, "e", 0.0, 1.0, lo_open=True)
    return phi, ea


def terminal(gamma, delta=None, *, solid_fraction=None, e=None,
             g0_form="carnahan-starling", cells=None) -> Terminal:
    """Terminal energy, momentum and escaping mass of the model (8).

    ``terminal(gamma, delta=1.0)`` or ``terminal(c)`` with ``c`` a
    :class:`~expwave.Coefficients` (gamma and delta taken from it). gamma and
    delta are numbers or arrays that broadcast against each other.

    The values are those of the model (8), from the shipped table of
    E_1(gamma) = delta E_inf (solver runs to tau of up to 1e40, extrapolated
    in resolution and in tau; ``docs/terminal.md``), scaled by delta:
    E_inf = E_1/delta, M_inf = 1/(gamma delta) (exact), h_m = M_inf^2/(2 E_inf)
    (56), k_E = E_inf/U_esc^2 and k_M = M_inf/U_esc (53). They are not the
    composite formula's (that is :func:`expwave.escape`, at delta = 1).
    ``E_inf_err`` is the stated error bound, per point: at most 1e-6
    relative for gamma >= 1.14, at most 3.4e-6 down to gamma = 1.056, and
    growing toward gamma = GAMMA_LO = 1.005, where the extrapolation in tau
    limits it (1e-3 at 1.02, 1.6 % at 1.01, 8 % at 1.005; docs/terminal.md).

    Parameters
    ----------
    gamma : float or array_like, or Coefficients
        Adiabatic exponent. Outside (1, 5/3], and in (1, GAMMA_LO) where the
        table does not reach, the result is NaN with a RuntimeWarning.
    delta : float or array_like, default 1
        Dissipation parameter, >= 0 (0 gives inf: the classical wave's energy
        grows without end).
    solid_fraction : float or array_like, optional, keyword-only
        None or 0 (default): the dilute gas of (8), the table above, bit for
        bit.  phi0 in (0, :data:`expwave.SOLID_FRACTION_MAX`) = (0, 0.64):
        the dense (Enskog) gas of ``simulate(..., solid_fraction=phi0)`` at
        the same initial density and temperature, in the units of (7) with
        the dilute a_0.  Its values come from fresh solver runs,
        :func:`solve_dense_terminal`, one set per distinct (gamma, e, phi0)
        (delta scales out as for (8)): with the default ``cells`` about
        1.7 s of CPU per point at gamma = 5/3 and 5.5 s at gamma = 1.31,
        with a stated error of 2e-5 to 5e-5 relative (docs/terminal.md,
        "Dense gas").  M_inf =
        Z(phi0)/(gamma delta g_0(phi0)) (exact), k_E and k_M with the dense
        escape speed; ``solver`` holds the runs' diagnostics.  Above phi0 of
        about 0.44 the dense solver stops with FloatingPointError
        (docs/solver.md, "The dense gas").
    e : float or array_like, optional, keyword-only
        Normal restitution in (0, 1]: required with solid_fraction > 0 (the
        dense pressure depends on it, (gamma, delta) do not carry it); taken
        from ``gamma`` when that is a Coefficients.  Unused for the dilute gas.
    g0_form : {"carnahan-starling", "torquato"}, keyword-only
        The contact value g_0 of the dense gas (:func:`expwave.g0`).
    cells : three ints, each twice the previous, keyword-only
        Resolutions of the dense runs (default :data:`DENSE_CELLS`); only
        with solid_fraction > 0.

    A :class:`~expwave.DenseCoefficients` gives its solid fraction and e
    (``terminal(coefficients(0.9, solid_fraction=0.2))`` is the dense gas).

    Returns
    -------
    Terminal
        Arrays (floats for scalar input) E_inf, E_inf_err, M_inf, h_m, k_E,
        k_M, E_lower, E_upper (= E_inf -+ E_inf_err), of the broadcast shape
        of (gamma, delta) (and of solid_fraction, e for the dense gas).

    Raises
    ------
    TypeError
        gamma, delta, solid_fraction or e not real numbers (str, complex,
        None, object arrays); e missing for the dense gas; cells without it.
    ValueError
        delta negative, NaN or infinite; solid_fraction outside [0, 0.64) or
        NaN; e outside (0, 1]; shapes that do not broadcast.
        (NaN gamma gives NaN quietly, as in the ufuncs.)

    Cost: about that of a NumPy ufunc on the same number of points for the
    dilute gas; solver runs for the dense gas.
    """
    solid_fraction, e = _dense_inputs(gamma, solid_fraction, e)
    gamma, delta = _gamma_delta(gamma, delta)
    g = as_real_array(gamma, "gamma")
    d = as_real_array(delta, "delta")
    check_range(d, "delta", 0.0, np.inf, hi_open=True)
    dense = _dense_arguments(solid_fraction, e, g0_form, cells)
    scalar = g.ndim == 0 and d.ndim == 0
    try:
        g, d = np.broadcast_arrays(g, d)
    except ValueError:
        raise ValueError(f"gamma and delta do not broadcast: shapes {np.shape(g)} "
                         f"and {np.shape(d)}") from None
    g = np.array(g, dtype=float)
    d = np.array(d, dtype=float)
    if dense is not None:
        phi, e = dense
        try:
            g, d, phi, e = (np.array(a, dtype=float) for a in np.broadcast_arrays(g, d, phi, e))
        except ValueError:
            raise ValueError(f"gamma, delta, solid_fraction and e do not broadcast: shapes "
                             f"{g.shape}, {d.shape}, {phi.shape} and {e.shape}") from None
        return _terminal_dense(g, d, phi, e, g0_form, cells, scalar and phi.ndim == 0)
    tab = terminal_table()
    flat = g.ravel()
    E1 = np.full(flat.shape, np.nan)
    err = np.full(flat.shape, np.nan)
    ok = _gamma_ok(flat, tab, stacklevel=3)
    if np.any(ok):
        E1[ok], err[ok] = tab.evaluate(flat[ok])
    E1 = E1.reshape(g.shape)
    err = err.reshape(g.shape)
    return _derived(g, d, E1, err, E1 - err, E1 + err, scalar=scalar)


# ---------------------------------------------------------------- time history
@dataclass(frozen=True)
class History:
    """Energy history of the model (8): arrays of the broadcast shape of
    (t, gamma, delta), floats for scalar input; velocities in a_0.

    t, gamma, delta, tau
        The inputs and tau = 1 + delta t.
    kinetic
        (1/2) int u^2 dh over the disturbed region.
    internal
        int P/(gamma (gamma - 1) rho) dh over the disturbed region.
    swept
        Energy swept in by the head, (1 - tau^-2)/(2 gamma (gamma - 1) delta)
        (exact; t/(gamma (gamma - 1)) at delta = 0).
    dissipated
        swept - kinetic - internal: the energy the sink has removed.
    momentum
        int |u| dh = (1 - 1/tau)/(gamma delta), exact (t/gamma at delta = 0).
    """

    t: object
    gamma: object
    delta: object
    tau: object
    kinetic: object
    internal: object
    swept: object
    dissipated: object
    momentum: object


def _history_grid(tab: "_Table"):
    """Node series of KE and IE (delta = 1) on one grid of ln(tau - 1)."""
    if getattr(tab, "_hist", None) is not None:
        return tab._hist
    a = tab.arrays
    cuts = np.cumsum(a["hist_len"])[:-1]
    taus = np.split(a["hist_tau"], cuts)
    kes = np.split(a["hist_KE"], cuts)
    ies = np.split(a["hist_IE"], cuts)
    by_gamma = {round(float(g), 12): (t, k, i) for g, t, k, i in
                zip(a["hist_gamma"], taus, kes, ies)}
    grid = max(taus, key=len)                   # the longest run's outputs (to 1e40)
    ng = a["node_gamma"]
    KE = np.empty(ng.shape + grid.shape)
    IE = np.empty_like(KE)
    for p in range(ng.shape[0]):
        for j in range(ng.shape[1]):
            tau, ke, ie = by_gamma[round(float(ng[p, j]), 12)]
            n = len(tau)
            if not np.allclose(tau, grid[:n], rtol=1e-12):
                raise ValueError(f"{tab.path}: inconsistent output grids")
            s = ng[p, j] - 1.0
            E1 = a["node_E"][p, j]
            # beyond this node's last output: the asymptotic law of the tail
            fall = (grid[n:] / tau[-1]) ** -s
            KE[p, j, :n], IE[p, j, :n] = ke, ie
            KE[p, j, n:] = E1 - (E1 - ke[-1]) * fall
            IE[p, j, n:] = ie[-1] * fall
    tab._hist = (np.log(grid - 1.0), np.log(KE), np.log(IE))
    return tab._hist


def _lagrange_weights(x_nodes, x):
    """Weights w[i, j] of the Lagrange interpolant on x_nodes at points x."""
    d = x[:, None] - x_nodes[None, :]
    w = np.ones((x.size, x_nodes.size))
    for j in range(x_nodes.size):
        for m in range(x_nodes.size):
            if m != j:
                w[:, j] *= d[:, m] / (x_nodes[j] - x_nodes[m])
    return w


def _history_delta1(tau, g, tab):
    """KE and IE at delta = 1 for 1-d tau (> 1 + 1e-3 ... any) and gamma in the table."""
    u_grid, lnKE, lnIE = _history_grid(tab)
    u = np.log(tau - 1.0)
    uc = np.clip(u, u_grid[0], u_grid[-1])
    # gamma: the Chebyshev-Lobatto nodes of the panel (weights in s)
    y = np.log(g - 1.0)
    k = np.clip(np.searchsorted(tab.panels[:, 1], g, side="left"), 0, len(tab.panels) - 1)
    s = np.clip(2.0 * (y - tab._ya[k]) / (tab._yb[k] - tab._ya[k]) - 1.0, -1.0, 1.0)
    nn = lnKE.shape[1]
    s_nodes = -np.cos(np.pi * np.arange(nn) / (nn - 1))
    wg = _lagrange_weights(s_nodes, s)                       # (n, nodes)
    # tau: cubic Lagrange on the four grid points around u
    i = np.clip(np.searchsorted(u_grid, uc) - 2, 0, u_grid.size - 4)
    idx = i[:, None] + np.arange(4)[None, :]
    ug = u_grid[idx]
    wt = np.ones((u.size, 4))
    for j in range(4):
        for m in range(4):
            if m != j:
                wt[:, j] *= (uc - ug[:, m]) / (ug[:, j] - ug[:, m])
    out = []
    for F in (lnKE, lnIE):
        vals = F[k[:, None, None], np.arange(nn)[None, :, None], idx[:, None, :]]
        out.append(np.exp(np.einsum("nj,njm,nm->n", wg, vals, wt)))
    ke, ie = out
    # beyond the grid's ends: toward t -> 0 the classical start (linear in t,
    # ratio to the classical values -> 1); past 1e40 the asymptotic tail law
    t0 = math.exp(u_grid[0])                     # u = ln(tau - 1) = ln t
    early = u < u_grid[0]
    if np.any(early):
        t = tau[early] - 1.0
        ge = g[early]
        ke_c = 2.0 / (ge * (3.0 * ge - 1.0))
        fk = ke[early] / (ke_c * t0)
        # the dissipated energy starts like t^2 (the sink acts on the swept
        # mass ~ t at a rate ~ 1); the internal energy closes the budget
        swept0 = -math.expm1(-2.0 * math.log1p(t0)) / (2.0 * ge * (ge - 1.0))
        d0 = swept0 - ke[early] - ie[early]
        ke[early] = ke_c * t * (1.0 + (fk - 1.0) * t / t0)
        swept = -np.expm1(-2.0 * np.log1p(t)) / (2.0 * ge * (ge - 1.0))
        ie[early] = swept - ke[early] - d0 * (t / t0) ** 2
    late = u > u_grid[-1]
    if np.any(late):
        E1, _ = tab.evaluate(g[late])
        fall = np.exp(-(g[late] - 1.0) * (np.log(tau[late] - 1.0) - u_grid[-1]))
        ke[late] = E1 - (E1 - ke[late]) * fall
        ie[late] = ie[late] * fall
    return ke, ie


def terminal_history(t, gamma, delta=None) -> History:
    """Kinetic, internal, swept and dissipated energy of the model (8) at time t.

    ``terminal_history(t, gamma, delta=1.0)`` or ``terminal_history(t, c)``
    with ``c`` a :class:`~expwave.Coefficients`. t, gamma, delta broadcast.
    By the scaling of (20), KE(t; gamma, delta) = KE_1(1 + delta t; gamma)/delta
    with KE_1 from the runs behind the table of :func:`terminal` (the same
    for the internal energy); swept and momentum are exact, dissipated closes
    the budget. delta = 0 gives the classical wave exactly: KE =
    2 t/(gamma (3 gamma - 1)), no dissipation.

    Accuracy (measured against fresh solver runs at non-node gammas and
    off-grid times, docs/terminal.md): the kinetic energy to about 1e-5
    relative for gamma >= 1.05 and tau - 1 >= 1e-3; below tau - 1 = 1e-3 the
    start is the classical one with a linear correction. Past tau = 1e40
    the tail follows its asymptotic law, as E_inf does.

    Parameters
    ----------
    t : float or array_like, >= 0
    gamma : float or array_like, or Coefficients
        In [GAMMA_LO, 5/3]; outside NaN with a RuntimeWarning.
    delta : float or array_like, >= 0, default 1

    Returns
    -------
    History
    """
    gamma, delta = _gamma_delta(gamma, delta)
    tt = as_real_array(t, "t")
    check_range(tt, "t", 0.0, np.inf, hi_open=True)
    g = as_real_array(gamma, "gamma")
    d = as_real_array(delta, "delta")
    check_range(d, "delta", 0.0, np.inf, hi_open=True)
    scalar = tt.ndim == 0 and g.ndim == 0 and d.ndim == 0
    try:
        tt, g, d = np.broadcast_arrays(tt, g, d)
    except ValueError:
        raise ValueError(f"t, gamma and delta do not broadcast: shapes {np.shape(t)}, "
                         f"{np.shape(gamma)}, {np.shape(delta)}") from None
    shape = tt.shape
    tt, g, d = (np.array(a, dtype=float).ravel() for a in (tt, g, d))
    tab = terminal_table()
    ok = (g >= tab.lo) & (g <= tab.hi)
    if not np.all(ok | np.isnan(g)):
        warnings.warn(f"terminal_history: gamma outside [{tab.lo:g}, 5/3]; NaN returned",
                      RuntimeWarning, stacklevel=2)
    tau = 1.0 + d * tt
    ke = np.full(g.shape, np.nan)
    ie = np.full(g.shape, np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        swept = np.where(d > 0, -np.expm1(-2.0 * np.log1p(d * tt)) / (2.0 * g * (g - 1.0) * d),
                         tt / (g * (g - 1.0)))
        mom = np.where(d > 0, -np.expm1(-np.log1p(d * tt)) / (g * d), tt / g)
        cl = ok & (d == 0)
        ke[cl] = 2.0 * tt[cl] / (g[cl] * (3.0 * g[cl] - 1.0))
        ie[cl] = swept[cl] - ke[cl]
        zero = ok & (d > 0) & (tt == 0)
        ke[zero] = 0.0
        ie[zero] = 0.0
        run = ok & (d > 0) & (tt > 0)
        if np.any(run):
            k1, i1 = _history_delta1(tau[run], g[run], tab)
            ke[run] = k1 / d[run]
            ie[run] = i1 / d[run]
        diss = swept - ke - ie
        diss = np.where(d == 0, 0.0, diss)
    vals = dict(t=tt, gamma=g, delta=d, tau=tau, kinetic=ke, internal=ie, swept=swept,
                dissipated=np.where(ok, diss, np.nan), momentum=np.where(ok, mom, np.nan))
    vals["swept"] = np.where(ok, swept, np.nan)
    vals = {k: v.reshape(shape) for k, v in vals.items()}
    if scalar:
        vals = {k: scalar_or_array(v) for k, v in vals.items()}
    return History(**vals)
