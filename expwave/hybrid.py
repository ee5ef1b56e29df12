"""The particle-continuum hybrid: particles at the free-molecular front, the
Lagrangian solver below, coupled at a material mass shell (``docs/hybrid.md``).

The C core (``csrc/hybrid/``) owns the method, its defaults and limits
(``_core.HYBRID_SETTINGS``); this module validates, runs the replicas and
reduces them with the package's one ensemble rule (``expwave._stats``).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _core
from ._seeds import child_state, resolve_seed
from ._stats import mean_sem
from ._validate import as_choice, as_count, as_real, output_times

__all__ = ["hybrid", "HybridSolution"]

#: defaults and limits of the core (ew_hybrid.h)
SETTINGS = dict(_core.HYBRID_SETTINGS)
_TRANSPORTS = {"euler": 0, "navier-stokes": 1}
_ROTATIONS = {"locked": 0, "relaxing": 1}
_REPLICAS_MAX = 10000


@dataclass(frozen=True)
class HybridSolution:
    """The hybrid's answer at the output times ``t``, in the units of (7).

    Integrals are means over replicas with their standard errors in the
    ``*_err`` fields (``ParticleSolution``'s convention): ``kinetic`` (the
    bulk kinetic energy, the particles' bias-free bin estimate plus the
    continuum's), ``momentum`` (toward the vacuum), ``h_m`` = M^2/(2 KE)
    (the escaping mass (56), formed per replica), and the particles' and the
    continuum's shares.  Profiles (``h``, ``rho``, ``u``, ``T_tr``,
    ``T_rot``: one array per output time, replica means over the bins of the
    particles, ``nbins`` of them, then the continuum's cells common to every
    replica) and the run's facts (``h_I``, ``particles``, ``collisions``,
    ``seconds`` of CPU, ``budget``: the largest relative error of the
    interface's conservation identities (H6), (H7) over replicas and times).
    """

    t: np.ndarray
    kinetic: np.ndarray
    kinetic_err: np.ndarray
    momentum: np.ndarray
    momentum_err: np.ndarray
    h_m: np.ndarray
    h_m_err: np.ndarray
    kinetic_particles: np.ndarray
    kinetic_particles_err: np.ndarray
    kinetic_continuum: np.ndarray
    kinetic_continuum_err: np.ndarray
    h_I: float
    knudsen: float
    particles: int
    replicas: int
    collisions: int
    seconds: float
    budget: float
    nbins: int
    h: list = field(repr=False)
    rho: list = field(repr=False)
    u: list = field(repr=False)
    T_tr: list = field(repr=False)
    T_rot: list = field(repr=False)


def _budget(f) -> float:
    """The largest relative error of (H6) and (H7) in one frame."""
    e0 = f["energy_particles0"]
    eb = f["energy_particles"] + f["dissipated_particles"] + f["booked_energy"]
    cont = f["continuum_residual"] + f["booked_energy"] - f["continuum_entropy_fix"]
    mom = f["momentum_continuum"] - (f["wall_impulse"] - f["booked_impulse"])
    return max(abs(eb - e0) / e0, abs(cont) / (abs(f["booked_energy"]) + 1.0),
               abs(mom) / (abs(f["wall_impulse"]) + abs(f["booked_impulse"])))


def _profiles(runs, key, k):
    """Replica mean of profile *key* at output k over the common length."""
    n = min(len(r[k][key]) for r in runs)
    return np.mean([r[k][key][:n] for r in runs], axis=0)


def _validate(e, beta, kappa, knudsen, particles, cells, transport, rotation, replicas):
    e = as_real(e, "e", 0.0, 1.0, lo_open=True)
    beta = as_real(beta, "beta", -1.0, 1.0)
    kappa = as_real(kappa, "kappa", 0.0, 2.0 / 3.0, lo_open=True)
    knudsen = as_real(SETTINGS["knudsen"] if knudsen is None else knudsen, "knudsen",
                      SETTINGS["knudsen_min"], SETTINGS["knudsen_max"])
    density = as_real(SETTINGS["density"] if particles is None else particles, "particles",
                      1.0, 1e7)
    n = round(density * SETTINGS["lambda_h"] / knudsen)
    if not SETTINGS["particles_min"] <= n <= SETTINGS["particles_max"]:
        raise ValueError(f"particles: {density:g} per unit of h gives {n} particles above "
                         f"h_I = {SETTINGS['lambda_h'] / knudsen:g}; the front needs "
                         f"[{SETTINGS['particles_min']}, {SETTINGS['particles_max']}]")
    cells = 0 if cells is None else as_count(cells, "cells", 1, 10_000_000)
    transport = as_choice(transport, "transport", _TRANSPORTS)
    as_choice(rotation, "rotation", _ROTATIONS)
    replicas = as_count(replicas, "replicas", 1, _REPLICAS_MAX)
    return e, beta, kappa, knudsen, density, cells, transport, replicas, n


def hybrid(e, beta=-1.0, kappa=0.4, t=None, *, knudsen=None, particles=None, cells=None,
           transport="navier-stokes", rotation="relaxing", seed=None, replicas=4,
           progress=False) -> HybridSolution:
    """The expansion with particles where the local Knudsen number exceeds
    ``knudsen`` and the continuum below.

    Parameters
    ----------
    e, beta, kappa : float
        The collision rule (restitution in (0, 1], roughness in [-1, 1],
        reduced moment of inertia in (0, 2/3]); the closure must be valid.
    t : float or sequence of float
        Output times, > 0, increasing (units of (7)).
    knudsen : float, keyword-only
        The threshold Kn_I in [1e-3, 5] (default 0.1): the particles hold
        the mass 0 < h < h_I = lambda_h / Kn_I from the vacuum, lambda_h =
        1/(sqrt(2) pi) the mean free path in h, so that Kn(h) = lambda_h/h
        > Kn_I there; the solver holds h > h_I.  h_I is fixed in mass.
    particles : float, keyword-only
        Simulation particles per unit of h, in [1, 1e7] (default 2000, 5
        times ``dsmc``'s: the continuum's first cell must hold the mass of
        many particles, ``docs/hybrid.md``).
    cells : int or None, keyword-only
        Continuum cells, uniform over the head's mass H(min(t_last, t_10)),
        t_10 the time of tau = 10 (the solver's designed span).  None
        (default): 400, or fewer so that the first cell holds the mass of
        at least 20 particles (fewer fold it: ``docs/hybrid.md``); a number
        that gives less is a ValueError.
    transport : {"navier-stokes"}, keyword-only
        The continuum's transport model (``simulate``'s). "euler" is refused
        (a ValueError): over the Euler continuum the first cell became
        non-physical in 15 of 112 short random runs (``benchmarks/soak.py``,
        ``docs/hybrid.md``).
    rotation : {"relaxing", "locked"}, keyword-only
        The continuum's rotation (``simulate``'s): "relaxing" (default)
        carries T_rot as a field of its own, which the interface exchanges
        with the particles' spins; "locked" holds T_rot = theta_0 T_tr.
    seed : int, None
        Replica r runs from child r of ``SeedSequence(seed)``.
    replicas : int
        Independent replicas for the standard errors (1 to 10000).
    progress : bool
        A tqdm bar over replicas.

    Returns
    -------
    HybridSolution

    The coupling conserves mass exactly (the interface is a material shell),
    and momentum and energy to rounding in each coupling step (``budget``);
    see ``docs/hybrid.md`` for the method, its measured agreement with the
    particles and its cost.
    """
    e, beta, kappa, knudsen, density, cells, transport, replicas, n = _validate(
        e, beta, kappa, knudsen, particles, cells, transport, rotation, replicas)
    tt = output_times(t, positive=True)
    s = resolve_seed(seed)
    it = range(replicas)
    if progress:
        from tqdm.auto import tqdm
        it = tqdm(it, desc="hybrid replicas")
    runs = []
    for r in it:
        runs.append(_core.hybrid_run(
            e, beta, kappa, knudsen, density, SETTINGS["cell_particles"],
            min(SETTINGS["bin_particles"], n), SETTINGS["dt_factor"], cells, 2,
            _TRANSPORTS[transport], _ROTATIONS[rotation], child_state(s, r, 4).tolist(), tt))
    return _reduce(runs, tt, knudsen, replicas)


def _reduce(runs, tt, knudsen, replicas) -> HybridSolution:
    def stat(key):
        return mean_sem(np.array([[f[key] for f in run] for run in runs]))

    K, Ke = stat("kinetic")
    M, Me = stat("momentum")
    Kp, Kpe = stat("kinetic_particles")
    Kc, Kce = stat("kinetic_continuum")
    hm, hme = mean_sem(np.array([[f["momentum"] ** 2 / (2.0 * f["kinetic"]) for f in run]
                                 for run in runs]))
    nt = len(tt)
    prof = {key: [_profiles(runs, key, k) for k in range(nt)]
            for key in ("h", "rho", "u", "T_tr", "T_rot")}
    first = runs[0][-1]
    return HybridSolution(
        t=tt, kinetic=K, kinetic_err=Ke, momentum=M, momentum_err=Me, h_m=hm, h_m_err=hme,
        kinetic_particles=Kp, kinetic_particles_err=Kpe, kinetic_continuum=Kc,
        kinetic_continuum_err=Kce, h_I=first["h_I"], knudsen=knudsen,
        particles=first["particles"], replicas=replicas,
        collisions=int(sum(run[-1]["collisions"] for run in runs)),
        seconds=float(sum(run[-1]["seconds"] for run in runs)),
        budget=max(_budget(f) for run in runs for f in run), nbins=first["nbins"], **prof)
