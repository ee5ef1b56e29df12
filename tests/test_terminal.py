"""expwave.terminal: the model's terminal quantities from the shipped table.

The table is checked against fresh solver runs at gammas that are neither
nodes of its fit nor the check points stored with it. The quick tests use
cheaper resolutions than the table (their own error is then larger, and the
comparison allows both errors); the ``verify`` test repeats it at the
table's resolutions.
"""
import math
import warnings

import numpy as np
import pytest

import expwave
from expwave import tables as T


#: Above this gamma the table's stated error is at most 1e-6 relative
#: (docs/terminal.md); below it the extrapolation in tau limits it.
GOAL_GAMMA = 1.14


def _table():
    return T.terminal_table()


def _not_a_node(g):
    tab = _table()
    known = np.concatenate([tab.arrays["node_gamma"].ravel(), tab.arrays["check_gamma"]])
    return np.min(np.abs(known - g)) > 1e-3 * (g - 1.0)


#: The slow-converging gammas (more cells, longer runs) are checked in
#: ``make verify``; the fast suite keeps one.
FRESH_GAMMAS = [pytest.param(1.075, marks=pytest.mark.verify),
                pytest.param(1.35, marks=pytest.mark.verify), 1.55]


@pytest.mark.parametrize("g", FRESH_GAMMAS)
def test_table_against_fresh_runs(g):
    assert _not_a_node(g)
    # a quarter of the cost of the table's own resolutions (800-3200 cells)
    fresh = T.solve_terminal(g, cells=T.TERMINAL_CELLS_COARSE)
    tab = expwave.terminal(g)
    # the fresh estimate is itself accurate enough for the check to bite
    assert fresh.E_inf_err / fresh.E_inf < 2e-5
    assert abs(tab.E_inf - fresh.E_inf) <= tab.E_inf_err + fresh.E_inf_err
    # and the table's stated error meets the accuracy goal where the
    # extrapolation allows it (docs/terminal.md)
    assert tab.E_inf_err / tab.E_inf <= (1e-6 if g >= GOAL_GAMMA else 5e-6)


@pytest.mark.verify
@pytest.mark.parametrize("g", [1.007, 1.012, 1.03, 1.065, 1.12, 1.25, 1.45, 1.62])
def test_table_against_fresh_runs_full_resolution(g):
    assert _not_a_node(g)
    fresh = T.solve_terminal(g)
    tab = expwave.terminal(g)
    assert abs(tab.E_inf - fresh.E_inf) <= tab.E_inf_err + fresh.E_inf_err
    if g >= GOAL_GAMMA:
        assert tab.E_inf_err / tab.E_inf <= 1e-6


def test_stored_checks_within_the_stated_bound():
    """The build solved gammas half-way between the nodes; the table must
    agree with them within its bound plus theirs."""
    tab = _table()
    g = tab.arrays["check_gamma"]
    E, err = tab.evaluate(g)
    dev = np.abs(E - tab.arrays["check_E"])
    assert np.all(dev <= err + tab.arrays["check_err"])
    big = g >= GOAL_GAMMA
    assert np.all(err[big] / E[big] <= 1e-6)


def test_nodes_reproduced():
    tab = _table()
    g = tab.arrays["node_gamma"].ravel()
    E, _ = tab.evaluate(g)
    assert np.allclose(E, tab.arrays["node_E"].ravel(), rtol=1e-12, atol=0)


def test_known_values_and_brackets():
    # smooth spheres: the report's independent estimate 0.23667658 +- 9e-8
    # (Study.terminal: runs to 1e16 at 1600, 3200 and 6400 cells)
    t = expwave.terminal(5.0 / 3.0)
    assert abs(t.E_inf - 0.23667658) <= 9e-8 + t.E_inf_err
    g = np.linspace(T.GAMMA_LO, 5.0 / 3.0, 301)
    r = expwave.terminal(g)
    assert np.all(np.isfinite(r.E_inf)) and np.all(r.E_inf_err > 0)
    assert np.all(r.E_lower <= r.E_inf) and np.all(r.E_inf <= r.E_upper)
    # below the energy bound of every solution, (1 - tau^-2)/(2 gamma (gamma - 1))
    assert np.all(r.E_upper < 1.0 / (2 * g * (g - 1)))
    # E_inf grows monotonically as gamma -> 1
    assert np.all(np.diff(r.E_inf) < 0)
    # the stated error meets the goal above GOAL_GAMMA and grows toward gamma -> 1
    big = g >= GOAL_GAMMA
    assert np.max(r.E_inf_err[big] / r.E_inf[big]) <= 1e-6
    assert r.E_inf_err[0] / r.E_inf[0] > 1e-2


def test_scaling_and_definitions():
    g = np.array([1.1, 4.0 / 3.0, 5.0 / 3.0])[:, None]
    d = np.array([0.05, 0.5, 1.0, 3.0])[None, :]
    r = expwave.terminal(g, d)
    one = expwave.terminal(g)
    assert r.E_inf.shape == (3, 4)
    np.testing.assert_allclose(r.E_inf * d, one.E_inf * np.ones_like(d), rtol=1e-15)
    np.testing.assert_allclose(r.E_inf_err * d, one.E_inf_err * np.ones_like(d), rtol=1e-15)
    np.testing.assert_allclose(r.M_inf, 1.0 / (g * d), rtol=1e-15)
    np.testing.assert_allclose(r.h_m, r.M_inf ** 2 / (2 * r.E_inf), rtol=1e-15)
    U = 2.0 / (g - 1.0)
    np.testing.assert_allclose(r.k_E, r.E_inf / U ** 2, rtol=1e-15)
    np.testing.assert_allclose(r.k_M, r.M_inf / U, rtol=1e-15)
    s = expwave.terminal(1.2, 0.3)
    assert isinstance(s.E_inf, float) and isinstance(s.h_m, float)


def test_coefficients_argument():
    c = expwave.coefficients(0.9, np.array([-1.0, 0.5, 1.0]))
    r = expwave.terminal(c)
    ref = expwave.terminal(c.gamma, c.delta)
    np.testing.assert_array_equal(r.E_inf, ref.E_inf)
    np.testing.assert_array_equal(r.h_m, ref.h_m)
    with pytest.raises(TypeError, match="Coefficients"):
        expwave.terminal(c, 1.0)


def test_delta_zero_is_infinite():
    r = expwave.terminal(1.4, 0.0)
    assert r.E_inf == math.inf and r.M_inf == math.inf and r.h_m == math.inf
    assert r.E_inf_err == 0.0


def test_out_of_range_gamma_is_nan_with_a_warning():
    with pytest.warns(RuntimeWarning, match="outside"):
        r = expwave.terminal(np.array([0.9, 1.0, 1.7, np.inf]))
    assert np.all(np.isnan(r.E_inf)) and np.all(np.isnan(r.h_m))
    with pytest.warns(RuntimeWarning, match="below the table"):
        r = expwave.terminal(1.001)
    assert math.isnan(r.E_inf)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = expwave.terminal(np.nan)          # NaN in, NaN out, quietly
    assert math.isnan(r.E_inf)


@pytest.mark.parametrize("args, exc, match", [
    (("1.2",), TypeError, "gamma"),
    ((None,), TypeError, "gamma"),
    ((1.2 + 0j,), TypeError, "gamma"),
    ((1.2, "x"), TypeError, "delta"),
    ((1.2, -0.1), ValueError, "delta"),
    ((1.2, np.nan), ValueError, "delta"),
    ((1.2, np.inf), ValueError, "delta"),
    ((np.ones(3) * 1.2, np.ones(2)), ValueError, "broadcast"),
])
def test_bad_input(args, exc, match):
    with pytest.raises(exc, match=match):
        expwave.terminal(*args)


def test_extrapolation_of_a_known_law():
    """extrapolate_terminal on series that follow the asymptotic laws exactly
    (local exponents falling toward sigma and 1.5 sigma) brackets the limit."""
    g, E = 1.05, 2.0
    s = g - 1
    tau = np.logspace(0.25, 40, 160)
    L = E - 0.8 * tau ** -s * (1 + 0.5 * tau ** (-s / 2))
    U = E + 0.3 * tau ** (-1.5 * s) * (1 + 0.5 * tau ** (-s / 2))
    est, half, lo, hi, _ = T.extrapolate_terminal(tau, L, U, g)
    assert lo <= E <= hi
    assert abs(est - E) <= half
    assert half < 0.1 * (U[-1] - L[-1])     # far tighter than the exact bracket


# ---------------------------------------------------------------- history
def _fresh_history(g, t, cells=(400, 800, 1600)):
    """KE, IE from three fresh runs with outputs t, Richardson (order 2), and the
    size of the correction as their error."""
    runs = [expwave.simulate(g, 1.0, t, cells=n) for n in cells]
    out = []
    for name in ("kinetic", "internal"):
        a, b, c = (getattr(r, name) for r in runs)
        rb = c + (c - b) / 3.0
        ra = b + (b - a) / 3.0
        out += [rb, np.abs(rb - ra)]
    return out


@pytest.mark.parametrize("g", FRESH_GAMMAS)
def test_history_against_fresh_runs(g):
    assert _not_a_node(g)
    t = np.array([0.004, 0.03, 0.2, 1.35, 7.0, 60.0, 500.0])       # not on the table's grid
    ke, ke_err, ie, ie_err = _fresh_history(g, t)
    h = expwave.terminal_history(t, g)
    assert np.all(np.abs(h.kinetic - ke) <= HIST_RTOL * ke + ke_err)
    assert np.all(np.abs(h.internal - ie) <= HIST_RTOL * ie + ie_err)


#: the late times need 800/1600/3200 cells (most of the history check's
#: cost): in ``make verify`` at every gamma of FRESH_GAMMAS
@pytest.mark.verify
@pytest.mark.parametrize("g", [1.075, 1.35, 1.55])
def test_late_history_against_fresh_runs(g):
    t_late = np.array([3e4, 2e9, 5e15])
    ke, ke_err, ie, ie_err = _fresh_history(g, t_late, cells=(800, 1600, 3200))
    h = expwave.terminal_history(t_late, g)
    assert np.all(np.abs(h.kinetic - ke) <= HIST_RTOL * ke + ke_err)


#: Relative accuracy of terminal_history's kinetic and internal energy, as
#: measured against fresh runs (docs/terminal.md), with a margin.
HIST_RTOL = 5e-5


def test_history_budget_scaling_and_limits():
    g = np.array([1.1, 4.0 / 3.0, 5.0 / 3.0])[:, None]
    t = np.logspace(-4, 45, 200)[None, :]
    h = expwave.terminal_history(t, g)
    assert np.all(np.diff(h.kinetic, axis=1) >= -1e-15 * h.kinetic[:, 1:])   # KE only grows
    assert np.all(h.dissipated >= -1e-12) and np.all(h.internal > 0)
    np.testing.assert_allclose(h.kinetic + h.internal + h.dissipated, h.swept, rtol=1e-14)
    np.testing.assert_allclose(h.momentum, t / (h.tau * g), rtol=1e-14)     # (1 - 1/tau)/gamma
    # toward tau -> inf the history tends to the terminal energy
    T_ = expwave.terminal(g[:, 0])
    assert np.all(h.kinetic[:, -1] <= T_.E_upper)
    far = expwave.terminal_history(1e300, g[:, 0])
    assert np.all(np.abs(far.kinetic - T_.E_inf) <= T_.E_inf_err)
    # scaling: KE(t; delta) = KE_1(1 + delta t)/delta
    d = 0.37
    h1 = expwave.terminal_history(np.array([0.3, 30.0, 3e5]), 1.2)
    hd = expwave.terminal_history(np.array([0.3, 30.0, 3e5]) / d, 1.2, d)
    np.testing.assert_allclose(hd.kinetic * d, h1.kinetic, rtol=1e-13)
    np.testing.assert_allclose(hd.dissipated * d, h1.dissipated, rtol=1e-12)
    # delta = 0: the classical wave, exactly (verification.md, item 10)
    h0 = expwave.terminal_history(2.5, 5.0 / 3.0, 0.0)
    assert h0.kinetic == pytest.approx(0.3 * 2.5, rel=1e-15)
    assert h0.dissipated == 0.0 and h0.momentum == pytest.approx(2.5 * 0.6, rel=1e-15)
    c = expwave.coefficients(0.8, 0.5)
    np.testing.assert_array_equal(expwave.terminal_history(4.0, c).kinetic,
                                  expwave.terminal_history(4.0, c.gamma, c.delta).kinetic)


def test_history_bad_input():
    with pytest.raises(ValueError, match="t"):
        expwave.terminal_history(-1.0, 1.2)
    with pytest.raises(ValueError, match="delta"):
        expwave.terminal_history(1.0, 1.2, -1.0)
    with pytest.raises(TypeError, match="gamma"):
        expwave.terminal_history(1.0, "a")
    with pytest.warns(RuntimeWarning, match="gamma"):
        h = expwave.terminal_history(1.0, 1.8)
    assert math.isnan(h.kinetic)


# ---------------------------------------------------------------- dense gas
#: Cheap resolutions for the dense checks (the default is DENSE_CELLS, twice these).
DENSE_TEST_CELLS = (50, 100, 200)
E_DENSE = 0.9


def _dense(phi, delta=1.0, cells=DENSE_TEST_CELLS, **kw):
    return expwave.terminal(expwave.coefficients(E_DENSE).gamma, delta, solid_fraction=phi,
                            e=E_DENSE, cells=cells, **kw)


@pytest.mark.parametrize("phi", [0.1, 0.3])
def test_dense_stated_error_bounds_a_finer_run(phi):
    """The stated error of the dense estimate covers its difference from the
    estimate at twice every resolution, which is itself more accurate."""
    coarse = _dense(phi)
    fine = _dense(phi, cells=tuple(2 * n for n in DENSE_TEST_CELLS))
    assert abs(coarse.E_inf - fine.E_inf) <= coarse.E_inf_err
    assert fine.E_inf_err < coarse.E_inf_err < 1e-3 * coarse.E_inf
    assert coarse.E_lower <= coarse.E_inf <= coarse.E_upper
    # the momentum is exact, Z/(gamma delta g_0), and the runs reproduce it
    g = expwave.coefficients(E_DENSE).gamma
    Z, g0 = float(expwave.dense_eos(phi, 1.0, E_DENSE, g).P), float(expwave.g0(phi))
    assert coarse.M_inf == pytest.approx(Z / (g * g0), rel=1e-14)
    assert coarse.solver["M_solver"] == pytest.approx(coarse.M_inf, rel=1e-9)
    assert coarse.h_m == pytest.approx(coarse.M_inf ** 2 / (2 * coarse.E_inf), rel=1e-15)
    assert coarse.k_E == pytest.approx(
        coarse.E_inf / expwave.dense_escape_speed(phi, E_DENSE, g) ** 2, rel=1e-15)


def test_dense_limit_phi_to_zero_is_the_table():
    g = expwave.coefficients(E_DENSE).gamma
    small = _dense(1e-7)
    dilute = expwave.terminal(g)
    assert abs(small.E_inf - dilute.E_inf) <= small.E_inf_err + dilute.E_inf_err
    assert small.M_inf == pytest.approx(dilute.M_inf, rel=1e-6)
    # and at 0.05 the density's effect is far outside both errors
    assert _dense(0.05).E_inf - dilute.E_inf > 100 * (small.E_inf_err + dilute.E_inf_err)


def test_dense_delta_scales_out():
    """E_inf ~ 1/delta: terminal scales one set of runs, and a run at another
    delta (outputs at the same tau' = 1 + delta g_0 t) has the same
    kinetic energy times delta."""
    g, phi = expwave.coefficients(E_DENSE).gamma, 0.2
    d = np.array([0.25, 1.0, 4.0])
    r = _dense(phi, d)
    assert r.E_inf.shape == (3,) and len(r.solver["points"]) == 1     # one set of runs
    np.testing.assert_allclose(r.E_inf * d, r.E_inf[1], rtol=1e-15)
    np.testing.assert_allclose(r.E_inf_err * d, r.E_inf_err[1], rtol=1e-15)
    np.testing.assert_allclose(r.M_inf * d, r.M_inf[1], rtol=1e-15)
    g0 = float(expwave.g0(phi))
    taup = np.array([10.0, 1e3, 1e6])
    runs = [expwave.simulate(g, dd, (taup - 1) / (dd * g0), cells=40, solid_fraction=phi,
                             e=E_DENSE) for dd in (1.0, 0.25)]
    np.testing.assert_allclose(runs[1].kinetic * 0.25, runs[0].kinetic, rtol=1e-9)
    inf = _dense(phi, 0.0)
    assert inf.E_inf == math.inf and inf.M_inf == math.inf and inf.E_inf_err == 0.0


def test_dense_zero_is_the_dilute_function_and_coefficients():
    g = np.array([1.2, 4.0 / 3.0])
    ref = expwave.terminal(g, 0.7)
    for kw in (dict(solid_fraction=0.0), dict(solid_fraction=None), dict(solid_fraction=0, e=0.5)):
        r = expwave.terminal(g, 0.7, **kw)
        assert type(r) is type(ref)
        for k in ("E_inf", "E_inf_err", "M_inf", "h_m", "k_E", "k_M", "E_lower", "E_upper"):
            np.testing.assert_array_equal(getattr(r, k), getattr(ref, k))
    # a DenseCoefficients gives its solid fraction and e
    c = expwave.coefficients(E_DENSE, solid_fraction=0.1)
    a = expwave.terminal(c, cells=DENSE_TEST_CELLS)
    b = _dense(0.1, c.delta)
    assert a.E_inf == b.E_inf and a.E_inf_err == b.E_inf_err


@pytest.mark.parametrize("kw, exc, match", [
    (dict(solid_fraction=-0.1, e=0.9), ValueError, r"solid_fraction.*\[0, 0\.64\)"),
    (dict(solid_fraction=0.64, e=0.9), ValueError, r"solid_fraction.*\[0, 0\.64\)"),
    (dict(solid_fraction=np.nan, e=0.9), ValueError, "solid_fraction"),
    (dict(solid_fraction="0.1", e=0.9), TypeError, "solid_fraction"),
    (dict(solid_fraction=0.1), TypeError, "needs e"),
    (dict(solid_fraction=0.1, e=1.5), ValueError, r"e must .*\(0, 1\]"),
    (dict(solid_fraction=0.1, e=0.9, g0_form="x"), ValueError, "g0_form"),
    (dict(cells=(50, 100, 200)), TypeError, "cells"),
    (dict(solid_fraction=0.1, e=0.9, cells=(50, 60, 70)), ValueError, "cells"),
    (dict(solid_fraction=np.ones(2) * 0.1, e=np.ones(3) * 0.9), ValueError, "broadcast"),
])
def test_dense_bad_input(kw, exc, match):
    with pytest.raises(exc, match=match):
        expwave.terminal(1.5, 1.0, **kw)


def test_dense_out_of_range_gamma_is_nan_with_a_warning():
    with pytest.warns(RuntimeWarning, match="outside"):
        r = expwave.terminal(np.array([0.9, 1.8]), solid_fraction=0.1, e=0.9)
    assert np.all(np.isnan(r.E_inf)) and np.all(np.isnan(r.M_inf))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert math.isnan(expwave.terminal(np.nan, solid_fraction=0.1, e=0.9).E_inf)


@pytest.mark.verify
@pytest.mark.parametrize("beta", [-1.0, 0.5])
@pytest.mark.parametrize("phi", [0.1, 0.3])
def test_dense_default_resolution_against_a_finer_run(beta, phi):
    """At the default resolutions (DENSE_CELLS) the stated error covers the
    difference from twice every resolution, smooth and rough (gamma = 1.31,
    runs to tau' = 1e25)."""
    c = expwave.coefficients(E_DENSE, beta)
    est = expwave.terminal(c, solid_fraction=phi)
    fine = expwave.terminal(c, solid_fraction=phi, cells=tuple(2 * n for n in T.DENSE_CELLS))
    print(f"beta {beta:g} phi {phi:g}: E_inf {est.E_inf:.9g} +- {est.E_inf_err:.2g}, "
          f"finer {fine.E_inf:.9g} +- {fine.E_inf_err:.2g}, "
          f"|dev|/err {abs(est.E_inf - fine.E_inf) / est.E_inf_err:.2f}")
    assert abs(est.E_inf - fine.E_inf) <= est.E_inf_err
    assert est.E_inf_err < 1e-4 * est.E_inf
