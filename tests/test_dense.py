"""The dense (Enskog) gas: g_0, the equation of state, the isentrope, the
escape speed and the centred rarefaction against mpmath at 30 digits
(docs/closure.md, "The dense gas")."""
import dataclasses
import warnings

import mpmath as mp
import numpy as np
import pytest

import expwave as ew
from expwave import _core

DPS = 30
PHI_C, PHI_F = mp.mpf("0.64"), mp.mpf("0.49")
FORMS = ("carnahan-starling", "torquato")
#: log-spaced solid fractions up to the largest double below the maximum
PHIS = list(np.geomspace(1e-10, 0.6, 21)) + [0.63, 0.6399, float(np.nextafter(0.64, 0))]


# ---- the reference, in multiple precision ---------------------------------

def mp_g0(phi, form):
    phi = mp.mpf(phi)
    if form == "torquato" and phi > PHI_F:
        return (1 - PHI_F / 2) / (1 - PHI_F) ** 3 * (PHI_C - PHI_F) / (PHI_C - phi)
    return (1 - phi / 2) / (1 - phi) ** 3


def mp_Z(phi, e, form):
    return 1 + 2 * (1 + mp.mpf(e)) * mp.mpf(phi) * mp_g0(phi, form)


def mp_K(phi, e, g, form):
    """[Z + (gamma - 1) Z^2 + phi dZ/dphi]/gamma, dZ/dphi by mpmath's
    numerical differentiation (one-sided at Torquato's kink)."""
    g = mp.mpf(g)
    Z = mp_Z(phi, e, form)
    side = -1 if (form == "torquato" and mp.mpf(phi) == PHI_F) else 0
    dZ = mp.diff(lambda p: mp_Z(p, e, form), mp.mpf(phi), direction=side)
    return (Z + (g - 1) * Z ** 2 + mp.mpf(phi) * dZ) / g


def mp_G(phi, form):
    """int_0^phi g_0 by quadrature (split at the kink)."""
    phi = mp.mpf(phi)
    pts = [0, phi] if not (form == "torquato" and phi > PHI_F) else [0, PHI_F, phi]
    return mp.quad(lambda s: mp_g0(s, form), pts)


def mp_G_closed(p, form):
    """The closed form of int_0^p g_0 (test_closed_form_integral_of_g0)."""
    p = mp.mpf(p)
    if form == "torquato" and p > PHI_F:
        gf = (1 - PHI_F / 2) / (1 - PHI_F) ** 3
        return PHI_F * (4 - 3 * PHI_F) / (4 * (1 - PHI_F) ** 2) + gf * (
            PHI_C - PHI_F) * mp.log((PHI_C - PHI_F) / (PHI_C - p))
    return p * (4 - 3 * p) / (4 * (1 - p) ** 2)


def mp_isentrope(phi0, r, e, g, form):
    """T/T_0 from d ln T/d ln rho = (gamma - 1) Z, integrated by quadrature."""
    phi0, r, g = mp.mpf(phi0), mp.mpf(r), mp.mpf(g)
    b = 2 * (1 + mp.mpf(e))
    return r ** (g - 1) * mp.exp((g - 1) * b * (mp_G(r * phi0, form) - mp_G(phi0, form)))


def mp_escape(phi0, e, g, form, upper=None):
    """int_0^upper (c/phi) dphi along the isentrope through (phi0, T_0),
    c = sqrt(T K), upper = phi0 for the escape speed. Tanh-sinh quadrature
    in w, phi = upper w^m with m = 4/(gamma - 1), which turns the endpoint
    singularity phi^((gamma-3)/2) into w (the C code uses m = 2/(gamma - 1))."""
    phi0 = mp.mpf(phi0)
    upper = phi0 if upper is None else mp.mpf(upper)
    b, g1 = 2 * (1 + mp.mpf(e)), mp.mpf(g) - 1
    G0, m = mp_G_closed(phi0, form), 4 / g1

    def integrand(w):
        if w == 0:
            return mp.mpf(0)
        p = upper * w ** m
        T = (p / phi0) ** g1 * mp.exp(g1 * b * (mp_G_closed(p, form) - G0))
        return mp.sqrt(T * mp_K(p, e, g, form)) * m / w

    pts = [0, 1]
    if form == "torquato" and upper > PHI_F:
        # the peak of width ~ phi_c - upper at the upper end near the pole
        wu, ks = PHI_C - upper, []
        while PHI_C - wu * 10 ** (len(ks) + 1) > PHI_F:
            ks.append(PHI_C - wu * 10 ** (len(ks) + 1))
        pts = [0, (PHI_F / upper) ** (1 / m)] + [(p / upper) ** (1 / m) for p in ks[::-1]] + [1]
    return mp.quad(integrand, pts)


def rel(a, b):
    return abs(mp.mpf(a) - b) / abs(b)


# ---- g_0 ------------------------------------------------------------------

def test_g0_printed_values():
    """The values of the issue, rounded as printed."""
    for phi, printed, digits in ((0.05, 1.137, 3), (0.1, 1.30, 2), (0.3, 2.48, 2),
                                 (0.5, 6.0, 1)):
        assert round(float(ew.g0(phi)), digits) == printed


@pytest.mark.parametrize("form", FORMS)
def test_g0_against_mpmath(form):
    with mp.workdps(DPS):
        for phi in PHIS:
            assert rel(ew.g0(phi, form), mp_g0(phi, form)) < 4e-16, phi


def test_torquato_is_carnahan_starling_below_freezing():
    phi = np.linspace(0.0, _core.PHI_FREEZING, 50)
    assert np.array_equal(ew.g0(phi, "torquato"), ew.g0(phi))
    above = np.linspace(0.5, 0.639, 20)
    assert np.all(ew.g0(above, "torquato") > ew.g0(above))


# ---- the equation of state ------------------------------------------------

@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("e,gamma", [(0.9, 5 / 3), (0.7, 1.2), (1.0, 4 / 3)])
def test_eos_against_mpmath(form, e, gamma):
    T = 0.37
    with mp.workdps(DPS):
        for phi in PHIS[::2] + [0.49, 0.5]:
            P, c, sink = ew.dense_eos(phi, T, e, gamma, form)
            Z = mp_Z(phi, e, form)
            assert rel(P, Z * mp.mpf(T)) < 1e-15, phi
            assert rel(c, mp.sqrt(mp.mpf(T) * mp_K(phi, e, gamma, form))) < 1e-14, phi
            assert rel(sink, mp_g0(phi, form) * mp.mpf(T) ** 1.5) < 1e-15, phi


def test_dilute_limit_is_exact():
    for gamma in np.linspace(1.01, 5 / 3, 9):
        P, c, sink = ew.dense_eos(0.0, 2.0, 0.8, gamma)
        assert (P, c, sink) == (2.0, np.sqrt(2.0), 2.0 * np.sqrt(2.0))
        assert ew.dense_escape_speed(0.0, 0.8, gamma) == 2.0 / (gamma - 1.0)
    # Z - 1 = 2 (1 + e) phi g_0 -> 2 (1 + e) phi
    phi = np.geomspace(1e-12, 1e-6, 5)
    P, _, _ = ew.dense_eos(phi, 1.0, 0.8, 1.4)
    assert np.allclose((P - 1.0) / phi, 3.6, rtol=1e-5)
    # U_esc = 2/(gamma - 1) (1 + O(phi0^2)): the first-order terms cancel
    phi = np.geomspace(1e-6, 1e-2, 5)
    for e in (0.1, 0.8):
        U = ew.dense_escape_speed(phi, e, 1.4) / 5.0 - 1.0
        assert np.all(np.abs(U) <= 0.3 * phi ** 2 + 1e-13), (e, U / phi ** 2)


def test_isentrope_against_mpmath():
    with mp.workdps(DPS):
        for form in FORMS:
            for phi0 in (0.01, 0.3, 0.55, 0.635):
                for r in (1e-6, 0.2, 0.7, 0.95):
                    got = ew.dense_isentrope(phi0, r, 0.9, 1.3, form)
                    assert rel(got, mp_isentrope(phi0, r, 0.9, 1.3, form)) < 1e-13
        assert ew.dense_isentrope(0.4, 1.0, 0.9, 1.3) == 1.0
        assert ew.dense_isentrope(0.0, 0.5, 0.9, 1.3) == 0.5 ** (1.3 - 1.0)


# ---- the escape speed -----------------------------------------------------

@pytest.mark.parametrize("form", FORMS)
def test_escape_speed_against_mpmath(form):
    with mp.workdps(DPS):
        for phi0, e, gamma in ((1e-4, 0.9, 5 / 3), (0.05, 0.9, 1.31376952429),
                               (0.3, 0.8, 1.2), (0.55, 1.0, 4 / 3), (0.63, 0.9, 1.05)):
            v, err = ew.dense_escape_speed(phi0, e, gamma, form, return_error=True)
            want = mp_escape(phi0, e, gamma, form)
            assert rel(v, want) < 1e-12, (phi0, v, want)
            assert 0 <= err < 1e-11 * v


def test_escape_speed_and_fan_at_the_torquato_pole():
    """Up to the largest double below phi_c = 0.64, where g_0 is 1e16: the
    peak of the integrand at the initial state (width phi_c - phi0) is
    integrated in v = ln((phi_c - phi)/(phi_c - phi0)) (docs/closure.md 9.5);
    u + U_esc = int_0^rho c/rho drho inside the fan's layer near its head
    (to the rounding of rho there, whose error c/rho amplifies)."""
    e, gamma = 0.9, 5 / 3
    with mp.workdps(20):
        for phi0 in (float(np.nextafter(0.64, 0)),):
            v, err = ew.dense_escape_speed(phi0, e, gamma, "torquato", return_error=True)
            want = mp_escape(phi0, e, gamma, "torquato")
            assert rel(v, want) < 1e-12, (phi0, v, want)
            assert 0 <= err < 1e-11 * v
        phi0 = 0.64 - 1e-8
        U = ew.dense_escape_speed(phi0, e, gamma, "torquato")
        head = float(ew.dense_eos(phi0, 1.0, e, gamma, "torquato").c)
        xi = np.array([0.0, 0.3 * head, (1 - 1e-6) * head])
        rho, u, P = ew.dense_rarefaction(xi, phi0, e, gamma, "torquato")
        assert np.all(np.isfinite(P)) and np.all(np.diff(rho) > 0) and np.all(np.diff(u) > 0)
        assert rho[1] * phi0 > PHI_F                   # two points above the kink
        for r, w, x in zip(rho, u, xi):
            want = mp_escape(phi0, e, gamma, "torquato", upper=r * phi0)
            assert abs(w + U - want) < 1e-10 * U + 4 * max(x, 0) * 2.3e-16, (r, w + U, want)


def test_coefficients_solid_fraction():
    c0 = ew.coefficients(0.9, 0.5)
    for none in (None, 0, 0.0):
        c = ew.coefficients(0.9, 0.5, solid_fraction=none)
        assert type(c) is ew.Coefficients and c == c0
    c = ew.coefficients(0.9, 0.5, solid_fraction=0.3)
    assert isinstance(c, ew.DenseCoefficients)
    assert {k: getattr(c, k) for k in c0.as_dict()} == c0.as_dict()
    P, a, sink = ew.dense_eos(0.3, 1.0, 0.9, c.gamma)
    assert (c.Z, c.sound_speed, c.sink_factor, c.g0) == (P, a, sink, ew.g0(0.3))
    assert c.escape_speed == ew.dense_escape_speed(0.3, 0.9, c.gamma)
    # arrays broadcast; phi = 0 in an array is the dilute U_esc
    c = ew.coefficients([0.9, 0.8], 0.5, solid_fraction=[[0.0], [0.5]], g0_form="torquato")
    assert c.Z.shape == (2, 2) and np.all(c.Z[0] == 1.0)
    assert np.array_equal(c.escape_speed[0], c.U_esc[0])
    assert np.all(c.escape_speed[1] < c.U_esc[1])


def test_coefficients_solid_fraction_invalid_closure():
    """gamma < 1 (an invalid closure): no sound speed or escape speed, but Z
    and the sink, which do not depend on gamma."""
    with pytest.warns(ew.ClosureWarning):
        c = ew.coefficients(0.7, -0.9, relax_min=0.0, solid_fraction=0.3)
    assert not (1.0 < c.gamma <= 5 / 3)
    assert np.isnan(c.sound_speed) and np.isnan(c.escape_speed)
    assert c.Z == pytest.approx(1 + 2 * 1.7 * 0.3 * ew.g0(0.3), rel=1e-15)
    assert c.sink_factor == ew.g0(0.3)


# ---- the centred rarefaction ----------------------------------------------

@pytest.mark.parametrize("form", FORMS)
def test_rarefaction_invariants(form):
    """u + c = xi and u + U_esc = int_0^rho (c/rho) drho (the Riemann
    invariant, by mpmath), P = rho (T/T_0) Z on the isentrope."""
    phi0, e, gamma = 0.58, 0.9, 1.4
    U = ew.dense_escape_speed(phi0, e, gamma, form)
    head = ew.dense_eos(phi0, 1.0, e, gamma, form).c
    xi = np.linspace(-U, head, 7)[1:-1]
    rho, u, P = ew.dense_rarefaction(xi, phi0, e, gamma, form)
    assert np.all(np.diff(rho) > 0) and np.all(np.diff(u) > 0)
    T = ew.dense_isentrope(phi0, rho, e, gamma, form)
    Pe, c, _ = ew.dense_eos(rho * phi0, T, e, gamma, form)
    assert np.allclose(u + c, xi, rtol=0, atol=1e-12)
    assert np.allclose(P, rho * Pe, rtol=1e-14, atol=0)
    with mp.workdps(20):
        for r, v in zip(rho[::2], u[::2]):
            want = mp_escape(phi0, e, gamma, form, upper=r * phi0)
            assert rel(v + U, want) < 1e-11


def test_rarefaction_plateau_at_torquato_kink():
    """Torquato's g_0 has a kink at phi_f = 0.49, so c jumps there: the fan
    holds the state phi_f over the xi-interval of the jump."""
    phi0, e, gamma = 0.6, 0.9, 1.4
    r_f = _core.PHI_FREEZING / phi0
    T_f = ew.dense_isentrope(phi0, r_f, e, gamma, "torquato")
    c_lo = ew.dense_eos(_core.PHI_FREEZING, T_f, e, gamma, "torquato").c
    c_hi = ew.dense_eos(np.nextafter(_core.PHI_FREEZING, 1), T_f, e, gamma, "torquato").c
    assert c_hi > 1.02 * c_lo
    U = ew.dense_escape_speed(phi0, e, gamma, "torquato")
    xi = np.linspace(-U, 2 * c_hi, 4001)
    s = ew.dense_rarefaction(xi, phi0, e, gamma, "torquato")
    on = np.abs(s.rho - r_f) < 1e-12
    assert np.ptp(s.u[on]) == 0.0
    u_f = s.u[on][0]
    inside = (xi > u_f + c_lo + 1e-9) & (xi < u_f + c_hi - 1e-9)
    assert inside.sum() > 5 and np.all(on[inside])
    assert np.all(np.diff(s.rho) >= 0) and np.all(np.diff(s.u) >= 0)


def test_rarefaction_limits():
    U = ew.dense_escape_speed(0.3, 0.9, 1.4)
    head = ew.dense_eos(0.3, 1.0, 0.9, 1.4).c
    Z = ew.dense_eos(0.3, 1.0, 0.9, 1.4).P
    s = ew.dense_rarefaction([-U - 1.0, -U, head, head + 1.0], 0.3, 0.9, 1.4)
    assert list(s.rho) == [0.0, 0.0, 1.0, 1.0] and list(s.P) == [0.0, 0.0, Z, Z]
    assert list(s.u) == [-U, -U, 0.0, 0.0]
    # phi0 = 0: the classical fan, u = 2 (xi - 1)/(gamma + 1), P = rho^gamma
    xi = np.linspace(-4.9, 0.9, 8)
    s = ew.dense_rarefaction(xi, 0.0, 0.9, 1.4)
    assert np.allclose(s.u, 2 * (xi - 1) / 2.4, rtol=0, atol=1e-13)
    assert np.allclose(s.P, s.rho ** 1.4, rtol=1e-13, atol=0)


# ---- the range and bad input ----------------------------------------------

def test_range_comes_from_c():
    assert ew.SOLID_FRACTION_MAX == _core.SOLID_FRACTION_MAX == _core.PHI_RCP == 0.64
    assert ew.G0_FORMS == {"carnahan-starling": 0, "torquato": 1}
    with pytest.raises(ValueError, match=r"solid_fraction must be finite and in \[0, 0.64\)"):
        ew.coefficients(0.9, solid_fraction=ew.SOLID_FRACTION_MAX)


@pytest.mark.parametrize("kwargs,match", [
    ({"solid_fraction": -0.1}, r"solid_fraction .*\[0, 0.64\), got -0.1"),
    ({"solid_fraction": np.nan}, "solid_fraction"),
    ({"solid_fraction": [0.1, 0.7]}, r"got 0.7"),
    ({"solid_fraction": 0.1, "g0_form": "lun"}, "g0_form must be one of"),
])
def test_coefficients_bad_solid_fraction(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ew.coefficients(0.9, **kwargs)
    with pytest.raises(TypeError):
        ew.coefficients(0.9, solid_fraction="0.1")


def test_ufuncs_nan_outside_the_domain():
    with pytest.warns(RuntimeWarning, match="invalid value"):
        assert np.isnan(ew.g0(0.64))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.isnan(ew.g0(np.nan))                  # NaN in: quiet
        out = ew.dense_eos([0.1, 0.2], 1.0, 0.9, 1.4)   # valid: quiet
        assert np.all(np.isfinite(out.P))
    with ew.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.all(np.isnan(ew.dense_eos(0.1, -1.0, 0.9, 1.4)))


@pytest.mark.parametrize("call,match", [
    (lambda: ew.g0(0.7), r"g0: phi must be in \[0, 0.64\), got 0.7"),
    (lambda: ew.dense_eos(0.1, -1.0, 0.9, 1.4), r"dense_eos: T must be in \[0, inf\)"),
    (lambda: ew.dense_eos(0.1, 1.0, 0.0, 1.4), r"dense_eos: e must be in \(0, 1\]"),
    (lambda: ew.dense_eos(0.1, 1.0, 0.9, 1.8), r"dense_eos: gamma must be in \(1, 5/3\]"),
    (lambda: ew.dense_isentrope(0.1, 1.5, 0.9, 1.4), r"rho must be in \[0, 1\], got 1.5"),
])
def test_checked_mode_names_the_argument(call, match):
    with ew.errstate(invalid="raise"), pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize("call,exc,match", [
    (lambda: ew.g0(0.1, form="lun"), ValueError, "form must be one of"),
    (lambda: ew.g0("a"), TypeError, "g0: phi must be real"),
    (lambda: ew.dense_escape_speed(0.64, 0.9, 1.4), ValueError, r"phi0 .*\[0, 0.64\)"),
    (lambda: ew.dense_escape_speed(0.3, 1.2, 1.4), ValueError, r"e .*\(0, 1\]"),
    (lambda: ew.dense_escape_speed(0.3, 0.9, 1.0), ValueError, "gamma"),
    (lambda: ew.dense_rarefaction(np.nan, 0.3, 0.9, 1.4), ValueError, "xi must not be NaN"),
    (lambda: ew.dense_rarefaction(0.0, -0.3, 0.9, 1.4), ValueError, "phi0"),
    (lambda: ew.dense_rarefaction("x", 0.3, 0.9, 1.4), TypeError, "xi"),
])
def test_bad_input(call, exc, match):
    with pytest.raises(exc, match=match):
        call()


def test_closed_form_integral_of_g0():
    """The reference's closed form of int g_0 (used by mp_escape) against
    quadrature."""
    with mp.workdps(DPS):
        for form in FORMS:
            for phi in (0.1, 0.45, 0.52, 0.635):
                assert rel(mp_G_closed(phi, form), mp_G(phi, form)) < mp.mpf(10) ** (5 - DPS)


def test_dense_coefficients_is_a_dataclass_of_coefficients():
    names = [f.name for f in dataclasses.fields(ew.DenseCoefficients)]
    assert names[:len(dataclasses.fields(ew.Coefficients))] == [
        f.name for f in dataclasses.fields(ew.Coefficients)]
    assert names[-6:] == ["solid_fraction", "g0", "Z", "sound_speed", "sink_factor",
                          "escape_speed"]
