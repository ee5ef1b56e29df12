"""The solver with the dense (Enskog) equation of state, simulate(...,
solid_fraction=phi0): its exact checks at delta = 0 against the closure's
centred rarefaction, its budgets, the dilute limit and its bad input
(docs/solver.md, "The dense gas")."""
import math

import numpy as np
import pytest

import expwave
from expwave import _core

GAMMA = 5.0 / 3.0
E = 0.9


def _run(phi, cells, t=1.0, delta=0.0, **kw):
    return expwave.simulate(GAMMA, delta, [t], cells=cells, solid_fraction=phi, e=E, **kw)


def _l1_u(sol, t=1.0):
    """L1 distance in the mass of u from the exact rarefaction at the cell
    centres' positions, and the front's distance from -U_esc t."""
    X = sol.X[0]
    ex = expwave.dense_rarefaction(X / t, sol.params["solid_fraction"], E, GAMMA)
    U = expwave.dense_escape_speed(sol.params["solid_fraction"], E, GAMMA)
    return float(np.sum(np.abs(sol.u[0] - ex.u) * sol.dh[0])), float(sol.front[0] + U * t)


def test_dilute_is_bit_identical():
    c = expwave.coefficients(0.9)
    ref = expwave.simulate(c, [1.0, 10.0])
    for phi in (None, 0, 0.0):
        s = expwave.simulate(c, [1.0, 10.0], solid_fraction=phi)
        for k in range(2):
            for a, b in ((s.u, ref.u), (s.rho, ref.rho), (s.P, ref.P)):
                assert np.array_equal(a[k], b[k])
        assert np.array_equal(s.kinetic, ref.kinetic)
        assert "solid_fraction" not in s.params


@pytest.mark.parametrize("phi", [0.05, 0.2, 0.4])
def test_exact_rarefaction_and_front(phi):
    """delta = 0: the front moves at U_esc(phi0) and u converges to the
    quadrature's centred rarefaction at second order (measured 1.71-1.90
    between 100 and 800 cells, docs/solver.md)."""
    errs = []
    for n in (100, 200):
        err, front = _l1_u(_run(phi, n))
        assert abs(front) < 1e-7
        errs.append(err)
    order = math.log2(errs[0] / errs[1])
    assert order > 1.6, (phi, errs)
    assert errs[1] < 1.5e-3


def test_head_moves_at_the_dense_sound_speed():
    phi = 0.2
    s = _run(phi, 200, t=2.0)
    c = expwave.dense_eos(phi, 1.0, E, GAMMA).c
    assert s.info["sound_speed"] == pytest.approx(float(c), rel=1e-15)
    # the numerical head (last moving cell) within a few cells of c t
    assert abs(s.head[0] - 2.0 * c) < 0.05 * 2.0 * c


def test_info_from_the_closure():
    phi = 0.3
    s = _run(phi, 50)
    assert s.info["escape_speed"] == expwave.dense_escape_speed(phi, E, GAMMA)
    assert s.info["pressure0"] == pytest.approx(
        float(expwave.dense_eos(phi, 1.0, E, GAMMA).P), rel=1e-15)
    # the initial pressure of the undisturbed gas, ahead of the head
    assert s.P[0][-1] == pytest.approx(s.info["pressure0"], rel=1e-12)


@pytest.mark.parametrize("phi", [0.1, 0.4])
def test_budgets_close_with_the_sink(phi):
    """delta > 0: energy is conserved to round-off apart from the reported
    corrections, and the momentum equals its exact value
    Z(phi0) (1 - 1/tau')/(gamma delta g_0(phi0)), tau' = 1 + delta g_0 t
    (the undisturbed dense gas cools at the rate delta g_0)."""
    c = expwave.coefficients(E)
    t = np.array([1.0, 10.0, 100.0])
    s = expwave.simulate(c, t, solid_fraction=phi)
    res = s.residual - s.vacuum_fix - s.entropy_fix
    assert np.all(np.abs(res) < 1e-12 * s.swept)
    dd = c.delta * float(expwave.g0(phi))
    M = s.info["pressure0"] * (1.0 - 1.0 / (1.0 + dd * t)) / (GAMMA * dd)
    np.testing.assert_allclose(s.momentum, M, rtol=1e-12)
    assert np.all(s.kinetic <= s.swept)


def test_dilute_limit():
    """phi0 -> 0 converges to the dilute solver, linearly in phi0."""
    c = expwave.coefficients(E)
    ref = expwave.simulate(c.gamma, c.delta, [1.0, 10.0], grading=expwave.solver.DENSE_GRADING)
    d = []
    for phi in (1e-6, 1e-5):
        s = expwave.simulate(c.gamma, c.delta, [1.0, 10.0], solid_fraction=phi, e=E)
        d.append(np.abs(s.kinetic - ref.kinetic) / ref.kinetic)
    assert np.all(d[1] < 1e-4)
    np.testing.assert_allclose(d[1] / d[0], 10.0, rtol=0.05)


def test_dense_grading_is_the_default():
    s = _run(0.2, 20)
    assert s.params["grading"] == expwave.solver.DENSE_GRADING == _core.SOLVER_DENSE_GRADING
    s = _run(0.2, 20, grading=3.0)
    assert s.params["grading"] == 3.0


@pytest.mark.parametrize("phi", [-0.1, -0.0 - 1e-300, expwave.SOLID_FRACTION_MAX, 0.7,
                                 float("nan"), float("inf")])
def test_bad_solid_fraction(phi):
    with pytest.raises(ValueError, match=r"solid_fraction.*\[0, 0\.64\)"):
        _run(phi, 20)


def test_bad_combinations():
    c = expwave.coefficients(E)
    with pytest.raises(TypeError, match="restitution e"):
        expwave.simulate(GAMMA, 0.0, [1.0], solid_fraction=0.1)
    with pytest.raises(ValueError, match=r"e must be .*\(0, 1\]"):
        expwave.simulate(GAMMA, 0.0, [1.0], solid_fraction=0.1, e=1.5)
    with pytest.raises(TypeError, match="not both"):
        expwave.simulate(c, [1.0], solid_fraction=0.1, e=0.8)
    with pytest.raises(ValueError, match="layer"):
        expwave.simulate(c, [1.0], solid_fraction=0.1, layer=5.0)
    with pytest.raises(ValueError, match="t0"):
        expwave.simulate(c, [1.0], solid_fraction=0.1, t0=0.5)
    with pytest.raises(ValueError, match="g0_form"):
        expwave.simulate(c, [1.0], solid_fraction=0.1, g0_form="virial")
    with pytest.raises(TypeError, match="not both"):
        expwave.simulate(expwave.coefficients(E, solid_fraction=0.1), [1.0],
                         solid_fraction=0.2)


def test_dense_coefficients_carry_the_solid_fraction():
    d = expwave.coefficients(E, solid_fraction=0.2)
    s = expwave.simulate(d, [1.0], cells=50)
    assert s.params["solid_fraction"] == 0.2 and s.params["e"] == E
    assert s.info["escape_speed"] == expwave.dense_escape_speed(0.2, E, d.gamma)


def test_core_refuses_what_python_refuses():
    """The range is the core's: ew_solver_check names the field."""
    kw = dict(gamma=GAMMA, delta=0.0, t=np.array([1.0]), cells=20)
    assert _core.solver_check(**kw, solid_fraction=0.64) == "solid_fraction"
    assert _core.solver_check(**kw, solid_fraction=-1e-3) == "solid_fraction"
    assert _core.solver_check(**kw, solid_fraction=0.1, restitution=0.0) == "restitution"
    assert _core.solver_check(**kw, solid_fraction=0.1, layer=2.0) == "layer"
    assert _core.solver_check(**kw, solid_fraction=0.1, g0_form=7) == "g0_form"
    assert _core.solver_check(**kw, solid_fraction=0.1) is None


@pytest.mark.parametrize("phi", [0.05, 0.2, 0.4])
def test_observed_order_four_resolutions(phi):
    """The table of docs/solver.md: L1(u) at 100-800 cells, order >= 1.7."""
    errs = [_l1_u(_run(phi, n))[0] for n in (100, 200, 400, 800)]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 1.65), orders


@pytest.mark.parametrize("beta", [-1.0, 0.5])
def test_densest_long_run_and_the_upper_bound(beta):
    """The smooth and rough gas at phi0 = 0.4 run through to tau' = 1e8 (the
    start of this run once broke), and their escaping energy, momentum and
    mass exceed the dilute model's (docs/solver.md: the paper's "upper
    bound" claim fails at equal initial density and temperature)."""
    c = expwave.coefficients(E, beta=beta)
    phi = 0.4
    dd = c.delta * float(expwave.g0(phi))
    t = (np.array([1e7, 1e8]) - 1.0) / dd
    s = expwave.simulate(c, t, cells=200, solid_fraction=phi, progress=False)
    T = expwave.terminal(c)
    assert np.all(np.isfinite(s.kinetic))
    assert s.kinetic[-1] > float(T.E_inf) and s.momentum[-1] > float(T.M_inf)
    h_m = s.momentum[-1] ** 2 / (2.0 * s.kinetic[-1])
    assert h_m > float(T.h_m)
