"""Two temperatures: translation and rotation exchanging and dissipating energy.

The homogeneous gas of inelastic rough spheres with separate translational
and rotational temperatures, at the rates of the collision rule in the
Maxwellian approximation (Huthmann & Zippelius 1997; Luding, Huthmann,
McNamara & Zippelius 1998). In the collision variable ds = G rho sqrt(T_tr)
dt the system is linear, with a cooling mode (the closure's theta_0, cooling
at the closure's delta) and a relaxation mode (T_rot/T_tr toward theta_0);
``relax`` scales the second only. The definitions, the exact step and the
comparison with the particles are in docs/closure.md, "Two temperatures";
every number comes from the C core (``csrc/closure/rotation.c``).
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Union

import numpy as np

from . import _core
from ._validate import as_real_array, broadcast, check_range, scalar_or_array
from .coefficients import KAPPA_SOLID_SPHERE, coefficients
from .errors import ClosureWarning

__all__ = ["RotationExchange", "rotation_exchange", "TwoTemperatureCooling",
           "two_temperature_cooling", "ROTATION_G", "ROTATION_RELAX_MAX"]

#: G = (16/3) sqrt(pi): the rate constant of (X1) at density 1, units of (7).
ROTATION_G = _core.ROTATION_G
#: The largest relax factor accepted.
ROTATION_RELAX_MAX = _core.ROTATION_RELAX_MAX

ArrayOrFloat = Union[float, np.ndarray]


@dataclass(frozen=True)
class RotationExchange:
    """The exchange system at one or many (e, beta, kappa, relax).

    Rates are in the collision variable ds = G rho sqrt(T_tr) dt, with
    temperatures in units of a_0^2 (the undisturbed gas: T_tr = 1/gamma):

        dT_tr/ds  = M_tt T_tr + M_tr T_rot,
        dT_rot/ds = M_rt T_tr + M_rr T_rot.

    e, beta, kappa, relax
        The inputs.
    theta0
        The fixed point T_rot/T_tr: the closure's theta_0.
    cooling
        The cooling mode's rate z: along (1, theta0), T decays as exp(-z s).
    relaxation
        The relaxation mode's rate R = relax S: T_rot/T_tr - theta0 decays
        as exp(-R s) near theta0 (smooth spheres: -z, T_rot is constant).
    M_tt, M_tr, M_rt, M_rr
        The matrix; at relax = 1 it is [[-A, B], [B, -C]] of the collision
        rule (docs/closure.md, section 2).
    delta
        The cooling rate at theta0 in the units of (8c), G z / (2 sqrt(gamma)):
        the closure's delta (equal to round-off).
    """

    e: ArrayOrFloat
    beta: ArrayOrFloat
    kappa: ArrayOrFloat
    relax: ArrayOrFloat
    theta0: ArrayOrFloat
    cooling: ArrayOrFloat
    relaxation: ArrayOrFloat
    M_tt: ArrayOrFloat
    M_tr: ArrayOrFloat
    M_rt: ArrayOrFloat
    M_rr: ArrayOrFloat
    delta: ArrayOrFloat


@dataclass(frozen=True)
class TwoTemperatureCooling:
    """T_tr(t) and T_rot(t) of the homogeneous gas (units of (7)).

    t, T_tr, T_rot, ratio (T_rot/T_tr; NaN where T_tr = 0), and the energy
    lost, ``loss`` = (T_tr + T_rot)(0) - (T_tr + T_rot)(t); the arrays have
    the broadcast shape of the inputs. ``theta0`` is the initial ratio.
    """

    t: ArrayOrFloat
    T_tr: ArrayOrFloat
    T_rot: ArrayOrFloat
    ratio: ArrayOrFloat
    loss: ArrayOrFloat
    theta0: ArrayOrFloat


def _params(e, beta, kappa, relax):
    arrs = [as_real_array(v, n) for v, n in
            ((e, "e"), (beta, "beta"), (kappa, "kappa"), (relax, "relax"))]
    check_range(arrs[0], "e", 0.0, 1.0, lo_open=True)
    check_range(arrs[1], "beta", -1.0, 1.0)
    check_range(arrs[2], "kappa", 0.0, _core.KAPPA_MAX, lo_open=True)
    check_range(arrs[3], "relax", 0.0, ROTATION_RELAX_MAX, lo_open=True)
    return arrs


def _check_status(status, what):
    status = np.asarray(status)
    if np.any(status == 1):      # EW_EDOM after validation: the closure itself
        raise ValueError(f"{what}: the closure's theta_0 is not finite at these "
                         "(e, beta, kappa) (beta too close to -1 for kappa)")
    if np.any(status != 0):
        raise RuntimeError(f"{what}: the core reported status "
                           f"{int(status[status != 0].flat[0])}")


def rotation_exchange(e, beta=-1.0, kappa=KAPPA_SOLID_SPHERE, *, relax=1.0) -> RotationExchange:
    """The two-temperature exchange system of the rough-sphere collision rule.

    Parameters
    ----------
    e : float or array_like
        Normal restitution coefficient, in (0, 1].
    beta : float or array_like, optional
        Tangential restitution coefficient, in [-1, 1] (default -1, smooth).
    kappa : float or array_like, optional
        Reduced moment of inertia 4 I / (m sigma^2), in (0, 2/3] (default 0.4).
    relax : float or array_like, keyword-only
        Factor of the relaxation mode's rate, in (0, ``ROTATION_RELAX_MAX``]
        (default 1: the collision rule). Large values approach the locked
        model (8); the definition is in docs/closure.md, "Two temperatures".

    Returns
    -------
    RotationExchange
        Floats for scalar input, arrays of the broadcast shape otherwise.

    Raises
    ------
    TypeError
        For a non-real argument.
    ValueError
        For a value outside its range, NaN or inf; the message names the
        parameter and the range.

    Examples
    --------
    >>> x = rotation_exchange(0.9, 0.5)
    >>> round(x.theta0, 6), round(x.delta, 6)
    (0.867077, 0.479708)
    """
    b = broadcast(*_params(e, beta, kappa, relax), names=("e", "beta", "kappa", "relax"))
    *out, status = _core.rotation_exchange(*b)
    _check_status(status, "rotation_exchange")
    names = ("theta0", "cooling", "relaxation", "M_tt", "M_tr", "M_rt", "M_rr", "delta")
    inputs = {k: scalar_or_array(np.array(v)) for k, v in
              zip(("e", "beta", "kappa", "relax"), b)}
    return RotationExchange(**inputs, **{k: scalar_or_array(v) for k, v in zip(names, out)})


def two_temperature_cooling(e, beta=-1.0, kappa=KAPPA_SOLID_SPHERE, t=None, *,
                            theta0=None, relax=1.0, rho=1.0) -> TwoTemperatureCooling:
    """T_tr(t), T_rot(t) of the homogeneous two-temperature gas.

    Starts, as :func:`dsmc_homogeneous` does, at T_tr = 1/gamma (the
    undisturbed gas in the units of (7)) and T_rot = theta0 T_tr, and
    integrates the exchange and the dissipation exactly (the C core's step
    at fixed density, one step from 0 to each t).

    Parameters
    ----------
    e, beta, kappa, relax
        As for :func:`rotation_exchange`; scalars.
    t : float or array_like
        Times, finite and >= 0 (required).
    theta0 : float or None, keyword-only
        Initial T_rot/T_tr, finite and in [0, 1e100]; None (default): the
        closure's theta_0, where the gas follows Haff's law with delta.
    rho : float, keyword-only
        Density, finite and >= 0 (default 1).

    Returns
    -------
    TwoTemperatureCooling

    Raises
    ------
    TypeError
        For a non-real argument.
    ValueError
        For a value outside its range, NaN or inf, or t missing.

    Examples
    --------
    >>> c = two_temperature_cooling(0.9, 0.5, t=[0.0, 1.0], theta0=0.0)
    >>> [round(float(x), 4) for x in c.ratio]
    [0.0, 0.5542]
    """
    if t is None:
        raise ValueError("t must be given: the output times, finite and >= 0")
    arrs = _params(e, beta, kappa, relax)
    for a, name in zip(arrs, ("e", "beta", "kappa", "relax")):
        if a.ndim != 0:
            raise ValueError(f"{name} must be a scalar here, got shape {a.shape}")
    tt = as_real_array(t, "t")
    check_range(tt, "t", 0.0, np.inf)
    r = as_real_array(rho, "rho")
    check_range(r, "rho", 0.0, np.inf)
    with warnings.catch_warnings():
        # the one-temperature closure's validity does not concern two
        # temperatures; gamma only fixes the unit of the start, T_tr = 1/gamma
        warnings.simplefilter("ignore", ClosureWarning)
        c = coefficients(*(float(a) for a in arrs[:3]))
    if not (1.0 < c.gamma <= 5.0 / 3.0):
        raise ValueError(f"(e, beta, kappa) = {tuple(float(a) for a in arrs[:3])}: the "
                         f"closure gives gamma = {c.gamma}, outside (1, 5/3], so the start "
                         "T_tr = 1/gamma of the units of (7) is not defined")
    th = float(c.theta) if theta0 is None else as_real_array(theta0, "theta0")
    check_range(np.asarray(th), "theta0", 0.0, 1e100)
    T0 = 1.0 / float(c.gamma)
    T_tr, T_rot, loss, _s, status = _core.rotation_advance(
        *(float(a) for a in arrs), r, tt, T0, np.multiply(th, T0))
    _check_status(status, "two_temperature_cooling")
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.divide(T_rot, T_tr)
    return TwoTemperatureCooling(t=scalar_or_array(np.array(tt, dtype=float)),
                                 T_tr=scalar_or_array(T_tr), T_rot=scalar_or_array(T_rot),
                                 ratio=scalar_or_array(ratio), loss=scalar_or_array(loss),
                                 theta0=scalar_or_array(np.asarray(th, dtype=float)))
