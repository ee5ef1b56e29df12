"""Resource behaviour: no reference or memory leaks, no global state,
parallel threads, prompt interrupts.

Every public function gets a repeated-call check that the process RSS, the
bytes held by malloc (glibc mallinfo2, which also sees memory that was
allocated and never touched) and, on debug builds, the total reference
count stay flat. Under the sanitizers (EXPWAVE_SANITIZED) the RSS checks
are skipped: ASan's quarantine grows the RSS by design, and the sanitized
run checks memory itself.
"""
import ctypes
import gc
import os
import signal
import subprocess
import sys
import tempfile
import textwrap
import threading
import time

import numpy as np
import pytest

import expwave


def _rss_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


SANITIZED = bool(os.environ.get("EXPWAVE_SANITIZED"))


class _MallInfo2(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in (
        "arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks",
        "uordblks", "fordblks", "keepcost")]


def _malloc_kib():
    """KiB held by malloc (in use + mmapped), or 0 where unknown."""
    try:
        libc = ctypes.CDLL(None)
        f = libc.mallinfo2
    except (OSError, AttributeError):
        return 0
    f.restype = _MallInfo2
    m = f()
    return (m.uordblks + m.hblkhd) // 1024


def _flat(fn, n, warm=200):
    """Run fn n times after a warm-up; return (RSS growth KiB, refcount
    growth, malloc growth KiB)."""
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
    ("coefficients", _coeff_scalar, 20_000),
    ("coefficients-array", _coeff_array, 20_000),
    ("coefficients-error", _coeff_error, 20_000),
    ("beta_min", lambda: expwave.beta_min(0.9), 20_000),   # a root search per call
]
for _name in ("velocity", "density", "density_simple", "pressure", "head", "tail"):
    _f = getattr(ew, _name)
    LEAK_CASES += [(_name, _ufunc(_f, _T, 0.7, G53, 0.4), 100_000),
                   (_name + "-scalar", _ufunc(_f, 2.0, 0.7, G53, 0.4), 100_000),
                   (_name + "-nan", _ufunc_bad(_f, 4), 100_000)]
LEAK_CASES += [
    ("classical", _ufunc(ew.classical, _T, 0.7, G53), 100_000),
    ("classical-nan", _ufunc_bad(ew.classical, 3), 100_000),
    ("terminal_velocity", _ufunc(ew.terminal_velocity, _H, G53, 0.4), 100_000),
    ("wave_head", _ufunc(ew.wave_head, _T, 0.4), 100_000),
    ("curves", _curves, 5_000),
    ("x_max", lambda: ew.x_max(0.5, G53), 30_000),
    ("x_max-error", _raises(ew.x_max, ValueError, 5.0, G53), 20_000),
    ("escape", lambda: ew.escape(G53), 5_000),             # two quadratures
    ("composite_energy", lambda: ew.composite_energy(5.0, G53, 0.4), 10_000),
    ("composite_momentum", lambda: ew.composite_momentum(5.0, G53, 0.4), 10_000),
    ("composite_energy-error", _raises(ew.composite_energy, ValueError, -1.0, G53, 0.4),
     20_000),
    ("swept_energy", lambda: ew.swept_energy(_T, G53, 0.4), 20_000),
    ("approx_energy", lambda: ew.approx_energy(_T, 0.4), 20_000),
    ("energy_factor", lambda: ew.energy_factor(G53, 4 / 3), 20_000),
    ("paper_energy", lambda: ew.paper_energy(5.0, G53, 0.4, 4 / 3), 10_000),
    ("velocity-typeerror", _raises(ew.velocity, TypeError, "a", 1.0, G53, 0.4), 30_000),
    ("simulate", _simulate, 2_000),
    ("simulate-error", _raises(ew.simulate, ValueError, 4 / 3, 1.0, [1.0, 1.0]), 20_000),
    ("simulate-max-steps", _simulate_fpe, 2_000),
    ("save-load", _save_load, 300),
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
    assert rss < 2048, f"RSS grew by {rss} KiB over {n} calls"
    assert mal < 1024, f"malloc grew by {mal} KiB over {n} calls"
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
    results = [None] * n

    def work(i):
        results[i] = fn()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n)]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return time.perf_counter() - t0, results


def _best(fn, repeat=3):
    best = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = fn()
        dt = time.perf_counter() - t0
        best = dt if best is None else min(best, dt)
    return best, r


_CONTROL = np.random.default_rng(0).random(2_000_000)


def _control():
    """NumPy's sort, which releases the GIL: what two threads can gain on
    this machine right now."""
    return np.sort(_CONTROL)


def _ratio(fn):
    """Best of three concurrent pairs of fn over the best of five single
    calls (a single call slowed by the machine's load would make a serial
    fn look parallel)."""
    single, _ = _best(fn, repeat=5)
    return min(_concurrently(fn)[0] for _ in range(3)) / single


def _assert_parallel(fn, what):
    """Two concurrent calls of fn take < 1.6x one call. The machine is
    shared, so each sample of fn is taken right after a sample of a GIL-free
    control: the test passes as soon as fn runs in parallel, fails only when
    in the same moment the control ran in parallel (< 1.3x) and fn clearly
    did not (> 1.85x; serial execution is 2x), and is skipped when the
    machine never had a free second core to tell."""
    samples = []
    for _ in range(6):
        c = _ratio(_control)
        r = _ratio(fn)
        if r < 1.6:
            return
        samples.append((c, r))
    clear = [(c, r) for c, r in samples if c < 1.3 and r > 1.85]
    if clear:
        pytest.fail(f"{what}: two threads took {clear[0][1]:.2f}x one call while a "
                    f"GIL-free control took {clear[0][0]:.2f}x")
    pytest.skip("no moment with a free second core: (control, "
                f"{what}) ratios " + ", ".join(f"({c:.2f}, {r:.2f})" for c, r in samples))


def test_simulate_threads_identical_to_serial():
    serial = _summary(_sim_long())
    _, results = _concurrently(_sim_long, 3)
    for r in results:
        np.testing.assert_array_equal(_summary(r), serial)


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
@pytest.mark.skipif(SANITIZED, reason="timing")
def test_simulate_runs_in_parallel():
    """Two concurrent runs take well under twice one run: the GIL is
    released. Best of three; the machine is shared, so the bound is loose
    (1.6x one run; serial execution would be 2x)."""
    _assert_parallel(_sim_long, "simulate")


_BIG_T = np.linspace(0.5, 50.0, 3_000_000)


def _ufunc_work():
    return ew.density(_BIG_T, 1.3, G53, 0.4)


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
@pytest.mark.skipif(SANITIZED, reason="timing")
def test_ufunc_loops_run_without_the_gil():
    ref = _ufunc_work()
    _, results = _concurrently(_ufunc_work)
    for r in results:
        np.testing.assert_array_equal(r, ref)
    _assert_parallel(_ufunc_work, "density ufunc")


def test_ufuncs_threads_agree_with_serial():
    args = (np.linspace(0.0, 30.0, 20001), 0.8, G53, 0.3)
    for f in (ew.velocity, ew.pressure, ew.head, ew.tail):
        serial = f(*args)
        _, results = _concurrently(lambda: f(*args), 4)
        for r in results:
            np.testing.assert_array_equal(np.asarray(r), np.asarray(serial))


# ---------------------------------------------------------------------------
# Interrupts
# ---------------------------------------------------------------------------

_INTERRUPT_CHILD = r"""
import ctypes, gc, json, os, signal, sys, threading, time
sys.path[:] = json.loads(sys.argv[1])
import expwave

def rss():
    with open("/proc/self/status") as f:
        return next(int(l.split()[1]) for l in f if l.startswith("VmRSS"))

class M(ctypes.Structure):
    _fields_ = [(n, ctypes.c_size_t) for n in ("arena", "ordblks", "smblks",
        "hblks", "hblkhd", "usmblks", "fsmblks", "uordblks", "fordblks", "keepcost")]
try:
    mi = ctypes.CDLL(None).mallinfo2
    mi.restype = M
    def mal():
        m = mi()
        return (m.uordblks + m.hblkhd) // 1024
except AttributeError:
    def mal():
        return 0

def interrupted_run(after):
    sent = []
    def fire():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)
    timer = threading.Timer(after, fire)
    timer.start()
    try:
        # 1e6 cells to tau = 1e6: many seconds, 32 arrays of 1.2e6 doubles
        expwave.simulate(4 / 3, 1.0, [1e3, 1e6], cells=1_000_000)
    except KeyboardInterrupt:
        return time.monotonic() - sent[0]
    finally:
        timer.join()
    raise SystemExit("the run ended before the interrupt")

n = int(sys.argv[2])
lat = [interrupted_run(0.3)]
gc.collect()
rss0, mal0 = rss(), mal()
for _ in range(n):
    lat.append(interrupted_run(0.15))
gc.collect()
print(json.dumps({"latency": lat, "rss_growth_kib": rss() - rss0,
                  "malloc_growth_kib": mal() - mal0}))
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_ctrl_c_interrupts_simulate_promptly_and_frees_everything():
    """SIGINT during a long run raises KeyboardInterrupt within about 0.1 s
    of wall time; 8 interrupted runs of 1e6 cells (about 300 MB of
    workspace each) leave RSS and malloc flat."""
    import json
    path = [p if p else os.getcwd() for p in sys.path]
    p = subprocess.run([sys.executable, "-c", _INTERRUPT_CHILD, json.dumps(path), "8"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-3000:]
    res = json.loads(p.stdout.strip().splitlines()[-1])
    lat = res["latency"]
    slack = 10.0 if SANITIZED else 1.0
    assert max(lat) < 0.25 * slack, lat
    assert sorted(lat)[len(lat) // 2] < 0.1 * slack, lat
    if not SANITIZED:
        assert res["rss_growth_kib"] < 20_000, res
        assert res["malloc_growth_kib"] < 2048, res
