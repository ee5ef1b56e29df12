"""The particle simulation (DSMC): exact properties, estimators, physics.

Fast tests run in ``make test``; the ``verify``-marked ones are the long
versions (``make verify``).  Every statistical assertion compares with a
multiple of a measured standard error, never with a tuned number.
"""
import importlib
import inspect
import math
from collections import Counter

import numpy as np
import pytest

import expwave
from expwave.dsmc import MEAN_FREE_PATH, a2_sonine
from helpers import MIN_PROGRESS, interrupted, progress_during

DSMC = importlib.import_module("expwave.dsmc")

SMOOTH = expwave.coefficients(0.9, -1.0)


def _rate_fit(t, T, T0, t_min):
    """delta' from sqrt(T0/T) = 1 + delta' t (Haff), per replica."""
    sel = t >= t_min
    return np.array([np.polyfit(t[sel], np.sqrt(T0 / row[sel]), 1)[0] for row in T])


def _mean_se(x):
    x = np.asarray(x, dtype=float)
    return x.mean(), x.std(ddof=1) / math.sqrt(len(x))


# ------------------------------------------------------------ exactness
def test_reproducible_and_thread_independent():
    kw = dict(t=[0.5, 2.0], seed=123, replicas=3, particles=2000)
    a = expwave.dsmc(0.8, **kw, threads=1)
    b = expwave.dsmc(0.8, **kw, threads=3)
    for name in ("u", "rho", "T_tr", "kinetic", "momentum", "dissipated"):
        assert np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True), name
    assert np.array_equal(a.collisions, b.collisions)
    c = expwave.dsmc(0.8, **{**kw, "seed": 124}, threads=1)
    assert not np.array_equal(a.u, c.u)
    # replica r is child r of SeedSequence(seed): replica 1 of a 3-replica
    # run is the same stream whatever the ensemble size
    d = expwave.dsmc(0.8, **{**kw, "replicas": 2}, threads=2)
    assert np.array_equal(d.samples["kinetic"], a.samples["kinetic"][:2])


def test_one_replica_on_threads_is_the_same_bits():
    """The cells of one replica split among 1, 2 or 3 threads (20000
    particles: up to 4 are started), here or on an executor's worker: the
    same bits, rough spheres and the wall impulse included."""
    import concurrent.futures as cf
    kw = dict(t=[0.3, 1.0], seed=9, replicas=1, particles=20000)
    ref = expwave.dsmc(0.8, 0.5, **kw, threads=1)
    runs = [expwave.dsmc(0.8, 0.5, **kw, threads=k) for k in (2, 3)]
    runs.append(expwave.dsmc(0.8, 0.5, **kw, threads=3, executor="serial"))
    with cf.ThreadPoolExecutor(2) as pool:
        runs.append(expwave.dsmc(0.8, 0.5, **kw, threads=2, executor=pool))
    assert np.sum(ref.collisions) > 20000 and ref.wall_impulse[-1] > 0
    for s in runs:
        for name in ("u", "rho", "T_tr", "T_rot", "kinetic", "momentum", "dissipated",
                     "wall_impulse"):
            assert np.array_equal(getattr(s, name), getattr(ref, name), equal_nan=True), name
        assert np.array_equal(s.collisions, ref.collisions)
    other = expwave.dsmc(0.8, 0.5, **{**kw, "seed": 10}, threads=2)
    assert not np.array_equal(other.u, ref.u)


def test_seed_none_is_recorded():
    a = expwave.dsmc(0.9, t=[0.5], particles=500, seed=None)
    b = expwave.dsmc(0.9, t=[0.5], particles=500, seed=a.params["seed"])
    assert np.array_equal(a.u, b.u)


@pytest.mark.parametrize("beta", [-1.0, 0.5])
def test_energy_and_momentum_budgets(beta):
    s = expwave.dsmc(0.8, beta, t=[0.0, 1.0, 4.0], seed=5, particles=4000, column=12.0)
    e0 = s.samples["kinetic_total"][:, 0]
    total = s.samples["kinetic_total"] + s.samples["dissipated"]
    assert np.allclose(total, e0[:, None], rtol=1e-12, atol=0)
    assert np.all(s.dissipated[1:] > 0)
    # the gas gains momentum only from the wall, to rounding
    assert np.allclose(s.samples["momentum"], s.samples["wall_impulse"], rtol=1e-11, atol=1e-12)
    assert s.momentum[0] == 0.0 and s.momentum[-1] > 0


def test_elastic_energy_conserved():
    for beta in (-1.0, 1.0):
        s = expwave.dsmc(1.0, beta, t=[0.0, 2.0], seed=1, particles=2000)
        assert np.all(s.samples["dissipated"] == 0) or np.max(np.abs(s.samples["dissipated"])) < 1e-12
        assert np.allclose(s.samples["kinetic_total"][:, 1], s.samples["kinetic_total"][:, 0],
                           rtol=1e-12)


def test_vacuum_bottom_layer_keeps_zero_momentum():
    s = expwave.dsmc(0.9, t=[0.0, 3.0], seed=2, layer=6.0, bottom="vacuum", particles=2400)
    assert np.max(np.abs(s.samples["momentum"])) < 1e-12
    assert np.all(s.samples["wall_impulse"] == 0)
    # both sides expand: the first bins move to -x, the last to +x
    assert s.u[1][0] < 0 < s.u[1][-1]


# ------------------------------------------------------------ estimators
def test_kinetic_energy_does_not_depend_on_bin_size():
    """The binned KE has a noise bias sum m_b T/n_b; the corrected one not.

    Binning does not change the particles (same seed), so the three runs
    differ only in the estimator.  (Bins must still resolve the velocity
    across the free-molecular front: 160-particle bins, 0.32 units of h
    here, smooth it out of the bulk KE by a constant 0.018.)"""
    runs = {nb: expwave.dsmc(0.9, t=[2.0, 8.0], seed=9, replicas=4, particles=8000,
                             bin_particles=nb) for nb in (10, 20, 40)}
    ke = {nb: r.samples["kinetic"] for nb, r in runs.items()}
    naive = {nb: r.samples["kinetic_naive"] for nb, r in runs.items()}
    bias10 = np.mean(naive[10] - ke[10], axis=0)
    # the naive bias is what the variance predicts: sum m_b T_xx / (2 n_b)
    r10 = runs[10]
    predicted = np.sum(0.5 * r10.dh * r10.P_xx / (SMOOTH.gamma * r10.rho) / 10, axis=1)
    assert np.allclose(bias10, predicted, rtol=0.1)
    # naive estimates fall with the bin size; corrected ones agree far
    # inside that bias (what remains is the smoothing of u over a bin)
    assert np.all(np.mean(naive[10], 0) > np.mean(naive[40], 0) + 0.5 * bias10)
    for nb in (20, 40):
        diff = np.abs(np.mean(ke[nb] - ke[10], axis=0))
        assert np.all(diff < 0.1 * bias10), (nb, diff, bias10)


def test_cell_density_estimate_is_unbiased():
    """Cooling of the homogeneous gas in a closed box of collision cells:
    5- and 100-particle cells give the same rate (a k w/span density would
    make 5-particle cells collide 5/3 as often)."""
    t = np.linspace(0.0, 10.0, 6)
    rates = {}
    for nc in (5, 100):
        s = expwave.dsmc(0.5, t=t, seed=31, replicas=6, layer=4.0, bottom="box",
                         particles=3200, cell_particles=nc)
        T = s.samples["kinetic_total"] / (1.5 * 4.0)
        rates[nc] = _mean_se(_rate_fit(t, T, 1 / SMOOTH.gamma, 2.0))
    (r5, e5), (r100, e100) = rates[5], rates[100]
    assert abs(r5 - r100) < 4 * math.hypot(e5, e100), rates
    delta = expwave.coefficients(0.5, -1.0).delta
    assert abs(r5 / delta - 1) < 0.05


# ------------------------------------------------------------ homogeneous cooling
@pytest.fixture(scope="module")
def hcs_05():
    return expwave.dsmc_homogeneous(0.5, t=np.linspace(0.0, 8.0, 17), particles=100_000,
                                    seed=11, replicas=4)


def test_homogeneous_a2_and_cooling_rate_e05(hcs_05):
    h = hcs_05
    late = h.t >= 3.0
    a2 = np.mean(h.samples["a2"][:, late], axis=1)
    a2_m, a2_e = _mean_se(a2)
    assert abs(a2_m - a2_sonine(0.5)) < 0.006          # 0.0525 (Sonine)
    assert a2_m > 10 * a2_e                            # resolved, positive
    rate, err = h.cooling_rate(t_min=3.0)
    delta = expwave.coefficients(0.5, -1.0).delta
    predicted = delta * (1 + 3 * a2_m / 16)
    assert abs(rate - predicted) < 4 * err + 1e-3 * predicted
    # and the Maxwellian rate alone is excluded (3 a_2/16 = 1 %)
    assert abs(rate - delta) > 3 * err
    ratio = np.mean(h.samples["loss_ratio"][:, late])
    assert ratio == pytest.approx(1 + 3 * a2_m / 16, abs=0.003)


def test_rough_spheres_relax_to_a_stationary_partition():
    c = expwave.coefficients(0.9, 0.5)
    h = expwave.dsmc_homogeneous(0.9, 0.5, t=np.linspace(0.0, 12.0, 13), particles=50_000,
                                 seed=4, replicas=2)
    ratio = h.samples["T_rot"] / h.samples["T_tr"]
    late = ratio[:, h.t >= 4.0]
    # stationary: no trend over the late outputs
    slope = np.polyfit(h.t[h.t >= 4.0], late.mean(axis=0), 1)[0]
    assert abs(slope) * 8 < 0.01 * c.theta
    # close to the closure's Maxwellian value (the difference is reported
    # in docs/dsmc.md)
    assert abs(late.mean() / c.theta - 1) < 0.05


# ------------------------------------------------------------ physics of the expansion
def test_elastic_expansion_approaches_the_centred_rarefaction():
    """e = 1: KE -> 0.3 t and u -> (13) inside the wave as it grows to many
    mean free paths (the layer at the front stays a few mean free paths)."""
    t = np.array([8.0, 20.0])
    s = expwave.dsmc(1.0, t=t, seed=3, replicas=4, bin_particles=200)
    ratio = s.kinetic / (0.3 * t)
    err = s.kinetic_err / (0.3 * t)
    # the relative deficit shrinks (paired over replicas)
    d_m, d_e = _mean_se(s.samples["kinetic"][:, 1] / (0.3 * t[1])
                        - s.samples["kinetic"][:, 0] / (0.3 * t[0]))
    assert d_m > 2 * d_e
    assert 0.9 < ratio[1] < 1 + 3 * err[1]
    # the momentum is the impulse of the constant undisturbed pressure,
    # t/gamma, as for (13)
    assert np.all(np.abs(s.momentum - t / (5 / 3)) < 4 * s.momentum_err)
    # the mean velocity inside the wave (noise averages out in the sum):
    # slower than (13) by 2-3 % at t = 8 and 20, at every resolution
    # (docs/dsmc.md)
    dev = []
    for k in range(2):
        _, u_c, _ = expwave.classical(t[k], s.h, 5 / 3)
        inner = (s.h > 0.25 * t[k]) & (s.h < 0.75 * t[k])
        dev.append(np.sum((s.u[k] - u_c)[inner] * s.dh[inner])
                   / np.sum(np.abs(u_c[inner]) * s.dh[inner]))
    assert np.all(np.abs(dev) < 0.05), dev


def test_column_length_does_not_matter():
    tau = 6.0
    t = [(tau - 1) / SMOOTH.delta]
    a = expwave.dsmc(0.9, t=t, seed=8, replicas=4)
    b = expwave.dsmc(0.9, t=t, seed=8, replicas=4, column=a.params["column"] + 15.0)
    assert abs(a.kinetic[0] - b.kinetic[0]) < 4 * math.hypot(a.kinetic_err[0], b.kinetic_err[0])
    assert abs(a.momentum[0] - b.momentum[0]) < 4 * math.hypot(a.momentum_err[0], b.momentum_err[0])


def test_undisturbed_gas_follows_haff_and_no_clustering_early():
    tau = np.array([2.0, 4.0])
    s = expwave.dsmc(0.9, t=(tau - 1) / SMOOTH.delta, seed=6, replicas=2)
    T_haff = tau ** -2 / SMOOTH.gamma
    assert np.allclose(s.T_undisturbed, T_haff, rtol=0.03)
    assert np.all(s.clustering < 1.5)


# ------------------------------------------------------------ API
def test_save_load_round_trip(tmp_path):
    s = expwave.dsmc(0.9, t=[1.0, 2.0], seed=2, replicas=2, particles=1000)
    path = tmp_path / "p.npz"
    s.save(path)
    r = expwave.load(path)
    assert isinstance(r, expwave.ParticleSolution)
    for name in ("t", "h", "u", "rho", "T_rot", "kinetic", "kinetic_err", "u_err",
                 "collisions", "clustering"):
        assert np.array_equal(getattr(r, name), getattr(s, name), equal_nan=True), name
    assert r.params == s.params
    assert np.array_equal(r.samples["kinetic"], s.samples["kinetic"])


def test_coefficients_object_and_errors():
    c = expwave.coefficients(0.9, 0.5)
    s = expwave.dsmc(c, t=[0.5], seed=1, particles=500)
    assert s.params["beta"] == 0.5 and s.params["theta0"] == c.theta
    assert np.isnan(s.kinetic_err[0])


@pytest.mark.parametrize("kw,exc,word", [
    (dict(e=0.0), ValueError, "e"),
    (dict(e=0.9, beta=2.0), ValueError, "beta"),
    (dict(e=0.9, kappa=1.0), ValueError, "kappa"),
    (dict(e="x"), TypeError, "e"),
    (dict(e=0.9, t=None), TypeError, "t"),
    (dict(e=0.9, t=[2.0, 1.0]), ValueError, "t"),
    (dict(e=0.9, t=[-1.0]), ValueError, "t"),
    (dict(e=0.9, t=[np.nan]), ValueError, "t"),
    (dict(e=0.9, particles=10), ValueError, "particles"),
    (dict(e=0.9, particles=1.5), TypeError, "particles"),
    (dict(e=0.9, cell_particles=2), ValueError, "cell_particles"),
    (dict(e=0.9, bin_particles=1), ValueError, "bin_particles"),
    (dict(e=0.9, replicas=0), ValueError, "replicas"),
    (dict(e=0.9, seed=-1), ValueError, "seed"),
    (dict(e=0.9, seed=1.5), TypeError, "seed"),
    (dict(e=0.9, dt_factor=0.0), ValueError, "dt_factor"),
    (dict(e=0.9, dt_factor=2.0), ValueError, "dt_factor"),
    (dict(e=0.9, bottom="floor"), ValueError, "bottom"),
    (dict(e=0.9, bottom="vacuum"), ValueError, "layer"),
    (dict(e=0.9, layer=-1.0), ValueError, "layer"),
    (dict(e=0.9, layer=5.0, column=8.0), ValueError, "column"),
    (dict(e=0.9, callback=3), TypeError, "callback"),
    (dict(e=0.9, particles=10**12), ValueError, "particles"),
    (dict(e=0.9, memory=0.0), ValueError, "memory"),
    (dict(e=0.9, memory="x"), TypeError, "memory"),
])
def test_bad_input(kw, exc, word):
    kw = {"t": [1.0], "particles": 500, **kw}
    with pytest.raises(exc, match=word):
        expwave.dsmc(**kw)


def test_homogeneous_bad_input():
    with pytest.raises(ValueError, match="particles"):
        expwave.dsmc_homogeneous(0.9, t=[1.0], particles=5)
    with pytest.raises(TypeError, match="t"):
        expwave.dsmc_homogeneous(0.9)
    with pytest.raises(ValueError, match="e"):
        expwave.dsmc_homogeneous(1.5, t=[1.0])


def test_callback_exception_stops_every_replica():
    """The replica whose callback raised stops at once, the other one at its
    next monitor check: no replica calls the callback twice."""
    calls = []

    def cb(r, t, coll):
        calls.append(r)
        raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        expwave.dsmc(0.9, t=[400.0], seed=1, replicas=2, particles=20000, threads=2,
                     callback=cb)
    assert calls
    assert max(Counter(calls).values()) == 1, calls


@pytest.mark.usefixtures("main_thread")
@pytest.mark.parametrize("replicas, threads", [(1, 1), (2, 2), (1, 2)])
def test_ctrl_c(replicas, threads):
    """SIGINT (sent from another thread at the second callback) raises
    KeyboardInterrupt.  One replica runs in this thread (its steps on one
    or two threads), and Python's handler runs at its first monitor check
    after the signal, with no callback between and none after; two run on
    worker threads while this one waits, and after the handler has run each
    stops at its next monitor check (at most the one callback under way
    when the handler ran)."""
    r = interrupted(lambda cb: expwave.dsmc(0.9, t=[2000.0], seed=1, replicas=replicas,
                                            particles=40000, threads=threads, callback=cb),
                    after=2)
    assert r["raised"] and r["sent"] is not None, r
    if replicas == 1:
        assert r["handled"] - r["sent"] <= 1, r
        assert len(r["calls"]) == r["handled"], r
    else:
        assert len(r["calls"]) - r["handled"] <= replicas, r


def test_max_collisions_stops_a_run():
    with pytest.raises(RuntimeError, match="max_collisions"):
        expwave.dsmc(0.5, t=[200.0], seed=1, particles=5000, max_collisions=1000)
    with pytest.raises(ValueError, match="max_collisions"):
        expwave.dsmc(0.5, t=[1.0], particles=500, max_collisions=0)


def test_progress_bar(capsys):
    expwave.dsmc(0.9, t=[1.0], seed=1, particles=500, progress=True)
    assert "expwave.dsmc" in capsys.readouterr().err


def test_memory_per_particle():
    from expwave import _core
    n = 1_000_000
    assert _core.dsmc_bytes(n, 10, 50) / n <= 100
    assert _core.dsmc_bytes(n, homogeneous=True) / n <= 50
    assert _core.dsmc_bytes(n) == _core.dsmc_bytes(n, DSMC.DEFAULT_CELL, DSMC.DEFAULT_BIN)


def test_defaults_limits_and_bottoms_come_from_c():
    from expwave import _core
    d, lim = _core.DSMC_DEFAULTS, _core.DSMC_LIMITS
    assert (DSMC.DEFAULT_DENSITY, DSMC.DEFAULT_CELL, DSMC.DEFAULT_BIN,
            DSMC.DEFAULT_DT_FACTOR) == (d["density"], d["cell_particles"],
                                        d["bin_particles"], d["dt_factor"])
    assert DSMC.BOTTOMS == tuple(_core.DSMC_BOTTOMS)
    assert sorted(_core.DSMC_BOTTOMS.values()) == list(range(len(DSMC.BOTTOMS)))
    sig = inspect.signature(expwave.dsmc_homogeneous).parameters
    assert sig["particles"].default == d["hcs_particles"]
    s = expwave.dsmc(0.9, t=[0.2], seed=1, layer=2.0)
    p = s.params
    assert (p["particles"], p["cell_particles"], p["bin_particles"], p["dt_factor"]) == (
        round(d["density"] * 2.0), d["cell_particles"], d["bin_particles"], d["dt_factor"])
    lo, hi = lim["particles"]
    with pytest.raises(ValueError, match=rf"particles must be in \[{lo}, {hi}\]"):
        expwave.dsmc(0.9, t=[0.2], particles=lo - 1)
    clo, chi = lim["cell_particles"]
    with pytest.raises(ValueError, match=rf"cell_particles must be in \[{clo}, {chi}\]"):
        expwave.dsmc(0.9, t=[0.2], particles=hi, cell_particles=chi + 1)
    with pytest.raises(ValueError, match="replicas"):
        expwave.dsmc(0.9, t=[0.2], replicas=lim["replicas"][1] + 1)


def test_frame_bytes_are_the_frame_arrays():
    from expwave import _core
    s = expwave.dsmc(0.9, t=[0.2], seed=1, particles=1003, bin_particles=40, layer=2.0)
    assert _core.dsmc_frame_bytes(1003, 40) == 8 * s.h.size * 8    # 8 arrays of doubles


def test_memory_budget_counts_every_replicas_frames():
    """The replicas' stored output frames count, not only the particles of
    the replicas running at once: particles=1e8, replicas=1e4 is refused
    before anything is allocated, and so is a run whose frames alone pass
    the budget."""
    from expwave import _core
    with pytest.raises(MemoryError, match=r"particles=100000000, replicas=10000.*GB"):
        expwave.dsmc(0.9, t=[1.0, 2.0], particles=10**8, replicas=10**4)
    n, nb, replicas, t = 200, 2, 40, np.linspace(0.01, 0.2, 20)
    live = _core.dsmc_bytes(n, DSMC.DEFAULT_CELL, nb)      # threads=1
    frames = replicas * len(t) * DSMC._FRAME_COPIES * _core.dsmc_frame_bytes(n, nb)
    assert frames > live
    kw = dict(t=t, particles=n, bin_particles=nb, replicas=replicas, threads=1, seed=1)
    with pytest.raises(MemoryError, match="output frames") as info:
        expwave.dsmc(0.9, memory=live + frames - 1, **kw)
    assert "memory=" in str(info.value) and "bin_particles=2" in str(info.value)
    s = expwave.dsmc(0.9, memory=live + frames, **kw)
    assert s.rho.shape == (len(t), n // nb)
    with pytest.raises(MemoryError, match="particles=100000"):
        expwave.dsmc_homogeneous(0.9, t=[1.0], memory=1e6)


def test_homogeneous_theta0():
    c = expwave.coefficients(0.9, 0.5)
    kw = dict(t=[0.0, 0.3], particles=3000, seed=4, replicas=2, threads=1)
    a = expwave.dsmc_homogeneous(0.9, 0.5, **kw)
    b = expwave.dsmc_homogeneous(0.9, 0.5, theta0=float(c.theta), **kw)
    for q in ("T_tr", "T_rot", "a2"):
        assert np.array_equal(a.samples[q], b.samples[q])
    assert a.params["theta0"] == float(c.theta)
    cold = expwave.dsmc_homogeneous(0.9, 0.5, theta0=0.0, **kw)
    assert np.all(cold.samples["T_rot"][:, 0] == 0.0) and np.all(cold.T_rot[1] > 0.0)
    hot = expwave.dsmc_homogeneous(0.9, 0.5, theta0=2.0, **kw)
    ratio = hot.samples["T_rot"][:, 0] / hot.samples["T_tr"][:, 0]
    # the ratio of two variances of 3 x 3000 normals: relative error 0.026
    assert np.all(np.abs(ratio / 2.0 - 1.0) < 5 * math.sqrt(4.0 / 9000))
    assert hot.params["theta0"] == 2.0
    for bad, exc in ((-1.0, ValueError), (math.nan, ValueError), (1e101, ValueError),
                     ("x", TypeError)):
        with pytest.raises(exc, match="theta0"):
            expwave.dsmc_homogeneous(0.9, 0.5, theta0=bad, **kw)
    with pytest.raises(ValueError, match="smooth"):
        expwave.dsmc_homogeneous(0.9, theta0=0.5, **kw)


# ------------------------------------------------------------ long versions
@pytest.mark.verify
def test_verify_homogeneous_e09():
    """e = 0.9: a_2 = -0.0146 and delta' = delta (1 - 0.27 %)."""
    h = expwave.dsmc_homogeneous(0.9, t=np.linspace(0.0, 40.0, 41), particles=400_000,
                                 seed=12, replicas=8)
    late = h.t >= 10.0
    a2_m, a2_e = _mean_se(np.mean(h.samples["a2"][:, late], axis=1))
    assert abs(a2_m - a2_sonine(0.9)) < max(4 * a2_e, 0.002)
    rate, err = h.cooling_rate(10.0)
    pred = SMOOTH.delta * (1 + 3 * a2_m / 16)
    assert abs(rate - pred) < 4 * err + 5e-4 * pred


@pytest.mark.verify
@pytest.mark.parametrize("option", [dict(dt_factor=0.1), dict(dt_factor=0.5),
                                    dict(cell_particles=5), dict(cell_particles=40),
                                    dict(particles=2.0)])
def test_verify_independence(option):
    """KE and momentum at tau = 10 (e = 0.9) against the defaults."""
    tau = np.array([2.0, 10.0])
    t = (tau - 1) / SMOOTH.delta
    base = expwave.dsmc(0.9, t=t, seed=21, replicas=24)
    opt = dict(option)
    if "particles" in opt:
        opt["particles"] = int(opt["particles"] * base.params["particles"])
    s = expwave.dsmc(0.9, t=t, seed=22, replicas=24, **opt)
    for name in ("kinetic", "momentum"):
        a, b = getattr(base, name), getattr(s, name)
        ea, eb = getattr(base, name + "_err"), getattr(s, name + "_err")
        assert np.all(np.abs(a - b) < 4 * np.hypot(ea, eb)), (name, a, b, ea, eb)


def test_particle_study_small(tmp_path):
    """The report's study runs end to end on one small scene."""
    from expwave.report.particles import particle_study
    md = particle_study(tmp_path, scenes=[(0.5, -1.0, (2.0, 5.0), 2)])
    assert "| 0.5 | -1 |" in md and "Findings" in md
    for name in ("particles_energy.png", "particles_velocity.png"):
        assert (tmp_path / name).stat().st_size > 1000


def test_gil_is_released():
    """Python code runs in a second thread while a replica runs in this one
    (tests/helpers.py, progress_during: a held GIL would give 0)."""
    s, progress = progress_during(
        lambda: expwave.dsmc(0.9, t=[300.0], seed=1, particles=20000, threads=1))
    assert s.collisions[0] > 0
    assert progress >= MIN_PROGRESS, progress


def test_no_leak_over_repeated_calls():
    import resource

    def rss():
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # kB

    for _ in range(20):
        expwave.dsmc(0.9, t=[0.5, 1.0], seed=1, particles=2000)
    r0 = rss()
    for _ in range(200):
        expwave.dsmc(0.9, t=[0.5, 1.0], seed=1, particles=2000)
        expwave.dsmc_homogeneous(0.9, t=[0.2], particles=2000, seed=1)
        with pytest.raises(ValueError):
            expwave.dsmc(0.9, t=[1.0, 0.5], particles=2000)
    assert rss() - r0 < 4096


# ------------------------------------------------------------ ensembles
_ONE_REPLICA = dict(t=[0.5, 1.5], particles=1500, threads=1)
_FIELDS = ("rho", "u", "P", "T_tr", "T_rot", "kinetic", "momentum", "dissipated",
           "front", "clustering", "T_undisturbed")


def _one_replica(seed):
    """One replica of a cheap scene, for expwave.ensemble."""
    s = expwave.dsmc(0.8, 0.5, seed=seed, **_ONE_REPLICA)
    return {name: getattr(s, name) for name in _FIELDS}


def test_state_words_seed_one_replica():
    from expwave._seeds import child_state
    many = expwave.dsmc(0.8, 0.5, seed=31, replicas=3, **_ONE_REPLICA)
    for r in range(3):
        one = expwave.dsmc(0.8, 0.5, seed=child_state(31, r, 4), **_ONE_REPLICA)
        for name in ("kinetic", "front", "momentum"):
            assert np.array_equal(one.samples[name][0], many.samples[name][r]), (r, name)
        assert one.params["seed"] == [int(w) for w in child_state(31, r, 4)]
    hom = expwave.dsmc_homogeneous(0.9, t=[0.5], particles=500, seed=7, replicas=2)
    one = expwave.dsmc_homogeneous(0.9, t=[0.5], particles=500, seed=child_state(7, 1, 4))
    assert np.array_equal(one.samples["T_tr"][0], hom.samples["T_tr"][1])


@pytest.mark.parametrize("seed, exc", [
    ([1, 2, 3], TypeError), (np.ones((2, 2), dtype=np.uint64), TypeError),
    ([1.0, 2.0, 3.0, 4.0], TypeError), (np.array([True] * 4), TypeError),
    ([1, 2, 3, -4], ValueError), ([0, 0, 0, 0], ValueError), ([1, 2, 3, 2 ** 64], ValueError),
])
def test_state_words_bad_input(seed, exc):
    with pytest.raises(exc, match="seed"):
        expwave.dsmc(0.9, t=[0.5], particles=200, seed=seed)


def test_state_words_need_one_replica():
    with pytest.raises(ValueError, match="replicas=2"):
        expwave.dsmc(0.9, t=[0.5], particles=200, seed=[1, 2, 3, 4], replicas=2)
    with pytest.raises(ValueError, match="replicas=2"):
        expwave.dsmc_homogeneous(0.9, t=[0.5], particles=200, seed=[1, 2, 3, 4], replicas=2)


def _words(s, r):
    from expwave._seeds import child_state
    return child_state(s, r, 4)


def _check_ensemble_is_replicas(executor):
    # R = 5: sqrt(S/(R-1))/sqrt(R) and sqrt(S/(R(R-1))) differ in the last bits
    # here (not for R = 4), so a second reduction would fail the test
    R, seed = 5, 2024
    ref = expwave.dsmc(0.8, 0.5, seed=seed, replicas=R, **_ONE_REPLICA)
    ens = expwave.ensemble(_one_replica, R, seed=seed, task_seed=_words, executor=executor)
    assert ens.attrs["replicas"] == R
    for name in _FIELDS:
        assert np.array_equal(ens[name].values, getattr(ref, name), equal_nan=True), name
        assert np.array_equal(ens[name + "_sem"].values, ref.errors[name], equal_nan=True), name
    assert np.all(np.isfinite(ref.errors["kinetic"])) and np.all(ref.errors["kinetic"] > 0)


@pytest.mark.parametrize("executor", ["serial", "threads", "processes"])
def test_ensemble_of_one_replica_runs_is_replicas(executor):
    import concurrent.futures as cf
    import multiprocessing
    if executor == "serial":
        _check_ensemble_is_replicas("serial")
    elif executor == "threads":
        with cf.ThreadPoolExecutor(2) as pool:
            _check_ensemble_is_replicas(pool)
    else:
        with cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
            _check_ensemble_is_replicas(pool)


def test_ensemble_of_one_replica_runs_on_dask():
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (pip install 'dask[distributed]')")
    import logging
    import os
    import sys
    import cloudpickle
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
            distributed.Client(cluster) as client:
        _check_ensemble_is_replicas(client.get_executor())
        assert os.getpid() not in set(client.run(os.getpid).values())


def test_replicas_on_an_executor_are_the_same_bits():
    import concurrent.futures as cf
    import multiprocessing
    kw = dict(seed=77, replicas=3, **_ONE_REPLICA)
    ref = expwave.dsmc(0.8, 0.5, **kw)
    with cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        runs = [expwave.dsmc(0.8, 0.5, executor=pool, **kw),
                expwave.dsmc(0.8, 0.5, executor=pool, **{**kw, "replicas": 1,
                                                         "seed": _words(77, 2)})]
    runs.append(expwave.dsmc(0.8, 0.5, executor="serial", **kw))
    for s in runs[::2]:
        for name in _FIELDS:
            assert np.array_equal(getattr(s, name), getattr(ref, name), equal_nan=True), name
            assert np.array_equal(s.errors[name], ref.errors[name], equal_nan=True), name
        assert np.array_equal(s.collisions, ref.collisions)
        assert s.params == ref.params
    assert np.array_equal(runs[1].samples["kinetic"][0], ref.samples["kinetic"][2])
    with pytest.raises(ValueError, match="callback"):
        expwave.dsmc(0.9, t=[0.5], particles=200, executor="serial", callback=lambda *a: None)
