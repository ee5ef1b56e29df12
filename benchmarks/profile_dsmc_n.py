"""DSMC cost per collision against the particle count N.

Runs ``dsmc(0.9, t=[T], particles=n, replicas=1, threads=1, timers=True)``
for each n given (default 1e4, 1e5, 4e5) and prints, per run, the
collisions, CPU seconds, collisions per CPU second and the share of each
timed phase (move, sort, gather into sorted order, cells, collide; the rest is output and bookkeeping).
Repeats interleave the particle counts; medians are printed, and the ratio
to the smallest n of the same repeat.

Under ``valgrind --tool=callgrind`` or ``--tool=cachegrind`` run one count
with one repeat, e.g.

    valgrind --tool=callgrind python benchmarks/profile_dsmc_n.py --t 5 --repeats 1 100000

Not a test.
"""
from __future__ import annotations

import argparse
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))

import expwave as ew  # noqa: E402
from expwave import _core  # noqa: E402

PHASES = ("move", "sort", "gather", "cells", "collide")


def one_run(n, t_end, seed):
    """Collisions, CPU seconds and the phase profile of one replica, with
    the core's step and sort-move counts of its last frame."""
    frames, run = [], _core.dsmc_run

    def spy(*args):
        out = run(*args)
        frames.append(out[-1])
        return out

    _core.dsmc_run = spy
    try:
        s = ew.dsmc(0.9, t=[t_end], particles=n, replicas=1, threads=1, timers=True, seed=seed)
    finally:
        _core.dsmc_run = run
    prof = dict(s.profile, steps=frames[0]["steps"], moves=frames[0]["sort_moves"])
    return int(np.sum(s.collisions)), float(np.sum(s.seconds)), prof


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("n", type=int, nargs="*", default=[10_000, 100_000, 400_000])
    ap.add_argument("--t", type=float, default=51.75, help="output time (default 51.75)")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args(argv)
    rows = {n: [] for n in a.n}
    for r in range(a.repeats):
        for n in a.n:
            rows[n].append(one_run(n, a.t, seed=100 + r))
            c, sec, pr = rows[n][-1]
            print(f"# repeat {r}: n = {n}, {c} collisions, {sec:.3f} s, "
                  f"{pr['moves']} ranks moved in {pr['steps']} steps", flush=True)
    base = None
    print(f"t = {a.t}, e = 0.9 smooth, medians of {a.repeats} interleaved repeats")
    print(f"{'n':>9} {'collisions':>11} {'cpu s':>7} {'coll/s':>9} {'ratio':>6} "
          + " ".join(f"{p:>7}" for p in PHASES) + "   other  steps  ranks/(n step)")
    for n, rr in rows.items():
        rate = np.array([c / s for c, s, _ in rr])
        if base is None:
            base = rate
        share = {p: np.median([pr[p] / pr["total"] for _, _, pr in rr]) for p in PHASES}
        other = 1.0 - sum(share.values())
        print(f"{n:>9} {np.median([c for c, _, _ in rr]):>11.4g} "
              f"{np.median([s for _, s, _ in rr]):>7.3f} {np.median(rate):>9.4g} "
              f"{np.median(rate / base):>6.3f} "
              + " ".join(f"{100 * share[p]:>6.1f}%" for p in PHASES) + f" {100 * other:>6.1f}%"
              + f" {rr[0][2]['steps']:>6} {rr[0][2]['moves'] / (n * rr[0][2]['steps']):>8.3f}")


if __name__ == "__main__":
    main()
