"""A short soak: random valid scenes checked against the invariants of (8).

The full soak (10^4 runs) is ``make soak`` (``benchmarks/soak.py``); this is
its first 200 runs, about a second of CPU.
"""
import math
import sys

import pytest

from helpers import load_script

soak = load_script("benchmarks/soak.py")

RUNS = 200
SEED = 20261215

# Identities that the scheme satisfies exactly, so a violation is round-off:
# a few ulps per output, summed over up to 1e4 steps; 1e-12 leaves a margin
# of about 500 over the 2e-15 measured.
ROUND_OFF = 1e-12
TOL = {
    "wall": ROUND_OFF,         # the wall impulse balances the momentum -sum u dh
    "free_net": ROUND_OFF,     # the free layer is mirrored: u is odd
    "front_speed": ROUND_OFF,  # the front face moves at exactly -U
    "energy": 0.0,             # KE <= swept with no slack
    "ke_monotone": 0.0,        # every step adds kinetic energy in the half space
    "table": 0.0,              # the table's value lies inside its own bracket
    # -sum u dh = (1 - 1/tau)/(gamma delta) in the half space.  The solver's
    # momentum was sum |u| dh until it missed this by up to 2.6e-10 in run
    # 181 (gamma = 1.0104, cells = 27, tau = 3.6e8): coarse runs carry an
    # odd-even ripple of u of about 1e-10 ahead of the head, with u > 0 in
    # every other cell (docs/solver.md).
    "momentum": ROUND_OFF,
}


@pytest.fixture(scope="module")
def records():
    return soak.soak(RUNS, SEED, jobs=1, progress=False)


def test_draws_are_reproducible_and_valid():
    import expwave as ew
    a = [soak.draw(SEED, i) for i in range(20)]
    assert a == [soak.draw(SEED, i) for i in range(20)]
    for p in a:
        assert 0.3 <= p["e"] <= 1 and -1 <= p["beta"] <= 1 and 0 < p["kappa"] <= 2 / 3
        assert bool(ew.coefficients(p["e"], p["beta"], p["kappa"]).valid)
        assert 1e-3 <= p["t_end"] <= 1e12
        assert p["layer"] is None or 1 <= p["layer"] <= 100


def test_no_failures(records):
    failures = [(r["index"], r["failure"]) for r in records if r["failure"]]
    assert failures == []


def test_covers_the_domain(records):
    kinds = {r["kind"] for r in records}
    assert kinds == {"half", "wall", "vacuum"}
    assert any(r["beta"] == -1.0 for r in records)       # the smooth point
    assert min(r["t_end"] for r in records) < 1e-2
    assert max(r["t_end"] for r in records) > 1e10


@pytest.mark.parametrize("name", sorted(TOL))
def test_invariant(records, name):
    vals = [(r[name], r["index"]) for r in records if not math.isnan(r[name])]
    assert len(vals) > 20
    worst, index = max(vals)
    assert worst <= TOL[name], f"{name}: {worst:.3g} in run {index} (seed {SEED})"


def test_momentum_of_the_coarse_run_with_the_ripple():
    """Run 181 of this seed, where sum |u| dh missed the identity by 2.6e-10."""
    import numpy as np
    import expwave as ew
    g, d = 1.0103654498698311, 0.557558823835705
    s = ew.simulate(g, d, [1e8, 653239831.2678473], cells=27)
    assert np.any(s.u[0] > 0)                  # the ripple is there
    tau = 1.0 + d * np.asarray(s.t)
    exact = (1.0 - 1.0 / tau) / (g * d)
    assert np.max(np.abs(s.momentum / exact - 1.0)) <= ROUND_OFF


# ------------------------------------------------------------ the new paths
# The families of benchmarks/soak.py beyond the solver scenes: dsmc with
# gravity, the dense closure, the transport coefficients, the molecular
# dynamics and the Enskog box; a few runs of each (the full soak: make soak).
NEW_RUNS = dict(gravity=40, dense=100, transport=200, md=30, enskog=30, dense_solver=30,
                plate=20, dense_gravity=20, ns_gravity=20, dense_ns=20, md_gravity=20,
                dense_plate=20, hybrid=20)
MEMORY_CALLS = dict(gravity=100, dense=300, transport=500, md=100, enskog=100,
                    dense_solver=50, plate=50, dense_gravity=30, ns_gravity=50,
                    dense_ns=20, md_gravity=30, dense_plate=20, hybrid=20)
NEW_TOL = {
    ("dense", "escape_excess"): 1e-3,   # documented: at most 3.3e-4 (docs/closure.md)
    ("md", "overlap"): 1e-9,            # the event-driven spheres touch, to rounding
    # statistical: the virial's Z against the Enskog equation of state;
    # 5000-20000 particles over 1-2 dilute collision times give 0.1-0.4 %
    ("enskog", "Z_eos"): 0.02,
    # the Enskog majorants hold before a step's collisions; one of them may
    # raise a later candidate's acceptance above its bound (at most 8.3e-5
    # of the candidates in 300 draws)
    ("dense_plate", "majorant"): 1e-3,
    # the hybrid's interface budgets: rounding accumulated over the run's
    # coupling steps (1e-11 to 5e-11 measured, docs/hybrid.md)
    ("hybrid", "budget"): 1e-9,
}


@pytest.fixture(scope="module")
def new_records():
    return {f: soak.soak_new(f, NEW_RUNS[f], SEED) for f in soak.FAMILIES}


def test_new_draws_are_reproducible_and_cover_the_special_points():
    for f in soak.FAMILIES:
        a = [soak.draw_new(f, SEED, i) for i in range(100)]
        assert a == [soak.draw_new(f, SEED, i) for i in range(100)]
        assert a != [soak.draw_new(f, SEED + 1, i) for i in range(100)]
    g = [soak.draw_new("gravity", SEED, i) for i in range(100)]
    assert {p["kind"] for p in g} == {"wall", "vacuum", "half"}
    assert any(p["e"] == 1.0 and abs(p["beta"]) == 1.0 for p in g)
    d = [soak.draw_new("dense", SEED, i) for i in range(100)]
    assert any(p["phi"] == 0.0 for p in d) and max(p["phi"] for p in d) > 0.6399
    assert all(0.0 <= p["phi"] < soak.ew.SOLID_FRACTION_MAX for p in d)
    m = [soak.draw_new("md", SEED, i) for i in range(100)]
    assert max(p["phi"] for p in m) > soak.MD_LIMITS["rsa_max"]
    n = [soak.draw_new("enskog", SEED, i) for i in range(100)]
    assert any(p["phi"] == 0.0 for p in n) and any(p["e"] == 1.0 for p in n)


def test_new_paths_have_no_failures(new_records):
    failures = [(f, r["index"], r["failure"]) for f, rs in new_records.items()
                for r in rs if r["failure"]]
    assert failures == []


def test_the_dense_solver_above_phi0_044(new_records):
    """The dense solver's draws above phi0 = 0.44 stopped next to the vacuum
    (54 of 1000, listed as a known finding) until the Hancock half step of
    cell 0's face took the dense fan's own slopes (docs/solver.md, the dense
    gas): the short soak's dense draws there run and check their budgets."""
    dense = [r for r in new_records["dense_solver"] if r["phi"] > 0.44]
    assert dense
    for r in dense:
        assert r["failure"] is None and r["known"] is None, r
        assert math.isfinite(r["energy"])


def test_the_dense_runs_near_random_close_packing():
    """Runs 28 and 78 of the dense family (Torquato's g_0 within 5e-8 of
    phi = 0.64) raised RuntimeError from the escape speed's quadrature until
    its peak at the pole was integrated in v (docs/closure.md 9.5): they
    pass now, and checked their invariants."""
    for i in (28, 78):
        r = soak.check_new(soak.draw_new("dense", SEED, i))
        assert r["failure"] is None and r["known"] is None
        assert math.isfinite(r["fan"]) and math.isfinite(r["isentrope"])
    assert soak.ew.dense_escape_speed(0.64 - 1e-7, 0.9, 5 / 3, "torquato") > 0


@pytest.mark.parametrize("family,name", [(f, n) for f in soak.FAMILIES
                                         for n, _ in soak.NEW_INVARIANTS[f]])
def test_new_invariant(new_records, family, name):
    vals = [(r[name], r["index"]) for r in new_records[family] if not math.isnan(r[name])]
    assert len(vals) >= 1, f"{family}/{name}: no run checked it"
    worst, index = max(vals)
    tol = NEW_TOL.get((family, name), ROUND_OFF)
    assert name in soak.EXACT_NEW[family] or (family, name) in NEW_TOL
    assert worst <= tol, f"{family}/{name}: {worst:.3g} in run {index} (seed {SEED})"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("family", soak.FAMILIES)
def test_new_paths_keep_memory_flat(family):
    m = soak.memory_new(family, MEMORY_CALLS[family])
    assert m["rss_kib"] < 2048, m
    assert m["malloc_kib"] < 1024, m
