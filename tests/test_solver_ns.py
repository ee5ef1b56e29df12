"""simulate(transport="navier-stokes"): the dilute Navier-Stokes-Fourier terms
of csrc/solver/viscous.c (docs/solver.md, section 12).

The checks: "euler" is today's solver bit for bit; momentum and the energy
budget close to round-off with the transport terms; no negative energy for
any limiter; small-amplitude sound and heat modes of the elastic gas in the
box of ew_solver_box decay at the rates of the linearised Navier-Stokes
equations with the same coefficients (docs/transport.md), converging with
the resolution; the observed order of the kinetic energy on the expansion
is at least 1.8 at transport_limiter = 1/2 and at the default 1
(docs/solver.md, section 12).
"""
import math

import numpy as np
import pytest
from helpers import box_mode, box_mode_rates

import expwave
from expwave import _core

NS = "navier-stokes"
G53 = 5.0 / 3.0


@pytest.fixture(scope="module")
def c09():
    return expwave.coefficients(0.9)


def _times(c):
    return [9.0 / c.delta, 99.0 / c.delta]     # tau = 10, 100


# --- the Euler default ---------------------------------------------------

def test_euler_is_the_default_bit_for_bit(c09):
    t = [1.0, 10.0]
    a = expwave.simulate(c09, t, cells=64)
    b = expwave.simulate(c09, t, cells=64, transport="euler")
    for k in range(2):
        for name in ("rho", "u", "P", "X"):
            assert np.array_equal(getattr(a, name)[k], getattr(b, name)[k])
    assert np.array_equal(a.kinetic, b.kinetic)
    # the core's own default: no transport keyword at all
    f0, _ = _core.solve(c09.gamma, c09.delta, np.array(t), cells=64)
    f1, _ = _core.solve(c09.gamma, c09.delta, np.array(t), cells=64,
                        transport=_core.SOLVER_TRANSPORTS["euler"], restitution=0.5)
    assert all(np.array_equal(x["u"], y["u"]) for x, y in zip(f0, f1))
    assert "transport" not in a.params


def test_navier_stokes_changes_the_answer(c09):
    a = expwave.simulate(c09, _times(c09), cells=100)
    b = expwave.simulate(c09, _times(c09), cells=100, transport=NS)
    assert np.all(b.kinetic < a.kinetic)     # the deficit of the particles' sign
    assert b.params["transport"] == NS and b.params["transport_e"] == 0.9


# --- conservation ----------------------------------------------------------

@pytest.mark.parametrize("limiter", [1.0, math.inf])
def test_momentum_and_energy_to_round_off(c09, limiter):
    s = expwave.simulate(c09, _times(c09), cells=100, transport=NS,
                         transport_limiter=limiter)
    # -sum u dh = the impulse of the undisturbed gas at the right end (8a)
    assert np.allclose(s.momentum, s.wall_impulse, rtol=1e-12, atol=0)
    # kinetic + internal + dissipated = swept, less the two reported fixes
    scale = np.max(np.abs(s.swept))
    budget = s.residual - s.vacuum_fix - s.entropy_fix
    assert np.all(np.abs(budget) < 1e-12 * scale), budget


def test_layer_on_a_wall_momentum_and_energy(c09):
    """After the reflection the wall's viscous stress joins its impulse."""
    L = 3.0
    s = expwave.simulate(c09, [5.0, 40.0], cells=60, layer=L, transport=NS)
    assert np.allclose(s.momentum, s.wall_impulse, rtol=1e-12, atol=0)
    budget = s.residual - s.vacuum_fix - s.entropy_fix
    assert np.all(np.abs(budget) < 1e-12 * L)


@pytest.mark.parametrize("limiter", [1e-3, 0.5, 1.0, 4.0, math.inf])
def test_no_negative_energies(c09, limiter):
    s = expwave.simulate(c09, _times(c09), cells=50, transport=NS,
                         transport_limiter=limiter)
    for k in range(2):
        assert np.all(np.isfinite(s.P[k])) and np.all(s.P[k] > 0)
        assert np.all(s.rho[k] > 0)
    assert np.all(s.kinetic > 0) and np.all(s.internal > 0)


def test_the_limiter_orders_the_deficit(c09):
    """More transport, less kinetic energy: KE falls as lambda grows (the
    measured dependence is in docs/solver.md)."""
    ke = [expwave.simulate(c09, _times(c09)[:1], cells=50, transport=NS,
                           transport_limiter=lam).kinetic[0]
          for lam in (0.5, 1.0, 2.0)]
    euler = expwave.simulate(c09, _times(c09)[:1], cells=50).kinetic[0]
    assert euler > ke[0] > ke[1] > ke[2]


def test_the_edge(c09):
    """With heat flux face 0 takes the vacuum Riemann solution of cell 0:
    the front runs ahead of the Euler front law -U t and does not converge
    (docs/solver.md, section 12), but the gas next to it does: the mean u
    of the first 0.05 of mass converges."""
    fronts, means = [], []
    for n in (100, 200, 400):
        s = expwave.simulate(c09, _times(c09)[:1], cells=n, transport=NS)
        h = np.cumsum(s.dh[0])
        sel = h <= 0.05
        means.append(np.sum(s.u[0][sel] * s.dh[0][sel]) / np.sum(s.dh[0][sel]))
        fronts.append(s.front[0] / s.t[0])
    assert all(f < -3.0 for f in fronts)
    d = np.abs(np.diff(means))
    assert d[1] < 0.5 * d[0]


# --- linear modes in the box -------------------------------------------------

def _rates_matrix(k):
    """The linearised equations (V1)-(V3) about rho = P = T = 1, u = 0 for
    V = 1 + a cos kh, u = b sin kh, T = 1 + c cos kh (e = 1: mu* = 0), with
    the coefficients of expwave.transport and the units of docs/transport.md."""
    tr = expwave.transport(1.0)
    nu = (4 / 3) * tr.eta_star * (5 / 16) / math.sqrt(math.pi * G53)
    chi = (15 / 4) * tr.kappa_star * (5 / 16) / math.sqrt(math.pi * G53) / G53
    g = G53
    return np.array([[0.0, k, 0.0],
                     [-k / g, -nu * k * k, k / g],
                     [0.0, -(g - 1) * k, -g * (g - 1) * chi * k * k]])


def _box_rate(n, m, mode, transport=True, L=40.0, eps=1e-6):
    """The observed and the exact decay rate of mode m (k = m pi/L) of the
    box of n cells: the heat mode from its temperature, the sound mode from
    its volume after two periods."""
    k = m * math.pi / L
    A = _rates_matrix(k)
    mo = box_mode(A, k, mode, n, L, eps)
    kw = dict(gamma=G53, delta=0.0, t=[mo["t"]])
    if transport:
        kw.update(transport=_core.SOLVER_TRANSPORTS[NS], restitution=1.0)
    rho, _, P, _ = _core.solver_box(1 / mo["V"], mo["u"], mo["T"] / mo["V"], mo["dh"], **kw)
    # the state of the continuous equations at t has the same phase
    return box_mode_rates(mo, A, mode, rho, P, eps)


@pytest.mark.parametrize("mode,m", [("heat", 1), ("heat", 2), ("sound", 1),
                                    ("sound", 2), ("sound", 3)])
def test_linear_modes_decay_at_the_navier_stokes_rates(mode, m):
    got, exact = _box_rate(64, m, mode)
    assert abs(got / exact - 1) < 5e-3, (got, exact)
    euler, _ = _box_rate(64, m, mode, transport=False)
    assert abs(euler) < 0.05 * exact        # the decay is the transport's


@pytest.mark.parametrize("mode", ["heat", "sound"])
def test_linear_modes_converge(mode):
    err = [abs(np.divide(*_box_rate(n, 2, mode)) - 1) for n in (32, 64, 128)]
    assert err[2] < err[1] < err[0]
    assert math.log2(err[0] / err[2]) / 2 > 1.5     # observed order


def test_box_refuses_bad_input():
    ok = np.ones(8)
    with pytest.raises(ValueError):
        _core.solver_box(ok, np.zeros(8), -ok, 1.0, gamma=G53, delta=0.0, t=[1.0])
    with pytest.raises(ValueError):
        _core.solver_box(ok, np.zeros(8), ok, 0.0, gamma=G53, delta=0.0, t=[1.0])
    with pytest.raises(ValueError):
        _core.solver_box(ok[:3], np.zeros(3), ok[:3], 1.0, gamma=G53, delta=0.0,
                         t=[1.0])


# --- convergence on the expansion ---------------------------------------------

def test_observed_order_of_the_kinetic_energy_at_half_the_bounds(c09):
    """With lambda = 1/2 the kinetic energy converges at second order."""
    ke = np.array([expwave.simulate(c09, _times(c09)[:1], cells=n, transport=NS,
                                    transport_limiter=0.5).kinetic[0]
                   for n in (100, 200, 400)])
    d = np.abs(np.diff(ke))
    assert math.log2(d[0] / d[1]) >= 1.8


def test_observed_order_of_the_kinetic_energy(c09):
    """At the default limiter too: the symmetric splitting of the transport
    step (driver.c) removes the first-order offset of half a transport step
    that the state carried when read after a whole one (docs/solver.md,
    section 12, "Order on the expansion")."""
    ke = np.array([expwave.simulate(c09, _times(c09)[:1], cells=n,
                                    transport=NS).kinetic[0]
                   for n in (100, 200, 400)])
    d = np.abs(np.diff(ke))
    assert math.log2(d[0] / d[1]) >= 1.8


def test_observed_order_of_the_one_pass_step_for_rough_spheres():
    """The locked gas's one-pass transport step (viscous.c, (V14): the
    coefficients extrapolated with the last step's rates) keeps second
    order for rough spheres too (beta = 1, tau = 100; measured 1.99, 2.00
    from 100 to 400 cells, 2.00 to 1600; docs/solver.md, section 12.8)."""
    c = expwave.coefficients(0.9, 1.0, 0.4)
    ke = np.array([expwave.simulate(c, [99.0 / c.delta], cells=n,
                                    transport=NS).kinetic[0]
                   for n in (100, 200, 400)])
    d = np.abs(np.diff(ke))
    assert math.log2(d[0] / d[1]) >= 1.8


def test_observed_order_of_the_relaxing_rotation():
    """navier-stokes/relaxing converges at second order for rough spheres
    at beta = 0.5 with the heat flux split by the theory's components
    ((V10), docs/solver.md section 13.3; measured 2.40 and 2.42 from 100 to
    400 cells at tau = 10 and 100).  With the equal halves of kappa before
    it was 0.5-0.7 (section 12.8, "Why not the relaxing rotation")."""
    c = expwave.coefficients(0.9, 0.5)
    ke = np.array([expwave.simulate(c, _times(c), cells=n, transport=NS,
                                    rotation="relaxing").kinetic
                   for n in (100, 200, 400)])
    d = np.abs(np.diff(ke, axis=0))
    assert np.all(np.log2(d[0] / d[1]) >= 1.8)
