"""Two temperatures: the exchange system, its exact step, and the particles.

The homogeneous solution is checked against an independent integration of
the two ODEs in t (mpmath's Taylor-series ``odefun`` at 30 digits) built
from the test's own transcription of A, B, C (docs/closure.md, section 2);
the identities (fixed point theta_0, cooling rate delta, the matrix at
relax = 1) to round-off; relax -> inf against Haff's law; huge steps; bad
input; and the particle gas at early times (docs/closure.md, "Two
temperatures", for the tolerance).
"""
import math

import mpmath
import numpy as np
import pytest

import expwave
from helpers import closure_abc    # the tests' transcription of A, B, C

CASES = [(0.9, 0.5, 0.4), (0.85, 0.0, 0.4), (0.7, 0.9, 0.4)]
G = 16.0 / 3.0 * math.sqrt(math.pi)


def mp_cooling(e, beta, kappa, T0, R0, times):
    """(T_tr, T_rot) at the times, from the ODEs in t at 30 digits."""
    with mpmath.workdps(30):
        A, B, C = (mpmath.mpf(x) for x in closure_abc(e, beta, kappa))
        g = 16 * mpmath.sqrt(mpmath.pi) / 3
        f = mpmath.odefun(lambda t, y: [g * mpmath.sqrt(y[0]) * (-A * y[0] + B * y[1]),
                                        g * mpmath.sqrt(y[0]) * (B * y[0] - C * y[1])],
                          0, [mpmath.mpf(T0), mpmath.mpf(R0)])
        return [tuple(float(v) for v in f(mpmath.mpf(t))) for t in times]


def check_against_mpmath(e, beta, kappa, theta, times):
    c = expwave.two_temperature_cooling(e, beta, kappa, t=times, theta0=theta)
    T0 = 1.0 / expwave.coefficients(e, beta, kappa).gamma
    for k, (a, b) in enumerate(mp_cooling(e, beta, kappa, T0, theta * T0, times)):
        assert c.T_tr[k] == pytest.approx(a, rel=1e-12, abs=0)
        assert c.T_rot[k] == pytest.approx(b, rel=1e-12, abs=1e-300)


@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
def test_homogeneous_against_mpmath():
    # mpmath's Taylor integrator at 30 digits costs about 5 s per unit of t
    check_against_mpmath(0.9, 0.5, 0.4, 0.0, [0.05, 0.3])


@pytest.mark.verify
@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
@pytest.mark.parametrize("e,beta,kappa", CASES)
@pytest.mark.parametrize("theta", [0.0, 1.0, 5.0])
def test_homogeneous_against_mpmath_verify(e, beta, kappa, theta):
    check_against_mpmath(e, beta, kappa, theta, [0.05, 0.5, 2.0, 4.0])


@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
@pytest.mark.parametrize("e,beta,kappa", CASES + [(1.0, 1.0, 0.4), (0.6, 0.8, 2 / 3),
                                                   (0.99, -1.0, 0.4)])
def test_identities_to_round_off(e, beta, kappa):
    A, B, C = closure_abc(e, beta, kappa)
    x = expwave.rotation_exchange(e, beta, kappa)
    c = expwave.coefficients(e, beta, kappa)
    eps = np.finfo(float).eps
    # the fixed point is the closure's theta_0; the cooling rate its delta
    assert x.theta0 == c.theta
    assert abs(x.delta - c.delta) <= 4 * eps * c.delta
    if beta == -1.0:
        assert abs(x.M_tt + A) <= 4 * eps * A
        assert (x.M_tr, x.M_rt, x.M_rr) == (0.0, 0.0, 0.0)
        return
    # relax = 1 is the collision rule
    for got, want in ((x.M_tt, -A), (x.M_tr, B), (x.M_rt, B), (x.M_rr, -C)):
        assert abs(got - want) <= 16 * eps * A
    # (1, theta_0) is the eigenvector of the cooling mode, eigenvalue -z
    assert abs(x.M_tt + x.M_tr * x.theta0 + x.cooling) <= 16 * eps * A * (1 + x.theta0)
    # and the cooling at theta_0 is (8c) at fixed volume: Haff's law with delta
    t = np.array([0.5, 3.0, 40.0])
    h = expwave.two_temperature_cooling(e, beta, kappa, t=t)
    haff = 1.0 / c.gamma / (1.0 + c.delta * t) ** 2
    np.testing.assert_allclose(h.T_tr, haff, rtol=1e-13)
    np.testing.assert_allclose(h.ratio, c.theta, rtol=1e-13)


@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
@pytest.mark.parametrize("e,beta,kappa", CASES)
def test_relax_to_infinity_is_locked(e, beta, kappa):
    c = expwave.coefficients(e, beta, kappa)
    t = np.array([1.0, 5.0, 20.0])
    E0 = (1.0 + 0.0) / c.gamma             # theta = 0 start: all translational
    prev = np.inf
    for relax in (1e3, 1e5, 1e7):
        h = expwave.two_temperature_cooling(e, beta, kappa, t=t, theta0=0.0, relax=relax)
        # the instant exchange conserves energy, then Haff's law with delta
        # from T' = E0/(1 + theta_0): (8c) scaled to T', tau = 1 + delta sqrt(gamma T') t
        T1 = E0 / (1.0 + c.theta)
        locked = T1 / (1.0 + c.delta * math.sqrt(c.gamma * T1) * t) ** 2
        err = np.max(np.abs(h.T_tr / locked - 1.0))
        assert err < 20.0 / relax
        assert err < prev
        prev = err
        np.testing.assert_allclose(h.ratio, c.theta, rtol=20.0 / relax)


@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
@pytest.mark.parametrize("relax", [1e-6, 1.0, 1e6])
def test_no_negative_temperature_for_huge_steps(relax):
    t = np.array([1e-300, 1e-6, 1.0, 1e6, 1e30, 1e100])
    for e, beta, kappa in CASES:
        for theta in (0.0, 1e6):
            h = expwave.two_temperature_cooling(e, beta, kappa, t=t, theta0=theta, relax=relax)
            assert np.all(h.T_tr >= 0.0) and np.all(h.T_rot >= 0.0)
            E0 = (1.0 + theta) / expwave.coefficients(e, beta, kappa).gamma
            assert np.all(h.loss >= 0.0) and np.all(h.loss <= E0 * (1 + 1e-14))
            assert np.all(np.diff(h.loss) >= -1e-14 * E0)      # energy only falls


def test_step_composes():
    # two steps of the core equal one (exact integration, not a scheme)
    from expwave import _core
    a = _core.rotation_advance(0.85, 0.0, 0.4, 1.0, 2.0, 0.7, 0.4, 0.0)
    b = _core.rotation_advance(0.85, 0.0, 0.4, 1.0, 2.0, 0.3, 0.4, 0.0)
    b = _core.rotation_advance(0.85, 0.0, 0.4, 1.0, 2.0, 0.4, b[0], b[1])
    np.testing.assert_allclose(b[:2], a[:2], rtol=1e-12)


@pytest.mark.parametrize("kwargs,match", [
    (dict(e=0.0), r"e must be finite and in \(0, 1\]"),
    (dict(beta=1.5), r"beta must be finite and in \[-1, 1\]"),
    (dict(kappa=0.7), r"kappa must be finite and in \(0, 2/3\]"),
    (dict(relax=0.0), r"relax must be finite and in \(0, "),
    (dict(relax=np.nan), r"relax must be finite"),
    (dict(t=[-1.0]), r"t must be finite and in \[0, inf\]"),
    (dict(t=None), r"t must be given"),
    (dict(theta0=-0.5), r"theta0 must be finite and in \[0, "),
    (dict(rho=-1.0), r"rho must be finite and in \[0, inf\]"),
])
def test_bad_input(kwargs, match):
    args = dict(e=0.9, beta=0.5, kappa=0.4, t=[1.0])
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        expwave.two_temperature_cooling(**args)
    x_args = {k: v for k, v in args.items() if k in ("e", "beta", "kappa", "relax")}
    if set(kwargs) <= {"e", "beta", "kappa", "relax"}:
        with pytest.raises(ValueError, match=match):
            expwave.rotation_exchange(**x_args)


def test_bad_type():
    with pytest.raises(TypeError):
        expwave.rotation_exchange("0.9")


# The particles' stationary state departs from the Maxwellian theory by
# these fractions (docs/dsmc.md, "The stationary state"): T_rot/T_tr from
# theta_0, and the cooling rate from the closure's; the non-Maxwellian state
# that only Sonine (cumulant) corrections describe.
STATIONARY_DEPARTURE = {(0.9, 0.5, 0.4): (0.018, 0.007), (0.85, 0.0, 0.4): (0.052, 0.019),
                        (0.7, 0.9, 0.4): (0.003, 0.003)}


def allowances(case, a2):
    """The Sonine-level allowance of T_tr, T_rot and the ratio: the cooling-rate
    departure (twice: T_tr ~ (delta t)^-2), the ratio's, and the cooling-rate
    correction 3 a_2/16 of the particles' own largest |a_2| in the transient."""
    ratio, cooling = STATIONARY_DEPARTURE[case]
    x = 3.0 * a2 / 16.0
    return {"T_tr": 2 * cooling + x, "T_rot": ratio + 2 * cooling + x, "ratio": ratio + x}


def particle_distance(e, beta, kappa, theta, t, particles, replicas, seed):
    """Relative distance particles - theory of T_tr, T_rot and the ratio, its
    standard error over replicas, and max |a_2| (all per output time)."""
    r = expwave.dsmc_homogeneous(e, beta, kappa, t=t, particles=particles,
                                 replicas=replicas, theta0=theta, seed=seed)
    h = expwave.two_temperature_cooling(e, beta, kappa, t=t, theta0=theta)
    Ttr, Trot = np.array(r.samples["T_tr"]), np.array(r.samples["T_rot"])
    out = {}
    for name, x, ref in (("T_tr", Ttr, h.T_tr), ("T_rot", Trot, h.T_rot),
                         ("ratio", Trot / Ttr, h.ratio)):
        rel = x / ref - 1.0
        out[name] = (rel.mean(axis=0), rel.std(ddof=1, axis=0) / math.sqrt(len(rel)))
    return out, float(np.max(np.abs(r.a2)))


@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
@pytest.mark.parametrize("e,beta,kappa", CASES)
def test_particles_early_relaxation(e, beta, kappa):
    # From T_rot = 0 the ratio climbs from 0 to about 0.16-0.65 by t = 0.5
    # (one or two collisions per particle).  The initial rates are exact
    # (tests/test_dsmc_rough.py); afterwards the particles leave the
    # Maxwellian.  Allowed: 4 standard errors plus the Sonine-level
    # departure of ``allowances``.
    t = np.array([0.25, 0.5])
    dist, a2 = particle_distance(e, beta, kappa, 0.0, t, 20_000, 16, 5)
    allowance = allowances((e, beta, kappa), a2)
    for name in ("T_tr", "T_rot", "ratio"):
        mean, sem = dist[name]
        assert np.all(sem < 0.006), (name, sem)
        assert np.all(np.abs(mean) <= 4.0 * sem + allowance[name]), (
            f"{name} at {(e, beta, kappa)}: particles/theory - 1 = {mean} +- {sem}, "
            f"allowed 4 sem + {allowance[name]:.4f}")


@pytest.mark.verify
@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
@pytest.mark.parametrize("e,beta,kappa", CASES)
@pytest.mark.parametrize("theta", [0.0, 1.0])
def test_particles_to_t20_verify(e, beta, kappa, theta):
    # the table of docs/closure.md, section 11.6: over t in [0, 20] the
    # distance never exceeds the stationary one plus the a_2 correction
    t = np.array([0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0])
    dist, a2 = particle_distance(e, beta, kappa, theta, t, 100_000, 32, 7)
    allowance = allowances((e, beta, kappa), a2)
    for name in ("T_tr", "T_rot", "ratio"):
        mean, sem = dist[name]
        assert np.all(np.abs(mean) <= 4.0 * sem + allowance[name]), (name, mean, sem)


def test_start_needs_a_closure_gamma():
    # the start T_tr = 1/gamma needs gamma in (1, 5/3]; the exchange itself does not
    with pytest.raises(ValueError, match=r"gamma = .* outside \(1, 5/3\]"):
        expwave.two_temperature_cooling(0.9, -0.9, 0.4, t=[1.0])
    assert expwave.rotation_exchange(0.9, -0.9, 0.4).theta0 > 0.0


@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
@pytest.mark.parametrize("relax", [0.3, 3.0])
def test_scaled_relaxation_against_ode(relax):
    # any relax: the step is the exact solution of (X1) with the exported
    # matrix (SciPy's DOP853 in t), and the ratio relaxes at relax times the
    # collision rule's rate S near theta_0
    from scipy.integrate import solve_ivp
    e, beta, kappa = 0.9, 0.5, 0.4
    x = expwave.rotation_exchange(e, beta, kappa, relax=relax)
    x1 = expwave.rotation_exchange(e, beta, kappa)
    assert x.relaxation == pytest.approx(relax * x1.relaxation, rel=1e-15)
    assert x.cooling == x1.cooling
    T0 = 1.0 / expwave.coefficients(e, beta, kappa).gamma
    M = np.array([[x.M_tt, x.M_tr], [x.M_rt, x.M_rr]])
    sol = solve_ivp(lambda t, y: G * math.sqrt(y[0]) * (M @ y), (0.0, 3.0), [T0, 0.0],
                    method="DOP853", rtol=1e-12, atol=1e-15, t_eval=[0.5, 3.0])
    h = expwave.two_temperature_cooling(e, beta, kappa, t=[0.5, 3.0], theta0=0.0, relax=relax)
    np.testing.assert_allclose(h.T_tr, sol.y[0], rtol=1e-10)
    np.testing.assert_allclose(h.T_rot, sol.y[1], rtol=1e-10)
