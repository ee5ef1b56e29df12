"""The scene's floor: the solver's models in gravity on a floor, the vibrated
layer with Navier-Stokes, and the floor's restitution."""
import warnings

import numpy as np
import pytest

import expwave
from expwave import scene as sc
from expwave.errors import GravityWarning
from expwave.scene import Scene

DILUTE = dict(diameter=1e-3, particle_density=2500.0, solid_fraction=1e-3, temperature=0.01)


def quiet(*args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return Scene(*args, **kw)


def solve(s, t, **kw):
    """Scene.solve with every warning but GravityWarning silenced."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        warnings.simplefilter("error", GravityWarning)
        return s.solve(t, **kw)


@pytest.mark.parametrize("model", ["navier-stokes", "navier-stokes-relaxing"])
def test_navier_stokes_in_gravity_on_a_floor_runs_the_solver(model):
    s = quiet(0.9, **DILUTE, monolayers=4, gravity=0.05)
    assert s.gravity_mode == "floor" and s.model_refusal(model) is None
    td = np.array([0.5, 1.0])
    r = solve(s, td * s.unit_time, rtol=1e-2, model=model)
    transport, rotation = sc.SOLVER_MODELS[model]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sol = expwave.simulate(s.coefficients, td, rtol=1e-2, layer=4, gravity=s.g,
                               transport=transport, rotation=rotation)
    assert r.models == (model,) * 2 and "collapse" not in sol.info
    for n in ("kinetic", "potential", "top", "wall_impulse", "front"):
        assert np.array_equal(getattr(r, n), getattr(sol, n)), n
    # the gravity is in it: sum u dh = g L t - wall impulse, and the energy
    # is not the g = 0 layer's
    assert np.allclose(-r.momentum, s.g * 4 * td - r.wall_impulse, rtol=0, atol=1e-11)
    r0 = solve(quiet(0.9, **DILUTE, monolayers=4), td * s.unit_time, rtol=1e-2,
               model=model)
    assert not np.allclose(r.kinetic, r0.kinetic, rtol=1e-6)
    assert np.all(np.isfinite(r.stated_error)) and model in sc.GRAVITY_MODELS


def test_a_refusal_in_gravity_is_the_solvers(monkeypatch):
    """The refusal is asked of the solver with the scene's layer and gravity."""
    real = sc._scene.simulate

    def refuses_gravity(*args, **kw):
        if kw.get("gravity", 0.0) > 0.0 and kw.get("transport") == "navier-stokes":
            raise ValueError("simulate: transport is out of range")
        return real(*args, **kw)

    monkeypatch.setattr(sc._scene, "simulate", refuses_gravity)
    s = quiet(0.9, **DILUTE, monolayers=4, gravity=0.05)
    assert s.model_refusal("navier-stokes") == "transport is out of range"
    assert quiet(0.9, **DILUTE, monolayers=4).model_refusal("navier-stokes") is None
    with pytest.raises(ValueError, match="model='navier-stokes' is not available"):
        solve(s, [0.01], rtol=1e-2, model="navier-stokes")


GLASS_PLATE = dict(diameter=1e-3, particle_density=2500.0, solid_fraction=0.05,
                   temperature=0.01, monolayers=2, gravity=9.81, plate=(0.5e-3, 30.0))


def test_vibrated_with_navier_stokes_has_the_solvers_averages():
    s = quiet(0.9, **GLASS_PLATE)
    ns = s.vibrated(periods=2, model="navier-stokes", cells=30)
    eu = s.vibrated(periods=2, model="solver", cells=30)
    sol = ns["solution"]
    assert ns["model"] == "navier-stokes" and sol.params["transport"] == "navier-stokes"
    assert sol.params["bottom"] == "plate" and sol.params["plate"] == s.plate
    assert set(ns) == set(eu) and set(ns["averages"]) == set(eu["averages"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = expwave.simulate(s.coefficients, sol.t, layer=2, bottom="plate", plate=s.plate,
                               gravity=s.g, transport="navier-stokes", cells=30)
    assert np.array_equal(ref.potential, sol.potential)
    # the transport terms change the answer
    assert not np.array_equal(eu["solution"].potential, sol.potential)
    assert ns["z_cm"] == pytest.approx(ns["averages"]["z_cm"] * s.unit_length, rel=1e-15)
    assert ns["collapse"] is None or ns["collapse"] > 0


def test_the_plates_restitution_reaches_the_particles():
    s = quiet(0.9, **GLASS_PLATE, wall_restitution=0.8)
    assert s.wall_restitution == 0.8 and "wall_restitution=0.8" in repr(s)
    assert "plate restitution e_w" in s.describe()
    assert quiet(0.9, **GLASS_PLATE).wall_restitution == expwave._core.DSMC_DEFAULTS[
        "wall_restitution"]
    v = s.vibrated(periods=2, particles=200, replicas=2, seed=1)
    sol = v["solution"]
    assert sol.params["wall_restitution"] == 0.8
    kw = dict(t=sol.t, layer=2, gravity=s.g, bottom="plate", plate=s.plate, particles=200,
              replicas=2, seed=1)
    ref = expwave.dsmc(s.coefficients, wall_restitution=0.8, **kw)
    elastic = expwave.dsmc(s.coefficients, **kw)
    assert np.array_equal(ref.potential, sol.potential)
    assert not np.array_equal(elastic.potential, sol.potential)
    td = np.array([0.5, 1.0]) / 30.0
    r = solve(s, td, replicas=2, seed=1)
    p = expwave.dsmc(s.coefficients, t=td / s.unit_time, layer=2, gravity=s.g, bottom="plate",
                     plate=s.plate, wall_restitution=0.8, replicas=2,
                     seed=r.extra["dsmc_seed"])
    assert r.models == ("dsmc", "dsmc") and np.array_equal(r.kinetic, p.kinetic)


@pytest.mark.parametrize("model", ["solver", "navier-stokes"])
def test_the_solvers_plate_is_elastic(model):
    s = quiet(0.9, **GLASS_PLATE, wall_restitution=0.8)
    with pytest.raises(ValueError, match="wall_restitution"):
        s.vibrated(periods=2, model=model, cells=30)
    with pytest.raises(ValueError, match="only the particle simulation"):
        solve(s, [0.01], model=model)


def test_command_line_wall_restitution(capsys):
    from expwave.cli import main
    base = ["scene", "--e", "0.9", "--diameter", "1e-3", "--particle-density", "2500",
            "--solid-fraction", "0.05", "--temperature", "0.01", "--monolayers", "2",
            "--gravity", "9.81", "--t", "0.01", "--model", "dsmc", "--replicas", "2",
            "--seed", "1", "--rtol", "0.1"]
    plate = ["--plate", "5e-4", "30"]
    assert main(base + ["--wall-restitution", "0.8"]) == 2      # no plate
    assert "wall_restitution" in capsys.readouterr().err
    assert main(base + plate + ["--wall-restitution", "1.5"]) == 2
    assert "wall_restitution" in capsys.readouterr().err
    assert main(base + plate + ["--wall-restitution", "0.8"]) in (0, 3)
    out = capsys.readouterr().out
    assert "plate restitution e_w" in out and "0.8 (the particles" in out
