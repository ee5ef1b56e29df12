"""Sweeps: scaling on threads and processes, and the cost of a Dask task.

1. 200 default solver runs, ``expwave.simulate(5/3, 1.0, t=[1, 10, 100, 999])``
   (cells = 200, tau to 1000), as a plain loop and through ``expwave.sweep``
   in serial, on the default thread pool (one thread per core), on a
   2-process ``ProcessPoolExecutor`` (started before the timing) and on a
   Dask ``LocalCluster`` (2 worker processes, 1 thread each).  The same at
   cells = 800, where a run costs about ten times more.
2. The cost per task of 200 no-op tasks on each executor.

A bare 2-thread ``ThreadPoolExecutor.map`` over the same calls is the
control: it shows how much of a second core the machine had to give.

Wall-clock time (``time.perf_counter``: a parallel speed-up is a wall-clock
quantity), medians of repeats whose modes are interleaved, ratios to the
plain loop of the same run.  The load average is recorded with the numbers:
the machine is shared.  All results of a table are checked to be
bit-identical.  Writes ``results/bench_sweep.txt``.
"""
import concurrent.futures as cf
import functools
import logging
import os
import pathlib
import platform
import statistics
import sys
import time

import numpy as np

import expwave

HERE = pathlib.Path(__file__).resolve().parent
T_OUT = [1.0, 10.0, 100.0, 999.0]
N_TASKS = 200


def solve(run, cells=None):
    sol = expwave.simulate(5.0 / 3.0, 1.0, T_OUT, cells=cells)
    return {"kinetic": sol.kinetic, "momentum": sol.momentum}


def noop(run):
    return 0.0


def _loop(func):
    return [func(i) for i in range(N_TASKS)]


def _pool_map(func):
    """The control: a bare 2-thread pool over the same calls, no sweep."""
    with cf.ThreadPoolExecutor(2) as pool:
        return list(pool.map(func, range(N_TASKS)))


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def _fields(out):
    if isinstance(out, list):
        return {k: np.stack([o[k] for o in out]) for k in ("kinetic", "momentum")}
    return {k: out[k].values for k in ("kinetic", "momentum")}


def _same(results):
    ref = _fields(results[0])
    for other in results[1:]:
        got = _fields(other)
        for k in ref:
            assert np.array_equal(ref[k], got[k]), f"{k} differs between modes"


def main():
    lines = []

    def say(s=""):
        print(s, flush=True)
        lines.append(s)

    try:
        import distributed
    except ImportError:
        distributed = None
    load0 = os.getloadavg()
    say(f"bench_sweep: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, "
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, expwave {expwave.__version__}")
    say(f"load average at start (1, 5, 15 min): {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}")
    say("wall-clock times (perf_counter), medians of repeats; each repeat runs every mode once, "
        "in a rotated order")

    grid = {"run": np.arange(N_TASKS)}
    procs = cf.ProcessPoolExecutor(2)
    list(procs.map(noop, range(4)))           # workers started before any timing
    client = cluster = None
    if distributed is not None:
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
        client = distributed.Client(cluster)
        client.run(lambda: __import__("expwave").simulate(5 / 3, 1.0, 1.0))   # warm the workers

    modes = {
        "plain loop": lambda f: _loop(f),
        "sweep serial": lambda f: expwave.sweep(f, grid, executor="serial", progress=False),
        "bare thread pool (control)": lambda f: _pool_map(f),
        "sweep threads (default)": lambda f: expwave.sweep(f, grid, progress=False),
        "sweep 2 processes": lambda f: expwave.sweep(f, grid, executor=procs, progress=False),
    }
    if client is not None:
        modes["sweep Dask 2x1"] = lambda f: expwave.sweep(f, grid, executor=client, progress=False)

    def table(title, func, repeats, ratios=True, warm=True):
        say()
        say(title)
        load = os.getloadavg()[0]
        names = list(modes)
        if warm:                             # imports, first-call costs
            for m in names:
                modes[m](func)
        times = {m: [] for m in names}
        ratio = {m: [] for m in names}
        results = {}
        for r in range(repeats):
            order = names[r % len(names):] + names[:r % len(names)]   # rotate the order
            this = {}
            for m in order:
                dt, out = _timed(lambda: modes[m](func))
                this[m] = dt
                results[m] = out
            for m in names:
                times[m].append(this[m])
                ratio[m].append(this[m] / this["plain loop"])
        if func is not noop:
            _same([results[m] for m in names])
        say(f"  load average (1 min) before: {load:.2f}, after: {os.getloadavg()[0]:.2f}")
        head = f"  {'mode':26s} {'median':>10s} {'per task':>10s}"
        say(head + (f" {'ratio':>7s} {'ratio range':>13s} {'best':>6s}" if ratios else "")
            + "   (all repeats, s)")
        out = {}
        for m in names:
            med = statistics.median(times[m])
            line = f"  {m:26s} {med:9.4f}s {1e3 * med / N_TASKS:8.3f}ms"
            if ratios:
                rq = statistics.median(ratio[m])
                out[m] = rq
                best = min(times[m]) / min(times["plain loop"])
                line += f" {rq:7.3f} {min(ratio[m]):6.2f}-{max(ratio[m]):<6.2f} {best:6.3f}"
            else:
                out[m] = med / N_TASKS
            say(line + "   " + " ".join(f"{t:.3f}" for t in times[m]))
        return out

    say("ratio: median over repeats of (time of the mode / time of the plain loop in the same repeat);")
    say("best: fastest repeat of the mode / fastest repeat of the plain loop (least disturbed by other jobs)")
    t_def = table(f"{N_TASKS} default solver runs (cells = 200, tau to 1000), results bit-identical "
                  "across modes", solve, 15)
    t_800 = table(f"{N_TASKS} solver runs at cells = 800 (results bit-identical across modes)",
                  functools.partial(solve, cells=800), 3, warm=False)
    t_noop = table(f"{N_TASKS} no-op tasks (the cost of a task; per task = median / {N_TASKS})",
                   noop, 15, ratios=False)

    load1 = os.getloadavg()
    say()
    say(f"load average at end (1, 5, 15 min): {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")
    say("summary (median ratios to the plain loop; cost of a no-op task):")
    for m in [m for m in modes if m != "plain loop"]:
        say(f"  {m:26s} {t_def[m]:.2f} (default runs), {t_800[m]:.2f} (cells = 800), "
            f"{1e3 * t_noop[m]:.3f} ms per no-op task")
    if client is None:
        say("  Dask: dask.distributed is not installed, not measured")

    procs.shutdown()
    if client is not None:
        client.close()
        cluster.close()
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "bench_sweep.txt").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
