"""What a model answers (:class:`ModelAnswer`), and the scene's result.

An adapter returns one :class:`ModelAnswer` for the output times it was
given; :func:`combine` takes, per output time, the answer of the model that
was chosen there, so one ModelAnswer may hold a different model per time.
:class:`SceneResult` is built from it and adds the SI views.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List

import numpy as np

__all__ = ["ModelAnswer", "SceneResult", "combine", "INTEGRALS", "HEIGHTS"]

#: The integral quantities every answer carries (NaN where a model has none).
INTEGRALS = ("kinetic", "momentum", "internal", "dissipated", "swept", "potential",
             "injected")
#: Heights above the floor (units of length; ``si`` gives m,
#: :meth:`SceneResult.monolayers` particle diameters) and the floor's impulse.
HEIGHTS = ("top", "centre", "wall_impulse")


@dataclass
class ModelAnswer:
    """One model's answer at its output times (or several models', combined).

    models
        The model per output time.
    td
        Dimensionless output times.
    values, errors
        ``name -> array`` per time for :data:`INTEGRALS` plus ``head`` and
        ``front`` (values only); errors are absolute, against the model.
    stated
        Per time, the stated relative error of the kinetic energy against
        the particle gas: the model's own error plus, for a continuum model,
        the hydrodynamic error estimate. This is what the choice compares.
    kind
        Per time, "bound" or "estimate": what the model's own error is (the
        hydrodynamic part of ``stated`` is always an estimate).
    hydrodynamic
        Per time, True where the answer is that of the model (8), so that
        ``stated`` includes the hydrodynamic error estimate (KnudsenWarning).
    h, u, rho, P
        Profiles: one mass grid ``h`` and one row per time.
    cells, notes, flags, reason, extra
        The solver's resolution (0 for other models), what the adapter
        decided, values that are physically impossible (with their error),
        what the model is, and run details (the particle simulation's
        replicas, seed and collisions).
    """

    models: List[str]
    td: np.ndarray
    values: Dict[str, np.ndarray]
    errors: Dict[str, np.ndarray]
    stated: np.ndarray
    kind: List[str]
    h: np.ndarray
    u: np.ndarray
    rho: np.ndarray
    P: np.ndarray
    cells: int = 0
    notes: List[str] = field(default_factory=list)
    flags: List[str] = field(default_factory=list)
    reason: str = ""
    extra: dict = field(default_factory=dict)
    hydrodynamic: List[bool] = None

    def __post_init__(self):
        if self.hydrodynamic is None:
            self.hydrodynamic = [False] * len(self.td)

    def rows(self, k):
        """Profile row k on its own grid (h, u, rho, P)."""
        h = self.h[k] if np.ndim(self.h) == 2 else self.h
        return h, self.u[k], self.rho[k], self.P[k]


def _regrid(pick, h):
    """Profiles of the chosen answers interpolated onto the grid h."""
    n = len(pick)
    u, rho, P = (np.empty((n, h.size)) for _ in range(3))
    for k, (a, j) in enumerate(pick):
        hk, uk, rk, pk = a.rows(j)
        u[k] = np.interp(h, hk, uk)
        rho[k] = np.interp(h, hk, rk)
        P[k] = np.interp(h, hk, pk)
    return u, rho, P


def _span(values, fmt) -> str:
    """'a' or 'a-b' for the smallest and largest of values."""
    v = np.atleast_1d(np.asarray(values, dtype=float))
    lo, hi = float(np.min(v)), float(np.max(v))
    return format(lo, fmt) if lo == hi else f"{lo:{fmt}}-{hi:{fmt}}"


def combine(td, pick, grid) -> ModelAnswer:
    """One ModelAnswer from per-time picks ``(answer, index in answer)``.

    One answer for all times is returned unchanged; otherwise the profiles
    go onto ``grid`` (the scene's mass grid) by linear interpolation.
    """
    answers = {id(a): a for a, _ in pick}
    if len(answers) == 1:
        a = pick[0][0]
        if len(a.td) == len(td):
            return a
    names = list(pick[0][0].values)
    values = {n: np.array([a.values[n][j] for a, j in pick]) for n in names}
    errors = {n: np.array([a.errors[n][j] for a, j in pick]) for n in pick[0][0].errors}
    u, rho, P = _regrid(pick, grid)
    notes, flags, reasons, extra = [], [], [], {}
    for a in answers.values():
        notes += a.notes
        flags += a.flags
        extra.update(a.extra)
        if a.reason and a.reason not in reasons:
            reasons.append(a.reason)
    return ModelAnswer(models=[a.models[j] for a, j in pick], td=np.asarray(td, dtype=float),
                       values=values, errors=errors,
                       stated=np.array([a.stated[j] for a, j in pick]),
                       kind=[a.kind[j] for a, j in pick],
                       hydrodynamic=[a.hydrodynamic[j] for a, j in pick], h=grid, u=u, rho=rho, P=P,
                       cells=max(a.cells for a in answers.values()), notes=notes,
                       flags=flags, reason="; ".join(reasons), extra=extra)


_SI_UNITS = {"kinetic": ("unit_energy", "J/m^2"), "internal": ("unit_energy", "J/m^2"),
             "dissipated": ("unit_energy", "J/m^2"), "swept": ("unit_energy", "J/m^2"),
             "momentum": ("unit_momentum", "kg/(m s)"), "head": ("unit_mass", "kg/m^2"),
             "front": ("unit_length", "m"), "potential": ("unit_energy", "J/m^2"),
             "injected": ("unit_energy", "J/m^2"), "top": ("unit_length", "m"),
             "centre": ("unit_length", "m"), "wall_impulse": ("unit_momentum", "kg/(m s)")}
_LONG = {"kinetic": "kinetic energy per area of the disturbed gas",
         "momentum": "momentum per area toward the vacuum (the nearer one, for a free layer)",
         "internal": "internal energy per area of the disturbed gas",
         "dissipated": "energy per area removed by collisions",
         "swept": "energy per area swept in by the head",
         "head": "mass per area the wave has disturbed, H(t)",
         "front": "position of the vacuum front, X(0, t) = -U_esc a_0 t",
         "potential": "potential energy per area relative to the floor (gravity)",
         "injected": "energy per area the vibrating plate has given the gas since t = 0",
         "top": "height of the top of the gas above the floor (a free layer: its initial "
                "bottom)",
         "centre": "height of the centre of mass above the floor (gravity)",
         "wall_impulse": "momentum per area the floor has given the gas since t = 0"}


@dataclass
class SceneResult:
    """The answer of :meth:`Scene.solve`, in SI and dimensionless.

    model, models, reason, decisions
        The model that answered (several joined by "+"), the model per
        output time, why, and every decision taken on the way.
    t, t_dimensionless, tau
        Output times in s, in the unit of (7), and tau = 1 + delta t.
    kinetic, momentum, internal, dissipated, swept (and ``<name>_err``)
        Dimensionless integral quantities (units of docs/units.md; momentum
        toward the vacuum, toward the nearer one for a free layer) and their
        error estimates against the model that answered (NaN where that model
        does not give the quantity). ``si(name)`` converts to SI.
    head, front
        H(t) (units of h) and X(0, t) = -U_esc t (units of length), exact for
        every solution of (8); from the particle simulation NaN and the
        position of its leftmost particle.
    potential, injected, top, centre, wall_impulse
        With gravity: the potential energy per area relative to the floor
        (``potential_err`` its error), the energy a vibrating plate has
        given the gas (``injected_err``), the heights above the floor of the
        top of the gas and of its centre of mass (units of length; ``si``
        in m, :meth:`monolayers` in particle diameters), and the floor's
        impulse. ``top`` of any layer is L - front; NaN where undefined
        (the half space has no floor).
    h, u, rho, P
        Profiles on one mass grid h (units of h), one row per time.
    terminal
        E_inf, M_inf, h_m of the model (8) with errors and their source (a
        finite layer's own, from the solver of the layer).
    error, met
        Largest relative error estimate of the kinetic energy against the
        model that answered, and whether it is within rtol.
    stated_error, total_error, accurate, error_kind
        Per time, the stated relative error of the kinetic energy against
        the particle gas (the model's own plus, for a continuum model, the
        hydrodynamic error estimate), its largest value, whether that is
        within rtol (else ``AccuracyWarning``), and per time "bound" or
        "estimate".
    hydro_error, knudsen, hydrodynamic
        Per time, the estimated error of the model (8) against the particle
        gas, the Knudsen number it rests on (docs/scenes.md), and whether
        the answer there is the model (8)'s.
    flags
        Physically impossible values reported (negative energy or density),
        each with its error.
    extra
        Run details: for the particle simulation ``dsmc_replicas``,
        ``dsmc_seed``, ``dsmc_collisions`` and, when rtol chose the replicas,
        ``dsmc_replicas_needed``, ``dsmc_replicas_cap``,
        ``dsmc_collisions_per_replica``.
    gravity
        g t/a_0, g D/a_0^2 and their effects at the last time.
    """

    scene: "Scene"
    model: str
    reason: str
    decisions: list
    rtol: float
    t: np.ndarray
    t_dimensionless: np.ndarray
    kinetic: np.ndarray
    kinetic_err: np.ndarray
    momentum: np.ndarray
    momentum_err: np.ndarray
    internal: np.ndarray
    internal_err: np.ndarray
    dissipated: np.ndarray
    dissipated_err: np.ndarray
    swept: np.ndarray
    swept_err: np.ndarray
    head: np.ndarray
    front: np.ndarray
    h: np.ndarray
    u: np.ndarray
    rho: np.ndarray
    P: np.ndarray
    cells: int
    terminal: dict
    hydro_error: np.ndarray
    knudsen: np.ndarray
    gravity: dict
    seconds: float
    models: tuple = ()
    stated_error: np.ndarray = None
    error_kind: tuple = ()
    hydrodynamic: tuple = ()
    flags: list = field(default_factory=list)
    extra: dict = field(default_factory=dict)
    potential: np.ndarray = None
    potential_err: np.ndarray = None
    injected: np.ndarray = None
    injected_err: np.ndarray = None
    top: np.ndarray = None
    centre: np.ndarray = None
    wall_impulse: np.ndarray = None

    @property
    def tau(self) -> np.ndarray:
        return 1.0 + self.scene.delta * self.t_dimensionless

    @property
    def error(self) -> float:
        return float(np.max(self.kinetic_err / np.abs(self.kinetic)))

    @property
    def met(self) -> bool:
        """True when the error estimate against the model is within rtol."""
        return bool(self.error <= self.rtol)

    @property
    def total_error(self) -> float:
        """Largest stated error against the particle gas (see stated_error)."""
        return float(np.max(self.stated_error))

    @property
    def accurate(self) -> bool:
        """True when the stated error against the particle gas is within rtol."""
        return bool(self.total_error <= self.rtol)

    def si(self, name: str) -> np.ndarray:
        """An integral quantity (or its ``_err``) in SI units (see ``units``)."""
        base = name[:-4] if name.endswith("_err") else name
        if base not in _SI_UNITS:
            raise ValueError(f"name must be one of {sorted(_SI_UNITS)} (or <name>_err), got {name!r}")
        return np.asarray(getattr(self, name), dtype=float) * getattr(self.scene, _SI_UNITS[base][0])

    def monolayers(self, name: str) -> np.ndarray:
        """A height (``top``, ``centre``) in particle diameters: in m over
        the diameter sigma, the thickness of one monolayer of spheres."""
        if name not in ("top", "centre"):
            raise ValueError(f"name must be 'top' or 'centre', got {name!r}")
        return self.si(name) / self.scene.diameter

    @property
    def units(self) -> dict:
        return {k: v[1] for k, v in _SI_UNITS.items()}

    def terminal_si(self) -> dict:
        """E_inf (J/m^2), M_inf (kg/(m s)), h_m (kg/m^2), with errors."""
        s, T = self.scene, self.terminal
        return {"E_inf": T["E_inf"] * s.unit_energy, "E_inf_err": T["E_inf_err"] * s.unit_energy,
                "M_inf": T["M_inf"] * s.unit_momentum, "h_m": T["h_m"] * s.unit_mass,
                "h_m_err": T["h_m_err"] * s.unit_mass}

    def to_pandas(self):
        """The integral quantities per time, in SI, as a pandas DataFrame."""
        import pandas as pd
        cols = {"t": self.t, "tau": self.tau}
        for n in INTEGRALS:
            cols[n] = self.si(n)
            cols[n + "_err"] = self.si(n + "_err")
        for n in ("head", "front") + HEIGHTS:
            cols[n] = self.si(n)
        cols["model"] = list(self.models)
        cols["stated_error"] = self.stated_error
        df = pd.DataFrame(cols).set_index("t")
        df.attrs["units"] = dict(t="s", tau="1", model="-", stated_error="1", **self.units,
                                 **{n + "_err": self.units[n] for n in INTEGRALS})
        df.attrs["model"] = self.model
        return df

    def to_xarray(self):
        """Profiles and integrals as an xarray.Dataset (SI; units in attributes).

        Coordinates: ``time`` (s) and ``mass`` (mass coordinate, kg/m^2, from
        the edge next to the vacuum).
        """
        import xarray as xr
        s = self.scene
        nt = len(self.t)
        coords = {"time": ("time", self.t, {"units": "s", "long_name": "time since release"}),
                  "mass": ("mass", self.h * s.unit_mass,
                           {"units": "kg/m^2", "long_name": "Lagrangian mass coordinate "
                            "(mass per area from the vacuum edge)"})}
        prof = {}
        if self.u is not None and np.ndim(self.u) == 2 and self.u.shape == (nt, self.h.size):
            prof = {"velocity": (self.u * s.unit_velocity, "m/s", "velocity (< 0: toward the vacuum)"),
                    "density": (self.rho * s.density, "kg/m^3", "density"),
                    "pressure": (self.P * s.unit_pressure, "Pa", "granular pressure")}
        data = {k: (("time", "mass"), v, {"units": u, "long_name": ln})
                for k, (v, u, ln) in prof.items()}
        for n in INTEGRALS + ("head", "front") + HEIGHTS:
            data[n] = ("time", self.si(n), {"units": self.units[n], "long_name": _LONG[n]})
        for n in INTEGRALS:
            data[n + "_err"] = ("time", self.si(n + "_err"),
                                {"units": self.units[n], "long_name": f"error estimate of {n}"})
        data["model"] = ("time", np.array(self.models, dtype=str),
                         {"long_name": "the model that answered at that time"})
        data["stated_error"] = ("time", self.stated_error,
                                {"units": "1", "long_name": "stated relative error of the "
                                 "kinetic energy against the particle gas (an estimate)"})
        return xr.Dataset(data, coords=coords,
                          attrs={"model": self.model, "reason": self.reason,
                                 "decisions": "\n".join(self.decisions), "rtol": self.rtol,
                                 "scene": repr(s)})

    def describe(self) -> str:
        """The model, the decisions and the integral quantities in SI, as text."""
        lines = [f"model: {self.model} ({self.reason})",
                 f"error estimate (KE, against that model): {self.error:.2g} "
                 f"({'meets' if self.met else 'does not meet'} rtol = {self.rtol:g})",
                 f"stated error (KE, against the particle gas): {self.total_error:.2g} "
                 f"({'meets' if self.accurate else 'does not meet'} rtol = {self.rtol:g})",
                 f"hydrodynamic error estimate: {_span(self.hydro_error, '.2g')} "
                 f"(Kn = {_span(self.knudsen, '.3g')})",
                 "decisions:"] + [f"  - {d}" for d in self.decisions]
        lines += [f"  - impossible value: {f}" for f in self.flags]
        lines.append(f"{'t [s]':>11} {'model':>9} {'KE [J/m^2]':>12} {'+-':>9} {'stated':>8} "
                     f"{'M [kg/(m s)]':>13} {'H [kg/m^2]':>11} {'front [m]':>10}")
        ke, kee, m, H, X = (self.si("kinetic"), self.si("kinetic_err"), self.si("momentum"),
                            self.si("head"), self.si("front"))
        for k in range(len(self.t)):
            lines.append(f"{self.t[k]:11.4g} {self.models[k]:>9} {ke[k]:12.5g} {kee[k]:9.2g} "
                         f"{self.stated_error[k]:8.2g} {m[k]:13.5g} {H[k]:11.4g} {X[k]:10.4g}")
        lines += self._gravity_lines()
        T = self.terminal_si()
        where = "half-space" if self.scene.layer is None else "this layer"
        lines.append(f"terminal (model (8), {where}): E_inf = {T['E_inf']:.5g} J/m^2 "
                     f"(+- {T['E_inf_err']:.2g}), M_inf = {T['M_inf']:.5g} kg/(m s), "
                     f"h_m = {T['h_m']:.5g} kg/m^2 = {self.terminal['h_m']:.4g} monolayers")
        return "\n".join(lines)

    def _gravity_lines(self) -> list:
        """Potential energy, heights and wall impulse per time, where given."""
        if self.top is None or not np.any(np.isfinite(self.top)):
            return []
        lines = [f"{'t [s]':>11} {'PE [J/m^2]':>12} {'top [m]':>10} {'top [d]':>8} "
                 f"{'c.o.m. [m]':>11} {'c.o.m. [d]':>10} {'wall [kg/(m s)]':>15}"
                 + (f" {'injected [J/m^2]':>16}" if np.any(np.isfinite(self.injected)) else "")]
        pe, top, cm, w, inj = (self.si(n) for n in ("potential", "top", "centre",
                                                    "wall_impulse", "injected"))
        dt, dc = self.monolayers("top"), self.monolayers("centre")
        for k in range(len(self.t)):
            lines.append(f"{self.t[k]:11.4g} {pe[k]:12.5g} {top[k]:10.4g} {dt[k]:8.4g} "
                         f"{cm[k]:11.4g} {dc[k]:10.4g} {w[k]:15.5g}"
                         + (f" {inj[k]:16.5g}" if np.any(np.isfinite(inj)) else ""))
        lines.append("heights above the floor; [d]: in particle diameters (monolayers)")
        return lines

    def __repr__(self) -> str:
        return (f"SceneResult(model={self.model!r}, times={len(self.t)}, "
                f"error={self.error:.2g}, stated_error={self.total_error:.2g}, "
                f"rtol={self.rtol:g})")
