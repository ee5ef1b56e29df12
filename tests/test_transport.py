"""The Navier-Stokes transport coefficients (expwave.transport): the numbers
the literature prints, an independent evaluation in multiple precision, the
limits, broadcasting and bad input; smooth and rough spheres."""
import mpmath as mp
import numpy as np
import pytest

import expwave as ew
from expwave import _core

DPS = 30


# ---------------------------------------------------------------------------
# The reference: the d-dimensional formulas as the papers give them (Brey,
# Dufty, Kim & Santos 1998; Garzo & Dufty 1999, dilute; Garzo, Santos &
# Montanero 2007, modified Sonine), evaluated at d = 3 in 30 digits. The core
# uses the d = 3 forms, so this checks the specialisation as well.
# ---------------------------------------------------------------------------

def _mp_a2(al, d):
    return (16 * (1 - al) * (1 - 2 * al**2)
            / (9 + 24 * d + (8 * d - 41) * al + 30 * al**2 * (1 - al)))


def mp_transport(e, variant, maxwellian=False):
    """(a2, zeta*, eta*, kappa*, mu*) at restitution e (a float)."""
    with mp.workdps(DPS):
        al, d = mp.mpf(e), mp.mpf(3)
        a2 = mp.mpf(0) if maxwellian else _mp_a2(al, d)
        zeta = (d + 2) / (4 * d) * (1 - al**2) * (1 + 3 * a2 / 16)
        if variant == "first":
            f_eta = 1 - a2 / 32
            f_kap = (4 + 5 * d - 3 * (4 - d) * al) * a2 / 512
        else:
            f_eta = 1 + 7 * a2 / 16
            f_kap = (296 + 217 * d - 3 * (160 + 11 * d) * al) * a2 / 256
        nu_eta = 3 / (4 * d) * (1 - al + 2 * d / 3) * (1 + al) * f_eta
        nu_kap = (1 + al) / d * ((d - 1) / 2 + 3 * (d + 8) * (1 - al) / 16 + f_kap)
        eta = 1 / (nu_eta - zeta / 2)
        kap = (d - 1) / d * (1 + 2 * a2) / (nu_kap - 2 * zeta)
        mu = 2 * (zeta * kap + (d - 1) / d * a2) / (2 * nu_kap - 3 * zeta)
        return a2, zeta, eta, kap, mu


FIELDS = ("a2", "zeta_star", "eta_star", "kappa_star", "mu_star")


# ---------------------------------------------------------------------------
# The printed check values (e = 0.9, dilute, first Sonine)
# ---------------------------------------------------------------------------

def _printed(got, want, digits):
    return abs(got - want) <= 0.5 * 10.0**-digits


def test_check_values_at_e_0_9():
    t = ew.transport(0.9, variant="first")
    assert t.variant == "first"
    assert _printed(2 * t.a2, -0.029, 3)
    assert _printed(t.zeta_star, 0.079, 3)
    assert _printed(t.eta_star, 1.043, 3)
    assert _printed(t.kappa_star, 1.068, 3)
    assert _printed(t.mu_star, 0.116, 3)
    # "auto" is the first Sonine approximation at e = 0.9
    assert ew.transport(0.9) == t


def test_the_reference_gives_the_maxwellian_check_values():
    """With c* = 0 (a Maxwellian HCS) the same formulas print
    kappa* = 1.101 and mu* = 0.135 at e = 0.9."""
    _, _, _, kap, mu = mp_transport(0.9, "first", maxwellian=True)
    assert _printed(float(kap), 1.101, 3)
    assert _printed(float(mu), 0.135, 3)


# ---------------------------------------------------------------------------
# Against the multiple-precision reference
# ---------------------------------------------------------------------------

E_GRID = np.concatenate([np.linspace(0.01, 1.0, 100),
                         [1e-6, 0.5, 1 / np.sqrt(2), 0.7, 1 - 1e-6, 1 - 1e-12,
                          np.nextafter(1.0, 0.0)]])


@pytest.mark.parametrize("variant", ["first", "modified"])
def test_against_mpmath(variant):
    t = ew.transport(E_GRID, variant=variant)
    assert np.all(t.variant == variant)
    for i, e in enumerate(E_GRID):
        ref = mp_transport(float(e), variant)
        for name, want in zip(FIELDS, ref):
            got = getattr(t, name)[i]
            want = float(want)
            # a few ulp, times the conditioning of nu_kappa* - 2 zeta*
            # (up to 6 at small e, first Sonine) for kappa* and mu*; a2
            # also absolutely, near its zero at 1/sqrt 2
            tol = 4e-15 * abs(want) + (1e-17 if name == "a2" else 0.0)
            assert abs(got - want) <= tol, (variant, name, e, got, want)


def test_auto_is_modified_at_and_below_e_0_7():
    e0 = _core.TRANSPORT_E_MODIFIED
    e = np.array([0.2, e0, np.nextafter(e0, 1.0), 0.95])
    t = ew.transport(e)
    assert list(t.variant) == ["modified", "modified", "first", "first"]
    for name in FIELDS:
        f = getattr(ew.transport(e, variant="first"), name)
        m = getattr(ew.transport(e, variant="modified"), name)
        assert np.array_equal(getattr(t, name), np.where(e <= e0, m, f))


def test_auto_jump_at_e_0_7_is_small():
    """The automatic variant is discontinuous at e = 0.7, by the difference
    of the two approximations there: below 1e-2 relative (a_2 = 1.3e-3)."""
    e0 = _core.TRANSPORT_E_MODIFIED
    lo = ew.transport(e0)
    hi = ew.transport(float(np.nextafter(e0, 1.0)))
    for name in ("eta_star", "kappa_star", "mu_star"):
        jump = getattr(hi, name) / getattr(lo, name) - 1
        assert 0 < abs(jump) < 1e-2, (name, jump)


# ---------------------------------------------------------------------------
# Limits and properties
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("variant", ["auto", "first", "modified"])
def test_elastic_limit(variant):
    t = ew.transport(1.0, variant=variant)
    assert (t.eta_star, t.kappa_star, t.mu_star, t.zeta_star, t.a2) == (1, 1, 0, 0, 0)
    e = np.array([1 - 1e-9, 1 - 1e-12, np.nextafter(1.0, 0.0)])
    t = ew.transport(e, variant=variant)
    # every deviation is proportional to 1 - e
    assert np.all(np.abs(t.eta_star - 1) < 2 * (1 - e))
    assert np.all(np.abs(t.kappa_star - 1) < 4 * (1 - e))
    assert np.all((t.mu_star > 0) & (t.mu_star < 2 * (1 - e)))
    assert np.all((t.zeta_star > 0) & (t.zeta_star < 2 * (1 - e)))


@pytest.mark.parametrize("variant", ["first", "modified"])
def test_deviations_from_elastic_are_accurate(variant):
    """Next to e = 1, eta* and kappa* are within one ulp of the exact value
    (the core forms eta* - 1, kappa* - 1 without cancellation), and never
    below the elastic value 1."""
    for e in (0.999, 1 - 1e-8, 1 - 1e-12, float(np.nextafter(1.0, 0.0))):
        t = ew.transport(e, variant=variant)
        _, _, eta, kap, _ = mp_transport(e, variant)
        ulp = float(np.spacing(1.0))
        assert abs(t.eta_star - float(eta)) <= ulp, e
        assert abs(t.kappa_star - float(kap)) <= ulp, e
    k = np.arange(1, 200001)
    t = ew.transport(1 - k * 2.0**-53, variant=variant)
    assert np.all(t.eta_star >= 1) and np.all(t.kappa_star >= 1)


def test_modified_corrects_strong_dissipation_downwards():
    e = np.linspace(0.05, 0.65, 13)
    f = ew.transport(e, variant="first")
    m = ew.transport(e, variant="modified")
    assert np.all(m.kappa_star < f.kappa_star)
    assert np.all(m.mu_star < f.mu_star)
    assert np.array_equal(m.zeta_star, f.zeta_star)
    assert np.array_equal(m.a2, f.a2)


def test_smooth_spheres_do_not_depend_on_kappa():
    t = ew.transport(0.8, kappa=np.array([0.1, 0.4, 2 / 3]))
    assert np.all(t.eta_star == t.eta_star[0])
    assert np.array_equal(t.kappa, [0.1, 0.4, 2 / 3])


# ---------------------------------------------------------------------------
# Broadcasting and types
# ---------------------------------------------------------------------------

def test_broadcasting_and_scalars():
    e = np.linspace(0.3, 1.0, 4)[:, None]
    t = ew.transport(e, -1.0, [0.2, 0.4, 0.6])
    for name in FIELDS + ("e", "beta", "kappa", "variant"):
        assert np.shape(getattr(t, name)) == (4, 3), name
    assert np.array_equal(t.eta_star[:, 0], t.eta_star[:, 2])
    s = ew.transport(0.5)
    assert isinstance(s.eta_star, float) and isinstance(s.variant, str)
    assert ew.transport([0.5]).eta_star.shape == (1,)
    assert ew.transport(np.empty((0, 2))).mu_star.shape == (0, 2)


def test_frozen_and_as_dict():
    t = ew.transport(0.9)
    with pytest.raises(AttributeError):
        t.eta_star = 2.0
    d = t.as_dict()
    assert d["eta_star"] == t.eta_star and set(FIELDS) <= set(d)


def test_variant_names_come_from_c():
    assert set(_core.TRANSPORT_VARIANTS) == {"auto", "first", "modified"}
    assert ew.transport.__kwdefaults__["variant"] in _core.TRANSPORT_VARIANTS


# ---------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("kw, match", [
    (dict(e=0.0), r"e must be finite and in \(0, 1\]"),
    (dict(e=1.0000000000000002), r"e must be finite and in \(0, 1\]"),
    (dict(e=np.nan), r"e must be finite"),
    (dict(e=[0.5, np.inf]), r"e must be finite"),
    (dict(e=0.9, kappa=0.0), r"kappa must be finite and in \(0, 2/3\]"),
    (dict(e=0.9, kappa=0.7), r"kappa must be finite and in \(0, 2/3\]"),
    (dict(e=0.9, beta=-1.5), r"beta must be finite and in \[-1, 1\]"),
    (dict(e=0.9, beta=1.5), r"beta must be finite and in \[-1, 1\]"),
    (dict(e=0.9, beta=np.nan), r"beta must be finite"),
    (dict(e=0.9, beta=0.5, variant="modified"),
     r"beta must be -1 \(smooth spheres\) with variant='modified'.*got beta = 0.5"),
    (dict(e=0.9, beta=[-1.0, -0.99], variant="modified"), r"beta must be -1.*got beta = -0.99"),
    (dict(e=1.0, beta=1.0, kappa=5e-324), r"kappa = 5e-324 with beta = 1.0 is too small.*1.49"),
    (dict(e=0.9, beta=[0.5, -1 + 1e-16], kappa=1e-140), r"kappa = 1e-140 with beta = -0.9999"),
    (dict(e=0.9, beta=0.5, kappa=1e-300), r"kappa = 1e-300 with beta = 0.5 is too small"),
    (dict(e=0.9, variant="second"), r"variant must be one of .*'second'"),
    (dict(e=[0.5, 0.6], kappa=[0.1, 0.2, 0.3]), r"do not broadcast"),
])
def test_bad_values(kw, match):
    with pytest.raises(ValueError, match=match):
        ew.transport(**kw)


@pytest.mark.parametrize("kw, match", [
    (dict(e="0.9"), r"e must be a real number"),
    (dict(e=None), r"e must be a real number"),
    (dict(e=0.9 + 0j), r"e must be"),
    (dict(e=0.9, kappa="x"), r"kappa must be a real number"),
    (dict(e=0.9, variant=1), r"variant must be a str"),
])
def test_bad_types(kw, match):
    with pytest.raises(TypeError, match=match):
        ew.transport(**kw)


def test_variant_is_keyword_only():
    with pytest.raises(TypeError):
        ew.transport(0.9, -1.0, 0.4, "first")


def test_the_core_refuses_what_python_refuses():
    """The ufunc itself returns NaN and EW_EDOM / EW_EINVAL, not garbage."""
    with np.errstate(invalid="ignore"):       # the NaN beta is an input
        out = _core.transport(np.array([0.0, 0.9, 0.9, 0.9, 0.9, 0.9]),
                              np.array([-1.0, 1.5, -1.0, -1.0, 0.5, np.nan]),
                              np.array([0.4, 0.4, 0.4, 0.4, 0.4, 0.4]),
                              np.array([0, 0, 0, 7, 2, 0], dtype=np.intc))
    status = out[-1]
    names = [_core.STATUS_NAMES[s] for s in status]
    assert names == ["EW_EDOM", "EW_EDOM", "EW_SUCCESS", "EW_EINVAL", "EW_EDOM", "EW_EDOM"]
    bad = [0, 1, 3, 4, 5]
    for k in range(8):       # every coefficient NaN where refused
        assert np.all(np.isnan(out[k][bad])) and np.isfinite(out[k][2]), k


# ---------------------------------------------------------------------------
# Rough spheres (Kremer, Santos & Garzo 2014): (R1)-(R8) of docs/transport.md
# ---------------------------------------------------------------------------

ROUGH_FIELDS = ("zeta_star", "eta_star", "kappa_star", "mu_star", "eta_b_star",
                "zeta_u", "theta0")


def mp_rough(e, beta, kappa, drop_rotation=False):
    """(R1)-(R8) in 30 digits from the collision rates of Huthmann &
    Zippelius (A, B, C) and the matrices of docs/transport.md; theta0 from
    the quadratic B t^2 - (A - C) t - B = 0 in 30 digits, polished by
    Newton's method on its residual. drop_rotation: b = theta0 = 0 and only the
    translational heat flux (the smooth gas in the Maxwellian HCS)."""
    with mp.workdps(DPS):
        e, beta, kappa = mp.mpf(e), mp.mpf(beta), mp.mpf(kappa)
        a = (1 + e) / 2
        b = mp.mpf(0) if drop_rotation else kappa * (1 + beta) / (2 * (1 + kappa))
        A = (1 - e**2) / 4 + b * (1 - b)
        B = b**2 / kappa
        C = (b / kappa) * (1 - b / kappa)
        if drop_rotation:
            th = mp.mpf(0)
        else:
            # the root of B t^2 - (A - C) t - B = 0 in the form that does not
            # cancel, then Newton in 30 digits on the residual
            d = A - C
            s2 = mp.sqrt(d**2 + 4 * B**2)
            th = (d + s2) / (2 * B) if d > 0 else 2 * B / (s2 - d)
            for _ in range(3):
                th -= (B * th**2 - d * th - B) / (2 * B * th - d)
            assert th > 0 and abs(B * th**2 - d * th - B) < mp.mpf(10)**(-27) * (B * th**2 + B + abs(d) * th)
        zeta = 5 * (A - B * th) / 3                       # xi_tr = xi_rot there
        nu_eta = 1 - (1 - a - b)**2 + b**2 * th / (6 * kappa)
        eta = 1 / (nu_eta - zeta / 2)
        S = 2 * B * th - (A - C)             # -f'(theta0), f = B + (A - C) t - B t^2
        z = 3 * zeta / 5
        lag = th / ((1 + th) * (S + z / 2)) if th else mp.mpf(0)
        eta_b = 2 * lag / 5
        zeta_u = 2 * lag * ((C - B) - 3 * z / 2) / 3
        N = mp.matrix([[mp.mpf(41) / 12 * (a + b) - mp.mpf(11) / 4 * (a**2 + b**2)
                        - mp.mpf(4) / 3 * a * b - mp.mpf(7) / 12 * b**2 * th / kappa,
                        -mp.mpf(25) / 18 * b**2 / kappa],
                       [mp.mpf(5) / 12 * (b / kappa) * (th - 3 * b - b * th / kappa),
                        mp.mpf(5) / 18 * (3 * a + 3 * b + 7 * b / kappa - 4 * a * b / kappa
                                          - 6 * b**2 / kappa - 3 * b**2 / kappa**2)]])
        if drop_rotation:
            X = mp.matrix([mp.mpf(5) / 2 / (N[0, 0] - 2 * zeta), 0])
            Y = mp.matrix([zeta * X[0] / (N[0, 0] - 3 * zeta / 2), 0])
        else:
            I2 = mp.eye(2)
            X = mp.lu_solve(N - 2 * zeta * I2, mp.matrix([mp.mpf(5) / 2, 3 * th / 2]))
            Y = zeta * mp.lu_solve(N - 3 * zeta / 2 * I2, X)
        # T = (T_tr + T_rot)/2, or T_tr without rotational degrees of freedom
        t_tr_over_t = 1 if drop_rotation else 2 / (1 + th)
        kap = mp.mpf(4) / 15 * (X[0] + X[1]) * t_tr_over_t
        mu = mp.mpf(4) / 15 * (Y[0] + Y[1])
        return dict(zeta_star=zeta, eta_star=eta, kappa_star=kap, mu_star=mu,
                    eta_b_star=eta_b, zeta_u=zeta_u, theta0=th)


KAPPAS = np.array([0.02, 0.1, 0.25, 0.4, 0.5, 2 / 3])


def test_pidduck_elastic_perfectly_rough():
    """e = beta = 1: the first approximations of Pidduck (1922) as printed by
    Chapman & Cowling (ch. 11.6, with K = kappa): eta/eta_0 =
    6 (1+K)^2/(6+13K), bulk viscosity (1+K)^2/(32 K) sqrt(m T/pi)/sigma^2,
    i.e. eta_b/eta_0 = (1+K)^2/(10 K), and lambda/lambda_0 =
    12 (1+K)^2 (37+151K+50K^2) / (25 (12+75K+101K^2+102K^3)); no cooling."""
    K = KAPPAS
    t = ew.transport(1.0, 1.0, K)
    assert np.all(t.variant == "first") and np.all(t.theta0 == 1.0)
    np.testing.assert_allclose(t.eta_star, 6 * (1 + K)**2 / (6 + 13 * K), rtol=4e-16, atol=0)
    np.testing.assert_allclose(t.eta_b_star, (1 + K)**2 / (10 * K), rtol=4e-16, atol=0)
    lam = 12 * (1 + K)**2 * (37 + 151 * K + 50 * K**2) / (25 * (12 + 75 * K + 101 * K**2 + 102 * K**3))
    np.testing.assert_allclose(t.kappa_star, lam, rtol=2e-15, atol=0)
    assert np.all(t.zeta_star == 0) and np.all(t.mu_star == 0) and np.all(t.zeta_u == 0)


ROUGH_GRID = [(e, b, k) for e in (0.05, 0.3, 0.5, 0.7, 0.9, 0.99, 1.0)
              for b in (-0.9, -0.5, 0.0, 0.5, 0.9, 1.0) for k in (0.1, 0.4, 2 / 3)]


def test_rough_against_mpmath():
    e, b, k = (np.array(c) for c in zip(*ROUGH_GRID))
    t = ew.transport(e, b, k)
    assert np.all(t.variant == "first") and np.all(t.a2 == 0)
    for i, p in enumerate(ROUGH_GRID):
        ref = mp_rough(*p)
        for name in ROUGH_FIELDS:
            got, want = getattr(t, name)[i], float(ref[name])
            # theta0 enters twice through the fixed point; zeta_u also
            # absolutely (C - B - 3z/2 passes through zero)
            tol = 5e-14 * abs(want) + (1e-15 if name == "zeta_u" else 1e-25)
            assert abs(got - want) <= tol, (p, name, got, want)


def _a_equals_c(e, kappa):
    """The betas in (-1, 1] at which A = C (the closure's theta_0 switches
    form there): with q = 1/kappa, A - C = 0 is
    (q + 1) b^2 - b + (1 - e^2)/(4 (q - 1)) = 0."""
    with mp.workdps(DPS):
        e, kappa = mp.mpf(e), mp.mpf(kappa)
        q, loss = 1 / kappa, (1 - e**2) / 4
        disc = mp.sqrt(1 - 4 * (q + 1) * loss / (q - 1))
        bs = [(1 - disc) / (2 * (q + 1)), (1 + disc) / (2 * (q + 1))]
        betas = [float(2 * b * (1 + kappa) / kappa - 1) for b in bs]
        return [b for b in betas if -1 < b <= 1]


def test_rough_against_mpmath_log_spaced_and_at_the_branch():
    """Log-spaced 1 + beta (1e-12 to 2), 1 - e (1e-12 to 1) and kappa (1e-3
    to 2/3), and the points next to A = C, where theta_0 changes form."""
    pts = [(1 - de, -1 + db, k) for de in (1e-12, 1e-6, 1e-2, 0.5, 0.99)
           for db in (1e-12, 1e-8, 1e-4, 1e-1, 1.0, 2.0) for k in (1e-3, 0.4)]
    for e, k in ((0.999, 0.1), (0.99, 0.4), (0.9, 2 / 3)):
        b0s = _a_equals_c(e, k)
        assert b0s
        pts += [(e, min(bb, 1.0), k) for b0 in b0s
                for bb in (np.nextafter(b0, -1), b0, np.nextafter(b0, 1))]
    e, b, k = (np.array(c) for c in zip(*pts))
    t = ew.transport(e, b, k)
    for i, p in enumerate(pts):
        ref = mp_rough(*p)
        for name in ROUGH_FIELDS:
            got, want = getattr(t, name)[i], float(ref[name])
            # 5e-12: theta0 ~ 1 + (A - C)/(2 B) near A = C, and A - C is a
            # difference of nearly equal terms near e = 1, beta = -1; the
            # closure's roundings of A - C (~1e-19) divided by 2 B ~ 6e-8 at
            # (0.999, -0.9988, 0.1) give 1.3e-12, and 2e-13 at
            # 1 - e = 1 + beta = 1e-12
            tol = 5e-12 * abs(want) + (1e-15 if name == "zeta_u" else 1e-25)
            assert abs(got - want) <= tol, (p, name, got, want)


@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
def test_rough_matches_the_closure():
    """theta0 is the closure's theta_0 bit for bit; zeta_u is the closure's
    first-order C_1 in another normalisation, -(2/3) C_1/(1 + theta_0)
    (docs/transport.md: model (8) already carries it through gamma)."""
    e, b, k = (np.array(c) for c in zip(*ROUGH_GRID))
    t = ew.transport(e, b, k)
    for i, p in enumerate(ROUGH_GRID):
        c = ew.coefficients(*p)
        assert t.theta0[i] == c.theta, p
        assert abs(t.zeta_u[i] + 2 / 3 * c.C1 / (1 + c.theta)) <= 1e-15 + 1e-14 * abs(c.C1), p


def test_rough_theory_without_rotation_is_the_maxwellian_smooth_gas():
    """(R1)-(R8) with b = theta0 = 0 and the rotational heat flux dropped
    are (T1)-(T7) at a_2 = 0: the printed kappa* = 1.101, mu* = 0.135 at
    e = 0.9, and the 30-digit smooth reference at a_2 = 0 everywhere."""
    r = mp_rough(0.9, -1.0, 0.4, drop_rotation=True)
    assert _printed(float(r["kappa_star"]), 1.101, 3)
    assert _printed(float(r["mu_star"]), 0.135, 3)
    for e in (0.1, 0.5, 0.7, 0.9, 0.999):
        r = mp_rough(e, -1.0, 0.4, drop_rotation=True)
        _, zeta, eta, kap, mu = mp_transport(e, "first", maxwellian=True)
        for got, want in ((r["zeta_star"], zeta), (r["eta_star"], eta),
                          (r["kappa_star"], kap), (r["mu_star"], mu)):
            assert abs(got - want) < mp.mpf(10)**-25, e


def test_elastic_weakly_rough_limit():
    """e = 1, beta -> -1: theta0 -> 0 and the smooth elastic eta* = 1,
    zeta* = mu* = zeta_u = 0 are approached linearly in 1 + beta. kappa*
    tends to 2 (q = -kappa grad T with T = T_tr/2 when T_rot -> 0: the
    coefficient of grad T_tr, kappa* (1 + theta0)/2, tends to 1). The bulk
    viscosity does not vanish: it tends to 0.8 K/((1 - K)(2 - K)), the slow
    exchange with a rotation that still counts in T (the smooth gas has
    none: the limit is not the smooth gas)."""
    for eps in (1e-6, 1e-9):
        t = ew.transport(1.0, -1.0 + eps, KAPPAS[:-1])
        K = KAPPAS[:-1]
        assert np.all(abs(t.eta_star - 1) < 10 * eps)
        assert np.all(abs(t.kappa_star * (1 + t.theta0) / 2 - 1) < 10 * eps)
        assert np.all(abs(t.kappa_star - 2) < 10 * eps)
        assert np.all((t.theta0 > 0) & (t.theta0 < 10 * eps))
        for name in ("zeta_star", "mu_star", "zeta_u"):
            assert np.all(abs(getattr(t, name)) < 10 * eps), name
        lim = 0.8 * K / ((1 - K) * (2 - K))
        np.testing.assert_allclose(t.eta_b_star, lim, rtol=1e3 * eps)


def test_inelastic_weakly_rough_is_not_the_smooth_gas():
    """e < 1, beta -> -1: theta0 diverges, the HCS cools at the vanishing
    rate of its rotational energy (zeta* -> 0), b^2 theta0/kappa tends to
    A - C -> (1 - e^2)/4, and eta* tends to 1/(a (2 - a) + (1 - e^2)/24),
    not to the smooth gas's 1/(a (2 - a) - zeta*/2)."""
    e = 0.9
    a = (1 + e) / 2
    t = ew.transport(e, -1 + 1e-8, 0.4)
    s = ew.transport(e, variant="first")
    assert t.theta0 > 1e15 and t.zeta_star < 1e-7
    assert abs(t.eta_star - 1 / (a * (2 - a) + (1 - e**2) / 24)) < 1e-6
    assert t.eta_star < s.eta_star - 0.04


def test_rough_is_smooth_in_beta():
    """No jump or kink in beta on [-0.8, 1] at several (e, kappa): the second
    differences on a step h = 5e-5 are O(h^2) relative to the local value
    (a kink would make them O(h))."""
    h = 5e-5
    beta = np.linspace(-0.8, 1.0, 36001)
    for e, k in ((0.9, 0.4), (0.5, 0.4), (0.99, 0.1), (0.7, 2 / 3)):
        t = ew.transport(e, beta, k)
        for name in ROUGH_FIELDS:
            f = getattr(t, name)
            assert np.all(np.isfinite(f)), name
            d2 = np.abs(f[2:] - 2 * f[1:-1] + f[:-2])
            scale = np.maximum(np.abs(f[1:-1]), 1e-2 * np.max(np.abs(f)))
            assert np.all(d2 < 4000 * h**2 * scale), (e, k, name, np.max(d2 / scale))


def test_rough_positive_where_physical():
    e = np.linspace(0.05, 1.0, 20)[:, None]
    b = np.linspace(-0.95, 1.0, 40)[None, :]
    t = ew.transport(e, b, 0.4)
    for name in ("eta_star", "kappa_star", "eta_b_star", "theta0"):
        assert np.all(getattr(t, name) > 0), name
    assert np.all(t.zeta_star >= 0) and np.all(t.mu_star >= 0)


def test_modified_is_smooth_only_but_auto_covers_both():
    t = ew.transport(0.5, [-1.0, 0.0])
    assert list(t.variant) == ["modified", "first"]
    assert t.eta_b_star[0] == 0 and t.zeta_u[0] == 0 and t.theta0[0] == 0
    assert t.eta_b_star[1] > 0
    s = ew.transport(0.5, -1.0)
    assert t.eta_star[0] == s.eta_star     # the smooth path is untouched


# ---------------------------------------------------------------------------
# The collision integrals behind (R1), (R2) and (R6), evaluated afresh
# ---------------------------------------------------------------------------
# With the contact direction fixed along z (the contracted moments below are
# rotation invariant, so the solid angle gives a factor 4 pi), m = sigma = 1
# and T_tr = 1, every moment is the Gaussian expectation of a polynomial in
# the 12 variables G (centre of mass), g = v_1 - v_2, W = w_1 + w_2 and
# w = w_1 - w_2, weighted by (g_z)_+. A product of linear forms is expanded
# in g_z (half-line moments) and the rest by Wick's theorem: an evaluation
# independent of the closed forms it checks.

def _wick(forms, var):
    if not forms:
        return mp.mpf(1)
    if len(forms) % 2:
        return mp.mpf(0)
    f0, rest = forms[0], forms[1:]
    tot = mp.mpf(0)
    for j, fj in enumerate(rest):
        cov = mp.fsum(x * y * v for x, y, v in zip(f0, fj, var))
        if cov:
            tot += cov * _wick(rest[:j] + rest[j + 1:], var)
    return tot


def _expect(terms, var, iz):
    """E[(x_iz)_+ sum_t c_t prod_i L_ti] for x_iz ~ N(0, var[iz])."""
    var0 = list(var)
    var0[iz] = mp.mpf(0)
    s2 = var[iz]
    tot = mp.mpf(0)
    for c, forms in terms:
        k = len(forms)
        for mask in range(1 << k):
            zc, rem = mp.mpf(1), []
            for i, f in enumerate(forms):
                if mask >> i & 1:
                    zc *= f[iz]
                else:
                    rem.append(f)
            if not zc:
                continue
            m = bin(mask).count("1")
            # E[x^m x_+] = (2 s2)^((m+1)/2) Gamma(m/2 + 1) / (2 sqrt(pi))
            half = (2 * s2)**(mp.mpf(m + 1) / 2) * mp.gamma(mp.mpf(m) / 2 + 1) / (2 * mp.sqrt(mp.pi))
            tot += c * zc * half * _wick(rem, var0)
    return tot


def _collision_moments(e, beta, kappa, th):
    """nu_eta*, N* and the energy rates at (e, beta, kappa, theta) by the
    expansion above; rates in units of nu_0 = (16/5) n sqrt(pi)."""
    with mp.workdps(DPS):
        a = (1 + mp.mpf(e)) / 2
        k = mp.mpf(kappa)
        b = k * (1 + mp.mpf(beta)) / (2 * (1 + k))
        th = mp.mpf(th)
        I = k / 4
        var = [mp.mpf(1) / 2] * 3 + [mp.mpf(2)] * 3 + [8 * th / k] * 6
        unit = lambda i: [mp.mpf(1) if j == i else mp.mpf(0) for j in range(12)]
        lin = lambda *cs: [mp.fsum(c * u[j] for c, u in cs) for j in range(12)]
        G, g, W, w = ([unit(3 * blk + i) for i in range(3)] for blk in range(4))
        half = mp.mpf(1) / 2
        v1 = [lin((1, G[i]), (half, g[i])) for i in range(3)]
        v2 = [lin((1, G[i]), (-half, g[i])) for i in range(3)]
        o1 = [lin((half, W[i]), (half, w[i])) for i in range(3)]
        o2 = [lin((half, W[i]), (-half, w[i])) for i in range(3)]
        # contact velocity g - (1/2) z x W;  z x W = (-W_y, W_x, 0)
        gc = [lin((1, g[0]), (half, W[1])), lin((1, g[1]), (-half, W[0])), g[2]]
        D = [lin((b, gc[0])), lin((b, gc[1])), lin((a, gc[2]))]
        v1p = [lin((1, v1[i]), (-1, D[i])) for i in range(3)]
        zD = [lin((-1, D[1])), lin((1, D[0])), [mp.mpf(0)] * 12]
        o1p = [lin((1, o1[i]), (-2 / k, zD[i])) for i in range(3)]

        def sq(vec, c=1):            # c |vec|^2 as terms
            return [(c, [x, x]) for x in vec]

        def times(terms, form, c=1):
            return [(c * ct, fs + [form]) for ct, fs in terms]

        def prod(t1, t2):
            return [(c1 * c2, f1 + f2) for c1, f1 in t1 for c2, f2 in t2]

        def diff(new, old):          # psi(1') - psi(1)
            return new + [(-c, f) for c, f in old]

        nu0 = mp.mpf(16) / 5 * mp.sqrt(mp.pi)
        E = lambda terms: 4 * mp.pi * _expect(terms, var, 5)
        out = {}
        # energy rates: xi_tr = -(2/3) E[...], xi_rot = -(2/3) E[...]/theta
        out["xi_tr"] = -2 * E(diff(sq(v1p, half), sq(v1, half))) / (3 * nu0)
        out["xi_rot"] = -2 * E(diff(sq(o1p, I / 2), sq(o1, I / 2))) / (3 * th * nu0)

        def tl(vec, i, j):           # traceless V_i V_j
            t = [(mp.mpf(1), [vec[i], vec[j]])]
            return t + (sq(vec, -mp.mpf(1) / 3) if i == j else [])
        S = []
        for i in range(3):
            for j in range(3):
                S += prod(tl(v1, i, j) + tl(v2, i, j), diff(tl(v1p, i, j), tl(v1, i, j)))
        out["nu_eta"] = -E(S) / (10 * nu0)
        # heat fluxes: phi (perturbation) and psi (moment), per component i
        phi = [lambda v, o, i: times(sq(v, half), v[i]) + [(-mp.mpf(5) / 2, [v[i]])],
               lambda v, o, i: times(sq(o, I / (2 * th)), v[i]) + [(-mp.mpf(3) / 2, [v[i]])]]
        psi = [lambda v, o, i: times(sq(v, half), v[i]),
               lambda v, o, i: times(sq(o, I / 2), v[i])]
        norm = [mp.mpf(5) / 2, 3 * th / 2]       # q_a = norm_a c_a
        N = [[None, None], [None, None]]
        for r in range(2):
            for c in range(2):
                terms = []
                for i in range(3):
                    terms += prod(phi[c](v1, o1, i) + phi[c](v2, o2, i),
                                  diff(psi[r](v1p, o1p, i), psi[r](v1, o1, i)))
                N[r][c] = -E(terms) / (3 * norm[c] * nu0)
        out["N"] = N
        return out, a, b, k, th


@pytest.mark.parametrize("point", [
    (0.9, 0.5, 0.4, 0.8670773812621968),
    # a second point, about 4 s more: make verify
    pytest.param((0.35, -0.6, 0.15, 2.5), marks=pytest.mark.verify)])
def test_collision_integrals_against_the_closed_forms(point):
    """(R1) Huthmann-Zippelius rates, (R2) nu_eta* and (R6) N* at an arbitrary
    theta (the closed forms hold for any theta, not only theta_0), to 1e-20."""
    out, a, b, k, th = _collision_moments(*point)
    with mp.workdps(DPS):
        A = (1 - (2 * a - 1)**2) / 4 + b * (1 - b)
        B, C = b**2 / k, (b / k) * (1 - b / k)
        want = {
            "xi_tr": 5 * (A - B * th) / 3,
            "xi_rot": 5 * (C - B / th) / 3,
            "nu_eta": 1 - (1 - a - b)**2 + b**2 * th / (6 * k),
        }
        Nw = [[mp.mpf(41) / 12 * (a + b) - mp.mpf(11) / 4 * (a**2 + b**2) - mp.mpf(4) / 3 * a * b
               - mp.mpf(7) / 12 * b**2 * th / k, -mp.mpf(25) / 18 * b**2 / k],
              [mp.mpf(5) / 12 * (b / k) * (th - 3 * b - b * th / k),
               mp.mpf(5) / 18 * (3 * a + 3 * b + 7 * b / k - 4 * a * b / k
                                 - 6 * b**2 / k - 3 * b**2 / k**2)]]
        for name, w in want.items():
            assert abs(out[name] - w) < mp.mpf(10)**-20, (name, out[name], w)
        for r in range(2):
            for c in range(2):
                assert abs(out["N"][r][c] - Nw[r][c]) < mp.mpf(10)**-20, (r, c)
