"""The homogeneous cooling state of rough spheres beyond the Maxwellian.

The leading Sonine (cumulant) approximation of the homogeneous cooling state
of a dilute gas of inelastic rough hard spheres: the distribution of
translational and angular velocities is the two-temperature Maxwellian
times a polynomial in the cumulants a20 (translational), a02 (rotational)
and a11 (their correlation), and the collisional moments are linearised in
them, as in Santos, Kremer & dos Santos, Phys. Fluids 23, 030604 (2011) and
Vega Reyes, Santos & Kremer, Phys. Rev. E 89, 020202(R) (2014). The
derivation, the checks and its limits are in docs/closure.md, "The rough
homogeneous cooling state beyond the Maxwellian"; the numbers come from the
C core (``csrc/closure/rough_hcs.c``).
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Union

import numpy as np

from . import _core
from ._validate import as_real_array, broadcast, check_range, scalar_or_array
from .coefficients import KAPPA_SOLID_SPHERE
from .errors import ClosureWarning

__all__ = ["RoughHCS", "rough_hcs", "ROUGH_HCS_CUMULANT_MAX"]

#: The state is ``valid`` where no cumulant exceeds this in magnitude.
ROUGH_HCS_CUMULANT_MAX = _core.ROUGH_HCS_CUMULANT_MAX

ArrayOrFloat = Union[float, np.ndarray]

_FIELDS = ("theta", "a20", "a02", "a11", "z", "theta_maxwell", "z_maxwell",
           "zeta_ratio")


@dataclass(frozen=True)
class RoughHCS:
    """The Sonine homogeneous cooling state at one or many (e, beta, kappa).

    Attributes are Python floats (``valid``: bool) for scalar input and
    NumPy arrays of the broadcast shape for array input.

    e, beta, kappa
        The inputs.
    theta
        The stationary ratio T_rot/T_tr.
    a20, a02, a11
        The cumulants <c^4>/<c^4>_M - 1, <W^4>/<W^4>_M - 1 and
        <c^2 W^2>/<c^2 W^2>_M - 1 of the reduced translational (c) and
        angular (W) velocities. For smooth spheres (beta = -1) a20 is van
        Noije & Ernst's a_2 and a02, a11 are NaN (the spins do not take
        part).
    z
        The reduced cooling rate -d ln T/dt / (G sqrt(T_tr)),
        G = (16/3) sqrt(pi) n sigma^2, in the units of the closure's z.
    theta_maxwell, z_maxwell
        The same from the two-temperature Maxwellian (the closure's
        theta_0 and z).
    zeta_ratio
        delta'/delta: the Sonine cooling rate over the Maxwellian one at
        the same total energy, the quantity the particle simulation's
        ``HomogeneousCooling.cooling_rate`` measures against the closure's
        delta; NaN where the Maxwellian gas does not cool (e = 1 and
        beta = +-1).
    valid
        True where |a20|, |a02| and |a11| are all at most
        ``ROUGH_HCS_CUMULANT_MAX`` (0.5): the linearisation drops their
        products.
    """

    e: ArrayOrFloat
    beta: ArrayOrFloat
    kappa: ArrayOrFloat
    theta: ArrayOrFloat
    a20: ArrayOrFloat
    a02: ArrayOrFloat
    a11: ArrayOrFloat
    z: ArrayOrFloat
    theta_maxwell: ArrayOrFloat
    z_maxwell: ArrayOrFloat
    zeta_ratio: ArrayOrFloat
    valid: Union[bool, np.ndarray]

    def as_dict(self) -> dict:
        """The attributes as a dict (for tables and reports)."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def _warn_invalid(b, a, valid) -> None:
    bad = ~np.asarray(valid, dtype=bool)
    if not np.any(bad):
        return
    i = tuple(np.argwhere(bad)[0]) if bad.ndim else ()
    worst = np.nanmax(np.abs([x[i] for x in a]))
    warnings.warn(
        f"rough_hcs: at (e, beta, kappa) = ({b[0][i]:.6g}, {b[1][i]:.6g}, {b[2][i]:.6g}) "
        f"a cumulant reaches {worst:.3g} (> {ROUGH_HCS_CUMULANT_MAX}): the linearised "
        f"Sonine state is returned but its neglected terms are not small there",
        ClosureWarning, stacklevel=3)


def rough_hcs(e, beta, kappa=KAPPA_SOLID_SPHERE) -> RoughHCS:
    """The homogeneous cooling state of rough spheres in the Sonine approximation.

    Parameters
    ----------
    e : float or array_like
        Normal restitution coefficient, in (0, 1].
    beta : float or array_like
        Tangential restitution coefficient, in [-1, 1]; -1 is smooth.
    kappa : float or array_like, optional
        Reduced moment of inertia 4 I / (m sigma^2), in (0, 2/3] (default
        0.4, the uniform solid sphere).

    The arguments broadcast against each other.

    Returns
    -------
    RoughHCS
        Floats for scalar input, arrays of the broadcast shape otherwise.

    Raises
    ------
    TypeError
        For a non-real argument.
    ValueError
        For a value outside its range, NaN or inf; the message names the
        parameter and the range.

    Warns
    -----
    ClosureWarning
        Where the state is not ``valid`` (a cumulant above 0.5), or where
        the linearised equations have no state near the Maxwellian one
        (the results are NaN there).

    Examples
    --------
    >>> s = rough_hcs(0.9, 0.5)
    >>> round(s.theta, 4), round(s.theta_maxwell, 4), round(s.zeta_ratio, 4)
    (0.8555, 0.8671, 1.0055)
    >>> round(rough_hcs(0.9, -1.0).a20, 5)
    -0.01456
    """
    arrs = [as_real_array(v, n) for v, n in ((e, "e"), (beta, "beta"), (kappa, "kappa"))]
    check_range(arrs[0], "e", 0.0, 1.0, lo_open=True)
    check_range(arrs[1], "beta", -1.0, 1.0)
    check_range(arrs[2], "kappa", 0.0, _core.KAPPA_MAX, lo_open=True)
    b = broadcast(*arrs, names=("e", "beta", "kappa"))
    *vals, valid, status = _core.rough_hcs(*b)
    status = np.asarray(status)
    if np.any(status != 0):
        i = tuple(np.argwhere(status != 0)[0]) if status.ndim else ()
        warnings.warn(
            f"rough_hcs: no Sonine state near the Maxwellian one at (e, beta, kappa) = "
            f"({b[0][i]:.6g}, {b[1][i]:.6g}, {b[2][i]:.6g}) "
            f"({_core.STATUS_NAMES[int(status[i])]}); NaN returned",
            ClosureWarning, stacklevel=2)
    else:
        _warn_invalid(b, vals[1:4], valid)
    out = {k: scalar_or_array(v) for k, v in zip(_FIELDS, vals)}
    return RoughHCS(e=scalar_or_array(np.array(b[0])), beta=scalar_or_array(np.array(b[1])),
                    kappa=scalar_or_array(np.array(b[2])),
                    valid=scalar_or_array(np.asarray(valid).astype(bool)), **out)
