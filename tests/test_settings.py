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
    # grading None: the C default GRADING, or the dense gas's DENSE_GRADING
    assert sig["grading"].default is None and d["grading"] == ew.solver.GRADING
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


@pytest.mark.parametrize("opts, extra", [
    ({"relaxing": True}, 4), ({"navier_stokes": True}, 2),
    ({"navier_stokes": True, "relaxing": True}, 4),
    ({"navier_stokes": True, "plate": True}, 0), ({"plate": True}, 0)])
def test_workspace_bytes_count_the_models_arrays(opts, extra):
    """The relaxing rotation allocates four arrays of cells beside the
    workspace's, the locked Navier-Stokes step off the plate two (its
    rates, (V14)); the estimate the memory check uses counts them."""
    base, cap = _core.workspace_bytes(cells=1000, buffer=8)
    more, cap2 = _core.workspace_bytes(cells=1000, buffer=8, **opts)
    assert cap2 == cap
    assert more - base == extra * 8 * (cap + 4)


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


def test_rtol_limits_come_from_c():
    assert ew.solver.RTOL_RANGE == tuple(_core.SOLVER_RTOL_RANGE)
    assert ew.solver.RTOL_MAX_CELL_UPDATES == _core.SOLVER_RTOL_CELL_UPDATES > 0
    sig = inspect.signature(ew.simulate).parameters
    assert sig["progress"].default is None and sig["max_cell_updates"].default is None


@pytest.mark.parametrize("kw, field", [
    (dict(cells=0), "cells"), (dict(cells=_core.SOLVER_MAX_CELLS + 1), "cells"),
    (dict(order=3), "order"), (dict(grading=99.0), "grading"), (dict(cfl=2.0), "cfl"),
    (dict(buffer=1), "buffer"), (dict(dual_energy=2.0), "dual_energy"),
    (dict(layer=-1.0), "layer"), (dict(t0=2.0), "t"), (dict(gamma=2.0), "gamma"),
    (dict(delta=-1.0), "delta"), (dict(t=[1e-320]), "t"),
    (dict(layer=1e6, grading=1.0), "layer"), (dict(t=[1e99], t0=1e98), "t0"),
])
def test_the_core_names_what_it_refuses(kw, field):
    args = dict(gamma=1.4, delta=1.0, t=[1.0], cells=50)
    args.update(kw)
    g, d, t = args.pop("gamma"), args.pop("delta"), np.asarray(args.pop("t"), float)
    assert _core.solver_check(g, d, t, **args) == field
    with pytest.raises(ValueError, match=rf"^solver_geometry: {field} is out of range"):
        _core.solver_geometry(g, d, t, **args)


def test_geometry_round_trip():
    g = _core.solver_geometry(1.4, 1.0, np.array([50.0]), cells=64)
    assert _core.solver_head_cells(g, 0.0) == 0.0
    assert _core.solver_head_cells(g, 50.0) > 64
    assert _core.solver_cell_updates(g, 50.0) >= (_core.solver_head_cells(g, 50.0) + 8) ** 2
    with pytest.raises(KeyError):
        _core.solver_head_cells({"delta": 1.0}, 1.0)
    with pytest.raises(TypeError):
        _core.solver_head_cells([1.0], 1.0)
