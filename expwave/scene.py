"""A scene in physical units, and the cheapest model that answers it.

:class:`Scene` takes a granular gas in SI units (particle diameter and
density, solid fraction, granular temperature or sound speed, optionally a
finite layer and gravity), derives the closure and the scales of the paper's
(7), and says where the paper's model is not to be trusted (closure validity,
gravity, Knudsen number, density). :meth:`Scene.solve` answers at given times
in SI and in the dimensionless variables, with the model chosen by the
measured rules of ``docs/scenes.md``, every decision recorded, and an error
estimate.

Units (docs/scenes.md, docs/units.md): with m = rho_p pi sigma^3/6 the particle
mass, rho_0 = rho_p nu the initial density and a_0 the initial sound speed,

- one unit of h (mass per area) is m/sigma^2, one "monolayer";
- one unit of length is m/(sigma^2 rho_0) = pi sigma/(6 nu);
- one unit of time is that length over a_0;
- velocities are in a_0, energies per area in m a_0^2/sigma^2, momenta per
  area in m a_0/sigma^2, pressure in P_0 = rho_0 T_0, density in rho_0.
"""
from __future__ import annotations

import inspect
import math
import time as _time
import warnings
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np

from . import analytic as an
from ._validate import as_real_array, as_real_scalar, check_range
from .coefficients import KAPPA_SOLID_SPHERE, beta_min, coefficients
from .errors import DensityWarning, GravityWarning, KnudsenWarning, _closure_reasons
from .solver import simulate

__all__ = ["Scene", "SceneResult", "MODELS", "MEAN_FREE_PATH_H", "CLOSE_PACKED_LAYER"]

#: Models that :meth:`Scene.solve` can use (``model=``).
MODELS = ("auto", "exact", "table", "composite", "solver", "dsmc")

#: Hard-sphere mean free path in units of h, 1/(sqrt(2) pi), at any density
#: (docs/verification.md, item 11).
MEAN_FREE_PATH_H = 1.0 / (math.sqrt(2.0) * math.pi)

#: Particles per sigma^2 in a close-packed (hexagonal) layer: 2/sqrt(3).
CLOSE_PACKED_LAYER = 2.0 / math.sqrt(3.0)

#: Largest solid fraction accepted (random close packing is about 0.64).
SOLID_FRACTION_MAX = 0.64

# ---------------------------------------------------------------- measured
# Every constant below is set by a measurement; docs/scenes.md gives the
# tables and the commands (benchmarks/scene_thresholds.py).

#: Composite formula: relative error of its kinetic energy against the model
#: (8) is at most C_COMPOSITE (tau - 1) (measured maximum 0.531 over
#: gamma in [1.01, 5/3], tau - 1 in [1e-4, 1]; rounded up).
C_COMPOSITE = 0.55
#: Solver: the relative KE error at N cells is at most C_SOLVER N^-P_SOLVER
#: (measured over gamma in [1.01, 5/3], tau in [1.01, 1e3], 25-800 cells:
#: observed order 2.00 at the 10th percentile, median 2.06; C is set by
#: gamma = 1.01, tau = 1e3, 25 cells).
C_SOLVER = 46.1
P_SOLVER = 2.0
#: Resolution limits of the solver rule.
SOLVER_MIN_CELLS = 50
SOLVER_MAX_CELLS = 51200
#: Hydrodynamics against the particle gas: the model's error in the kinetic
#: energy is estimated as K_HYDRO sqrt(Kn) for smooth spheres (the DSMC's
#: measured deficits over sqrt(Kn) lie in 0.35-0.58 at Kn from 0.011 to 0.2,
#: docs/scenes.md) and K_ROUGH sqrt(Kn) for rough spheres, whose rotational
#: partition departs from the closure's theta_0 (one measured scene: 0.85).
K_HYDRO = 0.6
K_ROUGH = 0.9
#: "A few percent": the density correction above which DensityWarning.
DENSITY_CORRECTION_MAX = 0.03
#: Particle simulation: replicas in auto mode, and its relative bias from
#: the finite particle number (docs/dsmc.md: about 1 % at the default density).
DSMC_REPLICAS = 8
DSMC_BIAS = 0.01

_PROFILE_POINTS = 257


def _dsmc_function():
    """expwave.dsmc if this version of expwave has it, else None."""
    try:
        from . import dsmc as mod
    except ImportError:
        return None
    f = getattr(mod, "dsmc", mod)
    return f if callable(f) else None


def _terminal_function():
    """expwave.terminal (the shipped table) if this version has it, else None."""
    import expwave
    f = getattr(expwave, "terminal", None)
    return f if callable(f) else None


def _simulate_has_rtol() -> bool:
    try:
        return "rtol" in inspect.signature(simulate).parameters
    except (TypeError, ValueError):
        return False


def _positive(value, name, hi=math.inf, hi_open=True):
    v = as_real_scalar(value, name)
    check_range(np.asarray(v), name, 0.0, hi, lo_open=True, hi_open=hi_open)
    return v


def enskog_g0(solid_fraction):
    """Carnahan-Starling pair correlation at contact, (1 - nu/2)/(1 - nu)^3."""
    nu = np.asarray(solid_fraction, dtype=float)
    return (1.0 - 0.5 * nu) / (1.0 - nu) ** 3


def _terminal_by_solver(gamma: float):
    """E_inf at delta = 1 from two solver runs to tau = 1e8, extrapolated.

    Returns (E_inf, error). Used for the Knudsen number (which needs h_m to a
    few percent) when the terminal table is not available.
    """
    from .analyses import terminal_from_series
    tau = np.logspace(0.25, 8.0, 32)
    fine = simulate(gamma, 1.0, tau - 1.0, cells=400)
    coarse = simulate(gamma, 1.0, tau - 1.0, cells=200)
    E_f, X_f, _ = terminal_from_series(tau, fine.kinetic, gamma)
    E_c, _, _ = terminal_from_series(tau, coarse.kinetic, gamma)
    return E_f + (E_f - E_c) / 3.0, math.hypot(abs(E_f - E_c), X_f)


class Scene:
    """A granular gas released into vacuum, in SI units.

    Parameters
    ----------
    e : float
        Normal restitution, in (0, 1].
    beta : float
        Tangential restitution, in [-1, 1] (-1 smooth, default).
    kappa : float
        Reduced moment of inertia 4 I/(m sigma^2), in (0, 2/3] (0.4: solid).
    diameter : float, keyword-only
        Particle diameter sigma in m, > 0.
    particle_density : float, keyword-only
        Density of the particles' material in kg/m^3, > 0.
    solid_fraction : float, keyword-only
        Volume fraction nu of the undisturbed gas, in (0, 0.64).
    temperature : float, keyword-only
        T_0 = P_0/rho_0 in m^2/s^2 (translational granular temperature per
        unit mass); a_0 = sqrt(gamma T_0).
    sound_speed : float, keyword-only
        a_0 in m/s. Exactly one of ``temperature`` and ``sound_speed``.
    monolayers, layer_mass, thickness : float, keyword-only
        At most one, for a finite layer: its mass in units of h
        (monolayers, one particle per sigma^2), in kg/m^2, or its initial
        thickness in m. None of them: the paper's half-space.
    bottom : {"wall", "vacuum"}, keyword-only
        What is below a finite layer: a reflecting wall or vacuum.
    gravity : float, keyword-only
        g in m/s^2, >= 0 (default 0, as in the paper); used only to say
        whether gravity would change the answer (it is not in the model).

    Warns
    -----
    ClosureWarning
        When the closure is outside its validity.
    DensityWarning
        When the dilute model's neglected density correction exceeds
        3 % (docs/scenes.md).
    """

    def __init__(self, e, beta=-1.0, kappa=KAPPA_SOLID_SPHERE, *, diameter, particle_density,
                 solid_fraction, temperature=None, sound_speed=None, monolayers=None,
                 layer_mass=None, thickness=None, bottom="wall", gravity=0.0):
        self.e = as_real_scalar(e, "e")
        self.beta = as_real_scalar(beta, "beta")
        self.kappa = as_real_scalar(kappa, "kappa")
        self.diameter = _positive(diameter, "diameter")
        self.particle_density = _positive(particle_density, "particle_density")
        self.solid_fraction = _positive(solid_fraction, "solid_fraction", SOLID_FRACTION_MAX)
        if (temperature is None) == (sound_speed is None):
            raise ValueError("give exactly one of temperature (T_0 in m^2/s^2, > 0) and "
                             "sound_speed (a_0 in m/s, > 0)")
        layers = [(n, v) for n, v in (("monolayers", monolayers), ("layer_mass", layer_mass),
                                      ("thickness", thickness)) if v is not None]
        if len(layers) > 1:
            raise ValueError("give at most one of monolayers, layer_mass and thickness "
                             f"(got {', '.join(n for n, _ in layers)})")
        if not isinstance(bottom, str):
            raise TypeError(f"bottom must be 'wall' or 'vacuum', not {type(bottom).__name__}")
        if bottom not in ("wall", "vacuum"):
            raise ValueError(f"bottom must be 'wall' or 'vacuum', got {bottom!r}")
        if bottom == "vacuum" and not layers:
            raise ValueError("bottom='vacuum' needs a finite layer (monolayers, layer_mass "
                             "or thickness)")
        self.bottom = bottom
        self.gravity = as_real_scalar(gravity, "gravity")
        check_range(np.asarray(self.gravity), "gravity", 0.0, math.inf, hi_open=True)

        # the closure (validates e, beta, kappa and warns if invalid)
        c = coefficients(self.e, self.beta, self.kappa)
        self.coefficients = c
        self.gamma, self.delta, self.theta_0 = float(c.gamma), float(c.delta), float(c.theta)
        self.valid = bool(c.valid)
        self.invalid_reasons = [text for _, text in _closure_reasons(c, 1.0)] if not self.valid else []
        self.beta_min = float(beta_min(self.e, self.kappa))
        self._model_applies = (math.isfinite(self.gamma) and 1.0 < self.gamma <= 5.0 / 3.0
                               and math.isfinite(self.delta) and self.delta >= 0.0)

        # the scales of (7) in SI
        sigma, nu = self.diameter, self.solid_fraction
        self.particle_mass = self.particle_density * math.pi * sigma ** 3 / 6.0
        self.density = self.particle_density * nu
        self.number_density = 6.0 * nu / (math.pi * sigma ** 3)
        if temperature is not None:
            self.temperature = _positive(temperature, "temperature")
            if not self._model_applies:
                raise ValueError(f"temperature: the closure gives gamma = {self.gamma:.6g}, so "
                                 "a_0 = sqrt(gamma T_0) is undefined; give sound_speed")
            self.sound_speed = math.sqrt(self.gamma * self.temperature)
        else:
            self.sound_speed = _positive(sound_speed, "sound_speed")
            self.temperature = (self.sound_speed ** 2 / self.gamma
                                if self._model_applies else math.nan)
        self.unit_mass = self.particle_mass / sigma ** 2               # kg/m^2, one monolayer
        self.unit_length = self.particle_mass / (sigma ** 2 * self.density)  # m
        self.unit_time = self.unit_length / self.sound_speed          # s
        self.unit_velocity = self.sound_speed                          # m/s
        self.unit_energy = self.unit_mass * self.sound_speed ** 2      # J/m^2
        self.unit_momentum = self.unit_mass * self.sound_speed         # kg/(m s)
        self.unit_pressure = self.density * self.sound_speed ** 2 / self.gamma \
            if self._model_applies else math.nan                     # Pa, P_0 = rho_0 T_0
        self.mean_free_path = MEAN_FREE_PATH_H * self.unit_length      # m

        # the layer, in units of h
        if not layers:
            self.layer = None
        else:
            name, v = layers[0]
            v = _positive(v, name)
            self.layer = {"monolayers": v, "layer_mass": v / self.unit_mass,
                          "thickness": v / self.unit_length}[name]
        # density corrections the dilute model neglects
        self.g0 = float(enskog_g0(nu))
        self.collision_rate_correction = self.g0 - 1.0
        self.pressure_correction = 2.0 * (1.0 + self.e) * nu * self.g0
        self.density_correction = max(self.collision_rate_correction, self.pressure_correction)
        if self.density_correction > DENSITY_CORRECTION_MAX:
            warnings.warn(
                f"solid fraction {nu:g}: the dilute model neglects the Enskog factor "
                f"g_0 = {self.g0:.4f} (collision rate {100 * self.collision_rate_correction:.1f} % "
                f"higher) and the collisional pressure 2 (1 + e) nu g_0 = "
                f"{100 * self.pressure_correction:.1f} % of the kinetic one, more than "
                f"{100 * DENSITY_CORRECTION_MAX:g} %; the answer is that of a dilute gas",
                DensityWarning, stacklevel=2)
        self._terminal = None

    # ------------------------------------------------------------ derived
    @property
    def half_space(self) -> bool:
        return self.layer is None

    @property
    def escape_speed(self) -> float:
        """U_esc a_0 = 2 a_0/(gamma - 1) in m/s, (13e)."""
        return 2.0 * self.sound_speed / (self.gamma - 1.0)

    def wave_head(self, t):
        """Mass coordinate of the head H(t) = ln(1 + delta t)/delta, (12), units of h."""
        t = np.asarray(t, dtype=float)
        return t if self.delta == 0.0 else np.log1p(self.delta * t) / self.delta

    @property
    def t_bottom(self) -> float:
        """Dimensionless time until which a finite layer is the half-space solution.

        Wall: the head reaches the wall, (e^(delta L) - 1)/delta; vacuum: the two
        heads meet in the middle, (e^(delta L/2) - 1)/delta. inf for the half-space.
        """
        if self.layer is None:
            return math.inf
        L = self.layer if self.bottom == "wall" else 0.5 * self.layer
        return L if self.delta == 0.0 else math.expm1(self.delta * L) / self.delta

    def terminal(self) -> dict:
        """Terminal quantities of the model (8), dimensionless (half-space).

        E_inf, E_inf_err, M_inf = 1/(gamma delta) (exact), h_m = M_inf^2/(2 E_inf)
        (56), h_m_err, source. From the shipped table (``expwave.terminal``)
        when this version has it, otherwise from two solver runs to tau = 1e8
        extrapolated in tau and resolution. Infinite at delta = 0.
        """
        if self._terminal is not None:
            return self._terminal
        if not self._model_applies:
            raise ValueError(f"the closure gives gamma = {self.gamma:.6g}, delta = "
                             f"{self.delta:.6g}: the model (8) needs 1 < gamma <= 5/3, delta >= 0")
        g, d = self.gamma, self.delta
        if d == 0.0:
            out = dict(E_inf=math.inf, E_inf_err=0.0, M_inf=math.inf, h_m=math.inf,
                       h_m_err=0.0, source="exact (delta = 0: everything escapes)")
        else:
            tf = _terminal_function()
            if tf is not None:
                T = tf(g, d)
                E, err = float(np.asarray(T.E_inf)), float(np.asarray(T.E_inf_err))
                source = "table (expwave.terminal)"
            else:
                E1, err1 = _terminal_by_solver(g)
                E, err = E1 / d, err1 / d
                source = ("solver runs to tau = 1e8 at 200 and 400 cells, extrapolated "
                          "(the terminal table is not available in this version)")
            M = 1.0 / (g * d)
            hm = M * M / (2.0 * E)
            out = dict(E_inf=E, E_inf_err=err, M_inf=M, h_m=hm, h_m_err=hm * err / E,
                       source=source)
        self._terminal = out
        return out

    def knudsen(self, t=None) -> float:
        """Kn = 0.225 / (mass the answer rests on), dimensionless.

        The mass is the smallest of the escaping mass h_m (56), the layer L
        and, at time t, the disturbed mass H(t) (docs/scenes.md).
        """
        masses = [self.terminal()["h_m"]]
        if self.layer is not None:
            masses.append(self.layer)
        if t is not None:
            masses.append(float(self.wave_head(t)))
        return MEAN_FREE_PATH_H / min(masses)

    def hydro_error(self, t=None) -> float:
        """Estimated relative error of the model (8) against the particle gas."""
        rough = self.beta > -1.0 and self.delta > 0.0
        return (K_ROUGH if rough else K_HYDRO) * math.sqrt(self.knudsen(t))

    def gravity_numbers(self, t_seconds) -> dict:
        """g t/a_0 and g D/a_0^2 and the effects they measure (docs/scenes.md).

        D is the depth of the gas involved: the layer's thickness, or the
        initial depth of the disturbed gas H(t) unit_length, whichever is less.
        The effect on the momentum is (g t/a_0) gamma ln(tau)/(1 - 1/tau) (the
        momentum gravity removes from the disturbed gas over the momentum of
        (8)); the stratification is gamma g D/a_0^2 (the hydrostatic change
        of the initial pressure across D, relative to P_0).
        """
        ts = float(t_seconds)
        t = ts / self.unit_time
        g = self.gravity
        H = float(self.wave_head(t))
        D = (min(H, self.layer) if self.layer is not None else H) * self.unit_length
        gt = g * ts / self.sound_speed
        if self.delta == 0.0 or t == 0.0:
            ratio = self.gamma
        else:
            tau = 1.0 + self.delta * t
            ratio = self.gamma * math.log(tau) / (1.0 - 1.0 / tau)
        return {"g_t_over_a0": gt, "g_D_over_a0sq": g * D / self.sound_speed ** 2,
                "depth": D, "momentum_effect": gt * ratio,
                "stratification": self.gamma * g * D / self.sound_speed ** 2}

    # ------------------------------------------------------------ display
    def _rows(self):
        def f(v, unit=""):
            return f"{v:.6g} {unit}".rstrip()
        rows = [
            ("e, beta, kappa", f"{self.e:g}, {self.beta:g}, {self.kappa:g}"),
            ("gamma, delta, theta_0", f"{self.gamma:.6g}, {self.delta:.6g}, {self.theta_0:.6g}"),
            ("closure valid", "yes" if self.valid else "no: " + "; ".join(self.invalid_reasons)),
            ("beta_min(e)", f(self.beta_min)),
            ("diameter", f(self.diameter, "m")),
            ("particle density", f(self.particle_density, "kg/m^3")),
            ("solid fraction", f(self.solid_fraction)),
            ("particle mass m", f(self.particle_mass, "kg")),
            ("gas density rho_0", f(self.density, "kg/m^3")),
            ("temperature T_0", f(self.temperature, "m^2/s^2")),
            ("sound speed a_0", f(self.sound_speed, "m/s")),
            ("escape speed 2 a_0/(gamma-1)", f(self.escape_speed, "m/s")),
            ("unit of h (monolayer)", f(self.unit_mass, "kg/m^2")),
            ("unit of length", f(self.unit_length, "m")),
            ("unit of t", f(self.unit_time, "s")),
            ("unit of energy", f(self.unit_energy, "J/m^2")),
            ("initial pressure P_0", f(self.unit_pressure, "Pa")),
            ("mean free path", f(self.mean_free_path, "m")),
            ("Enskog g_0 (Carnahan-Starling)", f(self.g0)),
            ("layer", "half-space" if self.layer is None else
             f"{self.layer:.6g} monolayers ({self.layer / CLOSE_PACKED_LAYER:.4g} close-packed), "
             f"{self.layer * self.unit_mass:.4g} kg/m^2, {self.layer * self.unit_length:.4g} m, "
             f"bottom: {self.bottom}"),
            ("gravity", f(self.gravity, "m/s^2")),
        ]
        return rows

    def describe(self) -> str:
        """A table of the inputs and everything derived from them."""
        rows = self._rows()
        if self._model_applies:
            try:
                T = self.terminal()
                rows += [("escaping mass h_m (model)",
                          f"{T['h_m']:.5g} monolayers = {T['h_m'] * self.unit_mass:.4g} kg/m^2"),
                         ("Knudsen number 0.225/h_m", f"{self.knudsen():.4g}")]
            except ValueError:
                pass
        w = max(len(k) for k, _ in rows)
        return "\n".join(f"{k.ljust(w)}  {v}" for k, v in rows)

    def __repr__(self) -> str:
        layer = "" if self.layer is None else f", monolayers={self.layer:.6g}, bottom={self.bottom!r}"
        g = "" if self.gravity == 0.0 else f", gravity={self.gravity:g}"
        return (f"Scene(e={self.e:g}, beta={self.beta:g}, kappa={self.kappa:g}, "
                f"diameter={self.diameter:g}, particle_density={self.particle_density:g}, "
                f"solid_fraction={self.solid_fraction:g}, sound_speed={self.sound_speed:.6g}"
                f"{layer}{g})  # gamma={self.gamma:.5g}, delta={self.delta:.5g}, "
                f"unit of t {self.unit_time:.4g} s, unit of h {self.unit_mass:.4g} kg/m^2")

    # ------------------------------------------------------------ solve
    def solve(self, t, rtol=1e-3, model="auto", *, replicas=None, seed=None) -> "SceneResult":
        """The scene's answer at times t (seconds).

        Parameters
        ----------
        t : float or sequence of float
            Output times in s: finite, > 0, strictly increasing.
        rtol : float
            Requested relative accuracy of the kinetic energy against the
            model that answers, in [1e-8, 0.5].
        model : {"auto", "exact", "table", "composite", "solver", "dsmc"}
            "auto" picks by the rules of docs/scenes.md; any other forces it
            (ValueError if it cannot answer this scene).
        replicas, seed : keyword-only
            For the particle simulation (default 8 replicas).

        Returns
        -------
        SceneResult

        Warns
        -----
        GravityWarning, KnudsenWarning
            When gravity, or the failure of hydrodynamics, would change the
            answer by more than rtol.
        """
        ts = as_real_array(t, "t")
        if ts.ndim > 1:
            raise ValueError(f"t must be a number or a 1-d sequence, got shape {ts.shape}")
        ts = np.atleast_1d(ts).astype(float)
        if ts.size == 0:
            raise ValueError("t must hold at least one time")
        check_range(ts, "t", 0.0, math.inf, lo_open=True, hi_open=True)
        if np.any(np.diff(ts) <= 0):
            raise ValueError("t must be strictly increasing")
        rtol = as_real_scalar(rtol, "rtol")
        check_range(np.asarray(rtol), "rtol", 1e-8, 0.5)
        if not isinstance(model, str):
            raise TypeError(f"model must be one of {MODELS}, not {type(model).__name__}")
        if model not in MODELS:
            raise ValueError(f"model must be one of {MODELS}, got {model!r}")
        if not self._model_applies:
            raise ValueError(f"the closure of (e, beta, kappa) = ({self.e:g}, {self.beta:g}, "
                             f"{self.kappa:g}) gives gamma = {self.gamma:.6g}, delta = "
                             f"{self.delta:.6g}: the model (8) needs 1 < gamma <= 5/3, delta >= 0")
        td = ts / self.unit_time
        decisions: List[str] = []
        if not self.valid:
            decisions.append("the closure is outside its validity (" + "; ".join(self.invalid_reasons)
                             + "): the numbers are the model's, but it does not apply")
        T = self.terminal()
        decisions.append(f"terminal quantities: {T['source']}")
        kn = self.knudsen(td[0])
        eps_h = self.hydro_error(td[0])
        decisions.append(f"Knudsen number {kn:.3g} (mean free path 0.225 over the smallest of "
                         f"h_m, the layer and H(t_1)): hydrodynamic error estimate "
                         f"{eps_h:.2g} ({'rough' if self.beta > -1 and self.delta > 0 else 'smooth'}"
                         " spheres)")
        dsmc_f = _dsmc_function()
        t_end = float(td[-1])
        before_bottom = t_end <= self.t_bottom

        # -------------------------------------------------- the choice
        chosen, why = None, ""
        if model != "auto":
            chosen, why = model, "asked for"
        elif (self.layer is not None and not before_bottom
              and not (eps_h > rtol and dsmc_f is not None)):
            chosen = "solver"
            why = ("finite layer past the time the head reaches the "
                   f"{'wall' if self.bottom == 'wall' else 'middle'} "
                   f"({self.t_bottom * self.unit_time:.4g} s): the solver of (8) with "
                   f"layer={self.layer:.6g}, bottom={self.bottom!r}")
        elif eps_h > rtol and dsmc_f is not None:
            chosen = "dsmc"
            why = (f"hydrodynamic error estimate {eps_h:.2g} > rtol = {rtol:g}: the particle "
                   "simulation answers")
        else:
            if eps_h > rtol:
                decisions.append(f"the particle simulation would be chosen (hydrodynamic error "
                                 f"estimate {eps_h:.2g} > rtol) but is not available in this "
                                 "version: the model (8) answers")
            if self.delta == 0.0:
                chosen, why = "exact", "delta = 0: the classical centred rarefaction (13) is exact"
            elif C_COMPOSITE * self.delta * t_end <= rtol:
                chosen = "composite"
                why = (f"composite error bound {C_COMPOSITE} (tau - 1) = "
                       f"{C_COMPOSITE * self.delta * t_end:.2g} <= rtol at the last time")
            else:
                chosen = "solver"
                why = (f"delta = {self.delta:.4g} > 0 and the composite error bound "
                       f"{C_COMPOSITE * self.delta * t_end:.2g} > rtol = {rtol:g}")
        decisions.append(f"model: {chosen} ({why})")

        if chosen not in ("dsmc", "solver") and self.layer is not None and not before_bottom:
            raise ValueError(
                f"model={chosen!r} is the half space's and holds for a finite layer only "
                f"until t = {self.t_bottom * self.unit_time:.4g} s (the head reaching the "
                "bottom); use model='solver' (or 'dsmc') for later times")
        layer_solver = chosen == "solver" and self.layer is not None and not before_bottom
        if chosen != "dsmc" and self.layer is not None and before_bottom:
            decisions.append(
                "finite layer, all times before the head reaches the "
                f"{'wall' if self.bottom == 'wall' else 'middle'} "
                f"({self.t_bottom * self.unit_time:.4g} s): the half-space solution is exact "
                "for it" + (" (two mirror-image half-spaces)" if self.bottom == "vacuum" else ""))

        t0 = _time.perf_counter()
        if chosen == "exact":
            if self.delta != 0.0:
                raise ValueError(f"model='exact': no closed form is exact at delta = "
                                 f"{self.delta:.6g} > 0 (only delta = 0, (13))")
            data = self._exact(td)
        elif chosen == "table":
            raise ValueError("model='table': the table gives terminal quantities only "
                             "(every result carries them in SceneResult.terminal), not the "
                             "state at finite times")
        elif chosen == "composite":
            if self.delta * t_end > 1.0:
                decisions.append(f"composite: tau - 1 = {self.delta * t_end:.3g} is beyond the "
                                 "measured range (tau - 1 <= 1) of its error bound "
                                 f"{C_COMPOSITE} (tau - 1); the estimate is an extrapolation")
            data = self._composite(td)
        elif chosen == "solver":
            data = self._solver(td, rtol, decisions, layer=layer_solver)
        else:
            if dsmc_f is None:
                raise ValueError("model='dsmc': the particle simulation is not available in "
                                 "this version of expwave")
            data = self._dsmc(dsmc_f, td, replicas, seed, decisions)
        seconds = _time.perf_counter() - t0
        if chosen != "dsmc":
            data["head"] = np.asarray(self.wave_head(td), dtype=float)
            if layer_solver:     # the head stops at the bottom (a free layer: the middle)
                data["head"] = np.minimum(data["head"], self.layer if self.bottom == "wall"
                                          else 0.5 * self.layer)
            data["front"] = -2.0 / (self.gamma - 1.0) * td
        if (self.layer is not None and chosen != "dsmc" and self.bottom == "vacuum"
                and not layer_solver):     # (the layer solver gives the whole layer)
            for name in ("kinetic", "momentum", "internal", "dissipated", "swept"):
                data[name] = 2.0 * data[name]
                data[name + "_err"] = 2.0 * data[name + "_err"]

        # -------------------------------------------------- warnings
        warn_kn = chosen != "dsmc" and eps_h > rtol
        if warn_kn:
            warnings.warn(f"hydrodynamics is not to be trusted to rtol = {rtol:g}: the "
                          f"Knudsen number {kn:.3g} gives an estimated model error of "
                          f"{eps_h:.2g} against the particle gas (docs/scenes.md)",
                          KnudsenWarning, stacklevel=2)
        grav = self.gravity_numbers(ts[-1])
        if self.gravity > 0.0:
            effect = max(grav["momentum_effect"], grav["stratification"])
            decisions.append(f"gravity: g t/a_0 = {grav['g_t_over_a0']:.3g}, g D/a_0^2 = "
                             f"{grav['g_D_over_a0sq']:.3g}; effect {effect:.2g} "
                             f"({'>' if effect > rtol else '<='} rtol)")
            if effect > rtol:
                warnings.warn(
                    f"gravity would change the answer: at t = {ts[-1]:g} s, g t/a_0 = "
                    f"{grav['g_t_over_a0']:.3g} (momentum effect {grav['momentum_effect']:.2g}) "
                    f"and g D/a_0^2 = {grav['g_D_over_a0sq']:.3g} (stratification "
                    f"{grav['stratification']:.2g}) exceed rtol = {rtol:g}; the model has no "
                    "gravity", GravityWarning, stacklevel=2)
        return SceneResult(scene=self, model=chosen, reason=why, decisions=decisions,
                           rtol=rtol, t=ts, t_dimensionless=td, terminal=dict(T),
                           hydro_error=eps_h, knudsen=kn, gravity=grav, seconds=seconds,
                           **data)

    # ------------------------------------------------------------ models
    def _grid(self, t_end):
        H = float(self.wave_head(t_end))
        top = 1.1 * H
        if self.layer is not None:
            top = min(top, self.layer if self.bottom == "wall" else 0.5 * self.layer)
        return top * np.linspace(0.0, 1.0, _PROFILE_POINTS) ** 2

    def _exact(self, td):
        g = self.gamma
        h = self._grid(td[-1])
        rho = np.empty((len(td), h.size)); u = np.empty_like(rho); P = np.empty_like(rho)
        for k, t in enumerate(td):
            rho[k], u[k], P[k] = an.classical(t, h, g)
        ke = 2.0 * td / (g * (3.0 * g - 1.0))
        mom = td / g
        swept = td / (g * (g - 1.0))
        eps = 8.0 * np.finfo(float).eps
        return dict(kinetic=ke, kinetic_err=eps * ke, momentum=mom, momentum_err=eps * mom,
                    internal=swept - ke, internal_err=eps * swept, dissipated=np.zeros_like(td),
                    dissipated_err=np.zeros_like(td), swept=swept, swept_err=eps * swept,
                    h=h, u=u, rho=rho, P=P, cells=0)

    def _composite(self, td):
        g, d = self.gamma, self.delta
        h = self._grid(td[-1])
        rho = np.empty((len(td), h.size)); u = np.empty_like(rho); P = np.empty_like(rho)
        for k, t in enumerate(td):
            u[k] = an.velocity(t, h, g, d)
            rho[k] = an.density(t, h, g, d)
            P[k] = an.pressure(t, h, g, d)
        ke = np.asarray(an.composite_energy(td, g, d), dtype=float)
        mom = np.asarray(an.composite_momentum(td, g, d), dtype=float)
        swept = np.asarray(an.swept_energy(td, g, d), dtype=float)
        bound = C_COMPOSITE * d * td
        nan = np.full_like(td, np.nan)
        return dict(kinetic=ke, kinetic_err=bound * ke, momentum=mom, momentum_err=bound * mom,
                    internal=nan, internal_err=nan, dissipated=nan, dissipated_err=nan,
                    swept=swept, swept_err=np.zeros_like(td), h=h, u=u, rho=rho, P=P, cells=0)

    def _solver(self, td, rtol, decisions, layer=False):
        g, d = self.gamma, self.delta
        kw = {"layer": self.layer, "bottom": self.bottom} if layer else {}
        names = ("kinetic", "momentum", "internal", "dissipated", "swept")
        if _simulate_has_rtol():
            sol = simulate(g, d, td, rtol=rtol, **kw)
            decisions.append(f"solver: simulate(rtol={rtol:g}) chose {sol.cells} cells")
            out = {n: np.asarray(getattr(sol, n), dtype=float) for n in names}
            for n in names:
                err = getattr(sol, n + "_err", None)
                out[n + "_err"] = (np.asarray(err, dtype=float) if err is not None
                                   else np.full_like(td, np.nan))
        else:
            n = int(math.ceil((C_SOLVER / rtol) ** (1.0 / P_SOLVER)))
            n = min(max(n, SOLVER_MIN_CELLS), SOLVER_MAX_CELLS)
            decisions.append(f"solver: {n} cells from the measured convergence "
                             f"(relative KE error <= {C_SOLVER} N^-{P_SOLVER:g})")
            while True:
                sol = simulate(g, d, td, cells=n, **kw)
                half = simulate(g, d, td, cells=n // 2, **kw)
                out = {m: np.asarray(getattr(sol, m), dtype=float) for m in names}
                for m in names:
                    # the difference from the run at N/2 (about 3 times the
                    # error of order 2), never below rounding
                    out[m + "_err"] = np.maximum(
                        np.abs(out[m] - np.asarray(getattr(half, m), dtype=float)),
                        1e-14 * np.abs(out[m]))
                rel = float(np.max(out["kinetic_err"] / out["kinetic"]))
                decisions.append(f"solver: {n} cells, error estimate |KE(N) - KE(N/2)| / KE = "
                                 f"{rel:.2g}")
                if rel <= rtol or 2 * n > SOLVER_MAX_CELLS:
                    break
                n *= 2
            if rel > rtol:
                decisions.append(f"solver: rtol not met at the largest resolution {n}")
        h = self._grid(td[-1])
        rho = np.empty((len(td), h.size)); u = np.empty_like(rho); P = np.empty_like(rho)
        tau = 1.0 + d * td
        for k in range(len(td)):
            hk = sol.h[k]
            u[k] = np.interp(h, hk, sol.u[k], right=0.0)
            rho[k] = np.interp(h, hk, sol.rho[k], right=1.0)
            P[k] = np.interp(h, hk, sol.P[k], right=tau[k] ** -2.0)
        out.update(h=h, u=u, rho=rho, P=P, cells=int(sol.cells))
        return out

    def _dsmc(self, f, td, replicas, seed, decisions):
        R = DSMC_REPLICAS if replicas is None else replicas
        kw = dict(t=td, replicas=R, seed=seed)
        if self.layer is not None:
            kw.update(layer=self.layer, bottom=self.bottom)
        s = f(self.coefficients, **kw) if _accepts_coefficients(f) else \
            f(self.e, self.beta, self.kappa, **kw)
        decisions.append(f"particle simulation: {R} replicas, seed {s.params.get('seed')}; "
                         "error = 2 standard errors + the particle-number bias "
                         f"{DSMC_BIAS:g} (docs/dsmc.md)")
        out = {}
        for n in ("kinetic", "momentum", "dissipated"):
            v = np.asarray(getattr(s, n), dtype=float)
            se = np.asarray(getattr(s, n + "_err"), dtype=float)
            out[n], out[n + "_err"] = v, 2.0 * np.nan_to_num(se, nan=np.inf) + DSMC_BIAS * np.abs(v)
        hb = np.asarray(s.h, dtype=float)
        if self.layer is not None and self.bottom == "vacuum":
            # the net momentum of a free layer vanishes by symmetry; what is
            # wanted is the momentum toward the nearer vacuum, -int u dh over
            # the half next to h = 0 plus int u dh over the other half
            # (linear in the bin means, so unbiased)
            dh = np.broadcast_to(np.asarray(s.dh, dtype=float), np.shape(s.u))
            hh = np.broadcast_to(hb, np.shape(s.u))
            sign = np.where(hh < 0.5 * self.layer, -1.0, 1.0)
            u = np.asarray(s.u, dtype=float)
            ue = np.nan_to_num(np.asarray(s.u_err, dtype=float), nan=np.inf)
            out["momentum"] = np.sum(sign * u * dh, axis=-1)
            out["momentum_err"] = (2.0 * np.sqrt(np.sum((ue * dh) ** 2, axis=-1))
                                   + DSMC_BIAS * np.abs(out["momentum"]))
            decisions.append("free layer: momentum toward the nearer vacuum, from the binned "
                             "mean velocities (bins taken as independent for its error)")
        out["head"] = np.full_like(td, np.nan)
        out["front"] = np.asarray(s.front, dtype=float)
        nan = np.full_like(td, np.nan)
        out.update(internal=nan, internal_err=nan, swept=nan, swept_err=nan)
        decisions.append("particle simulation: internal and swept energy are not "
                         "comparable quantities there (NaN)")
        out.update(h=hb.ravel() if hb.ndim == 1 else hb[0],
                   u=np.asarray(s.u, dtype=float), rho=np.asarray(s.rho, dtype=float),
                   P=np.asarray(s.P, dtype=float), cells=0)
        return out


def _accepts_coefficients(f) -> bool:
    doc = getattr(f, "__doc__", "") or ""
    return "Coefficients" in doc


_SI_UNITS = {"kinetic": ("unit_energy", "J/m^2"), "internal": ("unit_energy", "J/m^2"),
             "dissipated": ("unit_energy", "J/m^2"), "swept": ("unit_energy", "J/m^2"),
             "momentum": ("unit_momentum", "kg/(m s)"), "head": ("unit_mass", "kg/m^2"),
             "front": ("unit_length", "m")}
_LONG = {"kinetic": "kinetic energy per area of the disturbed gas",
         "momentum": "momentum per area toward the vacuum (the nearer one, for a free layer)",
         "internal": "internal energy per area of the disturbed gas",
         "dissipated": "energy per area removed by collisions",
         "swept": "energy per area swept in by the head",
         "head": "mass per area the wave has disturbed, H(t)",
         "front": "position of the vacuum front, X(0, t) = -U_esc a_0 t"}


@dataclass
class SceneResult:
    """The answer of :meth:`Scene.solve`, in SI and dimensionless.

    model, reason, decisions
        The model that answered, why, and every decision taken on the way.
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
    h, u, rho, P
        Profiles on one mass grid h (units of h), one row per time.
    terminal
        E_inf, M_inf, h_m of the model (8) with errors and their source.
    error
        Largest relative error estimate of the kinetic energy.
    hydro_error, knudsen
        Estimated error of the model (8) against the particle gas, and the
        Knudsen number it rests on (docs/scenes.md).
    gravity
        g t/a_0, g D/a_0^2 and their effects at the last time.
    """

    scene: Scene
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
    hydro_error: float
    knudsen: float
    gravity: dict
    seconds: float
    extra: dict = field(default_factory=dict)

    @property
    def tau(self) -> np.ndarray:
        return 1.0 + self.scene.delta * self.t_dimensionless

    @property
    def error(self) -> float:
        return float(np.max(self.kinetic_err / np.abs(self.kinetic)))

    @property
    def met(self) -> bool:
        """True when the error estimate is within rtol."""
        return bool(self.error <= self.rtol)

    def si(self, name: str) -> np.ndarray:
        """An integral quantity (or its ``_err``) in SI units (see ``units``)."""
        base = name[:-4] if name.endswith("_err") else name
        if base not in _SI_UNITS:
            raise ValueError(f"name must be one of {sorted(_SI_UNITS)} (or <name>_err), got {name!r}")
        return np.asarray(getattr(self, name), dtype=float) * getattr(self.scene, _SI_UNITS[base][0])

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
        for n in ("kinetic", "momentum", "internal", "dissipated", "swept"):
            cols[n] = self.si(n)
            cols[n + "_err"] = self.si(n + "_err")
        cols["head"] = self.si("head")
        cols["front"] = self.si("front")
        df = pd.DataFrame(cols).set_index("t")
        df.attrs["units"] = dict(t="s", tau="1", **self.units,
                                 **{n + "_err": self.units[n] for n in
                                    ("kinetic", "momentum", "internal", "dissipated", "swept")})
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
        for n in ("kinetic", "momentum", "internal", "dissipated", "swept", "head", "front"):
            data[n] = ("time", self.si(n), {"units": self.units[n], "long_name": _LONG[n]})
        for n in ("kinetic", "momentum", "internal", "dissipated", "swept"):
            data[n + "_err"] = ("time", self.si(n + "_err"),
                                {"units": self.units[n], "long_name": f"error estimate of {n}"})
        return xr.Dataset(data, coords=coords,
                          attrs={"model": self.model, "reason": self.reason,
                                 "decisions": "\n".join(self.decisions), "rtol": self.rtol,
                                 "scene": repr(s)})

    def describe(self) -> str:
        """The model, the decisions and the integral quantities in SI, as text."""
        lines = [f"model: {self.model} ({self.reason})",
                 f"error estimate (KE, against that model): {self.error:.2g} "
                 f"({'meets' if self.met else 'does not meet'} rtol = {self.rtol:g})",
                 f"hydrodynamic error estimate: {self.hydro_error:.2g} (Kn = {self.knudsen:.3g})",
                 "decisions:"] + [f"  - {d}" for d in self.decisions]
        lines.append(f"{'t [s]':>11} {'KE [J/m^2]':>12} {'+-':>9} {'M [kg/(m s)]':>13} "
                     f"{'H [kg/m^2]':>11} {'front [m]':>10}")
        ke, kee, m, H, X = (self.si("kinetic"), self.si("kinetic_err"), self.si("momentum"),
                            self.si("head"), self.si("front"))
        for k in range(len(self.t)):
            lines.append(f"{self.t[k]:11.4g} {ke[k]:12.5g} {kee[k]:9.2g} {m[k]:13.5g} "
                         f"{H[k]:11.4g} {X[k]:10.4g}")
        T = self.terminal_si()
        lines.append(f"terminal (model (8), half-space): E_inf = {T['E_inf']:.5g} J/m^2 "
                     f"(+- {T['E_inf_err']:.2g}), M_inf = {T['M_inf']:.5g} kg/(m s), "
                     f"h_m = {T['h_m']:.5g} kg/m^2 = {self.terminal['h_m']:.4g} monolayers")
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (f"SceneResult(model={self.model!r}, times={len(self.t)}, "
                f"error={self.error:.2g}, rtol={self.rtol:g})")
