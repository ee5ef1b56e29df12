"""The solver in gravity (csrc/solver/gravity.c; docs/solver.md, "Gravity"):
exact properties of the scheme, each of which a wrong sign, a missing
source term or an unbalanced reconstruction would break.

- g = 0 is the run of before, bit for bit;
- without a floor the layer falls freely: the g = 0 run shifted by
  g t^2/2 and g t, to rounding;
- hydrostatic layers at delta = 0 stay at rest to rounding, for two
  temperature profiles;
- at delta = 0 kinetic + internal + potential energy is conserved to
  rounding (apart from the reported vacuum_fix and entropy_fix), and
  d/dt int u dh = g L - F_wall to rounding at any delta;
- the top of a uniform layer follows the free-fall front law until it
  falls back;
- the collapse and close packing are flagged; bad input is a ValueError.
"""
import math
import warnings

import numpy as np
import pytest

import expwave as ew
from expwave import _core
from helpers import assert_floor_energy_conserved

GAMMA = 5 / 3
U_ESC = 2 / (GAMMA - 1)


def test_zero_gravity_is_the_run_of_before_bit_for_bit():
    a = ew.simulate(GAMMA, 0.5, [1.0, 8.0], layer=4.0, cells=40)
    b = ew.simulate(GAMMA, 0.5, [1.0, 8.0], layer=4.0, cells=40, gravity=0.0,
                    initial="uniform")
    for k in range(2):
        for name in ("u", "rho", "P", "X"):
            assert np.array_equal(getattr(a, name)[k], getattr(b, name)[k])
    assert np.array_equal(a.kinetic, b.kinetic) and np.array_equal(a.residual, b.residual)
    assert np.all(b.potential == 0.0)
    # the top of a layer without gravity: the front law (X(0) = -U t)
    assert np.allclose(a.top, 4.0 - a.front, rtol=0, atol=1e-14)


@pytest.mark.parametrize("delta, order", [(0.0, 2), (0.5, 2), (0.5, 1)])
def test_free_fall_is_the_zero_gravity_run_shifted(delta, order):
    """A free layer (no floor) in gravity g equals the g = 0 layer, solved the
    same (directly, not by its symmetry), with x + g t^2/2 and u + g t: the
    same steps, fields to rounding (measured: X and u 1e-15 of their scale,
    rho and P 1e-13 relative at t = 20, where the tail is thin)."""
    t = np.array([0.5, 3.0, 12.0])
    g = 0.7
    free, _ = _core.solve(GAMMA, delta, t, cells=60, layer=5.0, order=order,
                          bottom=_core.SOLVER_BOTTOMS["vacuum"])
    sol = ew.simulate(GAMMA, delta, t, cells=60, layer=5.0, order=order,
                      bottom="vacuum", gravity=g)
    for k, f in enumerate(free):
        shift_x, shift_u = 0.5 * g * t[k] ** 2, g * t[k]
        scale_x = np.max(np.abs(f["X"])) + shift_x
        assert np.max(np.abs(sol.X[k] - (f["X"] + shift_x))) < 1e-13 * scale_x
        assert np.max(np.abs(sol.u[k] - (f["u"] + shift_u))) < 1e-13 * (U_ESC + shift_u)
        assert np.max(np.abs(sol.rho[k] / f["rho"] - 1)) < 1e-11
        assert np.max(np.abs(sol.P[k] / f["P"] - 1)) < 1e-11
        assert sol.steps_at[k] == f["steps"]
        assert math.isclose(sol.front[k], f["front"] + shift_x, rel_tol=1e-13,
                            abs_tol=1e-13)
        # the centre of mass (L/2 above the initial bottom, at rest in the
        # symmetric g = 0 layer) falls by g t^2/2
        assert math.isclose(sol.potential[k], g * 5.0 * (2.5 - shift_x), rel_tol=1e-12)


@pytest.mark.parametrize("initial", ["hydrostatic", "isentropic"])
@pytest.mark.parametrize("g", [0.1, 2.0])
def test_hydrostatic_layer_stays_at_rest(initial, g):
    """P = gamma g h with the isothermal (T = 1) and the isentropic (T -> 0
    at the top) temperature profiles: at delta = 0 the well-balanced scheme
    keeps u at rounding (measured: max |u| 1.5e-15 after 330 steps, g = 0.1)
    and the density unchanged."""
    t = [5.0, 40.0]
    s = ew.simulate(GAMMA, 0.0, t, layer=10.0, cells=64, gravity=g, initial=initial)
    P = GAMMA * g * s.h[0]
    assert np.allclose(s.P[0], P, rtol=1e-13, atol=0)
    for k in range(2):
        assert np.max(np.abs(s.u[k])) < 1e-12 * math.sqrt(GAMMA * g * 10.0)
        assert np.allclose(s.rho[k], s.rho[0], rtol=1e-12, atol=0)
    assert s.steps > 50
    assert math.isclose(s.top[1], s.top[0], rel_tol=1e-12)
    T = s.P[0] / s.rho[0]
    if initial == "hydrostatic":
        assert np.allclose(T, 1.0, rtol=1e-14)
    else:
        assert T[0] < 0.2 * T[-1] and np.all(np.diff(T) > 0)


def test_plain_reconstruction_would_not_balance():
    """The control: the same isothermal layer without the floor's hydrostatic
    reconstruction is not at rest (a free layer has no equilibrium), so the
    test above can fail."""
    s = ew.simulate(GAMMA, 0.0, [5.0], layer=10.0, cells=64, gravity=0.1,
                    bottom="vacuum")
    assert np.max(np.abs(s.u[0] - 0.1 * 5.0)) > 1e-3


def test_energy_conserved_at_zero_delta():
    """kinetic + internal + potential is constant to rounding once vacuum_fix
    and entropy_fix (the reported corrections) are added back; the potential
    itself changes by O(1)."""
    t = np.linspace(2.0, 40.0, 5)
    s = ew.simulate(GAMMA, 0.0, t, layer=10.0, cells=64, gravity=0.3)
    assert_floor_energy_conserved(s, 0.1)


@pytest.mark.parametrize("bottom", ["wall", "vacuum"])
def test_momentum_balance(bottom):
    """d/dt int u dh = g L - F_wall: -sum u dh = wall_impulse - g L t to
    rounding (the free layer: its two streams make momentum sum |u| dh, so
    the balance is checked on sum u dh from the fields)."""
    g, L = 0.2, 6.0
    t = np.array([1.0, 4.0, 8.0])      # (the wall layer collapses at t = 10.5)
    s = ew.simulate(GAMMA, 0.1, t, layer=L, cells=48, gravity=g, bottom=bottom)
    assert "collapse" not in s.info
    su = np.array([np.sum(u * dh) for u, dh in zip(s.u, s.dh)])
    assert np.allclose(su, g * L * t - s.wall_impulse, rtol=0, atol=1e-12 * g * L * t[-1])
    if bottom == "wall":
        assert np.allclose(s.momentum, -su, rtol=0, atol=1e-13 * g * L * t[-1])
        assert s.wall_impulse[-1] > 0.5 * g * L * t[-1]
    else:
        assert np.all(s.wall_impulse == 0.0)


def test_top_flies_freely_then_falls_back():
    """The top of a uniform layer released on a floor keeps the front law
    u = -U + g t while it leaves the gas: its height is L + U t - g t^2/2 to
    rounding, rises to L + U^2/(2 g) and comes down again (until, at
    t = 1.5 U/g here, it meets the gas below and the edge ends)."""
    g, L = 0.2, 10.0
    t_apex = U_ESC / g
    t = np.linspace(0.1 * t_apex, 1.4 * t_apex, 14)
    s = ew.simulate(GAMMA, 0.0, t, layer=L, cells=48, gravity=g)
    law = L + U_ESC * t - 0.5 * g * t ** 2
    early = t <= 1.4 * t_apex
    # (the first steps, before the fan covers cell 0, give the top its
    # vacuum Riemann speed from the hydrostatic face state: 6e-8 here)
    off = s.top[early] - law[early]
    assert np.all(np.abs(off) < 1e-6) and np.ptp(off) < 1e-12 * L
    k = int(np.argmax(s.top))
    assert abs(s.top[k] - (L + U_ESC ** 2 / (2 * g))) < 0.01 * U_ESC ** 2 / (2 * g)
    assert s.top[-1] < s.top[k] - 1.5
    # the centre of mass first falls (the bottom is compressed) and stays
    # below its initial height L/2 while the layer is in the air
    com = s.potential / (g * L)
    assert np.all(com < 0.6 * L)


def test_collapse_is_flagged_and_stops_the_run():
    """The dilute model's inelastic collapse at the floor (the density
    diverges in a finite time: t = 2.50-2.55 for L = 10, g = 1, e = 0.9,
    25-100 cells) ends the run; later outputs carry its state."""
    c = ew.coefficients(0.9)
    with pytest.warns(ew.DensityWarning, match="collapsed"):
        s = ew.simulate(c, [1.0, 4.0, 5.0], layer=10.0, cells=32, gravity=1.0)
    info = s.info["collapse"]
    assert 2.0 < info["t"] < 3.0 and info["outputs_after"] == 2
    assert s.rho_max[1] > _core.SOLVER_COLLAPSE_DENSITY
    assert np.array_equal(s.u[1], s.u[2]) and s.kinetic[1] == s.kinetic[2]


def test_close_packing_shows_in_rho_max_and_layers_are_dilute():
    """A collapsing dilute layer passes random close packing long before it
    stops: rho_max times a solid fraction of 0.3 reaches 0.64 by t = 2.  (The
    dense gas in gravity stops at close packing instead:
    tests/test_solver_dense_gravity.py.)"""
    c = ew.coefficients(0.9)
    s = ew.simulate(c, [0.5, 2.0], layer=10.0, cells=32, gravity=1.0)
    limit = _core.SOLID_FRACTION_MAX / 0.3
    assert s.rho_max[0] < limit <= s.rho_max[1]


@pytest.mark.parametrize("kw, match", [
    ({"gravity": -0.1}, "gravity"),
    ({"gravity": float("nan")}, "gravity"),
    ({"gravity": float("inf")}, "gravity"),
    ({"gravity": 2e6}, "gravity"),
    ({"initial": "hydrostatic"}, "initial"),
    ({"initial": "hydrostatic", "gravity": 0.1, "bottom": "vacuum"}, "floor"),
    ({"initial": "warm", "gravity": 0.1}, "initial"),
    ({"gravity": 0.1, "solid_fraction": 0.7}, "solid_fraction"),
])
def test_bad_gravity_input(kw, match):
    with pytest.raises(ValueError, match=match):
        ew.simulate(GAMMA, 0.0, [1.0], layer=2.0, cells=16, **kw)


def test_gravity_needs_a_layer():
    with pytest.raises(ValueError, match="finite layer"):
        ew.simulate(GAMMA, 0.0, [1.0], cells=16, gravity=0.5)
    with pytest.raises(TypeError, match="gravity"):
        ew.simulate(GAMMA, 0.0, [1.0], layer=2.0, cells=16, gravity="1")


def test_core_names_the_gravity_fields():
    t = np.array([1.0])
    assert _core.solver_check(GAMMA, 0.0, t, cells=16, layer=2.0, gravity=-1.0) == "gravity"
    assert _core.solver_check(GAMMA, 0.0, t, cells=16, gravity=1.0) == "gravity"
    assert _core.solver_check(GAMMA, 0.0, t, cells=16, layer=2.0, initial=1) == "initial"
    assert _core.solver_check(GAMMA, 0.0, t, cells=16, layer=2.0, gravity=1.0,
                              initial=len(ew.solver.INITIALS)) == "initial"
    assert _core.solver_check(GAMMA, 0.0, t, cells=16, layer=2.0, gravity=1.0,
                              initial=1) is None


def test_shell_heights_of_the_report():
    """expwave.report.gravity.shell_heights: the height above the floor of
    a mass shell h of a uniform layer starts at L - h and the shell falls."""
    from expwave.report.gravity import shell_heights
    s = ew.simulate(GAMMA, 0.0, [1e-3, 2.0], layer=10.0, cells=32, gravity=0.5)
    y = shell_heights(s, [2.0, 5.0, 8.0])
    assert np.allclose(y[0], [8.0, 5.0, 2.0], atol=1e-2)
    assert np.all(y[1] < y[0])
    assert np.all(s.top > y.max(axis=1))
