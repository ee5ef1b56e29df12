"""Argument checks shared by the public functions.

Every public function validates its parameters here before it calls the
compiled core, so that a bad value raises ValueError or TypeError naming the
parameter and its valid range, and the core sees only valid numbers.
"""
from __future__ import annotations

import numbers

import numpy as np

from . import _core

__all__ = ["as_real_array", "check_range", "scalar_or_array", "as_real_scalar",
           "check_gamma", "broadcast", "GAMMA_MAX"]

#: The adiabatic exponent lies in (1, GAMMA_MAX] (EW_GAMMA_MAX of the C core).
GAMMA_MAX = _core.GAMMA_MAX


def as_real_array(value, name: str) -> np.ndarray:
    """Convert *value* to a float64 array, refusing non-real input.

    bool, integer and floating input (scalars or arrays) are accepted;
    complex, object, string and None raise TypeError naming *name*.
    """
    if value is None or isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be a real number or array of real numbers, "
                        f"not {type(value).__name__}")
    try:
        arr = np.asarray(value)
    except Exception as exc:  # ragged lists and the like
        raise TypeError(f"{name} must be a real number or array of real numbers "
                        f"({exc})") from None
    if arr.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be real (got dtype {arr.dtype})")
    return arr.astype(np.float64, copy=False)


def as_real_scalar(value, name: str) -> float:
    """A single real number as a Python float (TypeError otherwise)."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.ndarray, np.generic)):
        if not isinstance(value, bool):
            raise TypeError(f"{name} must be a real number, not {type(value).__name__}")
    arr = as_real_array(value, name)
    if arr.ndim != 0:
        raise TypeError(f"{name} must be a scalar, got an array of shape {arr.shape}")
    return float(arr)


def check_range(arr: np.ndarray, name: str, lo: float, hi: float,
                lo_open: bool = False, hi_open: bool = False) -> None:
    """Raise ValueError unless every element lies in the interval.

    NaN and infinities are always out of range (an infinite bound only means
    the side is unbounded).
    """
    if arr.size == 0:
        return
    try:
        bad = ~np.isfinite(arr)
        bad |= (arr <= lo) if lo_open else (arr < lo)
        bad |= (arr >= hi) if hi_open else (arr > hi)
    except MemoryError as exc:
        raise MemoryError(f"{name}: an array of {arr.size} elements does not fit "
                          f"in memory ({exc})") from None
    if np.any(bad):
        first = float(arr[bad].flat[0] if arr.ndim else arr[()])
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        interval = f"{left}{_fmt(lo)}, {_fmt(hi)}{right}"
        raise ValueError(f"{name} must be finite and in {interval}, got {first!r}")


def check_gamma(gamma, name: str = "gamma") -> np.ndarray:
    """gamma as a float64 array, checked to lie in (1, 5/3]."""
    g = as_real_array(gamma, name)
    check_range(g, name, 1.0, GAMMA_MAX, lo_open=True)
    return g


def broadcast(*arrs, names):
    """np.broadcast_arrays, with a ValueError naming the arguments."""
    try:
        return np.broadcast_arrays(*arrs)
    except ValueError as exc:
        listed = ", ".join(names[:-1]) + " and " + names[-1] if len(names) > 1 else names[0]
        raise ValueError(f"{listed} do not broadcast: {exc}") from None


def _fmt(v: float) -> str:
    if v == 2.0 / 3.0:
        return "2/3"
    if v == 5.0 / 3.0:
        return "5/3"
    return repr(float(v)) if not float(v).is_integer() else str(int(v))


def scalar_or_array(x):
    """Return a 0-d result as a Python scalar, otherwise the array."""
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray) and x.ndim == 0:
        return x[()].item()
    return x
