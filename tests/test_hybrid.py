"""The particle-continuum hybrid (expwave.hybrid, csrc/hybrid/): conservation
across the interface, the limit of a vanishing particle layer, seeds, and bad
input.  The measurement against the particles is benchmarks/hybrid_table.py
(docs/hybrid.md)."""
import numpy as np
import pytest

import expwave
from expwave.dsmc import MEAN_FREE_PATH
from expwave.hybrid import SETTINGS

T = [2.0, 6.0]
FAST = dict(t=T, cells=100, replicas=2, seed=5)


@pytest.mark.parametrize("beta, transport, rotation", [
    (-1.0, "navier-stokes", "relaxing"), (0.5, "navier-stokes", "relaxing"),
    (0.5, "navier-stokes", "locked"), (-1.0, "navier-stokes", "locked")])
def test_interface_conserves_to_rounding(beta, transport, rotation):
    """(H6), (H7): the particles' energy and momentum change at the piston by
    exactly what the continuum's face 0 carries into cell 0 (with the
    relaxing rotation, the spins' energy into its e_rot)."""
    h = expwave.hybrid(0.9, beta, transport=transport, rotation=rotation, knudsen=0.2,
                       **FAST)
    assert h.budget < 1e-11
    assert h.particles == round(0.2 ** -1 * SETTINGS["lambda_h"] * SETTINGS["density"])
    assert h.collisions > 0


@pytest.mark.parametrize("beta", [-1.0, 0.5])
def test_total_momentum_is_the_solvers(beta):
    """The total momentum (particles + continuum) is the impulse of the
    undisturbed gas, as in the plain solver: exact across the interface."""
    c = expwave.coefficients(0.9, beta)
    s = expwave.simulate(c, t=T, transport="navier-stokes")
    h = expwave.hybrid(0.9, beta, knudsen=0.2, **FAST)
    np.testing.assert_allclose(h.momentum, s.momentum, rtol=1e-12)
    # (the replicas agree: their spread is rounding)
    assert np.all(h.momentum_err < 1e-12 * h.momentum)


@pytest.mark.parametrize("beta", [-1.0, 0.5])
def test_thin_particle_layer_is_the_solver(beta):
    """The largest threshold (h_I = 0.045, 90 particles) gives the plain
    Navier-Stokes solver's kinetic energy (relaxing rotation, graded mesh,
    default cells): measured 0.3 % (smooth) and 3.1 % (rough) apart at
    t = 2, 0.2 % and 1.6 % at t = 6 (seed 5), the particles' front against
    the solver's flux-limited edge (docs/hybrid.md); the continuum's own
    uniform 100-cell mesh alone is 5-7 % off."""
    c = expwave.coefficients(0.9, beta)
    s = expwave.simulate(c, t=T, transport="navier-stokes", rotation="relaxing")
    h = expwave.hybrid(0.9, beta, knudsen=SETTINGS["knudsen_max"], **FAST)
    assert h.particles == 90
    assert np.all(np.abs(h.kinetic / s.kinetic - 1) < [0.04, 0.02])


def test_seed_reproducible():
    a = expwave.hybrid(0.9, 0.5, knudsen=0.5, **FAST)
    b = expwave.hybrid(0.9, 0.5, knudsen=0.5, **FAST)
    c = expwave.hybrid(0.9, 0.5, knudsen=0.5, **dict(FAST, seed=6))
    np.testing.assert_array_equal(a.kinetic, b.kinetic)
    np.testing.assert_array_equal(a.u[-1], b.u[-1])
    assert not np.array_equal(a.kinetic, c.kinetic)


def test_profiles_and_units():
    h = expwave.hybrid(0.9, 0.5, knudsen=0.5, **FAST)
    assert SETTINGS["lambda_h"] == pytest.approx(MEAN_FREE_PATH, rel=1e-15)
    assert h.h_I == pytest.approx(SETTINGS["lambda_h"] / 0.5, rel=1e-15)
    for k in range(len(T)):
        hh = h.h[k]
        assert np.all(np.diff(hh) > 0)
        assert hh[h.nbins - 1] < h.h_I < hh[h.nbins]
        assert np.all(h.rho[k] > 0) and np.all(h.T_tr[k] > 0)
    np.testing.assert_allclose(h.h_m, h.momentum ** 2 / (2 * h.kinetic), rtol=0.05)


@pytest.mark.parametrize("kw, exc, word", [
    (dict(e=0.0), ValueError, "e"),
    (dict(e="a"), TypeError, "e"),
    (dict(beta=1.5), ValueError, "beta"),
    (dict(kappa=0.0), ValueError, "kappa"),
    (dict(knudsen=0.0), ValueError, "knudsen"),
    (dict(knudsen=[0.1, 0.2]), TypeError, "knudsen"),
    (dict(particles=-1.0), ValueError, "particles"),
    (dict(particles=1e6, knudsen=1e-3), ValueError, "particles"),
    (dict(cells=0), ValueError, "cells"),
    (dict(cells=400, t=1.0), ValueError, "first cell"),
    (dict(t=1e-4), ValueError, "cells"),
    (dict(cells=2.5), TypeError, "cells"),
    (dict(transport="stokes"), ValueError, "transport"),
    (dict(rotation="free"), ValueError, "rotation"),
    (dict(replicas=0), ValueError, "replicas"),
    (dict(t=None), TypeError, "t"),
    (dict(t=[2.0, 1.0]), ValueError, "t"),
    (dict(t=0.0), ValueError, "t"),
    (dict(e=0.5, beta=-0.9), ValueError, "closure"),
])
def test_bad_input(kw, exc, word):
    args = dict(e=0.9, beta=-1.0, t=1.0, replicas=1)
    args.update(kw)
    with pytest.raises(exc, match=word):
        expwave.hybrid(**args)


def _particles_row(e, beta):
    """(KE at tau = 10 and 100, h_m) of the particles in
    benchmarks/results/model_table.md (its own dsmc runs)."""
    import pathlib
    path = pathlib.Path(__file__).resolve().parents[1] / "benchmarks/results/model_table.md"
    for line in path.read_text().splitlines():
        f = [x.strip() for x in line.strip().strip("|").split("|")]
        if len(f) > 5 and f[0] == f"{e:g}" and f[1] == f"{beta:g}":
            ke = [float(x.split("±")[0]) for x in f[2].split(" / ")]
            return np.array(ke), float(f[3].split("±")[0])
    raise LookupError((e, beta))


@pytest.mark.verify
@pytest.mark.parametrize("e, beta", [(0.9, 0.5), (0.8, -1.0)])
def test_against_the_particles(e, beta):
    """Issue 23's goals where Navier-Stokes alone misses them: KE at tau = 10
    and 100 within 5 % (rough) or 2 % (smooth, Kn <= 0.1) of the particles
    and h_m within 5 %, at Kn_I = 0.05 (docs/hybrid.md, section 5: measured
    1.002 and 2.4 % at (0.9, 0.5), 1.017 and 1.9 % at e = 0.8, 8 replicas;
    about 13 and 12 s of CPU here)."""
    c = expwave.coefficients(e, beta)
    t = [9.0 / c.delta, 99.0 / c.delta]
    ke_p, hm_p = _particles_row(e, beta)
    h = expwave.hybrid(e, beta, t=t, knudsen=0.05, replicas=8, seed=20261222)
    tol = 0.05 if beta > -1 else 0.02
    assert np.all(np.abs(h.kinetic / ke_p - 1) < tol + 2 * h.kinetic_err / ke_p)
    assert abs(h.h_m[-1] / hm_p - 1) < 0.05
