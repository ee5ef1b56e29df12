"""Cost of expwave.terminal and terminal_history per point, against a ufunc.

Times ``expwave.terminal(gamma, delta)`` and ``expwave.terminal_history(t,
gamma, delta)`` on 1e3, 1e5 and 1e6 random points (gamma in [1.005, 5/3],
delta in [0.01, 1]) and, in the same process, ``expwave.velocity(t, h,
gamma, delta)`` on the same number of points; medians of repeated runs
(time.process_time), and the ratios. A scalar call is timed too (it is
dominated by the Python overhead of validation and the result object).

Not a test: ``python benchmarks/bench_terminal.py`` or ``make bench``.
Writes ``benchmarks/results/bench_terminal.txt``.
"""
from __future__ import annotations

import pathlib
import statistics
import sys
import time

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import expwave as ew  # noqa: E402


def median_time(f, reps):
    ts = []
    for _ in range(reps):
        t0 = time.process_time()
        f()
        ts.append(time.process_time() - t0)
    return statistics.median(ts)


def main():
    rng = np.random.default_rng(1)
    ew.terminal(1.5)                                # load the table once
    lines = ["expwave.terminal / terminal_history against expwave.velocity, same points, "
             "medians (process time)",
             f"{'points':>8} {'terminal us/pt':>15} {'history us/pt':>14} {'velocity us/pt':>15} "
             f"{'terminal/velocity':>18} {'history/velocity':>17}"]
    for n in (1000, 100_000, 1_000_000):
        g = rng.uniform(1.005, 5.0 / 3.0, n)
        d = rng.uniform(0.01, 1.0, n)
        t = 10.0 ** rng.uniform(-2, 6, n)
        h = rng.uniform(0.0, 1.0, n) * np.log1p(d * t) / d
        reps = 51 if n <= 1000 else (11 if n <= 100_000 else 5)
        tt = median_time(lambda: ew.terminal(g, d), reps)
        th = median_time(lambda: ew.terminal_history(t, g, d), reps)
        tv = median_time(lambda: ew.velocity(t, h, g, d), reps)
        lines.append(f"{n:>8} {1e6 * tt / n:>15.3f} {1e6 * th / n:>14.3f} {1e6 * tv / n:>15.4f} "
                     f"{tt / tv:>18.1f} {th / tv:>17.1f}")
    ts = median_time(lambda: ew.terminal(1.4, 0.2), 2001)
    tv = median_time(lambda: ew.velocity(1.0, 0.1, 1.4, 0.2), 2001)
    lines.append(f"scalar call: terminal {1e6 * ts:.1f} us, velocity {1e6 * tv:.2f} us "
                 f"(ratio {ts / tv:.0f})")
    text = "\n".join(lines)
    print(text)
    (HERE / "results").mkdir(exist_ok=True)
    (HERE / "results" / "bench_terminal.txt").write_text(text + "\n")


if __name__ == "__main__":
    main()
