"""Error handling of the pointwise functions, and the closure's warning.

The pointwise functions (``velocity``, ``density``, ``density_simple``,
``pressure``, ``terminal_velocity``, ``classical``, ``head``, ``tail``,
``wave_head``) are NumPy ufuncs and follow NumPy's convention: an argument
outside its domain gives NaN and NumPy's "invalid value" RuntimeWarning (as
``numpy.errstate`` decides), NaN in gives NaN out quietly. :func:`errstate`
changes that for a block of code, like ``numpy.errstate`` or
``scipy.special.errstate``::

    with expwave.errstate(invalid="raise"):
        expwave.velocity(1.0, 0.5, 5 / 3, -0.1)
    # ValueError: velocity: delta must be in [0, inf) (finite), got -0.1

The state lives in a :class:`contextvars.ContextVar`: it is local to the
thread (a new thread starts in the default mode, "warn") and to the asyncio
task, so two threads can use different modes at once. The loops read it only
when an argument is out of its domain, so the default mode costs nothing.
"""
from __future__ import annotations

import contextlib
import contextvars
import warnings

import numpy as np

__all__ = ["errstate", "geterr", "ClosureWarning", "AccuracyWarning", "GravityWarning",
           "KnudsenWarning", "DensityWarning"]

_MODES = ("warn", "raise", "ignore")

#: read by the ufunc loops of expwave._core (csrc/py/analytic_py.c) when an
#: argument is out of its domain
_invalid = contextvars.ContextVar("expwave_invalid", default="warn")


def geterr() -> dict:
    """The current mode, as a dict ``{"invalid": "warn" | "raise" | "ignore"}``."""
    return {"invalid": _invalid.get()}


class errstate(contextlib.ContextDecorator):
    """Context manager (or decorator) for the pointwise functions' domain errors.

    Parameters
    ----------
    invalid : {"warn", "raise", "ignore"}, optional
        What an argument outside its domain does: "warn" (the default outside
        any ``errstate``) gives NaN and leaves the warning to NumPy's own
        ``numpy.errstate``; "raise" raises ValueError naming the function,
        the argument, its domain and the first offending value; "ignore" gives
        NaN without a warning, whatever ``numpy.errstate`` says. ``None``
        (default) keeps the current mode.

    Blocks nest; on exit the mode of the enclosing block comes back. NaN in
    the input is never an error (it gives NaN quietly in every mode). Under
    "raise" the output array passed as ``out=`` may be partly written when
    the error is raised. The functions that are not ufuncs (``coefficients``,
    ``escape``, ``simulate``, ...) raise ValueError for bad input in every
    mode.
    """

    def __init__(self, *, invalid: str | None = None):
        if invalid is not None and invalid not in _MODES:
            raise ValueError(f"invalid must be one of {_MODES} or None, got {invalid!r}")
        self.invalid = invalid
        self._tokens = []

    def __enter__(self):
        mode = _invalid.get() if self.invalid is None else self.invalid
        self._tokens.append(_invalid.set(mode))
        return self

    def __exit__(self, *exc):
        _invalid.reset(self._tokens.pop())
        return False


class ClosureWarning(UserWarning):
    """The collision closure is outside its validity (see ``Coefficients.valid``).

    Issued by :func:`expwave.coefficients` when some (e, beta, kappa) point
    gives an invalid closure; the message says which condition fails. Filter
    it like any warning, e.g. ``warnings.simplefilter("ignore", ClosureWarning)``.
    """


class GravityWarning(UserWarning):
    """Gravity, which the paper neglects, would change a scene's answer by more
    than the requested rtol (:meth:`expwave.Scene.solve`; docs/scenes.md)."""


class KnudsenWarning(UserWarning):
    """The hydrodynamic model's estimated error against the particle gas (from
    the Knudsen number of the escaping layer) exceeds the requested rtol
    (:meth:`expwave.Scene.solve`; docs/scenes.md)."""


class DensityWarning(UserWarning):
    """The dilute model neglects a density correction (Enskog factor g_0,
    Carnahan-Starling) larger than a few percent at the scene's solid
    fraction (:class:`expwave.Scene`; docs/scenes.md)."""


def _closure_reasons(c, relax_min) -> list:
    """Which validity conditions the closure ``c`` violates (arrays allowed)."""
    smooth = np.asarray(c.beta) == -1.0
    g = np.asarray(c.gamma)
    checks = (
        ((g > 1.0) & (g <= 5.0 / 3.0), "gamma = {} is outside (1, 5/3]", g),
        (1.0 - np.asarray(c.C1) > 0.0, "1 - C_1 = {} is not positive", 1.0 - np.asarray(c.C1)),
        (np.asarray(c.delta) >= 0.0, "delta = {} is negative", np.asarray(c.delta)),
        (np.asarray(c.relax_ratio) >= np.asarray(relax_min),
         "the energy partition relaxes more slowly than the gas cools "
         "(relax_ratio = {} < relax_min = " + f"{float(np.min(relax_min)):g})",
         np.asarray(c.relax_ratio)),
    )
    out = []
    for ok, text, value in checks:
        bad = ~np.asarray(ok) & ~smooth
        bad = np.broadcast_to(bad, np.broadcast(bad, g).shape)
        if np.any(bad):
            v = np.broadcast_to(value, bad.shape)[bad].flat[0]
            out.append((int(np.count_nonzero(bad)), text.format(f"{float(v):.6g}")))
    return out


def _warn_invalid_closure(c, relax_min, stacklevel=3) -> None:
    """Issue a ClosureWarning if any point of ``c`` is invalid."""
    valid = np.asarray(c.valid)
    if np.all(valid):
        return
    n_bad, n = int(np.count_nonzero(~valid)), valid.size
    where = "" if n == 1 else f" at {n_bad} of {n} points"
    first = ""
    if n > 1:
        i = np.unravel_index(int(np.argmax(~valid)), valid.shape)
        e = np.broadcast_to(np.asarray(c.e), valid.shape)[i]
        b = np.broadcast_to(np.asarray(c.beta), valid.shape)[i]
        first = f" (first: e = {float(e):g}, beta = {float(b):g})"
    else:
        first = f" (e = {float(np.asarray(c.e)):g}, beta = {float(np.asarray(c.beta)):g})"
    reasons = "; ".join(text + (f" [{k} points]" if n > 1 else "")
                        for k, text in _closure_reasons(c, relax_min))
    warnings.warn(f"the closure is invalid{where}{first}: {reasons or 'see Coefficients.valid'}. "
                  "The numbers are returned but the paper's one-temperature hydrodynamics "
                  "does not apply there.", ClosureWarning, stacklevel=stacklevel)


class AccuracyWarning(UserWarning):
    """A solver run whose resolution cannot give the accuracy a user would
    assume (``simulate`` with fewer than 12 cells: the kinetic energy is
    then off by up to 14 %, measured, against under 6 % at 12 cells)."""
