"""The Sonine (cumulant) homogeneous cooling state of rough spheres.

Limits (smooth spheres, the elastic perfectly rough gas), the quasi-smooth
limit the theory's authors describe, the identities between the returned
numbers, bad input, and the particle simulation against the theory.
"""
import math
import warnings

import numpy as np
import pytest

import expwave
from expwave.dsmc import a2_sonine

CASES = [(0.9, 0.5, 0.4), (0.85, 0.0, 0.4), (0.7, 0.9, 0.4)]


@pytest.mark.parametrize("e", [0.3, 0.5, 0.7, 0.8, 0.9, 0.99, 1.0])
def test_smooth_limit_is_van_noije_ernst(e):
    s = expwave.rough_hcs(e, -1.0)
    assert s.a20 == pytest.approx(a2_sonine(e), rel=1e-12, abs=1e-15)
    assert s.theta == 0.0 and math.isnan(s.a02) and math.isnan(s.a11)
    # the cooling rate of the first Sonine approximation: (1 + 3 a_2/16)
    assert s.z == pytest.approx(s.z_maxwell * (1 + 3 * s.a20 / 16), rel=1e-12, abs=1e-300)
    assert s.z_maxwell == pytest.approx((1 - e * e) / 4, rel=1e-12, abs=1e-300)


@pytest.mark.parametrize("kappa", [0.1, 0.4, 2 / 3])
def test_elastic_perfectly_rough_is_maxwellian(kappa):
    s = expwave.rough_hcs(1.0, 1.0, kappa)
    assert s.theta == pytest.approx(1.0, abs=1e-12)
    for a in (s.a20, s.a02, s.a11):
        assert abs(a) < 1e-12
    assert abs(s.z) < 1e-14 and math.isnan(s.zeta_ratio) and s.valid


def test_maxwellian_part_is_the_closure():
    for e, beta, kappa in CASES + [(0.6, 0.3, 0.2), (0.95, -0.5, 0.6)]:
        s = expwave.rough_hcs(e, beta, kappa)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", expwave.ClosureWarning)
            c = expwave.coefficients(e, beta, kappa)
        assert s.theta_maxwell == c.theta
        # the closure's delta is (8d) of its z: delta'/delta is the ratio of z's
        # at equal total energy, T_tr = 2E/(3(1 + theta))
        assert s.zeta_ratio == pytest.approx(
            s.z / s.z_maxwell * math.sqrt((1 + s.theta_maxwell) / (1 + s.theta)), rel=1e-14)


def test_quasi_smooth_limit_is_singular():
    # beta -> -1+: a20 tends to a limit of its own, not the smooth a_2 (the
    # cooling state is unsteady in the spins' share; Santos, Kremer & dos
    # Santos 2011), while the Maxwellian and Sonine theta both grow without bound
    a = [expwave.rough_hcs(0.9, b).a20 for b in (-0.999, -0.9999, -0.99999)]
    assert abs(a[2] - a[1]) < 0.1 * abs(a[1] - a[0]) + 1e-6
    assert abs(a[2] - a2_sonine(0.9)) > 0.01
    s = expwave.rough_hcs(0.9, -0.9999)
    assert s.theta > 1e6 and s.theta == pytest.approx(s.theta_maxwell, rel=0.01)


def test_sonine_theta_stays_near_the_maxwellian():
    # "the Maxwellian approximation for the temperature ratio does not deviate
    # much from the Sonine prediction" (Santos, Kremer & dos Santos 2011)
    # much (a few per cent) where the linearisation holds; the cumulant a02
    # grows with inelasticity and smoothness ("especially ... for medium and
    # small roughness"), past the validity bound at e <= 0.7, beta = 0
    e, b = np.meshgrid(np.linspace(0.6, 1.0, 9), np.linspace(0.0, 1.0, 11))
    with pytest.warns(expwave.ClosureWarning):
        s = expwave.rough_hcs(e, b)
    assert 80 <= np.count_nonzero(s.valid) < s.valid.size
    # rows: beta; columns: e
    assert not s.valid[0, 0] and s.a02[0, 0] > max(s.a02[0, -1], s.a02[-1, 0])
    assert np.max(np.abs(s.theta / s.theta_maxwell - 1)[s.valid]) < 0.06


def test_the_three_cases():
    # the values the docs quote (docs/closure.md, docs/dsmc.md); the cases'
    # signs: a02 > 0 and theta below theta_0 where beta <= 0.5
    got = [expwave.rough_hcs(*c) for c in CASES]
    assert all(s.valid for s in got)
    assert got[0].theta < got[0].theta_maxwell and got[1].theta < got[1].theta_maxwell
    assert got[2].theta > got[2].theta_maxwell
    assert got[0].zeta_ratio > 1 and got[1].zeta_ratio > got[0].zeta_ratio
    assert got[1].a02 > got[0].a02 > got[2].a02 > 0


def test_broadcast_and_scalars():
    s = expwave.rough_hcs([0.8, 0.9], [[0.5], [-1.0]], 0.4)
    assert s.theta.shape == (2, 2) and s.valid.dtype == bool
    one = expwave.rough_hcs(0.9, 0.5, 0.4)
    assert isinstance(one.theta, float) and isinstance(one.valid, bool)
    assert s.theta[0, 1] == one.theta
    assert set(one.as_dict()) >= {"theta", "a20", "a02", "a11", "zeta_ratio"}


def test_invalid_state_warns():
    with pytest.warns(expwave.ClosureWarning, match="cumulant"):
        s = expwave.rough_hcs(0.5, -0.6)
    assert not s.valid and max(abs(s.a02), abs(s.a11)) > expwave.ROUGH_HCS_CUMULANT_MAX


@pytest.mark.parametrize("kw, name", [
    (dict(e=0.0, beta=0.5), "e"), (dict(e=1.1, beta=0.5), "e"),
    (dict(e=math.nan, beta=0.5), "e"), (dict(e=0.9, beta=-1.5), "beta"),
    (dict(e=0.9, beta=math.inf), "beta"), (dict(e=0.9, beta=0.5, kappa=0.0), "kappa"),
    (dict(e=0.9, beta=0.5, kappa=0.7), "kappa")])
def test_bad_values(kw, name):
    with pytest.raises(ValueError, match=name):
        expwave.rough_hcs(**kw)


@pytest.mark.parametrize("bad", ["0.9", None, 1j])
def test_bad_types(bad):
    with pytest.raises(TypeError, match="e"):
        expwave.rough_hcs(bad, 0.5)


def test_shapes_that_do_not_broadcast():
    with pytest.raises(ValueError, match="broadcast"):
        expwave.rough_hcs([0.8, 0.9], [0.1, 0.2, 0.3])


def _stationary_theta(e, beta, kappa, particles, replicas, seed):
    h = expwave.dsmc_homogeneous(e, beta, kappa, t=np.arange(0.0, 20.001, 0.5),
                                 particles=particles, replicas=replicas, seed=seed)
    sel = h.t >= 8
    r = (h.samples["T_rot"][:, sel] / h.samples["T_tr"][:, sel]).mean(axis=1)
    return r.mean(), r.std(ddof=1) / math.sqrt(len(r))


def test_particles_side_with_sonine_at_e085_beta0():
    # where the Sonine and Maxwellian theta differ most of the three cases
    # (4.4 %): the particles' stationary ratio lies much nearer the Sonine one
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", expwave.ClosureWarning)
        th, err = _stationary_theta(0.85, 0.0, 0.4, 20000, 6, 7)
    s = expwave.rough_hcs(0.85, 0.0, 0.4)
    assert err < 0.003
    assert abs(th - s.theta) < 0.3 * abs(th - s.theta_maxwell)


@pytest.mark.verify
@pytest.mark.parametrize("case", CASES)
def test_particles_against_sonine(case):
    # 16 replicas of 1e5 (docs/dsmc.md, "Against the Sonine theory": the
    # error of T_rot/T_tr is about 0.07 %, of delta'/delta 0.05 %).  Where the
    # Sonine and Maxwellian states differ by more than 1 %, the theory
    # accounts for at least 65 % of the particles' departure from the
    # Maxwellian in both numbers; at (0.7, 0.9) it agrees within 0.2 %; its
    # a20 is the particles' within 0.0015 everywhere
    e, beta, kappa = case
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", expwave.ClosureWarning)
        h = expwave.dsmc_homogeneous(e, beta, kappa, t=np.arange(0.0, 20.001, 0.5),
                                     particles=100000, replicas=16, seed=41)
    sel = h.t >= 8
    theta = (h.samples["T_rot"][:, sel] / h.samples["T_tr"][:, sel]).mean(axis=1).mean()
    a20 = h.samples["a2"][:, sel].mean()
    d = h.cooling_rate(t_min=8)[0] / h.params["delta"]
    s = expwave.rough_hcs(*case)
    assert abs(a20 - s.a20) < 0.0015
    if abs(s.theta / s.theta_maxwell - 1) > 0.01:
        assert abs(theta - s.theta) < 0.35 * abs(theta - s.theta_maxwell)
        assert abs(d - s.zeta_ratio) < 0.35 * abs(d - 1)
    else:
        assert abs(theta / s.theta - 1) < 0.002 and abs(d - s.zeta_ratio) < 0.002
