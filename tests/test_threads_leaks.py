"""Resource behaviour: no reference or memory leaks, no global state,
parallel threads, prompt interrupts.

Every public function gets a repeated-call check that the process RSS, the
bytes held by malloc (glibc mallinfo2, which also sees memory that was
allocated and never touched) and, on debug builds, the total reference
count stay flat. Under the sanitizers (EXPWAVE_SANITIZED) the RSS checks
are skipped: ASan's quarantine grows the RSS by design, and the sanitized
run checks memory itself.
"""
import gc
import os
import subprocess
import sys
import tempfile
import threading

import numpy as np
import pytest

import expwave
from helpers import (MIN_PROGRESS, child_sys_path, malloc_kib as _malloc_kib, progress_during,
                     rss_kib as _rss_kib)


SANITIZED = bool(os.environ.get("EXPWAVE_SANITIZED"))


def _flat(fn, n, warm=None):
    """Run fn n times after a warm-up (default a quarter of n, 10 to 200
    calls); return (RSS growth KiB, refcount growth, malloc growth KiB)."""
    if warm is None:
        warm = min(200, max(10, n // 4))
    for _ in range(warm):
        fn()
    gc.collect()
    rss0, mal0 = _rss_kib(), _malloc_kib()
    ref0 = getattr(sys, "gettotalrefcount", lambda: 0)()
    for _ in range(n):
        fn()
    gc.collect()
    return (_rss_kib() - rss0, getattr(sys, "gettotalrefcount", lambda: 0)() - ref0,
            _malloc_kib() - mal0)


def _coeff_scalar():
    expwave.coefficients(0.9, 0.5)


_ARR = np.linspace(0.5, 1.0, 64)


def _coeff_array():
    expwave.coefficients(_ARR, 0.5)


def _coeff_error():
    try:
        expwave.coefficients(2.0, 0.5)
    except ValueError:
        pass


_T = np.linspace(0.5, 20.0, 64)
_H = np.linspace(0.0, 3.0, 64)
_BAD = np.array([np.nan, -1.0, 2.0])


def _ufunc(f, *args):
    def call():
        f(*args)
    return call


def _ufunc_bad(f, nargs):
    def call():
        with np.errstate(invalid="ignore"):
            f(*([_BAD] * nargs))
    return call


def _raises(fn, exc, *args):
    def call():
        try:
            fn(*args)
        except exc:
            pass
    return call


def _curves():
    ew.density_curve(0.5, _H, G53)
    ew.density_curve(0.5, _H, G53, classical=True)
    ew.velocity_curve(0.5, _H[:20], G53)


def _simulate():
    ew.simulate(4 / 3, 1.0, [1.0, 10.0], cells=16)


def _simulate_fpe():
    try:
        ew.simulate(4 / 3, 1.0, 10.0, cells=16, max_steps=3)
    except RuntimeError:
        pass


_SOL = None


def _save_load():
    global _SOL
    if _SOL is None:
        _SOL = ew.simulate(4 / 3, 1.0, [1.0, 10.0], cells=16)
    with tempfile.TemporaryDirectory() as d:
        _SOL.save(os.path.join(d, "s.npz"))
        ew.load(os.path.join(d, "s.npz"))


G53 = 5.0 / 3.0
ew = expwave

LEAK_CASES = [
    ("coefficients", _coeff_scalar, 5000),
    ("coefficients-array", _coeff_array, 5000),
    ("coefficients-error", _coeff_error, 5000),
    ("beta_min", lambda: expwave.beta_min(0.9), 5000),   # a root search per call
]
for _name in ("velocity", "density", "density_simple", "pressure", "head", "tail"):
    _f = getattr(ew, _name)
    LEAK_CASES += [(_name, _ufunc(_f, _T, 0.7, G53, 0.4), 25_000),
                   (_name + "-scalar", _ufunc(_f, 2.0, 0.7, G53, 0.4), 25_000),
                   (_name + "-nan", _ufunc_bad(_f, 4), 25_000)]
LEAK_CASES += [
    ("classical", _ufunc(ew.classical, _T, 0.7, G53), 25_000),
    ("classical-nan", _ufunc_bad(ew.classical, 3), 25_000),
    ("terminal_velocity", _ufunc(ew.terminal_velocity, _H, G53, 0.4), 25_000),
    ("wave_head", _ufunc(ew.wave_head, _T, 0.4), 25_000),
    ("curves", _curves, 1250),
    ("x_max", lambda: ew.x_max(0.5, G53), 7500),
    ("x_max-error", _raises(ew.x_max, ValueError, 5.0, G53), 5000),
    ("escape", lambda: ew.escape(G53), 1250),             # two quadratures
    ("composite_energy", lambda: ew.composite_energy(5.0, G53, 0.4), 2500),
    ("composite_momentum", lambda: ew.composite_momentum(5.0, G53, 0.4), 2500),
    ("composite_energy-error", _raises(ew.composite_energy, ValueError, -1.0, G53, 0.4),
     5000),
    ("swept_energy", lambda: ew.swept_energy(_T, G53, 0.4), 5000),
    ("approx_energy", lambda: ew.approx_energy(_T, 0.4), 5000),
    ("energy_factor", lambda: ew.energy_factor(G53, 4 / 3), 5000),
    ("paper_energy", lambda: ew.paper_energy(5.0, G53, 0.4, 4 / 3), 2500),
    ("velocity-typeerror", _raises(ew.velocity, TypeError, "a", 1.0, G53, 0.4), 7500),
    ("simulate", _simulate, 500),
    ("simulate-error", _raises(ew.simulate, ValueError, 4 / 3, 1.0, [1.0, 1.0]), 5000),
    ("simulate-max-steps", _simulate_fpe, 500),
    ("save-load", _save_load, 75),
]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("fn,n", [(f, n) for _, f, n in LEAK_CASES],
                         ids=[c[0] for c in LEAK_CASES])
def test_repeated_calls_do_not_leak(fn, n):
    if SANITIZED:
        # Under ASan (make check-memory, detect_leaks=0 for the interpreter)
        # RSS and malloc are not measured and a release build has no total
        # refcount: the calls are there for the sanitizer to watch, and a
        # few of each path suffice.
        rss, refs, mal = _flat(fn, max(1, n // 1000), warm=2)
        assert abs(refs) < 100
        return
    rss, refs, mal = _flat(fn, n)
    # 256 KiB over n calls: about 10 bytes a call for the ufuncs (25,000
    # calls); a path that leaks a single small object per call fails
    assert rss < 512, f"RSS grew by {rss} KiB over {n} calls"
    assert mal < 256, f"malloc grew by {mal} KiB over {n} calls"
    assert abs(refs) < 100


@pytest.mark.filterwarnings("ignore::expwave.ClosureWarning")
def test_closure_threads_agree_with_serial():
    e = np.linspace(0.5, 1.0, 20001)
    serial = expwave.coefficients(e, 0.3).gamma
    results = [None] * 4

    def work(i):
        results[i] = expwave.coefficients(e, 0.3).gamma

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, serial)


# ---------------------------------------------------------------------------
# Threads: the GIL is released, there is no global state
# ---------------------------------------------------------------------------

def _sim_long():
    # about 3600 active cells at tau = 1e3 (the mesh grows with the head)
    return ew.simulate(4 / 3, 1.0, [10.0, 1000.0], cells=2000)


def _summary(s):
    return np.concatenate([s.kinetic, s.momentum, s.internal] + s.rho + s.u + s.P)


def _concurrently(fn, n=2):
    """The results of n threads that each call fn once, at the same time."""
    results = [None] * n

    def work(i):
        results[i] = fn()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results


# Whether a call releases the GIL is decided by progress, not by time: a
# second Python thread counts loop iterations while the call runs in this
# one (tests/helpers.py, progress_during). A call that holds the GIL lets it
# make none, one that releases it lets it run for its share of a core,
# which the operating system gives it on a single busy core too.
_HELD = list(np.random.default_rng(0).random(300_000))
_CONTROL = np.random.default_rng(0).random(2_000_000)


def test_progress_probe_tells_a_held_gil_from_a_released_one():
    """The probe's controls: sorted() of a list of floats is C code that
    holds the GIL throughout; NumPy's sort of a float array releases it."""
    _, held = progress_during(lambda: sorted(_HELD))
    _, released = progress_during(lambda: np.sort(_CONTROL))
    assert held == 0
    assert released >= MIN_PROGRESS


def test_simulate_threads_identical_to_serial():
    serial = _summary(_sim_long())
    for r in _concurrently(_sim_long, 3):
        np.testing.assert_array_equal(_summary(r), serial)


def test_simulate_releases_the_gil():
    """Python code runs in a second thread while a run advances in this one
    (no callback, no progress bar: the run takes the GIL only for its
    signal checks)."""
    s, progress = progress_during(_sim_long)
    assert s.steps > 0
    assert progress >= MIN_PROGRESS, progress


_BIG_T = np.linspace(0.5, 50.0, 3_000_000)


def _ufunc_work():
    return ew.density(_BIG_T, 1.3, G53, 0.4)


def test_ufunc_loops_run_without_the_gil():
    ref = _ufunc_work()
    for r in _concurrently(_ufunc_work):
        np.testing.assert_array_equal(r, ref)
    r, progress = progress_during(_ufunc_work)
    np.testing.assert_array_equal(r, ref)
    assert progress >= MIN_PROGRESS, progress


def test_ufuncs_threads_agree_with_serial():
    args = (np.linspace(0.0, 30.0, 20001), 0.8, G53, 0.3)
    for f in (ew.velocity, ew.pressure, ew.head, ew.tail):
        serial = f(*args)
        for r in _concurrently(lambda: f(*args), 4):
            np.testing.assert_array_equal(np.asarray(r), np.asarray(serial))


# ---------------------------------------------------------------------------
# Interrupts
# ---------------------------------------------------------------------------

_INTERRUPT_CHILD = r"""
import gc, json, sys
sys.path[:] = json.loads(sys.argv[1])
import numpy as np
import expwave
from helpers import interrupted, malloc_kib, rss_kib

def interrupted_run(after):
    # 1e6 cells to tau = 1e6: many seconds, 32 arrays of 1.2e6 doubles
    r = interrupted(lambda cb: expwave.simulate(4 / 3, 1.0, [1e3, 1e6], cells=1_000_000,
                                                callback=cb), after)
    steps = [c[1] for c in r["calls"]]
    return {"raised": r["raised"], "sent": r["sent"], "handled": r["handled"],
            "calls": len(steps), "period": int(np.max(np.diff([0] + steps)))}

n = int(sys.argv[2])
runs = [interrupted_run(3)]
gc.collect()
rss0, mal0 = rss_kib(), malloc_kib()
for _ in range(n):
    runs.append(interrupted_run(2))
gc.collect()
print(json.dumps({"runs": runs, "rss_growth_kib": rss_kib() - rss0,
                  "malloc_growth_kib": malloc_kib() - mal0}))
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_ctrl_c_interrupts_simulate_promptly_and_frees_everything():
    """SIGINT during a long run (sent from another thread at the run's
    second or third callback) raises KeyboardInterrupt at the run's first
    monitor check after it: Python's handler runs in that check, with no
    callback between the signal and the handler and none after it, so the
    run stops within one monitor period of the signal (`period`: the
    most steps between two callbacks).  8 interrupted runs of 1e6 cells (about 300 MB of workspace
    each) leave RSS and malloc flat.  The timeout only guards against a
    hang."""
    import json
    p = subprocess.run([sys.executable, "-c", _INTERRUPT_CHILD, json.dumps(child_sys_path()),
                        "8"], capture_output=True, text=True, timeout=1200)
    assert p.returncode == 0, p.stderr[-3000:]
    res = json.loads(p.stdout.strip().splitlines()[-1])
    for run in res["runs"]:
        assert run["raised"] and run["sent"] is not None, run
        # <= 1: the one check that may be under way while the signal arrives
        assert run["handled"] - run["sent"] <= 1, run
        assert run["calls"] == run["handled"], run
    if not SANITIZED:
        assert res["rss_growth_kib"] < 20_000, res
        assert res["malloc_growth_kib"] < 2048, res
