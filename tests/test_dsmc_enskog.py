"""The Enskog box: dsmc_homogeneous(..., solid_fraction=phi).

In a uniform state the Enskog collision operator is g_0(phi) times the
Boltzmann one, so the homogeneous cooling state of the dense box is the
dilute one with time running g_0 times faster, and the collisional
(virial) pressure gives the Enskog equation of state
Z = 1 + 2 (1 + e) phi g_0 for any roughness (docs/dsmc.md, "The dense
box").  The dilute and the dense runs use independent seeds: the
comparisons are statistical, not the identity of one rescaled run.
"""
import math

import numpy as np
import pytest

import expwave
from expwave import _core
from expwave.dsmc import a2_sonine

PHIS = (0.05, 0.1, 0.2, 0.3)
E = 0.9
PARTICLES = 10_000
REPLICAS = 8
T_END = 10.0        # dilute time units; a dense run ends at T_END / g_0
T_MIN = 2.0         # after the relaxation of a_2


def _run(phi, seed, beta=-1.0, t_end=T_END, outputs=11, replicas=REPLICAS):
    g0 = 1.0 if not phi else float(expwave.g0(phi))
    t = np.linspace(0.0, t_end / g0, outputs)
    return expwave.dsmc_homogeneous(E, beta, t=t, particles=PARTICLES, seed=seed,
                                    replicas=replicas, solid_fraction=phi)


def _eos_Z(phi, beta=-1.0):
    c = expwave.coefficients(E, beta)
    return float(expwave.dense_eos(phi, 1.0, E, c.gamma).P)


@pytest.fixture(scope="module")
def boxes():
    """The dilute box and the Enskog boxes of PHIS, each with its own seed."""
    runs = {0.0: _run(None, seed=100)}
    for k, phi in enumerate(PHIS):
        runs[phi] = _run(phi, seed=101 + k)
    return runs


@pytest.mark.parametrize("phi", PHIS)
def test_cooling_rate_is_g0_times_the_dilute_one(boxes, phi):
    r0, e0 = boxes[0.0].cooling_rate(T_MIN)
    g0 = float(expwave.g0(phi))
    r, e = boxes[phi].cooling_rate(T_MIN / g0)
    ratio = r / r0
    err = math.hypot(e / r, e0 / r0)        # relative
    assert err < 0.003, err                 # the 1 % below is resolved
    assert abs(ratio / g0 - 1.0) < 0.01, (ratio, g0, err)
    assert boxes[phi].params["g0"] == g0 and boxes[phi].params["solid_fraction"] == phi


@pytest.mark.parametrize("phi", PHIS)
def test_virial_pressure_is_the_enskog_equation_of_state_smooth(boxes, phi):
    Z, err = boxes[phi].compressibility(T_MIN / float(expwave.g0(phi)))
    assert err < 0.002 * Z
    assert Z == pytest.approx(_eos_Z(phi), rel=0.01)
    # every interval, and the pressure is Z times the kinetic one
    h = boxes[phi]
    assert np.all(np.abs(h.Z[1:] / _eos_Z(phi) - 1.0) < 0.01), h.Z
    kin = h.samples["kinetic_impulse"][:, 1:] / np.diff(h.t)
    P = h.params["gamma"] * kin * h.samples["Z"][:, 1:]
    np.testing.assert_allclose(h.samples["pressure"][:, 1:], P, rtol=1e-12)


@pytest.mark.parametrize("phi", (0.1, 0.3))
def test_virial_pressure_is_the_enskog_equation_of_state_rough(phi):
    h = _run(phi, seed=200 + int(100 * phi), beta=0.5, t_end=4.0, outputs=5)
    Z, err = h.compressibility()
    assert err < 0.002 * Z
    assert Z == pytest.approx(_eos_Z(phi, 0.5), rel=0.01)
    assert _eos_Z(phi, 0.5) == _eos_Z(phi)      # Z does not depend on roughness


def test_loss_is_g0_times_the_maxwellian_one(boxes):
    """The sink of the dense gas is g_0 times the dilute one (D6): the loss
    ratio against the g_0-scaled Maxwellian loss is that of the dilute box,
    1 + 3 a_2/16 (a_2 = -0.0146 at e = 0.9)."""
    ref = np.nanmean(boxes[0.0].samples["loss_ratio"][:, 3:])
    for phi in PHIS:
        ratio = np.nanmean(boxes[phi].samples["loss_ratio"][:, 3:])
        assert ratio == pytest.approx(ref, abs=0.004), (phi, ratio, ref)
    assert ref == pytest.approx(1 + 3 * a2_sonine(E) / 16, abs=0.004)


def test_zero_and_none_are_the_dilute_box_bit_for_bit():
    kw = dict(t=[0.0, 0.5, 1.0], particles=500, seed=7, replicas=2)
    base = expwave.dsmc_homogeneous(E, 0.5, **kw)
    for phi in (None, 0, 0.0):
        h = expwave.dsmc_homogeneous(E, 0.5, solid_fraction=phi, **kw)
        for k in ("T_tr", "T_rot", "a2", "loss_ratio", "kinetic_impulse"):
            np.testing.assert_array_equal(h.samples[k], base.samples[k])
        assert np.all(h.samples["virial_impulse"] == 0.0)
        np.testing.assert_array_equal(h.Z[1:], 1.0)
        assert h.params["solid_fraction"] == 0.0 and h.params["g0"] == 1.0


def test_small_solid_fraction_approaches_the_dilute_box(boxes):
    phi = 1e-4
    h = _run(phi, seed=300)
    r0, e0 = boxes[0.0].cooling_rate(T_MIN)
    r, e = h.cooling_rate(T_MIN)
    assert abs(r - r0) < 4 * math.hypot(e, e0) + 1e-3 * r0
    Z, _ = h.compressibility(T_MIN)
    # Z - 1 = 3.8e-4 is resolved to 1 % of itself: the virial is exact per collision
    assert Z - 1.0 == pytest.approx(_eos_Z(phi) - 1.0, rel=0.01)


@pytest.mark.parametrize("bad", [-0.1, -1e-300, _core.DSMC_LIMITS["solid_fraction"][1], 0.7,
                                 math.nan, math.inf, -math.inf])
def test_bad_solid_fraction_names_the_range(bad):
    lo, hi = _core.DSMC_LIMITS["solid_fraction"]
    assert (lo, hi) == (0.0, expwave.SOLID_FRACTION_MAX)
    with pytest.raises(ValueError, match=rf"solid_fraction must be finite and in \[0, {hi:g}\)"):
        expwave.dsmc_homogeneous(E, t=[0.5], particles=100, solid_fraction=bad)


@pytest.mark.parametrize("bad", ["0.1", [0.1], 0.1j])
def test_solid_fraction_of_the_wrong_type(bad):
    with pytest.raises((TypeError, ValueError), match="solid_fraction"):
        expwave.dsmc_homogeneous(E, t=[0.5], particles=100, solid_fraction=bad)


# ------------------------------------------------------------ long version
@pytest.mark.verify
@pytest.mark.parametrize("beta", (-1.0, 0.5))
def test_verify_enskog_box(beta):
    """The table of docs/dsmc.md, "The dense box": 1e5 particles, 8
    replicas per point; rate ratio and Z within 0.3 %."""
    d = expwave.dsmc_homogeneous(E, beta, t=np.linspace(0.0, T_END, 21), particles=100_000,
                                 seed=400, replicas=8)
    r0, e0 = d.cooling_rate(T_MIN)
    for k, phi in enumerate((0.05, 0.1, 0.2, 0.3, 0.4)):
        g0 = float(expwave.g0(phi))
        h = expwave.dsmc_homogeneous(E, beta, t=np.linspace(0.0, T_END / g0, 21),
                                     particles=100_000, seed=401 + k, replicas=8,
                                     solid_fraction=phi)
        r, e = h.cooling_rate(T_MIN / g0)
        Z, _ = h.compressibility(T_MIN / g0)
        assert abs(r / r0 / g0 - 1) < 0.003 + 4 * math.hypot(e / r, e0 / r0)
        assert abs(Z / _eos_Z(phi, beta) - 1) < 0.003
