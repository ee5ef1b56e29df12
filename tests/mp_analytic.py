"""The analytic formulas of the paper in multiple precision (mpmath).

Each function takes Python floats (the exact binary values of the double
inputs), evaluates the formula as printed (with the corrections of
docs/errata.md) at a working precision large enough that no step loses digits, and
returns an mpf. Identities such as e^z - 1 = expm1(z) are used where they
only change how mpmath evaluates, not what.
"""
from __future__ import annotations

import mpmath as mp

BASE_DPS = 50


def _dps(*small):
    """Working digits: BASE_DPS plus the decades lost to cancellation in
    quantities of size `small` (e.g. x, tau - 1, 1 - h/H)."""
    extra = 0
    for s in small:
        s = abs(mp.mpf(s))
        if 0 < s < 1:
            extra = max(extra, int(-mp.log10(s)) + 1)
    return BASE_DPS + extra + 10


def U(x, g):
    """(41a) with c = 1."""
    x, g = mp.mpf(x), mp.mpf(g)
    if x == 0:
        return -2 / (g - 1)
    return mp.expm1(x) / (g * (g - 1) * mp.exp(2 * x) * (-mp.expm1(x / (2 * g))))


def dU(x, g):
    """U'(x) from d/dx log|U| = e^x/(e^x-1) - 2 - e^b/(2 gamma (e^b-1))."""
    x, g = mp.mpf(x), mp.mpf(g)
    if x == 0:
        return U(0, g) * (-mp.mpf(3) / 2 - 1 / (4 * g))
    b = x / (2 * g)
    v = mp.exp(x) / mp.expm1(x) - 2 - mp.exp(b) / (2 * g * mp.expm1(b))
    return U(x, g) * v


def _scaled(t, h, d):
    t, h, d = mp.mpf(t), mp.mpf(h), mp.mpf(d)
    return d * h, d * t


def ahead(t, h, d):
    """True where h >= H(t) exactly."""
    t, h, d = mp.mpf(t), mp.mpf(h), mp.mpf(d)
    if d == 0:
        return h >= t
    return h * d >= mp.log1p(d * t)


def wave_head(t, d):
    with mp.workdps(_dps(d * t)):
        t, d = mp.mpf(t), mp.mpf(d)
        return t if d == 0 else mp.log1p(d * t) / d


def undisturbed_P(t, d):
    return (1 + mp.mpf(d) * mp.mpf(t)) ** -2


def _precision(t, h, g, d):
    x, tm = _scaled(t, h, d)
    H = wave_head(t, d)
    gap = 1 - mp.mpf(h) / H if H > 0 else 1
    return _dps(x if x else 1, tm if tm else 1, g - 1, gap if gap > 0 else 1)


def _eta(t, h, d):
    x, tm = _scaled(t, h, d)
    if d == 0:
        return mp.mpf(h) / mp.mpf(t)
    return mp.expm1(x) / tm


def velocity(t, h, g, d):
    """(42)."""
    if ahead(t, h, d):
        return mp.mpf(0)
    with mp.workdps(_precision(t, h, g, d)):
        g = mp.mpf(g)
        x, tm = _scaled(t, h, d)
        eta = _eta(t, h, d)
        return +(U(x, g) * (1 - eta ** ((g - 1) / (g + 1))))


def density(t, h, g, d):
    """(43)."""
    if ahead(t, h, d):
        return mp.mpf(1)
    with mp.workdps(_precision(t, h, g, d)):
        g = mp.mpf(g)
        x, tm = _scaled(t, h, d)
        eta = _eta(t, h, d)
        if eta == 0:
            return mp.mpf(0)
        u, up = U(x, g), dU(x, g)
        ex = mp.exp(x)
        inv = (1 + up * (1 - eta) * tm
               - (eta ** (-2 / (g + 1)) - 1)
               * ((g - 1) / 2 * u * ex + (g + 1) / 2 * mp.expm1(x) * up))
        return +(1 / inv)


def density_simple(t, h, g, d):
    """(45)."""
    if ahead(t, h, d):
        return mp.mpf(1)
    with mp.workdps(_precision(t, h, g, d)):
        g = mp.mpf(g)
        x, tm = _scaled(t, h, d)
        return +(1 / (1 + dU(x, g) * (tm - mp.expm1(x))))


def pressure(t, h, g, d):
    """(46) and (47) with rho_s^gamma."""
    if ahead(t, h, d):
        return undisturbed_P(t, d)
    with mp.workdps(_precision(t, h, g, d)):
        g = mp.mpf(g)
        x, tm = _scaled(t, h, d)
        up = dU(x, g)
        rho = 1 / (1 + up * (tm - mp.expm1(x)))
        S = mp.exp(x) + 2 / (g - 1) / up * (-mp.expm1((g - 1) / 2 * mp.log(rho)))
        return +(rho ** g / S ** 2)


def terminal_velocity(h, g, d):
    with mp.workdps(_dps(mp.mpf(h) * mp.mpf(d) or 1, g - 1)):
        return +U(mp.mpf(h) * mp.mpf(d), g)


def classical(t, h, g):
    """(13) with zeta = h/t."""
    t, h, g = mp.mpf(t), mp.mpf(h), mp.mpf(g)
    if h >= t:
        return mp.mpf(1), mp.mpf(0), mp.mpf(1)
    with mp.workdps(_dps(1 - h / t, g - 1)):
        z = h / t
        rho = z ** (2 / (g + 1))
        u = -2 / (g - 1) * (1 - z ** ((g - 1) / (g + 1)))
        return +rho, +u, +(rho ** g)


def head(t, h, g, d):
    """(35)-(36), c = 1, corrected (36c)."""
    if ahead(t, h, d):
        return mp.mpf(1), mp.mpf(0), undisturbed_P(t, d)
    with mp.workdps(_precision(t, h, g, d)):
        g = mp.mpf(g)
        x, tm = _scaled(t, h, d)
        tau = 1 + tm
        if d == 0:
            y = -2 / (g + 1) * (1 - mp.mpf(h) / mp.mpf(t))
        else:
            eps = (tm - mp.expm1(x)) / tau
            rho1 = 1 / (g * (g + 1) * (-mp.expm1(mp.log(tau) / (2 * g))))
            y = rho1 * eps
        rho = 1 + y
        P = rho ** g / tau ** 2 if rho > 0 else mp.nan
        return +rho, +(y / tau), +P


def tail(t, h, g, d):
    """(14)-(18) as printed, zeta = h/t."""
    if ahead(t, h, d):
        return mp.mpf(1), mp.mpf(0), undisturbed_P(t, d)
    t, h, g, d = (mp.mpf(v) for v in (t, h, g, d))
    with mp.workdps(_dps(1 - h / t, g - 1)):
        z = h / t
        Brho = (6 * g + 2) * d / (3 * g ** 2 + 2 * g - 1)
        Arho = (g + 1) * (3 - g) / (6 * g ** 2 + 4 * g - 2) * Brho
        Ap, Bp = g * Arho, g * Brho - 2 * d
        Au = -Arho / g - (g + 1) / (2 * g) * Brho
        Bu = -Arho / g
        lt = mp.log(t)
        rc = z ** (2 / (g + 1))
        uc = -2 / (g - 1) * (1 - z ** ((g - 1) / (g + 1)))
        Pc = rc ** g
        rho = rc + h * z ** (2 / (g + 1)) * (Arho + Brho * lt)
        u = uc + h * z ** ((g - 1) / (g + 1)) * (Au + Bu * lt)
        P = Pc + h * z ** (2 * g / (g + 1)) * (Ap + Bp * lt)
        return +rho, +u, +P
