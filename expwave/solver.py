"""Lagrangian finite-volume solver of the model equations (8).

The solver is the project's reference: everything it claims is checked
against exact properties of (8) (docs/verification.md), never against the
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
- Gravity (finite layers, ``gravity=``, ``initial=``): well balanced by the
  reconstruction of P - gamma g h, a source that conserves kinetic +
  internal + potential energy, the exact free fall without a floor, and a
  stop at the dilute model's inelastic collapse (docs/solver.md, "Gravity").
"""
from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field, replace
from typing import Callable, List, Optional, Sequence

import warnings

import numpy as np

from . import _core
from .errors import AccuracyWarning, DensityWarning
from ._archive import NotAnArchive, Run, load
from ._validate import (as_choice, as_count, as_real, as_real_array, as_real_scalar,
                        check_gamma, check_range, plate_phase_means, plate_window)

__all__ = ["Solution", "simulate", "load", "head_time", "terminal_remainder", "DEFAULT_CELLS", "GRADING",
           "INITIALS", "GRAVITY_RANGE", "DENSE_GRADING",
           "DUAL_ENERGY", "TAU_TERMINAL", "RTOL_RANGE", "RTOL_MAX_CELL_UPDATES",
           "PROGRESS_CELL_UPDATES"]

#: Default resolution of the designed region (simulate, ``cells``).
#: Measured (delta = 1, order 2, graded mesh): the kinetic energy at
#: tau = 10, 100, 1000 differs from its converged value by about 1e-5
#: (gamma = 5/3) and 7e-5 (gamma = 4/3) relative with cells = 200; the
#: momentum is exact.
DEFAULT_CELLS = 200

# The settings of the scheme (option names, limits, defaults) are those of
# the C core (expwave.h, ew_solver_config_init), exported by the binding.
_DEFAULTS = _core.SOLVER_DEFAULTS

#: Exponent q of the graded mesh h_i = H (i/N)^q.
GRADING = _DEFAULTS["grading"]
#: The grading that replaces the default GRADING for the dense gas
#: (solid_fraction > 0; docs/solver.md, "The dense gas").
DENSE_GRADING = _core.SOLVER_DENSE_GRADING

#: Threshold eta of the dual-energy switch: a cell whose internal energy
#: after the conservative update is below eta w^2 (w the largest speed of
#: its faces relative to it) is advanced isentropically instead (docs/verification.md, S5).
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
_ERR_NAMES = ("kinetic_err", "momentum_err", "u_l1_err")
_FRAME_SCALARS = ("kinetic", "momentum", "internal", "dissipated", "swept",
                  "residual", "vacuum_fix", "entropy_fix", "head", "front",
                  "wall_impulse", "escaped_momentum", "potential", "top")
#: The per-output members of a run on a vibrating floor (``bottom="plate"``;
#: None for the other runs; ``docs/solver.md``, "The vibrating floor").
_PLATE_SCALARS = ("injected", "plate", "gap", "contact", "separations")
#: The range of the plate's amplitude and frequency (the core's
#: [0, EW_SOLVER_PLATE_MAX] and (0, EW_SOLVER_PLATE_MAX]).
PLATE_MAX = float(_core.SOLVER_PLATE_MAX)
#: Bottoms of a finite layer (simulate's ``bottom``).
BOTTOMS = tuple(_core.SOLVER_BOTTOMS)
#: Initial states of a finite layer (simulate's ``initial``; the core's
#: EW_INITIAL_*): "uniform" (the paper's), "hydrostatic" (isothermal, in
#: gravity), "isentropic" (hydrostatic, P/rho^gamma constant).
INITIALS = tuple(_core.SOLVER_INITIALS)
#: The rotation models (simulate's ``rotation``; the core's EW_ROTATION_*):
#: "locked" (the model (8), T_rot = theta_0 T_tr) and "relaxing" (T_rot a
#: field of its own; ``docs/solver.md``, "Relaxing rotation").
ROTATIONS = tuple(_core.SOLVER_ROTATIONS)
_ROTATION_DEFAULT = next(n for n, v in _core.SOLVER_ROTATIONS.items()
                         if v == _DEFAULTS["rotation"])
#: The arrays per output frame of the relaxing rotation.
_ROTATION_ARRAYS = ("T_tr", "T_rot")
#: The range of ``gravity`` (the core's [0, EW_SOLVER_GRAVITY_MAX]).
GRAVITY_RANGE = tuple(_core.SOLVER_GRAVITY_RANGE)

_RUN_COUNTS = ("steps_at", "cell_updates_at", "n_cells")

#: The range of ``rtol`` (simulate, and every caller that passes its rtol
#: on to it), (1e-9, 0.1): the core's EW_SOLVER_RTOL_MIN/MAX.
RTOL_RANGE = tuple(_core.SOLVER_RTOL_RANGE)
#: The default budget of ``simulate(rtol=...)``, in estimated cell updates
#: (2e9, about 4 minutes at the 8e6 cell updates per second of one core):
#: it refuses to start the runs that would exceed it (``max_cell_updates``).
RTOL_MAX_CELL_UPDATES = _core.SOLVER_RTOL_CELL_UPDATES
#: ``progress=None`` (the default) shows a progress bar for a run estimated
#: at more cell updates than this (about 10 seconds).
PROGRESS_CELL_UPDATES = 1e8

#: head_time(h, delta): the time at which the head (12) reaches the mass h,
#: (e^(delta h) - 1)/delta (h at delta = 0), the inverse of
#: :func:`expwave.wave_head`; a NumPy ufunc of the core
#: (ew_solver_head_time, exact to a few ulp for every delta >= 0,
#: subnormal included).
head_time = _core.head_time


@dataclass(repr=False)
class Solution(Run, format="expwave.Solution/1"):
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
        -sum u dh, the momentum toward the vacuum (the paper's integral of
        |u|, since u <= 0); exactly (1 - 1/tau)/(gamma delta) for (8), to
        rounding. (The C core's direct solution of a free layer, with two
        opposite streams, reports sum |u| dh; ``simulate`` solves a free
        layer through its symmetry.)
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
    wall_impulse
        (1/gamma) int P* dt at the right end: the wall at h = L of a finite
        layer with ``bottom="wall"``, the undisturbed gas beyond the active
        region of the half space (there exactly the momentum), 0 for a free
        layer.  -sum u dh equals it to rounding (momentum balance; in
        gravity d/dt int u dh = g L - F_wall).  With
        ``transport="navier-stokes"`` the force at a wall or a plate is
        F_wall = p* - sigma, the viscous normal stress included.
    escaped_momentum, escaped_energy, escaped_mass
        what leaves the layer (``docs/scenes.md``): the momentum toward the
        vacuum, M (the wall impulse; for a free layer twice the impulse its
        midplane delivers to each half), the kinetic energy E, and
        h_m = M^2/(2 E), the mass that carries both moving at one speed
        (monolayers; at most L).  In the half space they are the momentum,
        the kinetic energy and (56).
    potential, top
        gravity: g sum (x_floor - X) dh, the potential energy per area above
        the floor (x_floor the position of h = L at t = 0; for
        ``bottom="vacuum"`` the layer's initial bottom), 0 without gravity;
        and x_floor - front, the height of the top (0 for the half space).
        With gravity the integrals cover the whole layer, ``swept`` is its
        initial internal energy and ``residual`` = initial energy -
        (kinetic + internal + potential + dissipated).  ``rho_max`` gives
        the largest density per output time.
    steps_at, cell_updates_at, n_cells
        time steps, cell updates so far, and active cells at t[k].

    Run: ``steps``, ``seconds`` (wall time of the C run), ``cells`` (the
    resolution N), ``cell_updates``, and ``params`` (every input and option).

    Error estimates, arrays over k, with ``rtol`` (else None):
    With ``rotation="relaxing"`` (rough spheres; else None): ``T_tr[k]``,
    ``T_rot[k]``, the translational temperature p/rho and the rotational
    one per cell (units a_0^2; the gas at rest at t = 0 has T_tr =
    1/gamma, T_rot = theta_0/gamma), ``theta(k)`` their ratio, and
    ``rotational``, the rotational energy of the disturbed region; P is
    then gamma p (gamma of (8)), ``internal`` the translational energy
    alone and ``residual`` = swept - (kinetic + internal + rotational +
    dissipated).

    ``kinetic_err``, ``momentum_err`` (absolute) and ``u_l1_err`` (of the
    L1 norm of u over the mass, sum |u| dh, absolute): the differences from
    a run at half the resolution, which bound the error where it falls at
    least like 1/N (simulate).

    ``info`` (counters of the run):

    steps, cell_updates, seconds
        as above.
    cells_max
        the most active cells at any time.
    dt_min, dt_max
        the shortest and longest time step.
    fallbacks
        faces solved by the two-rarefaction or two-shock branch of the
        Riemann solver instead of the acoustic one.
    repairs
        faces recomputed at first order by the a-posteriori repair of
        cells that a second-order step made non-physical.
    entropy_cells
        cell updates in which the dual-energy switch took the isentropic
        internal energy.
    vacuum_faces
        Riemann problems whose sides separated faster than their escape
        speeds (P* = 0, vacuum between the fronts).
    terminal
        only for delta > 0 and an output beyond tau = TAU_TERMINAL (1e90):
        ``{"t", "tau", "kinetic_to_come"}``, the time the run stopped at
        (later outputs carry its state) and the estimated change of the
        kinetic energy still to come after it.
    rtol
        only with ``rtol``: ``{"rtol", "cells", "runs"}``, the resolution
        chosen and the cells of every run made to choose it.
    rotation
        only for ``rotation="relaxing"`` with rough spheres: ``{"theta0",
        "rotation_relax"}``, the closure's T_rot/T_tr and the factor of the
        relaxation rate.
    solid_fraction, sound_speed, escape_speed, pressure0
        only for the dense gas (``solid_fraction`` > 0): phi0, and the
        initial sound speed c(phi0), the front's speed U_esc(phi0) and the
        initial pressure Z(phi0) in the units of (7) (a_0 and P_0 of the
        dilute gas at T_0), from the closure (``docs/solver.md``, "The
        dense gas").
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
    kinetic_err: Optional[np.ndarray] = None
    momentum_err: Optional[np.ndarray] = None
    u_l1_err: Optional[np.ndarray] = None
    wall_impulse: Optional[np.ndarray] = None
    escaped_momentum: Optional[np.ndarray] = None
    potential: Optional[np.ndarray] = None
    top: Optional[np.ndarray] = None
    T_tr: Optional[List[np.ndarray]] = None
    T_rot: Optional[List[np.ndarray]] = None
    rotational: Optional[np.ndarray] = None
    injected: Optional[np.ndarray] = None
    plate: Optional[np.ndarray] = None
    gap: Optional[np.ndarray] = None
    contact: Optional[np.ndarray] = None
    separations: Optional[np.ndarray] = None

    @property
    def rho_max(self) -> np.ndarray:
        """The largest density (units of rho_0) at each output time."""
        return np.array([np.max(r) if len(r) else 0.0 for r in self.rho])

    def _repr_sizes(self) -> str:
        last = (f", KE={self.kinetic[-1]:.8g}, momentum={self.momentum[-1]:.8g}"
                if len(self.t) else "")
        err = (f", kinetic_err={self.kinetic_err[-1]:.2g}"
               if self.kinetic_err is not None and len(self.t) else "")
        return f"cells={self.cells}, steps={self.steps}, seconds={self.seconds:.3g}{last}{err}"

    # -- convenience ---------------------------------------------------
    @property
    def layer(self) -> Optional[float]:
        """The mass L of a finite layer, None for the half space."""
        return self.params.get("layer")

    @property
    def escaped_energy(self) -> np.ndarray:
        """Kinetic energy of the layer: what it carries away."""
        return self.kinetic

    @property
    def escaped_mass(self) -> np.ndarray:
        """h_m = M^2/(2 E) from escaped_momentum and the kinetic energy."""
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.kinetic > 0,
                            self.escaped_momentum ** 2 / (2.0 * self.kinetic), 0.0)

    def theta(self, k: int) -> np.ndarray:
        """T_rot/T_tr per cell at output k (relaxing rotation only)."""
        if self.T_rot is None:
            raise ValueError("theta: the run has no rotational temperature (it needs "
                             "rotation='relaxing' with rough spheres, beta > -1)")
        return self.T_rot[k] / self.T_tr[k]

    def x(self, k: int) -> np.ndarray:
        """delta h of the cell centres at output k, (20)."""
        return self.delta * self.h[k]

    def cell_updates_per_second(self) -> float:
        return self.cell_updates / self.seconds if self.seconds > 0 else math.inf

    def period_averages(self, periods: int = 5, height: float = 1.0,
                        rho_max: Optional[float] = None, phase_bins: int = 10) -> dict:
        """Averages over the last ``periods`` drive periods of a plate run,
        with the names and definitions of
        :meth:`expwave.ParticleSolution.period_averages` (heights above the
        plate's mean position; no ``*_err``: the solver is deterministic,
        they are NaN).

        Returns a dict: ``z_cm`` (potential / (g L)), ``z_cm_periods``,
        ``repeat`` ({1, 2, 3: r_m}, the rms of z_cm(t + m/f) - z_cm(t)),
        ``mass_above`` (mean mass higher than ``height``), per cell ``h``,
        ``height``, ``T_tr`` (the temperature p/rho = P/(gamma rho)),
        ``rho_peak``, ``rho_mean``, ``fluidized`` (with ``rho_max``: the mass
        of the cells whose density stays below it at every output of the
        window), ``phase``, ``rho_phase`` and ``fluidized_phase`` (the
        cells' density averaged over periods at each of ``phase_bins`` drive
        phases, and the mass of the cells whose phase mean stays below
        ``rho_max`` at every phase), ``injected`` and ``dissipated`` per
        period, and ``separations`` (lift-offs in the window).
        """
        return _plate_period_averages(self, periods, height, rho_max, phase_bins)

    # -- persistence ---------------------------------------------------
    def _archive_members(self):
        """The arrays and the metadata that ``save`` writes."""
        lengths = np.array([len(a) for a in self.h], dtype=np.int64)
        data = {"t": self.t, "lengths": lengths}
        for name in _FRAME_ARRAYS:
            arrs = getattr(self, name)
            data[name] = (np.concatenate(arrs) if len(arrs)
                          else np.zeros(0, dtype=np.float64))
        for name in _FRAME_SCALARS + _RUN_COUNTS:
            data[name] = getattr(self, name)
        for name in _ERR_NAMES:
            if getattr(self, name) is not None:
                data[name] = getattr(self, name)
        if self.T_rot is not None:
            for name in _ROTATION_ARRAYS:
                data[name] = np.concatenate(getattr(self, name))
            data["rotational"] = self.rotational
        if self.injected is not None:
            for name in _PLATE_SCALARS:
                data[name] = getattr(self, name)
        meta = {"steps": self.steps, "seconds": self.seconds,
                "cells": self.cells, "cell_updates": self.cell_updates,
                "info": self.info, "params": self.params}
        return data, meta

    @classmethod
    def _from_archive(cls, z, meta) -> "Solution":
        """Rebuild a Solution from the members of an archive (used by load),
        each checked for the shape and kind that ``save`` writes."""
        if not (isinstance(meta.get("info"), dict) and isinstance(meta.get("params"), dict)):
            raise NotAnArchive("info and params must be dictionaries")
        t = z.get("t", (None,))
        n = len(t)
        lengths = z.get("lengths", (n,), "iu")
        if np.any(lengths < 0):
            raise NotAnArchive("lengths must hold one count >= 0 per output time")
        total = int(lengths.sum())
        cuts = np.cumsum(lengths)[:-1]
        fields = {}
        for name in _FRAME_ARRAYS:
            a = z.get(name, (total,))
            fields[name] = [b.copy() for b in np.split(a, cuts)] if n else []
        # members added after the first format: files written before the
        # dual-energy switch have no entropy_fix (none was removed), files
        # written before finite layers are of the half space, where the
        # impulse at the right end is the momentum
        scalars = {}
        for name in _FRAME_SCALARS + _RUN_COUNTS:
            late = {"entropy_fix": np.zeros(n), "wall_impulse": scalars.get("momentum"),
                    "escaped_momentum": scalars.get("momentum"),
                    "potential": np.zeros(n), "top": np.zeros(n)}.get(name)
            scalars[name] = z.get(name, (n,), "fiu",
                                  default=None if late is None else late.copy())
        errs = {name: z.get(name, (n,)) for name in _ERR_NAMES if name in z}
        if "T_rot" in z:
            for name in _ROTATION_ARRAYS:
                a = z.get(name, (total,))
                errs[name] = [b.copy() for b in np.split(a, cuts)] if n else []
            errs["rotational"] = z.get("rotational", (n,))
        for name in _PLATE_SCALARS:
            if name in z:
                errs[name] = z.get(name, (n,), "fiub")
        return cls(t=t, **fields, **scalars, **errs,
                   steps=int(meta["steps"]), seconds=float(meta["seconds"]),
                   cells=int(meta["cells"]), cell_updates=int(meta["cell_updates"]),
                   info=meta["info"], params=meta["params"])


class _Progress:
    """A tqdm bar over the work of a run: the mesh cells the head has crossed
    (one step each at cfl = 1, and the cost of a run grows with them), not
    t, which for delta > 0 would race ahead of the work (it grows like
    ln tau)."""

    def __init__(self, o: "_Options"):
        from tqdm.auto import tqdm
        self.o = o
        self.geometry = _geometry(o)
        self.total = max(1, int(math.ceil(_head_cells(self.geometry, float(o.t[-1])))))
        self.bar = tqdm(total=self.total, desc="expwave.simulate", unit="cell",
                        leave=True)
        self.done = 0

    def __call__(self, t: float, steps: int) -> None:
        now = min(self.total, int(_head_cells(self.geometry, t)))
        if now > self.done:
            self.bar.update(now - self.done)
            self.done = now
        self.bar.set_postfix_str(f"t = {t:.4g}, steps = {steps}", refresh=False)

    def close(self, steps=None) -> None:
        if self.done < self.total:
            self.bar.update(self.total - self.done)
        if steps is not None:
            self.bar.set_postfix_str(f"t = {float(self.o.t[-1]):.4g}, steps = {steps}",
                                     refresh=False)
        self.bar.close()


def _geometry(o: "_Options") -> dict:
    """The mesh of the run (the core's ew_solver_geometry): for a valid
    run, _check_mesh first."""
    return _core.solver_geometry(**o.core_kwargs())


def _head_cells(geometry: dict, t: float) -> float:
    """Index of the mesh face the exact head (12) has reached at t: the
    cells of the active region, and the steps at cfl = 1."""
    return _core.solver_head_cells(geometry, t)


def _cost_estimate(o: "_Options") -> float:
    """Estimated cell updates of the core's run of o (ew_solver_cell_updates;
    measured 0.8 to 3.3 times the true count)."""
    return _core.solver_cell_updates(_geometry(o), float(o.t[-1]))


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
    layer: float = 0.0          # 0: the half space
    bottom: str = "wall"
    plate: tuple = (0.0, 0.0)    # (amplitude, frequency) of bottom="plate"
    mirror: bool = True         # a free layer as a mirrored wall layer of L/2
    gravity: float = 0.0
    initial: str = "uniform"
    solid_fraction: float = 0.0  # 0: the dilute gas of (8)
    # the core's one closure block (e, beta, kappa): the dense gas's Z,
    # the relaxing rotation and the Navier-Stokes coefficients
    restitution: float = 1.0
    g0_form: str = "carnahan-starling"
    rotation: str = "locked"     # "relaxing": T_rot a field (solver/relax.c)
    roughness: float = -1.0
    inertia: float = 0.4
    rotation_relax: float = 1.0
    # Navier-Stokes transport (docs/solver.md, section 12): the collision
    # model (e, beta, kappa), passed as the closure block, and lambda
    transport: str = "euler"
    transport_model: tuple = (1.0, -1.0, 0.4)
    transport_limiter: float = _core.SOLVER_TRANSPORT_LIMITER

    @property
    def mirrored(self) -> bool:
        # (gravity breaks the symmetry of a free layer)
        return (self.layer > 0 and self.bottom == "vacuum" and self.mirror
                and self.gravity == 0.0)

    def core_kwargs(self) -> dict:
        """The keyword arguments of _core.solve."""
        kw = {k: getattr(self, k) for k in ("gamma", "delta", "t", "cells", "order",
                                             "grading", "cfl", "dual_energy", "t0",
                                             "buffer", "max_steps")}
        kw.update({k: _OPTION_NAMES[k][getattr(self, k)] for k in _OPTION_NAMES})
        kw["layer"] = 0.5 * self.layer if self.mirrored else self.layer
        kw["bottom"] = _core.SOLVER_BOTTOMS["wall" if self.mirrored else self.bottom]
        if self.gravity > 0 or self.initial != "uniform":
            kw.update(gravity=self.gravity, initial=_core.SOLVER_INITIALS[self.initial])
        if self.bottom == "plate":
            kw.update(plate_amplitude=self.plate[0], plate_frequency=self.plate[1])
        kw.update(solid_fraction=self.solid_fraction, restitution=self.restitution,
                  g0_form=_core.G0_FORMS[self.g0_form])
        if self.rotation != "locked":
            kw.update(rotation=_core.SOLVER_ROTATIONS[self.rotation],
                      roughness=self.roughness, inertia=self.inertia,
                      rotation_relax=self.rotation_relax)
        if self.transport != "euler":
            # the core's one closure block (restitution, roughness, inertia)
            e, beta, kappa = self.transport_model
            kw.update(transport=_core.SOLVER_TRANSPORTS[self.transport], restitution=e,
                      roughness=beta, inertia=kappa,
                      transport_limiter=self.transport_limiter)
        return kw

    def params(self) -> dict:
        """Every input and option, as stored in Solution.params."""
        p = {k: getattr(self, k) for k in ("gamma", "delta", "cells", "order", "mesh",
                                           "cfl", "t0", "limiter", "riemann",
                                           "dual_energy", "grading", "buffer",
                                           "max_steps")}
        if self.layer > 0:
            p.update(layer=self.layer, bottom=self.bottom)
        if self.gravity > 0 or self.initial != "uniform":
            p.update(gravity=self.gravity, initial=self.initial)
        if self.bottom == "plate":
            p.update(plate=tuple(self.plate))
        if self.solid_fraction > 0:
            p.update(solid_fraction=self.solid_fraction, e=self.restitution,
                     g0_form=self.g0_form)
        if self.rotation != "locked":
            p.update(rotation=self.rotation, e=self.restitution, beta=self.roughness,
                     kappa=self.inertia, rotation_relax=self.rotation_relax)
        if self.transport != "euler":
            e, beta, kappa = self.transport_model
            p.update(transport=self.transport, transport_e=e, transport_beta=beta,
                     transport_kappa=kappa, transport_limiter=self.transport_limiter)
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
    d = as_real(delta, "delta", 0.0, np.inf, hi_open=True)
    tt = _output_times(t, d)
    q_lo, q_hi = _core.SOLVER_GRADING_RANGE
    b_lo, b_hi = _core.SOLVER_BUFFER_RANGE
    return _Options(
        gamma=g, delta=d, t=tt,
        cells=DEFAULT_CELLS if cells is None else as_count(cells, "cells", 1, 2 ** 62,
                                                          _core.SOLVER_MAX_CELLS),
        order=as_count(order, "order", 1, 2), mesh=as_choice(mesh, "mesh", _OPTION_NAMES["mesh"]),
        cfl=_DEFAULTS["cfl"] if cfl is None else as_real(cfl, "cfl", 0.0, 1.0,
                                                          lo_open=True),
        limiter=as_choice(limiter, "limiter", _OPTION_NAMES["limiter"]), riemann=as_choice(riemann, "riemann", _OPTION_NAMES["riemann"]),
        grading=as_real(grading, "grading", q_lo, q_hi),
        t0=as_real(t0, "t0", 0.0, float(tt[0])),
        buffer=as_count(buffer, "buffer", b_lo, b_hi),
        dual_energy=as_real(dual_energy, "dual_energy", 0.0, 1.0),
        max_steps=as_count(max_steps, "max_steps", 0, 2 ** 62))


def _check_resources(o: _Options) -> None:
    """MemoryError for a run whose arrays would not fit in memory; then the
    range of cells and the mesh; ValueError for a run that would need too
    many steps."""
    # The workspace as the C core allocates it, plus the copies of the
    # fields at each output time (at most the allocated cells each).
    if o.cells > _core.SOLVER_MAX_CELLS:
        n_eff = o.cells      # no mesh to ask the core about: refused below
    else:
        _check_mesh(o)
        n_eff = int(min(_head_cells(_geometry(o), float(o.t[-1])), 2.0 ** 62)) + 1
    work, cap = _core.workspace_bytes(cells=max(o.cells, n_eff), buffer=o.buffer,
                                      relaxing=o.rotation == "relaxing",
                                      navier_stokes=o.transport == "navier-stokes",
                                      plate=o.bottom == "plate")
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
    steps_est = 2.0 * (max(o.cells, n_eff) + o.buffer) / o.cfl
    if o.max_steps == 0 and steps_est > _MAX_STEPS_ESTIMATE:
        raise ValueError(f"cfl = {o.cfl!r} with cells = {o.cells} would need about "
                         f"{steps_est:.1e} time steps (more than "
                         f"{_MAX_STEPS_ESTIMATE:.0e}); raise cfl, or set max_steps "
                         f"to allow a long run")


def _check_mesh(o: _Options) -> None:
    """The limits of the core that depend on the mesh (ew_solver_check names
    the one that fails), as ValueErrors naming the parameter
    (docs/hardening.md): the first face H (1/N)^q must be a normal number,
    the classical fan of a start at t0 (0 < h < t0) must fit in
    SOLVER_MAX_CELLS cells of the mesh, and so must a finite layer."""
    field = _core.solver_check(**o.core_kwargs())
    t_last = float(o.t[-1])
    if field is None:
        return
    if field == "t":
        raise ValueError(f"t: the last output time {t_last!r} is too small for "
                         f"cells = {o.cells} (the mesh's first cell underflows)")
    if field == "t0":
        raise ValueError(f"t0 = {o.t0!r}: the classical fan of the start does not fit "
                         f"in {_core.SOLVER_MAX_CELLS} cells of the mesh designed "
                         f"for t[-1] = {t_last!r}; choose a smaller t0")
    if field == "layer":
        raise ValueError(f"layer = {o.layer!r} would need more than "
                         f"{_core.SOLVER_MAX_CELLS} cells at cells = {o.cells}; take a "
                         f"smaller layer or fewer cells")
    if field == "transport":
        e, beta, kappa = o.transport_model
        if beta == -1.0:
            raise ValueError(f"transport: {o.transport!r} with smooth spheres (beta = -1) "
                             f"is a monatomic gas and needs gamma = 5/3, got {o.gamma!r}")
        raise ValueError(f"transport: {o.transport!r} has no coefficients at e = {e!r}, "
                         f"beta = {beta!r}, kappa = {kappa!r} with gamma = {o.gamma!r} "
                         "(expwave.transport; rough spheres need the closure's gamma)")
    if field == "gravity" and o.solid_fraction > 0 and o.initial == "hydrostatic":
        raise ValueError(f"gravity = {o.gravity!r} with layer = {o.layer!r}: the floor "
                         f"pressure gamma g L of the isothermal dense layer is beyond that "
                         f"of random close packing at T = 1 (solid_fraction = "
                         f"{o.solid_fraction!r}); take a smaller gravity or layer, or "
                         f"initial='uniform'")
    raise ValueError(f"simulate: {field} is out of range")


def _run(o: _Options, progress: bool, callback):
    """The C run: (frames, info), with the progress bar and the callback."""
    bar = _Progress(o) if progress else None
    if bar is not None and callback is not None:
        def monitor(tm, steps):
            bar(tm, steps)
            callback(tm, steps)
    else:
        monitor = bar if bar is not None else callback
    info = None
    try:
        frames, info = _core.solve(**o.core_kwargs(), monitor=monitor, interval=0.05)
        return frames, info
    finally:
        if bar is not None:
            bar.close(None if info is None else int(info["steps"]))


#: For delta > 0 the run stops at tau = TAU_TERMINAL: beyond it products of
#: the state (C P ~ tau^-3 next to the head, and the same order in the
#: cold tail) leave the range of doubles (measured: the run breaks near
#: tau = 1e108).  Later output times get the values at TAU_TERMINAL, once
#: the kinetic energy is shown to have converged there (_terminal_check).
TAU_TERMINAL = 1e90

#: The transport models of ``simulate(transport=)`` (the core's names).
TRANSPORTS = tuple(sorted(_core.SOLVER_TRANSPORTS, key=_core.SOLVER_TRANSPORTS.get))
#: The flux limiter lambda of transport="navier-stokes": its default (the
#: free-streaming bounds themselves) and range (inf: no limiter);
#: docs/solver.md, section 12.
TRANSPORT_LIMITER = _core.SOLVER_TRANSPORT_LIMITER
TRANSPORT_LIMITER_RANGE = _core.SOLVER_TRANSPORT_LIMITER_RANGE
#: A finite layer stops earlier, at tau = 1e16: once the whole layer
#: streams away, runs to later times break next to the vacuum (measured at
#: the default scene: tau = 3e20 for L = 1 and 10, 1e36 for L = 100, with
#: the density of cells next to the vacuum turning negative), while by tau = 1e16 its
#: kinetic energy has converged to about 1e-9 (docs/solver.md, "Finite
#: layers").  The change still to come is estimated from the last two
#: decades, whose ratio is measured rather than assumed.
TAU_TERMINAL_LAYER = 1e16


def _tau_cap(o) -> float:
    return TAU_TERMINAL_LAYER if o.layer > 0 else TAU_TERMINAL
#: ... to this relative change still to come (estimated from the last
#: decades, KE = E_inf - A tau^-(gamma-1)).
_TERMINAL_RTOL = 1e-6


def _terminal_split(o: _Options):
    """(options of the run that is integrated, index map of the requested
    outputs onto its frames, t_cap or None)."""
    cap = _tau_cap(o)
    if o.gravity > 0:
        # a layer in gravity falls back and collapses: no terminal state to
        # extrapolate to, every output time is integrated
        return o, None, None
    if o.layer > 0 and o.delta == 0:
        # a finite layer is not self-similar at delta = 0 either: it stops
        # at t = 1e16 (measured: runs stall beyond t = 1e100, where the
        # pressure of its cold cells underflows)
        if not float(o.t[-1]) > cap:
            return o, None, None
        t_cap, t_dec = cap, [cap / 100, cap / 10]
    elif not (o.delta > 0 and 1.0 + o.delta * float(o.t[-1]) > cap):
        return o, None, None
    elif 1.0 + o.delta * o.t0 >= cap:
        # a start beyond the cap: nothing to integrate before it; the core's
        # own checks of t0 decide (and name t0)
        return o, None, None
    else:
        t_cap = (cap - 1.0) / o.delta
        # for the convergence estimate: 10 decades before (the half space),
        # or one and two decades before (a finite layer)
        t_dec = ([(cap / 100 - 1.0) / o.delta, (cap / 10 - 1.0) / o.delta] if o.layer > 0
                 else [(cap / 1e10 - 1.0) / o.delta])
    run_t = np.unique(np.concatenate([np.minimum(o.t, t_cap), t_dec, [t_cap]]))
    run_t = run_t[run_t >= o.t0]
    if run_t[0] == 0.0:
        run_t = run_t[1:]
    idx = np.searchsorted(run_t, np.minimum(o.t, t_cap))
    return replace(o, t=np.ascontiguousarray(run_t)), idx, t_cap


def _terminal_check(o: _Options, run: _Options, frames, t_cap: float) -> dict:
    """The kinetic energy still to come after t_cap, from its change over the
    last 10 decades of tau and the exponent gamma - 1 of its approach
    (README, "Kinetic energy at late times"); ValueError if it exceeds
    _TERMINAL_RTOL."""
    k_cap = int(np.searchsorted(run.t, t_cap))
    k_dec = k_cap - 1 if run.t[k_cap - 1] < t_cap else k_cap
    K1, K0 = frames[k_cap]["kinetic"], frames[k_dec]["kinetic"]
    rate = 10.0 * math.log(10.0) * (o.gamma - 1.0)     # tau^-(gamma-1) over 10 decades
    if o.layer > 0:     # the ratio of the last two decades, measured
        Km = frames[k_dec - 1]["kinetic"]
        r = abs(K1 - K0) / abs(K0 - Km) if K0 != Km else 0.0
        rate = -math.log(r) if r > 0.0 else math.inf
    remaining = terminal_remainder(abs(K1 - K0), rate)
    if not remaining <= _TERMINAL_RTOL * abs(K1):
        raise ValueError(
            f"t = {float(o.t[-1])!r}: tau = 1 + delta t (t at delta = 0) beyond "
            f"{_tau_cap(o):.0e} cannot be "
            f"integrated (the state underflows) and the kinetic energy at gamma = {o.gamma!r} "
            f"is still changing there (about {remaining / abs(K1):.1e} relative still to "
            f"come); t must be at most {t_cap!r}")
    return {"t": t_cap, "tau": _tau_cap(o), "kinetic_to_come": remaining}


def terminal_remainder(increment: float, rate: float) -> float:
    """The change still to come after the last increment of a series whose
    increments decay geometrically, by the factor e^-rate from one output
    to the next: increment e^-rate/(1 - e^-rate) = increment/expm1(rate);
    inf for rate <= 0 (no decay) or NaN.

    The one estimator of the kinetic energy to come of the package (the
    terminal check of simulate, :func:`expwave.tables.extrapolate_terminal`,
    :func:`expwave.report.analyses.terminal_from_series`): at late times KE =
    E_inf - A tau^-p, so over outputs spaced by s in ln tau, rate = p s."""
    return increment / math.expm1(rate) if rate > 0.0 else math.inf


def _solution(o: _Options, frames, info) -> Solution:
    def col(name, dtype=np.float64):
        return np.array([f[name] for f in frames], dtype=dtype)

    rot = {}
    if frames and "T_rot" in frames[0]:
        rot = {name: [f[name] for f in frames] for name in _ROTATION_ARRAYS}
        rot["rotational"] = col("rotational")
    if o.bottom == "plate":
        rot.update({name: col(name, {"contact": bool, "separations": np.int64}
                              .get(name, np.float64)) for name in _PLATE_SCALARS})
        info = dict(info, lift_off=frames[-1]["lift_off"] if frames else math.inf)
    return Solution(
        **rot,
        t=o.t.copy(),
        **{name: [f[name] for f in frames] for name in _FRAME_ARRAYS},
        **{name: col(name) for name in _FRAME_SCALARS},
        steps_at=col("steps", np.int64),
        cell_updates_at=col("cell_updates", np.int64),
        n_cells=np.array([len(f["h"]) for f in frames], dtype=np.int64),
        steps=int(info["steps"]), seconds=float(info["seconds"]), cells=o.cells,
        cell_updates=int(info["cell_updates"]), info=dict(info), params=o.params())


def simulate(gamma, delta=None, t=None, cells=None, order=_DEFAULTS["order"],
             mesh=_DEFAULT_NAME["mesh"], cfl=None, progress=None, callback=None, *,
             t0=_DEFAULTS["t0"], limiter=_DEFAULT_NAME["limiter"],
             riemann=_DEFAULT_NAME["riemann"], grading=None,
             buffer=_DEFAULTS["buffer"], max_steps=_DEFAULTS["max_steps"],
             dual_energy=DUAL_ENERGY, rtol=None, layer=None, bottom="wall",
             max_cell_updates=None, gravity=0.0, initial="uniform",
             solid_fraction=None, e=None, g0_form="carnahan-starling",
             rotation=_ROTATION_DEFAULT,
             rotation_relax=_DEFAULTS["rotation_relax"],
             transport="euler", transport_limiter=None, plate=None) -> Solution:
    """Solve the model equations (8) from the initial discontinuity.

    The gas at rest (rho = 1, u = 0, P = 1) fills h > 0 at t = 0; vacuum
    borders it at h = 0 (section 2.3).

    Parameters
    ----------
    gamma : float or Coefficients
        Adiabatic exponent, in (1, 5/3]; or a scalar :class:`Coefficients`
        (``simulate(c, t)``), which gives gamma and delta.
    delta : float
        Dissipation parameter (8d), in [0, inf). 0 gives the classical
        centred rarefaction (13). Not given with a Coefficients.
    t : float or sequence of float
        Output time(s): finite, >= 0, strictly increasing, last one > 0.
        Every output is exactly at its time (the last step is clipped).
        Any finite t: for delta > 0 the run stops at tau = 1 + delta t =
        :data:`TAU_TERMINAL` (1e90; beyond it the state would underflow),
        and later outputs carry the state there, where every integral has
        converged (``info["terminal"]`` says where and how much kinetic
        energy is still to come; ValueError if that is more than 1e-6 of
        it, as for gamma below about 1.07).
    cells : int, optional
        Resolution N, in [1, 1e7]: cells of the designed (graded) region
        0 < h < H(min(t[-1], t_10)), t_10 = 9/delta the time of tau = 10
        (any t[-1] at delta = 0).  Beyond it the head meets cells of the
        mass of the last designed one, added as it advances: about
        N/(2.5 ln 10) = 0.17 N cells per unit of ln tau, so the error at a
        time does not depend on later output times.  Default
        :data:`DEFAULT_CELLS` (200): relative errors of the kinetic energy
        of 1e-5 (gamma = 5/3) to 7e-5 (4/3) at tau = 10 ... 1e3 and about
        1e-5 to tau = 1e8; the momentum is exact at every resolution. Fewer
        than 12 cells warn with :class:`AccuracyWarning`. A request whose
        arrays would not fit in memory raises MemoryError (checked before
        the range). Not given with ``rtol``.
    rtol : float, optional, keyword-only
        Relative tolerance in [1e-9, 0.1] instead of ``cells``: the run is
        repeated at N and N/2 cells, N chosen from the error model
        e ~ N^-2 (starting at 64), until at every output time the
        differences of the kinetic energy, of the momentum and of the
        field u (in L1 over the mass, the N/2 run remapped) are within
        rtol of the kinetic energy, the momentum and sum |u| dh.  They are
        returned as ``kinetic_err``, ``momentum_err`` and ``u_l1_err``;
        they bound the error of the returned (N) run wherever it falls at
        least like 1/N (measured: true error 0.33-0.44 of the estimate at
        delta = 0).  Cost: about 1.25 runs at the N chosen; before each
        pair of runs it is estimated, and beyond ``max_cell_updates``
        (default :data:`RTOL_MAX_CELL_UPDATES`, 2e9, about 4 minutes) the
        call stops with ValueError instead of starting them (at delta = 1,
        t = 100, rtol = 1e-7 asks for about 58,000 cells, 1e10 cell
        updates).  The range is :data:`RTOL_RANGE`.
    max_cell_updates : float, optional, keyword-only
        Budget of the call in cell updates, as estimated before running
        (``info["cost_estimate"]``, the core's ew_solver_cell_updates: 0.8
        to 3.3 times the true count): > 0, ``math.inf`` for no limit.  None
        (default): :data:`RTOL_MAX_CELL_UPDATES` with ``rtol``, no limit
        with ``cells``.  Beyond it: ValueError, before the run.
    solid_fraction : float, optional, keyword-only
        None or 0 (default): the dilute gas of the paper's (8), bit for bit.
        phi0 in (0, :data:`expwave.SOLID_FRACTION_MAX`) = (0, 0.64): the
        dense (Enskog) gas of ``docs/closure.md``, "The dense gas", at the
        initial solid fraction phi0 (``docs/solver.md``, "The dense gas"):
        pressure rho T Z(phi) with phi = phi0 rho, sink g_0(phi) times that
        of (8c).  The units stay those of (7) with a_0 the *dilute* gas's
        sound speed at the initial temperature, so the initial pressure is
        Z(phi0) and the head moves at the dense sound speed c(phi0)
        (``info["sound_speed"]``; ``info["escape_speed"]`` is the front's
        speed U_esc(phi0), ``info["pressure0"]`` Z(phi0)).  The half space
        or a finite ``layer`` (its wall and vacuum bottom with the dense
        gas's), from the discontinuity (``t0`` = 0), and in ``gravity`` on a
        floor (``initial`` "uniform" or the isothermal "hydrostatic"; not
        "isentropic"): there the run stops where the bed at the floor
        reaches close packing (``info["collapse"]``, ``docs/solver.md``
        9.1).
        Output times whose largest density reaches random close
        packing (rho phi0 >= 0.64) are listed in ``info["close_packed"]``
        with a :class:`DensityWarning`.
    e : float, optional, keyword-only
        Normal restitution in (0, 1], which the dense pressure needs and
        (gamma, delta) do not carry: taken from the Coefficients in
        ``simulate(c, t, solid_fraction=phi0)``; required with
        ``simulate(gamma, delta, t, solid_fraction=phi0, e=...)``; unused
        for the dilute gas.
    transport : {"euler", "navier-stokes"}, keyword-only
        "euler" (default): the inviscid model (8), bit for bit.
        "navier-stokes": (8) with the dilute Navier-Stokes-Fourier terms,
        viscous stress (4/3) eta du/dx and heat flux -kappa dT/dx - mu
        drho/dx, with the coefficients of :func:`expwave.transport` at the
        closure's (e, beta, kappa), limited to their free-streaming values
        where the local Knudsen number is large (``docs/solver.md``,
        section 12).  Needs the collision model: a Coefficients
        (``simulate(c, t, transport="navier-stokes")``) or, for smooth
        spheres, ``gamma=5/3`` and ``e=``.  Rough spheres (Kremer, Santos
        and Garzo 2014) add the bulk viscosity to the normal stress with
        ``rotation="locked"`` (whose gamma already holds the zeta_u of the
        cooling rate); with ``rotation="relaxing"`` the terms act on its
        own T_tr and T_rot, without the bulk viscosity and zeta_u.  The
        dilute gas; with ``gravity``, every ``initial`` and ``bottom``
        (the plate with the locked rotation): the floor is a no-slip,
        adiabatic wall whose viscous normal stress joins ``wall_impulse``
        and, on a plate, the plate's work ``injected``
        (``docs/solver.md``, sections 12.5 and 14.3).
    transport_limiter : float, keyword-only
        lambda of the flux limiter, in [1e-3, inf] (:data:`TRANSPORT_LIMITER_RANGE`;
        inf: no limiter): the viscous stress is limited to lambda times the
        pressure p = P/gamma and the heat flux to lambda times the energy
        flux of a half-Maxwellian.  Default :data:`TRANSPORT_LIMITER` (1, the
        bounds themselves).  Only with ``transport="navier-stokes"``.
    g0_form : {"carnahan-starling", "torquato"}, keyword-only
        The contact value g_0 of the dense gas (:func:`expwave.g0`).
    rotation : {"locked", "relaxing"}, keyword-only
        "locked" (default): the model (8), T_rot = theta_0 T_tr everywhere.
        "relaxing": the rotational energy is a field of its own, the
        pressure works on the translational temperature only and the
        collisions exchange and dissipate energy at the rates of the
        rough-sphere rule (``docs/solver.md``, "Relaxing rotation").  It
        needs the closure: ``simulate(c, t, rotation="relaxing")`` with a
        Coefficients c; not with solid_fraction.  For smooth spheres
        (beta = -1) the rotation is decoupled and the run is the locked
        one, bit for bit (T_rot is then None).
    rotation_relax : float in (0, ROTATION_RELAX_MAX], keyword-only
        Factor of the relaxation rate of T_rot/T_tr toward theta_0
        (default 1, the collision rule; large values approach "locked";
        :func:`expwave.rotation_exchange`).  Only with "relaxing".
        The dense gas takes the mesh grading :data:`DENSE_GRADING` (2)
        where ``grading`` is not given (None), in place of the dilute
        default :data:`GRADING` (2.5), which failed at phi0 >= 0.3
        (``docs/solver.md``); a grading given, 2.5 included, is used as
        given.
    layer : float, optional, keyword-only
        None (default): the half space h > 0 of the paper.  A mass L in
        (0, 1e6] (units of h, monolayers): a finite layer 0 < h < L, with
        vacuum at h = 0 and ``bottom`` at h = L; the fields then cover
        [0, L] at every output time (``docs/solver.md``, "Finite layers").
        The mesh is that of the half space below L (so until the head
        reaches the bottom at t = (e^(delta L) - 1)/delta the run equals the
        half-space one, to rounding) and ends at L.
    bottom : {"wall", "vacuum", "plate"}, keyword-only
        What lies at h = L: "wall" (default), a reflecting wall (the layer
        on a vessel's bottom); "vacuum", a free layer, two rarefactions that
        meet in the middle, solved by its symmetry as a wall layer of mass
        L/2 mirrored about h = L/2 (so graded toward both vacuum edges;
        ``cells`` counts the cells of one half).  Only with ``layer``.
        "plate": a vibrating floor, ``plate=(A, f)``, with ``gravity`` > 0.
    plate : (amplitude, frequency) or None, keyword-only
        The floor of ``bottom="plate"`` (required there, refused otherwise)
        at x_floor + A sin(omega t), omega = 2 pi f, in the units of (7):
        the convention of ``dsmc(..., plate=)``; A in [0, 1e6], f in
        (0, 1e6] (:data:`PLATE_MAX`).  The layer starts moving with the
        plate (u = A omega).  The bottom is a one-sided contact: it rides
        the plate while the piston Riemann problem gives a positive
        pressure, is a vacuum edge while free and lands where it meets the
        plate (``docs/solver.md``, "The vibrating floor").  The solution
        then has ``injected`` (the plate's work), ``plate`` (its
        displacement), ``gap``, ``contact``, ``separations`` per output,
        ``info["lift_off"]`` (the first lift-off) and
        :meth:`Solution.period_averages`; ``residual`` counts ``injected``
        and the start's kinetic energy.  At most 1/256 of a period a step.
        With ``transport="navier-stokes"`` the force on the plate is the
        pressure less the viscous normal stress, and the layer leaves where
        that total would not be positive.
    gravity : float, keyword-only
        g in [0, 1e6] (:data:`GRAVITY_RANGE`), units of (7) (those of
        ``dsmc(..., gravity=)``), pointing from the vacuum into the gas,
        toward h = L: u_t + (1/gamma) P_h = g, and with u < 0 toward the
        vacuum d/dt int u dh = g L - F_wall.  0 (default): the run without
        gravity, bit for bit.  > 0 needs ``layer``: on a wall the scheme is
        well balanced (every hydrostatic state at delta = 0 stays at rest to
        rounding); with ``bottom="vacuum"`` the layer falls freely, solved
        directly (not by its symmetry).  The whole layer is disturbed from
        t = 0 and the integrals cover it (``docs/solver.md``, "Gravity").
    initial : {"uniform", "hydrostatic", "isentropic"}, keyword-only
        The initial state of a layer: "uniform" (default, rho = P = 1);
        "hydrostatic", the isothermal layer (T = 1) with P = gamma g h;
        "isentropic", P = gamma g h with P/rho^gamma constant and T = 1 at
        the floor.  The hydrostatic states need gravity > 0 and a wall.
    order : {1, 2}
        1: donor cell; 2 (default): MUSCL-Hancock with the MC limiter.
    mesh : {"graded", "uniform"}
        "graded" (default): faces h_i = H (i/N)^2.5, refined toward the
        vacuum where the solution is singular; "uniform": equal masses.
    cfl : float, optional
        Courant number in (0, 1]. Default 1: the step is synchronised with
        the head (12), which crosses one cell per step; this is both the
        cheapest and the most accurate choice (README, "Solver"). Below 1 the step is
        ``cfl`` times the acoustic limit (positivity is proven for <= 1/2).
        A cfl so small that the run would need more than 1e10 steps (about
        2 (cells + buffer) / cfl) is refused with ValueError unless
        ``max_steps`` is set.
    progress : bool or None
        Show a tqdm progress bar (terminal or Jupyter) over the work: the
        mesh cells the head has crossed, one step each.  None (default):
        only for a run estimated at more than :data:`PROGRESS_CELL_UPDATES`
        (1e8, about 10 s) cell updates.
    callback : callable, optional
        ``callback(t, steps)``, called about every 0.05 s of wall time from
        the running solver. An exception raised in it stops the run and
        propagates.
    t0 : float, keyword-only
        Start from the classical solution (13) at t0 instead of the
        discontinuity (an approximation of order delta t0 for delta > 0;
        kept for measurements); the dense gas starts from the cell averages
        of its own centred rarefaction (D8), 0 < h < c(phi0) t0. Must not
        exceed t[0].
    limiter : {"mc", "minmod", "vanleer"}, riemann : {"acoustic",
        "two-rarefaction"}, grading : float in [1, 8] or None (default
        :data:`GRADING`; :data:`DENSE_GRADING` for the dense gas), buffer : int in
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
    coef = gamma
    model = _transport_model(gamma, e, transport, solid_fraction)
    gamma, delta, t, e_c = _physics_arguments(gamma, delta, t)
    tol = _rtol_argument(rtol, cells)
    budget = _budget_argument(max_cell_updates, tol)
    o = _parse_options(gamma, delta, t, cells, order, mesh, cfl, t0, limiter, riemann,
                       GRADING if grading is None else grading, buffer, max_steps,
                       dual_energy)
    o = _layer_arguments(layer, bottom, o)
    o = _gravity_arguments(gravity, initial, o)
    o = _plate_arguments(plate, o)
    o = _dense_arguments(solid_fraction, e, e_c,
                         g0_form, o, grading is None)
    o = _rotation_arguments(rotation, rotation_relax, coef, o)
    o = _transport_arguments(transport, transport_limiter, model, o)
    if callback is not None and not callable(callback):
        raise TypeError("callback must be callable or None")
    if tol is not None:
        sol = _simulate_rtol(o, tol, progress, callback, budget)
    else:
        sol = _simulate_options(o, progress, callback, budget)
    return _flag_packing(sol, o.solid_fraction or None)


def _rtol_argument(rtol, cells) -> Optional[float]:
    """rtol: None, or a number in RTOL_RANGE (not with cells)."""
    if rtol is None:
        return None
    if cells is not None:
        raise ValueError("simulate: give cells or rtol, not both")
    return as_real(rtol, "rtol", RTOL_RANGE[0], RTOL_RANGE[1])


def _budget_argument(max_cell_updates, tol) -> float:
    """max_cell_updates: None (RTOL_MAX_CELL_UPDATES with rtol, no limit
    without), math.inf (no limit) or a number > 0."""
    if max_cell_updates is None:
        return math.inf if tol is None else float(RTOL_MAX_CELL_UPDATES)
    x = as_real_scalar(max_cell_updates, "max_cell_updates")
    if x == math.inf:
        return x
    return as_real(x, "max_cell_updates", 0.0, math.inf, lo_open=True, hi_open=True)


#: The first resolution tried by rtol, and the largest it may choose.
_RTOL_FIRST_CELLS = 64
_RTOL_MAX_CELLS = 200_000


def _u_l1_distance(a: dict, b: dict) -> float:
    """sum |u_a - u_b| dh with a remapped conservatively onto the cells of b
    (the overlap of their active regions; beyond it both are at rest).

    The remap integrates a's u over b's cells through its cumulative
    integral F(h) = int_0^h u dh', exact at a's faces and interpolated
    monotonically (PCHIP) between them: a piecewise-constant remap (linear
    F) would add a first-order error where the faces of the two meshes do
    not coincide (measured: 1-2e-6 relative in L1(u) at 1500-10000 cells
    against 25600, where nested meshes give 1.9e-8 to 1.5e-6)."""
    from scipy.interpolate import PchipInterpolator
    fa = np.concatenate([[0.0], np.cumsum(a["dh"])])
    fb = np.concatenate([[0.0], np.cumsum(b["dh"])])
    Fa = np.concatenate([[0.0], np.cumsum(a["u"] * a["dh"])])
    top = min(fa[-1], fb[-1])
    fb = fb[fb <= top]
    ua = np.diff(PchipInterpolator(fa, Fa)(fb)) / np.diff(fb)
    return float(np.sum(np.abs(ua - b["u"][:len(fb) - 1]) * np.diff(fb)))


def _rtol_estimates(fine: Solution, coarse: Solution):
    """kinetic_err, momentum_err, u_l1_err per output time and the largest
    ratio of an estimate to rtol times its quantity."""
    kin = np.abs(fine.kinetic - coarse.kinetic)
    mom = np.abs(fine.momentum - coarse.momentum)
    ul1 = np.array([_u_l1_distance({"dh": fine.dh[k], "u": fine.u[k]},
                                   {"dh": coarse.dh[k], "u": coarse.u[k]})
                    for k in range(len(fine.t))])
    norm = np.array([np.sum(np.abs(u) * dh) for u, dh in zip(fine.u, fine.dh)])
    return kin, mom, ul1, norm


def _simulate_rtol(o: _Options, rtol: float, progress, callback, budget: float) -> Solution:
    """Resolution from the error: runs at N and N/2 give the estimates
    (their differences, which bound the error of the N run wherever it
    falls at least like 1/N; measured orders 1.8-3); N grows by the error
    model e ~ N^-2 with a margin of 1.2 until every estimate at every
    output time is within rtol of its quantity.  Before each pair of runs
    their cost is estimated (ew_solver_cell_updates): ValueError if, with
    the cell updates already done, it exceeds the budget."""
    # (a finite layer starts finer: at 32 cells its run to the terminal
    # regime may be refused, the kinetic energy still changing at 1e16)
    N = _RTOL_FIRST_CELLS if o.layer == 0 else 2 * _RTOL_FIRST_CELLS
    runs, done, last = [], 0, None
    while True:
        _rtol_budget(o, rtol, N, done, budget, last)
        fine = _simulate_options(replace(o, cells=N), progress, callback, math.inf)
        coarse = _simulate_options(replace(o, cells=N // 2), False, callback, math.inf)
        runs += [N, N // 2]
        done += _core_cell_updates(fine, o) + _core_cell_updates(coarse, o)
        kin, mom, ul1, norm = _rtol_estimates(fine, coarse)
        live = fine.kinetic > 0
        ratio = max([0.0] + [float(np.max(e[live] / (rtol * q[live])))
                             for e, q in ((kin, fine.kinetic), (mom, fine.momentum),
                                          (ul1, norm)) if np.any(live)])
        if ratio <= 1.0:
            break
        N_new = int(math.ceil(1.2 * N * ratio ** (1.0 / 2.0) / 2.0)) * 2
        N_new = max(N_new, N + 2)
        if N_new > _RTOL_MAX_CELLS:
            raise ValueError(f"rtol = {rtol!r}: the estimated error at cells = {N} is "
                             f"{ratio:.2g} rtol; reaching rtol would need more than "
                             f"{_RTOL_MAX_CELLS} cells")
        N, last = N_new, (N, ratio)
    fine.kinetic_err, fine.momentum_err, fine.u_l1_err = kin, mom, ul1
    fine.info = dict(fine.info, rtol={"rtol": rtol, "cells": N, "runs": runs,
                                      "cell_updates": done})
    fine.params = dict(fine.params, rtol=rtol)
    return fine


def _core_cell_updates(sol: Solution, o: _Options) -> int:
    """The core's cell updates of a run (a mirrored free layer reports
    twice those of the half it solves)."""
    return sol.cell_updates // 2 if o.mirrored else sol.cell_updates


def _run_cost(o: _Options) -> float:
    """Estimated cell updates of the core's run of o (its terminal run)."""
    run, _, _ = _terminal_split(o)
    _check_resources(run)
    return _cost_estimate(run)


def _rtol_budget(o: _Options, rtol: float, N: int, done: int, budget: float,
                 last) -> None:
    """ValueError if the runs at N and N/2, with the `done` cell updates,
    are estimated beyond the budget; `last` is None (the first pair) or
    (the previous N, its error ratio)."""
    need = _run_cost(replace(o, cells=N)) + _run_cost(replace(o, cells=N // 2))
    if done + need <= budget:
        return
    why = ("" if last is None else
           f" (the estimated error at cells = {last[0]} is {last[1]:.2g} rtol)")
    raise ValueError(f"simulate: rtol = {rtol!r} needs cells = {N}{why}: about "
                     f"{need:.2g} more cell updates, with {done:.2g} done, beyond "
                     f"max_cell_updates = {budget:.4g} (the default "
                     f"{RTOL_MAX_CELL_UPDATES:.0e} is about 4 minutes); raise "
                     f"max_cell_updates or rtol")


def _simulate_options(o: _Options, progress, callback, budget: float = math.inf) -> Solution:
    """One run with validated options."""
    run, idx, t_cap = _terminal_split(o)
    _check_resources(run)
    cost = _cost_estimate(run)
    if cost > budget:
        raise ValueError(f"simulate: the run with cells = {o.cells} to t = "
                         f"{float(o.t[-1])!r} is estimated at {cost:.2g} cell updates, "
                         f"beyond max_cell_updates = {budget:.4g}; take fewer cells, an "
                         f"earlier t, or raise max_cell_updates")
    if o.cells < _MIN_ACCURATE_CELLS:
        warnings.warn(f"simulate: cells = {o.cells} cannot give 10 % accuracy (the kinetic "
                      f"energy is off by up to 80 % at 1 cell, 14 % at 8; use at least "
                      f"{_MIN_ACCURATE_CELLS})", AccuracyWarning, stacklevel=4)
    show = cost > PROGRESS_CELL_UPDATES if progress is None else bool(progress)
    frames, info = _run(run, show, callback)
    info = dict(info, cost_estimate=cost)
    if o.solid_fraction > 0:
        info.update(_dense_info(o))
    if o.rotation != "locked" and o.roughness != -1.0:
        info["rotation"] = {"theta0": _rotation_theta(o),
                            "rotation_relax": o.rotation_relax}
    if idx is not None:
        info["terminal"] = _terminal_check(o, run, frames, t_cap)
        frames = [_terminal_frame(frames[j], float(tk), o, t_cap)
                  for j, tk in zip(idx, o.t)]
    frames = [_layer_frame(f, o) for f in frames]
    _collapse_info(frames, info, o.solid_fraction)
    return _solution(o, frames, info)


def _collapse_info(frames, info: dict, phi: float = 0.0) -> None:
    """info["collapse"] and a DensityWarning when a layer in gravity has
    collapsed (the core stops where its largest density exceeds
    SOLVER_COLLAPSE_DENSITY, or for the dense gas of solid fraction phi
    SOLVER_PACKED_FRACTION of close packing; later outputs carry that
    state)."""
    t_c = max([f.get("collapse", 0.0) for f in frames] + [0.0])
    if not t_c > 0:
        return
    later = sum(1 for f in frames if f["t"] > t_c)
    if phi > 0:
        limit = _core.SOLVER_PACKED_FRACTION * _core.SOLID_FRACTION_MAX / phi
        what = (f"reaches {_core.SOLVER_PACKED_FRACTION:g} of random close packing "
                f"(rho = {limit:.4g}; the dense gas's compaction at the floor, where "
                f"its equation of state ends)")
    else:
        limit = _core.SOLVER_COLLAPSE_DENSITY
        what = (f"exceeds {limit:.0e} rho_0 (the dilute model's inelastic collapse, a "
                f"divergence in finite time)")
    info["collapse"] = {"t": t_c, "rho_limit": limit, "outputs_after": later}
    warnings.warn(f"simulate: the layer collapsed at t = {t_c!r}: its density at the "
                  f"floor {what}; the run stopped there and the {later} later output "
                  f"time(s) carry its state", DensityWarning, stacklevel=4)


def _layer_frame(f: dict, o: _Options) -> dict:
    """escaped_momentum of a frame; a free layer solved as a wall layer of
    mass L/2 (symmetric about L/2, where u = 0) mirrored onto [0, L]:
    profiles reflected (u odd, X about L/2), integrals doubled."""
    f = dict(f, escaped_momentum=f["wall_impulse"])
    if not o.mirrored:
        return f
    f["top"] += 0.5 * o.layer      # above the whole layer's bottom
    L = o.layer
    g = dict(f)
    g["h"] = np.concatenate([f["h"], L - f["h"][::-1]])
    g["X"] = np.concatenate([f["X"], L - f["X"][::-1]])
    g["u"] = np.concatenate([f["u"], -f["u"][::-1]])
    for name in ("dh", "rho", "P") + tuple(n for n in _ROTATION_ARRAYS if n in f):
        g[name] = np.concatenate([f[name], f[name][::-1]])
    for name in ("kinetic", "momentum", "internal", "dissipated", "swept", "residual",
                 "vacuum_fix", "entropy_fix", "escaped_momentum") + (
                     ("rotational",) if "rotational" in f else ()):
        g[name] = 2.0 * f[name]
    g["wall_impulse"] = 0.0
    g["cell_updates"] = 2 * f["cell_updates"]
    return g


def _layer_arguments(layer, bottom, o: _Options) -> _Options:
    """layer (None or a mass in (0, SOLVER_MAX_LAYER]) and bottom."""
    if layer is None:
        if not (isinstance(bottom, str) and bottom == "wall"):
            raise ValueError(f"bottom = {bottom!r} needs a finite layer (layer=L); the "
                             "half space (layer=None) has no bottom")
        return o
    L = as_real(layer, "layer", 0.0, _core.SOLVER_MAX_LAYER, lo_open=True)
    if not isinstance(bottom, str) or bottom not in BOTTOMS:
        raise ValueError(f"bottom must be one of {list(BOTTOMS)}, got {bottom!r}")
    if o.t0 != 0.0:
        raise ValueError("t0 must be 0 for a finite layer (the start from (13) is a "
                         "study of the half space)")
    # (its cells within SOLVER_MAX_CELLS: _check_mesh, with the core)
    return replace(o, layer=L, bottom=bottom)


def _gravity_arguments(gravity, initial, o: _Options) -> _Options:
    """gravity (a number in GRAVITY_RANGE, > 0 only for a finite layer) and
    initial (one of INITIALS; the hydrostatic ones need gravity on a wall)."""
    g = as_real(gravity, "gravity", GRAVITY_RANGE[0], GRAVITY_RANGE[1])
    init = as_choice(initial, "initial", INITIALS)
    if g > 0 and o.layer == 0:
        raise ValueError(f"gravity = {g!r} needs a finite layer (layer=L): in the half "
                         "space gravity only moves the whole gas into a freely falling "
                         "frame (x + g t^2/2, u + g t of the gravity = 0 solution), and "
                         "there is no floor to hold it; a free layer in free fall is "
                         "layer=L, bottom='vacuum'")
    if init != "uniform" and not (g > 0 and o.bottom in ("wall", "plate") and o.layer > 0):
        raise ValueError(f"initial = {init!r} is a hydrostatic layer: it needs gravity > 0 "
                         f"and a floor (layer=L, bottom='wall'), got gravity = {g!r}, "
                         f"layer = {o.layer or None!r}, bottom = {o.bottom!r}")
    return replace(o, gravity=g, initial=init)


def _plate_arguments(plate, o: _Options) -> _Options:
    """plate = (amplitude, frequency) of bottom="plate" (refused for the other
    bottoms): a finite layer in gravity, amplitude in [0, PLATE_MAX],
    frequency in (0, PLATE_MAX]."""
    if o.bottom != "plate":
        if plate is not None:
            raise ValueError(f"plate applies to bottom='plate' only, got bottom={o.bottom!r}")
        return o
    if not (o.gravity > 0):
        raise ValueError(f"bottom='plate' needs gravity > 0, got gravity={o.gravity!r}: "
                         "gravity presses the layer onto the plate")
    if isinstance(plate, (str, bytes)) or not hasattr(plate, "__len__") or len(plate) != 2:
        raise TypeError(f"plate must be (amplitude, frequency) for bottom='plate', "
                        f"got {plate!r}")
    amp = as_real(plate[0], "plate amplitude", 0.0, PLATE_MAX)
    freq = as_real(plate[1], "plate frequency", 0.0, PLATE_MAX, lo_open=True)
    if o.rotation != "locked":
        raise ValueError("bottom='plate' is for the Euler and the Navier-Stokes models "
                         "(dilute or dense) with the locked rotation; rotation is not")
    return replace(o, plate=(amp, freq))


def _plate_window(sol: Solution, periods):
    """The first output of the last ``periods`` drive periods of a plate run."""
    return plate_window(sol.t, sol.params, periods)


def _plate_period_averages(sol: Solution, periods, height, rho_max, phase_bins=10) -> dict:
    """Solution.period_averages: the window's averages (trapezoidal in time),
    as ParticleSolution.period_averages forms them."""
    k, i0 = _plate_window(sol, periods)
    z = as_real(height, "height", -math.inf, math.inf)
    if rho_max is not None:
        rho_max = as_real(rho_max, "rho_max", 0.0, math.inf, lo_open=True)
    t, L, per = sol.t[i0:], sol.params["layer"], 1.0 / sol.params["plate"][1]
    w = np.diff(t)
    w = (np.concatenate([w, [0.0]]) + np.concatenate([[0.0], w])) / (2.0 * (t[-1] - t[0]))
    zc = sol.potential[i0:] / (sol.params["gravity"] * L)
    edges = t[0] + per * np.arange(k + 1)
    zp = [float(np.mean(np.interp(np.linspace(a, a + per, 201), t, zc))) for a in edges[:-1]]
    repeat = {}
    for m in (1, 2, 3):
        sel = t + m * per <= t[-1] * (1 + 1e-12)
        d = np.interp(t[sel] + m * per, t, zc) - zc[sel]
        repeat[m] = float(np.sqrt(np.mean(d ** 2))) if d.size else math.nan
    hgt = np.array([sol.top[i] + sol.front[i] - sol.X[i] for i in range(i0, len(sol.t))])
    h = sol.h[-1]
    above = [float(np.interp(z, hh[::-1], h[::-1], left=L, right=0.0)) for hh in hgt]
    rho = np.array(sol.rho[i0:])
    peak = np.max(rho, axis=0)
    phase, rp = plate_phase_means(t, rho, sol.params["plate"][1], k, phase_bins)
    T = np.array([sol.P[i] / (sol.params["gamma"] * sol.rho[i])
                  for i in range(i0, len(sol.t))])
    return {"periods": k, "window": (float(t[0]), float(t[-1])), "z_cm": float(w @ zc),
            "z_cm_err": math.nan, "z_cm_periods": np.array(zp), "repeat": repeat,
            "mass_above": float(w @ above), "h": h.copy(), "height": w @ hgt, "T_tr": w @ T,
            "rho_peak": peak, "rho_mean": w @ rho,
            "fluidized": None if rho_max is None else float(np.sum(sol.dh[-1][peak < rho_max])),
            "phase": phase, "rho_phase": rp, "fluidized_phase": None if rho_max is None
            else float(np.sum(sol.dh[-1][np.max(rp, axis=0) < rho_max])),
            "injected": float(sol.injected[-1] - sol.injected[i0]) / k, "injected_err": math.nan,
            "dissipated": float(sol.dissipated[-1] - sol.dissipated[i0]) / k,
            "dissipated_err": math.nan,
            "separations": int(sol.separations[-1] - sol.separations[i0])}


def _flag_packing(sol: Solution, phi: Optional[float]) -> Solution:
    """With the solid fraction phi of the gas at rho = 1: the output times
    whose largest density exceeds random close packing, rho phi >=
    SOLID_FRACTION_MAX, in ``info["close_packed"]``, and a DensityWarning."""
    if phi is None:
        return sol
    limit = _core.SOLID_FRACTION_MAX / phi
    over = sol.rho_max >= limit
    sol.info["close_packed"] = {"solid_fraction": phi, "rho_limit": limit,
                                "t": sol.t[over].tolist()}
    if np.any(over):
        k = int(np.argmax(over))
        warnings.warn(f"simulate: the density exceeds random close packing "
                      f"({_core.SOLID_FRACTION_MAX:.4g}, rho = {limit:.4g} at solid_fraction "
                      f"= {phi!r}) at {int(np.count_nonzero(over))} of {len(sol.t)} output "
                      f"times, first t = {float(sol.t[k])!r} (rho = {sol.rho_max[k]:.4g}): "
                      f"the dilute model has compressed the gas beyond what spheres "
                      f"can; the answer is outside the model there", DensityWarning,
                      stacklevel=3)
    return sol


#: Below this many cells the kinetic energy is off by more than 10 % in some
#: case (measured, gamma in {1.1, 4/3, 5/3}, delta t up to 1e6: 14 % at 8
#: cells, at most 5.6 % at 12); simulate warns with AccuracyWarning.
_MIN_ACCURATE_CELLS = 12


def _terminal_frame(f: dict, tk: float, o: _Options, t_cap: float) -> dict:
    """The frame of an output time tk > t_cap: the state at t_cap (fields,
    head, front and positions belong to t_cap; the integrals have
    converged, _terminal_check)."""
    return f


def _physics_arguments(gamma, delta, t):
    """simulate(c, t) with c a Coefficients: gamma and delta from it."""
    from .coefficients import Coefficients
    if isinstance(gamma, Coefficients):
        c = gamma
        if t is None:
            t, delta = delta, None
        if delta is not None:
            raise TypeError("simulate: give either a Coefficients (which carries delta) "
                            "or gamma and delta, not both")
        if np.ndim(c.gamma) != 0:
            raise ValueError("simulate: the Coefficients must be scalar (one closure), "
                             f"got gamma of shape {np.shape(c.gamma)}")
        gamma, delta = c.gamma, c.delta
        if delta is None or t is None:
            raise TypeError("simulate: t is required")
        phi = getattr(c, "solid_fraction", None)      # a DenseCoefficients
        return gamma, delta, t, (float(c.e), None if phi is None else float(phi))
    if delta is None or t is None:
        raise TypeError("simulate: delta and t are required (or pass a Coefficients "
                        "and t)")
    return gamma, delta, t, (None, None)


def _dense_arguments(solid_fraction, e, from_c, g0_form, o: _Options,
                     default_grading: bool = True) -> _Options:
    """solid_fraction (None or phi0 in [0, SOLID_FRACTION_MAX), or that of a
    DenseCoefficients), e (from the Coefficients, or given) and g0_form; the
    range is the core's."""
    e_c, phi_c = from_c
    if phi_c is not None:
        if solid_fraction is not None:
            raise TypeError("simulate: give the solid fraction either through the "
                            "DenseCoefficients or as solid_fraction=, not both")
        solid_fraction = phi_c
    if e is not None and e_c is not None:
        raise TypeError("simulate: give e either through the Coefficients or as e=, "
                        "not both")
    if solid_fraction is None:
        return o
    phi = as_real(solid_fraction, "solid_fraction", 0.0, _core.SOLID_FRACTION_MAX,
                  hi_open=True)
    if phi == 0.0:
        return o
    if not isinstance(g0_form, str) or g0_form not in _core.G0_FORMS:
        raise ValueError(f"g0_form must be one of {sorted(_core.G0_FORMS)}, got "
                         f"{g0_form!r}")
    if e is None and e_c is None:
        raise TypeError("simulate: the dense gas (solid_fraction > 0) needs the "
                        "restitution e: pass a Coefficients or e=")
    rest = e_c if e is None else as_real(e, "e", 0.0, 1.0, lo_open=True)
    if o.initial == "isentropic":
        raise ValueError("initial: 'isentropic' is the dilute gas's layer; the dense gas "
                         "(solid_fraction > 0) in gravity starts 'uniform' or "
                         "'hydrostatic' (isothermal, T = 1)")
    grading = DENSE_GRADING if default_grading else o.grading
    return replace(o, solid_fraction=phi, restitution=rest, g0_form=g0_form,
                   grading=grading)


def _transport_model(c, e, transport, solid_fraction):
    """The collision model (e, beta, kappa) of transport="navier-stokes": the
    Coefficients' (simulate(c, t, ...)) or smooth spheres at e=; None for
    Euler (the core checks that its coefficients exist)."""
    from .coefficients import Coefficients
    as_choice(transport, "transport", _core.SOLVER_TRANSPORTS)
    if transport == "euler":
        return None
    phi = getattr(c, "solid_fraction", None) if solid_fraction is None else solid_fraction
    if isinstance(c, Coefficients):
        if e is not None:
            raise TypeError("simulate: give e either through the Coefficients or as "
                            "e=, not both")
        if float(c.beta) != -1.0 and phi is not None and np.all(np.asarray(phi) != 0):
            raise ValueError("solid_fraction must be 0 (or None) for rough spheres with "
                             f"transport={transport!r}: the dense transport coefficients "
                             "are those of smooth spheres (Garzo & Dufty 1999)")
        return (float(c.e), float(c.beta), float(c.kappa))
    if e is None:
        raise TypeError(f"simulate: transport={transport!r} needs the collision "
                        "model: pass a Coefficients, or gamma = 5/3 and e= for smooth "
                        "spheres")
    return (as_real(e, "e", 0.0, 1.0, lo_open=True), -1.0, 0.4)


def _transport_arguments(transport, limiter, model, o: _Options) -> _Options:
    """transport (one of TRANSPORTS) and transport_limiter (lambda in
    TRANSPORT_LIMITER_RANGE, inf allowed), with the collision model."""
    as_choice(transport, "transport", _core.SOLVER_TRANSPORTS)
    if transport == "euler":
        if limiter is not None:
            raise ValueError("transport_limiter: only with transport='navier-stokes'")
        return o
    lo, hi = TRANSPORT_LIMITER_RANGE
    if limiter is None:
        lam = TRANSPORT_LIMITER
    else:
        lam = as_real_scalar(limiter, "transport_limiter")
        if not lam >= lo:          # (NaN too; inf is no limiter)
            raise ValueError(f"transport_limiter must be in [{lo:g}, inf] (inf: no "
                             f"limiter), got {lam!r}")
    return replace(o, transport=transport, transport_model=model, transport_limiter=lam)


def _dense_info(o: _Options) -> dict:
    """The dense gas's initial sound speed, escape speed and pressure in the
    units of (7), from the closure (closure/dense.c)."""
    from .dense import dense_eos, dense_escape_speed
    q = dense_eos(o.solid_fraction, 1.0, o.restitution, o.gamma, o.g0_form)
    return {"solid_fraction": o.solid_fraction, "sound_speed": float(q.c),
            "pressure0": float(q.P),
            "escape_speed": float(dense_escape_speed(o.solid_fraction, o.restitution,
                                                     o.gamma, o.g0_form))}


def _rotation_arguments(rotation, rotation_relax, coef, o: _Options) -> _Options:
    """rotation (one of ROTATIONS) and rotation_relax; "relaxing" takes e,
    beta and kappa from the Coefficients coef (the core checks that its
    gamma and delta are those of the run)."""
    from .coefficients import Coefficients
    from .rotation import ROTATION_RELAX_MAX
    rot = as_choice(rotation, "rotation", ROTATIONS)
    relax = as_real(rotation_relax, "rotation_relax", 0.0, ROTATION_RELAX_MAX,
                    lo_open=True)
    if rot == "locked":
        if relax != _DEFAULTS["rotation_relax"]:
            raise ValueError(f"rotation_relax = {relax!r} needs rotation='relaxing' (the "
                             "locked model has no relaxation rate)")
        return o
    if not isinstance(coef, Coefficients):
        raise TypeError("rotation: 'relaxing' needs the closure's (e, beta, kappa): pass "
                        "a Coefficients, simulate(coefficients(e, beta), t, "
                        "rotation='relaxing')")
    if o.solid_fraction > 0:
        raise ValueError("rotation: 'relaxing' is the dilute gas only (solid_fraction "
                         "must be None or 0)")
    return replace(o, rotation=rot, restitution=float(coef.e), roughness=float(coef.beta),
                   inertia=float(coef.kappa), rotation_relax=relax)


def _rotation_theta(o: _Options) -> float:
    """The closure's theta_0 of the run (closure/rotation.c)."""
    from .rotation import rotation_exchange
    return float(rotation_exchange(o.restitution, o.roughness, o.inertia,
                                   relax=o.rotation_relax).theta0)
