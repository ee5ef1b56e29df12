"""Argument checks shared by the public functions.

Every public function validates its parameters here before it calls the
compiled core, so that a bad value raises ValueError or TypeError naming the
parameter and its valid range, and the core sees only valid numbers: reals
and real arrays, counts, choices among names, output times and the memory a
run would take. The physical constants that several modules share are
defined here once.
"""
from __future__ import annotations

import math
import numbers
import os

import numpy as np

from . import _core

__all__ = ["as_real_array", "check_range", "scalar_or_array", "as_real_scalar",
           "as_real", "as_count", "as_choice", "output_times", "check_memory", "memory_budget",
           "physical_memory", "check_gamma", "broadcast", "GAMMA_MAX",
           "MEAN_FREE_PATH", "CLOSE_PACKED_LAYER"]

#: The adiabatic exponent lies in (1, GAMMA_MAX] (EW_GAMMA_MAX of the C core).
GAMMA_MAX = _core.GAMMA_MAX

#: Hard-sphere mean free path in units of the mass coordinate h of (7),
#: 1/(sqrt(2) pi): h counts particles per sigma^2, so lambda = 1/(sqrt(2) pi
#: n sigma^2) is this many units of h at any density.
MEAN_FREE_PATH = 1.0 / (math.sqrt(2.0) * math.pi)

#: Particles per sigma^2 in a close-packed (hexagonal) layer, 2/sqrt(3): the
#: mass h of one monolayer of touching spheres.
CLOSE_PACKED_LAYER = 2.0 / math.sqrt(3.0)

#: A run may ask for at most this fraction of the machine's physical memory.
MEMORY_FRACTION = 0.8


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


def as_real(value, name: str, lo: float, hi: float, *, lo_open: bool = False,
            hi_open: bool = False) -> float:
    """A real scalar in the interval [lo, hi] (open ends as flagged), as a
    float: TypeError for a non-real or an array, ValueError out of range."""
    x = as_real_scalar(value, name)
    check_range(np.asarray(x), name, lo, hi, lo_open=lo_open, hi_open=hi_open)
    return x


def as_count(value, name: str, lo: int, hi: int, shown_hi=None) -> int:
    """An integer in [lo, hi] as a Python int.

    Integers of any kind and integral floats (``1e6``) are accepted; bool,
    fractional floats and anything else raise TypeError naming *name*, a
    value outside the range ValueError (its upper end written as
    *shown_hi* when given, for a range whose real bound is checked later).
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        if isinstance(value, (float, np.floating)) and float(value).is_integer():
            value = int(value)
        else:
            raise TypeError(f"{name} must be an integer, not {type(value).__name__}")
    value = int(value)
    if not lo <= value <= hi:
        raise ValueError(f"{name} must be in [{lo}, {hi if shown_hi is None else shown_hi}], "
                         f"got {value}")
    return value


def as_choice(value, name: str, choices) -> str:
    """One of the strings *choices*; anything else (another str, None, a
    number) is a ValueError that lists them."""
    if not isinstance(value, str) or value not in choices:
        raise ValueError(f"{name} must be one of {sorted(choices)}, got {value!r}")
    return value


def output_times(t, name: str = "t", *, max_outputs: int | None = None,
                 positive: bool = False) -> np.ndarray:
    """Output times: a scalar or a non-empty 1-d sequence, finite, >= 0
    (> 0 with *positive*) and strictly increasing, as a contiguous float64
    array.

    None is a TypeError (the times are required), an empty or 2-d sequence
    and more than *max_outputs* times are a ValueError.
    """
    if t is None:
        raise TypeError(f"{name} must be given: the output time(s), finite, "
                        f"{'> 0' if positive else '>= 0'}, increasing")
    tt = np.atleast_1d(as_real_array(t, name))
    if tt.ndim != 1 or tt.size == 0:
        raise ValueError(f"{name} must be a number or a non-empty 1-d sequence of times, "
                         f"got shape {np.shape(t)}")
    if max_outputs is not None and tt.size > max_outputs:
        raise ValueError(f"{name}: at most {max_outputs} output times, got {tt.size}")
    check_range(tt, name, 0.0, np.inf, lo_open=positive, hi_open=True)
    if tt.size > 1 and not np.all(np.diff(tt) > 0):
        raise ValueError(f"{name} must be strictly increasing")
    return np.ascontiguousarray(tt, dtype=np.float64)


def physical_memory() -> float:
    """Bytes of physical memory of this machine (inf where unknown)."""
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return math.inf


def memory_budget(memory=None):
    """The memory budget in bytes and how it was set: ``memory`` bytes when
    given (a number > 0), else MEMORY_FRACTION of the physical memory (inf
    where that is unknown)."""
    if memory is not None:
        m = as_real_scalar(memory, "memory")
        if not m > 0:
            raise ValueError(f"memory must be a number of bytes > 0 (or None), got {memory!r}")
        return m, f"memory={m:.4g} bytes"
    total = physical_memory()
    if not math.isfinite(total):
        return math.inf, "unknown machine memory"
    return (MEMORY_FRACTION * total,
            f"{MEMORY_FRACTION * 100:g} % of the {total / 1e9:.3g} GB of this machine")


def check_memory(nbytes: float, name: str, *, memory=None, parts=None, remedy=None) -> None:
    """MemoryError naming *name* if a run needs more than the budget of
    :func:`memory_budget` (``parts`` says what the bytes are made of,
    ``remedy`` what to change)."""
    budget, said = memory_budget(memory)
    if nbytes > budget:
        what = f" ({parts})" if parts else ""
        fix = f"; {remedy}" if remedy else ""
        raise MemoryError(f"{name}: the run needs {nbytes / 1e9:.3g} GB{what}, more than "
                          f"{said}{fix}")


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


def plate_pair(plate, limits):
    """(amplitude, frequency) of ``plate=`` for bottom='plate', checked
    against the core's ``limits`` ("plate_amplitude", "plate_frequency"):
    TypeError unless it is a pair, ValueError out of range.  For the
    particles' and the spheres' plates."""
    if not isinstance(plate, (tuple, list, np.ndarray)) or len(plate) != 2:
        raise TypeError(f"plate must be (amplitude, frequency) for bottom='plate', "
                        f"got {plate!r}")
    amp = as_real_scalar(plate[0], "plate amplitude")
    check_range(np.asarray(amp), "plate amplitude", *limits["plate_amplitude"])
    freq = as_real_scalar(plate[1], "plate frequency")
    check_range(np.asarray(freq), "plate frequency", *limits["plate_frequency"],
                lo_open=True)
    return amp, freq


def plate_window(t, params, periods):
    """(k, i0): the count of the last ``periods`` drive periods of a run on
    the vibrating plate (params: its "bottom" and "plate" = (amplitude,
    frequency)) and the first of its output times ``t`` in that window;
    ValueError if the run has no plate or the window does not start at an
    output time.  For the solver's and the particles' period_averages."""
    if params.get("bottom") != "plate":
        raise ValueError("period_averages needs a run with bottom='plate'")
    k = as_count(periods, "periods", 1, 10 ** 9)
    span = k / params["plate"][1]
    start = float(t[-1]) - span
    i0 = int(np.argmin(np.abs(t - start)))
    if not abs(t[i0] - start) <= 1e-9 * span / k:
        raise ValueError(f"periods: the window of {k} periods starts at t = {start!r}, "
                         "which is not an output time (give outputs on a grid of the "
                         "period that reaches back that far)")
    return k, i0


def plate_phase_means(t, rho, frequency, k, bins):
    """(phase, rho_phase): the density of each shell (columns of ``rho``,
    one row per output of ``t``, a window of ``k`` drive periods from the
    plate_window output) averaged over the outputs at the same drive phase,
    omega t / 2 pi mod 1 cut into ``bins`` equal bins; ``phase`` their
    centres (fractions of a period), rho_phase (bins x shells).  The
    window's first output is left out (it is the phase of its last), so each
    output of the k periods counts once.  TypeError / ValueError naming
    ``phase_bins`` unless it is an integer from 1 to the outputs of a period
    and every bin holds an output.  For the solver's and the particles'
    period_averages."""
    t, rho = np.asarray(t, dtype=float)[1:], np.asarray(rho, dtype=float)[1:]
    per_period = len(t) // k
    b = as_count(bins, "phase_bins", 1, max(per_period, 1))
    phase = np.mod(t * frequency, 1.0)
    idx = np.floor(phase * b + 1e-9).astype(np.int64) % b
    count = np.bincount(idx, minlength=b)
    if np.any(count == 0):
        raise ValueError(f"phase_bins: {b} phase bins leave {int(np.sum(count == 0))} of them "
                         f"without an output; give at most the distinct output phases of a "
                         f"period (here {len(np.unique(np.round(phase * 1e9)))})")
    sums = np.zeros((b, rho.shape[1]))
    np.add.at(sums, idx, rho)
    return (np.arange(b) + 0.5) / b, sums / count[:, None]
