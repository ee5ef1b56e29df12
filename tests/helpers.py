"""What several test files share: paths, the exact means of (13), hypothesis
strategies, the interpreter path of child processes, and two deterministic
probes of the extension's threading behaviour (the GIL, Ctrl-C).

pytest puts ``tests/`` and ``tests/data/`` on sys.path (``pythonpath`` in
pyproject.toml), so test files import this module by name; no test file
edits sys.path and no test file imports another.
"""
from __future__ import annotations

import importlib.util
import math
import os
import signal
import sys
import threading
import time
from pathlib import Path

import numpy as np

TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent
DATA = TESTS / "data"


# ------------------------------------------------------------- modules, paths
def closure_abc(e, beta, kappa):
    """A, B, C of docs/closure.md, section 2 (the test's own transcription)."""
    eta_t = kappa * (1.0 + beta) / (2.0 * (1.0 + kappa))
    A = (1.0 - e * e) / 4.0 + eta_t * (1.0 - eta_t)
    B = eta_t * eta_t / kappa
    C = (eta_t / kappa) * (1.0 - eta_t / kappa)
    return A, B, C


def load_script(path, name=None):
    """Import the Python file at path (relative to the checkout) as a module,
    for scripts outside the package (scripts/, benchmarks/)."""
    path = ROOT / path
    spec = importlib.util.spec_from_file_location(name or path.stem, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def load_reference(path):
    """(meta, arrays) of a stored reference archive of tests/data: the JSON
    metadata and every other member, copied out of the file."""
    import json
    with np.load(path, allow_pickle=False) as z:
        data = {k: z[k].copy() for k in z.files}
    return json.loads(str(data.pop("meta"))), data


def same_build(meta):
    """True if this extension was built as the one that recorded a stored
    reference archive (compiler, flags, libc, machine): only then are its
    runs compared bit for bit."""
    import platform
    from expwave import _core
    b = meta["build"]
    return (b["compiler"] == _core.compiler and b.get("flags") == _core.build_flags
            and b["libc"] == " ".join(platform.libc_ver())
            and b["machine"] == platform.machine())


def child_sys_path():
    """sys.path for a child interpreter: the folder of the expwave this
    process imported first (make check-memory runs the suite against a
    sanitized copy of the package), then tests/ and tests/data/, then this
    process's own path with '' made absolute."""
    import expwave
    head = [str(Path(expwave.__file__).resolve().parent.parent), str(TESTS), str(DATA)]
    return head + [p if p else os.getcwd() for p in sys.path]


# ------------------------------------------------------------------ exact (13)
def classical_means(g, t, hf):
    """Exact mass averages over the cells [hf[i], hf[i+1]] of (13) at time t,
    turned into (rho, u, P) the way the solver derives them from its
    conserved V, u, E: rho = 1/<V>, P = g (g-1) (<E> - <u>^2/2) / <V>.
    (13): rho = z^(2/(g+1)), u = -2/(g-1) (1 - z^((g-1)/(g+1))), P = rho^g,
    z = h/t, undisturbed for h >= t."""
    k = (g - 1) / (g + 1)
    U = 2 / (g - 1)
    a = np.minimum(hf[:-1], t)
    b = np.minimum(hf[1:], t)
    m = hf[1:] - hf[:-1]

    def I(p):                              # integral of (h/t)^p over [a, b]
        return t * ((b / t) ** (p + 1) - (a / t) ** (p + 1)) / (p + 1)

    w = b - a
    IV = I(-2 / (g + 1)) + (m - w)
    Iu = -U * (w - I(k))
    IE = 0.5 * U * U * (w - 2 * I(k) + I(2 * k)) + (I(2 * k) + m - w) / (g * (g - 1))
    V, u, E = IV / m, Iu / m, IE / m
    return 1 / V, u, g * (g - 1) * (E - 0.5 * u * u) / V


def faces(sol, k=-1):
    """The mass coordinates of the cell faces of output k."""
    return np.concatenate([[0.0], np.cumsum(sol.dh[k])])


# ------------------------------------------------------------------ memory
def rss_kib():
    """The resident set size of this process in KiB (0 where unknown)."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def malloc_kib():
    """KiB held by malloc (in use + mmapped, glibc mallinfo2, which also sees
    memory that was allocated and never touched), or 0 where unknown."""
    import ctypes

    class MallInfo2(ctypes.Structure):
        _fields_ = [(n, ctypes.c_size_t) for n in (
            "arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks",
            "uordblks", "fordblks", "keepcost")]
    try:
        f = ctypes.CDLL(None).mallinfo2
    except (OSError, AttributeError):
        return 0
    f.restype = MallInfo2
    m = f()
    return (m.uordblks + m.hblkhd) // 1024


# ------------------------------------------------------------------ hypothesis
def log_uniform(lo, hi):
    """Floats spread uniformly in log10 over [lo, hi] (0 < lo < hi)."""
    from hypothesis import strategies as st
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda x: 10.0 ** x)


# ------------------------------------------------------------------ the GIL
#: The counting thread hands the GIL over every YIELD_EVERY iterations.
YIELD_EVERY = 1000
#: Released-GIL verdict: the counter made at least one hand-over cycle of
#: iterations while the call ran (a few ms of a core's time on a loaded
#: machine; measured: 1.2e5 to 2e6 in the calls of the tests at a load of 8
#: on two cores).  A held GIL gives exactly 0.
MIN_PROGRESS = YIELD_EVERY
#: The switch interval during a probe: no forced GIL hand-over in a call
#: shorter than this, so the counter gets the GIL only when it is released.
_PROBE_SWITCH_INTERVAL = 60.0


def progress_during(call):
    """Run call() in this thread while a second Python thread counts loop
    iterations; return (call's result, iterations made while call ran).

    The switch interval is raised for the probe, so the interpreter never
    takes the GIL from this thread: the counter runs only while call has
    released the GIL, and only hands the GIL back voluntarily (every
    YIELD_EVERY iterations).  A call that holds the GIL gives exactly 0,
    one that releases it gives as many iterations as the counter's share of
    a core allows while the call runs -- the operating system time-slices
    the two threads, so this needs no free core."""
    count, stop = [0], [False]
    started = threading.Event()

    def counter():
        started.set()
        while not stop[0]:
            count[0] += 1
            if count[0] % YIELD_EVERY == 0:
                time.sleep(0)            # releases the GIL

    old = sys.getswitchinterval()
    sys.setswitchinterval(_PROBE_SWITCH_INTERVAL)
    th = threading.Thread(target=counter, daemon=True)
    try:
        th.start()
        started.wait()
        n0 = count[0]
        result = call()
        n1 = count[0]
    finally:
        stop[0] = True
        th.join()
        sys.setswitchinterval(old)
    return result, n1 - n0


# ------------------------------------------------------------------ Ctrl-C
#: A run still delivering callbacks this many monitor periods after the
#: signal is taken as a hang: the callback raises instead of waiting.
HANG_CALLBACKS = 200


def interrupted(run, after):
    """Run run(callback) and send SIGINT to this process from a second
    thread once callback has been called `after` times.

    Returns a dict: ``calls`` (the callback's argument tuples, in order),
    ``sent`` and ``handled`` (len(calls) when the signal was sent and when
    Python's handler ran), ``raised`` (the run ended in KeyboardInterrupt).
    The handler runs where the extension checks for signals, so callbacks
    after ``handled`` are those of a run that did not stop at its check.
    Must be called in the main thread."""
    calls, marks = [], {"sent": None, "handled": None, "raised": False}
    fire, done = threading.Event(), [False]

    def sender():
        fire.wait()
        if not done[0]:
            os.kill(os.getpid(), signal.SIGINT)
            marks["sent"] = len(calls)

    def handler(signum, frame):
        if done[0]:
            return                       # a signal that came too late: ignored
        if marks["handled"] is None:
            marks["handled"] = len(calls)
        raise KeyboardInterrupt

    def callback(*args):
        calls.append(args)
        if len(calls) == after:
            fire.set()
        if len(calls) > after + HANG_CALLBACKS:
            raise RuntimeError(f"still running {HANG_CALLBACKS} callbacks after SIGINT")

    old = signal.signal(signal.SIGINT, handler)
    th = threading.Thread(target=sender, daemon=True)
    th.start()
    try:
        run(callback)
    except KeyboardInterrupt:
        marks["raised"] = True
    finally:
        done[0] = True
        fire.set()
        th.join()
        signal.signal(signal.SIGINT, old)
    return dict(marks, calls=calls)


# ---------------------------------------------- linear modes of the solver box
def box_mode(A, k, mode, n, L, eps):
    """The heat (real eigenvalue) or sound (largest imaginary part) mode of
    the linearised Navier-Stokes rates matrix A (rows V, u, T) at
    wavenumber k, as the cell averages of an n-cell box of length L with
    amplitude eps: a dict with the eigenvector v, the observation time t
    (one decay time for heat, two periods for sound), dh, the cosine
    averages ca and the initial V, u, T."""
    w, vec = np.linalg.eig(A)
    j = np.argmin(abs(w.imag)) if mode == "heat" else np.argmax(w.imag)
    v = (vec[:, j] / np.max(abs(vec[:, j]))).real
    t = 1.0 / abs(w[j].real) if mode == "heat" else 4.0 * math.pi / w[j].imag
    dh = L / n
    h = (np.arange(n) + 0.5) * dh
    ca = (np.sin(k * (h + dh / 2)) - np.sin(k * (h - dh / 2))) / (k * dh)
    sa = (np.cos(k * (h - dh / 2)) - np.cos(k * (h + dh / 2))) / (k * dh)
    return dict(v=v, t=t, dh=dh, ca=ca, V=1 + eps * v[0] * ca, u=eps * v[1] * sa,
                T=1 + eps * v[2] * ca)


def box_mode_rates(mo, A, mode, rho, P, eps):
    """The observed decay rate of the mode ``mo`` of :func:`box_mode` from
    the box's rho and P at mo["t"] (temperature for heat, volume for sound)
    and the exact one of the continuous equations, exp(A t) v."""
    from scipy.linalg import expm
    v, t, ca = mo["v"], mo["t"], mo["ca"]
    i, field = (2, P / rho - 1) if mode == "heat" else (0, 1 / rho - 1)
    amp = np.sum(field * ca) / np.sum(ca * ca) / eps
    exact = (expm(A * t) @ v)[i]
    return -math.log(amp / v[i]) / t, -math.log(exact / v[i]) / t


def run_report_part(part, tmp_path):
    """(files, summary text) of one part of ``make report``
    (``expwave.report._main._<name>_part``) run into ``tmp_path`` with an
    empty summary."""
    from expwave.report import _main
    summary = Path(tmp_path) / "summary.md"
    summary.write_text("")
    files = part(str(tmp_path), str(summary), _main._Log())
    return files, summary.read_text()


def assert_particle_floor_momentum(w):
    """The momentum balance of a particle run on a floor:
    -(int u dh - its initial value) = F_wall impulse - g L t, to rounding."""
    mass = w.params["column"]
    expected = w.wall_impulse - w.params["gravity"] * mass * w.t
    assert np.allclose(w.momentum, expected, rtol=0, atol=1e-10 * mass)


def assert_floor_energy_conserved(s, potential_change):
    """A solver run on a floor at delta = 0: the energy budget and the sum
    kinetic + internal + potential (+ the edge's repairs) conserved to
    1e-12 of the initial internal energy, while the potential energy
    changes by more than ``potential_change`` of itself and the layer moves."""
    total = s.kinetic + s.internal + s.potential + s.vacuum_fix + s.entropy_fix
    scale = s.internal[0]
    assert np.max(np.abs(s.residual - s.vacuum_fix - s.entropy_fix)) < 1e-12 * scale
    assert np.max(np.abs(np.diff(total))) < 1e-12 * scale
    assert np.ptp(s.potential) > potential_change * abs(s.potential[0])
    assert np.max(s.kinetic) > 0.01 * scale
