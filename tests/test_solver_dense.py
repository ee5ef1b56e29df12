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


def _l1_u(sol, t=1.0, form="carnahan-starling"):
    """L1 distance in the mass of u from the exact rarefaction at the cell
    centres' positions, and the front's distance from -U_esc t."""
    X = sol.X[0]
    ex = expwave.dense_rarefaction(X / t, sol.params["solid_fraction"], E, GAMMA, form)
    U = expwave.dense_escape_speed(sol.params["solid_fraction"], E, GAMMA, form)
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


@pytest.mark.parametrize("phi", [0.1, 0.4, 0.6])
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
    with pytest.raises(ValueError, match="initial: 'isentropic'"):
        expwave.simulate(c, [1.0], solid_fraction=0.1, layer=5.0, gravity=0.1,
                         initial="isentropic")
    with pytest.raises(ValueError, match="t0"):
        expwave.simulate(c, [1.0], solid_fraction=0.1, t0=1.5)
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
    assert _core.solver_check(**kw, solid_fraction=0.1, layer=2.0) is None
    assert _core.solver_check(**kw, solid_fraction=0.1, layer=2.0, gravity=0.1) is None
    assert _core.solver_check(**kw, solid_fraction=0.1, layer=2.0, gravity=0.1,
                              initial=_core.SOLVER_INITIALS["isentropic"]) == "initial"
    assert _core.solver_check(**kw, solid_fraction=0.1, g0_form=7) == "g0_form"
    assert _core.solver_check(**kw, solid_fraction=0.1) is None


@pytest.mark.parametrize("phi", [0.05, 0.2, 0.4])
def test_observed_order_four_resolutions(phi):
    """The table of docs/solver.md: L1(u) at 100-800 cells, order >= 1.7."""
    errs = [_l1_u(_run(phi, n))[0] for n in (100, 200, 400, 800)]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 1.65), orders


@pytest.mark.parametrize("phi,form,order_min", [
    (0.5, "carnahan-starling", 1.65), (0.6, "carnahan-starling", 1.65),
    (0.6, "torquato", 1.5)])
def test_exact_rarefaction_near_close_packing(phi, form, order_min):
    """Above phi0 = 0.44, where the start once stopped (docs/solver.md, the
    dense gas): u converges to the exact centred rarefaction at the order of
    the dilute-looking runs (measured 1.69-1.74 with Carnahan-Starling's
    g_0, 1.62-1.63 with Torquato's, whose kink at phi = 0.49 lies in the
    fan), and the front's start-up offset falls like N^-2."""
    errs, fronts = [], []
    for n in (100, 200, 400):
        err, front = _l1_u(_run(phi, n, g0_form=form), form=form)
        errs.append(err)
        fronts.append(abs(front))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > order_min), (phi, form, errs)
    assert errs[-1] < 3e-3
    assert fronts[2] < 0.3 * fronts[1] < 0.09 * fronts[0] and fronts[0] < 1e-4


@pytest.mark.parametrize("cells", [25, 50, 100, 200])
def test_the_start_at_phi0_046(cells):
    """The runs of the finding: phi0 = 0.46, e = 0.9, delta = 0, t = 1 stopped
    in cell 0 or 1 at every resolution. They run through, below close
    packing, with the energy conserved apart from the reported fix, and the
    face of cell 0 never moves faster than the front."""
    s = _run(0.46, cells, t=1.0)
    assert np.max(s.rho[0]) * 0.46 < expwave.SOLID_FRACTION_MAX
    assert abs(s.residual[0] - s.vacuum_fix[0] - s.entropy_fix[0]) < 1e-13
    U = expwave.dense_escape_speed(0.46, E, GAMMA)
    assert np.all(s.u[0] >= -U) and abs(s.front[0] + U) < 1e-5


@pytest.mark.parametrize("phi", [0.63999, 0.64 - 1e-12])
def test_the_start_next_to_close_packing(phi):
    """Carnahan-Starling's gas within 1e-5 and 1e-12 of close packing: the
    fan's slopes at its head are one-sided there (the central difference
    would step past 0.64), and the run goes through, below close packing."""
    s = _run(phi, 50, t=1.0)
    assert np.all(np.isfinite(s.u[0])) and np.max(s.rho[0]) * phi < expwave.SOLID_FRACTION_MAX
    assert abs(s.residual[0] - s.vacuum_fix[0] - s.entropy_fix[0]) < 1e-11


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


# ---- the dense shock tube (solver/eos_riemann.c) ----------------------------

def _tube(phi, rho_r=0.25, T_r=0.25):
    """Sod-like: rho = 1, T = T_0 at rest for h < 0; rho_r, T_r for h > 0."""
    Z = lambda p: float(expwave.dense_eos(p, 1.0, E, GAMMA).P)
    return (1.0, 0.0, Z(phi)), (rho_r, 0.0, rho_r * T_r * Z(phi * rho_r))


def _gauss_integral(f, a, b, pieces=64, order=12):
    """int_a^b f over `pieces` equal pieces, Gauss-Legendre of `order`."""
    x, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(a, b, pieces + 1)
    m, hw = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    pts = (m[:, None] + hw[:, None] * x[None, :]).ravel()
    return np.sum(f(pts).reshape(pieces, order) * (hw[:, None] * w[None, :]), axis=0).sum()


@pytest.mark.parametrize("phi", [0.05, 0.2, 0.4])
def test_exact_riemann_conserves(phi):
    """The exact solution at t = 1 on [-S, S] beyond its waves holds the
    initial V, u and E = e + u^2/2 plus the fluxes through the ends
    (V_t = u_h, u_t + p_h = 0, E_t + (p u)_h = 0, p = P/gamma): a check of
    the Hugoniot, the isentrope, the shock speeds and the fan together.
    Piecewise Gauss-Legendre between the waves' ends."""
    left, right = _tube(phi)
    _, _, _, star = _core.dense_riemann(left, right, phi, E, GAMMA, 0, [0.0])
    S = 1.1 * max(-star["left_head"], star["right_head"])
    cuts = sorted({-S, star["left_head"], star["left_tail"], 0.0,
                   star["right_tail"], star["right_head"], S})

    def dens(xi, k):
        rho, u, P, _ = _core.dense_riemann(left, right, phi, E, GAMMA, 0, xi)
        T = P / (rho * expwave.dense_eos(phi * rho, 1.0, E, GAMMA).P)
        return (1.0 / rho, u, T / (GAMMA * (GAMMA - 1)) + 0.5 * u * u)[k]

    def e_of(s):
        rho, u, P = s
        T = P / (rho * float(expwave.dense_eos(phi * rho, 1.0, E, GAMMA).P))
        return T / (GAMMA * (GAMMA - 1)) + 0.5 * u * u

    pL, pR = left[2] / GAMMA, right[2] / GAMMA
    want = (S * (1 / left[0] + 1 / right[0]) + (right[1] - left[1]),
            S * (left[1] + right[1]) - (pR - pL),
            S * (e_of(left) + e_of(right)) - (pR * right[1] - pL * left[1]))
    for k in range(3):
        got = sum(_gauss_integral(lambda x: dens(x, k), a, b, pieces=8)
                  for a, b in zip(cuts[:-1], cuts[1:]) if b > a)
        assert got == pytest.approx(want[k], rel=1e-11, abs=1e-11), (k, got, want[k])
    # a shock into the right state and a fan into the left one
    assert star["right_head"] == star["right_tail"] and star["P"] > right[2]
    assert star["left_head"] < star["left_tail"] < 0 and star["P"] < left[2]


def test_exact_riemann_dilute_limit():
    """phi0 -> 0: the ideal-gas star state (Toro, ch. 4) in p = P/gamma,
    the sound speed of (7) c^2 = gamma p/rho, to O(phi0)."""
    from scipy.optimize import brentq
    left, right = (1.0, 0.0, 1.0), (0.125, 0.0, 0.1)
    g = GAMMA

    def f(p, rho, pk):
        if p > pk:
            A, B = 2 / ((g + 1) * rho), (g - 1) / (g + 1) * pk
            return (p - pk) * math.sqrt(A / (p + B))
        c = math.sqrt(g * pk / rho)
        return 2 * c / (g - 1) * ((p / pk) ** ((g - 1) / (2 * g)) - 1)

    pL, pR = left[2] / g, right[2] / g
    p = brentq(lambda p: f(p, 1.0, pL) + f(p, 0.125, pR), 1e-8, 10, xtol=1e-15)
    u = 0.5 * (-f(p, 1.0, pL) + f(p, 0.125, pR))
    for phi in (1e-7, 1e-6):
        _, _, _, star = _core.dense_riemann(left, right, phi, E, GAMMA, 0, [0.0])
        assert star["P"] / g == pytest.approx(p, rel=20 * phi)
        assert star["u"] == pytest.approx(u, rel=20 * phi)
        assert abs(star["P"] / g - p) > 1e-3 * phi * p    # the dense gas, not the dilute


@pytest.mark.parametrize("phi", [0.05, 0.2, 0.4])
def test_shock_tube_first_order(phi):
    """The solver's scheme (solver/eos_riemann.c, ew_dense_tube_run) against
    the exact solution at the cell centres, t = 0.8 / the fastest wave:
    L1 of rho first order (the shock and the contact), fitted over 100-800
    cells (docs/solver.md: 0.96-1.01)."""
    left, right = _tube(phi)
    _, _, _, star = _core.dense_riemann(left, right, phi, E, GAMMA, 0, [0.0])
    t = 0.8 / max(-star["left_head"], star["right_head"])
    N = np.array([100, 200, 400, 800])
    err = []
    for n in N:
        rho, u, P = _core.dense_tube_run(left, right, phi, E, GAMMA, 0, (int(n), t))
        h = (np.arange(n) + 0.5) * 2.0 / n - 1.0
        ex = _core.dense_riemann(left, right, phi, E, GAMMA, 0, h / t)
        err.append(np.sum(np.abs(rho - ex[0])) * 2.0 / n)
        # mass, momentum and energy leave only through the ends (exactly)
        assert np.sum(1 / rho) * 2.0 / n == pytest.approx(
            1 / left[0] + 1 / right[0] + t * (right[1] - left[1]), rel=1e-12)
    order = -np.polyfit(np.log(N), np.log(err), 1)[0]
    assert 0.85 < order < 1.2, (phi, err, order)
    assert err[-1] < 1.2e-3


def test_shock_tube_bad_input():
    left, right = _tube(0.2)
    with pytest.raises(ValueError, match="dense_tube_run"):
        _core.dense_tube_run(left, right, 0.2, E, GAMMA, 0, (100, 10.0))   # waves reach the ends
    with pytest.raises(ValueError, match="cells"):
        _core.dense_tube_run(left, right, 0.2, E, GAMMA, 0, (2, 0.1))
    for bad in ((1.0, 0.0, -1.0), (3.5, 0.0, 1.0), (math.nan, 0.0, 1.0), (1.0, math.inf, 1.0)):
        with pytest.raises(ValueError, match=r"dense_riemann: phi0 must be in \(0, 0.64\)"):
            _core.dense_riemann(bad, right, 0.2, E, GAMMA, 0, [0.0])
    with pytest.raises(ValueError, match="dense_riemann"):      # vacuum opens
        _core.dense_riemann((1.0, -20.0, 1.0), (1.0, 20.0, 1.0), 0.2, E, GAMMA, 0, [0.0])
    with pytest.raises(ValueError, match="dense_riemann"):
        _core.dense_riemann(left, right, 0.0, E, GAMMA, 0, [0.0])


# ---- dense finite layers ------------------------------------------------------

@pytest.mark.parametrize("bottom", ["wall", "vacuum"])
@pytest.mark.parametrize("phi,delta", [(0.05, 0.0), (0.4, 0.0), (0.4, 0.5), (0.6, 0.5)])
def test_dense_layer_budgets(phi, delta, bottom):
    """A layer of mass 2: the energy budget closes to round-off (before and
    after the head reaches the bottom), the undisturbed internal energy is
    swept in whole, and with a wall -int u dh is its impulse (8a)."""
    t = [0.5, 3.0, 20.0]
    s = expwave.simulate(GAMMA, delta, t, cells=100, solid_fraction=phi, e=E, layer=2.0,
                         bottom=bottom, progress=False)
    for k in range(len(t)):
        assert abs(s.residual[k] - s.vacuum_fix[k] - s.entropy_fix[k]) < 1e-13
        if bottom == "wall":
            assert -np.sum(s.u[k] * s.dh[k]) == pytest.approx(s.wall_impulse[k], rel=1e-12)
    if delta == 0.0:
        assert s.swept[-1] == pytest.approx(2.0 / (GAMMA * (GAMMA - 1)), rel=1e-14)
        total = s.kinetic[-1] + s.internal[-1]
        assert total == pytest.approx(s.swept[-1] - s.vacuum_fix[-1] - s.entropy_fix[-1],
                                      rel=1e-13)
    assert np.all(s.rho[-1] * phi < expwave.SOLID_FRACTION_MAX)


def test_dense_vacuum_bottom_directly():
    """The direct vacuum bottom of solver/boundary.c with the dense escape
    speed converges to the mirrored free layer (a wall at L/2) at first order,
    as for the dilute gas (tests/test_layers.py): at phi0 = 0.4, delta = 0,
    measured 0.030, 0.016, 0.0079 at 50, 100, 200 cells per half."""
    from dataclasses import replace
    from expwave import solver as S
    diffs = []
    for N in (50, 100, 200):
        o = S._parse_options(GAMMA, 0.0, [1.0, 4.0], N, 2, "graded", None, 0.0, "mc",
                             "acoustic", S.GRADING, S._DEFAULTS["buffer"], 0, S.DUAL_ENERGY)
        o = S._layer_arguments(2.0, "vacuum", o)
        o = S._dense_arguments(0.4, E, (None, None), "carnahan-starling", o)
        m = S._simulate_options(o, False, None)
        d = S._simulate_options(replace(o, mirror=False, cells=2 * N), False, None)
        for k in range(2):
            assert abs(np.sum(d.u[k] * d.dh[k])) < 1e-14          # net momentum 0
            assert abs(d.residual[k] - d.vacuum_fix[k] - d.entropy_fix[k]) < 1e-13
        diffs.append(np.max(np.abs(d.kinetic / m.kinetic - 1)))
    assert diffs[-1] < 0.01
    assert np.all(np.log2(np.array(diffs[:-1]) / np.array(diffs[1:])) > 0.8), diffs


def test_dense_layer_before_the_bottom_is_the_half_space():
    """Until the head (speed c(phi0)) reaches h = L, a layer is the half space:
    its kinetic energy at delta = 0 agrees with the half space's to the
    discretisation error, and so does the exact rarefaction's L1 distance."""
    phi = 0.2
    c0 = float(expwave.dense_eos(phi, 1.0, E, GAMMA).c)
    t = 0.8 * 4.0 / c0
    lay = expwave.simulate(GAMMA, 0.0, [t], cells=200, solid_fraction=phi, e=E, layer=4.0,
                           progress=False)
    half = _run(phi, 200, t=t)
    assert lay.kinetic[0] == pytest.approx(half.kinetic[0], rel=2e-3)
    l1, _ = _l1_u(lay, t)
    assert l1 < 2 * _l1_u(half, t)[0] + 1e-4


# ---- the answer to the "upper bound" claim (expwave/report/dense.py) -----------

def test_dense_terminal_and_its_figure(tmp_path):
    """dense_terminal at 60 cells: M_inf is the exact Z/(gamma delta g_0)
    (docs/solver.md), h_m = M^2/(2E), the errors cover the difference from
    the 200-cell value of the table, and all three exceed the dilute ones
    (the claim fails at equal initial density and temperature); the
    figure draws the rows with labelled axes."""
    pytest.importorskip("matplotlib")
    from expwave.report import dense as D
    c = expwave.coefficients(E)
    rows = [D.dense_terminal(E, -1.0, phi, cells=60) for phi in (0.0, 0.2)]
    Z, g = float(expwave.dense_eos(0.2, 1.0, E, c.gamma).P), float(expwave.g0(0.2))
    assert rows[1]["M_inf"] == pytest.approx(Z / (c.gamma * c.delta * g), rel=1e-6)
    assert rows[0]["M_inf"] == pytest.approx(1 / (c.gamma * c.delta), rel=1e-6)
    for r in rows:
        assert r["h_m"] == pytest.approx(r["M_inf"] ** 2 / (2 * r["E_inf"]), rel=1e-15)
        assert 0 < r["E_err"] < 1e-2 * r["E_inf"] and r["h_m_err"] > 0
    assert abs(rows[1]["E_inf"] - 1.754429) < 2 * rows[1]["E_err"] + 3e-4   # the table's 200 cells
    assert all(rows[1][k] > rows[0][k] for k in ("E_inf", "M_inf", "h_m"))
    assert "| 0.9, -1 | 0.2 |" in D.format_table(rows)
    fig, _ = D.upper_bound_figure(str(tmp_path / "dense.png"), rows)
    axes = fig.axes
    assert len(axes) == 3 and all(a.get_xlabel() and a.get_ylabel() for a in axes)
    assert (tmp_path / "dense.png").stat().st_size > 10000


def test_a_grading_given_is_used_as_given_for_the_dense_gas():
    # the dense default grading replaces only a grading left unset; an
    # explicit 2.5 (the dilute default's value) is the user's and is kept
    c = expwave.coefficients(0.9)
    kw = dict(cells=40, solid_fraction=0.1, e=0.9)
    unset = expwave.simulate(c.gamma, c.delta, [1.0], **kw)
    two = expwave.simulate(c.gamma, c.delta, [1.0], grading=expwave.solver.DENSE_GRADING, **kw)
    given = expwave.simulate(c.gamma, c.delta, [1.0], grading=expwave.solver.GRADING, **kw)
    assert np.array_equal(unset.h[0], two.h[0])
    assert not np.array_equal(given.h[0], two.h[0])
    dilute = expwave.simulate(c.gamma, c.delta, [1.0], cells=40)
    assert np.array_equal(dilute.h[0], expwave.simulate(c.gamma, c.delta, [1.0], cells=40,
                                                        grading=expwave.solver.GRADING).h[0])


@pytest.mark.parametrize("phi", [0.1, 0.3, 0.5])
def test_cost_estimate_takes_the_dense_head(phi):
    """info["cost_estimate"] counts the head cells with the dense head
    c(phi0) ln(1 + delta g_0 t)/(delta g_0): within the 0.75-3.5 times the
    true count that the dilute estimate is held to (test_solver.py; measured
    1.16-2.01 here, where the dilute head law gave 0.36-1.55), and the head
    cells at each output are at most the active ones."""
    d = expwave.coefficients(E).delta
    for delta, t, kw in ((0.0, [1.0], {}), (d, [1.0, 10.0, 100.0], {}), (d, [1e4], {}),
                         (d, [1e3], dict(layer=5.0))):
        s = expwave.simulate(GAMMA, delta, t, cells=100, solid_fraction=phi, e=E, **kw)
        assert 0.75 * s.cell_updates <= s.info["cost_estimate"] <= 3.5 * s.cell_updates
        g = _core.solver_geometry(GAMMA, delta, np.array(t, float), cells=100,
                                  solid_fraction=phi, restitution=E, **kw)
        assert g["head_speed"] == s.info["sound_speed"]
        for k, tk in enumerate(s.t):
            assert _core.solver_head_cells(g, float(tk)) <= s.n_cells[k] + 1e-9


def test_dense_torquato_next_to_close_packing_runs():
    """phi0 = 0.6398 with Torquato's g_0 (50 cells, delta = 0) once stalled at
    a time step of 5e-16: the first step's escape speed of cell 0 (8-point
    Gauss-Legendre in s) missed the isentrope's by 0.99 next to the pole.
    With the part above the kink in v = ln(phi_c - phi) it is within 1e-6
    and the run takes a few dozen steps (58 measured; 2000 is the stop)."""
    s = _run(0.6398, 50, t=1.0, g0_form="torquato", max_steps=2000)
    U = expwave.dense_escape_speed(0.6398, E, GAMMA, "torquato")
    assert s.steps < 2000 and abs(s.front[0] + U) < 1e-6
    assert np.max(s.rho[0]) * 0.6398 < expwave.SOLID_FRACTION_MAX
    assert abs(s.residual[0] - s.vacuum_fix[0] - s.entropy_fix[0]) < 1e-10



def _fan_cell_averages(sol, phi, t0, form="carnahan-starling", n=20):
    """The mass averages of rho (as mass over the cell's mass), u and e over
    each fan cell of sol's first frame, from the closure's exact rarefaction
    (QAGS and Brent's method, independent of the start's balances) by
    n-point Gauss-Legendre in x over the cell's extent, the head cell split
    at the head c(phi0) t0.  Returns their largest relative differences from
    the frame's cells: mass, u (over U_esc) and e."""
    rho, u, P, dh = sol.rho[0], sol.u[0], sol.P[0], sol.dh[0]
    U = expwave.dense_escape_speed(phi, E, GAMMA, form)
    head = expwave.dense_eos(phi, 1.0, E, GAMMA, form).c * t0
    xf = sol.front[0] + np.concatenate([[0.0], np.cumsum(dh / rho)])
    xg, wg = np.polynomial.legendre.leggauss(n)
    errs = np.zeros(3)
    for i in range(len(dh)):
        a, b = xf[i], xf[i + 1]
        if a >= head:
            break
        m = M = EE = 0.0
        for lo, hi in ((a, min(b, head)), (min(b, head), b)):
            if hi > lo:
                x, w = 0.5 * (lo + hi) + 0.5 * (hi - lo) * xg, 0.5 * (hi - lo) * wg
                ex = expwave.dense_rarefaction(x / t0, phi, E, GAMMA, form)
                Zx = expwave.dense_eos(phi * ex.rho, 1.0, E, GAMMA, form).P
                ee = ex.P / (ex.rho * Zx) / (GAMMA * (GAMMA - 1.0))
                m += np.sum(w * ex.rho)
                M += np.sum(w * ex.rho * ex.u)
                EE += np.sum(w * ex.rho * (ee + 0.5 * ex.u ** 2))
        Zi = expwave.dense_eos(phi * rho[i], 1.0, E, GAMMA, form).P
        ei = P[i] / (rho[i] * Zi) / (GAMMA * (GAMMA - 1.0))
        eb = EE / m - 0.5 * (M / m) ** 2
        errs = np.maximum(errs, [abs(m / dh[i] - 1.0), abs(u[i] - M / m) / U,
                                 abs(ei - eb) / (EE / m)])
    assert i > 10          # the fan covered the cells checked
    return errs


@pytest.mark.parametrize("phi", [0.05, 0.2, 0.4])
def test_dense_t0_start_is_the_exact_fan(phi):
    """simulate(..., t0=) of the dense gas starts from the cell averages of
    its own centred rarefaction (D8) at t0: against the closure's exact fan
    they agree to 1.6e-13 (measured; 60 cells, t0 = 0.5), the front starts
    at -U_esc t0 and the momentum is the exact -Z(phi0) t0/gamma."""
    t0 = 0.5
    s = _run(phi, 60, t=t0, t0=t0)
    assert s.steps == 0
    assert np.all(_fan_cell_averages(s, phi, t0) < 1e-11)
    U = expwave.dense_escape_speed(phi, E, GAMMA)
    assert abs(s.front[0] + U * t0) < 1e-15 * U
    Z = expwave.dense_eos(phi, 1.0, E, GAMMA).P
    assert np.sum(s.u[0] * s.dh[0]) == pytest.approx(-Z * t0 / GAMMA, rel=1e-13)


@pytest.mark.parametrize("phi", [0.05, 0.2, 0.4])
def test_dense_t0_run_matches_the_run_from_zero(phi):
    """delta = 0: runs from t0 = 0.1 to t = 1 keep the front exact and lie
    within the solver's error of the run from the discontinuity: their L1(u)
    from the exact fan is below the latter's (measured 0.4-0.5 of it), they
    differ from it by less than its own error, and their kinetic energies
    converge together at second order (2.6-3.8e-5 at 200 cells)."""
    dke = []
    for n in (100, 200):
        a, b = _run(phi, n), _run(phi, n, t0=0.1)
        ea, _ = _l1_u(a)
        eb, fb = _l1_u(b)
        m = min(a.u[0].size, b.u[0].size)
        assert eb < ea and abs(fb) < 1e-12
        assert np.sum(np.abs(a.u[0][:m] - b.u[0][:m]) * a.dh[0][:m]) < ea
        dke.append(abs(b.kinetic[0] / a.kinetic[0] - 1.0))
    assert dke[1] < 0.35 * dke[0] and dke[1] < 1e-4


def test_dense_t0_with_the_sink():
    """delta > 0: as for the dilute gas the start is the fan of delta = 0
    with the undisturbed gas cooled to t0 ahead of it, an error of order
    delta g_0 t0^2: from t0 = 0.01 KE and momentum at t = 10 are within
    3e-4 and 5e-5 of the run from 0 (measured 2.2e-4, 1.2e-5 at
    phi0 = 0.2), and ten times t0 moves them about a hundred times more."""
    d = expwave.coefficients(E).delta
    a = _run(0.2, 100, t=10.0, delta=d)
    dk, dm = [], []
    for t0 in (0.01, 0.1):
        b = _run(0.2, 100, t=10.0, delta=d, t0=t0)
        dk.append(abs(b.kinetic[0] / a.kinetic[0] - 1.0))
        dm.append(abs(b.momentum[0] / a.momentum[0] - 1.0))
    assert dk[0] < 3e-4 and dm[0] < 5e-5
    assert 50.0 < dm[1] / dm[0] < 200.0


def test_dense_t0_dilute_limit_and_bits():
    """phi0 -> 0: the dense start is the closed form (13) of the dilute start
    (on the dense grading 2), to order phi0 (rho and P by 3.8 phi0, u to
    round-off at delta = 0); solid_fraction = 0 with t0 is the dilute run
    bit for bit."""
    for phi in (1e-9, 1e-7):
        s = _run(phi, 100, t=0.5, t0=0.5)
        d = expwave.simulate(GAMMA, 0.0, [0.5], cells=100, t0=0.5, grading=2.0)
        assert np.max(np.abs(s.u[0] - d.u[0])) < 1e-12
        assert np.max(np.abs(s.rho[0] / d.rho[0] - 1.0)) < 5.0 * phi
        assert np.max(np.abs(s.P[0] / d.P[0] - 1.0)) < 5.0 * phi
    c = expwave.coefficients(E)
    ref = expwave.simulate(c, [1.0, 10.0], t0=0.5)
    s = expwave.simulate(c, [1.0, 10.0], t0=0.5, solid_fraction=0.0)
    for k in range(2):
        for x, y in ((s.u, ref.u), (s.rho, ref.rho), (s.P, ref.P)):
            assert np.array_equal(x[k], y[k])


@pytest.mark.parametrize("t0", [-0.1, 1.5, float("nan"), float("inf")])
def test_dense_bad_t0(t0):
    """Bad t0 as for the dilute gas: a ValueError naming t0."""
    with pytest.raises(ValueError, match="t0"):
        _run(0.2, 20, t=1.0, t0=t0)


def test_dense_t0_fan_that_does_not_fit():
    """The dense fan spans c(phi0) t0 in the mass: a start whose fan would
    need more than SOLVER_MAX_CELLS cells is refused, naming t0, by the
    core's check."""
    kw = dict(gamma=GAMMA, delta=1.0, t=np.array([1e99]), cells=20,
              solid_fraction=0.3, restitution=E)
    assert _core.solver_check(**kw, t0=1e98) == "t0"
    with pytest.raises(ValueError, match="t0"):
        expwave.simulate(GAMMA, 1.0, [1e99], cells=20, solid_fraction=0.3, e=E, t0=1e98)
