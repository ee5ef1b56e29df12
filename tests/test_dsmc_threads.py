"""One replica on several threads: the same bits as on one.

Every pass of a step (move, sort, gathers, cells) splits fixed units of
work among the replica's threads, so the result must not depend on their
number (docs/dsmc.md, "Threads").  These runs cross the cases the split
meets: a vacuum on both sides (the sort's range moves with both fronts),
gravity on a wall, rough spheres, and a particle count that is not a
multiple of the move's blocks or of the threads.
"""
import numpy as np
import pytest

import expwave

QUANTITIES = ("u", "rho", "T_tr", "T_rot", "kinetic", "momentum", "dissipated", "wall_impulse")


def _same(a, b):
    for name in QUANTITIES:
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
    assert np.array_equal(a.collisions, b.collisions)


@pytest.mark.parametrize("case", [
    dict(e=0.9, bottom="vacuum", layer=20.0),
    dict(e=0.8, beta=0.5, gravity=0.5),
])
def test_thread_count_keeps_the_bits(case):
    kw = dict(case, t=[0.4, 1.2], seed=31, replicas=1, particles=24_577)
    ref = expwave.dsmc(**kw, threads=1)
    assert np.sum(ref.collisions) > 24_577        # the cells collided
    for k in (2, 5):
        _same(expwave.dsmc(**kw, threads=k), ref)
    other = expwave.dsmc(**{**kw, "seed": 32}, threads=2)
    assert not np.array_equal(other.u, ref.u)


def test_high_digit_sort_on_threads_keeps_the_bits():
    """From 262144 particles the sort goes high digit first and its
    buckets split among the threads: a few steps on 1 and 3 threads."""
    kw = dict(t=[0.02, 0.04], seed=5, replicas=1, particles=270_001)
    ref = expwave.dsmc(0.9, **kw, threads=1)
    assert np.sum(ref.collisions) > 10_000
    _same(expwave.dsmc(0.9, **kw, threads=3), ref)


def test_vibrating_floor_on_threads_keeps_the_bits():
    """The flights on a vibrating floor run on the threads too, their
    impulses and energies summed per block of particles in block order."""
    kw = dict(t=[0.5, 1.5], seed=8, replicas=1, particles=12_289, gravity=1.0,
              layer=2.0, bottom="plate", plate=(0.2, 0.5), wall_restitution=0.9)
    ref = expwave.dsmc(0.9, **kw, threads=1)
    assert ref.injected[-1] != 0.0 and ref.wall_impulse[-1] > 0.0
    for k in (2, 3):
        s = expwave.dsmc(0.9, **kw, threads=k)
        _same(s, ref)
        assert np.array_equal(s.injected, ref.injected)
