"""Speed of the composite ufuncs against the NumPy expression of the same formula.

For velocity (42), density (43), density_simple (45) and pressure (46)-(47)
this times the expwave ufunc and a plain NumPy expression of the same
formula (written below, with expm1 where it matters), on 1e3, 1e5 and 1e7
points, contiguous and strided (every other element of a twice longer
array), single-threaded, as the median of repeated runs in this process.
It prints throughput, the ratio NumPy time / expwave time, the largest
relative difference between the two, and the largest relative error of each
against the formula in 50-digit mpmath on a subsample, so that the speed is
compared at equal or better accuracy.

Not a test: run it with ``python benchmarks/bench_ufuncs.py`` or
``make bench``. Writes ``benchmarks/results/bench_ufuncs.txt``.
"""
from __future__ import annotations

import pathlib
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE.parent / "tests"))

import expwave as ew  # noqa: E402

G, D = 5.0 / 3.0, 0.7


# --- the same formulas as plain NumPy expressions ---------------------------

def _U_dU(x, g):
    em = np.expm1(x)
    U = em / (g * (g - 1) * np.exp(2 * x) * (-np.expm1(x / (2 * g))))
    b = x / (2 * g)
    dU = U * (np.exp(x) / em - 2 - np.exp(b) / (2 * g * np.expm1(b)))
    return em, U, dU


def np_velocity(t, h, g, d):
    x, tm = d * h, d * t
    em = np.expm1(x)
    U = em / (g * (g - 1) * np.exp(2 * x) * (-np.expm1(x / (2 * g))))
    u = U * (1 - (em / tm) ** ((g - 1) / (g + 1)))
    return np.where(x < np.log1p(tm), u, 0.0)


def np_density(t, h, g, d):
    x, tm = d * h, d * t
    em, U, dU = _U_dU(x, g)
    eta = em / tm
    inv = (1 + dU * (1 - eta) * tm
           - (eta ** (-2 / (g + 1)) - 1) * ((g - 1) / 2 * U * np.exp(x)
                                            + (g + 1) / 2 * em * dU))
    return np.where(x < np.log1p(tm), 1 / inv, 1.0)


def np_density_simple(t, h, g, d):
    x, tm = d * h, d * t
    em, U, dU = _U_dU(x, g)
    return np.where(x < np.log1p(tm), 1 / (1 + dU * (tm - em)), 1.0)


def np_pressure(t, h, g, d):
    x, tm = d * h, d * t
    em, U, dU = _U_dU(x, g)
    rho = 1 / (1 + dU * (tm - em))
    S = np.exp(x) + 2 / (g - 1) / dU * (1 - rho ** ((g - 1) / 2))
    return np.where(x < np.log1p(tm), rho ** g / S ** 2, (1 + tm) ** -2.0)


FUNCS = [("velocity", ew.velocity, np_velocity),
         ("density", ew.density, np_density),
         ("density_simple", ew.density_simple, np_density_simple),
         ("pressure", ew.pressure, np_pressure)]


def _points(n, rng):
    tm = 10.0 ** rng.uniform(-2, 6, n)
    t = tm / D
    h = ew.wave_head(t, D) * rng.uniform(0.0, 1.0, n)
    return t, h


def _median_time(f, args, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f(*args)
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def _max_rel(a, b):
    with np.errstate(all="ignore"):
        r = np.abs(a - b) / np.abs(b)
    return float(np.nanmax(np.where(b == 0, np.abs(a), r)))


def _mp_errors(name, ours, ref_np, rng, n=200):
    import mp_analytic as R
    t, h = _points(n, rng)
    ref = np.array([float(getattr(R, name)(a, b, G, D)) for a, b in zip(t, h)])
    return _max_rel(ours(t, h, G, D), ref), _max_rel(ref_np(t, h, G, D), ref)


def main():
    rng = np.random.default_rng(1)
    lines = []

    def out(s=""):
        print(s, flush=True)
        lines.append(s)

    out(f"expwave composite ufuncs vs the NumPy expression of the same formula "
        f"(gamma = 5/3, delta = {D}); SIMD width of the expwave loop: "
        f"{ew._core.analytic_simd()} bits")
    out(f"{'function':15s} {'n':>9s} {'layout':>10s} {'expwave Mpt/s':>14s} "
        f"{'numpy Mpt/s':>12s} {'ratio':>6s} {'max rel diff':>13s}")
    for name, ours, ref in FUNCS:
        for n in (10 ** 3, 10 ** 5, 10 ** 7):
            repeat = {10 ** 3: 201, 10 ** 5: 21, 10 ** 7: 5}[n]
            t, h = _points(n, rng)
            for layout in ("contiguous", "strided"):
                if layout == "strided":
                    T2, H2 = np.empty(2 * n), np.empty(2 * n)
                    T2[::2], H2[::2] = t, h
                    args = (T2[::2], H2[::2], G, D)
                else:
                    args = (t, h, G, D)
                a = ours(*args)
                b = ref(*args)
                to = _median_time(ours, args, repeat)
                tr = _median_time(ref, args, repeat)
                out(f"{name:15s} {n:9d} {layout:>10s} {n / to / 1e6:14.1f} "
                    f"{n / tr / 1e6:12.1f} {tr / to:6.2f} {_max_rel(a, b):13.2e}")
                del a, b
    out()
    out("max relative error against 50-digit mpmath on 200 points (same sampling):")
    for name, ours, ref in FUNCS:
        eo, er = _mp_errors(name, ours, ref, rng)
        out(f"  {name:15s} expwave {eo:9.2e}   numpy expression {er:9.2e}")
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "bench_ufuncs.txt").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
