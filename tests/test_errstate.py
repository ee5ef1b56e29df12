"""The checked mode of the pointwise functions and the closure's warning."""
import threading
import warnings

import numpy as np
import pytest

import expwave

GS = 5.0 / 3.0

# (function, good arguments, index of the argument to spoil, bad value, name)
CASES = [
    (expwave.velocity, (1.0, 0.5, GS, 1.0), 0, -1.0, "t"),
    (expwave.velocity, (1.0, 0.5, GS, 1.0), 1, -0.5, "h"),
    (expwave.velocity, (1.0, 0.5, GS, 1.0), 2, 2.5, "gamma"),
    (expwave.velocity, (1.0, 0.5, GS, 1.0), 3, -0.1, "delta"),
    (expwave.density, (1.0, 0.5, GS, 1.0), 3, np.inf, "delta"),
    (expwave.density_simple, (1.0, 0.5, GS, 1.0), 2, 1.0, "gamma"),
    (expwave.pressure, (1.0, 0.5, GS, 1.0), 1, -1e-300, "h"),
    (expwave.terminal_velocity, (0.5, GS, 1.0), 1, 0.9, "gamma"),
    (expwave.wave_head, (1.0, 1.0), 1, -2.0, "delta"),
    (expwave.classical, (1.0, 0.5, GS), 2, 0.5, "gamma"),
    (expwave.head, (1.0, 0.5, GS, 1.0), 0, np.inf, "t"),
    (expwave.tail, (1.0, 0.5, GS, 1.0), 3, -1.0, "delta"),
]


def _call(f, args, k, bad):
    a = list(args)
    a[k] = bad
    return f(*a)


@pytest.mark.parametrize("f, args, k, bad, name", CASES,
                         ids=[f"{c[0].__name__}-{c[4]}" for c in CASES])
def test_raise_names_the_argument(f, args, k, bad, name):
    with expwave.errstate(invalid="raise"):
        with pytest.raises(ValueError, match=rf"^{f.__name__}: {name} must be in .*got "):
            _call(f, args, k, bad)
        f(*args)                                   # good input is no error
    # outside the block: NumPy's convention, NaN and RuntimeWarning
    with pytest.warns(RuntimeWarning, match="invalid value"):
        out = _call(f, args, k, bad)
    assert np.all(np.isnan(out))


def test_raise_on_arrays_casts_and_strides():
    t = np.linspace(0.0, 3.0, 2001)[::2]                   # strided
    h = np.full(t.shape, 0.2, dtype=np.float32)            # cast
    d = np.ones_like(t)
    d[700] = -3.0
    with expwave.errstate(invalid="raise"):
        with pytest.raises(ValueError, match=r"velocity: delta must be in \[0, inf\) \(finite\), got -3.0"):
            expwave.velocity(t, h, GS, d)
        with pytest.raises(ValueError, match="h must be"):
            expwave.velocity(t[:, None], -np.arange(1, 4)[None, :], GS, 1)   # broadcast, int
        ok = expwave.velocity(t, h, GS, np.abs(d))
    assert np.all(np.isfinite(ok))


def test_nan_input_stays_quiet_in_every_mode():
    for mode in ("warn", "raise", "ignore"):
        with expwave.errstate(invalid=mode), warnings.catch_warnings():
            warnings.simplefilter("error")
            assert np.isnan(expwave.velocity(np.nan, 0.5, GS, 1.0))
            assert np.all(np.isnan(expwave.classical(1.0, np.nan, GS)))


def test_ignore_silences_the_warning():
    with expwave.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isnan(expwave.velocity(1.0, 0.5, GS, -1.0))
        assert np.all(np.isnan(expwave.head(1.0, 0.5, 3.0, 1.0)))


def test_nesting_restores_and_decorator():
    assert expwave.geterr() == {"invalid": "warn"}
    with expwave.errstate(invalid="raise"):
        with expwave.errstate(invalid="ignore"):
            assert expwave.geterr()["invalid"] == "ignore"
            with expwave.errstate():                       # None keeps the mode
                assert np.isnan(expwave.velocity(1.0, 0.5, GS, -1.0))
        with pytest.raises(ValueError):
            expwave.velocity(1.0, 0.5, GS, -1.0)
    assert expwave.geterr() == {"invalid": "warn"}

    @expwave.errstate(invalid="raise")
    def checked():
        return expwave.wave_head(-1.0, 1.0)
    with pytest.raises(ValueError, match="wave_head: t must be"):
        checked()
    with pytest.raises(ValueError, match="wave_head: t must be"):
        checked()                                          # the same object twice
    assert expwave.geterr() == {"invalid": "warn"}
    with pytest.raises(ValueError, match="invalid must be one of"):
        expwave.errstate(invalid="call")


def test_mode_is_per_thread():
    """A thread in the checked mode does not change another thread's mode."""
    inside, done = threading.Event(), threading.Event()
    seen = {}

    def checked():
        with expwave.errstate(invalid="raise"):
            inside.set()
            try:
                expwave.velocity(1.0, 0.5, GS, -1.0)
            except ValueError as exc:
                seen["raised"] = str(exc)
            done.wait(10)

    th = threading.Thread(target=checked)
    th.start()
    assert inside.wait(10)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        seen["other"] = float(expwave.velocity(1.0, 0.5, GS, -1.0))
    done.set()
    th.join(10)
    assert "delta must be" in seen["raised"]
    assert np.isnan(seen["other"])


def test_closure_warning_says_why():
    with pytest.warns(expwave.ClosureWarning, match="relaxes more slowly") as rec:
        c = expwave.coefficients(0.9, 0.0)                # below beta_min(0.9) = 0.12
    assert c.valid is False
    assert issubclass(expwave.ClosureWarning, UserWarning)
    assert rec[0].filename == __file__                     # points at the caller
    with pytest.warns(expwave.ClosureWarning, match=r"at \d+ of 21 points"):
        c = expwave.coefficients(0.9, np.linspace(-1.0, 1.0, 21))
    assert not np.all(c.valid)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        expwave.coefficients(0.9, -1.0)                   # smooth: always valid
        expwave.coefficients(0.9, np.linspace(expwave.beta_min(0.9), 1.0, 50))
        warnings.simplefilter("ignore", expwave.ClosureWarning)
        expwave.coefficients(0.9, 0.0)                     # users can filter it
