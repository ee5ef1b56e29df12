"""Solver throughput: the C solver against the same scheme in plain NumPy.

``numpy_solver.py`` (this folder) is the scheme of ``csrc/solver/*.c``
written again with whole-array NumPy operations.  This script first checks
that the two agree to round-off on small runs of every variant (same steps,
same repairs, largest difference in u and in the kinetic energy), then
times both on the default scene (gamma = 5/3, delta = 1, tau = 1000, order
2, graded mesh) and on order 1, over a range of `cells`, as medians of
repeated runs interleaved in this process (CPU time, time.process_time, of
the whole ``simulate`` call).  It prints cell updates per second and the
ratio NumPy time / C time.

Not a test.  Writes ``results/bench_solver.txt`` and ``results/bench_solver.md``.
"""
from __future__ import annotations

import pathlib
import platform
import subprocess
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

import expwave as ew  # noqa: E402
import numpy_solver as ns  # noqa: E402

G, D, TAU = 5.0 / 3.0, 1.0, 1000.0
VARIANTS = [dict(order=2, mesh="graded"), dict(order=1, mesh="graded"),
            dict(order=2, mesh="uniform"), dict(order=1, mesh="uniform"),
            dict(order=2, mesh="graded", t0=0.05),
            dict(order=2, mesh="graded", limiter="minmod"),
            dict(order=2, mesh="graded", riemann="two-rarefaction")]


def cpu_model():
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in out.splitlines():
            if line.startswith("Model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def build_id():
    """The commit of the measured code, and whether its C sources differ."""
    try:
        root = HERE.parent
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root,
                              capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "csrc", "setup.py",
                                "expwave/solver.py", "expwave/analytic.py",
                                "expwave/_validate.py"],
                               cwd=root, capture_output=True, text=True).stdout.strip()
        if not head:
            return "expwave (no git)"
        return f"expwave {head}" + (" + uncommitted changes to the measured code" if dirty else "")
    except OSError:
        return "expwave (no git)"


def cpu_time(f):
    t = time.process_time()
    f()
    return time.process_time() - t


def interleaved_medians(fs, repeat):
    """Median CPU time of each callable, the runs interleaved."""
    ts = [[] for _ in fs]
    for _ in range(repeat):
        for k, f in enumerate(fs):
            ts[k].append(cpu_time(f))
    return [float(np.median(x)) for x in ts]


def agreement(out):
    out("Agreement, C solver vs NumPy scheme (cells = 100, gamma = 5/3 and 4/3, "
        "delta = 1, outputs tau = 10 and 1000; delta = 0 at t = 1):")
    worst = 0.0
    for g, d, T in [(G, D, [9.0, 999.0]), (4.0 / 3.0, D, [9.0, 999.0]), (G, 0.0, [1.0])]:
        for kw in VARIANTS:
            s = ew.simulate(g, d, T, cells=100, **kw)
            o, sv = ns.simulate(g, d, T, cells=100, **kw)
            du = max(float(np.max(np.abs(a["u"] - b))) for a, b in zip(o, s.u))
            dk = max(abs(a["kinetic"] - k) / k for a, k in zip(o, s.kinetic))
            same = (sv.steps == s.steps and sv.cell_updates == s.cell_updates
                    and sv.repairs == s.info["repairs"])
            worst = max(worst, du, dk)
            opts = ", ".join(f"{k}={v}" for k, v in kw.items())
            out(f"  gamma={g:.4f} delta={d:g} {opts:44s} steps {s.steps:4d} "
                f"{'same' if same else 'DIFFER'}  max|du| {du:.1e}  rel dKE {dk:.1e}")
            if not same:
                out("  WARNING: the NumPy scheme no longer reproduces the C solver; "
                    "numpy_solver.py must follow the C code before the timings compare "
                    "the same work")
    # long runs: the cold tail (vacuum faces, two-shock corrections, dual energy)
    for N, T in ((100, [1e6 - 1.0]), (200, [1e8 - 1.0])):
        s = ew.simulate(G, D, T, cells=N)
        o, sv = ns.simulate(G, D, T, cells=N)
        du = float(np.max(np.abs(o[-1]["u"] - s.u[-1])))
        dk = abs(o[-1]["kinetic"] - s.kinetic[-1]) / s.kinetic[-1]
        same = sv.steps == s.steps and sv.cell_updates == s.cell_updates
        worst = max(worst, du, dk)
        out(f"  gamma=1.6667 delta=1 cells={N} tau={T[-1] + 1:.0e} (defaults)"
            f"{'':17s} steps {s.steps:4d} {'same' if same else 'DIFFER'}  max|du| {du:.1e}  "
            f"rel dKE {dk:.1e}")
    out(f"  largest difference: {worst:.1e}")
    return worst


def main():
    lines = []

    def out(s=""):
        print(s, flush=True)
        lines.append(s)

    date = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    out(f"expwave solver vs the same scheme in NumPy; {date}; {cpu_model()}, "
        f"2 cores shared; {build_id()}; numpy {np.__version__}")
    worst = agreement(out)
    out()
    out(f"Throughput (gamma = 5/3, delta = 1, tau = {TAU:g}; medians of interleaved runs, CPU time):")
    hdr = (f"{'order':>5s} {'cells':>6s} {'steps':>6s} {'cell updates':>13s} "
           f"{'C Mcu/s':>8s} {'NumPy Mcu/s':>11s} {'ratio':>6s} {'runs':>5s}")
    out(hdr)
    md = ["| order | cells | steps | cell updates | C (Mcu/s) | NumPy (Mcu/s) | ratio NumPy/C | runs |",
          "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    rows = []
    for order, cells, repeat in [(2, 50, 15), (2, 200, 9), (2, 800, 5), (2, 3200, 3),
                                 (1, 200, 9), (1, 800, 5)]:
        s = ew.simulate(G, D, TAU - 1.0, cells=cells, order=order)
        fc = lambda: ew.simulate(G, D, TAU - 1.0, cells=cells, order=order)  # noqa: E731
        fn = lambda: ns.simulate(G, D, TAU - 1.0, cells=cells, order=order)  # noqa: E731
        # warm-up, then medians; the C run is repeated inside each sample
        # when it is short so that a sample lasts at least ~5 ms
        inner = max(1, int(0.005 / max(cpu_time(fc), 1e-6)))
        tc, tn = interleaved_medians([lambda: [fc() for _ in range(inner)], fn], repeat)
        tc /= inner
        cu = s.cell_updates
        rows.append((order, cells, tn / tc))
        out(f"{order:5d} {cells:6d} {s.steps:6d} {cu:13d} {cu / tc / 1e6:8.1f} "
            f"{cu / tn / 1e6:11.2f} {tn / tc:6.1f} {repeat:5d}")
        md.append(f"| {order} | {cells} | {s.steps} | {cu} | {cu / tc / 1e6:.1f} | "
                  f"{cu / tn / 1e6:.2f} | {tn / tc:.1f} | {repeat} |")
    out()
    r = [x[2] for x in rows]
    out(f"ratio NumPy/C: {min(r):.1f} to {max(r):.1f}; at the default cells = 200, order 2: "
        f"{[x[2] for x in rows if x[:2] == (2, 200)][0]:.1f}")
    res = HERE / "results"
    res.mkdir(exist_ok=True)
    (res / "bench_solver.txt").write_text("\n".join(lines) + "\n")
    (res / "bench_solver.md").write_text(
        f"Solver throughput, C vs the same scheme in NumPy (`benchmarks/bench_solver.py`), "
        f"{date}, {cpu_model()}, 2 cores shared, {build_id()}; gamma = 5/3, delta = 1, tau = {TAU:g}, "
        f"graded mesh; CPU time, medians of the runs shown, interleaved. "
        f"The two agree to {worst:.0e} (same steps, same repairs).\n\n" + "\n".join(md) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
