"""Gravity in the particle simulation: the exact checks (docs/dsmc.md,
"Gravity").

g points from the vacuum into the gas (+x).  Without a floor it only moves
the gas into a freely falling frame; with a specular floor and e = 1 every
particle's (1/2) v_x^2 + g (L - x) changes only in collisions, which
conserve the pair's energy, so kinetic_total + potential is constant; and
the momentum balance d/dt int u dh = g L - F_wall holds particle by
particle.  All three hold to rounding, not only within statistics.
"""
import numpy as np
import pytest

from expwave import _core, dsmc, load
from helpers import assert_particle_floor_momentum

T = np.array([0.0, 0.5, 1.0, 2.0])
G = 0.7


@pytest.fixture(scope="module")
def free_pair():
    kw = dict(t=T, layer=5.0, bottom="vacuum", seed=3, threads=1, particles=2000)
    return dsmc(1.0, **kw), dsmc(1.0, gravity=G, **kw)


@pytest.fixture(scope="module")
def floor_run():
    return dsmc(1.0, t=[0.0, 0.5, 1.0, 2.0, 4.0], layer=5.0, seed=4, threads=1,
                particles=2000, gravity=0.5)


def test_free_fall_is_the_run_without_gravity_shifted(free_pair):
    # the cells follow the sorted order and measure differences of positions
    # and velocities, which a uniform shift leaves alone: the same
    # collisions, so the profiles agree to rounding
    s0, s1 = free_pair
    assert np.array_equal(s0.collisions, s1.collisions)
    assert s1.collisions.sum() > 1000
    shift = 0.5 * G * T ** 2
    assert np.allclose(s1.X, s0.X + shift[:, None], rtol=0, atol=1e-11)
    assert np.allclose(s1.front, s0.front + shift, rtol=0, atol=1e-11)
    assert np.allclose(s1.u, s0.u + G * T[:, None], rtol=0, atol=1e-11)
    for name in ("rho", "T_tr", "P_xx", "T_rot"):
        assert np.allclose(getattr(s1, name), getattr(s0, name), rtol=1e-10, atol=1e-12,
                           equal_nan=True), name
    # the momentum toward the vacuum loses M g t
    mass = s0.params["column"]
    assert np.allclose(s1.momentum, s0.momentum - mass * G * T, rtol=0, atol=1e-9)


def test_free_fall_potential_is_relative_to_the_initial_bottom(free_pair):
    s0, s1 = free_pair
    mass = s1.params["column"]
    # sum w g (L - x) = g M (L - mean x), L = M; bins of equal mass
    assert np.array_equal(s0.potential, np.zeros(len(T)))
    assert s1.potential[0] == pytest.approx(G * mass * (mass - np.mean(s1.X[0])),
                                            rel=1e-12)
    assert np.all(np.diff(s1.potential) < 0)      # the gas falls


def test_energy_is_conserved_with_a_floor(floor_run):
    w = floor_run
    energy = w.kinetic_total + w.potential
    assert w.collisions.sum() > 1000
    assert w.wall_impulse[-1] > 0.0
    assert np.all(w.potential > 0.0)
    assert np.allclose(energy, energy[0], rtol=1e-12, atol=0)
    # the exchange is real: the potential changes by far more than rounding
    assert np.ptp(w.potential) > 0.01 * w.potential[0]
    assert np.all(np.abs(w.dissipated) < 1e-12 * energy[0])     # e = 1: rounding only


def test_momentum_balance_with_a_floor(floor_run):
    assert_particle_floor_momentum(floor_run)


def test_inelastic_energy_balance_with_a_floor():
    w = dsmc(0.8, t=[0.0, 1.0, 2.0], layer=3.0, seed=5, threads=1, particles=1200,
             gravity=1.0)
    energy = w.kinetic_total + w.potential + w.dissipated
    assert w.dissipated[-1] > 0.0
    assert np.allclose(energy, energy[0], rtol=1e-12, atol=0)


def test_gravity_zero_is_the_run_without_it():
    kw = dict(t=[0.5, 1.0], layer=3.0, seed=6, threads=1, particles=600)
    a, b = dsmc(0.9, **kw), dsmc(0.9, gravity=0.0, **kw)
    for name in ("rho", "u", "T_tr", "kinetic", "wall_impulse", "front"):
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
    assert np.array_equal(a.potential, np.zeros(2))
    assert b.params["gravity"] == 0.0


@pytest.mark.parametrize("g", [-1.0, np.nan, np.inf, 1e101])
def test_bad_gravity_is_a_value_error(g):
    with pytest.raises(ValueError, match="gravity"):
        dsmc(1.0, t=[0.1], layer=1.0, particles=200, gravity=g)


@pytest.mark.parametrize("g", ["1", None, [1.0]])
def test_gravity_of_another_type_is_a_type_error(g):
    with pytest.raises(TypeError, match="gravity"):
        dsmc(1.0, t=[0.1], layer=1.0, particles=200, gravity=g)


def test_gravity_in_the_box_is_refused():
    with pytest.raises(ValueError, match="gravity.*box"):
        dsmc(1.0, t=[0.1], layer=1.0, particles=200, bottom="box", gravity=1.0)


def test_the_limit_comes_from_the_core():
    lo, hi = _core.DSMC_LIMITS["gravity"]
    assert lo == 0.0 and hi > 1e6
    dsmc(1.0, t=[0.01], layer=1.0, particles=200, gravity=hi)     # accepted


def test_potential_saves_and_old_archives_load(floor_run, tmp_path):
    path = tmp_path / "run.npz"
    floor_run.save(path)
    back = load(path)
    assert np.array_equal(back.potential, floor_run.potential)
    assert back.params["gravity"] == floor_run.params["gravity"]
    # an archive written before gravity: no potential member
    with np.load(path, allow_pickle=False) as z:
        data = {k: z[k] for k in z.files if k not in ("potential", "err_potential")}
    old = tmp_path / "old.npz"
    np.savez(old, **data)
    back = load(old)
    assert np.array_equal(back.potential, np.zeros(len(floor_run.t)))
    assert np.array_equal(back.kinetic, floor_run.kinetic)
