"""Event-driven molecular dynamics of hard spheres (expwave.md_homogeneous).

Checks against theory that could fail: energy conservation and no overlap
at e = 1, the equation of state of Carnahan & Starling, the Haff cooling
rate of Enskog theory, the closure's stationary T_rot / T_tr, the TC model,
and the validation of every argument.  The whole file is a few seconds of
CPU per test.
"""
import math

import numpy as np
import pytest

import expwave
from expwave import _core

N = 1000


def _cs(phi):
    """Carnahan-Starling compressibility Z = P / (n T) of hard spheres."""
    return (1 + phi + phi ** 2 - phi ** 3) / (1 - phi) ** 3


def _g0(phi):
    """Carnahan-Starling pair correlation at contact."""
    return (1 - phi / 2) / (1 - phi) ** 3


@pytest.mark.parametrize("beta", [-1.0, 1.0])
def test_energy_conserved_and_no_overlap(beta):
    # e = 1 and beta = -1 (smooth) or +1 (perfectly rough) conserve energy
    r = expwave.md_homogeneous(1.0, beta, t=np.linspace(2.4, 24, 10), solid_fraction=0.3,
                               particles=N, seed=11, check_overlap=True)
    assert r.collisions[-1] >= 100000
    drift = np.max(np.abs(r.energy - r.energy[0])) / r.energy[0]
    assert drift < 1e-12
    assert np.all(r.min_distance > 1 - 1e-10)
    assert np.all(r.elastic == 0)
    # temperature constant, and rough spheres keep T_rot = T_tr on average
    assert np.allclose(r.T_tr + (r.T_rot if beta > -1 else 0),
                       r.T_tr[0] + (r.T_rot[0] if beta > -1 else 0), rtol=1e-12)


@pytest.mark.parametrize("phi, t_end", [(0.1, 60.0), (0.3, 20.0), (0.4, 10.0)])
def test_pressure_carnahan_starling(phi, t_end):
    # 30 blocks of ~3000 collisions each; CS itself is within 0.1 % of the
    # hard-sphere fluid up to phi = 0.4 and the finite-N effect is O(1/N)
    r = expwave.md_homogeneous(1.0, t=np.linspace(t_end / 30, t_end, 30),
                               solid_fraction=phi, particles=N, seed=5)
    z = _cs(phi)
    assert r.Z_sem < 0.01 * z
    tol = 4 * r.Z_sem + 2e-3 * z
    assert abs(r.Z_mean - z) < tol, (r.Z_mean, r.Z_sem, z)
    n = r.density
    assert r.pressure_mean == pytest.approx(n * r.Z_mean, rel=1e-12)


def test_maxwellian_at_equilibrium():
    r = expwave.md_homogeneous(1.0, t=np.linspace(1, 20, 20), solid_fraction=0.2,
                               particles=2000, seed=2)
    # a_2 of N Maxwellian velocities scatters by sqrt(8/(15 N)) = 0.016
    sd = math.sqrt(8 / (15 * 2000))
    assert abs(np.mean(r.a2)) < 4 * sd / math.sqrt(5)
    assert np.all(np.abs(r.a2) < 5 * sd)


@pytest.mark.parametrize("phi, t_end, n", [(0.1, 10.0, 4000), (0.01, 100.0, 4000)])
def test_haff_cooling_rate(phi, t_end, n):
    # Enskog: dT/dt = -(4 sqrt(pi)/3)(1 - e^2) n g0 T^(3/2) (1 + 3 a2/16)
    # with the Sonine coefficient of the cooling state (van Noije & Ernst
    # 1998), a2 = 16 (1 - e)(1 - 2 e^2) / (81 - 17 e + 30 e^2 (1 - e));
    # then T^(-1/2) grows linearly at half that rate.  The boxes (L = 28
    # and 59) are far below the clustering length at e = 0.9; the measured
    # ratio scatters by about 0.5 % between seeds (docs/md.md).
    e = 0.9
    t = np.linspace(t_end / 20, t_end, 20)
    r = expwave.md_homogeneous(e, t=t, solid_fraction=phi, particles=n, seed=7)
    a2 = 16 * (1 - e) * (1 - 2 * e * e) / (81 - 17 * e + 30 * e * e * (1 - e))
    dens = 6 * phi / math.pi
    theory = (2 * math.sqrt(math.pi) / 3) * (1 - e * e) * dens * _g0(phi) * (1 + 3 * a2 / 16)
    slope = np.polyfit(np.r_[0.0, r.t], np.r_[1.0, r.T_tr ** -0.5], 1)[0]
    assert r.T_tr[-1] < 0.6
    assert slope / theory == pytest.approx(1.0, abs=0.02)


def test_rough_spheres_stationary_ratio():
    # The closure's theta_0 assumes Maxwellian velocities and spins; the
    # cooling state of the molecular dynamics settles 3-4 % below it at
    # e = 0.8, beta = 0.5 (docs/md.md), and single outputs scatter by 2 %.
    e, beta = 0.8, 0.5
    theta = float(expwave.coefficients(e, beta).theta)
    kw = dict(solid_fraction=0.05, particles=2000, seed=3)
    at = expwave.md_homogeneous(e, beta, t=np.linspace(2, 80, 40), **kw)
    ratio = at.T_rot / at.T_tr
    assert np.mean(ratio[10:]) == pytest.approx(theta, rel=0.06)
    # from below and from above the ratio moves toward theta_0
    t = np.linspace(2, 40, 20)
    lo = expwave.md_homogeneous(e, beta, t=t, theta0=0.0, **kw)
    hi = expwave.md_homogeneous(e, beta, t=t, theta0=2 * theta, **kw)
    r_lo, r_hi = lo.T_rot[-1] / lo.T_tr[-1], hi.T_rot[-1] / hi.T_tr[-1]
    assert r_lo < theta * 1.03 and r_hi > theta * 0.9
    assert r_hi - r_lo < 0.15 * 2 * theta


def test_tc_model_changes_nothing_small_and_everything_large():
    kw = dict(t=np.linspace(1, 10, 10), solid_fraction=0.1, particles=N, seed=9)
    off = expwave.md_homogeneous(0.9, **kw)
    small = expwave.md_homogeneous(0.9, t_c=1e-4, **kw)
    big = expwave.md_homogeneous(0.9, t_c=1e3, **kw)
    assert off.elastic[-1] == 0
    # a few in 7000 (0 to 8 over seeds 1, 2, 3, 9)
    assert small.elastic[-1] < 2e-3 * small.collisions[-1]
    # one elastic collision makes a different realization: T_tr(10) of
    # two realizations of N = 1000 differ by 1-2 %
    assert small.T_tr[-1] == pytest.approx(off.T_tr[-1], rel=0.04)
    assert big.elastic[-1] > 0.9 * big.collisions[-1]
    assert big.T_tr[-1] > 0.9


def test_reproducible_and_params():
    kw = dict(t=[1.0, 2.0], solid_fraction=0.2, particles=200, seed=4)
    a, b = expwave.md_homogeneous(0.7, 0.3, **kw), expwave.md_homogeneous(0.7, 0.3, **kw)
    assert np.array_equal(a.T_tr, b.T_tr) and np.array_equal(a.T_rot, b.T_rot)
    assert a.params["seed"] == 4 and a.params["particles"] == 200
    c = expwave.md_homogeneous(0.7, 0.3, t=[1.0, 2.0], solid_fraction=0.2, particles=200)
    assert isinstance(c.params["seed"], int)


def test_settings_from_core():
    from expwave.md import DEFAULT_PARTICLES, DEFAULT_WIDTH
    assert DEFAULT_PARTICLES == _core.MD_DEFAULTS["particles"]
    assert DEFAULT_WIDTH == _core.MD_DEFAULTS["width"]
    lo, hi = _core.MD_LIMITS["particles"]
    assert 0 < lo < hi
    assert _core.md_bytes(100000, 0.3) < 200 * 100000


@pytest.mark.parametrize("kw, exc, word", [
    (dict(e=0.0), ValueError, "e must"),
    (dict(e=1.5), ValueError, "e must"),
    (dict(beta=1.5), ValueError, "beta"),
    (dict(kappa=0.9), ValueError, "kappa"),
    (dict(solid_fraction=0.6), ValueError, "solid_fraction"),
    (dict(solid_fraction=0.0), ValueError, "solid_fraction"),
    (dict(solid_fraction=1e-253), ValueError, r"solid_fraction.*1e-06"),
    (dict(solid_fraction="a"), TypeError, "solid_fraction"),
    (dict(particles=10), ValueError, "particles"),
    (dict(particles=1.5), TypeError, "particles"),
    (dict(t_c=-1.0), ValueError, "t_c"),
    (dict(t=[2.0, 1.0]), ValueError, "increasing"),
    (dict(t=[]), ValueError, "t must"),
    (dict(t=[0.0, 1.0]), ValueError, "t must"),
    (dict(theta0=-1.0), ValueError, "theta0"),
    (dict(equilibrate=-1), ValueError, "equilibrate"),
    (dict(seed=-1), ValueError, "seed"),
    (dict(particles=109, solid_fraction=0.5), ValueError, "solid_fraction"),
    (dict(memory=1.0), MemoryError, "particles"),
])
def test_bad_input(kw, exc, word):
    args = dict(e=0.9, t=[1.0], solid_fraction=0.1, particles=200, seed=1)
    args.update(kw)
    with pytest.raises(exc, match=word):
        expwave.md_homogeneous(**args)


def test_collapse_stopped_by_default_limit():
    # e = 0.1 at phi = 0.3 collapses before t = 0.1 without the TC model:
    # the default limit (20 times an elastic gas's collisions, plus 10^6)
    # ends it with an error naming the time reached, instead of a run that
    # never reaches t = 2; with t_c = 1e-6 the same box finishes
    kw = dict(t=[2.0], solid_fraction=0.3, particles=500, seed=1)
    with pytest.raises(RuntimeError, match=r"max_collisions = \d+ reached at t = 0\.0\d* of 2 "):
        expwave.md_homogeneous(0.1, **kw)
    r = expwave.md_homogeneous(0.1, t_c=1e-6, **kw)
    assert 0 < r.elastic[-1] < r.collisions[-1] < 50 * 500


def test_max_collisions():
    with pytest.raises(RuntimeError, match="max_collisions"):
        expwave.md_homogeneous(0.9, t=[100.0], solid_fraction=0.1, particles=200,
                               seed=1, max_collisions=500)


def test_interrupt_and_progress():
    # a signal handler's exception (as Ctrl-C's KeyboardInterrupt) stops the
    # run that holds no GIL: the monitor checks for signals
    import signal

    def handler(signum, frame):
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGALRM, handler)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.3)
        with pytest.raises(KeyboardInterrupt):
            expwave.md_homogeneous(1.0, t=[1e12], solid_fraction=0.1, particles=N, seed=1)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    r = expwave.md_homogeneous(0.9, t=[1.0, 2.0], solid_fraction=0.1, particles=200,
                               seed=1, progress=True)
    assert r.t[-1] == 2.0
