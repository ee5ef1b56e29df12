"""simulate(rotation="relaxing"): the rotational energy as a field of its own
(docs/solver.md, "Relaxing rotation").

Reductions (the locked default bit for bit, smooth spheres, rotation_relax
-> inf toward locked), the energy budget to round-off, the homogeneous gas,
the vacuum front of the translational gas, the observed order, and
positivity.  The longer convergence studies are marked verify.
"""
import math

import numpy as np
import pytest

import expwave as ew

E, BETA, KAPPA = 0.9, 0.5, 0.4
C = ew.coefficients(E, BETA, KAPPA)


def _relax(t, cells, **kw):
    return ew.simulate(C, t, cells=cells, rotation="relaxing", **kw)


def _same(a, b):
    for name in ("kinetic", "momentum", "internal", "dissipated", "residual", "front",
                 "head"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    for name in ("rho", "u", "P", "X"):
        for x, y in zip(getattr(a, name), getattr(b, name)):
            assert np.array_equal(x, y), name


def test_defaults_are_the_c_defaults():
    import inspect
    from expwave import _core
    sig = inspect.signature(ew.simulate).parameters
    d = _core.SOLVER_DEFAULTS
    assert _core.SOLVER_ROTATIONS[sig["rotation"].default] == d["rotation"]
    assert sig["rotation"].default == "locked"
    assert sig["rotation_relax"].default == d["rotation_relax"] == 1.0


def test_locked_is_the_default_bit_for_bit():
    t = [0.5, 2.0]
    a = ew.simulate(C, t, cells=40)
    b = ew.simulate(C, t, cells=40, rotation="locked")
    _same(a, b)
    assert a.T_rot is None and a.rotational is None


def test_smooth_spheres_reduce_to_locked_bit_for_bit():
    c = ew.coefficients(E, -1.0, KAPPA)
    t = [0.5, 2.0]
    a = ew.simulate(c, t, cells=40)
    b = ew.simulate(c, t, cells=40, rotation="relaxing")
    _same(a, b)
    assert b.T_rot is None


def test_the_state_at_rest_is_that_of_the_locked_model():
    # the undisturbed gas: T_tr = 1/gamma, T_rot = theta_0 T_tr, P = 1,
    # cooling by Haff's law at the closure's delta (two_temperature_cooling)
    t = [0.3, 3.0]
    s = _relax(t, 40)
    tt = ew.two_temperature_cooling(E, BETA, KAPPA, t)
    for k in range(len(t)):
        Ttr, Trot, P = s.T_tr[k][-1], s.T_rot[k][-1], s.P[k][-1]
        assert Ttr == pytest.approx(float(tt.T_tr[k]), rel=1e-12)
        assert Trot == pytest.approx(float(tt.T_rot[k]), rel=1e-12)
        # P is gamma p of (8): gamma rho T_tr
        assert P == pytest.approx(C.gamma * s.rho[k][-1] * Ttr, rel=1e-13)
    assert s.info["rotation"]["theta0"] == pytest.approx(C.theta, rel=1e-14)


@pytest.mark.parametrize("kw", [{}, {"layer": 2.0}, {"layer": 3.0, "bottom": "vacuum"},
                                {"t0": 0.2}, {"rotation_relax": 0.05},
                                {"rotation_relax": 1e6},
                                {"layer": 2.0, "gravity": 0.5},
                                {"layer": 2.0, "gravity": 0.5, "initial": "isentropic"},
                                {"layer": 2.0, "gravity": 0.5, "bottom": "vacuum"}])
def test_energy_budget_to_round_off(kw):
    # (a wall layer in gravity collapses near t = 2.7: the dilute model's
    # inelastic collapse)
    t = [0.5, 1.0, 2.0] if "gravity" in kw else [0.5, 2.0, 6.0]
    s = _relax(t, 60, **kw)
    closed = s.residual - s.vacuum_fix - s.entropy_fix
    total = s.kinetic + s.internal + s.rotational + s.dissipated + np.abs(s.potential)
    # (a start from (13) at t0 > 0 is not on the budget of (8) either: the
    # offset is that of the start and stays constant)
    ref = closed[0] if kw.get("t0") else 0.0
    assert np.all(np.abs(closed - ref) <= 1e-12 * total), closed
    # energy is exchanged: the rotational energy is not theta_0 times the
    # translational one, but for an instant exchange
    assert np.all(s.rotational > 0)
    # (a free layer in gravity keeps the head bookkeeping of g = 0)
    assert np.all(s.dissipated > 0) or kw.get("bottom") == "vacuum"
    locked = np.allclose(s.rotational, C.theta * s.internal, rtol=1e-3)
    assert locked == (kw.get("rotation_relax", 1.0) > 1e3)


@pytest.mark.parametrize("kw", [{}, {"layer": 1.0}, {"layer": 2.0, "bottom": "vacuum"},
                                {"order": 1}, {"rotation_relax": 1e-3}])
def test_temperatures_positive_and_finite(kw):
    s = _relax([1.0, 30.0], 50, **kw)
    for k in range(2):
        for a in (s.T_tr[k], s.T_rot[k], s.P[k], s.rho[k]):
            assert np.all(np.isfinite(a)) and np.all(a > 0)


def test_momentum_is_that_of_the_boundary():
    # the momentum balance (8a) holds as for the locked model: -sum u dh is
    # the impulse of the undisturbed gas at the right end
    s = _relax([1.0, 10.0], 60)
    assert np.allclose(s.momentum, s.wall_impulse, rtol=1e-12)
    tau = 1.0 + C.delta * s.t
    assert np.allclose(s.momentum, (1.0 - 1.0 / tau) / (C.gamma * C.delta), rtol=1e-12)


def test_front_and_head_of_the_translational_gas():
    # the head moves at the frozen sound speed a_tr = sqrt((5/3) T_tr0),
    # T_tr0 = 1/gamma; the particle h = 0 never collides, so the exact front
    # is that of the translational gas, -2 a_tr/(5/3 - 1) = -3 a_tr.  The
    # scheme captures it (docs/solver.md, "Relaxing rotation": 0.983 and
    # 1.007 of that law at 50 and 100 cells, 1.027 at 400, against 0.59 of
    # the locked model's -2/(gamma - 1))
    a_tr = math.sqrt(5.0 / 3.0 / C.gamma)
    t = np.array([2.0])
    for n in (50, 100):
        s = _relax(t, n)
        assert abs(s.front[0] / (-3.0 * a_tr * t[0]) - 1.0) < 0.05, s.front
    # the numerical head (the last cell that moves) at most 6 % ahead of
    # the frozen head, which is a_tr = 1.126 times the locked one
    H = a_tr * np.log1p(C.delta * t[0]) / C.delta
    assert H <= s.head[0] <= 1.06 * H, (s.head, H)


def test_relax_to_infinity_approaches_instant_exchange():
    # at fixed cells KE(rotation_relax) converges like 1/rotation_relax
    # (0.86 decades per decade measured between 10 and 100).  Its limit is
    # the instant exchange: (8) with C_1 = 0, gamma_inf = 1 + 2/(3 (1 +
    # theta_0)) (the closure's gamma holds the lag C_1 of relax = 1),
    # here in the units of the closure's gamma: velocities k = sqrt(gamma_inf
    # / gamma) times theirs.  The scheme approaches it at first order (the
    # stiff limit of a frozen predictor; 0.56, 0.27, 0.13 % at 50, 100, 200)
    t = 2.0
    ke = {r: _relax([t], 100, rotation_relax=r).kinetic[0] for r in (10.0, 100.0, 1e6)}
    rate = math.log10(abs(ke[10.0] - ke[1e6]) / abs(ke[100.0] - ke[1e6]))
    assert rate > 0.7, (ke, rate)
    g_inf = 1.0 + (2.0 / 3.0) / (1.0 + C.theta)
    k = math.sqrt(g_inf / C.gamma)
    gap = [abs(_relax([t], n, rotation_relax=1e6).kinetic[0]
               / (k * k * ew.simulate(g_inf, C.delta / k, [k * t], cells=n).kinetic[0]) - 1.0)
           for n in (50, 200)]
    order = math.log2(gap[0] / gap[1]) / 2.0
    assert order > 0.8 and gap[1] < 3e-3, (gap, order)
    # and not the closure's locked model, whose gamma has the lag C_1
    lk = ew.simulate(C, [t], cells=200).kinetic[0]
    assert abs(_relax([t], 200, rotation_relax=1e6).kinetic[0] / lk - 1.0) > 10 * gap[1]


def test_observed_order_of_the_kinetic_energy():
    t = [2.0]
    ke = [_relax(t, n).kinetic[0] for n in (50, 100, 200)]
    p = math.log2(abs(ke[0] - ke[1]) / abs(ke[1] - ke[2]))
    assert p >= 1.8, (ke, p)


@pytest.mark.verify
def test_observed_order_at_tau_10_verify():
    t = [1.0, 10.0 / C.delta]
    ke = np.array([_relax(t, n).kinetic for n in (100, 200, 400, 800)])
    p = np.log2(np.abs(ke[:-2] - ke[1:-1]) / np.abs(ke[1:-1] - ke[2:]))
    assert np.all(p >= 1.8), p


def test_rtol_and_its_error_estimate():
    # the error model of rtol= works unchanged: the estimate meets the
    # tolerance and bounds the error against a fine run
    t = [1.0, 4.0]
    s = _relax(t, None, rtol=3e-3)
    fine = _relax(t, 400)
    assert s.kinetic_err is not None and s.info["rtol"]["rtol"] == 3e-3
    assert np.all(s.kinetic_err <= 3e-3 * s.kinetic)
    assert np.all(np.abs(s.kinetic - fine.kinetic) <= 2.0 * s.kinetic_err + 1e-6)
    assert s.T_rot is not None
