"""The dense (Enskog) gas at finite solid fraction, pointwise.

The paper's model is a dilute gas. At solid fraction ``phi`` the Enskog
closure of the same rough-sphere collision rule multiplies the collisional
pressure and the collision frequency by the contact value ``g_0(phi)`` of
the pair correlation (docs/closure.md, "The dense gas"):

* ``Z = P / (n T_t) = 1 + 2 (1 + e) phi g_0``, whatever the roughness;
* along an isentrope (delta = 0) ``d ln T / d ln rho = (gamma - 1) Z``, with
  the dilute closure's gamma;
* ``c^2 = (dP/drho)_s = (T/T_0) K a_0^2``,
  ``K = [Z + (gamma - 1) Z^2 + phi dZ/dphi] / gamma``;
* the sink is ``g_0`` times the dilute one at the same density and
  temperature.

Units are those of (7) with ``a_0`` the sound speed of the *dilute* gas at
the reference temperature ``T_0``. Two forms of ``g_0``: ``"carnahan-starling"``
(default) and ``"torquato"``, which equals it up to freezing (phi = 0.49)
and diverges at random close packing (0.64). Every solid fraction lies in
``[0, SOLID_FRACTION_MAX)``; 0 is the dilute gas.

:func:`g0`, :func:`dense_eos` and :func:`dense_isentrope` are ufunc loops:
out of the domain they give NaN with NumPy's "invalid value" warning, and
under ``expwave.errstate(invalid="raise")`` a ValueError naming the argument
and its range. :func:`dense_escape_speed` and :func:`dense_rarefaction`
(quadrature, root finding) check their arguments and raise ValueError.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _core
from ._validate import as_real_array, broadcast, check_gamma, check_range, scalar_or_array

__all__ = ["g0", "dense_eos", "dense_isentrope", "dense_escape_speed",
           "dense_rarefaction", "DenseEOS", "DenseState", "G0_FORMS",
           "SOLID_FRACTION_MAX"]

#: Names of the forms of g_0 and their codes in the C core.
G0_FORMS = dict(_core.G0_FORMS)
#: Every solid fraction lies in [0, SOLID_FRACTION_MAX) (random close packing).
SOLID_FRACTION_MAX = _core.SOLID_FRACTION_MAX


class DenseEOS(NamedTuple):
    """P, c and the sink at (phi, T) in units of the dilute gas at the same
    density and at T_0: P = Z T, c = sqrt(K T) (units of a_0), sink =
    g_0 T^(3/2) (the dilute sink at T_0 is 1)."""
    P: object
    c: object
    sink: object


class DenseState(NamedTuple):
    """The centred rarefaction at xi = x/t: rho (units of rho_0), u (units of
    a_0, negative toward the vacuum), P (units of the dilute rho_0 T_0)."""
    rho: object
    u: object
    P: object


def _form_code(form) -> float:
    if not isinstance(form, str) or form not in G0_FORMS:
        raise ValueError(f"form must be one of {sorted(G0_FORMS)}, got {form!r}")
    return float(G0_FORMS[form])


def g0(phi, form="carnahan-starling", **kwargs):
    """Contact value g_0 of the pair correlation at solid fraction phi.

    ``"carnahan-starling"``: (1 - phi/2)/(1 - phi)^3 (1.137, 1.303, 2.478, 6
    at phi = 0.05, 0.1, 0.3, 0.5). ``"torquato"``: the same up to
    phi_f = 0.49, then g_0(phi_f) (0.64 - phi_f)/(0.64 - phi). phi in
    [0, 0.64); NaN outside. ``kwargs`` go to the ufunc (``out=``, ...).
    """
    return _core.g0(phi, _form_code(form), **kwargs)


def dense_eos(phi, T, e, gamma, form="carnahan-starling", **kwargs) -> DenseEOS:
    """Pressure, sound speed and sink of the dense gas at (phi, T).

    Parameters
    ----------
    phi : array_like, in [0, 0.64)
        Solid fraction.
    T : array_like, in [0, inf)
        Translational temperature in units of the reference T_0.
    e : array_like, in (0, 1]
        Normal restitution coefficient (Z depends on it, not on roughness).
    gamma : array_like, in (1, 5/3]
        The dilute closure's adiabatic exponent (6) (``coefficients().gamma``).
    form : {"carnahan-starling", "torquato"}

    Returns
    -------
    DenseEOS
        (P, c, sink) = (Z T, sqrt(K T), g_0 T^(3/2)) in units of the dilute
        gas at the same density and T_0; all three are 1 at phi = 0, T = 1.
    """
    return DenseEOS(*_core.dense_eos(phi, T, e, gamma, _form_code(form), **kwargs))


def dense_isentrope(phi0, rho, e, gamma, form="carnahan-starling", **kwargs):
    """T/T_0 along the isentrope through (phi0, T_0) at rho/rho_0 in [0, 1]:
    rho^(gamma - 1) exp((gamma - 1) 2 (1 + e) (G(rho phi0) - G(phi0))),
    G the integral of g_0; rho^(gamma - 1) for phi0 = 0."""
    return _core.dense_isentrope(phi0, rho, e, gamma, _form_code(form), **kwargs)


def _gas_args(phi0, e, gamma, names=("phi0", "e", "gamma")):
    p = as_real_array(phi0, names[0])
    check_range(p, names[0], 0.0, SOLID_FRACTION_MAX, hi_open=True)
    ea = as_real_array(e, names[1])
    check_range(ea, names[1], 0.0, 1.0, lo_open=True)
    return p, ea, check_gamma(gamma, names[2])


def _check_status(status, what):
    status = np.asarray(status)
    if np.any(status != 0):
        _core.raise_status(int(status[status != 0].flat[0]), what)


def dense_escape_speed(phi0, e, gamma, form="carnahan-starling", return_error=False):
    """Escape speed of the dense gas, int_0^rho_0 (c/rho) drho on the isentrope.

    In units of a_0, the dilute sound speed at the initial temperature:
    exactly 2/(gamma - 1) at phi0 = 0, and 2/(gamma - 1) (1 + O(phi0^2))
    (the first-order terms cancel). For e >= 0.5 it falls below the dilute
    value as phi0 grows (2.60 against 3 at phi0 = 0.5, e = 0.9, gamma = 5/3);
    for small e it exceeds it by at most 3.3e-4 relative at small phi0.
    GSL QAGS to 1e-13.

    Raises ValueError for phi0 outside [0, 0.64), e outside (0, 1], gamma
    outside (1, 5/3] or an unknown form; RuntimeError if the quadrature
    fails; MemoryError.
    """
    code = _form_code(form)
    args = broadcast(*_gas_args(phi0, e, gamma), names=("phi0", "e", "gamma"))
    v, err, status = _core.dense_escape_speed(*args, code)
    _check_status(status, "dense_escape_speed")
    v, err = scalar_or_array(v), scalar_or_array(err)
    return (v, err) if return_error else v


def dense_rarefaction(xi, phi0, e, gamma, form="carnahan-starling") -> DenseState:
    """Centred rarefaction of the dense gas at delta = 0, at xi = x/t.

    The gas at rest at x > 0 (solid fraction phi0, temperature T_0), vacuum
    at x < 0, as in the paper. The fan lies in -U_esc < xi < c(phi0); there
    u + c = xi and u - int_0^rho (c/rho) drho = -U_esc (the Riemann
    invariant), solved by Brent's method on the quadrature. Ahead of the
    head the gas at rest (rho = 1, u = 0, P = Z(phi0)); behind the tail
    vacuum (rho = P = 0, u = -U_esc). At phi0 = 0 it is the classical fan,
    u = 2 (xi - 1)/(gamma + 1), P = rho^gamma.

    Raises ValueError for a NaN or non-real xi and as
    :func:`dense_escape_speed`.
    """
    code = _form_code(form)
    x = as_real_array(xi, "xi")
    try:
        has_nan = np.any(np.isnan(x))
    except MemoryError as exc:
        raise MemoryError(f"xi: an array of {x.size} elements does not fit "
                          f"in memory ({exc})") from None
    if has_nan:
        raise ValueError("xi must not be NaN")
    args = broadcast(x, *_gas_args(phi0, e, gamma), names=("xi", "phi0", "e", "gamma"))
    rho, u, P, status = _core.dense_rarefaction(*args, code)
    _check_status(status, "dense_rarefaction")
    return DenseState(scalar_or_array(rho), scalar_or_array(u), scalar_or_array(P))
