"""The rough-sphere particle gas against the exact Maxwellian rates.

From a Maxwellian start (translational temperature T, rotational theta T)
the initial rates of the homogeneous box are exactly those of the closure
(docs/closure.md, section 2, and docs/dsmc.md, "The exact check"):

    dT_tr/dt  = G T^(3/2) (-A + B theta),
    dT_rot/dt = G T^(3/2) ( B - C theta),    G = (16/3) sqrt(pi) at density 1.

The rates are measured as the linear coefficient of a quartic fit of
T(t) - T(0) over 0 <= t <= 0.2 (about one collision per particle) in each
replica; the spread over replicas gives the standard error, and the
tolerance is 4 of them.  A quadratic fit over the same span is biased by
1-2 % (the third-order term), which is why the fit is quartic.

Errors are relative to A (the translational rate of the start at theta = 0,
the scale of both rates).  The fast tests (16 replicas of 2e5 particles,
about 11 s of CPU each) have a standard error near 0.4 %, so their
tolerance is near 1.5-2 % (the standard error is asserted below 0.6 %); the
``verify`` ones (256 replicas) 0.1-0.2 % (largest at theta = 2), so a
tolerance of 0.4-0.8 % (asserted below 0.3 %).  A 0.1 % tolerance would take
16-64 times the verify run.
"""
import math

import numpy as np
import pytest

import expwave
from helpers import closure_abc    # the tests' transcription of A, B, C

G = 16.0 / 3.0 * math.sqrt(math.pi)
CASES = [(0.9, 0.5, 0.4), (0.85, 0.0, 0.4), (0.7, 0.9, 0.4)]


def initial_rates(e, beta, kappa, theta, particles, replicas, seed, dt_factor=None):
    """Per-replica dT_tr/dt and dT_rot/dt at t = 0, in units of G T^(3/2)."""
    t = np.linspace(0.0, 0.2, 21)
    r = expwave.dsmc_homogeneous(e, beta, kappa, t=t, particles=particles,
                                 replicas=replicas, theta0=theta, seed=seed,
                                 dt_factor=dt_factor)
    T_tr, T_rot = np.array(r.samples["T_tr"]), np.array(r.samples["T_rot"])
    scale = G * T_tr[:, :1] ** 1.5
    out = []
    for y in ((T_tr - T_tr[:, :1]) / scale, (T_rot - T_rot[:, :1]) / scale):
        out.append(np.array([np.polyfit(t, row, 4)[3] for row in y]))
    return out


def check_rates(e, beta, kappa, theta, particles, replicas, seed, max_sem, dt_factor=None):
    A, B, C = closure_abc(e, beta, kappa)
    exact = (-A + B * theta, B - C * theta)
    # the scale of both rates: the translational loss of the start at theta = 0
    for name, rates, x in zip(("T_tr", "T_rot"),
                              initial_rates(e, beta, kappa, theta, particles, replicas,
                                            seed, dt_factor), exact):
        sem = rates.std(ddof=1) / math.sqrt(len(rates))
        assert sem < max_sem * A, (name, sem / A)
        assert abs(rates.mean() - x) < 4.0 * sem, (
            f"{name} rate at (e, beta, kappa, theta) = ({e}, {beta}, {kappa}, {theta}): "
            f"{rates.mean():.5f} +- {sem:.5f}, exact {x:.5f}")


@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
@pytest.mark.parametrize("e,beta,kappa", CASES)
def test_closure_transcription_matches_core(e, beta, kappa):
    # theta_0 from the core's closure is the positive root of
    # B theta^2 - (A - C) theta - B = 0 with the A, B, C used here
    A, B, C = closure_abc(e, beta, kappa)
    th = float(expwave.coefficients(e, beta, kappa).theta)
    assert B * th * th - (A - C) * th - B == pytest.approx(0.0, abs=1e-14)
    assert th > 0.0


@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
@pytest.mark.parametrize("theta", [0.0, 1.0])
def test_initial_rates_exact(theta):
    check_rates(0.9, 0.5, 0.4, theta, particles=200_000, replicas=16, seed=11,
                max_sem=0.006)


@pytest.mark.verify
@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
def test_initial_rates_step_independent():
    # in the one-cell box the step only sets how often g_max is renewed:
    # dt_factor 1 gives the exact rates too
    check_rates(0.85, 0.0, 0.4, 0.0, particles=200_000, replicas=64, seed=12,
                max_sem=0.0025, dt_factor=1.0)


@pytest.mark.verify
@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
@pytest.mark.parametrize("e,beta,kappa", CASES)
@pytest.mark.parametrize("theta", [0.0, None, 1.0, 2.0])
def test_initial_rates_exact_verify(e, beta, kappa, theta):
    if theta is None:
        theta = float(expwave.coefficients(e, beta, kappa).theta)
    check_rates(e, beta, kappa, theta, particles=200_000, replicas=256, seed=21,
                max_sem=0.003)
