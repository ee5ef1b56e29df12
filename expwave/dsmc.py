"""Particle simulation (DSMC) of the expansion wave.

Direct Simulation Monte Carlo (Bird's method) of the dilute gas of inelastic
rough spheres that the closure and the model (8) describe, with the same
collision rule and no hydrodynamic assumption: no Maxwellian, no
two-temperature closure, heat conduction and viscosity included.  The C core
is in ``csrc/dsmc/``; the method, the estimators and their verification are
in ``docs/dsmc.md``.

Units are those of the solver, (7): the mass coordinate h counts particles
per sigma^2 of area from the vacuum side; velocities are in a_0, the initial
sound speed of the closure's gamma (so the initial translational temperature,
the variance of one velocity component, is 1/gamma); time in
m/(sigma^2 rho_0 a_0).  Temperatures are in a_0^2 and pressures in P_0
(P = gamma rho T).  In these units the hard-sphere mean free path is
1/(sqrt(2) pi) = 0.225 units of h at any density.

Every replica r of a run seeded with ``seed`` draws its random numbers from
child r of ``numpy.random.SeedSequence(seed)`` (:mod:`expwave._seeds`): its
initial state from xoshiro256** seeded with those four words, and every
number of a step from Philox4x64-10 keyed by them, at the counter of the
step and the collision cell.  So its bits depend only on (seed, r): not on
the number of threads (of the replicas or inside one), the order in which
replicas finish, or the machine (for the same build of the core).
"""
from __future__ import annotations

import functools
import math
import operator
import os
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np

from . import _core
from ._seeds import child_state, resolve_seed
from ._stats import mean_sem
from ._archive import NotAnArchive, Run
from ._validate import MEAN_FREE_PATH, MEMORY_FRACTION, as_count, as_real_scalar, check_memory, check_range
from ._validate import as_real, output_times, plate_pair, plate_phase_means, plate_window
from .coefficients import KAPPA_SOLID_SPHERE, Coefficients, coefficients

__all__ = ["dsmc", "dsmc_homogeneous", "ParticleSolution", "HomogeneousCooling",
           "MEAN_FREE_PATH", "a2_sonine", "DEFAULT_DENSITY", "DEFAULT_CELL",
           "DEFAULT_BIN", "DEFAULT_DT_FACTOR", "BOTTOMS", "MEMORY_FRACTION"]

_DEFAULTS = _core.DSMC_DEFAULTS
_LIMITS = _core.DSMC_LIMITS

#: Default simulation particles per unit of h (90 per mean free path): a
#: collision cell of DEFAULT_CELL particles holds 0.025 units of h, 0.11
#: mean free paths, everywhere (cells defined by particle counts follow the
#: density).  The finite particle number lowers the cooling rate of the
#: undisturbed gas by about 4/(particles per unit of h), 1 % at this default
#: (measured, docs/dsmc.md).  From the C core, as every default and limit
#: here (``_core.DSMC_DEFAULTS``, ``_core.DSMC_LIMITS``).
DEFAULT_DENSITY = _DEFAULTS["density"]
#: Default particles per collision cell (Nc).
DEFAULT_CELL = _DEFAULTS["cell_particles"]
#: Default particles per output bin (0.0625 units of h at the default
#: density): fine enough to resolve the velocity across the free-molecular
#: front, whose smoothing by coarser bins lowers the bulk KE (docs/dsmc.md).
DEFAULT_BIN = _DEFAULTS["bin_particles"]
#: Default time step as a fraction of the shortest mean collision time.
DEFAULT_DT_FACTOR = _DEFAULTS["dt_factor"]
#: What may close a finite layer (``bottom=``).
BOTTOMS = tuple(_core.DSMC_BOTTOMS)
#: Copies of each output frame's arrays held while the results are
#: assembled: the frames as the core delivers them, the profiles derived
#: from them (P, P_xx) with their per-replica stacks, and the stacks over
#: replicas that the means are taken over.
_FRAME_COPIES = 3

_FORMAT = "expwave.ParticleSolution/1"
_PROFILES = ("rho", "u", "P", "P_xx", "T_tr", "T_rot", "X")
_SCALARS = ("kinetic", "kinetic_naive", "momentum", "internal", "dissipated",
            "front", "kinetic_total", "wall_impulse", "clustering",
            "T_undisturbed")
#: Diagnostics that archives written before them lack: loaded as zeros.
_OPTIONAL = ("potential", "injected", "virial")


def a2_sonine(e):
    """Fourth cumulant a_2 of the homogeneous cooling state of smooth spheres.

    First Sonine approximation of van Noije & Ernst (1998) in d = 3:
    a_2 = 16 (1 - e)(1 - 2 e^2) / (9 + 24 d - e (41 - 8 d) + 30 (1 - e) e^2).
    Its cooling rate is the Maxwellian one times (1 + 3 a_2 / 16).
    """
    e = np.asarray(e, dtype=float)
    d = 3.0
    a2 = 16 * (1 - e) * (1 - 2 * e ** 2) / (9 + 24 * d - e * (41 - 8 * d) + 30 * (1 - e) * e ** 2)
    return float(a2) if a2.ndim == 0 else a2


# ---------------------------------------------------------------- results
@dataclass(repr=False)
class ParticleSolution(Run, format=_FORMAT):
    """A DSMC run: replica-averaged profiles and diagnostics per output time.

    Profiles (2-D arrays, one row per output time ``t[k]``, one column per
    bin of ``bin_particles`` consecutive particles from the vacuum side,
    averaged over replicas; ``<name>_err`` is the standard error over
    replicas, NaN for one replica):

    h, dh
        Mass coordinate of the bin centres and bin masses (the same for every
        replica and output).
    rho
        (n_b - 1) w / (bin length), an unbiased estimate of the density for
        Poisson-distributed positions.
    u
        Mean x velocity (u < 0 toward the vacuum).
    P, P_xx
        gamma rho T_tr and gamma rho T_xx, in P_0.
    T_tr, T_rot
        Translational temperature (unbiased variance of the velocity about
        the bin mean, per component) and rotational temperature
        kappa <W_i^2> in a_0^2.
    X
        Mean position of the bin's particles.

    Diagnostics (arrays over k, replica means, with ``<name>_err``):

    kinetic
        (1/2) int u^2 dh of the bulk velocity, from the binned mean
        velocities with their noise bias removed: each bin contributes
        (1/2) m_b (ubar^2 - s^2/n_b), s^2 the unbiased variance of v_x, so
        the estimate does not depend on the bin size (tests).
    kinetic_naive
        (1/2) sum m_b ubar^2, biased upward by (1/2) sum m_b T_xx/n_b.
    momentum
        Momentum of the gas toward the vacuum, -(sum w v_x - its initial
        value): for the hydrodynamic model (1 - 1/tau)/(gamma delta).  With a
        wall it equals ``wall_impulse`` to rounding; in gravity g,
        ``wall_impulse - g * column * t``.
    wall_impulse
        Momentum the walls have given the gas since t = 0 (toward the
        vacuum).
    internal
        Random energy of the whole column, ``kinetic_total - kinetic``
        (translational and rotational, undisturbed gas included: not the
        solver's ``internal``, which is that of the disturbed gas only).
    dissipated
        Energy lost in the collisions of the whole column (the solver's
        ``dissipated`` is the sink's in the disturbed gas).
    kinetic_total
        sum w ((1/2)|v|^2 + (1/2) kappa |W|^2): every particle's kinetic
        energy, translational and rotational; ``kinetic_total + dissipated``
        is the initial energy to rounding.
    front
        Position of the leftmost particle (the fastest of the sample, not
        the solver's ``front``, the model's -U_esc t): the top of the gas, at height
        ``column - front`` above the floor.
    potential
        sum w g (L - x) over the particles: the potential energy per area
        in gravity g, relative to x = L (the floor; for ``bottom="vacuum"``
        the layer's initial bottom, for the half space the column's end).
        0 without gravity.  With e = 1 (delta = 0) ``kinetic_total +
        potential`` is constant (docs/dsmc.md, "Gravity").
    injected
        Energy the vibrating floor (``bottom="plate"``) has given the gas
        since t = 0: the sum of the kinetic-energy changes of the plate's
        contacts (and the plate's work on particles riding it); 0 for the
        other bottoms.  ``kinetic_total + potential + dissipated -
        injected`` is constant (docs/dsmc.md, "A vibrating floor");
        ``wall_impulse`` includes the plate's impulse.  For plate runs
        ``samples`` also holds the per-replica ``potential`` and
        ``injected``, and :meth:`period_averages` averages over periods.
    virial
        The Enskog expansion (``solid_fraction`` > 0): the collisional
        momentum flux integrated over x and t since t = 0, the sum over
        collisions of w (x_2 - x_1) dv_2x (dv_2x the change of particle 2's
        x velocity; positive on average, not for every pair), the P_xx^c
        that the profiles ``P`` and ``P_xx`` (kinetic parts) leave out; 0
        for the dilute gas, NaN for the molecular dynamics' column (which
        does not collect it).
    clustering
        N_b var(L_b)/mean(L_b)^2 over the bins of the undisturbed gas
        (L_b the bin lengths): 1 for an ideal gas, much larger once the
        homogeneous cooling state starts to cluster.  NaN when fewer than
        8 undisturbed bins remain.
    T_undisturbed
        Mean T_tr of the undisturbed bins (those beyond 1.2 H(t) + 4 and
        more than 2 from the end of the column).  In gravity these bins are
        the same, but the gas there is compressed toward the floor, not
        uniform.

    Cost: ``collisions`` and ``seconds`` (collisions and CPU seconds in
    each output interval, summed over replicas), ``profile`` (CPU seconds
    by phase: move, sort, gather, cells, collide, summed over the run and
    replicas; ``steps`` and ``candidates``, the step and collision candidate
    counts; ``majorant_over``, the Enskog candidates whose acceptance
    probability exceeded 1, 0 for true majorants), ``samples`` (per-replica diagnostics, replicas x outputs).
    Run: ``params`` (every input, the resolved seed and the column).
    """

    t: np.ndarray
    h: np.ndarray
    dh: np.ndarray
    rho: np.ndarray
    u: np.ndarray
    P: np.ndarray
    P_xx: np.ndarray
    T_tr: np.ndarray
    T_rot: np.ndarray
    X: np.ndarray
    kinetic: np.ndarray
    kinetic_naive: np.ndarray
    momentum: np.ndarray
    internal: np.ndarray
    dissipated: np.ndarray
    front: np.ndarray
    kinetic_total: np.ndarray
    wall_impulse: np.ndarray
    clustering: np.ndarray
    T_undisturbed: np.ndarray
    potential: np.ndarray
    injected: np.ndarray
    virial: np.ndarray
    collisions: np.ndarray
    seconds: np.ndarray
    errors: dict = field(default_factory=dict)
    samples: dict = field(default_factory=dict)
    profile: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)

    def __getattr__(self, name):
        # <name>_err for every profile and diagnostic
        if name.endswith("_err") and name != "errors_err":
            errors = self.__dict__.get("errors", {})
            base = name[:-4]
            if base in errors:
                return errors[base]
        raise AttributeError(name)

    # -- convenience ---------------------------------------------------
    @property
    def replicas(self) -> int:
        return self.params["replicas"]

    def collisions_per_second(self) -> float:
        s = float(np.sum(self.seconds))
        return float(np.sum(self.collisions)) / s if s > 0 else math.inf

    def period_averages(self, periods: int = 5, height: float = 1.0,
                        rho_max: Optional[float] = None, phase_bins: int = 10) -> dict:
        """Averages over the last ``periods`` drive periods of a plate run.

        The window is [t[-1] - periods/frequency, t[-1]]; it must start at
        an output time (to 1e-9 of a period), and the outputs in it should
        resolve a period (docs/dsmc.md uses 20 per period).  Heights are
        above the plate's mean position x = L (``params["column"]``).
        Time averages are trapezoidal over the outputs in the window; an
        ``*_err`` is the standard error over replicas (NaN for one).

        Returns a dict:

        ``z_cm``, ``z_cm_err``
            Centre-of-mass height, ``potential / (gravity * L)``.
        ``z_cm_periods``
            Its mean in each of the periods (oldest first).
        ``repeat``
            {1: r1, 2: r2, 3: r3}: rms over the window of z_cm(t + m/f) -
            z_cm(t) (linear interpolation between outputs): a state periodic
            with the drive's period has r1 at its noise level; r2 (r3) much
            below r1 is a state of period two (three).
        ``mass_above``
            Mean mass higher than ``height`` (from the bins' mean
            positions X, interpolated).
        ``h``, ``height``, ``T_tr``, ``rho_peak``, ``rho_mean``
            Per bin (mass shell): its mass coordinate, mean height, mean
            translational temperature, largest and mean density in the window
            (inf where the bin's particles all rode the plate at once: its
            length, and its ``rho``, is then NaN).
        ``fluidized``
            With ``rho_max``: the mass of the shells whose density stays
            below rho_max (units of (7)) at every output of the window (the
            strict count); else None.  Each output's density is the mean
            over replicas, so its noise lowers the count as the particle
            number falls (docs/solver.md, 14.6).
        ``phase``, ``rho_phase``
            The drive phase omega t / 2 pi mod 1 cut into ``phase_bins``
            equal bins (their centres), and each shell's density averaged
            over the window's outputs in each bin (over periods and
            replicas; bins x shells, inf where a bin's particles all rode
            the plate at one of its outputs).  ``phase_bins``: an integer
            from 1 to the outputs of a period, with an output in every bin;
            1 gives the period mean (without the trapezoidal weights).
        ``fluidized_phase``
            With ``rho_max``: the mass of the shells whose phase-mean
            density stays below rho_max in every phase bin; else None.  It
            is at least ``fluidized`` and at most its own count at
            ``phase_bins=1`` (the mean over the same outputs), and its noise
            falls with periods x replicas x particles (docs/solver.md, 14.6).
        ``injected``, ``dissipated`` (and ``*_err``)
            Energy the plate gave and the collisions dissipated per period.
        """
        k, i0 = plate_window(self.t, self.params, periods)
        z = as_real(height, "height", -math.inf, math.inf)
        if rho_max is not None:
            rho_max = as_real(rho_max, "rho_max", 0.0, math.inf, lo_open=True)
        out = {"periods": k, "window": (float(self.t[i0]), float(self.t[-1]))}
        out.update(_period_heights(self, i0, z, rho_max))
        out.update(_period_phases(self, i0, k, rho_max, phase_bins))
        out.update(_period_energies(self, i0, k))
        return out

    def _repr_sizes(self) -> str:
        p = self.params
        last = (f", KE={self.kinetic[-1]:.6g} +- {self.errors['kinetic'][-1]:.2g}"
                if len(self.t) else "")
        return (f"particles={p.get('particles')}, replicas={p.get('replicas')}, "
                f"bins={len(self.h)}, collisions={int(np.sum(self.collisions))}{last}")

    # -- persistence ---------------------------------------------------
    def _archive_members(self):
        """The arrays and the metadata that ``save`` writes."""
        data = {"t": self.t, "h": self.h, "dh": self.dh,
                "collisions": self.collisions, "seconds": self.seconds}
        for name in _PROFILES + _SCALARS + _OPTIONAL:
            data[name] = getattr(self, name)
            data["err_" + name] = self.errors[name]
        for name, arr in self.samples.items():
            data["sample_" + name] = arr
        meta = {"params": self.params, "profile": self.profile,
                "samples": sorted(self.samples)}
        return data, meta

    @classmethod
    def _from_archive(cls, z, meta) -> "ParticleSolution":
        """Rebuild a ParticleSolution from the members of an archive (used by
        load), each checked for the shape and kind that ``save`` writes."""
        if not (isinstance(meta.get("params"), dict) and isinstance(meta.get("profile"), dict)
                and isinstance(meta.get("samples"), list)):
            raise NotAnArchive("params and profile must be dictionaries, samples a list")
        t, h = z.get("t", (None,)), z.get("h", (None,))
        n, m = len(t), len(h)
        kw = {"t": t, "h": h, "dh": z.get("dh", (m,)),
              "collisions": z.get("collisions", (n,), "iuf"), "seconds": z.get("seconds", (n,))}
        errors = {}
        for names, shape in ((_PROFILES, (n, m)), (_SCALARS, (n,))):
            for name in names:
                kw[name] = z.get(name, shape)
                errors[name] = z.get("err_" + name, shape)
        for name in _OPTIONAL:
            kw[name] = z.get(name, (n,), default=np.zeros(n))
            errors[name] = z.get("err_" + name, (n,), default=np.zeros(n))
        samples = {}
        for name in meta["samples"]:
            if name not in _PROFILES + _SCALARS + _OPTIONAL:
                raise NotAnArchive(f"unknown sample {name!r}")
            samples[name] = z.get("sample_" + name, (None,) + kw[name].shape)
        return cls(**kw, errors=errors, samples=samples,
                   profile=meta["profile"], params=meta["params"])


@dataclass(repr=False)
class HomogeneousCooling:
    """The homogeneous cooling state of a periodic box (density 1).

    t, T_tr, T_rot, a2
        Output times and replica means of the translational and rotational
        temperatures (a_0^2, initially 1/gamma and theta_0/gamma) and of the
        fourth cumulant a_2 = (3/5) <c^4>/<c^2>^2 - 1 of the translational
        velocities; ``*_err`` their standard errors over replicas (NaN for
        one replica).
    loss_ratio
        Energy lost in each output interval divided by the loss a
        Maxwellian two-temperature gas at the same T_tr, T_rot would have
        (closure; times g_0 in the Enskog box): 1 + 3 a_2/16 in the cooling
        state of smooth spheres.
    collisions
        Collisions in each interval, summed over replicas.
    pressure, pressure_err
        The pressure in units of P_0 (P = gamma rho T), kinetic n T_tr plus
        collisional (virial, from each collision's momentum transfer over
        the contact distance), averaged over each output interval (NaN for
        an output at t = 0), and its standard error over replicas.
    Z, Z_err
        The compressibility P/(n T_tr) of each interval: 1 in the dilute
        box, 1 + 2 (1 + e) phi g_0 (:func:`expwave.dense_eos`) in theory in
        the Enskog box.
    """

    t: np.ndarray
    T_tr: np.ndarray
    T_rot: np.ndarray
    a2: np.ndarray
    T_tr_err: np.ndarray
    T_rot_err: np.ndarray
    a2_err: np.ndarray
    loss_ratio: np.ndarray
    loss_ratio_err: np.ndarray
    collisions: np.ndarray
    pressure: np.ndarray
    pressure_err: np.ndarray
    Z: np.ndarray
    Z_err: np.ndarray
    samples: dict = field(default_factory=dict)
    params: dict = field(default_factory=dict)

    def __repr__(self) -> str:
        p, n = self.params, len(self.t)
        span = f"t=[{self.t[0]:.4g} ... {self.t[-1]:.4g}]" if n else "t=[]"
        last = f", T_tr={self.T_tr[-1]:.6g}, a2={self.a2[-1]:.3g}" if n else ""
        return (f"HomogeneousCooling(gamma={p.get('gamma', math.nan):.6g}, "
                f"delta={p.get('delta', math.nan):.6g}, "
                f"phi={p.get('solid_fraction', 0.0):.4g}, {n} outputs, {span}, "
                f"particles={p.get('particles')}, replicas={p.get('replicas')}{last})")

    __str__ = __repr__

    @property
    def a_2(self) -> np.ndarray:
        """The fourth cumulant (alias of ``a2``)."""
        return self.a2

    def compressibility(self, t_min: float = 0.0):
        """The measured compressibility Z = P/(n T_tr) and its standard error.

        In each replica the collisional impulse over the outputs with
        t >= t_min (their intervals) over the kinetic one, plus 1; the
        spread over replicas gives the error (NaN for one replica).
        """
        sel = (self.t >= t_min) & (self.t > 0.0)
        kin = np.sum(self.samples["kinetic_impulse"][:, sel], axis=1)
        vir = np.sum(self.samples["virial_impulse"][:, sel], axis=1)
        m, e = mean_sem(1.0 + vir / kin)
        return float(m), float(e)

    def cooling_rate(self, t_min: float = 0.0):
        """The DSMC's own cooling rate delta' and its standard error.

        Haff's law T = T_0 (1 + delta' t)^-2 for T_0 = 1/gamma makes
        sqrt(T_0/T) linear in t with slope delta'.  Fitted by least squares
        in each replica over the outputs with t >= t_min (after the
        transient from the initial Maxwellian); the spread over replicas
        gives the error (NaN for one replica).  For rough spheres T is
        the total T_tr + T_rot scaled by its initial value.
        """
        T0 = self.params["T_tr0"] * (1.0 + self.params["theta0"])
        sel = self.t >= t_min
        rates = []
        for Ttr, Trot in zip(self.samples["T_tr"], self.samples["T_rot"]):
            y = np.sqrt(T0 / (Ttr[sel] + Trot[sel]))
            rates.append(np.polyfit(self.t[sel], y, 1)[0])
        rates = np.asarray(rates)
        err = rates.std(ddof=1) / math.sqrt(len(rates)) if len(rates) > 1 else math.nan
        return float(rates.mean()), float(err)


# ---------------------------------------------------------------- helpers
def _closure(e, beta, kappa):
    if isinstance(e, Coefficients):
        c = e
        for name in ("e", "beta", "kappa"):
            if np.ndim(getattr(c, name)) != 0:
                raise ValueError("e: a Coefficients object must hold a single point")
        return coefficients(float(c.e), float(c.beta), float(c.kappa))
    e = as_real_scalar(e, "e")
    beta = as_real_scalar(beta, "beta")
    kappa = as_real_scalar(kappa, "kappa")
    return coefficients(e, beta, kappa)


def _head(t, delta):
    """H(t) = ln(1 + delta t)/delta, (12): the core's wave_head."""
    return _core.wave_head(t, delta)


class _Runner:
    """Replicas on a thread pool, with progress, callback and Ctrl-C."""

    def __init__(self, replicas, threads, t_end, progress, callback, label):
        self.replicas = replicas
        self.threads = threads
        self.t_end = t_end
        self.callback = callback
        self.stop = threading.Event()
        self.lock = threading.Lock()
        self.done_t = [0.0] * replicas
        self.bar = None
        if progress:
            from tqdm.auto import tqdm
            self.bar = tqdm(total=replicas * t_end, desc=label, unit="t",
                            bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} [{elapsed}<{remaining}]")

    def monitor(self, r):
        def mon(t, collisions):
            if self.stop.is_set():
                raise KeyboardInterrupt
            with self.lock:
                if self.bar is not None:
                    self.bar.update(t - self.done_t[r])
                self.done_t[r] = t
            if self.callback is not None:
                self.callback(r, t, collisions)
        return mon

    def run(self, job):
        results = [None] * self.replicas
        try:
            if self.threads == 1 or self.replicas == 1:
                for r in range(self.replicas):
                    results[r] = job(r, self.monitor(r))
                    self._finish(r)
            else:
                with ThreadPoolExecutor(max_workers=self.threads) as ex:
                    futs = {ex.submit(job, r, self.monitor(r)): r for r in range(self.replicas)}
                    try:
                        pending = set(futs)
                        while pending:
                            done = {f for f in pending if f.done()}
                            for f in done:
                                results[futs[f]] = f.result()
                                self._finish(futs[f])
                            pending -= done
                            if pending:
                                time.sleep(0.02)
                    except BaseException:
                        self.stop.set()
                        for f in futs:
                            f.cancel()
                        raise
        finally:
            if self.bar is not None:
                self.bar.close()
        return results

    def _finish(self, r):
        with self.lock:
            if self.bar is not None:
                self.bar.update(self.t_end - self.done_t[r])
            self.done_t[r] = self.t_end


def _period_heights(sol, i0, z, rho_max):
    """The window's centre-of-mass height, its repetition, the mass above
    z and the shells' profiles (ParticleSolution.period_averages)."""
    t, L = sol.t[i0:], sol.params["column"]
    zc = sol.samples["potential"][:, i0:] / (sol.params["gravity"] * L)
    per = 1.0 / sol.params["plate"][1]
    w = _trapezoid_weights(t)
    z_cm, z_err = mean_sem(zc @ w)
    zm = np.mean(zc, axis=0)
    edges = t[0] + per * np.arange(int(round((t[-1] - t[0]) / per)) + 1)
    periods = [np.interp(s, t, zm) @ _trapezoid_weights(s)
               for s in (np.linspace(a, a + per, 201) for a in edges[:-1])]
    repeat = {}
    for m in (1, 2, 3):
        sel = t + m * per <= t[-1] * (1 + 1e-12)
        d = np.interp(t[sel] + m * per, t, zm) - zm[sel]
        repeat[m] = float(np.sqrt(np.mean(d ** 2))) if d.size else math.nan
    hgt = L - sol.X[i0:]
    above = [float(np.interp(z, hh[::-1], sol.h[::-1], left=L, right=0.0)) for hh in hgt]
    # a bin whose particles all ride the plate has no length (rho NaN):
    # infinitely dense for point particles
    peak = np.max(np.nan_to_num(sol.rho[i0:], nan=np.inf), axis=0)
    return {"z_cm": float(z_cm), "z_cm_err": float(z_err), "z_cm_periods": np.array(periods),
            "repeat": repeat, "mass_above": float(np.dot(w, above)), "h": sol.h.copy(),
            "height": w @ hgt, "T_tr": w @ sol.T_tr[i0:], "rho_peak": peak,
            "rho_mean": w @ np.nan_to_num(sol.rho[i0:], nan=np.inf),
            "fluidized": None if rho_max is None else float(np.sum(sol.dh[peak < rho_max]))}


def _period_phases(sol, i0, k, rho_max, bins):
    """The shells' phase-mean densities and the phase-resolved fluidized
    mass (ParticleSolution.period_averages)."""
    rho = np.nan_to_num(sol.rho[i0:], nan=np.inf)
    phase, rp = plate_phase_means(sol.t[i0:], rho, sol.params["plate"][1], k, bins)
    return {"phase": phase, "rho_phase": rp,
            "fluidized_phase": None if rho_max is None
            else float(np.sum(sol.dh[np.max(rp, axis=0) < rho_max]))}


def _trapezoid_weights(t):
    """Weights w with w @ y the trapezoidal mean of y(t) over [t[0], t[-1]]."""
    d = np.diff(t)
    w = np.zeros(len(t))
    w[:-1] += 0.5 * d
    w[1:] += 0.5 * d
    return w / (t[-1] - t[0])


def _period_energies(sol, i0, k):
    """Energy injected by the plate and dissipated, per period, with their
    errors over replicas."""
    out = {}
    for name in ("injected", "dissipated"):
        s = sol.samples[name]
        out[name], out[name + "_err"] = (float(v) for v in mean_sem((s[:, -1] - s[:, i0]) / k))
    return out


def _undisturbed(h, t, delta, mass, bottom, speed=1.0):
    """Bins that the expansion has not reached: beyond 1.2 H(t) + 4 from a
    vacuum side (H times the initial sound speed ``speed`` in a_0 for the
    dense gas) and 2 from a wall."""
    if bottom == "box":
        return np.ones(h.shape, dtype=bool)
    lo = 1.2 * speed * _head(t, delta) + 4.0
    hi = mass - 2.0 if bottom == "wall" else mass - lo
    return (h > lo) & (h < hi)


# ---------------------------------------------------------------- dsmc
def _replica_states(seed, replicas):
    """The seed to record and the four state words of each replica.

    An integer (or None) seed gives replica r child r of
    ``SeedSequence(seed)``; four words (what ``child_state(s, r, 4)`` gives,
    e.g. the ``seed=`` an ensemble hands a replica through ``task_seed``)
    are the state of a single replica, used as they are.
    """
    if isinstance(seed, (np.ndarray, list, tuple)):
        bad = TypeError("seed must be None, a non-negative integer or four 64-bit integer "
                        f"state words, got {type(seed).__name__} {seed!r}")
        if isinstance(seed, np.ndarray):
            if seed.shape != (4,) or seed.dtype.kind not in "iu":
                raise bad
            words = [int(w) for w in seed]
        else:
            if len(seed) != 4 or any(isinstance(w, (bool, np.bool_)) for w in seed):
                raise bad
            try:
                words = [operator.index(w) for w in seed]
            except TypeError:
                raise bad from None
        if not all(0 <= w < 2 ** 64 for w in words) or not any(words):
            raise ValueError(f"seed: four state words must lie in [0, 2**64) and not all "
                             f"be zero, got {words}")
        if replicas != 1:
            raise ValueError(f"seed: four state words seed one replica, got replicas={replicas} "
                             "(pass an integer seed for several)")
        return words, [words]
    seed = resolve_seed(seed)
    return seed, [[int(x) for x in child_state(seed, r, 4)] for r in range(replicas)]


def _replica_frames(seed, head, tail):
    """One replica on an executor's worker (module level, so that it pickles)."""
    return _core.dsmc_run(*head, seed, *tail)


def dsmc(e, beta=-1.0, kappa=KAPPA_SOLID_SPHERE, t=None, *, particles=None,
         cell_particles=None, seed=None, replicas=1, layer=None, bottom="wall",
         progress=False, callback=None, bin_particles=None, dt_factor=None,
         column=None, threads=None, timers=False, max_collisions=None,
         executor=None, memory=None, gravity=0.0, plate=None,
         wall_restitution=None, solid_fraction=None, equilibrate=None) -> ParticleSolution:
    """DSMC of the expansion of the gas at rest into vacuum.

    At t = 0 the gas fills h > 0 at uniform density with Maxwellian
    translational velocities at T_tr = 1/gamma (a_0 = 1) and rotational ones
    at T_rot = theta_0 T_tr (closure); vacuum borders it at h = 0.

    Parameters
    ----------
    e : float or Coefficients
        Normal restitution in (0, 1], or a single-point
        :class:`~expwave.Coefficients` (then beta and kappa are taken from it).
    beta : float
        Tangential restitution in [-1, 1] (-1 smooth, default).
    kappa : float
        Reduced moment of inertia in (0, 2/3] (0.4, solid spheres).
    t : float or sequence of float
        Output times, finite, >= 0, strictly increasing (required).
    particles : int, keyword-only
        Simulation particles per replica, in ``_core.DSMC_LIMITS["particles"]``
        ([100, 1e8]).  Default :data:`DEFAULT_DENSITY` (400) per unit of h
        of the column.
    cell_particles : int, keyword-only
        Particles per collision cell Nc, in [3, 1000] and at most
        ``particles`` (default :data:`DEFAULT_CELL`, 10).
    seed : int or None, keyword-only
        Replica r uses child r of ``SeedSequence(seed)``; None draws fresh
        entropy, recorded in ``params["seed"]``.  Four 64-bit state words
        (``child_state(s, r, 4)``, as an :func:`expwave.ensemble` with
        ``task_seed`` passes them) seed a single replica directly, so
        ``ensemble`` over one-replica runs reproduces ``replicas=R`` bit for
        bit (docs/sweeps.md).
    replicas : int, keyword-only
        Independent replicas in [1, 10000]; the results are their means with
        standard errors.
    layer : float or None, keyword-only
        Mass of a finite layer in units of h (> 0), or None for the
        half-space: a column of mass ``column`` (default 1.2 H(t[-1]) + 10,
        H the head (12)) closed by a specular wall, which the disturbance
        does not reach (tests compare two lengths).
    bottom : {"wall", "vacuum", "box", "plate"}, keyword-only
        What is at the far side of a finite layer: a specular wall, or
        vacuum (the layer expands both ways); "box" closes the layer with
        walls at both ends (no vacuum: the homogeneous cooling state in the
        collision cells, for tests); "plate" a vibrating floor (``plate``,
        ``wall_restitution``, gravity > 0).  The half-space needs "wall".
    progress : bool, keyword-only
        A tqdm progress bar (replica time summed over replicas).
    callback : callable, keyword-only
        ``callback(replica, t, collisions)`` from the running simulation,
        about every 0.1 s of each replica; an exception stops the run and
        propagates.
    bin_particles : int, keyword-only
        Particles per output bin, in [2, particles] (default
        :data:`DEFAULT_BIN`, 25).
    dt_factor : float, keyword-only
        Time step over the shortest mean collision time (measured over
        blocks of ``_core.DSMC_DEFAULTS["block"]`` = 256 particles), in
        (0, 1] (default :data:`DEFAULT_DT_FACTOR`, 0.2).
    column : float, keyword-only
        Mass of the half-space column (overrides the default).
    threads : int, keyword-only
        Threads of the run, in [1, 1024] (default: the CPU count); the
        result does not depend on it, to the bit.  ``min(threads,
        replicas)`` replicas run at once, and each replica's steps run on
        ``max(1, threads // replicas)`` threads (all of them for
        ``replicas=1``; at most one per
        ``_core.DSMC_LIMITS["thread_particles"]`` = 4096 particles are
        started): the cells of a step are split among them, each cell
        drawing its random numbers from its own counter (Philox4x64-10
        keyed by the replica's seed, counter (step, cell)) and every sum
        taken in cell or block order (docs/dsmc.md, "Threads").  On an
        executor each task runs one replica on ``max(1, threads //
        replicas)`` threads.
    executor : None, "serial", concurrent.futures.Executor or dask Client, keyword-only
        None (default): the replicas run on ``threads`` threads of this
        process, with ``callback`` and a progress bar over replica time.
        Otherwise each replica is a task of :func:`expwave.sweep` on that
        executor (a process pool, ``Client(...).get_executor()``): the
        same bits for the same build, a progress bar over replicas, Ctrl-C
        cancels the replicas not yet started; ``callback`` is refused.
    timers : bool, keyword-only
        Time the phases of each step (``profile``).
    max_collisions : int, keyword-only
        Collisions allowed per replica; default 20 times those of a uniform
        homogeneous cooling gas of the same particles over the run.  The
        homogeneous cooling state of the undisturbed gas is unstable: late
        in strongly inelastic runs it clusters, the clusters of point
        particles collapse, and their collision frequency sets ever smaller
        steps.  A run past the limit raises RuntimeError instead of
        stalling.
    gravity : float, keyword-only
        Acceleration g toward the bottom (+x, from the vacuum into the
        gas), in the units of (7), in ``_core.DSMC_LIMITS["gravity"]``
        ([0, 1e100]; default 0, the run without gravity bit for bit).
        Particles fly on parabolas between collisions and hop on the
        floor; the bottom "box" takes only 0.  Without a floor
        (``bottom="vacuum"``) it moves the whole gas into a freely falling
        frame.  See ``potential`` and docs/dsmc.md, "Gravity".
    plate : (amplitude, frequency) or None, keyword-only
        The vibrating floor of ``bottom="plate"`` (required there, refused
        elsewhere): the floor is at x = layer + amplitude sin(2 pi
        frequency t), in the units of (7); amplitude in
        ``_core.DSMC_LIMITS["plate_amplitude"]`` ([0, 1e6]), frequency > 0
        and at most ``_core.DSMC_LIMITS["plate_frequency"][1]``.  Needs a
        finite layer and gravity > 0.  Each contact is found from the
        particle's parabola and the plate's sinusoid (docs/dsmc.md, "A
        vibrating floor"); amplitude 0 with ``wall_restitution=1`` is
        ``bottom="wall"`` bit for bit.  The drive's acceleration is
        Gamma = amplitude (2 pi frequency)^2 / gravity.
    wall_restitution : float or None, keyword-only
        Restitution of the plate's contacts, in its own frame, in [0, 1]
        (default ``_core.DSMC_DEFAULTS["wall_restitution"]``, 1: elastic);
        only for ``bottom="plate"``.
    solid_fraction : float or None, keyword-only
        Initial solid fraction phi0 in [0, 0.64)
        (``_core.DSMC_LIMITS["solid_fraction"]``, half open): the Enskog
        expansion, in which partners collide at the contact distance
        sigma = 6 phi0/pi (units of (7)) along the impact direction, at a
        rate scaled by the Carnahan-Starling g_0 of the local density at
        the contact midpoint (docs/dsmc.md, "The Enskog expansion").  The
        half space and finite layers (``bottom="wall"`` or ``"vacuum"``,
        with or without ``gravity``, or ``"plate"``, the vibrating floor;
        the floor's excluded volume is not modelled) take it; the box does
        not.  The default
        column grows with the dense gas's initial sound speed.  None or 0
        (default): the dilute gas, bit for bit.  ``virial`` then holds the
        collisional momentum flux.
    equilibrate : int or None, keyword-only
        Collisions per particle, elastic and smooth, that relax the initial
        state before t = 0 between specular walls at x = 0 (a lid on the
        vacuum side) and x = mass (the wall, or a second lid for
        ``bottom="vacuum"``); then the mean velocity is removed and T_tr is
        rescaled to T_tr0 exactly, the rotations kept as drawn, as
        :func:`expwave.md`'s ``equilibrate`` does.  With
        ``solid_fraction`` > 0 the gas builds its contact layer at the
        walls, so that the wall carries the bulk pressure Z(phi0) from
        t = 0 (docs/dsmc.md, "The Enskog expansion").  In
        [0, ``_core.DSMC_LIMITS["equilibrate_max"]``]; only for
        ``bottom="wall"`` or ``"vacuum"`` without gravity.  None or 0
        (default, ``_core.DSMC_DEFAULTS["equilibrate"]``): the uniform
        start, bit for bit.  The counters (collisions, steps, dissipated,
        wall impulse) start at t = 0, after the relaxation.
    memory : float or None, keyword-only
        Memory budget of the run in bytes: the workspaces of the replicas
        running at once (``min(threads, replicas)``, each
        ``_core.dsmc_bytes``) plus the output frames kept for every replica
        (``replicas * len(t)`` frames of ``_core.dsmc_frame_bytes``, held
        in about three copies while the means are assembled).  None
        (default): :data:`MEMORY_FRACTION` of the machine's physical
        memory.  A run over budget raises MemoryError before it starts.

    Returns
    -------
    ParticleSolution

    Raises
    ------
    TypeError, ValueError
        For bad input, naming the parameter and its range.
    MemoryError
        If the run would not fit its memory budget (see ``memory``), naming
        the parameters and the estimate.
    KeyboardInterrupt
        On Ctrl-C (every replica stops within about 0.1 s).
    """
    c = _closure(e, beta, kappa)
    if not (np.isfinite(c.gamma) and 1.0 < c.gamma <= 5.0 / 3.0 and np.isfinite(c.theta)):
        raise ValueError(f"(e, beta, kappa) = ({c.e}, {c.beta}, {c.kappa}): the closure "
                         f"gives gamma = {c.gamma}, theta_0 = {c.theta}; the initial state "
                         "needs 1 < gamma <= 5/3 and a finite theta_0")
    tt = output_times(t)
    replicas = as_count(replicas, "replicas", *_LIMITS["replicas"])
    phi = _solid_fraction(solid_fraction)
    speed = _dense_speed(phi, c)
    mass = _column(tt, c, layer, bottom, column, speed)
    n, nc, nb, dtf = _counts(mass, particles, cell_particles, bin_particles, dt_factor)
    grav = _gravity(gravity, bottom)
    amp, freq, rest = _plate(plate, wall_restitution, bottom, layer, grav)
    if phi > 0.0 and bottom not in ("wall", "vacuum", "plate"):
        raise ValueError(f"solid_fraction > 0 (the Enskog expansion) needs bottom='wall', "
                         f"'vacuum' or 'plate', got solid_fraction={phi!r}, bottom={bottom!r}")
    eq = _equilibrate(equilibrate, bottom, grav)
    if callback is not None and not callable(callback):
        raise TypeError("callback must be callable or None")
    threads = _threads(threads)
    per_replica = max(1, threads // replicas)
    seed, states = _replica_states(seed, replicas)
    nbytes = _core.dsmc_bytes(n, nc, nb, threads=per_replica, solid_fraction=phi or 0.0)
    _check_memory(nbytes * min(threads, replicas),
                  replicas * len(tt) * _FRAME_COPIES * _core.dsmc_frame_bytes(n, nb),
                  f"particles={n}, replicas={replicas}, threads={threads}, {len(tt)} output "
                  f"times, bin_particles={nb}", memory)
    max_collisions = _max_collisions(max_collisions, n, c, tt, _g0(phi))
    g, theta0 = float(c.gamma), float(c.theta)
    head = (float(c.e), float(c.beta), float(c.kappa), 1.0 / g, theta0, n, mass,
            _core.DSMC_BOTTOMS[bottom], nc, nb, dtf)
    tail = (tt, bool(timers), None, 0.1, max_collisions, grav, amp, freq, rest, per_replica,
            phi) + ((-np.inf, np.inf, eq) if eq else ())
    runs = _run_replicas(head, tail, states, executor, threads, progress, callback)
    return _assemble(runs, tt, c, dict(
        e=float(c.e), beta=float(c.beta), kappa=float(c.kappa), gamma=g,
        delta=float(c.delta), theta0=theta0, T_tr0=1.0 / g, particles=n,
        cell_particles=nc, bin_particles=nb, dt_factor=dtf, seed=seed,
        replicas=replicas, layer=None if layer is None else mass, column=mass,
        bottom=bottom, weight=mass / n, bytes_per_particle=nbytes / n, gravity=grav,
        plate=(amp, freq) if bottom == "plate" else None, wall_restitution=rest,
        solid_fraction=phi, g0=_g0(phi), speed=speed, equilibrate=eq))


def _equilibrate(k, bottom, grav):
    """The relaxing collisions per particle, checked: an integer in
    [0, _core.DSMC_LIMITS["equilibrate_max"]], > 0 only at a wall or a free
    layer without gravity."""
    if k is None:
        return int(_core.DSMC_DEFAULTS["equilibrate"])
    k = as_count(k, "equilibrate", 0, _LIMITS["equilibrate_max"])
    if k > 0 and (bottom not in ("wall", "vacuum") or grav != 0.0):
        raise ValueError(f"equilibrate > 0 needs bottom='wall' or 'vacuum' without gravity, "
                         f"got equilibrate={k}, bottom={bottom!r}, gravity={grav!r}")
    return k


def _g0(phi):
    """g_0 (Carnahan-Starling, from the core) at the solid fraction phi."""
    return float(_core.g0(phi, float(_core.G0_FORMS["carnahan-starling"])))


def _dense_speed(phi, c):
    """The dense gas's initial sound speed in a_0 (1 for the dilute gas)."""
    if phi == 0.0:
        return 1.0
    return float(_core.dense_eos(phi, 1.0, float(c.e), float(c.gamma),
                                 float(_core.G0_FORMS["carnahan-starling"]))[1])


def _column(tt, c, layer, bottom, column, speed=1.0):
    """The mass of the column: the layer's, or the half-space's (closed by
    a wall the disturbance, at the initial sound speed ``speed`` in a_0,
    does not reach by t[-1])."""
    if not isinstance(bottom, str) or bottom not in _core.DSMC_BOTTOMS:
        names = ", ".join(repr(b) for b in BOTTOMS)
        raise ValueError(f"bottom must be one of {names}, got {bottom!r}")
    lo, hi = _LIMITS["mass"]
    if layer is None:
        if bottom != "wall":
            raise ValueError(f"bottom={bottom!r} needs a finite layer (layer=...)")
        if column is None:
            return float(1.2 * speed * _head(tt[-1], c.delta) + 10.0)
        mass = as_real_scalar(column, "column")
        check_range(np.asarray(mass), "column", 0.0, hi, lo_open=True)
        return mass
    if column is not None:
        raise ValueError("column applies to the half-space only (layer=None)")
    mass = as_real_scalar(layer, "layer")
    check_range(np.asarray(mass), "layer", lo, hi)
    return mass


def _counts(mass, particles, cell_particles, bin_particles, dt_factor):
    """Particles, cell and bin particles and the step factor, defaults
    filled in and checked."""
    plo, phi = _LIMITS["particles"]
    if particles is None:
        particles = max(plo, int(round(DEFAULT_DENSITY * mass)))
    n = as_count(particles, "particles", plo, phi)
    clo, chi = _LIMITS["cell_particles"]
    nc = as_count(DEFAULT_CELL if cell_particles is None else cell_particles,
                   "cell_particles", clo, min(chi, n))
    nb = as_count(DEFAULT_BIN if bin_particles is None else bin_particles,
                   "bin_particles", _LIMITS["bin_particles_min"], n)
    return n, nc, nb, _dt_factor(dt_factor)


def _gravity(gravity, bottom):
    """g, checked: finite, in _core.DSMC_LIMITS["gravity"], 0 in the box."""
    g = as_real_scalar(gravity, "gravity")
    check_range(np.asarray(g), "gravity", *_LIMITS["gravity"])
    if bottom == "box" and g != 0.0:
        raise ValueError(f"gravity must be 0 for bottom='box' (walls at both ends), got {g!r}")
    return g


def _plate(plate, wall_restitution, bottom, layer, gravity):
    """(amplitude, frequency, restitution) of the vibrating floor, checked
    (ranges from _core.DSMC_LIMITS); (0, 0, 1) for the other bottoms."""
    rest = _DEFAULTS["wall_restitution"]
    if wall_restitution is not None:
        rest = as_real_scalar(wall_restitution, "wall_restitution")
        check_range(np.asarray(rest), "wall_restitution", *_LIMITS["wall_restitution"])
    if bottom != "plate":
        if plate is not None or rest != _DEFAULTS["wall_restitution"]:
            raise ValueError(f"plate and wall_restitution apply to bottom='plate' only, "
                             f"got bottom={bottom!r}")
        return 0.0, 0.0, rest
    if layer is None:
        raise ValueError("bottom='plate' needs a finite layer (layer=...)")
    if not gravity > 0.0:
        raise ValueError(f"bottom='plate' needs gravity > 0, got gravity={gravity!r}")
    amp, freq = plate_pair(plate, _LIMITS)
    return amp, freq, rest


def _dt_factor(dt_factor):
    dtf = DEFAULT_DT_FACTOR if dt_factor is None else as_real_scalar(dt_factor, "dt_factor")
    check_range(np.asarray(dtf), "dt_factor", 0.0, 1.0, lo_open=True)
    return dtf


def _threads(threads):
    if threads is None:
        threads = os.cpu_count() or 1
    return as_count(threads, "threads", 1, 1024)


def _max_collisions(max_collisions, n, c, tt, g0=1.0):
    """The collision limit per replica: by default 20 times those of a
    uniform gas at density 1 cooling by Haff's law,
    n/2 * nu0 * int dt/(1 + delta t) (g_0 times that for the Enskog gas,
    whose cooling is g_0 times faster: the integral's time in g_0 t)."""
    if max_collisions is None:
        nu0 = 4.0 * math.sqrt(math.pi / float(c.gamma))
        te = g0 * tt[-1]
        span = math.log1p(c.delta * te) / c.delta if c.delta > 0 else te
        max_collisions = int(20 * 0.5 * n * nu0 * span) + 1_000_000
    else:
        max_collisions = as_count(max_collisions, "max_collisions", 1, 2 ** 62)
    return min(max_collisions, 2 ** 62)


def _run_replicas(head, tail, states, executor, threads, progress, callback):
    """Every replica's frames: on threads of this process, or as tasks of
    :func:`expwave.sweep` on an executor."""
    replicas = len(states)
    if executor is None:
        runner = _Runner(replicas, threads, float(tail[0][-1]), progress, callback,
                         "expwave.dsmc")

        def job(r, mon):
            return _core.dsmc_run(*head, states[r], tail[0], tail[1], mon, *tail[3:])

        return runner.run(job)
    if callback is not None:
        raise ValueError("callback runs in the calling process and cannot follow replicas "
                         "on an executor: pass executor=None to use it")
    from .sweep import sweep
    # the replicas' states are already derived from seed: task r gets states[r]
    task = functools.partial(_replica_frames, head=head, tail=tail)
    return list(sweep(task, [{}] * replicas, executor=executor, progress=progress,
                      seed=0, task_seed=lambda _root, r: states[r]))


def _check_memory(live, stored, what, memory):
    """MemoryError unless the workspaces of the replicas running at once
    (live) and the stored output frames of every replica fit the budget."""
    check_memory(live + stored, what, memory=memory, parts=(
        f"{live / 1e9:.3g} GB of particles in the replicas running at once, "
        f"{stored / 1e9:.3g} GB of output frames kept for every replica"),
        remedy="use fewer particles, replicas, threads or output times, larger "
               "bin_particles, or a larger memory=")


def _assemble(runs, tt, c, params) -> ParticleSolution:
    g, kap = params["gamma"], params["kappa"]
    nb, mass, bottom = params["bin_particles"], params["column"], params["bottom"]
    first = runs[0][0]
    h, dh = first["h"].copy(), first["dh"].copy()
    prof = {name: [] for name in _PROFILES}
    samp = {name: [] for name in _SCALARS}
    coll, secs, pot, inj, vir = [], [], [], [], []
    totals = {"move": 0.0, "sort": 0.0, "gather": 0.0, "cells": 0.0, "collide": 0.0,
              "total": 0.0, "steps": 0, "candidates": 0, "majorant_over": 0}
    for frames in runs:
        rows = {name: [] for name in _PROFILES}
        for name in _SCALARS:
            samp[name].append([])
        pot.append([])
        inj.append([])
        vir.append([])
        for k, f in enumerate(frames):
            rows["rho"].append(f["rho"])
            rows["u"].append(f["u"])
            rows["P"].append(g * f["rho"] * f["T_tr"])
            rows["P_xx"].append(g * f["rho"] * f["T_xx"])
            rows["T_tr"].append(f["T_tr"])
            rows["T_rot"].append(f["T_rot"])
            rows["X"].append(f["X"])
            und = _undisturbed(f["h"], tt[k], c.delta, mass, bottom,
                               params.get("speed", 1.0))   # MD columns: the dilute reach
            if np.count_nonzero(und) >= 8:
                L = 1.0 / f["rho"][und]
                clus = nb * np.var(L, ddof=1) / np.mean(L) ** 2
                Tund = float(np.mean(f["T_tr"][und]))
            else:
                clus = Tund = math.nan
            vals = dict(kinetic=f["kinetic"], kinetic_naive=f["kinetic_naive"],
                        momentum=f["momentum"], internal=f["kinetic_total"] - f["kinetic"],
                        dissipated=f["dissipated"], front=f["front"],
                        kinetic_total=f["kinetic_total"], wall_impulse=f["wall_impulse"],
                        clustering=clus, T_undisturbed=Tund)
            for name in _SCALARS:
                samp[name][-1].append(vals[name])
            pot[-1].append(f["potential"])
            inj[-1].append(f["injected"])
            vir[-1].append(f.get("virial", np.nan))   # the MD column has none
        for name in _PROFILES:
            prof[name].append(np.array(rows[name]))
        coll.append(np.diff([0] + [f["collisions"] for f in frames]))
        secs.append(np.diff([0.0] + [f["seconds"] for f in frames]))
        last = frames[-1]
        totals["move"] += last["t_move"]
        totals["sort"] += last["t_sort"]
        totals["gather"] += last["t_gather"]
        totals["cells"] += last["t_cells"]
        totals["collide"] += last["t_collide"]
        totals["total"] += last["seconds"]
        # (the molecular-dynamics column, assembled here too, has no steps,
        # candidates or majorant)
        totals["steps"] += last.get("steps", 0)
        totals["candidates"] += last.get("candidates", 0)
        totals["majorant_over"] += last.get("majorant_over", 0)
    errors = {}
    kw = {}
    for name in _PROFILES:
        kw[name], errors[name] = mean_sem(prof[name])
    samples = {}
    for name in _SCALARS:
        samples[name] = np.array(samp[name], dtype=float)
        kw[name], errors[name] = mean_sem(samples[name])
    # not among the samples (the stored reference runs list those), but for
    # the plate, whose period averages need them
    for name, rows in (("potential", pot), ("injected", inj), ("virial", vir)):
        arr = np.array(rows, dtype=float)
        kw[name], errors[name] = mean_sem(arr)
        if bottom == "plate":
            samples[name] = arr
    return ParticleSolution(t=tt.copy(), h=h, dh=dh, **kw,
                            collisions=np.sum(coll, axis=0), seconds=np.sum(secs, axis=0),
                            errors=errors, samples=samples, profile=totals, params=params)


# ---------------------------------------------------------------- homogeneous
def dsmc_homogeneous(e, beta=-1.0, kappa=KAPPA_SOLID_SPHERE, t=None,
                     particles=_DEFAULTS["hcs_particles"], seed=None, *, replicas=1,
                     dt_factor=None, threads=None, progress=False, theta0=None,
                     memory=None, solid_fraction=None) -> HomogeneousCooling:
    """DSMC of the homogeneous cooling state in a periodic box.

    Starts from Maxwellian velocities at T_tr = 1/gamma and T_rot =
    theta0 T_tr, at density 1, in the units of (7).  With ``solid_fraction``
    phi > 0 it is the Enskog box: the collision rate is g_0(phi)
    (Carnahan-Starling) times the dilute one and each collision adds its
    momentum transfer times the contact distance sigma = 6 phi/pi (units of
    (7)) to the collisional pressure (``pressure``, ``Z``; docs/dsmc.md,
    "The dense box").

    Parameters
    ----------
    e, beta, kappa
        As for :func:`dsmc` (``e`` may be a Coefficients object).
    t : float or sequence of float
        Output times (required), finite, >= 0, strictly increasing.
    particles : int
        Simulation particles per replica, in [100, 1e8] (default 1e5,
        ``_core.DSMC_DEFAULTS["hcs_particles"]``).
    seed : int, None or four state words
        Replica r uses child r of ``SeedSequence(seed)``; four words seed a
        single replica, as for :func:`dsmc`.
    theta0 : float or None, keyword-only
        Initial ratio T_rot/T_tr, finite, in [0, 1e100]; None (default):
        the closure's stable partition theta_0, so that only the velocity
        distribution relaxes.  Another value follows the relaxation of the
        energy partition toward theta_0 too.  Smooth spheres (beta = -1)
        do not exchange rotational energy and take only 0.
    replicas, dt_factor, threads, progress, memory : keyword-only
        As for :func:`dsmc` (the budget counts the replicas' particles).
        ``dt_factor`` is the step over the dilute collision time.
    solid_fraction : float or None, keyword-only
        phi in [0, 0.64) (``_core.DSMC_LIMITS["solid_fraction"]``, half
        open); None or 0 (default): the dilute box, bit for bit.

    Returns
    -------
    HomogeneousCooling
    """
    c = _closure(e, beta, kappa)
    if not (np.isfinite(c.gamma) and c.gamma > 1.0 and np.isfinite(c.theta)):
        raise ValueError(f"(e, beta, kappa) = ({c.e}, {c.beta}, {c.kappa}): the closure "
                         f"gives gamma = {c.gamma}, theta_0 = {c.theta}")
    tt = output_times(t)
    n = as_count(particles, "particles", *_LIMITS["particles"])
    replicas = as_count(replicas, "replicas", *_LIMITS["replicas"])
    dtf = _dt_factor(dt_factor)
    theta0 = _theta0(theta0, c)
    phi = _solid_fraction(solid_fraction)
    threads = _threads(threads)
    seed, states = _replica_states(seed, replicas)
    _check_memory(_core.dsmc_bytes(n, homogeneous=True) * min(threads, replicas), 0,
                  f"particles={n}, replicas={replicas}, threads={threads}", memory)
    g = float(c.gamma)
    runner = _Runner(replicas, threads, float(tt[-1]), progress, None, "expwave.dsmc_homogeneous")

    def job(r, mon):
        return _core.dsmc_homogeneous(float(c.e), float(c.beta), float(c.kappa), 1.0 / g,
                                      theta0, n, dtf, states[r], tt, mon, 0.1, phi)

    runs = np.array(runner.run(job), dtype=float)      # replicas x outputs x 9
    return _cooling(runs, tt, dict(
        e=float(c.e), beta=float(c.beta), kappa=float(c.kappa), gamma=g,
        delta=float(c.delta), theta0=theta0, T_tr0=1.0 / g, particles=n,
        replicas=replicas, dt_factor=dtf, seed=seed, solid_fraction=phi,
        g0=float(_core.g0(phi, float(_core.G0_FORMS["carnahan-starling"])))))


def _solid_fraction(phi):
    """The Enskog box's solid fraction: None is 0 (dilute); [0, phi_max)."""
    if phi is None:
        return 0.0
    p = as_real_scalar(phi, "solid_fraction")
    lo, hi = _LIMITS["solid_fraction"]
    check_range(np.asarray(p), "solid_fraction", lo, hi, hi_open=True)
    return float(p)


def _theta0(theta0, c):
    """The initial T_rot/T_tr: the closure's theta_0 by default."""
    if theta0 is None:
        return float(c.theta)
    th = as_real_scalar(theta0, "theta0")
    check_range(np.asarray(th), "theta0", 0.0, _LIMITS["scale"][1])
    if c.beta == -1.0 and th != 0.0:
        raise ValueError(f"theta0 must be 0 for smooth spheres (beta = -1), which do not "
                         f"exchange rotational energy, got {th!r}")
    return th


def _cooling(runs, tt, params) -> HomogeneousCooling:
    """Replica means and errors of the homogeneous box's outputs."""
    T_tr, T_rot, a2 = runs[:, :, 1], runs[:, :, 2], runs[:, :, 3]
    diss, maxw = runs[:, :, 4], runs[:, :, 5]
    ratio = np.diff(np.concatenate([np.zeros((len(runs), 1)), diss], axis=1), axis=1)
    ref = np.diff(np.concatenate([np.zeros((len(runs), 1)), maxw], axis=1), axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = ratio / ref
    m_tr, e_tr = mean_sem(T_tr)
    m_rot, e_rot = mean_sem(T_rot)
    m_a2, e_a2 = mean_sem(a2)
    m_r, e_r = mean_sem(ratio)
    coll = np.sum(np.diff(np.concatenate([np.zeros((len(runs), 1)), runs[:, :, 6]], axis=1),
                          axis=1), axis=0)
    kin, vir, P, Z = _pressure(runs, tt, params["gamma"])
    m_P, e_P = mean_sem(P)
    m_Z, e_Z = mean_sem(Z)
    return HomogeneousCooling(
        t=tt.copy(), T_tr=m_tr, T_rot=m_rot, a2=m_a2, T_tr_err=e_tr, T_rot_err=e_rot,
        a2_err=e_a2, loss_ratio=m_r, loss_ratio_err=e_r, collisions=coll,
        pressure=m_P, pressure_err=e_P, Z=m_Z, Z_err=e_Z,
        samples={"T_tr": T_tr, "T_rot": T_rot, "a2": a2, "loss_ratio": ratio,
                 "kinetic_impulse": kin, "virial_impulse": vir, "pressure": P, "Z": Z},
        params=params)


def _pressure(runs, tt, gamma):
    """Per replica and output interval: the kinetic and collisional
    impulses (units of rho_0 a_0^2 times time), the mean pressure in P_0
    and the compressibility; NaN for an interval of zero length."""
    zero = np.zeros((len(runs), 1))
    kin = np.diff(np.concatenate([zero, runs[:, :, 7]], axis=1), axis=1)
    vir = np.diff(np.concatenate([zero, runs[:, :, 8]], axis=1), axis=1)
    dt = np.diff(np.concatenate([[0.0], tt]))
    with np.errstate(invalid="ignore", divide="ignore"):
        P = np.where(dt > 0, gamma * (kin + vir) / dt, np.nan)
        Z = np.where(kin > 0, 1.0 + vir / kin, np.nan)
    return kin, vir, P, Z
