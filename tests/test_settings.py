"""The solver's settings come from the C core, and one mapping turns an
ew_status into an exception."""
import inspect

import numpy as np
import pytest

import expwave as ew
from expwave import _core


def test_simulate_defaults_are_the_c_defaults():
    sig = inspect.signature(ew.simulate).parameters
    d = _core.SOLVER_DEFAULTS
    assert sig["order"].default == d["order"]
    assert sig["grading"].default == d["grading"] == ew.solver.GRADING
    assert sig["dual_energy"].default == d["dual_energy"] == ew.solver.DUAL_ENERGY
    assert sig["buffer"].default == d["buffer"]
    assert sig["max_steps"].default == d["max_steps"]
    assert sig["t0"].default == d["t0"]
    for opt, names in (("mesh", _core.SOLVER_MESHES), ("limiter", _core.SOLVER_LIMITERS),
                       ("riemann", _core.SOLVER_RIEMANN)):
        assert names[sig[opt].default] == d[opt]


def test_core_solve_defaults_match_simulate():
    """_core.solve with only the required arguments runs with the C
    defaults, which give the same run as simulate's defaults."""
    frames, info = _core.solve(gamma=4 / 3, delta=1.0, t=np.array([5.0]), cells=50)
    sol = ew.simulate(4 / 3, 1.0, 5.0, cells=50)
    assert info["steps"] == sol.steps
    assert np.array_equal(frames[-1]["u"], sol.u[-1])


def test_core_solve_options_are_keyword_only():
    with pytest.raises(TypeError):
        _core.solve(4 / 3, 1.0, np.array([1.0]), 50)


def test_limits_come_from_c():
    lo, hi = _core.SOLVER_GRADING_RANGE
    with pytest.raises(ValueError, match="grading"):
        ew.simulate(4 / 3, 1.0, 1.0, cells=10, grading=float(np.nextafter(hi, np.inf)))
    blo, bhi = _core.SOLVER_BUFFER_RANGE
    with pytest.raises(ValueError, match=rf"buffer must be in \[{blo}, {bhi}\]"):
        ew.simulate(4 / 3, 1.0, 1.0, cells=10, buffer=bhi + 1)
    with pytest.raises((ValueError, MemoryError), match="cells"):
        ew.simulate(4 / 3, 1.0, 1.0, cells=_core.SOLVER_MAX_CELLS + 1)


def test_workspace_bytes_grows_with_cells():
    b1, c1 = _core.workspace_bytes(cells=100, buffer=8)
    b2, c2 = _core.workspace_bytes(cells=10_000, buffer=8)
    assert c1 >= 108 and c2 >= 10_008
    assert b2 / c2 == pytest.approx(b1 / c1, rel=0.05)   # bytes per cell


@pytest.mark.parametrize("code, exc", [(1, ValueError), (2, ValueError), (3, MemoryError),
                                       (4, RuntimeError), (5, RuntimeError),
                                       (6, FloatingPointError), (8, RuntimeError)])
def test_one_status_mapping(code, exc):
    with pytest.raises(exc, match=f"what: {_core.strerror(code)}"):
        _core.raise_status(code, "what")
    assert _core.raise_status(0, "what") is None


def test_interrupt_status_is_keyboardinterrupt():
    with pytest.raises(KeyboardInterrupt):
        _core.raise_status(7, "what")
