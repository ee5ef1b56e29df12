"""Property-based tests (hypothesis) of Scene inputs in SI and of sweep grids."""
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import expwave as ew
from helpers import log_uniform as _log_uniform

SETTINGS = settings(max_examples=40, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def _close(a, b, rel=1e-12):
    return math.isclose(a, b, rel_tol=rel, abs_tol=0.0)


scenes = st.fixed_dictionaries(dict(
    e=st.floats(0.5, 1.0),
    diameter=_log_uniform(1e-6, 1e-1),
    particle_density=_log_uniform(100.0, 2e4),
    solid_fraction=st.floats(1e-4, 0.6),
    temperature=_log_uniform(1e-8, 1e2),
))


@SETTINGS
@given(scenes)
def test_scene_si_is_consistent(kw):
    s = ew.Scene(**kw)
    d, rho_p, nu = kw["diameter"], kw["particle_density"], kw["solid_fraction"]
    assert _close(s.particle_mass, rho_p * math.pi * d ** 3 / 6.0)
    # the temperature and the sound speed describe the same scene
    s2 = ew.Scene(**dict(kw, temperature=None, sound_speed=s.sound_speed))
    assert _close(s2.temperature, s.temperature, 1e-10)
    assert _close(s.unit_velocity, s.unit_length / s.unit_time, 1e-12)
    for name in ("sound_speed", "unit_length", "unit_time", "unit_mass",
                 "mean_free_path", "number_density"):
        v = getattr(s, name)
        assert math.isfinite(v) and v > 0.0, (name, v)


@SETTINGS
@given(scenes, st.floats(1e-3, 1e3))
def test_scene_scales_with_temperature(kw, factor):
    # lengths do not depend on the temperature; times scale as T^-1/2
    a = ew.Scene(**kw)
    b = ew.Scene(**dict(kw, temperature=kw["temperature"] * factor))
    assert _close(b.unit_length, a.unit_length, 1e-12)
    assert _close(b.unit_time, a.unit_time / math.sqrt(factor), 1e-10)


@SETTINGS
@given(scenes, st.sampled_from(["diameter", "particle_density", "temperature"]),
       st.sampled_from([0.0, -1.0, math.nan, math.inf]))
def test_scene_rejects_bad_si_values(kw, name, bad):
    with pytest.raises(ValueError, match=name):
        ew.Scene(**dict(kw, **{name: bad}))


@SETTINGS
@given(scenes, st.lists(st.floats(-2.0, 3.0), min_size=1, max_size=4, unique=True),
       st.floats(-9.0, -1.0))
def test_scene_plan_follows_the_rule_table(kw, logt, logrtol):
    """The chooser runs nothing and is a function of (scene, times, rtol):
    per time, the first model meets rtol a priori or none does, every model
    listed applies there, and the rest follow by prior."""
    import warnings
    from expwave import scene as sc
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s = ew.Scene(**kw)
    td, rtol = 10.0 ** np.sort(np.asarray(logt)), 10.0 ** logrtol
    plan = sc.choose(s, td, rtol)
    assert plan.order == sc.choose(s, td, rtol).order
    rows = {r.model: r for r in sc.RULES}
    for k, order in enumerate(plan.order):
        assert order, k
        for m, prior in order:
            assert bool(np.asarray(rows[m].applies(s, td))[k])
            assert prior == float(np.asarray(rows[m].prior(s, td, rtol))[k])
        first_meets = order[0][1] <= rtol
        assert first_meets or all(p > rtol for _, p in order)
        rest = [p for _, p in order[1:]] if first_meets else [p for _, p in order]
        assert rest == sorted(rest)


axes = st.dictionaries(st.sampled_from(["a", "b", "c"]),
                       st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=3, unique=True),
                       min_size=1, max_size=3)


def _f(**kw):
    return {"y": sum((i + 1) * v for i, (_, v) in enumerate(sorted(kw.items())))}


@settings(max_examples=25, deadline=None)
@given(axes)
def test_sweep_grid_order_and_shape(grid):
    ds = ew.sweep(_f, grid, progress=False)
    names = list(grid)
    assert ds["y"].dims == tuple(names)
    assert ds["y"].shape == tuple(len(grid[n]) for n in names)
    for idx in np.ndindex(*ds["y"].shape):
        point = {n: grid[n][i] for n, i in zip(names, idx)}
        assert ds["y"].values[idx] == _f(**point)["y"]
    assert ds.attrs["tasks"] == int(np.prod(ds["y"].shape))
    assert ds.attrs["failed"] == 0


@SETTINGS
@given(scenes, _log_uniform(1e-3, 1e3), st.floats(0.1, 10.0))
def test_gravity_units_and_the_free_fall_of_a_half_space(kw, g, t):
    """g~ = g/(a_0^2 n_0 sigma^2) (docs/scenes.md); without a floor the answer
    is the g = 0 one shifted by g t^2/2 and g t, at any scene."""
    import warnings
    kw = dict(kw, e=1.0)                               # delta = 0: the exact (13)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        s0 = ew.Scene(**kw)
        g_units = g / (s0.sound_speed ** 2 * s0.number_density * kw["diameter"] ** 2)
        if g_units > ew.solver.GRAVITY_RANGE[1]:
            with pytest.raises(ValueError, match="gravity"):
                ew.Scene(**kw, gravity=g)
            return
        s = ew.Scene(**kw, gravity=g)
        ts = t * s.unit_time
        r, r0 = s.solve(ts, model="exact"), s0.solve(ts, model="exact")
    assert _close(s.g, g_units, 1e-11)
    assert s.gravity_mode == "free fall"
    assert np.array_equal(r.kinetic, r0.kinetic)
    assert _close(float(r.front[0]), float(r0.front[0]) + 0.5 * s.g * t ** 2, 1e-12)
    assert np.allclose(r.u, r0.u + s.g * t, rtol=1e-13, atol=1e-13 * s.g * t)
