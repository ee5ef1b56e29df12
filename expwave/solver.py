"""Lagrangian finite-volume solver of the model equations (8).

The solver is the project's reference: everything it claims is checked
against exact properties of (8) (verification.md), never against the
paper's composite solution.

Scheme (C core, ``csrc/solver/``; README "Solver")
----------------------------------------------------
- Cell-centred Godunov scheme in the mass coordinate h, order 1 (donor
  cell) or 2 (MUSCL-Hancock, MC limiter), acoustic Riemann solver with a
  two-rarefaction fallback for strong rarefactions (never a negative
  pressure), a two-shock correction for strong compressions and P* = 0
  where the two sides separate faster than their escape speeds, exact
  vacuum solution at h = 0, exact undisturbed pressure flux at the right
  end.
- Dual energy: in the cold, hypersonic tail of long runs a cell whose
  internal energy is below ``dual_energy * w^2`` (w the speed of its faces
  relative to it) is advanced isentropically; the energy this moves is
  ``entropy_fix``.
- Exact sink at fixed volume, Strang splitting; the hydro step is fed the
  exact time average of the sink-only pressure, which makes the momentum
  budget exact.
- Only the cells the wave has reached plus a buffer are advanced.
- Graded mesh h_i = H (i/N)^2.5 by default; time step at Courant number 1,
  synchronised with the head (12).
"""
from __future__ import annotations

import json
import math
import os
import sys
import time
from dataclasses import dataclass, field
from typing import Callable, List, Optional, Sequence

import numpy as np

from . import _core
from ._validate import as_real_array, as_real_scalar, check_gamma, check_range

__all__ = ["Solution", "simulate", "load", "DEFAULT_CELLS", "GRADING", "DUAL_ENERGY"]

#: Default resolution of the disturbed region at the last output time.
#: Measured (delta = 1, order 2, graded mesh): the kinetic energy at
#: tau = 10, 100, 1000 differs from its converged value by at most 7e-5
#: (gamma = 5/3) and 2.6e-4 (gamma = 4/3) relative, with cells = 200;
#: the momentum is exact.  So 200 gives "about 1e-3" with a margin of 4.
DEFAULT_CELLS = 200

# The settings of the scheme (option names, limits, defaults) are those of
# the C core (expwave.h, ew_solver_config_init), exported by the binding.
_DEFAULTS = _core.SOLVER_DEFAULTS

#: Exponent q of the graded mesh h_i = H (i/N)^q.
GRADING = _DEFAULTS["grading"]

#: Threshold eta of the dual-energy switch: a cell whose internal energy
#: after the conservative update is below eta w^2 (w the largest speed of
#: its faces relative to it) is advanced isentropically instead (README).
DUAL_ENERGY = _DEFAULTS["dual_energy"]

_OPTION_NAMES = {"mesh": _core.SOLVER_MESHES, "limiter": _core.SOLVER_LIMITERS,
                 "riemann": _core.SOLVER_RIEMANN}
_DEFAULT_NAME = {k: next(n for n, v in names.items() if v == _DEFAULTS[k])
                 for k, names in _OPTION_NAMES.items()}
#: Python's own resource limits (not settings of the scheme): output times
#: per run, and runs estimated to need more steps are refused (simulate).
_MAX_OUTPUTS = 1_000_000
_MAX_STEPS_ESTIMATE = 1e10
#: The arrays per output frame that the binding copies.
_FRAME_ARRAYS = ("h", "dh", "rho", "u", "P", "X")
_FRAME_SCALARS = ("kinetic", "momentum", "internal", "dissipated", "swept",
                  "residual", "vacuum_fix", "entropy_fix", "head", "front")


@dataclass
class Solution:
    """A solver run: fields at each output time and their diagnostics.

    Per output k (``t[k]``): ``h[k]`` cell centres, ``dh[k]`` cell masses,
    ``rho[k]``, ``u[k]``, ``P[k]``, ``X[k]`` Eulerian positions of the cell
    centres, over the active cells (the disturbed region plus a few
    undisturbed cells; beyond them the state is (11)).

    Scalar diagnostics, arrays over k (velocities in a_0, integrals over the
    disturbed region 0 < h < H(t)):

    kinetic
        (1/2) sum u^2 dh.
    momentum
        sum |u| dh; exactly (1 - 1/tau)/(gamma delta) for (8).
    internal
        sum of P/(gamma (gamma-1) rho) dh.
    dissipated
        energy removed by the sink.
    swept
        energy swept in by the head, integral of e_inf dH.
    residual
        swept - (kinetic + internal + dissipated): round-off plus
        ``vacuum_fix`` (the energy removed by keeping the cell next to the
        vacuum isentropic, of the order of its mass H/N^2.5) plus
        ``entropy_fix``.
    entropy_fix
        energy removed (negative: added) by the dual-energy switch; at
        tau = 1e8 about -3e-6 (N = 200) to -1e-11 (N = 3200), gamma = 5/3.
    head
        numerical head: right end of the last cell that moves faster than
        1e-8 of the undisturbed sound speed.
    front
        X(0, t), the vacuum front.
    steps_at, cell_updates_at, n_cells
        time steps, cell updates so far, and active cells at t[k].

    Run: ``steps``, ``seconds`` (wall time of the C run), ``cells`` (the
    resolution N), ``cell_updates``, and ``params`` (every input and option).
    """

    t: np.ndarray
    h: List[np.ndarray]
    dh: List[np.ndarray]
    rho: List[np.ndarray]
    u: List[np.ndarray]
    P: List[np.ndarray]
    X: List[np.ndarray]
    kinetic: np.ndarray
    momentum: np.ndarray
    internal: np.ndarray
    dissipated: np.ndarray
    swept: np.ndarray
    residual: np.ndarray
    vacuum_fix: np.ndarray
    entropy_fix: np.ndarray
    head: np.ndarray
    front: np.ndarray
    steps_at: np.ndarray
    cell_updates_at: np.ndarray
    n_cells: np.ndarray
    steps: int
    seconds: float
    cells: int
    cell_updates: int
    info: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)

    # -- convenience ---------------------------------------------------
    @property
    def gamma(self) -> float:
        return self.params["gamma"]

    @property
    def delta(self) -> float:
        return self.params["delta"]

    @property
    def tau(self) -> np.ndarray:
        """1 + delta t, (20)."""
        return 1.0 + self.delta * self.t

    def x(self, k: int) -> np.ndarray:
        """delta h of the cell centres at output k, (20)."""
        return self.delta * self.h[k]

    def cell_updates_per_second(self) -> float:
        return self.cell_updates / self.seconds if self.seconds > 0 else math.inf

    def __len__(self) -> int:
        return len(self.t)

    # -- persistence ---------------------------------------------------
    def save(self, path) -> None:
        """Save to ``.npz``; :func:`load` restores every array bit for bit."""
        lengths = np.array([len(a) for a in self.h], dtype=np.int64)
        data = {"t": self.t, "lengths": lengths}
        for name in _FRAME_ARRAYS:
            arrs = getattr(self, name)
            data[name] = (np.concatenate(arrs) if len(arrs)
                          else np.zeros(0, dtype=np.float64))
        for name in _FRAME_SCALARS + ("steps_at", "cell_updates_at", "n_cells"):
            data[name] = getattr(self, name)
        meta = {"steps": self.steps, "seconds": self.seconds,
                "cells": self.cells, "cell_updates": self.cell_updates,
                "info": self.info, "params": self.params,
                "format": "expwave.Solution/1"}
        data["meta"] = np.array(json.dumps(meta))
        np.savez(path, **data)


def load(path) -> Solution:
    """Load a :class:`Solution` written by :meth:`Solution.save`.

    Raises FileNotFoundError / OSError for a path that cannot be opened and
    ValueError, naming the file, for anything that is not an intact
    expwave solution archive (another .npz, a truncated file, a pickle).
    """
    import zipfile
    import zlib
    broken = (KeyError, zipfile.BadZipFile, EOFError, zlib.error, json.JSONDecodeError)
    try:
        z = np.load(path, allow_pickle=False)
    except (zipfile.BadZipFile, EOFError) as exc:
        raise ValueError(f"{path}: not a readable expwave solution file ({exc})") from None
    if not isinstance(z, np.lib.npyio.NpzFile):
        raise ValueError(f"{path}: not an expwave solution file (not an .npz archive)")
    with z:
        try:
            meta = json.loads(str(z["meta"]))
            if meta.get("format") != "expwave.Solution/1":
                raise ValueError(f"{path}: not an expwave solution file")
            lengths = z["lengths"]
            cuts = np.cumsum(lengths)[:-1]
            fields = {name: [a.copy() for a in np.split(z[name], cuts)]
                      if len(lengths) else [] for name in _FRAME_ARRAYS}
            # files written before the dual-energy switch have no entropy_fix
            scalars = {name: z[name].copy() if name in z.files
                       else np.zeros(len(z["t"])) for name in
                       _FRAME_SCALARS + ("steps_at", "cell_updates_at", "n_cells")}
            return Solution(t=z["t"].copy(), **fields, **scalars,
                            steps=int(meta["steps"]), seconds=float(meta["seconds"]),
                            cells=int(meta["cells"]),
                            cell_updates=int(meta["cell_updates"]),
                            info=meta["info"], params=meta["params"])
        except broken as exc:
            raise ValueError(f"{path}: not a readable expwave solution file "
                             f"({type(exc).__name__}: {exc})") from None


class _Progress:
    """A one-line text progress bar on stderr."""

    def __init__(self, t_end: float, stream=None):
        self.t_end = t_end
        self.stream = stream or sys.stderr
        self.t_start = time.perf_counter()

    def __call__(self, t: float, steps: int) -> None:
        frac = min(1.0, t / self.t_end) if self.t_end > 0 else 1.0
        n = int(30 * frac)
        self.stream.write(f"\rexpwave.simulate [{'#' * n}{'.' * (30 - n)}] "
                          f"{100 * frac:5.1f}%  t = {t:.4g}  steps = {steps}  "
                          f"{time.perf_counter() - self.t_start:.1f} s")
        self.stream.flush()

    def close(self) -> None:
        self(self.t_end, 0)
        self.stream.write("\n")
        self.stream.flush()


def _as_int(value, name: str, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        if isinstance(value, (float, np.floating)) and float(value).is_integer():
            value = int(value)
        else:
            raise TypeError(f"{name} must be an integer, not {type(value).__name__}")
    value = int(value)
    if not lo <= value <= hi:
        raise ValueError(f"{name} must be in [{lo}, {hi}], got {value}")
    return value


def _as_real(value, name: str, lo: float, hi: float, **open_ends) -> float:
    x = as_real_scalar(value, name)
    check_range(np.asarray(x), name, lo, hi, **open_ends)
    return x


def _as_name(value, name: str) -> str:
    names = _OPTION_NAMES[name]
    if not isinstance(value, str) or value not in names:
        raise ValueError(f"{name} must be one of {sorted(names)}, got {value!r}")
    return value


@dataclass(frozen=True)
class _Options:
    """The validated arguments of one run (simulate's parameters)."""

    gamma: float
    delta: float
    t: np.ndarray
    cells: int
    order: int
    mesh: str
    cfl: float
    t0: float
    limiter: str
    riemann: str
    dual_energy: float
    grading: float
    buffer: int
    max_steps: int

    def core_kwargs(self) -> dict:
        """The keyword arguments of _core.solve."""
        kw = {k: getattr(self, k) for k in ("gamma", "delta", "t", "cells", "order",
                                             "grading", "cfl", "dual_energy", "t0",
                                             "buffer", "max_steps")}
        kw.update({k: _OPTION_NAMES[k][getattr(self, k)] for k in _OPTION_NAMES})
        return kw

    def params(self) -> dict:
        """Every input and option, as stored in Solution.params."""
        p = {k: getattr(self, k) for k in ("gamma", "delta", "cells", "order", "mesh",
                                           "cfl", "t0", "limiter", "riemann",
                                           "dual_energy", "grading", "buffer",
                                           "max_steps")}
        p["version"] = _core.version
        return p


def _output_times(t, delta: float) -> np.ndarray:
    tt = np.atleast_1d(as_real_array(t, "t"))
    if tt.ndim != 1 or tt.size == 0:
        raise ValueError(f"t must be a number or a non-empty 1-d sequence, "
                         f"got shape {np.shape(t)}")
    if tt.size > _MAX_OUTPUTS:
        raise ValueError(f"t: at most {_MAX_OUTPUTS} output times, got {tt.size}")
    check_range(tt, "t", 0.0, np.inf, hi_open=True)
    if tt.size > 1 and not np.all(np.diff(tt) > 0):
        raise ValueError("t must be strictly increasing")
    if not tt[-1] > 0:
        raise ValueError("t: the last output time must be > 0")
    if not math.isfinite(delta * float(tt[-1])):
        raise ValueError(f"delta * t must be finite (tau = 1 + delta t overflows): "
                         f"delta = {delta!r}, t = {float(tt[-1])!r}")
    return np.ascontiguousarray(tt, dtype=np.float64)


def _parse_options(gamma, delta, t, cells, order, mesh, cfl, t0, limiter, riemann,
                   grading, buffer, max_steps, dual_energy) -> _Options:
    """Validate simulate's arguments (TypeError, ValueError naming each).

    The range of cells is checked later, after the memory estimate
    (_check_resources), so that a request beyond the machine's memory is
    a MemoryError."""
    g = float(check_gamma(as_real_scalar(gamma, "gamma")))
    d = _as_real(delta, "delta", 0.0, np.inf, hi_open=True)
    tt = _output_times(t, d)
    q_lo, q_hi = _core.SOLVER_GRADING_RANGE
    b_lo, b_hi = _core.SOLVER_BUFFER_RANGE
    return _Options(
        gamma=g, delta=d, t=tt,
        cells=DEFAULT_CELLS if cells is None else _as_int(cells, "cells", 1, 2 ** 62),
        order=_as_int(order, "order", 1, 2), mesh=_as_name(mesh, "mesh"),
        cfl=_DEFAULTS["cfl"] if cfl is None else _as_real(cfl, "cfl", 0.0, 1.0,
                                                          lo_open=True),
        limiter=_as_name(limiter, "limiter"), riemann=_as_name(riemann, "riemann"),
        grading=_as_real(grading, "grading", q_lo, q_hi),
        t0=_as_real(t0, "t0", 0.0, float(tt[0])),
        buffer=_as_int(buffer, "buffer", b_lo, b_hi),
        dual_energy=_as_real(dual_energy, "dual_energy", 0.0, 1.0),
        max_steps=_as_int(max_steps, "max_steps", 0, 2 ** 62))


def _check_resources(o: _Options) -> None:
    """MemoryError for a run whose arrays would not fit in memory; then the
    range of cells; ValueError for a run that would need too many steps."""
    # The workspace as the C core allocates it, plus the copies of the
    # fields at each output time (at most the allocated cells each).
    work, cap = _core.workspace_bytes(cells=o.cells, buffer=o.buffer)
    need = work + 8.0 * len(_FRAME_ARRAYS) * cap * o.t.size
    try:
        avail = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        avail = math.inf
    if need > 0.8 * avail:
        raise MemoryError(f"simulate: about {need / 2**30:.1f} GiB needed for "
                          f"cells = {o.cells} and {o.t.size} output times")
    if o.cells > _core.SOLVER_MAX_CELLS:
        raise ValueError(f"cells must be in [1, {_core.SOLVER_MAX_CELLS}], got {o.cells}")
    # At cfl = 1 a run takes about 1.6 N steps (the head crosses one cell
    # per step); a smaller cfl multiplies that.  Refuse runs that could not
    # end in any reasonable time rather than start them.
    steps_est = 2.0 * (o.cells + o.buffer) / o.cfl
    if o.max_steps == 0 and steps_est > _MAX_STEPS_ESTIMATE:
        raise ValueError(f"cfl = {o.cfl!r} with cells = {o.cells} would need about "
                         f"{steps_est:.1e} time steps (more than "
                         f"{_MAX_STEPS_ESTIMATE:.0e}); raise cfl, or set max_steps "
                         f"to allow a long run")


def _run(o: _Options, progress: bool, callback):
    """The C run: (frames, info), with the progress bar and the callback."""
    bar = _Progress(float(o.t[-1])) if progress else None
    if bar is not None and callback is not None:
        def monitor(tm, steps):
            bar(tm, steps)
            callback(tm, steps)
    else:
        monitor = bar if bar is not None else callback
    try:
        return _core.solve(**o.core_kwargs(), monitor=monitor, interval=0.05)
    finally:
        if bar is not None:
            bar.close()


def _solution(o: _Options, frames, info) -> Solution:
    def col(name, dtype=np.float64):
        return np.array([f[name] for f in frames], dtype=dtype)

    return Solution(
        t=o.t.copy(),
        **{name: [f[name] for f in frames] for name in _FRAME_ARRAYS},
        **{name: col(name) for name in _FRAME_SCALARS},
        steps_at=col("steps", np.int64),
        cell_updates_at=col("cell_updates", np.int64),
        n_cells=np.array([len(f["h"]) for f in frames], dtype=np.int64),
        steps=int(info["steps"]), seconds=float(info["seconds"]), cells=o.cells,
        cell_updates=int(info["cell_updates"]), info=dict(info), params=o.params())


def simulate(gamma, delta, t, cells=None, order=_DEFAULTS["order"],
             mesh=_DEFAULT_NAME["mesh"], cfl=None, progress=False, callback=None, *,
             t0=_DEFAULTS["t0"], limiter=_DEFAULT_NAME["limiter"],
             riemann=_DEFAULT_NAME["riemann"], grading=GRADING,
             buffer=_DEFAULTS["buffer"], max_steps=_DEFAULTS["max_steps"],
             dual_energy=DUAL_ENERGY) -> Solution:
    """Solve the model equations (8) from the initial discontinuity.

    The gas at rest (rho = 1, u = 0, P = 1) fills h > 0 at t = 0; vacuum
    borders it at h = 0 (section 2.3).

    Parameters
    ----------
    gamma : float
        Adiabatic exponent, in (1, 5/3].
    delta : float
        Dissipation parameter (8d), in [0, inf). 0 gives the classical
        centred rarefaction (13).
    t : float or sequence of float
        Output time(s): finite, >= 0, strictly increasing, last one > 0.
        Every output is exactly at its time (the last step is clipped).
    cells : int, optional
        Resolution N: cells in the disturbed region 0 < h < H(t[-1]) at the
        last output time, in [1, 1e7]. Default :data:`DEFAULT_CELLS` (200),
        which gives a relative error of at most about 3e-4 in the kinetic
        energy for gamma in [4/3, 5/3] and delta t up to 1e3; the momentum
        is exact at every resolution. A request whose arrays would not fit
        in memory raises MemoryError (checked before the range).
    order : {1, 2}
        1: donor cell; 2 (default): MUSCL-Hancock with the MC limiter.
    mesh : {"graded", "uniform"}
        "graded" (default): faces h_i = H (i/N)^2.5, refined toward the
        vacuum where the solution is singular; "uniform": equal masses.
    cfl : float, optional
        Courant number in (0, 1]. Default 1: the step is synchronised with
        the head (12), which crosses one cell per step; this is both the
        cheapest and the most accurate choice (README). Below 1 the step is
        ``cfl`` times the acoustic limit (positivity is proven for <= 1/2).
        A cfl so small that the run would need more than 1e10 steps (about
        2 (cells + buffer) / cfl) is refused with ValueError unless
        ``max_steps`` is set.
    progress : bool
        Show a progress bar on stderr.
    callback : callable, optional
        ``callback(t, steps)``, called about every 0.05 s of wall time from
        the running solver. An exception raised in it stops the run and
        propagates.
    t0 : float, keyword-only
        Start from the classical solution (13) at t0 instead of the
        discontinuity (an approximation of order delta t0 for delta > 0;
        kept for measurements). Must not exceed t[0].
    limiter : {"mc", "minmod", "vanleer"}, riemann : {"acoustic",
        "two-rarefaction"}, grading : float in [1, 8], buffer : int in
        [3, 4096], max_steps : int >= 0 (0: no limit), dual_energy : float
        in [0, 1] (default :data:`DUAL_ENERGY`, 0 switches the isentropic
        update of cold cells off), keyword-only
        Options of the scheme, for studies.

    Returns
    -------
    Solution

    Raises
    ------
    TypeError, ValueError
        For bad input; the message names the parameter and its range.
    MemoryError
        If the arrays would not fit in memory.
    FloatingPointError
        If the state becomes non-physical (rho <= 0, P <= 0, NaN); the
        message gives the cell, its h and the time. A NaN is never returned.
    KeyboardInterrupt
        On Ctrl-C, within about 0.1 s.
    """
    o = _parse_options(gamma, delta, t, cells, order, mesh, cfl, t0, limiter, riemann,
                       grading, buffer, max_steps, dual_energy)
    if callback is not None and not callable(callback):
        raise TypeError("callback must be callable or None")
    _check_resources(o)
    frames, info = _run(o, progress, callback)
    return _solution(o, frames, info)
