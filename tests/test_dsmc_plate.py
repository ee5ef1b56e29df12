"""The vibrating floor of the particle simulation (docs/dsmc.md, "A vibrating
floor"): the contact search against a brute-force scan, the still plate as
the wall, the energy and momentum balances, the periodic state of an
inelastic layer, its period averages, and bad input.

The plate is at x = L + A sin(omega t), at the large-x end of the layer
(x grows from the vacuum into the gas); gravity g points toward it.
"""
import math

import numpy as np
import pytest

from expwave import _core, dsmc, load


def _plate_f(s, L, A, f, g, t0, x0, v0):
    return x0 + v0 * s + 0.5 * g * s * s - (L + A * np.sin(2.0 * np.pi * f * (t0 + s)))


def _random_flights(n, seed):
    """Random plates (Gamma up to 20), parabolas starting below the plate
    (some within rounding of it), steps up to several periods."""
    rng = np.random.default_rng(seed)
    for i in range(n):
        L = rng.uniform(1.0, 20.0)
        A = 0.0 if i % 10 == 0 else rng.uniform(0.0, 1.0)
        f, g = rng.uniform(0.05, 3.0), rng.uniform(0.1, 3.0)
        t0, dt = rng.uniform(0.0, 200.0), rng.uniform(0.0, 3.0)
        gap = 0.0 if i % 7 == 0 else rng.exponential(0.3)
        x0 = L + A * math.sin(2.0 * math.pi * f * t0) - gap
        yield L, A, f, g, t0, x0, rng.normal(0.0, 2.0), dt


def test_root_is_the_first_crossing_of_a_fine_scan():
    # the scan's first sample at or beyond the plate bounds the first root
    # from above: the search must not return a later root.  It may find one
    # between samples that the scan stepped over (a graze): then f(s) = 0
    flights = np.array(list(_random_flights(300, 11)))
    L, A, f, g, t0, x0, v0, dt = flights.T
    roots = np.array([_core.dsmc_plate_root(*row) for row in flights])
    grid = np.linspace(0.0, 1.0, 20001)[None, :] * dt[:, None]
    F = _plate_f(grid, *(q[:, None] for q in (L, A, f, g, t0, x0, v0)))
    hit = F[:, 1:] >= 0.0
    first = np.where(hit.any(axis=1), grid[np.arange(len(dt)), 1 + np.argmax(hit, axis=1)],
                     np.inf)
    scale = 1e-12 * (L + A + np.abs(v0) * dt + g * dt * dt)
    ok = np.isfinite(roots)
    assert ok.sum() > 100 and (~ok).sum() > 20
    assert np.all(roots[ok] >= 0.0) and np.all(roots[ok] <= dt[ok])
    resid = _plate_f(roots[ok], L[ok], A[ok], f[ok], g[ok], t0[ok], x0[ok], v0[ok])
    assert np.all(np.abs(resid) <= 1e-9 * (1.0 + L[ok]))
    # never later than the scan's first crossing ...
    assert np.all(roots <= first + scale)
    # ... and where the scan sees no crossing, a root is a graze
    graze = ok & ~np.isfinite(first)
    assert np.all(np.max(F[graze], axis=1) > -1e-4)


def test_root_with_a_still_plate_is_the_quadratic():
    rng = np.random.default_rng(5)
    for _ in range(300):
        L, g, dt = 3.0, rng.uniform(0.1, 5.0), rng.uniform(0.0, 5.0)
        x0, v0 = L - rng.exponential(1.0), rng.normal(0.0, 2.0)
        s = _core.dsmc_plate_root(L, 0.0, 1.0, g, 7.0, x0, v0, dt)
        c = x0 - L
        want = (-v0 + math.sqrt(v0 * v0 - 2.0 * g * c)) / g
        if want <= dt:
            assert s == pytest.approx(want, rel=1e-12, abs=1e-13)
        else:
            assert s == math.inf


def test_root_refuses_bad_input():
    with pytest.raises(ValueError):
        _core.dsmc_plate_root(1.0, -0.1, 1.0, 1.0, 0.0, 0.5, 0.0, 1.0)
    with pytest.raises(ValueError):
        _core.dsmc_plate_root(1.0, 0.1, 1.0, 1.0, 0.0, math.nan, 0.0, 1.0)


KW = dict(layer=2.0, gravity=1.0, seed=7, threads=1, particles=400)


def test_zero_amplitude_is_the_wall_bit_for_bit():
    t = [0.0, 1.0, 2.5]
    a = dsmc(0.9, t=t, **KW)
    b = dsmc(0.9, t=t, bottom="plate", plate=(0.0, 1.3), **KW)
    for name in ("rho", "u", "X", "T_tr", "kinetic_total", "potential", "wall_impulse",
                 "dissipated", "collisions"):
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
    assert np.array_equal(b.injected, np.zeros(3))
    assert b.params["plate"] == (0.0, 1.3) and a.params["plate"] is None


def test_the_plates_search_on_a_still_floor_is_the_wall():
    # a still plate with a restitution a hair below 1 goes through the
    # plate's search and reflection (plate.c) instead of the wall's closed
    # form: the same cells and random numbers, contacts to rounding, so the
    # runs agree closely
    t = [0.0, 0.5, 1.0]
    a = dsmc(0.9, t=t, **KW)
    b = dsmc(0.9, t=t, bottom="plate", plate=(0.0, 1.0), wall_restitution=1.0 - 1e-12, **KW)
    assert b.wall_impulse[-1] > 1.0
    assert np.array_equal(a.collisions, b.collisions)
    assert np.allclose(b.wall_impulse, a.wall_impulse, rtol=1e-9, atol=0)
    assert np.allclose(b.kinetic_total, a.kinetic_total, rtol=1e-9, atol=0)
    assert np.allclose(b.X, a.X, rtol=0, atol=1e-9)
    assert 0.0 > b.injected[-1] > -1e-9 * a.kinetic_total[0]


@pytest.fixture(scope="module")
def elastic():
    # e = 1 gas on an elastic plate at Gamma = 4
    f = 1.0
    A = 4.0 / (2.0 * math.pi * f) ** 2
    return dsmc(1.0, t=np.linspace(0.0, 6.0, 13), bottom="plate", plate=(A, f), **KW)


def test_elastic_energy_balance_closes_to_rounding(elastic):
    # every contact changes (1/2) v^2 - g x by what `injected` records, and
    # collisions conserve energy: the balance is exact up to rounding
    w = elastic
    energy = w.kinetic_total + w.potential - w.injected
    assert np.ptp(w.injected) > 0.1 * w.kinetic_total[0]
    assert np.all(np.abs(w.dissipated) < 1e-12 * energy[0])
    assert np.allclose(energy, energy[0], rtol=1e-12, atol=0)


def test_momentum_balance_on_the_plate(elastic):
    w = elastic
    expected = w.wall_impulse - w.params["gravity"] * w.params["column"] * w.t
    assert np.allclose(w.momentum, expected, rtol=0, atol=1e-10 * w.params["column"])


def test_inelastic_energy_balance_with_a_lossy_plate():
    f = 1.0
    w = dsmc(0.9, t=[0.0, 2.0, 4.0], bottom="plate", plate=(4.0 / (2 * math.pi * f) ** 2, f),
             wall_restitution=0.5, **KW)
    energy = w.kinetic_total + w.potential + w.dissipated - w.injected
    assert w.dissipated[-1] > 0.0
    assert np.allclose(energy, energy[0], rtol=1e-12, atol=0)


@pytest.fixture(scope="module")
def driven():
    # e = 0.9, Gamma = 4, 20 periods, 10 outputs a period, 4 replicas
    f = 1.0
    A = 4.0 / (2.0 * math.pi * f) ** 2
    t = np.arange(201) * 0.1
    return dsmc(0.9, t=t, bottom="plate", plate=(A, f), replicas=4,
                **dict(KW, seed=2))


def test_the_driven_layer_balances_injection_and_dissipation(driven):
    p = driven.period_averages(periods=10)
    assert p["injected"] > 10 * p["injected_err"] > 0.0
    err = math.hypot(p["injected_err"], p["dissipated_err"])
    assert abs(p["injected"] - p["dissipated"]) < 4.0 * err
    # exact: per period, injected - dissipated is the change of the energy
    E = driven.kinetic_total + driven.potential
    assert (p["injected"] - p["dissipated"]) * 10 == pytest.approx(E[-1] - E[-101], abs=1e-9)


def test_period_averages_agree_with_the_diagnostics(driven):
    p = driven.period_averages(periods=5, height=0.5, rho_max=5.0)
    zc = driven.potential[-51:] / (driven.params["gravity"] * driven.params["column"])
    assert p["z_cm"] == pytest.approx(np.mean(zc), rel=0.02)
    assert p["z_cm"] == pytest.approx(np.mean(p["z_cm_periods"]), rel=1e-2)
    assert len(p["z_cm_periods"]) == 5 and p["z_cm_err"] > 0.0
    assert 0.0 < p["mass_above"] < driven.params["column"]
    assert p["mass_above"] > driven.period_averages(periods=5, height=1.0)["mass_above"]
    assert 0.0 <= p["fluidized"] <= driven.params["column"]
    assert np.all(p["rho_mean"] <= p["rho_peak"])
    assert np.all(np.diff(p["height"]) < 0)          # from the top to the plate
    assert set(p["repeat"]) == {1, 2, 3} and p["repeat"][1] >= 0.0


def test_period_averages_refuse_a_window_off_the_outputs(driven, elastic):
    with pytest.raises(ValueError, match="periods"):
        driven.period_averages(periods=0)
    with pytest.raises(ValueError, match="periods"):
        elastic.period_averages(25)                    # before t = 0
    off = dsmc(0.9, t=[0.0, 0.25, 1.3], bottom="plate", plate=(0.1, 1.0), **KW)
    with pytest.raises(ValueError, match="not an output time"):
        off.period_averages(periods=1)                 # starts at t = 0.3
    with pytest.raises(ValueError, match="plate"):
        dsmc(0.9, t=[0.5], **KW).period_averages()


def test_injected_saves_and_loads(elastic, tmp_path):
    path = tmp_path / "plate.npz"
    elastic.save(path)
    back = load(path)
    assert np.array_equal(back.injected, elastic.injected)
    assert tuple(back.params["plate"]) == elastic.params["plate"]
    assert np.array_equal(back.samples["injected"], elastic.samples["injected"])


@pytest.mark.parametrize("kw, match", [
    (dict(layer=None, plate=(0.1, 1.0)), "layer"),
    (dict(gravity=0.0, plate=(0.1, 1.0)), "gravity"),
    (dict(plate=(-0.1, 1.0)), "plate amplitude"),
    (dict(plate=(math.nan, 1.0)), "plate amplitude"),
    (dict(plate=(2e6, 1.0)), "plate amplitude"),
    (dict(plate=(0.1, 0.0)), "plate frequency"),
    (dict(plate=(0.1, -1.0)), "plate frequency"),
    (dict(plate=(0.1, math.inf)), "plate frequency"),
    (dict(plate=(0.1, 1.0), wall_restitution=1.5), "wall_restitution"),
    (dict(plate=(0.1, 1.0), wall_restitution=-0.1), "wall_restitution"),
    (dict(plate=(0.1, 1.0), wall_restitution=math.nan), "wall_restitution"),
])
def test_bad_plate_input_is_a_value_error(kw, match):
    args = dict(KW, bottom="plate")
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        dsmc(0.9, t=[0.1], **args)


def test_plate_arguments_belong_to_the_plate():
    with pytest.raises(ValueError, match="bottom='plate'"):
        dsmc(0.9, t=[0.1], plate=(0.1, 1.0), **KW)
    with pytest.raises(ValueError, match="bottom='plate'"):
        dsmc(0.9, t=[0.1], wall_restitution=0.5, **KW)
    for bad in (None, 0.1, (0.1,), (0.1, 1.0, 2.0)):
        with pytest.raises(TypeError, match="plate"):
            dsmc(0.9, t=[0.1], bottom="plate", plate=bad, **KW)


def test_limits_come_from_the_core():
    lim = _core.DSMC_LIMITS
    assert lim["wall_restitution"] == (0.0, 1.0)
    assert lim["plate_amplitude"][0] == 0.0 and lim["plate_frequency"][1] > 1e3
    assert _core.DSMC_DEFAULTS["wall_restitution"] == 1.0
    assert "plate" in _core.DSMC_BOTTOMS
