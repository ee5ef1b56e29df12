"""Gravity in the Enskog expansion: dsmc(..., solid_fraction=phi0,
gravity=g) (docs/dsmc.md, "The Enskog expansion", "Gravity").

The flights are the dilute code's parabolas and the Enskog collisions are
unchanged: a collision moves no particle and conserves the pair's momentum
and (at e = 1, smooth) kinetic energy, so kinetic_total + potential +
dissipated and the momentum balance d/dt int u dh = g L - F_wall hold to
rounding, as in the dilute gas; and a tiny phi0 is the dilute gravity run
within statistics.  The wall's excluded volume is not modelled.
"""
import numpy as np
import pytest

from expwave import dsmc
from helpers import assert_particle_floor_momentum

T = [0.0, 0.5, 1.0, 2.0, 4.0]


@pytest.fixture(scope="module")
def floor_run():
    return dsmc(1.0, t=T, layer=5.0, seed=4, threads=1, particles=2000, gravity=0.5,
                solid_fraction=0.2)


def test_energy_is_conserved_with_a_floor(floor_run):
    w = floor_run
    energy = w.kinetic_total + w.potential
    assert w.collisions.sum() > 1000
    assert w.wall_impulse[-1] > 0.0
    assert np.all(w.virial[1:] > 0.0)                       # the collisions are dense
    assert np.allclose(energy, energy[0], rtol=1e-12, atol=0)
    assert np.ptp(w.potential) > 0.01 * w.potential[0]      # a real exchange
    assert np.all(np.abs(w.dissipated) < 1e-12 * energy[0])


def test_momentum_balance_with_a_floor(floor_run):
    assert_particle_floor_momentum(floor_run)


def test_inelastic_rough_energy_balance_with_a_floor():
    w = dsmc(0.8, 0.5, t=[0.0, 1.0, 2.0], layer=3.0, seed=5, threads=1, particles=1200,
             gravity=1.0, solid_fraction=0.3)
    energy = w.kinetic_total + w.potential + w.dissipated
    assert w.dissipated[-1] > 0.0
    assert np.allclose(energy, energy[0], rtol=1e-12, atol=0)


def test_small_solid_fraction_is_the_dilute_gravity_run():
    """phi0 = 1e-4 (sigma 2e-4, g_0 1.0004) against the dilute code under
    gravity on a floor: KE and momentum within 4 combined standard errors."""
    kw = dict(t=[1.0, 2.0], layer=3.0, threads=1, particles=800, gravity=1.0, replicas=6)
    a = dsmc(0.9, seed=31, solid_fraction=1e-4, **kw)
    b = dsmc(0.9, seed=32, **kw)
    for name in ("kinetic", "momentum"):
        x, y = getattr(a, name), getattr(b, name)
        err = np.hypot(a.errors[name], b.errors[name])
        assert np.all(err > 0), name
        assert np.all(np.abs(x - y) < 4 * err), (name, x, y, err)
