"""DSMC throughput: collisions per second, NumPy ratio, memory, profile.

Times the C particle simulation (one replica on one thread, CPU time of the
run as the core reports it) against ``numpy_dsmc.py``, the same algorithm in
whole-array NumPy, on the expansion at e = 0.9 (smooth) to tau = 10 with the
default resolution; medians of interleaved repeats.  Then:

- the profile of the C run by phase (move, sort, cells, collide) from the
  core's per-phase CPU timers;
- bytes per particle, from the core's allocation and from the peak RSS of
  a child process running 2e6 particles;
- the CPU time to reach a 1 % standard error on KE at tau = 10 and 100
  (e = 0.9): the spread of KE over replicas gives the replicas needed.

Not a test.  Writes ``results/bench_dsmc.txt``.
"""
from __future__ import annotations

import math
import pathlib
import platform
import resource
import subprocess
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import expwave as ew  # noqa: E402
from expwave import _core  # noqa: E402
import numpy_dsmc as nd  # noqa: E402
from expwave.dsmc import DEFAULT_DENSITY  # noqa: E402

C09 = ew.coefficients(0.9, -1.0)


def cpu_model():
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def c_run(t_end, mass, n, seed, timers=False, dt_factor=None):
    s = ew.dsmc(0.9, t=[t_end], seed=seed, particles=n, column=mass, threads=1, timers=timers,
                dt_factor=dt_factor)
    return s


def main():
    lines = []

    def out(msg=""):
        print(msg, flush=True)
        lines.append(msg)

    out("DSMC benchmark (expwave.dsmc, csrc/dsmc/) -- " + time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()))
    out(f"CPU: {cpu_model()}; shared machine, CPU times (time.process_time / the core's thread CPU clock)")
    tau = 10.0
    t_end = (tau - 1) / C09.delta
    mass = float(1.2 * math.log(tau) / C09.delta + 10.0)
    n = int(round(DEFAULT_DENSITY * mass))
    out(f"scene: e = 0.9 smooth, tau = {tau:g} (t = {t_end:.4g}), column {mass:.4g}, {n} particles, "
        f"Nc = 10, dt_factor = 0.2")

    # ---- C against NumPy, interleaved
    c_rates, np_rates, c_cpu, np_cpu, c5_rates = [], [], [], [], []
    for rep in range(5):
        t0 = time.process_time()
        s = c_run(t_end, mass, n, seed=100 + rep)
        c_cpu.append(time.process_time() - t0)
        c_rates.append(s.collisions[0] / c_cpu[-1])
        t0 = time.process_time()
        s = c_run(t_end, mass, n, seed=100 + rep, dt_factor=0.5)
        c5_rates.append(s.collisions[0] / (time.process_time() - t0))
        if rep < 3:
            t0 = time.process_time()
            coll, _ = nd.run(0.9, 1.0 / C09.gamma, n, mass, t_end, seed=100 + rep)
            np_cpu.append(time.process_time() - t0)
            np_rates.append(coll / np_cpu[-1])
    cr, npr = float(np.median(c_rates)), float(np.median(np_rates))
    out("")
    out("collisions per second per core (medians; C 5 runs, NumPy 3 runs, interleaved)")
    out(f"  C core      {cr:.3g}  (runs: {', '.join(f'{r:.3g}' for r in c_rates)})")
    out(f"  NumPy       {npr:.3g}  (runs: {', '.join(f'{r:.3g}' for r in np_rates)})")
    out(f"  ratio C/NumPy per collision: {cr / npr:.1f}")
    c5 = float(np.median(c5_rates))
    out(f"  C core at dt_factor = 0.5 (same results within errors, make verify): {c5:.3g}, "
        f"{c5 / cr:.2f}x the default")
    out("  goals: 1e7 per core, 30x NumPy")

    # ---- profile
    prof = []
    for rep in range(3):
        s = c_run(t_end, mass, n, seed=200 + rep, timers=True)
        p = s.profile
        prof.append([p["move"], p["sort"], p["cells"], p["collide"], p["total"],
                     s.collisions[0]])
    prof = np.median(np.array(prof), axis=0)
    total = prof[4]
    out("")
    out("profile of the C run (core's per-phase thread CPU timers, median of 3)")
    for name, v in zip(("move (2 half steps)", "sort + velocity gather", "cells (stats, candidates)",
                        "collisions (NTC loop)"), prof[:4]):
        out(f"  {name:28s} {v:.4f} s  {100 * v / total:5.1f} %")
    out(f"  other (init, outputs)        {total - prof[:4].sum():.4f} s")
    fr = _core.dsmc_run(0.9, -1.0, 0.4, 1 / C09.gamma, 0.0, n, mass, 0, 10, 25, 0.2,
                        [1, 2, 3, 4], np.array([t_end]), True, None, 0.1)[0]
    ps = fr["steps"] * n
    out(f"  per particle and step: sort {1e9 * fr['t_sort'] / ps:.1f} ns "
        f"({fr['sort_moves'] / ps:.2f} moves), cells {1e9 * fr['t_cells'] / ps:.1f} ns, "
        f"move {1e9 * fr['t_move'] / ps:.1f} ns; per collision {1e9 * fr['t_collide'] / fr['collisions']:.0f} ns; "
        f"{fr['collisions'] / ps:.3f} collisions per particle and step, "
        f"{fr['collisions'] / fr['candidates']:.2f} of candidates accepted")

    # ---- memory
    out("")
    per = _core.dsmc_bytes(10**6, 10, 25) / 1e6
    code = ("import resource, expwave, numpy as np\n"
            "r0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
            "expwave.dsmc(0.9, t=[0.01], seed=1, particles=2_000_000, column=5000.0)\n"
            "r1 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
            "print((r1 - r0) * 1024 / 2e6)")
    rss = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={"PYTHONPATH": str(HERE.parent), "PATH": "/usr/bin:/bin"}).stdout.strip()
    out(f"memory: {per:.1f} bytes per particle allocated by the core (goal <= 100); "
        f"peak RSS growth of a 2e6-particle run: {rss} bytes per particle")

    # ---- time to 1 % on KE
    out("")
    out("CPU time to a 1 % standard error of KE (e = 0.9; 8 replicas give the spread)")
    for tau_k in (10.0, 100.0):
        t_k = (tau_k - 1) / C09.delta
        t0 = time.process_time()
        s = ew.dsmc(0.9, t=[t_k], seed=300, replicas=8, threads=1)
        cpu = time.process_time() - t0
        sd = float(np.std(s.samples["kinetic"][:, 0], ddof=1))
        need = (sd / (0.01 * s.kinetic[0])) ** 2
        out(f"  tau = {tau_k:5g}: KE = {s.kinetic[0]:.4f}, replica sd {sd:.4f} "
            f"({100 * sd / s.kinetic[0]:.1f} %), {s.params['particles']} particles; "
            f"{need:.0f} replicas, {need * cpu / 8:.1f} s CPU ({cpu / 8:.2f} s per replica)")
    (HERE / "results" / "bench_dsmc.txt").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
