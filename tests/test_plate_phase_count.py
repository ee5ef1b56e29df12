"""The phase-resolved fluidized count of ``period_averages`` (docs/solver.md,
14.6): the shells' density averaged over periods and replicas at each drive
phase, a shell counted where that phase mean stays below rho_max at every
phase.

- on a synthetic density field whose three counts are known (a phase
  profile, plus noise that alternates in sign from one period to the next
  and so cancels in the phase means), the strict, phase-resolved and
  period-mean counts are each the known mass, for the particles, the
  spheres and the solver alike;
- on real runs the phase count lies between the strict count and its own
  count at one phase bin (the mean over the same outputs);
- phase_bins out of range, or bins left without an output, are errors
  naming ``phase_bins``.
"""
import dataclasses
import math

import numpy as np
import pytest

import expwave as ew

F = 1.0
PER_PERIOD = 20
A = 4.0 / (2.0 * math.pi * F) ** 2          # Gamma = 4 at g = 1
RHO_MAX = 10.0
# the shells' period means; the phase profile adds B cos(omega t) and the
# noise +-S, so the strict peak is a + B + S, the phase-mean peak a + B
# (a + B cos(pi / 10) with 10 bins of two outputs) and the mean a
LEVELS = np.array([7.5, 8.5, 9.5, 10.5])
B, S = 1.0, 1.0


def _times(periods):
    return np.arange(PER_PERIOD * periods + 1) / (PER_PERIOD * F)


def _synthetic(t, shells):
    """(outputs x shells) densities: LEVELS cycled over the shells, the phase
    profile and the alternating noise."""
    a = LEVELS[np.arange(shells) % LEVELS.size]
    n = np.floor(t * F + 1e-9)                    # the period of each output
    wave = B * np.cos(2 * math.pi * F * t) + S * (-1.0) ** n
    return a[None, :] + wave[:, None], a


def _known(dh, a, bins):
    """The strict, phase-resolved and phase_bins=1 counts of _synthetic."""
    bump = np.mean(np.cos(2 * math.pi * np.arange(PER_PERIOD // bins) / PER_PERIOD))
    return (float(np.sum(dh[a + B + S < RHO_MAX])),
            float(np.sum(dh[a + B * bump < RHO_MAX])), float(np.sum(dh[a < RHO_MAX])))


@pytest.fixture(scope="module")
def particles():
    return ew.dsmc(0.9, t=_times(4), layer=2.0, gravity=1.0, bottom="plate", plate=(A, F),
                   particles=400, bin_particles=25, replicas=2, seed=3, threads=1)


@pytest.fixture(scope="module")
def solver():
    c = ew.coefficients(0.9)
    return ew.simulate(c.gamma, c.delta, _times(4)[1:], cells=16, layer=2.0, bottom="plate",
                       plate=(A, F), gravity=1.0)


def test_synthetic_particle_counts_are_known(particles):
    rho, a = _synthetic(particles.t, len(particles.h))
    sol = dataclasses.replace(particles, rho=rho)
    assert len(set(LEVELS[np.arange(len(sol.h)) % 4])) == 4       # every level is used
    for bins in (5, 10, 20):
        p = sol.period_averages(2, rho_max=RHO_MAX, phase_bins=bins)
        one = sol.period_averages(2, rho_max=RHO_MAX, phase_bins=1)["fluidized_phase"]
        strict, phase, mean = _known(sol.dh, a, bins)
        assert strict < phase < mean                                # three distinct answers
        assert p["fluidized"] == pytest.approx(strict, rel=1e-12)
        assert p["fluidized_phase"] == pytest.approx(phase, rel=1e-12)
        assert one == pytest.approx(mean, rel=1e-12)
        # the noise cancels: the phase means are the profile's own bin means
        assert p["rho_phase"].shape == (bins, len(sol.h))
        assert np.allclose(p["rho_phase"][0], a + B * np.mean(
            np.cos(2 * math.pi * np.arange(PER_PERIOD // bins) / PER_PERIOD)), atol=1e-12)
        assert np.allclose(p["phase"], (np.arange(bins) + 0.5) / bins, atol=0)


def test_synthetic_solver_counts_are_known(solver):
    assert "collapse" not in solver.info
    t = solver.t
    rho, a = _synthetic(t, len(solver.h[-1]))
    sol = dataclasses.replace(solver, rho=list(rho))
    p = sol.period_averages(2, rho_max=RHO_MAX, phase_bins=10)
    strict, phase, mean = _known(sol.dh[-1], a, 10)
    assert p["fluidized"] == pytest.approx(strict, rel=1e-12)
    assert p["fluidized_phase"] == pytest.approx(phase, rel=1e-12)
    assert sol.period_averages(2, rho_max=RHO_MAX, phase_bins=1)["fluidized_phase"] == \
        pytest.approx(mean, rel=1e-12)


def test_spheres_share_the_particles_count():
    t = np.arange(1, 2 * PER_PERIOD + 1) / (PER_PERIOD * F)
    s = ew.md(0.9, t=t, solid_fraction=0.1, width=5.0, layer=4.0, bottom="plate",
              plate=(0.1, F), gravity=1.0, seed=1, t_c=1e-4)
    rho, a = _synthetic(s.t, len(s.h))
    p = dataclasses.replace(s, rho=rho).period_averages(1, rho_max=RHO_MAX, phase_bins=10)
    strict, phase, _ = _known(s.dh, a, 10)
    assert p["fluidized"] == pytest.approx(strict) and p["fluidized_phase"] == \
        pytest.approx(phase)
    # and on the spheres' own densities it lies between the strict and mean counts
    q = s.period_averages(1, rho_max=0.32 / 0.1)
    assert q["fluidized"] <= q["fluidized_phase"] <= s.period_averages(
        1, rho_max=0.32 / 0.1, phase_bins=1)["fluidized_phase"]


@pytest.mark.parametrize("rho_max", [0.3, 0.6, 1.0, 2.0])
def test_real_counts_are_ordered(particles, solver, rho_max):
    for sol in (particles, solver):
        p = sol.period_averages(2, rho_max=rho_max)
        one = sol.period_averages(2, rho_max=rho_max, phase_bins=1)
        assert p["fluidized"] <= p["fluidized_phase"] <= one["fluidized_phase"]
        # the phase means' peak lies between the mean over the outputs and the peak
        assert np.all(np.max(p["rho_phase"], axis=0) <= p["rho_peak"] * (1 + 1e-12))
        assert np.all(np.max(p["rho_phase"], axis=0) >=
                      one["rho_phase"][0] * (1 - 1e-12))
    assert particles.period_averages(2)["fluidized_phase"] is None


@pytest.mark.parametrize("bins, kind", [(0, ValueError), (PER_PERIOD + 1, ValueError),
                                        (2.5, TypeError), (True, TypeError)])
def test_phase_bins_range(particles, solver, bins, kind):
    for sol in (particles, solver):
        with pytest.raises(kind, match="phase_bins"):
            sol.period_averages(2, rho_max=1.0, phase_bins=bins)


def test_phase_bins_need_an_output_each():
    # four outputs in the first tenths of each period leave later bins empty
    t = np.sort(np.concatenate([n + np.array([0.0, 0.1, 0.2, 0.3]) for n in range(4)]
                               + [[4.0]]))
    sol = ew.dsmc(0.9, t=t, layer=1.0, gravity=1.0, bottom="plate", plate=(A, F),
                  particles=100, seed=1, threads=1)
    assert sol.period_averages(2, rho_max=1.0, phase_bins=1)["rho_phase"].shape[0] == 1
    with pytest.raises(ValueError, match="phase_bins"):
        sol.period_averages(2, rho_max=1.0, phase_bins=4)


@pytest.mark.verify
@pytest.mark.parametrize("gamma_plate", [10.0, 20.0])
def test_the_phase_resolved_answer(gamma_plate):
    """The claims of docs/solver.md 14.6 on one seed of each method at
    f = 0.5: the Enskog DSMC at 1600 particles (benchmarks/plate_states.py)
    and MD at 1000 spheres (benchmarks/md_plate.py) count by phase at least
    their stricter count, 3-5 monolayers at Gamma = 10 and the whole layer
    (at least 9 of 10) at Gamma = 20, and the two agree within two shells."""
    from helpers import load_script
    states = load_script("benchmarks/plate_states.py")
    e = states.dense_particle_run(gamma_plate, 0.5, 0.1, 1, 1600)
    m = load_script("benchmarks/md_plate.py").plate_run(gamma_plate, 0.5, 1)["pa"]
    for r in (e, m):
        assert r["fluidized"] <= r["fluidized_phase"]
        if gamma_plate == 10.0:
            assert 3.0 <= r["fluidized_phase"] <= 5.0
        else:
            assert r["fluidized_phase"] >= 9.0
    assert abs(e["fluidized_phase"] - m["fluidized_phase"]) <= 2 * 0.625
